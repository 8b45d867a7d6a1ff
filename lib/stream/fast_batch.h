/*
 * fast_batch.h - the batches of the tent and Keys loops: outputs of one
 * class whose weights are computed in one loop across outputs (which
 * vectorizes), then summed. Part of fast_core.h (included by it, once per
 * copy); fast_loop and small_loop there call batch_small, small_direct
 * and batch_many.
 */
/* ---- batches, for one and two channels ------------------------------------
 *
 * With one or two channels the per-output work is the weights, not the
 * multiply-adds, so outputs go a batch at a time: first every weight of
 * the batch in one loop across outputs (which vectorizes), then the sums.
 * A batch holds outputs of one class, which fixes the candidate taps:
 *   w = 1 (h <= 1):     tent i0, i0+1;         Keys i0-1 .. i0+2
 *   1 < w <= 2:         tent i0-1 .. i0+2;     Keys i0-3 .. i0+4
 * with i0 = floor(p). These contain every tap that can weigh anything: for
 * w <= 2 the computed |i - p| of the next candidate out is at least 2 (or
 * 4), and fl(1/w) >= 1/2, so its |x| rounds to at least 1 (or 2), where the
 * kernel is 0. The sum is the canonical one: a zero weight's product is
 * replaced by -0.0, the additive identity, which is the same as leaving the
 * tap out. Wider kernels and outputs near the window's ends go one at a
 * time. */

#define RPI_BATCH 64
/* sample idx of the frames at byte pointer a: float input read in place,
 * or the double window (SRC_FLOAT in scope) */
#define RPI_SAMPLE(a, idx)                                                               \
    (SRC_FLOAT ? (double)((const float *)(const void *)(a))[idx]                        \
               : ((const double *)(const void *)(a))[idx])
#define RPI_BATCH_MAX_P 4503599627370496.0 /* 2^52: i0 + j stays exact */
/* Reading a caller's block in place, the loads waited on memory (half the
 * time, where the widening copy into the window had streamed it): ask for
 * the input 2 KiB ahead of the frames being summed. */
#if defined(__GNUC__)
#define RPI_PREFETCH_AHEAD(a)                                                            \
    do {                                                                                \
        if (SRC_FLOAT)                                                                  \
            __builtin_prefetch((const void *)((uintptr_t)(a) + 2048));                  \
    } while (0)
#else
#define RPI_PREFETCH_AHEAD(a) ((void)0)
#endif

/* The weight of candidate j of a batch class at ax = |x|: rpi_tent or
 * rpi_keys there, as selects rather than branches so that the loop across
 * outputs vectorizes, and only the pieces the candidate can reach. With
 * i0 = floor(p), f = p - i0 and fl(1/w) in [1/2, 1], the computed |i - p|
 * of candidate j lies in a known interval, which rounding keeps:
 *   tent  w = 1:  f, 1 - f                       (below 1: 1 - ax)
 *   tent  wide:   1 + f, f, 1 - f, 2 - f        (the middle two: 1 - ax)
 *   Keys  w = 1:  1 + f, f, 1 - f, 2 - f        (outer [1, 2], inner [0, 1])
 *   Keys  wide:   3 + f .. 4 - f                (the middle two below 1)
 * and where an interval touches 1 or 2 both neighbouring pieces give 0
 * there, so the piece taken is rpi_keys's value. */
static RPI_SPECIALIZE double tap_weight(double ax, const int LINEAR, const int WIDE,
                                       const int j)
{
    double in, out;
    if (LINEAR) {
        int sure = WIDE ? (j == 1 || j == 2) : j == 0;
        return sure || ax < 1.0 ? 1.0 - ax : 0.0;
    }
    in = (1.5 * ax - 2.5) * ax * ax + 1.0;
    out = ((-0.5 * ax + 2.5) * ax - 4.0) * ax + 2.0;
    if (!WIDE)
        return j == 1 || j == 2 ? in : out;
    if (j == 3 || j == 4)
        return in;
    if (j == 2 || j == 5)
        return ax < 1.0 ? in : out;
    return ax < 2.0 ? out : 0.0;
}

/* A batch's weights: w[j][q] for candidate j of output q, 1 / their sum,
 * floor(p), and whether none is 0. */
typedef struct batch_w {
    double w[8][RPI_BATCH];
    double inv[RPI_BATCH], base[RPI_BATCH], full[RPI_BATCH];
} batch_w;

static RPI_SPECIALIZE void weights_body(const double *P, const double *H, size_t n,
                                       batch_w *b, const int LINEAR, const int WIDE)
{
    const int T = LINEAR ? (WIDE ? 4 : 2) : (WIDE ? 8 : 4);
    const int OFF = LINEAR ? (WIDE ? -1 : 0) : (WIDE ? -3 : -1);
    double iwv[RPI_BATCH];
    size_t q, same = 0;
    int j;
    if (WIDE) {
        /* 1 / w once for a batch of one speed: a division per output cost
         * as much as the rest of the weights */
        for (q = 0; q < n; q++)
            same += H[q] == H[0];
        if (same == n) {
            double iw0 = 1.0 / H[0];
            for (q = 0; q < n; q++)
                iwv[q] = iw0;
        } else {
            for (q = 0; q < n; q++)
                iwv[q] = 1.0 / H[q];
        }
    }
    for (q = 0; q < n; q++) {
        double p = P[q], i0 = floor(p), iw = WIDE ? iwv[q] : 1.0, ws = -0.0, all = 1.0;
        for (j = 0; j < T; j++) {
            double d = (i0 + (double)(j + OFF)) - p;
            double kw = tap_weight(fabs(WIDE ? d * iw : d), LINEAR, WIDE, j);
            b->w[j][q] = kw;
            ws += kw; /* a zero changes only a -0.0 start, which a later
                       * nonzero weight replaces: the same as leaving it out */
            all = kw != 0.0 ? all : 0.0;
        }
        b->inv[q] = 1.0 / ws;
        b->base[q] = i0;
        b->full[q] = all;
    }
}

/* One function per kernel and class: out of line, so that GCC vectorizes
 * each on its own (inlined into the big loops, it did not, depending on
 * what else they held). */
#define RPI_WEIGHTS(NAME, L, W)                                                          \
    RPI_NOINLINE static void NAME(const double *P, const double *H, size_t n, batch_w *b) \
    {                                                                                   \
        weights_body(P, H, n, b, L, W);                                                 \
    }
RPI_WEIGHTS(weights_t2, 1, 1)
RPI_WEIGHTS(weights_k1, 0, 0)
RPI_WEIGHTS(weights_k2, 0, 1)
#undef RPI_WEIGHTS

/* Whether every output of a batch has output 0's fraction p - floor(p) and
 * step h, as at integer speeds. Then they all have output 0's weights: each
 * i - p is computed exactly as (i - i0) - f, i0 + j being an exact integer.
 * base[q] gets floor(p) for the sums. Out of line for the same reason as
 * the weights. */
static RPI_INLINE int same_body(const double *P, const double *H, size_t n, double *base)
{
    double f0 = P[0] - floor(P[0]);
    size_t q, same = 0;
    for (q = 0; q < n; q++) {
        double i0 = floor(P[q]);
        base[q] = i0;
        same += (P[q] - i0 == f0) & (H[q] == H[0]);
    }
    return same == n;
}

RPI_NOINLINE static int same_fraction(const double *P, const double *H, size_t n,
                                      double *base)
{
    return same_body(P, H, n, base);
}

/* A batch's weights, through the function for its kernel and class. The
 * tent at w = 1 has none: batch_class computes its 2 candidates inline. */
static RPI_SPECIALIZE void batch_weights(const double *P, const double *H, size_t n,
                                        batch_w *b, const int LINEAR, const int WIDE)
{
    if (LINEAR)
        weights_t2(P, H, n, b);
    else
        (WIDE ? weights_k2 : weights_k1)(P, H, n, b);
}

/* A batch output's sums times 1 / the sum of its weights, into frame f. */
static RPI_SPECIALIZE void put_frame(void *out, size_t f, const double *s, double inv,
                                    const int IS_FLOAT, const int CH)
{
    int c;
    for (c = 0; c < CH; c++) {
        double v = s[c] * inv;
        if (IS_FLOAT)
            ((float *)out)[f * (size_t)CH + (size_t)c] = rpi_to_float(v);
        else
            ((double *)out)[f * (size_t)CH + (size_t)c] = v;
    }
}

/* Outputs k .. k + n - 1 (positions P, steps H) of one class into out at
 * frame m, for n as large as the class, the window and `avail` allow.
 * Returns n; 0 when output k cannot go this way. */
static RPI_SPECIALIZE size_t batch_class(const double *P, const double *H, size_t avail,
                                        const void *src, long long buf_first,
                                        long long last_in, void *out, size_t m,
                                        const int LINEAR, const int WIDE, const int IS_FLOAT,
                                        const int CH, const int SRC_FLOAT)
{
    const char *buf = (const char *)src;
    const size_t fsize = (size_t)CH * (SRC_FLOAT ? sizeof(float) : sizeof(double));
    /* candidates i0 + OFF .. i0 + OFF + T - 1 */
    const int T = LINEAR ? (WIDE ? 4 : 2) : (WIDE ? 8 : 4);
    const int OFF = LINEAR ? (WIDE ? -1 : 0) : (WIDE ? -3 : -1);
    batch_w b;
    double plo = (double)(buf_first - OFF), phi = (double)(last_in - OFF - T + 2);
    size_t n = 0, q;
    int j, c;
    if (phi > RPI_BATCH_MAX_P)
        phi = RPI_BATCH_MAX_P;
    /* floor(p) + OFF >= buf_first and floor(p) + OFF + T - 1 <= last_in;
     * counted branch-free first, as the whole batch usually qualifies */
    for (q = 0; q < avail; q++)
        n += (P[q] >= plo) & (P[q] < phi) & (WIDE ? (H[q] > 1.0) & (H[q] <= 2.0) : H[q] <= 1.0);
    if (n != avail) {
        n = 0;
        while (n < avail && P[n] >= plo && P[n] < phi &&
               (WIDE ? H[n] > 1.0 && H[n] <= 2.0 : H[n] <= 1.0))
            n++;
    }
    if (n == 0)
        return 0;
    if (WIDE && (
        same_fraction(P, H, n, b.base))) {
        /* one set of weights: computed once, only its nonzero taps summed,
         * with the weights in registers */
        double wk[8], ws = -0.0, inv, iw = 1.0 / H[0], i00 = b.base[0];
        int off[8], nk = 0, u;
        for (j = 0; j < T; j++) {
            double d = (i00 + (double)(j + OFF)) - P[0];
            double kw = tap_weight(fabs(d * iw), LINEAR, 1, j);
            ws += kw;
            if (kw != 0.0) {
                wk[nk] = kw;
                off[nk++] = j * CH;
            }
        }
        inv = 1.0 / ws;
        for (q = 0; q < n; q++) {
            const char *a = buf + (size_t)((long long)b.base[q] + OFF - buf_first) * fsize;
            double s[2];
            for (c = 0; c < CH; c++)
                s[c] = wk[0] * RPI_SAMPLE(a, off[0] + c);
            for (u = 1; u < nk; u++) {
                double wu = wk[u];
                for (c = 0; c < CH; c++)
                    s[c] += wu * RPI_SAMPLE(a, off[u] + c);
            }
            put_frame(out, m + q, s, inv, IS_FLOAT, CH);
        }
        return n;
    }
    if (LINEAR) {
        /* the tent: weights inline (measured faster than the call for its
         * 2 or 4 candidates), its sure taps without the select */
        for (q = 0; q < n; q++) {
            double p = P[q], i0 = floor(p), iw = WIDE ? 1.0 / H[q] : 1.0, ws = -0.0;
            for (j = 0; j < T; j++) {
                double d = (i0 + (double)(j + OFF)) - p;
                double kw = tap_weight(fabs(WIDE ? d * iw : d), 1, WIDE, j);
                b.w[j][q] = kw;
                ws += kw;
            }
            b.inv[q] = 1.0 / ws;
            b.base[q] = i0;
        }
        for (q = 0; q < n; q++) {
            const char *a = buf + (size_t)((long long)b.base[q] + OFF - buf_first) * fsize;
            double s[2] = { -0.0, -0.0 };
            RPI_PREFETCH_AHEAD(a);
            for (j = 0; j < T; j++) {
                double wj = b.w[j][q];
                int sure = WIDE ? (j == 1 || j == 2) : j == 0;
                for (c = 0; c < CH; c++) {
                    double pr = wj * RPI_SAMPLE(a, j * CH + c);
                    s[c] += sure || wj != 0.0 ? pr : -0.0;
                }
            }
            put_frame(out, m + q, s, b.inv[q], IS_FLOAT, CH);
        }
        return n;
    }
    batch_weights(P, H, n, &b, 0, WIDE);
    for (q = 0; q < n; q++) {
        const char *a = buf + (size_t)((long long)b.base[q] + OFF - buf_first) * fsize;
        double s[2] = { -0.0, -0.0 };
        if (b.full[q] != 0.0) {
            /* no zero weight: the plain sum */
            for (j = 0; j < T; j++)
                for (c = 0; c < CH; c++)
                    s[c] += b.w[j][q] * RPI_SAMPLE(a, j * CH + c);
        } else {
            for (j = 0; j < T; j++) {
                double wj = b.w[j][q];
                for (c = 0; c < CH; c++) {
                    double pr = wj * RPI_SAMPLE(a, j * CH + c);
                    s[c] += wj != 0.0 ? pr : -0.0;
                }
            }
        }
        put_frame(out, m + q, s, b.inv[q], IS_FLOAT, CH);
    }
    return n;
}

/* The batch for output k, whose position is at P[0]: its class decides. */
static RPI_SPECIALIZE size_t batch_small(const double *P, const double *H, size_t avail,
                                        const void *src, long long buf_first,
                                        long long last_in, void *out, size_t m,
                                        const int LINEAR, const int IS_FLOAT, const int CH,
                                        const int SRC_FLOAT)
{
    if (H[0] <= 1.0)
        return batch_class(P, H, avail, src, buf_first, last_in, out, m, LINEAR, 0,
                           IS_FLOAT, CH, SRC_FLOAT);
    if (H[0] <= 2.0)
        return batch_class(P, H, avail, src, buf_first, last_in, out, m, LINEAR, 1,
                           IS_FLOAT, CH, SRC_FLOAT);
    return 0;
}

/* Outputs from a float stream's input block itself, for one or two
 * channels (see direct()): batch after batch while they can go that way. */
static RPI_SPECIALIZE void small_direct(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made,
                                       const src_view *v, const int LINEAR, const int CH)
{
    long long k = st->k_act, pc_k0 = pos->k0, pc_end = pos->k0 + (long long)pos->n;
    long long last = v->last;
    size_t m = *made;
    if (st->N >= 0 && last > st->N - 1)
        last = st->N - 1;
    if (k < pc_k0)
        return;
    while (m < cap && k < v->m_bound) {
        double p, h;
        size_t avail, nb;
        chunk_position(st, pos, k, &pc_k0, &pc_end, &p, &h);
        avail = (size_t)(pc_end - k);
        if (avail > cap - m)
            avail = cap - m;
        if ((long long)avail > v->m_bound - k)
            avail = (size_t)(v->m_bound - k);
        if (avail > RPI_BATCH)
            avail = RPI_BATCH;
        /* only w = 1 batches: wider ones and Keys measured faster from the
         * double window (their taps are read more than once) */
        nb = pos->h[k - pc_k0] > 1.0 ? 0
             : batch_class(pos->p + (k - pc_k0), pos->h + (k - pc_k0), avail, v->base,
                           v->first, last, out, m, LINEAR, 0, 1, CH, 1);
        if (nb == 0)
            break;
        m += nb;
        k += (long long)nb;
    }
    *made = m;
}

/* Ask for `bytes` of a caller's block from `a` on, a cache line at a
 * time: read in place, wide frames otherwise arrive one miss after another
 * (the window's widening copy had streamed them). */
static RPI_SPECIALIZE void prefetch_frames(uintptr_t a, size_t bytes, const int SRC_FLOAT)
{
#if defined(__GNUC__)
    size_t o;
    if (SRC_FLOAT)
        for (o = 0; o < bytes; o += 64)
            __builtin_prefetch((const void *)(a + o)); /* may lie past the block */
#else
    (void)a;
    (void)bytes;
    (void)SRC_FLOAT;
#endif
}

/* A batch of the wide class (1 < h <= 2) for 3 channels and more: the
 * weights of up to RPI_BATCH outputs in one vectorized loop (the per-output
 * loop below evaluates 2 more candidates each, one at a time), then each
 * output's nonzero taps summed across channels. The same canonical sum.
 * Returns the outputs made, 0 when output k cannot go this way. */
static RPI_SPECIALIZE size_t batch_many(const rp_stream *st, pos_chunk *pos,
                                       const src_view *v, void *out, size_t m,
                                       size_t cap, long long k, long long pc_k0,
                                       long long pc_end, const int LINEAR, const int IS_FLOAT,
                                       const int SRC_FLOAT)
{
    const int T = LINEAR ? 4 : 8, OFF = LINEAR ? -1 : -3;
    const size_t ch = (size_t)st->ch;
    const size_t osize = IS_FLOAT ? sizeof(float) : sizeof(double);
    const size_t fsize = ch * (SRC_FLOAT ? sizeof(float) : sizeof(double));
    const double *P = pos->p + (k - pc_k0), *H = pos->h + (k - pc_k0);
    long long last = v->last;
    double plo, phi;
    const void *xs[8];
    double wt[8];
    batch_w b;
    size_t avail = (size_t)(pc_end - k), n = 0, q;
    int j;
    if (st->N >= 0 && last > st->N - 1)
        last = st->N - 1;
    if (avail > cap - m)
        avail = cap - m;
    if ((long long)avail > v->m_bound - k)
        avail = (size_t)(v->m_bound - k);
    if (avail > RPI_BATCH)
        avail = RPI_BATCH;
    plo = (double)(v->first - OFF);
    phi = (double)(last - OFF - T + 2);
    if (phi > RPI_BATCH_MAX_P)
        phi = RPI_BATCH_MAX_P;
    for (q = 0; q < avail; q++)
        n += (P[q] >= plo) & (P[q] < phi) & (H[q] > 1.0) & (H[q] <= 2.0);
    if (n != avail) {
        n = 0;
        while (n < avail && P[n] >= plo && P[n] < phi && H[n] > 1.0 && H[n] <= 2.0)
            n++;
    }
    if (n == 0)
        return 0;
    if (
        same_fraction(P, H, n, b.base)) {
        /* one set of weights for the batch (see same_body); Keys measured
         * faster through the caller's cache of the last output's taps */
        double ws = -0.0, iw = 1.0 / H[0], i00 = b.base[0], inv;
        size_t off[8];
        int nk = 0, u;
        if (!LINEAR)
            return 0;
        for (j = 0; j < T; j++) {
            double d = (i00 + (double)(j + OFF)) - P[0];
            double kw = tap_weight(fabs(d * iw), LINEAR, 1, j);
            ws += kw;
            if (kw != 0.0) {
                wt[nk] = kw;
                off[nk++] = (size_t)j * fsize;
            }
        }
        inv = 1.0 / ws;
        for (q = 0; q < n; q++) {
            const char *a = v->base + (size_t)((long long)b.base[q] + OFF - v->first) * fsize;
            prefetch_frames((uintptr_t)a + 8 * fsize, 2 * fsize, SRC_FLOAT);
            for (u = 0; u < nk; u++)
                xs[u] = a + off[u];
            emit_inv((char *)out + (m + q) * ch * osize, xs, wt, nk, inv, IS_FLOAT, SRC_FLOAT,
                     st->ch, st->scratch);
        }
        return n;
    }
    batch_weights(P, H, n, &b, LINEAR, 1);
    for (q = 0; q < n; q++) {
        const char *a = v->base + (size_t)((long long)b.base[q] + OFF - v->first) * fsize;
        int nz = 0;
        prefetch_frames((uintptr_t)a + 8 * fsize, 2 * fsize, SRC_FLOAT);
        for (j = 0; j < T; j++) {
            double w = b.w[j][q];
            xs[nz] = a + (size_t)j * fsize;
            wt[nz] = w;
            nz += w != 0.0;
        }
        emit_inv((char *)out + (m + q) * ch * osize, xs, wt, nz, b.inv[q], IS_FLOAT, SRC_FLOAT,
                 st->ch, st->scratch);
    }
    return n;
}
