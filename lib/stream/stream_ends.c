/*
 * stream_ends.c - the outputs at and past the input's ends (doc/DESIGN.md,
 * "The ends"): an output whose position is at or before the first frame
 * is that frame, and one at or past the last frame N-1 is the last frame,
 * bit for bit, not a sum over frames repeated beyond the end (which for
 * Keys and the sincs extrapolates, on an unwrapped angle wraps back, and
 * for any kernel whose weights are not exactly 0 at the integers rounds).
 * So a clip's first and last poses are kept by every kernel.
 *
 * A stream's positions rise with k (source and paper mode), so the outputs
 * held are a head, up to the first k whose position passes 0, and a tail,
 * from the first k whose position reaches N-1: found once N is known, by
 * bisection on the same positions the sums use. An output-mode map may
 * turn (only the renderer takes one); its positions are looked at one by
 * one where they come near an end. Each output
 * is overwritten after it is made, whatever path made it: the rule
 * depends on k alone, so the bytes do not depend on the
 * blocks, on whether N was known from the start or only at the end of a
 * pipe, or on the renderer against the stream. An output at N-1 or past
 * it needs frame N-1, so no stream makes one before it has the last frame.
 */
#include <math.h>
#include <string.h>

#include "stream_impl.h"

static double position(const rp_map *map, long long k)
{
    return rp_map_position(map, (double)k);
}

/* The first k in [lo, hi] with position(k) >= at (strict: > at), on
 * positions that do not fall; hi + 1 if none. */
static long long first_reaching(const rp_map *map, long long lo, long long hi, double at,
                                int strict)
{
    hi++;
    while (lo < hi) {
        long long mid = lo + (hi - lo) / 2;
        double p = position(map, mid);
        if (strict ? p > at : p >= at)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* The head does not wait for N: a pipe's first outputs leave before its
 * end (and the positions of a map without a rescale do not depend on N).
 * The tail waits: no output at N-1 leaves before N is known. */
void rpi_ends_find(rp_stream *st)
{
    long long hi = 1;
    st->head_to = 0;
    st->hold_from = -1;   /* unknown until N and M are */
    if (st->map->config.mode == RP_MODE_OUTPUT) {
        if (st->N >= 0 && st->M >= 0)
            st->hold_from = st->M;   /* one by one, in rpi_ends_apply */
        return;
    }
    while (hi < ((long long)1 << 62) && !(position(st->map, hi) > 0.0))
        hi *= 2;
    st->head_to = first_reaching(st->map, 0, hi, 0.0, 1);
    if (st->N < 0 || st->M < 0)
        return;
    if (st->head_to > st->M)
        st->head_to = st->M;
    st->hold_from = st->M == 0 ? 0 : first_reaching(st->map, st->head_to, st->M - 1,
                                                   (double)(st->N - 1), 0);
}

static void put_frame(const rp_stream *st, void *out, size_t i, const double *frame)
{
    size_t c, ch = (size_t)st->ch;
    if (st->sample == RP_SAMPLE_FLOAT) {
        float *o = (float *)out + i * ch;
        for (c = 0; c < ch; c++)
            o[c] = (float)frame[c];
    } else {
        memcpy((double *)out + i * ch, frame, ch * sizeof(double));
    }
}

void rpi_ends_apply(const rp_stream *st, void *out, long long first, size_t n)
{
    size_t i;
    double last = (double)(st->N - 1);
    if (n == 0)
        return;
    if (st->map->config.mode == RP_MODE_OUTPUT) {
        if (st->hold_from < 0)
            return;
        /* a position d frames inside the input cannot reach an end within
         * d / h_max outputs (h_max bounds |p'|, the LFO's depth included;
         * the clamp only slows p): those are skipped, so that the map is
         * evaluated again only near the ends, not once an output */
        double H = st->map->h_max * (1 + 1e-9) + 1e-12;
        size_t hint = 0;
        for (i = 0; i < n; i++) {
            double p, h, d;
            rpi_map_eval_run(st->map, first + (long long)i, 1, &hint, &p, &h);
            if (p <= 0.0)
                put_frame(st, out, i, st->x0);
            else if (p >= last)
                put_frame(st, out, i, st->xlast);
            d = p < last - p ? p : last - p;
            if (d > H && d / H < (double)n)
                i += (size_t)ceil(d / H) - 1;
            else if (d > H)
                break;
        }
        return;
    }
    for (i = 0; i < n && first + (long long)i < st->head_to; i++)
        put_frame(st, out, i, st->x0);
    if (st->hold_from < 0)
        return;
    i = first >= st->hold_from ? 0 : (size_t)(st->hold_from - first);
    for (; i < n; i++)
        put_frame(st, out, i, st->xlast);
}
