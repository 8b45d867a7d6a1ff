/*
 * render.c - the pull renderer (doc/DESIGN.md, "The pull renderer"): the
 * outputs of any map in order, each from the input frames its kernel
 * covers, read through the host's callback wherever they are. An
 * output-mode map that freezes or plays backwards needs the input out of
 * order; the forward stream cannot give that, this can, with memory
 * bounded by the kernel, not the clip.
 *
 * Each output is the stream's canonical sum (stream_sum.c) over the same
 * taps with the same weights, so a map the stream can take gives the same
 * bytes either way (tested). The renderer keeps a window of frames and
 * moves it with the outputs, in either direction, re-reading only what it
 * has not got; an output wider than the window adds its taps in order as
 * the window passes over them, as the stream's scatter slots do.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernel.h"
#include "simd.h"
#include "stream_impl.h"

struct rp_render {
    rp_stream st;        /* the kernel, the window and the sums' state    */
    rp_read_frames read;
    void *user;
    long long M;         /* outputs in all                                */
    long long k;         /* the next output                               */
    void *io;            /* one read of float frames, before widening     */
    int started;         /* the end frames are read                       */
    int error;
};

static void render_free_parts(rp_render *r)
{
    rpi_core_free(&r->st);
    free(r->io);
}

void rp_render_free(rp_render *r)
{
    if (!r)
        return;
    render_free_parts(r);
    free(r);
}

rp_render *rp_render_new(const rp_map *map, long long frames, int channels, rp_kernel kernel,
                         rp_sample sample, rp_read_frames read, void *user, int *error)
{
    rp_render *r;
    rp_stream *st;
    const kernel_desc *kd;
    int dummy, rc;
    long long buf_cap;
    size_t isz = sample == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double);
    if (!error)
        error = &dummy;
    kd = rpi_core_args(map, channels, &kernel, sample);
    if (!kd || !read || frames < 0) {
        *error = RP_ERR_ARG;
        return NULL;
    }
    if (map->config.frames >= 0 && map->config.frames != frames) {
        *error = RP_ERR_LENGTH;
        return NULL;
    }
    r = calloc(1, sizeof *r);
    if (!r) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    st = &r->st;
    rc = rpi_core_init(st, map, channels, kernel, kd, sample);
    if (rc != RP_OK) {
        rp_render_free(r);
        *error = rc;
        return NULL;
    }
    /* the map of this input: an output-mode map clamps its positions
     * into it */
    st->map->config.frames = frames;
    st->N = frames;
    st->M = rp_map_output_length(map, frames);
    /* a gathered output's taps fit (the two stages' span of blocks too),
     * and reads stay large */
    buf_cap = rpi_kernel_max_taps(kd, GATHER_W) + 16;
    if (st->two && rpi_two_width(st->two) + 16 > buf_cap)
        buf_cap = rpi_two_width(st->two) + 16;
    if (buf_cap < 8192 / channels + 64)
        buf_cap = 8192 / channels + 64;
    rc = rpi_core_buffers(st, buf_cap);
    r->io = malloc((size_t)buf_cap * (size_t)channels * isz);
    if (rc != RP_OK || !r->io) {
        rp_render_free(r);
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    st->buf_first = st->n_recv = 0; /* the window: frames [buf_first, n_recv) */
    st->m_bound = st->M;            /* for the fast loop: every output exists */
    rpi_ends_find(st);
    rpi_stream_use_simd(st, rpi_simd_wanted());
    r->read = read;
    r->user = user;
    r->M = st->M;
    *error = RP_OK;
    return r;
}

void rpi_render_generic_only(rp_render *r, int on)
{
    rpi_stream_generic_only(&r->st, on);
}

rp_stream *rpi_render_core(rp_render *r)
{
    return &r->st;
}

int rpi_render_use_simd(rp_render *r, int level)
{
    return rpi_stream_use_simd(&r->st, level);
}

int rp_render_seek(rp_render *r, long long frame)
{
    if (!r || r->error || frame < 0 || frame > r->M)
        return RP_ERR_ARG;
    /* nothing else to move: each output is made from its index, and the
     * window follows whatever outputs come next */
    r->k = frame;
    return RP_OK;
}

long long rp_render_length(const rp_render *r)
{
    return r ? r->M : -1;
}

long long rp_render_frames_out(const rp_render *r)
{
    return r ? r->k : -1;
}

size_t rp_render_memory(const rp_render *r)
{
    if (!r)
        return 0;
    return sizeof *r + rpi_core_memory(&r->st) +
           (size_t)r->st.buf_cap * (size_t)r->st.ch *
               (r->st.sample == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double));
}

/* Frames [first, first + n) from the host into dst (doubles). */
static int fetch(rp_render *r, long long first, long long n, double *dst)
{
    rp_stream *st = &r->st;
    size_t count = (size_t)n * (size_t)st->ch;
    if (n <= 0)
        return RP_OK;
    if (st->sample == RP_SAMPLE_DOUBLE) {
        if (r->read(r->user, first, (size_t)n, dst) != 0)
            return RP_ERR_IO;
        rpi_take_doubles(dst, dst, count);
        return RP_OK;
    }
    if (r->read(r->user, first, (size_t)n, r->io) != 0)
        return RP_ERR_IO;
    rpi_widen(st, dst, r->io, count);
    return RP_OK;
}

/* Make the real frames among [lo, hi] present (those below 1 and from N-1
 * on are the held end frames), moving the window in the direction the
 * outputs go and keeping what it already has. hi - lo < buf_cap. */
static int ensure(rp_render *r, long long lo, long long hi)
{
    rp_stream *st = &r->st;
    long long a = lo < 1 ? 1 : lo, b = hi > st->N - 2 ? st->N - 2 : hi;
    long long nf, ne, ol, oh, cap = st->buf_cap;
    size_t ch = (size_t)st->ch;
    int rc;
    if (a > b || (a >= st->buf_first && b < st->n_recv))
        return RP_OK;
    /* forward from a, or backward ending at b */
    nf = a >= st->buf_first ? a : b - cap + 1;
    if (nf > st->N - 1 - cap)
        nf = st->N - 1 - cap;
    if (nf < 1)
        nf = 1;
    ne = nf + cap < st->N - 1 ? nf + cap : st->N - 1;
    ol = st->buf_first > nf ? st->buf_first : nf;
    oh = st->n_recv < ne ? st->n_recv : ne;
    if (ol < oh) {
        memmove(st->buf + (size_t)(ol - nf) * ch, st->buf + (size_t)(ol - st->buf_first) * ch,
                (size_t)(oh - ol) * ch * sizeof(double));
        rc = fetch(r, nf, ol - nf, st->buf);
        if (rc == RP_OK)
            rc = fetch(r, oh, ne - oh, st->buf + (size_t)(oh - nf) * ch);
    } else {
        rc = fetch(r, nf, ne - nf, st->buf);
    }
    st->buf_first = nf;
    st->n_recv = rc == RP_OK ? ne : nf;
    return rc;
}

/* Output k's parameters, as the stream's next_params() makes them; in
 * output mode the kernel as wide as |h| (backwards as forwards: pos_fill
 * gives |h| there). */
static void params(rp_render *r, long long k, slot *s)
{
    rp_stream *st = &r->st;
    size_t j;
    double p, h, w;
    long long i0, rr;
    if (k < st->pos.k0 || k >= st->pos.k0 + (long long)st->pos.n)
        pos_fill(st->map, &st->pos, k);
    j = (size_t)(k - st->pos.k0);
    p = st->pos.p[j];
    h = st->pos.h[j];
    w = h > 1.0 ? h : 1.0;
    i0 = (long long)floor(p);
    rr = w == 1.0 ? st->r1 : (long long)ceil(st->support * w);
    s->p = p;
    s->w = w;
    s->inv_w = w == 1.0 ? 1.0 : 1.0 / w;
    s->lo = i0 - rr;
    s->hi = i0 + rr + 1;
    s->acc = st->scratch;
    s->two = st->two && rpi_two_takes(st->two, w, pos_w_next(st->map, &st->pos, k));
    if (s->two) {
        /* the two stages read the input frames of their filters' blocks */
        two_plan pl;
        rpi_two_plan(st->two, w, &pl);
        rpi_two_span(st->two, &pl, p, &s->lo, &s->hi);
    }
}

/* One output into out[at]. */
static int one(rp_render *r, long long k, void *out, size_t at)
{
    rp_stream *st = &r->st;
    slot s;
    double wsum;
    int rc;
    params(r, k, &s);
    if (s.inv_w * GATHER_W >= 1.0) {
        /* gathered, as the stream gathers it: all taps in the window */
        rc = ensure(r, s.lo, s.hi);
        if (rc != RP_OK)
            return rc;
        rpi_gather(st, &s, st->scratch, &wsum);
        rpi_put(st, out, at, st->scratch, wsum);
        return RP_OK;
    }
    /* wider: the taps in order, a window at a time, as a scatter slot
     * takes them; the held runs before frame 0 and past N-1 each in one
     * call, as the stream adds them (stream_sum.c: their weight in one
     * step, whatever their length), needing no window */
    rpi_slot_clear(st, &s);
    {
        long long from = s.lo, last = s.hi < st->N - 1 ? s.hi : st->N - 1;
        if (from < 0) {
            rpi_add_taps(st, &s, from, s.hi < -1 ? s.hi : -1);
            from = 0;
        }
        while (from <= last) {
            long long to = from + st->buf_cap - 1 < last ? from + st->buf_cap - 1 : last;
            rc = ensure(r, from, to);
            if (rc != RP_OK)
                return rc;
            rpi_add_taps(st, &s, from, to);
            from = to + 1;
        }
        if (from <= s.hi)
            rpi_add_taps(st, &s, from, s.hi);
    }
    rpi_put(st, out, at, s.acc, s.wsum);
    return RP_OK;
}

static int render_outputs(rp_render *r, void *out, size_t capacity, size_t *made)
{
    rp_stream *st;
    int rc;
    if (made)
        *made = 0;
    if (!r || !made || (!out && capacity > 0))
        return RP_ERR_ARG;
    if (r->error)
        return r->error;
    st = &r->st;
    if (!r->started && r->M > 0) {
        /* the end frames, which every tap beyond the ends repeats */
        rc = fetch(r, 0, 1, st->x0);
        if (rc == RP_OK)
            rc = fetch(r, st->N - 1, 1, st->xlast);
        if (rc != RP_OK)
            return r->error = rc;
        r->started = 1;
    }
    while (*made < capacity && r->k < r->M) {
        rpi_loop loop = rpi_loop_pick(st, 1);
        if (loop) {
            /* the loop of a window (the two stages'), as the stream runs it, for as
             * many outputs as the window holds the taps of (it stops at
             * the first it cannot take, which one() then makes, moving
             * the window): the same bytes (stream.c, tested) */
            size_t before = *made;
            slot s;
            params(r, r->k, &s);
            if (s.inv_w * GATHER_W >= 1.0) {
                rc = ensure(r, s.lo, s.hi);
                if (rc != RP_OK)
                    return r->error = rc;
            }
            st->k_act = r->k;
            loop(st, &st->pos, out, capacity, made);
            r->k += (long long)(*made - before);
            if (*made > before)
                continue;
        }
        rc = one(r, r->k, out, *made);
        if (rc != RP_OK)
            return r->error = rc;
        r->k++;
        (*made)++;
    }
    return r->k >= r->M ? RP_END : RP_OK;
}

/* render_outputs, then the held end over what it made (stream_ends.c) */
int rp_render_process(rp_render *r, void *out, size_t capacity, size_t *made)
{
    long long first = r ? r->k : 0;
    int rc = render_outputs(r, out, capacity, made);
    if (r && made && *made > 0)
        rpi_ends_apply(&r->st, out, first, *made);
    return rc;
}
