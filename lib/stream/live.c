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
 *
 * The head follows that position while the lag allows (FOLLOW). Where the
 * lag would run out (above speed 1) or past max_lag (below it), it leaves
 * the control early and glides to pace along a cubic in speed (CATCH):
 * from its speed u0 and slope a there to speed 1 and slope 0 over T
 * frames, T set so that the lag it eats (or builds), (u0 - 1) T / 2 + a
 * T^2 / 12, lands it at the end's lag: speed and slope continuous, the
 * position and the kernel's width without a jump. Then it waits at pace
 * (PACE) until the control comes back to it (a speed <= 1 at the low end,
 * >= 1 at the high end), or, during a glide, crosses the head's speed.
 * The ends stay hard: a head that finds itself past one is held there.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernel.h"
#include "time_map.h"
#include "reparam.h"

#define WIDEST (RP_LIVE_MAX_SPEED + 1.0) /* the widest kernel (speed + LFO) */
#define MAX_LAG_LIMIT (1LL << 31)
#define GLIDE_SECONDS 0.25  /* the longest glide to pace                  */

enum { FOLLOW, CATCH, PACE };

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
    /* the head: FOLLOW the control, CATCH up along a glide, or PACE at an
     * end; dir +1 where the lag ran low, -1 where it ran high */
    int mode, dir;
    long long kc;               /* the glide: from frame kc, over T frames */
    long double pc, tc_end;     /* its start's position; kc + T            */
    double u0, ga, gc2, gc3, gT;/* u(t) = u0 + t (ga + t (gc2 + t gc3))    */
    long double pp, kp;         /* PACE: p(k) = pp + (k - kp)              */
    double glide;               /* the longest glide, frames               */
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

/* The speed the control asks at frame t (the ramp and the LFO). */
static double request(const rp_live *L, long long t)
{
    return ctrl_speed(L, t) + lfo_speed(L, t);
}

/* The head at frame t: its position and speed, by its mode. */
static long double head(const rp_live *L, long long t, double *u)
{
    if (L->mode == CATCH) {
        long double x = (long double)(t - L->kc);
        if (x > (long double)L->gT)
            x = (long double)L->gT;
        if (u)
            *u = (double)((long double)L->u0 +
                          x * ((long double)L->ga + x * ((long double)L->gc2 + x * L->gc3)));
        return L->pc + x * ((long double)L->u0 +
                            x * ((long double)L->ga / 2.0L +
                                 x * ((long double)L->gc2 / 3.0L + x * (long double)L->gc3 / 4.0L)));
    }
    if (L->mode == PACE) {
        if (u)
            *u = 1.0;
        return L->pp + ((long double)t - L->kp);
    }
    if (u)
        *u = request(L, t);
    return position(L, t);
}

/* The least lag (frames) a head of speed u needs: its kernel's taps reach
 * floor(p) + r + 1, which must be a frame already in. */
static double lag_needed(const rp_live *L, double u)
{
    double a = fabs(u), w = a > 1.0 ? (a < WIDEST ? a : WIDEST) : 1.0;
    return w == 1.0 ? (double)(L->r1 + 1) : ceil(L->kern.d->support * w) + 1.0;
}

/* The glide's length that eats (dir +1) or builds (-1) a lag of M from
 * speed u and slope a: dir ((u - 1) T / 2 + a T^2 / 12) = M; a negative
 * answer where none does (the control turns back first). */
static double glide_length(int dir, double u, double a, double M)
{
    double b = dir * (u - 1.0) / 2.0, c = dir * a / 12.0, disc;
    if (M <= 0.0)
        return 0.0;
    disc = b * b + 4.0 * c * M;
    if (disc < 0.0 || b + sqrt(disc) <= 0.0)
        return -1.0;
    return 2.0 * M / (b + sqrt(disc));
}

/* Start a glide at frame k from p, u, slope a over T frames. */
static void start_glide(rp_live *L, long long k, long double p, double u, double a, double T,
                        int dir)
{
    double d = 1.0 - u;
    L->mode = CATCH;
    L->dir = dir;
    L->kc = k;
    L->pc = p;
    L->u0 = u;
    L->ga = a;
    L->gT = T;
    L->gc2 = (3.0 * d - 2.0 * a * T) / (T * T);
    L->gc3 = (a * T - 2.0 * d) / (T * T * T);
    L->tc_end = (long double)k + (long double)T;
}

static void start_pace(rp_live *L, long double k, long double p, int dir)
{
    L->mode = PACE;
    L->dir = dir;
    L->kp = k;
    L->pp = p;
}

static void steer_mode(rp_live *L, long long k);

/* The head's state for frame k, before it is read (steer_mode), then held
 * inside the ends: past the newest frame the kernel can use (a glide keeps
 * the head short of it; a control that jumps can still get there) it
 * waits there at pace with the narrow kernel, past the buffer's far end
 * it is pulled along at pace. */
static void steer(rp_live *L, long long k)
{
    double u, a, w;
    long long r;
    long double p;
    steer_mode(L, k);
    p = head(L, k, &u);
    a = fabs(u);
    w = a > 1.0 ? (a < WIDEST ? a : WIDEST) : 1.0;
    r = w == 1.0 ? L->r1 : (long long)ceil(L->kern.d->support * w);
    if (p > (long double)(k - r - 1))
        start_pace(L, (long double)k, (long double)(k - L->r1 - 1), 1);
    else if (p < (long double)(k - L->max_lag))
        start_pace(L, (long double)k, (long double)(k - L->max_lag), -1);
}

/* The head's state as frame k will read it, for the queries: steered on a
 * copy (steering changes only the small state, never the ring). */
static long double head_next(const rp_live *L, double *u)
{
    rp_live c = *L;
    steer(&c, c.k);
    return head(&c, c.k, u);
}

/* The head's mode for frame k: a glide that is over waits at pace; a
 * control that comes back to the head takes it again; a lag about to run
 * out starts a glide. */
static void steer_mode(rp_live *L, long long k)
{
    double u, v;
    long double p;
    if (L->mode == CATCH && (long double)k >= L->tc_end) {
        long double pe = L->pc + (long double)L->gT *
                                     ((long double)L->u0 +
                                      (long double)L->gT *
                                          ((long double)L->ga / 2.0L +
                                           (long double)L->gT * ((long double)L->gc2 / 3.0L +
                                                                 (long double)L->gT *
                                                                     (long double)L->gc3 / 4.0L)));
        start_pace(L, L->tc_end, pe, L->dir);
    }
    if (L->mode != FOLLOW) {
        p = head(L, k, &u);
        v = request(L, k);
        if ((L->dir > 0 && (L->mode == PACE ? v <= 1.0 : v < u)) ||
            (L->dir < 0 && (L->mode == PACE ? v >= 1.0 : v > u))) {
            L->mode = FOLLOW;
            anchor(L, k, p);
        }
        return;
    }
    p = position(L, k);
    u = request(L, k);
    if (u != 1.0) {
        int dir = u > 1.0 ? 1 : -1;
        double a = request(L, k + 1) - u, lag = (double)((long double)k - p), M, T, d = 1.0 - u;
        if (dir > 0)
            M = lag - (lag_needed(L, u) + 1.0);   /* the glide ends on this lag */
        else
            M = (double)(L->max_lag - 1) - lag;
        /* the glide's start slope: the control's where it points to pace
         * and is gentle enough for a glide that never overshoots (a cubic
         * from u to 1 with end slope 0 is monotone for a start slope up to
         * 3 (1 - u) / T); where it points away, 0 (the speed turns at the
         * glide's start, continuous, its slope not) */
        if (a * d <= 0.0) {
            a = 0.0;
            T = glide_length(dir, u, a, M);
        } else {
            T = glide_length(dir, u, a, M);
            if (T > 0.0 && fabs(a) * T > 3.0 * fabs(d)) {
                T = 4.0 * M / fabs(d);
                a = 3.0 * d / T;
            }
        }
        if (T >= 0.0 && T <= L->glide) {
            if (T < 1.0)
                start_pace(L, (long double)k, p, dir);
            else
                start_glide(L, k, p, u, a, T, dir);
        }
    }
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
    L->glide = fmax(1.0, floor(GLIDE_SECONDS * rate));
    L->mode = FOLLOW;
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
    p = head(L, L->k, NULL);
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
    p = head(L, L->k, NULL);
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
    long double p;
    double v, a, w, inv_w, wsum = -0.0, f, g;
    long long r, i0, i, lo;
    const float *x;
    size_t c;
    steer(L, k);
    p = head(L, k, &v);
    a = fabs(v);
    w = a > 1.0 ? (a < WIDEST ? a : WIDEST) : 1.0;
    r = w == 1.0 ? L->r1 : (long long)ceil(L->kern.d->support * w);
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
        out[c] = wsum != 0.0 ? rpi_to_float(L->acc[c] * (1.0 / wsum) * g) : 0.0f;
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
    return L ? (double)head_next(L, NULL) : NAN;
}

int rp_live_head(const rp_live *L, long long *frame, double *fraction)
{
    long double p, f;
    if (!L || !frame || !fraction)
        return RP_ERR_ARG;
    p = head_next(L, NULL);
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
    double u;
    if (!L)
        return NAN;
    head_next(L, &u);
    return u;
}

size_t rp_live_memory(const rp_live *L)
{
    if (!L)
        return 0;
    return sizeof *L + (size_t)L->ring_frames * 2 * (size_t)L->ch * sizeof(float) +
           (size_t)L->ch * sizeof(double) + rpi_kernel_memory(&L->kern);
}
