build-tsan/obj/velocity.o: src/velocity.c src/internal.h \
  include/reparam.h src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
