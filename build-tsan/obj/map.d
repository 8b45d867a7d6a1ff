build-tsan/obj/map.o: src/map.c src/internal.h include/reparam.h \
  src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
