/*
 * fast_common.h - what the fast loops of fast_core.h and the batches of
 * fast_batch.h share: rounding without libm, the forced inlining that
 * makes one copy per case, the sums' dispatch on sample types, the
 * window's view, the positions chunk. Included once per copy of
 * fast_core.h (inside it, after its includes).
 */

/* floor for the finite positions of a map, without a libm call (plain
 * x86-64 has no rounding instruction, and this runs once per output). */
static inline long long floor_ll(double p)
{
    long long i = (long long)p;
    return (double)i > p ? i - 1 : i;
}

static inline long long ceil_ll(double x)
{
    long long i = (long long)x;
    return (double)i < x ? i + 1 : i;
}

/* The loops are written once and must be copied per case: tell GCC and
 * Clang to inline them even where their size heuristics would not. */
#if defined(__GNUC__)
#define RPI_SPECIALIZE inline __attribute__((always_inline))
#else
#define RPI_SPECIALIZE inline
#endif

/* One output from n taps into o, through sum.h; the taps are doubles in the
 * window, or floats when read straight from a float stream's input. */
/* The sum for the sample types, from the copy of instruction set SFX. */
#define RPI_SUM_FOR()                                                                    \
    do {                                                                                \
        if (IS_FLOAT && SRC_FLOAT)                                                      \
            rpi_sum_float_f(o, xs, wt, n, inv, ch, scratch);                             \
        else if (IS_FLOAT)                                                              \
            rpi_sum_float(o, xs, wt, n, inv, ch, scratch);                               \
        else                                                                            \
            rpi_sum_double(o, xs, wt, n, inv, ch, scratch);                              \
        return;                                                                         \
    } while (0)

static RPI_SPECIALIZE void emit_inv(void *o, const void *const *xs, const double *wt, int n,
                                   double inv, const int IS_FLOAT, const int SRC_FLOAT, int ch,
                                   double *scratch)
{
    RPI_SUM_FOR();
}
#undef RPI_SUM_FOR

static RPI_SPECIALIZE void emit(void *o, const void *const *xs, const double *wt, int n,
                               double ws, const int IS_FLOAT, const int SRC_FLOAT, int ch,
                               double *scratch)
{
    emit_inv(o, xs, wt, n, 1.0 / ws, IS_FLOAT, SRC_FLOAT, ch, scratch);
}

static src_view window_view(const rp_stream *st)
{
    src_view v;
    v.base = (const char *)st->buf;
    v.first = st->buf_first;
    v.last = st->n_recv - 1;
    v.m_bound = st->m_bound;
    return v;
}

/* The position of output k from the chunk of POS_CHUNK positions, refilled
 * when k leaves it. */
static RPI_SPECIALIZE void chunk_position(const rp_stream *st, pos_chunk *pos, long long k,
                                          long long *pc_k0, long long *pc_end, double *p,
                                          double *h)
{
    if (k >= *pc_end) {
        /* pos_fill: the chunk as every path fills it (the anti-alias rule) */
        pos_fill(st->map, pos, k);
        *pc_k0 = k;
        *pc_end = k + POS_CHUNK;
    }
    *p = pos->p[k - *pc_k0];
    *h = pos->h[k - *pc_k0];
}

/* 1 / w and the candidate half-range for a widened kernel; h is constant
 * within flat pieces, so divide and round only when it changes. */
static RPI_SPECIALIZE void kernel_reach(double h, double support, double *last_h,
                                       double *inv_w, long long *r)
{
    if (h != *last_h) {
        *last_h = h;
        *inv_w = 1.0 / h;
        *r = ceil_ll(support * h);
    }
}

