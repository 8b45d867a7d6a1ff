/*
 * map_loops_plain.c - the map's loops (map_loops_core.h) for any CPU.
 */
#define MAP_ISA plain
#include "map_loops_core.h"
