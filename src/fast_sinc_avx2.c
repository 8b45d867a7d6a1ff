/*
 * fast_sinc_avx2.c - the sinc loop (fast_sinc_core.h) compiled with
 * -mavx2 (the Makefile's flags for this file, on x86-64 only). It runs
 * only where the CPU has avx2 (rp_stream_new asks it).
 */
#include "internal.h"
#if RPI_HAVE_AVX2
#define FAST_SINC_NAME rpi_sinc_run_avx2
#include "fast_sinc_core.h"
#else
typedef int rpi_no_avx2; /* a translation unit may not be empty */
#endif
