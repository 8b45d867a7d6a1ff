/*
 * map_loops_avx2.c - the map's loops (map_loops_core.h) compiled for avx2:
 * -mavx2 (the Makefile, on x86-64 only); run where the CPU has AVX2.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA avx2
#include "simd.h"
#if RPI_HAVE_AVX2
#include "map_loops_core.h"
#endif
