build-tsan/obj/fast_avx2.o: src/fast_avx2.c src/simd.h src/fast_core.h \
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
