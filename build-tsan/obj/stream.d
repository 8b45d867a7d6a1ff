build-tsan/obj/stream.o: src/stream.c src/internal.h include/reparam.h \
  src/simd.h src/kernel.h src/stream_impl.h

src/internal.h:

include/reparam.h:

src/simd.h:

src/kernel.h:

src/stream_impl.h:
