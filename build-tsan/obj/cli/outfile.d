build-tsan/obj/cli/outfile.o: src/cli/outfile.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
