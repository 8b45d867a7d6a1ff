build-tsan/obj/cli/paths.o: src/cli/paths.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
