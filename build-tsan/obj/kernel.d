build-tsan/obj/kernel.o: src/kernel.c src/kernel.h include/reparam.h

src/kernel.h:

include/reparam.h:
