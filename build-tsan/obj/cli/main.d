build-tsan/obj/cli/main.o: src/cli/main.c src/cli/options.h src/cli/cli.h \
  include/reparam.h src/cli/plot.h

src/cli/options.h:

src/cli/cli.h:

include/reparam.h:

src/cli/plot.h:
