build-tsan/obj/cli/bvh_hier.o: src/cli/bvh_hier.c src/cli/bvh.h \
  src/cli/cli.h include/reparam.h

src/cli/bvh.h:

src/cli/cli.h:

include/reparam.h:
