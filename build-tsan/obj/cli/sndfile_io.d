build-tsan/obj/cli/sndfile_io.o: src/cli/sndfile_io.c src/cli/cli.h \
  include/reparam.h src/cli/sample.h

src/cli/cli.h:

include/reparam.h:

src/cli/sample.h:
