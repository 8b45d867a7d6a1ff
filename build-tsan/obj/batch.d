build-tsan/obj/batch.o: src/batch.c src/internal.h include/reparam.h \
  src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
