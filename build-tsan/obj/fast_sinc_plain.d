build-tsan/obj/fast_sinc_plain.o: src/fast_sinc_plain.c src/simd.h \
  src/fast_sinc_core.h src/kernel.h include/reparam.h src/stream_impl.h \
  src/internal.h src/fast_sinc_weights.h src/fast_sinc_sums.h \
  src/fast_sinc_phase.h

src/simd.h:

src/fast_sinc_core.h:

src/kernel.h:

include/reparam.h:

src/stream_impl.h:

src/internal.h:

src/fast_sinc_weights.h:

src/fast_sinc_sums.h:

src/fast_sinc_phase.h:
