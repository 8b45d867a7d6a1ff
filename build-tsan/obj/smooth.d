build-tsan/obj/smooth.o: src/smooth.c src/internal.h include/reparam.h \
  src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
