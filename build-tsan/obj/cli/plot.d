build-tsan/obj/cli/plot.o: src/cli/plot.c src/cli/plot.h \
  include/reparam.h

src/cli/plot.h:

include/reparam.h:
