/*
 * fast_sinc_plain.c - the sinc loop (fast_sinc_core.h) compiled for any x86-64 or other CPU.
 */
#define FAST_SINC_NAME rpi_sinc_run_plain
#include "fast_sinc_core.h"
