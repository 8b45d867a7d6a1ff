build-tsan/obj/simd.o: src/simd.c src/simd.h

src/simd.h:
