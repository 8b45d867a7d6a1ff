/*
 * stream_impl.h - the stream's state, shared by stream.c (the state
 * machine, the slow paths, the input side) and loops.c (the fast loops).
 * Private to the library.
 */
#ifndef RPI_STREAM_IMPL_H
#define RPI_STREAM_IMPL_H

#include <math.h>
#include <stddef.h>

#include "time_map.h"
#include "kernel.h"
#include "two_stage.h"

#define GATHER_W 16.0   /* widest kernel computed by gather               */
#define POS_CHUNK 256   /* positions are computed this many at a time     */

/* The positions of outputs [k0, k0 + n), computed POS_CHUNK at a time
 * from the map (every path fills it the same way: p(k) is a function of k
 * alone). A cache, not a counter: the fast loops refill it. */
typedef struct pos_chunk {
    long long k0;
    size_t n, hint;     /* hint: the map's piece of the last run           */
    double p[POS_CHUNK], h[POS_CHUNK];
} pos_chunk;

static inline void pos_fill(const rp_map *map, pos_chunk *pc, long long k)
{
    pc->k0 = k;
    pc->n = POS_CHUNK;
    rpi_map_eval_run(map, k, POS_CHUNK, &pc->hint, pc->p, pc->h);
    if (map->config.mode == RP_MODE_OUTPUT) {
        /* played backwards the kernel is as wide as forwards: |h| (the
         * renderer's rule; no stream takes an output-mode map) */
        size_t i;
        for (i = 0; i < POS_CHUNK; i++)
            pc->h[i] = fabs(pc->h[i]);
    }
    if (map->no_antialias) {
        /* the kernel never widens: every path reads its width from here */
        size_t i;
        for (i = 0; i < POS_CHUNK; i++)
            pc->h[i] = pc->h[i] > 1.0 ? 1.0 : pc->h[i];
    }
}

/* The width max(1, h) of output k + 1, from chunk pc where it holds it,
 * else evaluated alone: the same value, since a run's values do not
 * depend on where it starts. */
static inline double pos_w_next(const rp_map *map, const pos_chunk *pc, long long k)
{
    double p, h;
    size_t hint = pc->hint;
    if (k + 1 >= pc->k0 && k + 1 < pc->k0 + (long long)pc->n) {
        h = pc->h[k + 1 - pc->k0];
    } else {
        rpi_map_eval_run(map, k + 1, 1, &hint, &p, &h);
        if (map->config.mode == RP_MODE_OUTPUT)
            h = fabs(h);   /* as pos_fill */
        if (map->no_antialias && h > 1.0)
            h = 1.0;
    }
    return h > 1.0 ? h : 1.0;
}

typedef struct slot {
    double p, inv_w;
    double w;           /* max(1, |h|): the two stages' choice of filter  */
    int two;            /* made by the two stages (rpi_two_takes)         */
    long long lo, hi;   /* candidate taps, inclusive                      */
    long long next;     /* next tap to add                                */
    double wsum;
    double *acc;        /* one accumulator per channel                    */
    int done;
} slot;

struct rp_stream {
    rp_map *map;
    int ch;
    rp_kernel kernel;
    rp_sample sample;
    kernel kern;        /* the kernel's descriptor and tables             */
    double support;     /* kernel half-width in units of w               */
    long long r1;       /* candidate half-range at w = 1                  */

    /* input window: frames [buf_first, n_recv) at buf */
    double *buf;
    long long buf_cap;
    long long buf_first;
    long long n_recv;
    double *x0, *xlast; /* the first and the last frame, for the edges    */
    long long margin;   /* how far later outputs may reach back           */

    long long N;        /* input length, -1 until known                   */
    long long M;        /* output length, -1 until known                  */
    long long m_bound;  /* outputs below this are known to exist          */
    long long head_to;  /* outputs below this are the first frame, and   */
    long long hold_from;/* from this on the last (-1: not known yet;      */
                        /* stream_ends.c)                                 */
    int ended;
    int error;

    /* outputs */
    long long k_act;    /* next output to compute or give a slot          */
    long long k_out;    /* frames produced                                */
    slot *q;
    size_t q_cap, q_head, q_len;
    double *q_mem;

    pos_chunk pos;      /* positions of the outputs around k_act          */

    /* the next output's parameters, for k_act */
    int nx_valid;
    int eoi_said;       /* a call passed end_of_input = 1: latched (here, in */
                        /* nx_valid's padding: the struct keeps its size)   */
    slot nx;

    double *scratch;    /* ch accumulators for direct gathers             */
    double *lane_acc;   /* lanes x ch partial sums (kernels with lanes)   */
    double *gather_w;   /* a gathered output's weights and frames, at most */
    const double **gather_x; /* gather_cap of them (kernels with lanes)   */
    size_t gather_cap;
    rpi_two *two;       /* the two stages (two_stage.c), for the sinc     */
                        /* kernels; NULL for the others                   */
    int simd;           /* which copy of the fast loops: RPI_SIMD_*       */
    int no_fast;        /* tests: every output by the generic path        */
    long long direct_head; /* frames of a block that go through the window */
};

/* Where the fast loops read frames: the window (doubles), or a float
 * stream's input block itself (see direct()). Frames first .. last are
 * there, base pointing at `first`; outputs below m_bound exist. */
typedef struct src_view {
    const char *base;
    long long first, last;
    long long m_bound;
} src_view;

/* The generic path's sums (stream_sum.c): the reference. */
/* Taps [from, to] of slot s into its accumulators, ascending. */
/* The core of a stream that rp_stream_new and rp_render_new share
 * (stream_new.c), in this order:
 * - rpi_core_args: the checks of both (map, channels, sample) and the
 *   kernel (RP_KERNEL_DEFAULT resolved by the map's rate): its
 *   descriptor, or NULL for RP_ERR_ARG;
 * - rpi_core_init: the map's copy, the kernel's tables, the fields they
 *   set; RP_OK or an RP_ERR_* code;
 * - rpi_core_buffers: the window of buf_cap frames, the accumulators and
 *   the sinc loops' sets of weights; RP_OK or RP_ERR_NOMEM;
 * rpi_core_free frees what they made (on a zeroed struct too);
 * rpi_core_memory is their bytes, for rp_stream_memory and
 * rp_render_memory. */
const kernel_desc *rpi_core_args(const rp_map *map, int channels, rp_kernel *kernel,
                                 rp_sample sample);
int rpi_core_init(rp_stream *st, const rp_map *map, int channels, rp_kernel kernel,
                  const kernel_desc *kd, rp_sample sample);
int rpi_core_buffers(rp_stream *st, long long buf_cap);
void rpi_core_free(rp_stream *st);
size_t rpi_core_memory(const rp_stream *st);

/* The ends (stream_ends.c): rpi_ends_find sets head_to and hold_from
 * once N and M are known (hold_from -1 before); rpi_ends_apply
 * overwrites those of the n outputs first .. first+n-1 at out that are
 * held with the end frame. */
void rpi_ends_find(rp_stream *st);
void rpi_ends_apply(const rp_stream *st, void *out, long long first, size_t n);

void rpi_add_taps(const rp_stream *st, slot *s, long long from, long long to);
void rpi_slot_clear(const rp_stream *st, slot *s);
/* The gathered sum of an output whose frames are all present. */
void rpi_gather(const rp_stream *st, const slot *s, double *acc, double *wsum);
/* acc * (1 / wsum) as output frame `at`. */
void rpi_put(const rp_stream *st, void *out, size_t at, const double *acc, double wsum);

/* ---- the loops (loops.c, doc/DESIGN.md "Fast paths") ----------------
 *
 * A loop computes what it can from output k_act on, giving the generic
 * path's bytes, and stops at the first output it cannot take (the stream
 * or the renderer then makes it the generic way). It reads the stream
 * (const) and the positions cache, writes outputs k_act, k_act + 1, ...
 * from out + *made on and advances *made; stream.c moves the stream's
 * counters by what it made. */
typedef void (*rpi_loop)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                         size_t *made);
/* The one place a stream's loop is chosen, from what its kernel is (the
 * descriptor's family, its two stages): the tent and Keys loop
 * (fast_core.h) for those families, the two stages' loop (two_stage_b.c)
 * for a kernel that has them, NULL (the generic path does all: a new
 * kernel starts so) otherwise, or when the tests ask for the generic
 * path. `renderer`: for the pull renderer, which runs only a loop that
 * reads a window of any place (the two stages'). */
rpi_loop rpi_loop_pick(const rp_stream *st, int renderer);
/* Whether the stream's loop also reads a float block in place
 * (stream.c's direct(): the tent and Keys loop). */
int rpi_loop_reads_floats(const rp_stream *st);
/* The loops by name (loops.c: each takes its copy from simd.c's table;
 * the two stages' loop is two_stage.h's rpi_two_run). */
void rpi_fast_run(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made);
/* The tent and Keys loop from a float block read in place. */
void rpi_fast_direct(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                     size_t *made, const src_view *v);

/* n float samples into the double window, exactly. */
void rpi_widen(const rp_stream *st, double *dst, const float *src, size_t n);

/* n double samples into the window (dst may be src): a finite value past
 * +-RPI_DOUBLE_HELD is held there, so that no sum a kernel makes (stage
 * A's FFT of 2^12 values at most, the taps' weights) can overflow and a
 * finite input gives a finite output (doc/DESIGN.md, "The canonical
 * sum"); every other value, infinities and NaN too, is copied as it is. */
#define RPI_DOUBLE_HELD 0x1p1000
void rpi_take_doubles(double *dst, const double *src, size_t n);

/* Which level of the loops' copies (simd.h) a stream takes: by default
 * the best the CPU has, at most what REPARAM_SIMD allows. All give the
 * same bytes; the tests compare them. It asks for `level`, takes the best
 * the CPU has up to it, and returns the level taken. */
int rpi_stream_use_simd(rp_stream *st, int level);
/* Tests: with on = 1 every output takes the generic path (the reference
 * the fast loops are compared with, byte for byte). */
void rpi_stream_generic_only(rp_stream *st, int on);
/* The same for a renderer (render.c): its generic path alone, or its
 * loops' copy at `level` (returns the level taken); and its stream core
 * (its kernel, its window). */
void rpi_render_generic_only(rp_render *r, int on);
int rpi_render_use_simd(rp_render *r, int level);
rp_stream *rpi_render_core(rp_render *r);

#endif
