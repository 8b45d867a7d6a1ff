build-tsan/obj/map_points.o: src/map_points.c src/internal.h \
  include/reparam.h src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
