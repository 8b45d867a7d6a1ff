/*
 * map_ramp.h - the anchored exponential of the map's ramps, shared by the
 * single-point evaluation (map_eval.c) and the loops (map_loops_core.h),
 * so that both compute p(k) by the same formula.
 */
#ifndef RPI_MAP_RAMP_H
#define RPI_MAP_RAMP_H

#include <math.h>

#include "time_map.h"

/* Ramps: the exponential of output k from that of its anchor.
 *
 * On a ramp, p(k) needs expm1(y) with y = m t(k), once per output. Where y
 * moves slowly (by at most ANCHOR_STEP across ANCHOR outputs; any ramp of
 * audio or motion), it is built from the anchor A, k rounded down to a
 * multiple of ANCHOR, when A lies on the same piece:
 *     expm1(y) = expm1(yA) + (expm1(yA) + 1) expm1(y - yA),
 * with expm1(y - yA) by its Taylor series to the 6th power (the first term
 * left out is below 1e-18 relative for |y - yA| <= ANCHOR_STEP). yA and y
 * have the same sign, so the two terms do not cancel: about 3 ulps. Every
 * output of an anchor's run shares expm1(yA), so the vector loop computes
 * it once for them. p(k) stays a function of k alone: rp_map_position,
 * the runs and the stream all take this same formula. */
#define ANCHOR 32
#define ANCHOR_STEP 0.004

static RPI_INLINE int ramp_anchored(const rp_map *map, const rpi_piece *pc)
{
    return fabs(pc->m * pc->scale * map->inv_c) * ANCHOR <= ANCHOR_STEP;
}

/* The anchor of output k and its t (negative: not on this piece). */
static RPI_INLINE double anchor_t(const rp_map *map, const rpi_piece *pc, double k,
                                  double *a_k)
{
    double A = floor(k * (1.0 / ANCHOR)) * ANCHOR;
    *a_k = A;
    return ((map->c == 1.0 ? A : A * map->inv_c) - pc->t0) * pc->scale;
}

/* expm1(y) from the anchor's eA = expm1(yA). */
static RPI_INLINE double expm1_from(double eA, double yA, double y)
{
    double u = y - yA;
    double q = 1.0 / 720.0;
    q = 1.0 / 120.0 + u * q;
    q = 1.0 / 24.0 + u * q;
    q = 1.0 / 6.0 + u * q;
    q = 0.5 + u * q;
    return eA + (eA + 1.0) * (u + u * u * q);
}

#endif
