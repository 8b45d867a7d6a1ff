build-tsan/obj/kernel_sinc.o: src/kernel_sinc.c src/kernel.h \
  include/reparam.h

src/kernel.h:

include/reparam.h:
