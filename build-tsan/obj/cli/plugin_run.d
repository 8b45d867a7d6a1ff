build-tsan/obj/cli/plugin_run.o: src/cli/plugin_run.c src/cli/cli.h \
  include/reparam.h plugins/host.h include/reparam_plugin.h

src/cli/cli.h:

include/reparam.h:

plugins/host.h:

include/reparam_plugin.h:
