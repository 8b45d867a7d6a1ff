/*
 * map_output.c - the time map of output mode (doc/DESIGN.md, "Output
 * mode"): the velocity curve is drawn over the OUTPUT timeline and the
 * position is its integral, p(t) = integral_0^t v (the paper's equation
 * 1). v = 0 holds a frame, v < 0 plays backwards; positions are clamped
 * into [0, N-1]. The output ends where p first reaches N-1, else at the
 * last breakpoint.
 *
 * On each piece (output times [ta, next ta)) v is a polynomial in u = t -
 * ta, and so is p: p = pa + u (q0 + u (q1 + u (q2 + u q3))), evaluated
 * from the piece's own start for every t, never stepped: the error does
 * not grow with t. A linear curve has q2 = q3 = 0; the smooth curve
 * (curve.c's Hermite cubic) fills them.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"

#define T_OUT_MAX 4.0e15 /* the longest output the length rule gives */

/* p and v on piece pc at u = t - ta. */
static inline double piece_p(const rpi_opiece *pc, double u)
{
    return pc->pa + u * (pc->q[0] + u * (pc->q[1] + u * (pc->q[2] + u * pc->q[3])));
}

static inline double piece_v(const rpi_opiece *pc, double u)
{
    return pc->w[0] + u * (pc->w[1] + u * (pc->w[2] + u * pc->w[3]));
}

/* The first u in [lo, hi] with p(u) = target on a piece; -1 if none. A
 * linear velocity makes p a quadratic (solved in the stable form); a cubic
 * one a quartic, bracketed on a grid fine enough that each cell holds at
 * most one crossing of p (v's 3 roots and 2 extrema split a piece into
 * at most 6 monotone parts) and bisected. */
static double first_root(const rpi_opiece *pc, double lo, double hi, double target)
{
    double d = piece_p(pc, lo) - target;
    if (d == 0.0)
        return lo;
    if (pc->q[2] == 0.0 && pc->q[3] == 0.0) {
        double a = pc->q[1], b = pc->q[0], best = -1.0, r[2], d0 = pc->pa - target;
        int i, nr = 0;
        if (a == 0.0) {
            if (b != 0.0)
                r[nr++] = -d0 / b;
        } else {
            double disc = b * b - 4.0 * a * d0, q;
            if (disc < 0.0)
                return -1.0;
            q = -0.5 * (b + copysign(sqrt(disc), b));
            r[nr++] = q / a;
            if (q != 0.0)
                r[nr++] = d0 / q;
        }
        for (i = 0; i < nr; i++)
            if (r[i] >= lo && r[i] <= hi && (best < 0.0 || r[i] < best))
                best = r[i];
        return best;
    }
    {
        const int parts = 64;
        double u0 = lo, f0 = d;
        int i, it;
        if (!isfinite(hi))
            return -1.0; /* the held tail is linear: not here */
        for (i = 1; i <= parts; i++) {
            double u1 = i == parts ? hi : lo + (hi - lo) * i / parts;
            double f1 = piece_p(pc, u1) - target;
            if (f1 == 0.0)
                return u1;
            if ((f0 < 0.0) != (f1 < 0.0)) {
                double a = u0, b = u1;
                for (it = 0; it < 200; it++) {
                    double mid = 0.5 * (a + b), fm;
                    if (mid <= a || mid >= b)
                        break;
                    fm = piece_p(pc, mid) - target;
                    if ((fm < 0.0) == (f0 < 0.0))
                        a = mid;
                    else
                        b = mid;
                }
                return b;
            }
            u0 = u1;
            f0 = f1;
        }
        return -1.0;
    }
}

/* The first output time t >= 0 where the unclamped p(t) equals target;
 * NaN if it never does. */
static double first_time(const rpi_opiece *pcs, size_t n, double target)
{
    size_t j;
    for (j = 0; j < n; j++) {
        double len = j + 1 < n ? pcs[j + 1].ta - pcs[j].ta : INFINITY;
        double u = first_root(&pcs[j], 0.0, len, target);
        if (u >= 0.0)
            return pcs[j].ta + u;
    }
    return NAN;
}

/* Whether the curve plays backwards anywhere from output time t on. */
static int turns_back_after(const rpi_opiece *pcs, size_t n, double t)
{
    size_t j;
    for (j = 0; j < n; j++) {
        double len = j + 1 < n ? pcs[j + 1].ta - pcs[j].ta : INFINITY;
        double from = t > pcs[j].ta ? t - pcs[j].ta : 0.0;
        if (from >= len)
            continue;
        if (piece_v(&pcs[j], from) < 0.0 ||
            (isfinite(len) ? piece_v(&pcs[j], len) : pcs[j].w[0]) < 0.0)
            return 1;
    }
    return 0;
}

/* Where a curve that plays on past its last breakpoint ends: the held
 * end velocity takes the position on to the first frame (backwards) or
 * to the last (forwards) from where the last breakpoint left it; NaN
 * where it holds there, or is there already. */
static double played_out(const rpi_opiece *pcs, size_t n, double last_point, long long N)
{
    const rpi_opiece *pc = &pcs[n - 1];
    double v = pc->w[0], p;
    if (pc->w[1] != 0.0 || pc->w[2] != 0.0 || pc->w[3] != 0.0 || v == 0.0)
        return NAN;
    p = piece_p(pc, last_point - pc->ta);
    if (v < 0.0 && p > 0.0)
        return last_point + p / -v;
    if (v > 0.0 && p < (double)(N - 1))
        return last_point + ((double)(N - 1) - p) / v;
    return NAN;
}

/* The output length for N input frames: frames 0 .. floor(T) where p
 * first reaches N-1 at T, unless the curve turns back after that; else
 * (and then) as far as the curve plays: past its last breakpoint, until
 * its held end velocity takes the position to the first frame (or, going
 * forwards, to the last), else up to the last breakpoint. */
static long long length_for(const rpi_opiece *pcs, size_t n, double last_point, long long N,
                            int *too_long)
{
    double T;
    *too_long = 0;
    if (N <= 0)
        return 0;
    T = first_time(pcs, n, (double)(N - 1));
    if (!isnan(T) && turns_back_after(pcs, n, T))
        T = NAN;   /* it reaches the end, and plays on backwards */
    if (isnan(T) && (T = played_out(pcs, n, last_point, N), !isnan(T)) && T < last_point)
        T = NAN;
    if (!isnan(T)) {
        if (!(T < T_OUT_MAX)) {
            *too_long = 1;
            return RP_ERR_VALUE;
        }
        return (long long)floor(T) + 1;
    }
    if (!(last_point < T_OUT_MAX)) {
        *too_long = 1;
        return RP_ERR_VALUE;
    }
    return last_point > 0 ? (long long)floor(last_point + 0.5) : 0;
}

/* 0, then every breakpoint time inside (0, end), then end if finite: the
 * cuts of output time into pieces. cut holds n + 2. */
static size_t cuts(const double *t, size_t n, double end, double *cut)
{
    size_t nc = 0, j;
    cut[nc++] = 0.0;
    for (j = 0; j < n; j++)
        if (t[j] > cut[nc - 1] && t[j] < end)
            cut[nc++] = t[j];
    if (isfinite(end) && end > cut[nc - 1])
        cut[nc++] = end;
    return nc;
}

/* One piece per stretch between breakpoints inside [0, inf), the curve
 * held before the first and after the last; p carried over from each
 * piece's end to the next's start; neighbours flat at one velocity merged
 * (v = 1 under any number of breakpoints is one piece: p(k) = k exactly). */
static int make_pieces(const rp_map_config *cfg, const double *t, const double *v, size_t n,
                       rpi_opiece **out, size_t *count)
{
    rpi_opiece *pcs = malloc((n + 2) * sizeof *pcs);
    size_t np = 0, j;
    double *cut = malloc((n + 2) * sizeof *cut);
    size_t nc;
    if (!pcs || !cut) {
        free(pcs);
        free(cut);
        return RP_ERR_NOMEM;
    }
    nc = cuts(t, n, INFINITY, cut);
    for (j = 0; j < nc; j++) {
        double a = cut[j], e = j + 1 < nc ? cut[j + 1] : INFINITY;
        rpi_opiece pc;
        memset(&pc, 0, sizeof pc);
        pc.ta = a;
        if (cfg->curve == RP_CURVE_SMOOTH && isfinite(e)) {
            rpi_smooth_coeffs(t, v, n, a, e, pc.w);
        } else {
            double va = rpi_v_after(t, v, n, a);
            double vb = isfinite(e) ? rpi_v_before(t, v, n, e) : va;
            pc.w[0] = va;
            pc.w[1] = isfinite(e) && vb != va ? (vb - va) / (e - a) : 0.0;
        }
        pc.q[0] = pc.w[0];
        pc.q[1] = pc.w[1] / 2.0;
        pc.q[2] = pc.w[2] / 3.0;
        pc.q[3] = pc.w[3] / 4.0;
        if (np > 0) {
            rpi_opiece *prev = &pcs[np - 1];
            pc.pa = piece_p(prev, a - prev->ta);
            if (prev->w[1] == 0.0 && prev->w[2] == 0.0 && prev->w[3] == 0.0 &&
                pc.w[1] == 0.0 && pc.w[2] == 0.0 && pc.w[3] == 0.0 && prev->w[0] == pc.w[0])
                continue;
        }
        pcs[np++] = pc;
    }
    free(cut);
    *out = pcs;
    *count = np;
    return RP_OK;
}

/* The region table of output mode: one region per piece of the curve in
 * output time, clipped to [0, M) (to the last breakpoint and one held
 * region after it when N is unknown). */
static int make_regions(const rpi_opiece *pcs, size_t np, const double *t, size_t n,
                        double end, rp_region **out, size_t *count)
{
    rp_region *rg = malloc((n + 2) * sizeof *rg);
    double *cut = malloc((n + 2) * sizeof *cut);
    size_t nc, nr = 0, j, hint = 0;
    if (!rg || !cut) {
        free(rg);
        free(cut);
        return RP_ERR_NOMEM;
    }
    nc = cuts(t, n, end, cut);
    for (j = 0; j + 1 < nc || (j + 1 == nc && !isfinite(end)); j++) {
        double a = cut[j], e = j + 1 < nc ? cut[j + 1] : INFINITY, pa, pe;
        rp_region *r = &rg[nr++];
        rpi_output_eval_raw(pcs, np, a, &hint, &pa, NULL);
        r->start = a;
        r->end = e;
        if (isfinite(e)) {
            rpi_output_eval_raw(pcs, np, e, &hint, &pe, NULL);
            r->frames_in = (long long)ceil(e) - (long long)ceil(a);
            r->delta_c = e - a;
            r->delta_n = pe - pa;
            r->delta_r = r->delta_n != 0.0 ? r->delta_c / r->delta_n : INFINITY;
            r->out_frames = e - a;
        } else {
            r->frames_in = -1;
            r->delta_c = r->delta_n = r->out_frames = INFINITY;
            r->delta_r = INFINITY;
        }
        r->out_source = r->out_paper = NAN;
    }
    free(cut);
    *out = rg;
    *count = nr;
    return RP_OK;
}

int rpi_output_build(rp_map *map, const double *t, const double *v, size_t n)
{
    rpi_opiece *pcs;
    size_t np;
    long long M = -1, N = map->config.frames;
    int too_long = 0, rc = make_pieces(&map->config, t, v, n, &pcs, &np);
    if (rc != RP_OK)
        return rc;
    if (N >= 0) {
        M = length_for(pcs, np, t[n - 1], N, &too_long);
        if (too_long) {
            free(pcs);
            return RP_ERR_VALUE;
        }
        if (map->config.rescale == RP_RESCALE_LENGTH)
            M = map->config.length;
    }
    map->warp_length = -1;
    return rpi_output_finish(map, pcs, np, t, n, M);
}

/* The largest |v| on a piece over [0, len): at its ends, and where a
 * quadratic v turns inside (warp keys' cubics). */
static double piece_v_max(const rpi_opiece *pc, double len)
{
    double vm = fabs(pc->w[0]);
    if (isfinite(len)) {
        double ve = fabs(piece_v(pc, len));
        vm = vm > ve ? vm : ve;
        if (pc->w[3] == 0.0 && pc->w[2] != 0.0) {
            double u = -pc->w[1] / (2.0 * pc->w[2]);
            if (u > 0 && u < len && fabs(piece_v(pc, u)) > vm)
                vm = fabs(piece_v(pc, u));
        }
    }
    return vm;
}

int rpi_output_finish(rp_map *map, rpi_opiece *pcs, size_t np, const double *t, size_t n,
                      long long M)
{
    rp_region *rg;
    size_t nr, j;
    int rc;
    double end = M >= 0 ? (double)M : INFINITY, h_max = 0.0;
    rc = make_regions(pcs, np, t, n, end, &rg, &nr);
    if (rc != RP_OK) {
        free(pcs);
        return rc;
    }
    for (j = 0; j < np; j++) {
        double vm = piece_v_max(&pcs[j], j + 1 < np ? pcs[j + 1].ta - pcs[j].ta : INFINITY);
        h_max = h_max > vm ? h_max : vm;
    }
    free(map->opieces);
    free(map->regions);
    map->opieces = pcs;
    map->n_opieces = np;
    map->regions = rg;
    map->n_regions = nr;
    map->c = map->inv_c = 1.0;
    map->length = M;
    map->h_max_curve = map->h_change_curve = h_max;
    map->h_min_curve = 0;   /* output mode may stop and turn back */
    map->lfo_depth = 0;
    rpi_lfo_widen(map);
    return RP_OK;
}

/* ---- evaluation ------------------------------------------------------ */

static size_t find_piece(const rpi_opiece *pcs, size_t n, double t, size_t hint)
{
    size_t lo = 0, hi = n;
    if (hint < n && pcs[hint].ta <= t && (hint + 1 == n || t < pcs[hint + 1].ta))
        return hint;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (pcs[mid].ta <= t)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

void rpi_output_eval_raw(const rpi_opiece *pcs, size_t n, double t, size_t *hint, double *p,
                         double *h)
{
    size_t j = find_piece(pcs, n, t, hint ? *hint : 0);
    const rpi_opiece *pc = &pcs[j];
    double u = t - pc->ta;
    if (hint)
        *hint = j;
    if (u < 0.0) { /* before 0: the first velocity, held */
        *p = pc->pa + u * pc->w[0];
        if (h)
            *h = pc->w[0];
        return;
    }
    *p = piece_p(pc, u);
    if (h)
        *h = piece_v(pc, u);
}

void rpi_output_eval(const rp_map *map, double t, size_t *hint, double *p, double *h)
{
    double hh;
    long long N = map->config.frames;
    rpi_output_eval_raw(map->opieces, map->n_opieces, t, hint, p, &hh);
    /* the LFO rides on the curve; the clamp is on what they make */
    if (map->lfo_depth > 0)
        rpi_lfo_at(map, t, p, &hh);
    /* clamped into the input; where it is held the kernel is narrow */
    if (*p < 0.0) {
        *p = 0.0;
        hh = 0.0;
    } else if (N > 0 && *p > (double)(N - 1)) {
        *p = (double)(N - 1);
        hh = 0.0;
    }
    if (h)
        *h = hh;
}

double rpi_output_tau(const rp_map *map, double s)
{
    return first_time(map->opieces, map->n_opieces, s);
}

long long rpi_output_length(const rp_map *map, long long frames)
{
    int too_long;
    if (frames == map->config.frames && map->length >= 0)
        return map->length;
    if (map->config.rescale == RP_RESCALE_LENGTH)
        return frames == 0 ? 0 : map->config.length;
    if (map->warp_length >= 0)   /* warp keys: the last key ends it */
        return frames == 0 ? 0 : map->warp_length;
    return length_for(map->opieces, map->n_opieces, map->last_point, frames, &too_long);
}

double rpi_output_velocity(const rp_map *map, double t)
{
    double p, h;
    rpi_output_eval_raw(map->opieces, map->n_opieces, t, NULL, &p, &h);
    return h;
}

size_t rpi_output_times(const rp_map *map, double s, double *times, size_t cap)
{
    const rpi_opiece *pcs = map->opieces;
    size_t n = map->n_opieces, j, found = 0;
    double end = map->length >= 0 ? (double)map->length : INFINITY, last = -INFINITY;
    for (j = 0; j < n && pcs[j].ta < end; j++) {
        const rpi_opiece *pc = &pcs[j];
        double len = j + 1 < n ? pcs[j + 1].ta - pc->ta : INFINITY, from = 0.0;
        int frozen = pc->q[0] == 0.0 && pc->q[1] == 0.0 && pc->q[2] == 0.0 && pc->q[3] == 0.0;
        /* every crossing on the piece: find one, go on just past it */
        while (from <= len) {
            double u = first_root(pc, from, len, s), t;
            if (u < 0.0)
                break;
            t = pc->ta + u;
            if (t >= end)
                break;
            if (t > last) {
                if (found < cap)
                    times[found] = t;
                found++;
                last = t;
            }
            if (frozen) /* a frozen stretch at s counts once, at its start */
                break;
            from = u + fmax(1e-9, fabs(u) * 1e-12);
        }
    }
    return found;
}
