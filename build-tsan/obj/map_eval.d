build-tsan/obj/map_eval.o: src/map_eval.c src/expm1.h src/internal.h \
  include/reparam.h src/simd.h src/map_ramp.h

src/expm1.h:

src/internal.h:

include/reparam.h:

src/simd.h:

src/map_ramp.h:
