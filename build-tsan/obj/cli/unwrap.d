build-tsan/obj/cli/unwrap.o: src/cli/unwrap.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
