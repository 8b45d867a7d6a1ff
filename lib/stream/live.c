/*
 * live.c - the live stream (doc/DESIGN.md, "The live stream"): varispeed
 * whose output keeps pace with its input. Each output frame k is read at
 * the head's position p(k) from a ring of past input, through the
 * kernel, as the stream's generic path sums (taps ascending from -0.0,
 * zero weights left out, normalized by the weights' sum).
 *
 * The position is a closed form since the last anchor (the last control
 * event, or the last frame the head was held at an end of the buffer):
 *   p(k) = p_a + G(k) - G(k_a) + Lfo(k) - Lfo(k_a)
 * with G the integral of the piecewise-linear control speed (a ramp from
 * v0 to v1 over R frames from the event at e, then v1) and Lfo the
 * integral of depth sin(2 pi c t), both in long double: nothing is summed
 * frame by frame, so nothing drifts. Control events take effect at the
 * frame they are given before, so the bytes depend on the events' frames,
 * not on the blocks.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernel.h"
#include "time_map.h"
#include "reparam.h"

#define WIDEST (RP_LIVE_MAX_SPEED + 1.0) /* the widest kernel (speed + LFO) */
#define MAX_LAG_LIMIT (1LL << 31)

struct rp_live {
    kernel kern;
    int ch;
    double rate;
    long long latency, max_lag;
    long long ring_frames;      /* B: each frame at k mod B and k mod B + B */
    float *ring;
    double *acc;
    long long r1, r_max;        /* candidate half-ranges at w = 1, widest   */
    long long k;                /* the next frame                          */
    /* the anchor: the head at frame ka, and the integrals there */
    long long ka;
    long double pa, g_ka, lfo_ka;
    /* the control: from frame e, v0 -> v1 over R frames, then v1 */
    long long e, R;
    double v0, v1;
    /* the LFO (map_lfo.c's): depth times its shape at c t, c in cycles a
     * frame */
    long double lfo_c;
    double lfo_depth;
    rp_lfo_shape lfo_shape;
    int tape;
};

/* The integral of the control speed from e to frame t. */
/* floor(p) as an integer (floorl costs as much as a frame's sums). */
static long long floor_ll(long double p)
{
    long long i = (long long)p;
    return (long double)i > p ? i - 1 : i;
}

static long double ctrl_integral(const rp_live *L, long long t)
{
    long double d = (long double)(t - L->e);
    if (L->R > 0 && t - L->e <= L->R)
        return (long double)L->v0 * d +
               ((long double)L->v1 - L->v0) * d * d / (2.0L * (long double)L->R);
    return (L->R > 0 ? ((long double)L->v0 + L->v1) * (long double)L->R / 2.0L : 0.0L) +
           (long double)L->v1 * (d - (long double)L->R);
}

static double ctrl_speed(const rp_live *L, long long t)
{
    if (L->R > 0 && t - L->e < L->R)
        return L->v0 + (L->v1 - L->v0) * (double)(t - L->e) / (double)L->R;
    return L->v1;
}

/* The integral of the LFO's speed up to frame t, and its speed there:
 * the map's LFO (map_lfo.c), the same closed forms for both shapes. */
static long double lfo_integral(const rp_live *L, long long t)
{
    long double offset;
    double speed;
    if (L->lfo_depth == 0.0 || L->lfo_c == 0.0L)
        return 0.0L;
    rpi_lfo_shape_at(L->lfo_shape, L->lfo_c, L->lfo_depth, (long double)t, &offset, &speed);
    return offset;
}

static double lfo_speed(const rp_live *L, long long t)
{
    long double offset;
    double speed;
    if (L->lfo_depth == 0.0 || L->lfo_c == 0.0L)
        return 0.0;
    rpi_lfo_shape_at(L->lfo_shape, L->lfo_c, L->lfo_depth, (long double)t, &offset, &speed);
    return speed;
}

static long double position(const rp_live *L, long long t)
{
    return L->pa + (ctrl_integral(L, t) - L->g_ka) + (lfo_integral(L, t) - L->lfo_ka);
}

/* Anchor the head at p at frame t, under the control and LFO in force
 * from t on. */
static void anchor(rp_live *L, long long t, long double p)
{
    L->ka = t;
    L->pa = p;
    L->g_ka = ctrl_integral(L, t);
    L->lfo_ka = lfo_integral(L, t);
}

rp_live *rp_live_new(int channels, rp_kernel kernel, double rate, long long latency,
                     long long max_lag, int *error)
{
    rp_live *L;
    const kernel_desc *kd;
    int dummy, rc;
    if (!error)
        error = &dummy;
    if (kernel == RP_KERNEL_DEFAULT)
        kernel = rp_kernel_default(rate);
    kd = rpi_kernel_find(kernel);
    if (!kd || channels < 1 || channels > RP_MAX_CHANNELS || !(rate > 0) || latency < 0 ||
        max_lag < latency || max_lag > MAX_LAG_LIMIT) {
        *error = RP_ERR_ARG;
        return NULL;
    }
    L = calloc(1, sizeof *L);
    if (!L) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    rc = rpi_kernel_init(&L->kern, kd);
    if (rc != RP_OK) {
        rp_live_free(L);
        *error = rc;
        return NULL;
    }
    L->ch = channels;
    L->rate = rate;
    L->r1 = (long long)ceil(kd->support);
    L->r_max = (long long)ceil(kd->support * WIDEST);
    /* at pace the head's taps reach floor(p) + r1 + 1 <= the newest frame */
    L->latency = latency > L->r1 + 1 ? latency : L->r1 + 1;
    L->max_lag = max_lag > L->latency ? max_lag : L->latency;
    L->ring_frames = L->max_lag + 2 * L->r_max + 8;
    L->ring = calloc((size_t)L->ring_frames * 2 * (size_t)channels, sizeof *L->ring);
    L->acc = malloc((size_t)channels * sizeof *L->acc);
    if (!L->ring || !L->acc) {
        rp_live_free(L);
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    L->v0 = L->v1 = 1.0;
    anchor(L, 0, -(long double)L->latency);
    *error = RP_OK;
    return L;
}

void rp_live_free(rp_live *L)
{
    if (!L)
        return;
    rpi_kernel_fini(&L->kern);
    free(L->ring);
    free(L->acc);
    free(L);
}

int rp_live_set_speed(rp_live *L, double speed, long long ramp)
{
    long double p;
    double now;
    if (!L || !(fabs(speed) <= RP_LIVE_MAX_SPEED) || ramp < 0 || ramp > (1LL << 50))
        return RP_ERR_ARG;
    p = position(L, L->k);
    now = ctrl_speed(L, L->k);
    L->e = L->k;
    L->v0 = now;
    L->v1 = speed;
    L->R = ramp;
    anchor(L, L->k, p);
    return RP_OK;
}

int rp_live_set_lfo(rp_live *L, double hz, double depth, rp_lfo_shape shape)
{
    long double p;
    if (!L || !(hz >= 0 && hz <= L->rate / 4) || !(depth >= 0 && depth <= 1) ||
        (shape != RP_LFO_SINE && shape != RP_LFO_TRIANGLE))
        return RP_ERR_ARG;
    p = position(L, L->k);
    L->lfo_c = (long double)hz / (long double)L->rate;
    L->lfo_depth = depth;
    L->lfo_shape = shape;
    anchor(L, L->k, p);
    return RP_OK;
}

int rp_live_set_tape(rp_live *L, int on)
{
    if (!L)
        return RP_ERR_ARG;
    L->tape = on != 0;
    return RP_OK;
}

/* Output frame k (its input frame already in the ring) into out. */
static void one_frame(rp_live *L, float *out)
{
    const long long k = L->k, B = L->ring_frames;
    const size_t ch = (size_t)L->ch;
    long double p = position(L, k);
    double v = ctrl_speed(L, k) + lfo_speed(L, k), a = fabs(v), w, inv_w, wsum = -0.0, f, g;
    long long r, i0, i, lo;
    const float *x;
    size_t c;
    w = a > 1.0 ? (a < WIDEST ? a : WIDEST) : 1.0;
    r = w == 1.0 ? L->r1 : (long long)ceil(L->kern.d->support * w);
    if (p > (long double)(k - r - 1)) {
        /* no lag left: the head waits at the newest frame, at pace */
        p = (long double)(k - L->r1 - 1);
        w = 1.0;
        r = L->r1;
        anchor(L, k, p);
    } else if (p < (long double)(k - L->max_lag)) {
        /* the buffer's far end: the head is pulled along at pace */
        p = (long double)(k - L->max_lag);
        anchor(L, k, p);
    }
    inv_w = w == 1.0 ? 1.0 : 1.0 / w;
    i0 = floor_ll(p);
    f = (double)(p - (long double)i0);
    if (f >= 1.0) {
        /* a fraction just under 1 in long double rounds to 1 in double */
        i0++;
        f = 0.0;
    }
    lo = i0 - r;
    for (c = 0; c < ch; c++)
        L->acc[c] = -0.0;
    /* frames lo .. lo + 2r + 1, contiguous in the doubled ring */
    x = L->ring + (size_t)(((lo % B) + B) % B) * ch;
    for (i = 0; i <= 2 * r + 1; i++, x += ch) {
        double wt = kernel_weight(&L->kern, ((double)(i - r) - f) * inv_w);
        if (wt == 0.0)
            continue;
        wsum += wt;
        if (lo + i < 0)
            continue;   /* before the first input: silence */
        for (c = 0; c < ch; c++)
            L->acc[c] += wt * (double)x[c];
    }
    g = L->tape && a < 1.0 ? a : 1.0;
    for (c = 0; c < ch; c++)
        out[c] = wsum != 0.0 ? (float)(L->acc[c] * (1.0 / wsum) * g) : 0.0f;
}

int rp_live_process(rp_live *L, const float *in, float *out, size_t n)
{
    size_t j, ch;
    if (!L || (n > 0 && (!in || !out)))
        return RP_ERR_ARG;
    ch = (size_t)L->ch;
    for (j = 0; j < n; j++) {
        size_t at = (size_t)(L->k % L->ring_frames) * ch;
        memcpy(L->ring + at, in + j * ch, ch * sizeof *in);
        memcpy(L->ring + at + (size_t)L->ring_frames * ch, in + j * ch, ch * sizeof *in);
        one_frame(L, out + j * ch);
        L->k++;
    }
    return RP_OK;
}

long long rp_live_latency(const rp_live *L)
{
    return L ? L->latency : -1;
}

double rp_live_position(const rp_live *L)
{
    return L ? (double)position(L, L->k) : NAN;
}

int rp_live_head(const rp_live *L, long long *frame, double *fraction)
{
    long double p, f;
    if (!L || !frame || !fraction)
        return RP_ERR_ARG;
    p = position(L, L->k);
    f = floorl(p);
    *frame = (long long)f;
    *fraction = (double)(p - f);
    if (*fraction >= 1.0) {
        /* just under 1 in long double, 1 in double: the next frame */
        (*frame)++;
        *fraction = 0.0;
    }
    return RP_OK;
}

double rp_live_speed(const rp_live *L)
{
    return L ? ctrl_speed(L, L->k) + lfo_speed(L, L->k) : NAN;
}

size_t rp_live_memory(const rp_live *L)
{
    if (!L)
        return 0;
    return sizeof *L + (size_t)L->ring_frames * 2 * (size_t)L->ch * sizeof(float) +
           (size_t)L->ch * sizeof(double) + rpi_kernel_memory(&L->kern);
}
