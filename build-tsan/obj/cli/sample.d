build-tsan/obj/cli/sample.o: src/cli/sample.c src/cli/sample.h \
  src/cli/cli.h include/reparam.h

src/cli/sample.h:

src/cli/cli.h:

include/reparam.h:
