/*
 * map_loops_core.h - the map's loops over runs of outputs on one piece,
 * one source compiled once per instruction set (doc/DESIGN.md, "Fast
 * paths"): map_loops_plain.c and map_loops_avx2.c define RPI_ISA and include
 * it; simd.c's table gives the AVX-512 level the AVX2 copy. map_eval.c
 * takes the copy of the map's level (rpi_map_use_simd).
 */
#include <math.h>

#include "expm1.h"
#include "time_map.h"
#include "map_ramp.h"

/* this copy's entry points: rpi_map_flat_avx2 and so on (simd.h) */
#define MAP_NAME(x) RPI_ISA_NAME(rpi_map_##x)

/* Outputs first .. first + n - 1 on one flat piece: p = a + va t, h fixed
 * (on a flat piece m d is +-0 and va + m d is va). Written without calls
 * or branches so that it vectorizes: this runs once per output. k is
 * formed as (double)first + q, which equals (double)(first + q) below 2^53
 * (the caller checks). */
void MAP_NAME(flat)(const rp_map *map, const rpi_piece *pc, long long first,
                                 int n, double *p, double *h)
{
    const double kf = (double)first, a = pc->a, va = pc->va, t0 = pc->t0;
    const double scale = pc->scale, inv_c = map->inv_c;
    const double hv = pc->va * pc->scale * map->inv_c;
    int q;
    if (map->c == 1.0) {
        for (q = 0; q < n; q++)
            p[q] = a + va * (((kf + (double)q) - t0) * scale);
    } else {
        for (q = 0; q < n; q++)
            p[q] = a + va * (((kf + (double)q) * inv_c - t0) * scale);
    }
    for (q = 0; q < n; q++)
        h[q] = hv;
}

/* Outputs first .. first + n - 1 on a ramp, t >= 0 and |m t| within
 * RPI_EXPM1_MAX throughout (the caller checks both ends; t and m t are
 * monotone): rpi_seg_distance and the step, inlined into a loop without
 * calls, which vectorizes. The same operations as eval_one. */
void MAP_NAME(ramp)(const rp_map *map, const rpi_piece *pc, long long first,
                                 int n, double *p, double *h)
{
    const double kf = (double)first, a = pc->a, va = pc->va, m = pc->m, t0 = pc->t0;
    const double scale = pc->scale, inv_c = map->inv_c, c = map->c;
    const int anchored = ramp_anchored(map, pc);
    int q = 0;
    while (q < n) {
        /* the outputs up to the next anchor share this one's eA */
        double A, tA = anchor_t(map, pc, kf + (double)q, &A), yA = m * tA, eA;
        int end = (int)(A + ANCHOR - kf), r;
        if (end > n)
            end = n;
        if (anchored && tA >= 0) {
            eA = rpi_expm1_core(yA);
            for (r = q; r < end; r++) {
                double k = kf + (double)r;
                double kk = c == 1.0 ? k : k * inv_c;
                double t = (kk - t0) * scale, y = m * t;
                double e = fabs(y) < 1e-300 ? 1.0 : expm1_from(eA, yA, y) / y;
                double d = va * t * e;
                p[r] = a + d;
                h[r] = (va + m * d) * scale * inv_c;
            }
        } else {
            for (r = q; r < end; r++) {
                double k = kf + (double)r;
                double kk = c == 1.0 ? k : k * inv_c;
                double t = (kk - t0) * scale, y = m * t;
                double e = fabs(y) < 1e-300 ? 1.0 : rpi_expm1_core(y) / y;
                double d = va * t * e;
                p[r] = a + d;
                h[r] = (va + m * d) * scale * inv_c;
            }
        }
        q = end;
    }
}

