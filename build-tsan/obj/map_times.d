build-tsan/obj/map_times.o: src/map_times.c src/internal.h \
  include/reparam.h src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
