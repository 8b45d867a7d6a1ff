/*
 * fft_plain.c - the first stage's FFT (fft_core.h) compiled for plain:
 * no -m flags: any CPU.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA plain
#include "simd.h"
#include "fft_core.h"
