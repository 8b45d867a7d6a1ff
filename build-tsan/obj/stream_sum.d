build-tsan/obj/stream_sum.o: src/stream_sum.c src/kernel.h \
  include/reparam.h src/stream_impl.h src/internal.h src/simd.h

src/kernel.h:

include/reparam.h:

src/stream_impl.h:

src/internal.h:

src/simd.h:
