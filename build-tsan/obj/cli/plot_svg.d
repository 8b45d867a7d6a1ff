build-tsan/obj/cli/plot_svg.o: src/cli/plot_svg.c src/cli/plot.h \
  include/reparam.h

src/cli/plot.h:

include/reparam.h:
