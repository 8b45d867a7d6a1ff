build-tsan/obj/map_loops_avx2.o: src/map_loops_avx2.c src/simd.h \
  src/map_loops_core.h src/expm1.h src/internal.h include/reparam.h \
  src/map_ramp.h

src/simd.h:

src/map_loops_core.h:

src/expm1.h:

src/internal.h:

include/reparam.h:

src/map_ramp.h:
