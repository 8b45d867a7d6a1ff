/*
 * map_loops_plain.c - the map's loops (map_loops_core.h) compiled for plain:
 * no -m flags: any CPU.
 * One wrapper per core and instruction set, all alike (simd.h).
 */
#define RPI_ISA plain
#include "simd.h"
#include "map_loops_core.h"
