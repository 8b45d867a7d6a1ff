build-tsan/obj/kernel_lanczos.o: src/kernel_lanczos.c src/kernel.h \
  include/reparam.h

src/kernel.h:

include/reparam.h:
