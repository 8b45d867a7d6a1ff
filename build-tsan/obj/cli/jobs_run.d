build-tsan/obj/cli/jobs_run.o: src/cli/jobs_run.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
