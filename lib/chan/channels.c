/*
 * channels.c - rp_channels: what a resampling does to channels that are
 * not plain numbers (doc/DESIGN.md, "Angles and held channels"; the
 * command line's pump, Python's retime and the Blender add-on all run it
 * around the stream).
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

#include "channels.h"
#include "quat.h"

rp_channels *rp_channels_new(int channels)
{
    rp_channels *a;
    size_t n = (size_t)(channels > 0 ? channels : 1);
    if (channels < 1 || channels > RP_MAX_CHANNELS)
        return NULL;
    a = calloc(1, sizeof *a);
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
    a->is_quat = calloc(n, 1);
    if (!a->is_angle || !a->period || !a->lo || !a->hi || !a->win || !a->prev || !a->offset ||
        !a->held || !a->held_value || !a->is_quat) {
        rp_channels_free(a);
        return NULL;
    }
    return a;
}

void rp_channels_free(rp_channels *a)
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
    free(a->qg_idx);
    free(a->qg_prev);
    free(a->is_quat);
    free(a);
}

static void set_angle(rp_channels *a, int c, double period, double lo, double hi)
{
    double span = hi - lo;
    a->is_angle[c] = 1;
    a->period[c] = period;
    a->lo[c] = lo;
    a->hi[c] = hi;
    /* the window of one turn centered on the range the input used: ±180
     * data stays in ±180, 0..360 data in 0..360 */
    a->win[c] = lo == -HUGE_VAL ? hi - period : span < period ? lo - (period - span) / 2 : lo;
}

/* [lo, hi] may be unbounded on a side (-inf, inf): outputs on that side
 * stay unwrapped (a curve an editor draws goes on turning). */
static int is_range(double lo, double hi)
{
    return lo <= hi && lo < HUGE_VAL && hi > -HUGE_VAL;
}

int rp_channels_set_angle(rp_channels *a, int c, double period, double lo, double hi)
{
    if (!a || c < 0 || c >= a->channels || !(period > 0 && period <= 1e300) ||
        !is_range(lo, hi) || a->used || a->is_quat[c])
        return RP_ERR_ARG;
    set_angle(a, c, period, lo, hi);
    return RP_OK;
}

int rp_channels_set_held(rp_channels *a, int c, double v)
{
    if (!a || c < 0 || c >= a->channels || a->used || a->quats || a->is_quat[c])
        return RP_ERR_ARG;
    a->held[c] = 1;
    a->held_value[c] = v;
    return RP_OK;
}

int rp_channels_kind(const rp_channels *a, int c)
{
    if (!a || c < 0 || c >= a->channels)
        return RP_ERR_ARG;
    return a->held[c] ? RP_CHANNEL_HELD : a->is_angle[c] ? RP_CHANNEL_ANGLE
         : a->is_quat[c] ? RP_CHANNEL_QUATERNION : RP_CHANNEL_PLAIN;
}

/* A frame's quaternion groups (the frame at buf + at), each turned to the
 * side of the one before: q and -q are one rotation, and the kernel then
 * blends the short way. A value is negated, never otherwise changed. */
static void quats_in(rp_channels *a, void *buf, size_t at, int is_double)
{
    int g, m;
    for (g = 0; g < a->qgroups; g++) {
        double q[4], *prev = a->qg_prev + 4 * g, dot = 0;
        const int *c = a->qg_idx + 4 * g;
        for (m = 0; m < 4; m++) {
            q[m] = is_double ? ((double *)buf)[at + (size_t)c[m]]
                             : (double)((float *)buf)[at + (size_t)c[m]];
            dot += q[m] * prev[m];
        }
        if (a->qg_started && dot < 0)
            for (m = 0; m < 4; m++) {
                q[m] = -q[m];
                if (is_double)
                    ((double *)buf)[at + (size_t)c[m]] = q[m];
                else
                    ((float *)buf)[at + (size_t)c[m]] = -((float *)buf)[at + (size_t)c[m]];
            }
        memcpy(prev, q, sizeof q);
    }
    a->qg_started = a->qgroups > 0;
}

/* A frame's quaternion groups written as unit quaternions (a group whose
 * length is 0 or not finite is left as it is: no direction to keep). */
static void quats_out(const rp_channels *a, void *buf, size_t at, int is_double)
{
    int g, m;
    for (g = 0; g < a->qgroups; g++) {
        double q[4], norm = 0;
        const int *c = a->qg_idx + 4 * g;
        for (m = 0; m < 4; m++) {
            q[m] = is_double ? ((double *)buf)[at + (size_t)c[m]]
                             : (double)((float *)buf)[at + (size_t)c[m]];
            norm += q[m] * q[m];
        }
        norm = sqrt(norm);
        if (!(norm > 0 && isfinite(norm)))
            continue;
        for (m = 0; m < 4; m++) {
            if (is_double)
                ((double *)buf)[at + (size_t)c[m]] = q[m] / norm;
            else
                ((float *)buf)[at + (size_t)c[m]] = (float)(q[m] / norm);
        }
    }
}

int rp_channels_set_quaternions(rp_channels *a, int groups, const int *idx)
{
    size_t n = (size_t)(groups > 0 ? groups : 1);
    int g, m, k;
    if (!a || groups < 0 || (groups > 0 && !idx) || a->used || a->qg_idx)
        return RP_ERR_ARG;
    for (g = 0; g < 4 * groups; g++) {
        int c = idx[g];
        if (c < 0 || c >= a->channels || a->held[c] || a->is_angle[c])
            return RP_ERR_ARG;
        for (k = 0; k < g; k++)
            if (idx[k] == c)
                return RP_ERR_ARG;
    }
    a->qg_idx = malloc(4 * n * sizeof *a->qg_idx);
    a->qg_prev = calloc(4 * n, sizeof *a->qg_prev);
    if (!a->qg_idx || !a->qg_prev) {
        free(a->qg_idx);
        free(a->qg_prev);
        a->qg_idx = NULL;
        a->qg_prev = NULL;
        return RP_ERR_NOMEM;
    }
    for (g = 0; g < groups; g++)
        for (m = 0; m < 4; m++) {
            a->qg_idx[4 * g + m] = idx[4 * g + m];
            a->is_quat[idx[4 * g + m]] = 1;
        }
    a->qgroups = groups;
    return RP_OK;
}

void rp_channels_in(rp_channels *a, void *buf, long n, rp_sample type)
{
    size_t ch = (size_t)a->channels, i, c;
    const int is_double = type == RP_SAMPLE_DOUBLE;
    a->used = 1;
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
        quats_in(a, buf, i * ch, is_double);
    }
}

void rp_channels_out(const rp_channels *a, void *buf, long n, rp_sample type)
{
    size_t ch = (size_t)a->channels, i, c;
    const int is_double = type == RP_SAMPLE_DOUBLE;
    for (i = 0; i < (size_t)n; i++) {
        quats_out(a, buf, i * ch, is_double);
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
}

/* ---- quaternion joints (--rotations quat) ------------------------------ */

int rp_channels_set_rotations(rp_channels *a, int joints, const int *idx, const char *axes)
{
    size_t n = (size_t)(joints > 0 ? joints : 1);
    int j, m, k = 0;
    if (!a || joints < 0 || (joints > 0 && (!idx || !axes)) || a->used || a->q_idx)
        return RP_ERR_ARG;
    for (j = 0; j < 3 * joints; j++)
        if (idx[j] < 0 || idx[j] >= a->channels || a->is_quat[idx[j]] ||
            (axes[j] != 'X' && axes[j] != 'Y' && axes[j] != 'Z'))
            return RP_ERR_ARG;
    a->q_idx = malloc(3 * n * sizeof *a->q_idx);
    a->q_axes = malloc(3 * n);
    a->q_in = calloc(4 * n, sizeof *a->q_in);
    if (!a->q_idx || !a->q_axes || !a->q_in)
        return RP_ERR_NOMEM;
    for (j = 0; j < joints; j++) {
        const int *c = idx + 3 * j;
        /* a joint that never moves stays as it is; one that moves on some
         * axes is one rotation: none of its angles is held on its own */
        if (a->held[c[0]] && a->held[c[1]] && a->held[c[2]])
            continue;
        for (m = 0; m < 3; m++)
            if (a->held[c[m]]) {
                a->held[c[m]] = 0;
                set_angle(a, c[m], 360.0, a->held_value[c[m]], a->held_value[c[m]]);
            }
        memcpy(a->q_idx + 3 * k, c, 3 * sizeof *c);
        memcpy(a->q_axes + 3 * k, axes + 3 * j, 3);
        k++;
    }
    a->quats = k;
    return RP_OK;
}

int rp_channels_wide(const rp_channels *a)
{
    return a ? a->channels + 4 * a->quats : RP_ERR_ARG;
}

void rp_channels_expand(rp_channels *a, const double *src, double *dst, long n)
{
    a->used = 1;
    size_t C = (size_t)a->channels, P = (size_t)rp_channels_wide(a), i;
    int j, m;
    for (i = 0; i < (size_t)n; i++) {
        const double *f = src + i * C;
        double *o = dst + i * P;
        memcpy(o, f, C * sizeof *o);
        for (j = 0; j < a->quats; j++) {
            double e[3], q[4], *prev = a->q_in + 4 * j, dot = 0;
            for (m = 0; m < 3; m++)
                e[m] = f[a->q_idx[3 * j + m]];
            rpi_quat_from_euler(e, a->q_axes + 3 * j, q);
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

void rp_channels_reduce(const rp_channels *a, const void *src, void *dst, long n, rp_sample type)
{
    size_t C = (size_t)a->channels, P = (size_t)rp_channels_wide(a), i, sz;
    const int is_double = type == RP_SAMPLE_DOUBLE;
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
            rpi_quat_from_euler(near, a->q_axes + 3 * j, qe);
            for (m = 0; m < 4; m++)
                dot += q[m] * qe[m];
            if (fabs(dot) >= SAME_ROTATION)
                continue;
            rpi_euler_from_quat(q, a->q_axes + 3 * j, near, e);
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
