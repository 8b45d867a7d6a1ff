build-tsan/obj/cli/format_table.o: src/cli/format_table.c src/cli/cli.h \
  include/reparam.h

src/cli/cli.h:

include/reparam.h:
