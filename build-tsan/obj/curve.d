build-tsan/obj/curve.o: src/curve.c src/expm1.h src/internal.h \
  include/reparam.h src/simd.h

src/expm1.h:

src/internal.h:

include/reparam.h:

src/simd.h:
