build-tsan/obj/cli/options.o: src/cli/options.c src/cli/options.h \
  src/cli/cli.h include/reparam.h

src/cli/options.h:

src/cli/cli.h:

include/reparam.h:
