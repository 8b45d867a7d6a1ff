build-tsan/obj/cli/size_guard.o: src/cli/size_guard.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
