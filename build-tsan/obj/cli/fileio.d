build-tsan/obj/cli/fileio.o: src/cli/fileio.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
