build-tsan/obj/cli/progress.o: src/cli/progress.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
