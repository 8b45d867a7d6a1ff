build-tsan/obj/cli/stdin_sniff.o: src/cli/stdin_sniff.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
