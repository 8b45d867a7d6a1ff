/*
 * map_eval.c - evaluating the time map (doc/DESIGN.md, "The time map"):
 * p(k) and h(k) for runs of output frames, a piece at a time (flat pieces
 * in a branch-free loop, ramps with expm1.h's vector expm1 from an anchor
 * every 32 outputs), and the map's answers at single points. The pieces
 * are made by map.c.
 *
 * Positions are computed from the piece's own start for each k, never by
 * stepping from the previous frame: the error does not grow with k.
 */
#include <limits.h>
#include <math.h>
#include <stddef.h>

#include "expm1.h"
#include "time_map.h"
#include "map_ramp.h"

/* ---- evaluation ----------------------------------------------------- */

static size_t find_output(const rp_map *map, double kk, size_t hint)
{
    const rpi_piece *pcs = map->pieces;
    size_t n = map->n_pieces, lo, hi;
    if (hint >= n)
        hint = 0;
    /* the common case: the same piece as last time, or the next one */
    if (pcs[hint].t0 <= kk && (hint + 1 == n || kk < pcs[hint + 1].t0))
        return hint;
    if (hint + 1 < n && pcs[hint + 1].t0 <= kk &&
        (hint + 2 == n || kk < pcs[hint + 2].t0))
        return hint + 1;
    lo = 0;
    hi = n;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (pcs[mid].t0 <= kk)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* The distance d(t) of output k on ramp pc (t >= 0, m != 0). */
static double ramp_distance(const rp_map *map, const rpi_piece *pc, double k, double t)
{
    double y = pc->m * t, A, tA;
    if (fabs(y) <= RPI_EXPM1_MAX && ramp_anchored(map, pc) &&
        (tA = anchor_t(map, pc, k, &A)) >= 0) {
        double yA = pc->m * tA, ex = expm1_from(rpi_expm1_core(yA), yA, y);
        double e = fabs(y) < 1e-300 ? 1.0 : ex / y;
        return pc->va * t * e;
    }
    return rpi_seg_distance(pc->va, pc->m, t);
}

static void eval_at(const rp_map *map, double k, size_t *hint, double *p, double *h)
{
    double kk, t, d;
    size_t j;
    const rpi_piece *pc;
    if (map->config.mode == RP_MODE_OUTPUT) {
        rpi_output_eval(map, k, hint, p, h);   /* with the LFO, before the clamp */
        return;
    }
    kk = map->c == 1.0 ? k : k * map->inv_c;
    j = find_output(map, kk, hint ? *hint : 0);
    pc = &map->pieces[j];
    t = (kk - pc->t0) * pc->scale;
    if (pc->nk) {
        d = rpi_cubic_distance(pc, map->stab, t);
    } else {
        d = t >= 0 && pc->m != 0.0 ? ramp_distance(map, pc, k, t) : pc->va * t;
    }
    if (hint)
        *hint = j;
    *p = pc->a + d;
    if (h)
        *h = rpi_piece_v(pc, d) * pc->scale * map->inv_c;
    if (map->lfo_depth > 0)
        rpi_lfo_at(map, k, p, h);
    /* keep-ends: the last output frame is the last input frame, exactly */
    if (map->config.rescale == RP_RESCALE_KEEP_ENDS && map->length > 1 &&
        k == (double)(map->length - 1))
        *p = (double)(map->config.frames - 1);
}

/* eval_at for the integers first .. first+count-1, each value the same as
 * eval_at gives (the same expressions, the piece lookup hoisted): p stays a
 * pure function of k, whatever runs it is computed in. */
/* How many of the outputs first + i .. first + count - 1, from i on, fall
 * before hi_t (in the same piece as output first + i). The scaled times
 * grow with k, so a binary search on the exact test suffices. */
static size_t run_length(const rp_map *map, long long first, size_t i, size_t count,
                         double hi_t)
{
    size_t lo = i + 1, hi = count; /* output i is in the piece */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        double k = (double)(first + (long long)mid);
        double kk = map->c == 1.0 ? k : k * map->inv_c;
        if (kk < hi_t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo - i;
}

/* One piece's run through the copy of the map's loops for the map's
 * instruction set (map_loops_core.h); all give the same values. */
static void eval_piece(const rp_map *map, const rpi_piece *pc, long long first, int n,
                       double *p, double *h, int ramp)
{
    const rpi_simd_ops *row = rpi_simd_row(map->simd);
    (ramp ? row->map_ramp : row->map_flat)(map, pc, first, n, p, h);
}


/* Whether the ramp loop may take outputs first .. last of piece pc. */
static int ramp_fits(const rp_map *map, const rpi_piece *pc, long long first, long long last)
{
    double k0 = (double)first, k1 = (double)last;
    double t0 = ((map->c == 1.0 ? k0 : k0 * map->inv_c) - pc->t0) * pc->scale;
    double t1 = ((map->c == 1.0 ? k1 : k1 * map->inv_c) - pc->t0) * pc->scale;
    return t0 >= 0 && fabs(pc->m * t0) <= RPI_EXPM1_MAX && fabs(pc->m * t1) <= RPI_EXPM1_MAX;
}

/* One output on any piece: the defining formulas. */
static void eval_one(const rp_map *map, const rpi_piece *pc, long long k_int, double *p,
                     double *h)
{
    double k = (double)k_int;
    double kk = map->c == 1.0 ? k : k * map->inv_c;
    double t = (kk - pc->t0) * pc->scale;
    /* on a flat piece the distance is va * t * 1.0: the same value */
    double d = pc->nk ? rpi_cubic_distance(pc, map->stab, t)
               : t >= 0 && pc->m != 0.0 ? ramp_distance(map, pc, k, t) : pc->va * t;
    *p = pc->a + d;
    *h = rpi_piece_v(pc, d) * pc->scale * map->inv_c;
}

#define RUN_EXACT_K 9007199254740992LL /* 2^53: (double)first + q is exact below */

void rpi_map_eval_run(const rp_map *map, long long first, size_t count, size_t *hint,
                      double *p, double *h)
{
    size_t i = 0, j = *hint < map->n_pieces ? *hint : 0;
    long long keep_last = map->config.rescale == RP_RESCALE_KEEP_ENDS && map->length > 1
                              ? map->length - 1 : -1;
    if (map->config.mode == RP_MODE_OUTPUT) {
        /* a polynomial per piece: nothing to hoist but the lookup */
        for (i = 0; i < count; i++)
            rpi_output_eval(map, (double)(first + (long long)i), hint, p + i, h + i);
        return;
    }
    while (i < count) {
        double k = (double)(first + (long long)i);
        double kk = map->c == 1.0 ? k : k * map->inv_c;
        const rpi_piece *pc;
        double hi_t;
        size_t n, q;
        j = find_output(map, kk, j);
        pc = &map->pieces[j];
        hi_t = j + 1 < map->n_pieces ? map->pieces[j + 1].t0 : INFINITY;
        n = run_length(map, first, i, count, hi_t);
        if (pc->nk) {
            for (q = i; q < i + n; q++)
                eval_one(map, pc, first + (long long)q, p + q, h + q);
        } else if (pc->m == 0.0 && first + (long long)(i + n) < RUN_EXACT_K && n <= 65536) {
            eval_piece(map, pc, first + (long long)i, (int)n, p + i, h + i, 0);
        } else if (first + (long long)(i + n) < RUN_EXACT_K && n <= 65536 &&
                   ramp_fits(map, pc, first + (long long)i, first + (long long)(i + n) - 1)) {
            eval_piece(map, pc, first + (long long)i, (int)n, p + i, h + i, 1);
        } else {
            for (q = i; q < i + n; q++)
                eval_one(map, pc, first + (long long)q, p + q, h + q);
        }
        i += n;
    }
    if (map->lfo_depth > 0)
        rpi_lfo_run(map, first, count, p, h);
    if (keep_last >= first && keep_last - first < (long long)count)
        p[keep_last - first] = (double)(map->config.frames - 1);
    *hint = j;
}

/* Add h to the first n values of out (cap of them) unless it is there. */
static size_t add_distinct(double *out, size_t n, size_t cap, double h)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (out[i] == h)
            return n;
    if (n < cap)
        out[n++] = h;
    return n;
}

size_t rpi_map_flat_steps(const rp_map *map, double h_lo, double h_hi, double *out, size_t cap)
{
    size_t j, n = 0;
    if (map->lfo_depth > 0)
        return 0;   /* an LFO changes the step at every output */
    if (map->config.mode == RP_MODE_OUTPUT) {
        for (j = 0; j < map->n_opieces; j++) {
            const rpi_opiece *pc = &map->opieces[j];
            double h = fabs(pc->w[0]); /* the renderer's width: |h| */
            if (pc->w[1] == 0.0 && pc->w[2] == 0.0 && pc->w[3] == 0.0 && h > h_lo && h <= h_hi)
                n = add_distinct(out, n, cap, h);
        }
    } else {
        for (j = 0; j < map->n_pieces; j++) {
            const rpi_piece *pc = &map->pieces[j];
            /* eval_one's h on a flat piece: v = va at every distance */
            double h = rpi_piece_v(pc, 0.0) * pc->scale * map->inv_c;
            if (pc->m == 0.0 && !pc->nk && h > h_lo && h <= h_hi)
                n = add_distinct(out, n, cap, h);
        }
    }
    return n;
}

double rp_map_position(const rp_map *map, double k)
{
    double p;
    if (!map)
        return NAN;
    eval_at(map, k, NULL, &p, NULL);
    return p;
}

double rp_map_step(const rp_map *map, double k)
{
    double p, h;
    if (!map)
        return NAN;
    eval_at(map, k, NULL, &p, &h);
    return h;
}

void rp_map_positions(const rp_map *map, long long first, size_t count,
                      double *p, double *h)
{
    size_t i, hint = 0;
    double hh[64];
    if (!map || !p)
        return;
    for (i = 0; i < count; i += 64) {
        size_t n = count - i < 64 ? count - i : 64;
        rpi_map_eval_run(map, first + (long long)i, n, &hint, p + i, hh);
        if (h)
            memcpy(h + i, hh, n * sizeof *hh);
    }
}

double rp_map_tau(const rp_map *map, double s)
{
    if (!map)
        return NAN;
    if (map->config.mode == RP_MODE_OUTPUT)
        return rpi_output_tau(map, s);
    return rpi_map_tau0(map->pieces, map->n_pieces, map->stab, s) * map->c;
}

double rp_map_velocity(const rp_map *map, double s)
{
    size_t lo = 0, hi;
    const rpi_piece *pc;
    if (!map)
        return NAN;
    if (map->config.mode == RP_MODE_OUTPUT)
        return rpi_output_velocity(map, s);
    hi = map->n_pieces;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (map->pieces[mid].a <= s)
            lo = mid;
        else
            hi = mid;
    }
    pc = &map->pieces[lo];
    if (s < pc->a)
        return pc->va;
    return rpi_piece_v(pc, s - pc->a);
}

/* floor(T + 1/2) as a count of frames, or RP_ERR_VALUE where it does not
 * fit a long long (converting it would be undefined behaviour). */
static long long rounded_frames(double T)
{
    double m = floor(T + 0.5);
    if (!(m >= 0.0 && m < ldexp(1.0, 63) - 1024.0))
        return m < 0.0 ? 0 : RP_ERR_VALUE;
    return (long long)m;
}

long long rp_map_output_length(const rp_map *map, long long frames)
{
    double T;
    long long M;
    if (!map || frames < 0)
        return -1;
    if (frames == 0)
        return 0;
    if (map->config.mode == RP_MODE_OUTPUT)
        return rpi_output_length(map, frames);
    if (frames == map->config.frames && map->length >= 0)
        return map->length;
    if (map->config.rescale == RP_RESCALE_KEEP_ENDS) {
        T = rpi_map_tau0(map->pieces, map->n_pieces, map->stab, (double)(frames - 1)) * map->c;
        M = rounded_frames(T);
        return M < 0 ? M : M + 1;
    }
    T = rpi_map_tau0(map->pieces, map->n_pieces, map->stab, (double)frames) * map->c;
    return rounded_frames(T);
}

long long rpi_bound_of(const rp_map *map, long long n)
{
    long long M = rp_map_output_length(map, n);
    return M == RP_ERR_VALUE ? LLONG_MAX : M;
}

double rp_map_scale(const rp_map *map)
{
    return map ? map->c : NAN;
}

size_t rp_map_breakpoints(const rp_map *map, double *times, double *velocity, size_t cap)
{
    size_t i;
    if (!map)
        return 0;
    for (i = 0; i < map->n_bp && i < cap; i++) {
        if (times)
            times[i] = map->bp[i];
        if (velocity)
            velocity[i] = map->bp[map->n_bp + i];
    }
    return map->n_bp;
}

double rp_map_last_breakpoint(const rp_map *map)
{
    return map ? map->last_point : NAN;
}

size_t rp_map_region_count(const rp_map *map)
{
    return map ? map->n_regions : 0;
}

int rp_map_region(const rp_map *map, size_t index, rp_region *region)
{
    if (!map || !region || index >= map->n_regions)
        return RP_ERR_ARG;
    *region = map->regions[index];
    return RP_OK;
}
