/*
 * two_b_avx2.c - stage B's sum (two_b_core.h) compiled for avx2:
 * -mavx2 (the Makefile, on x86-64 only); run where the CPU has it.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA avx2
#include "simd.h"
#if RPI_HAVE_AVX2
#include "two_b_core.h"
#endif
