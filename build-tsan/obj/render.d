build-tsan/obj/render.o: src/render.c src/kernel.h include/reparam.h \
  src/simd.h src/stream_impl.h src/internal.h

src/kernel.h:

include/reparam.h:

src/simd.h:

src/stream_impl.h:

src/internal.h:
