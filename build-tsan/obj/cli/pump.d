build-tsan/obj/cli/pump.o: src/cli/pump.c src/cli/cli.h include/reparam.h \
  src/cli/plot.h

src/cli/cli.h:

include/reparam.h:

src/cli/plot.h:
