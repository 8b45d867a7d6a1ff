build-tsan/obj/cli/bvh_read.o: src/cli/bvh_read.c src/cli/bvh.h \
  src/cli/cli.h include/reparam.h

src/cli/bvh.h:

src/cli/cli.h:

include/reparam.h:
