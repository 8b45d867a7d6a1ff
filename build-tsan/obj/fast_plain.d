build-tsan/obj/fast_plain.o: src/fast_plain.c src/simd.h src/fast_core.h \
  src/internal.h include/reparam.h src/kernel.h src/stream_impl.h \
  src/sum.h src/fast_common.h src/fast_batch.h

src/simd.h:

src/fast_core.h:

src/internal.h:

include/reparam.h:

src/kernel.h:

src/stream_impl.h:

src/sum.h:

src/fast_common.h:

src/fast_batch.h:
