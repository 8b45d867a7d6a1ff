build-tsan/obj/cli/text.o: src/cli/text.c src/cli/cli.h include/reparam.h

src/cli/cli.h:

include/reparam.h:
