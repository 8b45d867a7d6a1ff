build-tsan/obj/cli/velocity_arg.o: src/cli/velocity_arg.c \
  src/cli/options.h src/cli/cli.h include/reparam.h

src/cli/options.h:

src/cli/cli.h:

include/reparam.h:
