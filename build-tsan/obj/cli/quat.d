build-tsan/obj/cli/quat.o: src/cli/quat.c src/cli/quat.h

src/cli/quat.h:
