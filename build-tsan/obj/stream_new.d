build-tsan/obj/stream_new.o: src/stream_new.c src/internal.h \
  include/reparam.h src/simd.h src/kernel.h src/stream_impl.h

src/internal.h:

include/reparam.h:

src/simd.h:

src/kernel.h:

src/stream_impl.h:
