/*
 * fast_avx512.c - the tent and Keys loops (fast_core.h) compiled with
 * -mavx512f (the Makefile's flags for this file, on x86-64 only). It runs only
 * where the CPU has avx512 (rp_stream_new asks it). Only the loops of 3
 * channels and more: with one or two, AVX-512 measured slower than AVX2.
 */
#include "internal.h"
#if RPI_HAVE_AVX2
#define FAST_ISA avx512
#define FAST_PREFETCH 1
#define FAST_MANY_ONLY 1
#include "fast_core.h"
#else
typedef int rpi_no_fast_avx512; /* a translation unit may not be empty */
#endif
