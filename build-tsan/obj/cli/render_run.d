build-tsan/obj/cli/render_run.o: src/cli/render_run.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
