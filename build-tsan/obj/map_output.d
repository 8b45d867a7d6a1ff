build-tsan/obj/map_output.o: src/map_output.c src/internal.h \
  include/reparam.h src/simd.h

src/internal.h:

include/reparam.h:

src/simd.h:
