/*
 * stream_new.c - making a stream (doc/DESIGN.md, "The stream"): the copy
 * of the map, the kernel's tables, and every buffer, sized once for the
 * map (the window that the widest kernel and the largest change of speed
 * need, never longer than a clip of known length); reset, free and the
 * stream's counters. stream.c runs it.
 *
 * The core that a stream and the pull renderer share (render.c embeds an
 * rp_stream for its sums) is here too, once: the checks, the default
 * kernel, the map's copy, the kernel's tables, the window and the
 * accumulators, and their part of the memory figure. Each then adds its
 * own: the stream its slots and the sinc loops' sets, the renderer its
 * read buffer.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"
#include "kernel.h"
#include "stream_impl.h"

/* ---- creation --------------------------------------------------------- */

static void reset_state(rp_stream *st)
{
    st->buf_first = 0;
    st->n_recv = 0;
    st->N = st->map->config.frames;
    st->M = st->N >= 0 ? rp_map_output_length(st->map, st->N) : -1;
    st->m_bound = st->M >= 0 ? st->M : 0;
    rpi_ends_find(st);
    st->ended = 0;
    st->eoi_said = 0;
    st->error = RP_OK;
    st->k_act = 0;
    st->k_out = 0;
    st->q_head = 0;
    st->q_len = 0;
    st->pos.k0 = 0;
    st->pos.n = 0;
    st->pos.hint = 0;
    st->nx_valid = 0;
}

void rpi_stream_generic_only(rp_stream *st, int on)
{
    st->no_fast = on;
}

/* ---- the core a stream and a renderer share ------------------------------ */

const kernel_desc *rpi_core_args(const rp_map *map, int channels, rp_kernel *kernel,
                                 rp_sample sample)
{
    const kernel_desc *kd;
    if (!map || channels < 1 || channels > RP_MAX_CHANNELS ||
        (sample != RP_SAMPLE_FLOAT && sample != RP_SAMPLE_DOUBLE))
        return NULL;
    if (*kernel == RP_KERNEL_DEFAULT)
        *kernel = rp_kernel_default(map->config.rate);
    kd = rpi_kernel_find(*kernel);
    return kd;
}

int rpi_core_init(rp_stream *st, const rp_map *map, int channels, rp_kernel kernel,
                  const kernel_desc *kd, rp_sample sample)
{
    int rc;
    st->map = rpi_map_clone(map, &rc);
    if (!st->map)
        return rc;
    rc = rpi_kernel_init(&st->kern, kd);
    if (rc != RP_OK)
        return rc;
    st->ch = channels;
    st->kernel = kernel;
    st->sample = sample;
    st->support = kd->support;
    st->r1 = (long long)ceil(kd->support);
    /* the sinc kernels' two stages, for the widths this map asks */
    return rpi_two_new(st);
}

int rpi_core_buffers(rp_stream *st, long long buf_cap)
{
    size_t ch = (size_t)st->ch;
    st->buf_cap = buf_cap;
    st->buf = malloc((size_t)buf_cap * ch * sizeof(double));
    st->x0 = malloc(ch * sizeof(double));
    st->xlast = malloc(ch * sizeof(double));
    st->scratch = malloc(ch * sizeof(double));
    st->lane_acc = malloc((size_t)st->kern.d->lanes * ch * sizeof(double));
    if (st->kern.d->lanes > 1) {
        /* a gathered output's weights and frames (stream_sum.c) */
        st->gather_cap = (size_t)rpi_kernel_max_taps(st->kern.d,
                                                     fmin(fmax(st->map->h_max, 1.0), GATHER_W));
        st->gather_w = malloc(st->gather_cap * sizeof *st->gather_w);
        st->gather_x = malloc(st->gather_cap * sizeof *st->gather_x);
        if (!st->gather_w || !st->gather_x)
            return RP_ERR_NOMEM;
    }
    return st->buf && st->x0 && st->xlast && st->scratch && st->lane_acc ? RP_OK : RP_ERR_NOMEM;
}

void rpi_core_free(rp_stream *st)
{
    rp_map_free(st->map);
    rpi_kernel_fini(&st->kern);
    free(st->buf);
    free(st->x0);
    free(st->xlast);
    free(st->scratch);
    free(st->lane_acc);
    free(st->gather_w);
    free(st->gather_x);
    rpi_two_free(st->two);
    st->two = NULL;
}

size_t rpi_core_memory(const rp_stream *st)
{
    return ((size_t)st->buf_cap + 3 + (size_t)st->kern.d->lanes) * (size_t)st->ch *
               sizeof(double) +
           st->gather_cap * (sizeof(double) + sizeof(double *)) +
           rpi_kernel_memory(&st->kern) + rpi_two_memory(st->two) +
           st->map->n_pieces * sizeof(rpi_piece) +
           st->map->n_opieces * sizeof(rpi_opiece) + st->map->n_regions * sizeof(rp_region);
}

/* ---- the stream --------------------------------------------------------- */

rp_stream *rp_stream_new(const rp_map *map, int channels, rp_kernel kernel,
                         rp_sample sample, int *error)
{
    rp_stream *st;
    const kernel_desc *kd;
    int dummy, rc;
    double S, reach, window;
    long long buf_cap;
    size_t i;
    if (!error)
        error = &dummy;
    kd = rpi_core_args(map, channels, &kernel, sample);
    if (!kd) {
        *error = RP_ERR_ARG;
        return NULL;
    }
    /* an output-mode map may read the input out of order: rp_render */
    if (map->config.mode == RP_MODE_OUTPUT) {
        *error = RP_ERR_UNSUPPORTED;
        return NULL;
    }
    S = kd->support;
    st = calloc(1, sizeof *st);
    if (!st) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    rc = rpi_core_init(st, map, channels, kernel, kd, sample);
    if (rc != RP_OK) {
        rp_stream_free(st);
        *error = rc;
        return NULL;
    }

    /* Later outputs reach back at most S * (their w - ours) frames, and w
     * only grows where h changes (map.c's h_change). The window must hold
     * that, a gathered kernel, and what arrives while a scatter slot at a
     * change waits for its far end. */
    reach = S * st->map->h_change;
    st->margin = (long long)ceil(reach) + 4;
    window = 2.0 * S * fmin(fmax(st->map->h_max, 1.0), GATHER_W) + 8.0 +
             2.0 * reach + (double)st->margin;
    if (st->two) {
        /* the two stages: a span of blocks, and what a later output's
         * filter reaches back before its place (stream.c's next_params) */
        st->margin += rpi_two_reach(st->two);
        window += (double)(rpi_two_width(st->two) + 2 * rpi_two_reach(st->two));
    }
    buf_cap = 2 * (long long)ceil(window) + (channels < 64 ? 4096 / channels + 256 : 256);
    /* A window never needs more than the whole input: a short clip under
     * a curve with a huge change of h (v = 1e6 then 1) holds its N frames,
     * not the change's reach. */
    if (map->config.frames >= 0 && buf_cap > map->config.frames + 16)
        buf_cap = map->config.frames + 16;
    rc = rpi_core_buffers(st, buf_cap);
    st->q_cap = (size_t)(4 * st->r1 + 16);
    /* wide enough that the outputs after the head have all their taps in
     * the block, and no wider than the window can take */
    st->direct_head = 2 * (long long)ceil(S * fmin(fmax(st->map->h_max, 1.0), GATHER_W)) + 8;
    if (st->direct_head > st->buf_cap / 2)
        st->direct_head = st->buf_cap / 2;

    st->q = calloc(st->q_cap, sizeof *st->q);
    st->q_mem = malloc(st->q_cap * (size_t)channels * sizeof(double));
    if (rc != RP_OK || !st->q || !st->q_mem) {
        rp_stream_free(st);
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    for (i = 0; i < st->q_cap; i++)
        st->q[i].acc = st->q_mem + i * (size_t)channels;
    rpi_stream_use_simd(st, rpi_simd_wanted());
    reset_state(st);
    *error = RP_OK;
    return st;
}

void rp_stream_free(rp_stream *st)
{
    if (!st)
        return;
    rpi_core_free(st);
    free(st->q);
    free(st->q_mem);
    free(st);
}

int rp_stream_reset(rp_stream *st)
{
    if (!st)
        return RP_ERR_ARG;
    reset_state(st);
    return RP_OK;
}

long long rp_stream_frames_in(const rp_stream *st)
{
    return st ? st->n_recv : -1;
}

long long rp_stream_frames_out(const rp_stream *st)
{
    return st ? st->k_out : -1;
}

size_t rp_stream_memory(const rp_stream *st)
{
    if (!st)
        return 0;
    return sizeof *st + rpi_core_memory(st) +
           st->q_cap * (sizeof(slot) + (size_t)st->ch * sizeof(double));
}

