/*
 * chan_plan.c - what the pump does to a reader's channels (doc/DESIGN.md,
 * "Angles and held channels").
 *
 * Angles: a rotation that
 * wraps at +-180 degrees is a jump of 360 in its samples but no motion at
 * all, and a kernel across that jump would draw a spin through every angle
 * in between. So angles are unwrapped as they are read (each frame moved
 * by whole turns to within half a turn of the previous one), resampled as
 * the continuous curve they are, and wrapped back into the input's own
 * range as they are written.
 *
 * Exactness: a value that needs no turn is not touched (x + 0 is never
 * computed), and a value the output writes inside the input's range is
 * written as it is, so a channel that never wraps comes out exactly as
 * the stream made it.
 *
 * Held channels: a channel the input holds constant is written as that
 * value, bit for bit: every kernel interpolates, so this is what it makes
 * up to its rounding.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chan_plan.h"
#include "quat.h"

chan_plan *chan_plan_new(int channels)
{
    chan_plan *a = calloc(1, sizeof *a);
    size_t n = (size_t)(channels > 0 ? channels : 1);
    if (!a)
        return NULL;
    a->channels = channels;
    a->is_angle = calloc(n, 1);
    a->period = calloc(n, sizeof(double));
    a->lo = calloc(n, sizeof(double));
    a->hi = calloc(n, sizeof(double));
    a->win = calloc(n, sizeof(double));
    a->prev = calloc(n, sizeof(double));
    a->offset = calloc(n, sizeof(double));
    a->held = calloc(n, 1);
    a->held_value = calloc(n, sizeof(double));
    if (!a->is_angle || !a->period || !a->lo || !a->hi || !a->win || !a->prev || !a->offset ||
        !a->held || !a->held_value) {
        chan_plan_free(a);
        return NULL;
    }
    return a;
}

void chan_plan_free(chan_plan *a)
{
    if (!a)
        return;
    free(a->is_angle);
    free(a->period);
    free(a->lo);
    free(a->hi);
    free(a->win);
    free(a->prev);
    free(a->offset);
    free(a->held);
    free(a->held_value);
    free(a->q_idx);
    free(a->q_axes);
    free(a->q_in);
    free(a);
}

void chan_plan_angle(chan_plan *a, int c, double period, double lo, double hi)
{
    double span = hi - lo;
    a->is_angle[c] = 1;
    a->period[c] = period;
    a->lo[c] = lo;
    a->hi[c] = hi;
    /* the window of one turn centered on the range the input used: ±180
     * data stays in ±180, 0..360 data in 0..360 */
    a->win[c] = span < period ? lo - (period - span) / 2 : lo;
}

void chan_plan_hold(chan_plan *a, int c, double v)
{
    a->held[c] = 1;
    a->held_value[c] = v;
}

void chan_plan_in(chan_plan *a, void *buf, long n, int is_double)
{
    size_t ch = (size_t)a->channels, i, c;
    for (i = 0; i < (size_t)n; i++) {
        for (c = 0; c < ch; c++) {
            size_t at = i * ch + c;
            double x, u, p;
            if (!a->is_angle[c])
                continue;
            x = is_double ? ((double *)buf)[at] : (double)((float *)buf)[at];
            p = a->period[c];
            u = a->offset[c] != 0 ? x + a->offset[c] : x;
            if (a->started && fabs(u - a->prev[c]) > p / 2) {
                a->offset[c] -= p * floor((u - a->prev[c]) / p + 0.5);
                u = a->offset[c] != 0 ? x + a->offset[c] : x;
            }
            a->prev[c] = u;
            if (is_double)
                ((double *)buf)[at] = u;
            else
                ((float *)buf)[at] = (float)u;
        }
        a->started = 1;
    }
}

void chan_plan_out(const chan_plan *a, void *buf, long n, int is_double)
{
    size_t ch = (size_t)a->channels, i, c;
    for (i = 0; i < (size_t)n; i++)
        for (c = 0; c < ch; c++) {
            size_t at = i * ch + c;
            double y, p;
            if (a->held[c]) {
                if (is_double)
                    ((double *)buf)[at] = a->held_value[c];
                else
                    ((float *)buf)[at] = (float)a->held_value[c];
                continue;
            }
            if (!a->is_angle[c])
                continue;
            y = is_double ? ((double *)buf)[at] : (double)((float *)buf)[at];
            p = a->period[c];
            if ((y >= a->lo[c] && y <= a->hi[c]) || (y >= a->win[c] && y < a->win[c] + p))
                continue;
            y -= p * floor((y - a->win[c]) / p);
            if (is_double)
                ((double *)buf)[at] = y;
            else
                ((float *)buf)[at] = (float)y;
        }
}

/* ---- quaternion joints (--rotations quat) ------------------------------ */

int chan_plan_quat(chan_plan *a, int joints, const int *idx, const char *axes)
{
    size_t n = (size_t)(joints > 0 ? joints : 1);
    a->q_idx = malloc(3 * n * sizeof *a->q_idx);
    a->q_axes = malloc(3 * n);
    a->q_in = calloc(4 * n, sizeof *a->q_in);
    int j, m, k = 0;
    if (!a->q_idx || !a->q_axes || !a->q_in)
        return -1;
    for (j = 0; j < joints; j++) {
        const int *c = idx + 3 * j;
        /* a joint that never moves stays as it is; one that moves on some
         * axes is one rotation: none of its angles is held on its own */
        if (a->held[c[0]] && a->held[c[1]] && a->held[c[2]])
            continue;
        for (m = 0; m < 3; m++)
            if (a->held[c[m]]) {
                a->held[c[m]] = 0;
                chan_plan_angle(a, c[m], 360.0, a->held_value[c[m]], a->held_value[c[m]]);
            }
        memcpy(a->q_idx + 3 * k, c, 3 * sizeof *c);
        memcpy(a->q_axes + 3 * k, axes + 3 * j, 3);
        k++;
    }
    a->quats = k;
    return 0;
}

int chan_plan_proc_channels(const chan_plan *a)
{
    return a->channels + 4 * a->quats;
}

void chan_plan_expand(chan_plan *a, const double *src, double *dst, long n)
{
    size_t C = (size_t)a->channels, P = (size_t)chan_plan_proc_channels(a), i;
    int j, m;
    for (i = 0; i < (size_t)n; i++) {
        const double *f = src + i * C;
        double *o = dst + i * P;
        memcpy(o, f, C * sizeof *o);
        for (j = 0; j < a->quats; j++) {
            double e[3], q[4], *prev = a->q_in + 4 * j, dot = 0;
            for (m = 0; m < 3; m++)
                e[m] = f[a->q_idx[3 * j + m]];
            quat_from_euler(e, a->q_axes + 3 * j, q);
            /* q and -q are one rotation: keep each on the side of the one
             * before, so that the kernel blends the short way */
            for (m = 0; m < 4; m++)
                dot += q[m] * prev[m];
            if (a->q_in_started && dot < 0)
                for (m = 0; m < 4; m++)
                    q[m] = -q[m];
            memcpy(prev, q, sizeof q);
            memcpy(o + C + 4 * (size_t)j, q, sizeof q);
        }
        a->q_in_started = 1;
    }
}

/* Where the blended quaternion and the blended angles are one rotation
 * within 1e-7 rad (|q . q_e| >= 1 - 1e-15), the angles are kept as they
 * are: between two frames of one axis's turn, and on every frame of a
 * v = 1 run, whose angles are then the input's, bit for bit. */
#define SAME_ROTATION (1.0 - 1e-15)

void chan_plan_reduce(const chan_plan *a, const void *src, void *dst, long n, int is_double)
{
    size_t C = (size_t)a->channels, P = (size_t)chan_plan_proc_channels(a), i, sz;
    int j, m;
    sz = is_double ? sizeof(double) : sizeof(float);
    for (i = 0; i < (size_t)n; i++) {
        const char *f = (const char *)src + i * P * sz;
        char *o = (char *)dst + i * C * sz;
        memcpy(o, f, C * sz);
        for (j = 0; j < a->quats; j++) {
            double q[4], qe[4], norm = 0, e[3], near[3], dot = 0;
            /* the angles blended on their own (unwrapped): the output's
             * branch is the one nearest them, a function of the frame
             * alone, so ranges and threads give the same angles */
            for (m = 0; m < 3; m++) {
                size_t at = (size_t)a->q_idx[3 * j + m];
                near[m] = is_double ? ((const double *)f)[at] : ((const float *)f)[at];
            }
            for (m = 0; m < 4; m++) {
                size_t at = C + 4 * (size_t)j + (size_t)m;
                q[m] = is_double ? ((const double *)f)[at] : ((const float *)f)[at];
                norm += q[m] * q[m];
            }
            norm = sqrt(norm);
            if (!(norm > 0 && isfinite(norm)))
                continue;   /* opposite rotations blended: no direction; the angles' own */
            for (m = 0; m < 4; m++)
                q[m] /= norm;
            quat_from_euler(near, a->q_axes + 3 * j, qe);
            for (m = 0; m < 4; m++)
                dot += q[m] * qe[m];
            if (fabs(dot) >= SAME_ROTATION)
                continue;
            euler_from_quat(q, a->q_axes + 3 * j, near, e);
            for (m = 0; m < 3; m++) {
                size_t at = (size_t)a->q_idx[3 * j + m];
                if (is_double)
                    ((double *)o)[at] = e[m];
                else
                    ((float *)o)[at] = (float)e[m];
            }
        }
    }
}
