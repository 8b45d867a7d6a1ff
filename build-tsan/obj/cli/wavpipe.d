build-tsan/obj/cli/wavpipe.o: src/cli/wavpipe.c src/cli/cli.h \
  include/reparam.h src/cli/sample.h

src/cli/cli.h:

include/reparam.h:

src/cli/sample.h:
