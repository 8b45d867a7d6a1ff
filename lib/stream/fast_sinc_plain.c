/*
 * fast_sinc_plain.c - the sinc loop (fast_sinc_core.h) compiled for plain:
 * no -m flags: any CPU.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA plain
#include "simd.h"
#include "fast_sinc_core.h"
