build-tsan/obj/cli/io.o: src/cli/io.c src/cli/cli.h include/reparam.h

src/cli/cli.h:

include/reparam.h:
