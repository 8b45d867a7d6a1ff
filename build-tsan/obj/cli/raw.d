build-tsan/obj/cli/raw.o: src/cli/raw.c src/cli/cli.h include/reparam.h \
  src/cli/sample.h

src/cli/cli.h:

include/reparam.h:

src/cli/sample.h:
