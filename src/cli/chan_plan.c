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

#include "cli.h"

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
