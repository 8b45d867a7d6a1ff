build-tsan/obj/error.o: src/error.c include/reparam.h

include/reparam.h:
