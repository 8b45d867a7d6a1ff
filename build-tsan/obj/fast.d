build-tsan/obj/fast.o: src/fast.c src/internal.h include/reparam.h \
  src/simd.h src/kernel.h src/stream_impl.h

src/internal.h:

include/reparam.h:

src/simd.h:

src/kernel.h:

src/stream_impl.h:
