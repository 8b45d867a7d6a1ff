/*
 * fast_avx512.c - the tent and Keys loops (fast_core.h) compiled for avx512:
 * -mavx512f (the Makefile, on x86-64 only); run where the CPU has AVX-512F.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA avx512
#define FAST_PREFETCH 1
#define FAST_MANY_ONLY 1 /* 1 and 2 channels: AVX-512 measured slower than AVX2 */
#include "simd.h"
#if RPI_HAVE_AVX2
#include "fast_core.h"
#endif
