build-tsan/obj/cli/format.o: src/cli/format.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
