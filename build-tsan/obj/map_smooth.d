build-tsan/obj/map_smooth.o: src/map_smooth.c src/internal.h \
  include/reparam.h src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
