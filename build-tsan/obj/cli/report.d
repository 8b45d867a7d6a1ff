build-tsan/obj/cli/report.o: src/cli/report.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
