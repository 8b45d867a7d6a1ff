build-tsan/obj/cli/options_table.o: src/cli/options_table.c \
  src/cli/options.h src/cli/cli.h include/reparam.h

src/cli/options.h:

src/cli/cli.h:

include/reparam.h:
