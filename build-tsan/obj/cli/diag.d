build-tsan/obj/cli/diag.o: src/cli/diag.c src/cli/cli.h include/reparam.h

src/cli/cli.h:

include/reparam.h:
