/*
 * map_loops_avx2.c - the map's loops (map_loops_core.h) compiled with
 * -mavx2 (the Makefile's flags for this file, on x86-64 only). They run
 * only where the CPU has AVX2 (rpi_map_use_simd asks it).
 */
#include "internal.h"
#if RPI_HAVE_AVX2
#define MAP_ISA avx2
#include "map_loops_core.h"
#else
typedef int rpi_no_map_avx2; /* a translation unit may not be empty */
#endif
