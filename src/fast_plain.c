/*
 * fast_plain.c - the tent and Keys loops (fast_core.h) for any CPU.
 */
#define FAST_ISA plain
#include "fast_core.h"
