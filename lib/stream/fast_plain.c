/*
 * fast_plain.c - the tent and Keys loops (fast_core.h) compiled for plain:
 * no -m flags: any CPU.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA plain
#include "simd.h"
#include "fast_core.h"
