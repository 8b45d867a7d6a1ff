build-tsan/obj/cli/companion.o: src/cli/companion.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
