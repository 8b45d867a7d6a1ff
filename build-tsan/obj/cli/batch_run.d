build-tsan/obj/cli/batch_run.o: src/cli/batch_run.c src/cli/options.h \
  src/cli/cli.h include/reparam.h

src/cli/options.h:

src/cli/cli.h:

include/reparam.h:
