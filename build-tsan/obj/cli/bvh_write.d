build-tsan/obj/cli/bvh_write.o: src/cli/bvh_write.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
