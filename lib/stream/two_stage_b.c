/*
 * two_stage_b.c - stage B of the two stages and the stream's loop over
 * them (doc/DESIGN.md, "Two stages"; two_stage.c has the whole picture):
 * an output read from z at its exact place through the kernel's short
 * table, a blend of two filters, and rpi_two_run, which takes the sum
 * over K where the ramp is too steep for the stages.
 */
#include <math.h>
#include <string.h>

#include "simd.h"
#include "time_map.h"
#include "two_stage_impl.h"

/* ---- stage B ------------------------------------------------------------ */

/* Stage B's cell of the fraction of zpos: the coefficients, u, and
 * 1 / the weights' sum. */
static const double *b_cell(const kernel *k, double zpos, long long j0, double *u, double *inv)
{
    const size_t T = (size_t)k->btaps;
    double v = (zpos - (double)j0) * k->bscale;
    int cl = (int)v;
    const double *bs = k->bsum + (size_t)cl * 4;
    *u = v - (double)cl;
    *inv = 1.0 / (bs[0] + *u * (bs[1] + *u * (bs[2] + *u * bs[3])));
    return k->btab + (size_t)cl * 4 * T;
}

/* The rows of z from m0 on, T of them, where one held block has them all. */
static const double *held_rows(const filt *s, long long m0, size_t T, size_t ch)
{
    int i;
    for (i = 0; i < 2; i++) {
        long long base;
        if (s->blk[i] == NO_BLOCK) /* an empty slot: its index times lz overflows */
            continue;
        base = s->blk[i] * s->g.lz;
        if (m0 >= base && m0 + (long long)T <= base + s->g.lz)
            return s->z[i] + (size_t)(m0 - base) * ch;
    }
    return NULL;
}

/* The output at p from slot s into y (ch values). */
static void stage_b(const rp_stream *st, filt *s, double p, double *y)
{
    rpi_two *t = st->two;
    const kernel *k = t->k;
    const size_t T = (size_t)k->btaps, ch = (size_t)t->ch;
    const geo *g = &s->g;
    double zpos = p * (double)g->up / (double)g->dec, u, inv;
    long long j0 = (long long)floor(zpos), m0 = j0 - t->d->b_half + 1, b0, b1;
    const double *cell = b_cell(k, zpos, j0, &u, &inv), *rows;
    size_t i;
    /* most outputs read inside a block already made */
    rows = held_rows(s, m0, T, ch);
    if (!rows) {
        b0 = block_of(g, m0);
        b1 = block_of(g, m0 + (long long)T - 1);
        if (b0 == b1) {
            rows = rpi_two_block(st, s, b0, NO_BLOCK) + (size_t)(m0 - b0 * g->lz) * ch;
        } else {
            /* the taps straddle two blocks: their rows side by side */
            const double *z0 = rpi_two_block(st, s, b0, NO_BLOCK), *z1 = rpi_two_block(st, s, b1, b0);
            for (i = 0; i < T; i++) {
                long long m = m0 + (long long)i;
                const double *src = m < b1 * g->lz ? z0 + (size_t)(m - b0 * g->lz) * ch
                                                   : z1 + (size_t)(m - b1 * g->lz) * ch;
                memcpy(t->rows + i * ch, src, ch * sizeof(double));
            }
            rows = t->rows;
        }
    }
    rpi_simd_row(st->simd)->two_b(cell, T, u, rows, ch, inv, y);
}

void rpi_two_output(const rp_stream *st, const two_plan *pl, double p, double *y)
{
    rpi_two *t = st->two;
    filt *s0 = rpi_two_slot_of(st, pl->w[0], NULL);
    size_t c;
    stage_b(st, s0, p, y);
    if (pl->n == 2 && pl->alpha > 0.0) {
        filt *s1 = rpi_two_slot_of(st, pl->w[1], s0);
        double *y1 = st->scratch == y ? st->lane_acc : st->scratch;
        stage_b(st, s1, p, y1);
        for (c = 0; c < (size_t)t->ch; c++)
            y[c] += pl->alpha * (y1[c] - y[c]);
    }
}

/* ---- the loop ----------------------------------------------------------- */

/* Whether the input frames lo .. hi an output reads are there: before 0
 * and from N-1 on held (once N-1 is in), the rest in the window. */
static int frames_there(const rp_stream *st, long long lo, long long hi)
{
    long long a = lo < 1 ? 1 : lo;
    long long e = st->N >= 0 && hi > st->N - 2 ? st->N - 2 : hi;
    if ((st->N >= 0 && hi > st->N - 1 ? st->N - 1 : hi) >= st->n_recv)
        return 0;
    return !(a <= e && a < st->buf_first);
}

void rpi_two_run(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    rpi_two *t = st->two;
    const kernel *kn = t->k;
    const size_t T = (size_t)kn->btaps, ch = (size_t)t->ch;
    const int half = t->d->b_half, is_float = st->sample == RP_SAMPLE_FLOAT;
    void (*sum)(const double *, size_t, double, const double *, size_t, double, double *) =
        rpi_simd_row(st->simd)->two_b;
    long long k = st->k_act;
    double last_w = -1.0, r = 0.0;
    two_plan pl = { 0, { 0.0, 0.0 }, 0.0 };
    filt *one = NULL;   /* the slot of a plan of one filter */
    double *y = st->scratch;
    while (*made < cap && k < st->m_bound && (st->M < 0 || k < st->M)) {
        size_t j, c;
        double p, h, w;
        const double *rows = NULL;
        if (k < pos->k0 || k >= pos->k0 + (long long)pos->n)
            pos_fill(st->map, pos, k);
        j = (size_t)(k - pos->k0);
        p = pos->p[j];
        h = pos->h[j];
        w = h > 1.0 ? h : 1.0;
        if (!rpi_two_takes(t, w, pos_w_next(st->map, pos, k))) {
            /* the sum over K, gathered as the stream gathers it (wider
             * outputs the generic path's) */
            slot s;
            long long i0 = (long long)floor(p), rr;
            double wsum;
            if (!(w <= t->w_top))
                return;
            rr = w == 1.0 ? st->r1 : (long long)ceil(st->support * w);
            s.p = p;
            s.w = w;
            s.inv_w = w == 1.0 ? 1.0 : 1.0 / w;
            s.lo = i0 - rr;
            s.hi = i0 + rr + 1;
            s.two = 0;
            if (!frames_there(st, s.lo, s.hi))
                return;
            rpi_gather(st, &s, y, &wsum);
            rpi_put(st, out, *made, y, wsum);
            (*made)++;
            k++;
            continue;
        }
        if (w != last_w) {
            rpi_two_plan(t, w, &pl);
            last_w = w;
            one = NULL;
            if (pl.n == 1 || (pl.n == 2 && pl.alpha == 0.0)) {
                one = rpi_two_slot_of(st, pl.w[0], NULL);
                r = (double)one->g.up / (double)one->g.dec;
            }
        }
        if (one) {
            /* one filter whose held block has the taps: no window to ask */
            double zpos = p * r;
            long long j0 = (long long)floor(zpos);
            rows = held_rows(one, j0 - half + 1, T, ch);
            if (rows) {
                double u, inv;
                const double *cell = b_cell(kn, zpos, j0, &u, &inv);
                sum(cell, T, u, rows, ch, inv, y);
            }
        }
        if (!rows) {
            long long lo, hi;
            rpi_two_span(t, &pl, p, &lo, &hi);
            if (!frames_there(st, lo, hi))
                return;
            rpi_two_output(st, &pl, p, y);
            if (one && one->w != pl.w[0])
                one = NULL;   /* not expected: its slot was taken */
        }
        /* rpi_put with a weight sum of 1: the same bytes */
        if (is_float) {
            float *o = (float *)out + *made * ch;
            for (c = 0; c < ch; c++)
                o[c] = rpi_to_float(y[c]);
        } else {
            memcpy((double *)out + *made * ch, y, ch * sizeof(double));
        }
        (*made)++;
        k++;
    }
}
