build-tsan/obj/cli/text_write.o: src/cli/text_write.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
