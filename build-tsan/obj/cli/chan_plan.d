build-tsan/obj/cli/chan_plan.o: src/cli/chan_plan.c src/cli/cli.h \
  include/reparam.h src/cli/quat.h

src/cli/cli.h:

include/reparam.h:

src/cli/quat.h:
