/*
 * fast_avx2.c - the tent and Keys loops (fast_core.h) compiled with
 * -mavx2 (the Makefile's flags for this file, on x86-64 only). It runs only
 * where the CPU has avx2 (rp_stream_new asks it).
 */
#include "internal.h"
#if RPI_HAVE_AVX2
#define FAST_ISA avx2
#define FAST_PREFETCH 1
#include "fast_core.h"
#else
typedef int rpi_no_fast_avx2; /* a translation unit may not be empty */
#endif
