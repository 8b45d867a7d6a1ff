/*
 * two_b_plain.c - stage B's sum (two_b_core.h) compiled for plain:
 * no -m flags: any CPU.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA plain
#include "simd.h"
#include "two_b_core.h"
