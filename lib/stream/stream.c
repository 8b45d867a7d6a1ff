/*
 * stream.c - the streaming resampler (doc/DESIGN.md, "The stream").
 *
 * Output frame k is the normalized weighted sum
 *     y[k] = sum_i K((i - p) / w) x[i]  /  sum_i K((i - p) / w)
 * with p = p(k), w = max(1, h(k)), frames beyond the ends equal to the end
 * frames. The sum runs over i in ascending order, skipping zero weights,
 * in double accumulators that start at -0.0 (the additive identity, so a
 * single tap of weight 1 returns the sample bit for bit). That order is the
 * definition: every path below computes exactly it, so the output does not
 * depend on how the input and output are cut into blocks.
 *
 * Two ways to reach the same sum:
 *   gather   (w <= GATHER_W): once all frames an output needs are in the
 *            input window, compute it at once. The window holds a few
 *            kernel widths.
 *   scatter  (w > GATHER_W, strong compression): the output takes a slot
 *            when its first frame arrives; each arriving frame adds into
 *            the few slots it touches. No window h times the kernel wide.
 * Outputs leave in order; a slot queue holds those that are complete but
 * wait behind an earlier one.
 *
 * This file holds the state machine: the window, the slot queue, the
 * input side and process(); with stream_new.c (creation, the window's
 * size), the one place the stream's counters move. The generic path's sums (the reference) are in stream_sum.c, the
 * fast loops that compute almost every output in fast_core.h (the tent
 * and Keys) and fast_sinc_core.h, behind the kernel's descriptor. Kernels
 * with lanes sum in lanes (doc/DESIGN.md, "The canonical sum").
 * All memory is allocated in rp_stream_new; process never allocates.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"
#include "kernel.h"
#include "stream_impl.h"

/* ---- frames and taps ---------------------------------------------------- */

/* The last frame index an output may need: its last tap, clamped at the
 * end when the length is known. */
static inline long long need_upto(const rp_stream *st, long long hi)
{
    if (st->N >= 0 && hi > st->N - 1)
        return st->N - 1;
    return hi;
}

/* Whether the real frames from tap `lo` on are still in the window (the
 * margin guarantees it; a failure here is a bug, reported, not read). */
static inline int taps_present(const rp_stream *st, long long lo)
{
    return lo <= 0 || lo >= st->buf_first || (st->N >= 0 && lo >= st->N - 1);
}

/* Parameters of output k_act into st->nx. */
static void next_params(rp_stream *st)
{
    size_t j;
    double p, h, w;
    long long i0, r;
    if (st->nx_valid)
        return;
    if (st->k_act < st->pos.k0 || st->k_act >= st->pos.k0 + (long long)st->pos.n)
        pos_fill(st->map, &st->pos, st->k_act);
    j = (size_t)(st->k_act - st->pos.k0);
    p = st->pos.p[j];
    h = st->pos.h[j];
    w = h > 1.0 ? h : 1.0;
    i0 = (long long)floor(p);
    r = w == 1.0 ? st->r1 : (long long)ceil(st->support * w);
    st->nx.p = p;
    st->nx.w = w;
    st->nx.inv_w = w == 1.0 ? 1.0 : 1.0 / w;
    st->nx.lo = i0 - r;
    st->nx.hi = i0 + r + 1;
    st->nx.two = st->two && rpi_two_takes(st->two, w, pos_w_next(st->map, &st->pos, st->k_act));
    if (st->nx.two) {
        /* an output of the two stages reads the input frames of its filters'
         * blocks; the window keeps what a later output's filter may reach
         * back to */
        two_plan pl;
        rpi_two_plan(st->two, w, &pl);
        {
            long long lo;
            rpi_two_span(st->two, &pl, p, &lo, &st->nx.hi);
            st->nx.lo = i0 - rpi_two_reach(st->two);
        }
    }
    st->nx.next = st->nx.lo;
    st->nx_valid = 1;
}

enum { NEED_INPUT = 1, OUT_FULL = 2, ALL_OUT = 3 };

/* The fast loops made n outputs from k_act on: the counters follow. */
static void advance(rp_stream *st, size_t n)
{
    st->k_act += (long long)n;
    st->k_out += (long long)n;
}

/* Produce what can be produced now: NEED_INPUT, OUT_FULL, ALL_OUT or a
 * negative error. */
static int produce(rp_stream *st, void *out, size_t cap, size_t *made)
{
    for (;;) {
        slot *s;
        /* complete slots at the head leave in order */
        while (st->q_len > 0 && st->q[st->q_head].done) {
            if (*made == cap)
                return OUT_FULL;
            s = &st->q[st->q_head];
            rpi_put(st, out, *made, s->acc, s->wsum);
            (*made)++;
            st->k_out++;
            st->q_head = (st->q_head + 1) % st->q_cap;
            st->q_len--;
        }
        if (st->M >= 0 && st->k_out >= st->M)
            return ALL_OUT;
        if (st->k_act >= st->m_bound || st->n_recv == 0)
            return NEED_INPUT;
        if (st->q_len == 0 && !st->nx_valid) {
            rpi_loop loop = rpi_loop_pick(st, 0);
            if (loop) {
                size_t before = *made;
                st->nx_valid = 0;
                loop(st, &st->pos, out, cap, made);
                advance(st, *made - before);
            }
            if (st->M >= 0 && st->k_out >= st->M)
                return ALL_OUT;
            if (*made == cap)
                return OUT_FULL;
            if (st->k_act >= st->m_bound)
                continue;
        }
        next_params(st);
        if (!taps_present(st, st->nx.lo))
            return RP_ERR_INTERNAL;
        if (st->nx.inv_w * GATHER_W >= 1.0) {
            /* gather: wait for the last frame it needs */
            if (!st->ended && need_upto(st, st->nx.hi) >= st->n_recv)
                return NEED_INPUT;
            if (st->q_len == 0) {
                double wsum;
                if (*made == cap)
                    return OUT_FULL;
                rpi_gather(st, &st->nx, st->scratch, &wsum);
                rpi_put(st, out, *made, st->scratch, wsum);
                (*made)++;
                st->k_out++;
            } else {
                if (st->q_len == st->q_cap)
                    return NEED_INPUT;
                s = &st->q[(st->q_head + st->q_len) % st->q_cap];
                st->q_len++;
                s->p = st->nx.p;
                rpi_gather(st, &st->nx, s->acc, &s->wsum);
                s->done = 1;
            }
        } else {
            /* scatter: take a slot once its first frame is in */
            long long upto;
            if (st->q_len == st->q_cap)
                return NEED_INPUT;
            if (!st->ended && st->nx.lo > 0 && st->nx.lo >= st->n_recv)
                return NEED_INPUT;
            s = &st->q[(st->q_head + st->q_len) % st->q_cap];
            st->q_len++;
            s->p = st->nx.p;
            s->inv_w = st->nx.inv_w;
            s->lo = st->nx.lo;
            s->hi = st->nx.hi;
            rpi_slot_clear(st, s);
            upto = st->ended ? s->hi : (s->hi < st->n_recv - 1 ? s->hi : st->n_recv - 1);
            if (need_upto(st, s->hi) < st->n_recv)
                upto = s->hi; /* the rest is the held last frame */
            rpi_add_taps(st, s, s->lo, upto);
            s->next = upto + 1;
            s->done = s->next > s->hi;
        }
        st->k_act++;
        st->nx_valid = 0;
    }
}

/* Feed newly arrived frames (up to n_recv - 1) into the waiting slots. */
static void feed_slots(rp_stream *st)
{
    size_t j;
    for (j = 0; j < st->q_len; j++) {
        slot *s = &st->q[(st->q_head + j) % st->q_cap];
        long long upto;
        if (s->done)
            continue;
        upto = s->hi < st->n_recv - 1 ? s->hi : st->n_recv - 1;
        if (st->ended || need_upto(st, s->hi) < st->n_recv)
            upto = s->hi;
        if (upto >= s->next) {
            rpi_add_taps(st, s, s->next, upto);
            s->next = upto + 1;
        }
        s->done = s->next > s->hi;
    }
}

/* ---- the input side ---------------------------------------------------- */

/* Take up to n frames of input into the window. Returns frames taken or
 * a negative error. */
static long long take_input(rp_stream *st, const void *in, size_t n)
{
    long long keep_from, held, room, take;
    size_t c, ch = (size_t)st->ch;
    double *dst;

    /* the oldest frame a later output can need */
    if (st->k_act < st->m_bound || st->N < 0) {
        next_params(st);
        keep_from = st->nx.lo - st->margin;
    } else {
        keep_from = st->n_recv;
    }
    if (keep_from > st->n_recv - 1)
        keep_from = st->n_recv - 1;
    if (keep_from < st->buf_first)
        keep_from = st->buf_first;
    held = st->n_recv - st->buf_first;
    if (held + (long long)n > st->buf_cap && keep_from > st->buf_first) {
        long long drop = keep_from - st->buf_first;
        memmove(st->buf, st->buf + (size_t)drop * ch,
                (size_t)(held - drop) * ch * sizeof(double));
        st->buf_first = keep_from;
        held -= drop;
    }
    room = st->buf_cap - held;
    if (room <= 0)
        return RP_ERR_INTERNAL;
    take = (long long)n < room ? (long long)n : room;
    if (st->N >= 0 && st->n_recv + take > st->N)
        return RP_ERR_LENGTH;
    dst = st->buf + (size_t)held * ch;
    if (st->sample == RP_SAMPLE_FLOAT) {
        rpi_widen(st, dst, in, (size_t)take * ch);
    } else {
        rpi_take_doubles(dst, in, (size_t)take * ch);
    }
    if (st->n_recv == 0 && take > 0)
        memcpy(st->x0, dst, ch * sizeof(double));
    if (take > 0)
        for (c = 0; c < ch; c++)
            st->xlast[c] = dst[(size_t)(take - 1) * ch + c];
    st->n_recv += take;
    if (st->M < 0)
        st->m_bound = rpi_bound_of(st->map, st->n_recv);
    return take;
}

/* ---- direct reading ------------------------------------------------------
 *
 * Copying a float block into the double window cost about as much as the
 * sums with many channels, and with one or two it is where the input is
 * first read from memory, in a pass of its own. So when a float stream gets
 * a long block, only its head goes through the window (for the outputs that
 * straddle the old window and the block); the outputs whose frames all lie
 * in the block are computed from the block itself (the same sums: float to
 * double is exact); and then only the tail that later outputs can reach
 * back to is copied into the window. Every frame an output uses is consumed
 * by the same call. With one or two channels only the tent at w = 1 reads
 * in place: wider kernels and Keys read each frame several times and
 * measured faster from the double window. */

#define DIRECT_MIN 1024 /* blocks shorter than this just go through the window */

static int direct_ok(rp_stream *st, size_t frames)
{
    if (st->sample != RP_SAMPLE_FLOAT || st->ended || st->q_len > 0 ||
        frames < DIRECT_MIN + (size_t)st->direct_head ||
        (st->N >= 0 && st->n_recv + (long long)frames > st->N))
        return 0;
    if (!rpi_loop_reads_floats(st))
        return 0;
    if (st->ch > 2)
        return 1;
    /* one or two channels: the tent at w = 1 only (small_direct) */
    if (st->kern.d->family != RPI_FAMILY_TENT || (st->M >= 0 && st->k_act >= st->M))
        return 0;
    next_params(st);
    return st->nx.inv_w == 1.0;
}

/* The window after a direct run: cut to start at `keep` (the oldest frame a
 * later output can reach), then the block blk (whose frame 0 is g0) copied
 * in from where the window ends (or from keep, skipping frames nothing
 * needs) up to g_end or the window's capacity. Returns the frame where the
 * copy stopped: the new n_recv. */
static long long window_keep(rp_stream *st, const float *blk, long long g0, long long g_end,
                             long long keep)
{
    size_t ch = (size_t)st->ch;
    long long from, n;
    if (keep < st->buf_first)
        keep = st->buf_first;
    if (keep > g_end - 1)
        keep = g_end - 1; /* keep the last frame at least */
    if (keep < st->n_recv) {
        /* part of the window stays: move it to the front */
        memmove(st->buf, st->buf + (size_t)(keep - st->buf_first) * ch,
                (size_t)(st->n_recv - keep) * ch * sizeof(double));
    }
    st->buf_first = keep;
    from = st->n_recv > keep ? st->n_recv : keep;
    if (g_end > keep + st->buf_cap)
        g_end = keep + st->buf_cap;
    n = g_end - from;
    if (n > 0) {
        double *dst = st->buf + (size_t)(from - keep) * ch;
        const float *src = blk + (size_t)(from - g0) * ch;
        rpi_widen(st, dst, src, (size_t)n * ch);
    }
    return g_end;
}

static int direct(rp_stream *st, const float *blk, size_t frames, size_t *used, void *out,
                  size_t cap, size_t *made)
{
    size_t ch = (size_t)st->ch, c;
    long long g0, g_end, keep, got;
    src_view v;
    int r;
    /* the head through the window, and what it completes */
    got = take_input(st, blk, (size_t)st->direct_head);
    if (got < 0)
        return (int)got;
    *used += (size_t)got;
    feed_slots(st);
    r = produce(st, out, cap, made);
    if (r != NEED_INPUT || st->q_len > 0 || *made == cap || got != st->direct_head)
        return r < 0 ? r : RP_OK;
    /* the rest of the block in place */
    g0 = st->n_recv - got;
    v.base = (const char *)blk;
    v.first = g0;
    v.last = g0 + (long long)frames - 1;
    v.m_bound = st->M >= 0 ? st->M : rpi_bound_of(st->map, g0 + (long long)frames);
    st->nx_valid = 0;
    {
        size_t before = *made;
        rpi_fast_direct(st, &st->pos, out, cap, made, &v);
        advance(st, *made - before);
    }
    /* consume the block, keeping what later outputs can reach back to */
    if (st->k_act < v.m_bound || st->N < 0) {
        next_params(st);
        keep = st->nx.lo - st->margin;
    } else {
        keep = g0 + (long long)frames;
    }
    g_end = window_keep(st, blk, g0, g0 + (long long)frames, keep);
    if (g_end > st->n_recv) {
        for (c = 0; c < ch; c++)
            st->xlast[c] = (double)blk[(size_t)(g_end - 1 - g0) * ch + c];
        *used += (size_t)(g_end - st->n_recv);
        st->n_recv = g_end;
        if (st->M < 0)
            st->m_bound = rpi_bound_of(st->map, st->n_recv);
    }
    return RP_OK;
}

static int finish_input(rp_stream *st)
{
    if (st->N >= 0 && st->n_recv != st->N)
        return RP_ERR_LENGTH;
    if (rp_map_output_length(st->map, st->n_recv) < 0)
        return RP_ERR_VALUE;   /* 2^63 output frames and more */
    st->N = st->n_recv;
    st->M = rp_map_output_length(st->map, st->N);
    st->m_bound = st->M;
    rpi_ends_find(st);
    st->ended = 1;
    feed_slots(st);
    return RP_OK;
}

/* ---- process ------------------------------------------------------------ */

static int process_blocks(rp_stream *st, rp_sample type, const void *in, size_t in_frames,
                          size_t *used, void *out, size_t out_cap, size_t *made, int eoi)
{
    size_t ch;
    if (used)
        *used = 0;
    if (made)
        *made = 0;
    if (!st || !used || !made || (!in && in_frames > 0) || (!out && out_cap > 0))
        return RP_ERR_ARG;
    if (type != st->sample)
        return RP_ERR_TYPE;
    if (st->error != RP_OK)
        return st->error;
    if (st->ended && in_frames > 0)
        return st->error = RP_ERR_STATE;
    /* end of input, once said, stays said: a call that takes it back
     * (after one cut short by a full output) is out of order */
    if (st->eoi_said && !eoi)
        return st->error = RP_ERR_STATE;
    if (eoi)
        st->eoi_said = 1;
    ch = (size_t)st->ch;
    for (;;) {
        int r = produce(st, out, out_cap, made);
        if (r < 0)
            return st->error = r;
        if (r == ALL_OUT) {
            if (*used < in_frames || !st->ended) {
                /* the output is complete; the rest of the input must still
                 * be counted (and checked against N) */
                if (*used < in_frames) {
                    long long got = take_input(st, (const char *)in + *used * ch *
                                               (type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double)),
                                               in_frames - *used);
                    if (got < 0)
                        return st->error = (int)got;
                    *used += (size_t)got;
                    continue;
                }
                if (eoi) {
                    int rc = finish_input(st);
                    if (rc != RP_OK)
                        return st->error = rc;
                    continue;
                }
                return RP_OK;
            }
            return RP_END;
        }
        if (r == OUT_FULL)
            return RP_OK;
        /* NEED_INPUT */
        if (*used < in_frames && direct_ok(st, in_frames - *used)) {
            int rc = direct(st, (const float *)in + *used * ch, in_frames - *used, used, out,
                            out_cap, made);
            if (rc < 0)
                return st->error = rc;
            continue;
        }
        if (*used < in_frames) {
            long long got = take_input(st, (const char *)in + *used * ch *
                                       (type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double)),
                                       in_frames - *used);
            if (got < 0)
                return st->error = (int)got;
            *used += (size_t)got;
            feed_slots(st);
            continue;
        }
        if (eoi && !st->ended) {
            int rc = finish_input(st);
            if (rc != RP_OK)
                return st->error = rc;
            continue;
        }
        if (st->ended)
            return RP_ERR_INTERNAL; /* nothing left to wait for */
        return RP_OK;
    }
}

/* process_blocks, then the held end over what it made (stream_ends.c) */
static int process(rp_stream *st, rp_sample type, const void *in, size_t in_frames,
                   size_t *used, void *out, size_t out_cap, size_t *made, int eoi)
{
    int rc = process_blocks(st, type, in, in_frames, used, out, out_cap, made, eoi);
    if (st && made && *made > 0)
        rpi_ends_apply(st, out, st->k_out - (long long)*made, *made);
    return rc;
}

int rp_stream_process(rp_stream *st, const float *in, size_t in_frames, size_t *used,
                      float *out, size_t out_capacity, size_t *made, int end_of_input)
{
    return process(st, RP_SAMPLE_FLOAT, in, in_frames, used, out, out_capacity, made,
                   end_of_input);
}

int rp_stream_process_double(rp_stream *st, const double *in, size_t in_frames,
                             size_t *used, double *out, size_t out_capacity,
                             size_t *made, int end_of_input)
{
    return process(st, RP_SAMPLE_DOUBLE, in, in_frames, used, out, out_capacity, made,
                   end_of_input);
}
