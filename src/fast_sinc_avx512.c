/*
 * fast_sinc_avx512.c - the sinc loop (fast_sinc_core.h) compiled with
 * -mavx512f (the Makefile's flags for this file, on x86-64 only). It runs
 * only where the CPU has avx512 (rp_stream_new asks it).
 */
#include "internal.h"
#if RPI_HAVE_AVX2
#define FAST_SINC_NAME rpi_sinc_run_avx512
#include "fast_sinc_core.h"
#else
typedef int rpi_no_avx512; /* a translation unit may not be empty */
#endif
