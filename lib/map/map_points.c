/*
 * map_points.c - the breakpoints of a velocity curve as the map builds
 * from them (doc/DESIGN.md, "The time map"): units resolved to frames,
 * values and order checked with messages that quote what the user wrote
 * ("NAME:LINE: ..."), and the velocity either side of a point, which is
 * how the pieces (map.c, map_output.c) read a polygon with steps.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "time_map.h"

#define V_MIN RP_VELOCITY_MIN
#define V_MAX RP_VELOCITY_MAX
#define T_MAX 9007199254740992.0 /* 2^53 frames: beyond, frames are not exact */

/* Velocity just after s and just before s, on the breakpoints t[], v[]
 * (a step at s has both values; the curve holds its end values outside). */
double rpi_v_after(const double *t, const double *v, size_t n, double s)
{
    size_t j;
    if (s < t[0])
        return v[0];
    if (s >= t[n - 1])
        return v[n - 1];
    j = rpi_interval_of(t, n, s); /* the last j with t[j] <= s */
    if (t[j] == s)
        return v[j];
    return v[j] + (v[j + 1] - v[j]) * ((s - t[j]) / (t[j + 1] - t[j]));
}

double rpi_v_before(const double *t, const double *v, size_t n, double s)
{
    size_t lo = 0, hi = n - 1, j;
    if (s <= t[0])
        return v[0];
    if (s > t[n - 1])
        return v[n - 1];
    while (lo < hi) { /* first j with t[j] >= s */
        size_t mid = (lo + hi) / 2;
        if (t[mid] >= s)
            hi = mid;
        else
            lo = mid + 1;
    }
    j = lo;
    if (t[j] == s)
        return v[j];
    return v[j - 1] + (v[j] - v[j - 1]) * ((s - t[j - 1]) / (t[j] - t[j - 1]));
}

int rpi_map_set_error(char *err, size_t size, int code, const char *name, long line,
                      const char *msg)
{
    if (line > 0)
        snprintf(err, size, "%s:%ld: %s", name, line, msg);
    else
        snprintf(err, size, "%s: %s", name, msg);
    return code;
}

/* The end a percentage or an end-relative time counts from, in frames:
 * the input's length, or in output mode (times are output times) the
 * output's, known only where a length is given. 0, or -1 with *rc and the
 * message. */
static int end_of(const rp_map_config *cfg, const rpi_point *pt, const char *name,
                  const char *what, double *end, char *err, size_t err_size, int *rc)
{
    char msg[256];
    if (cfg->mode == RP_MODE_OUTPUT) {
        if (cfg->rescale == RP_RESCALE_LENGTH) {
            *end = (double)cfg->length;
            return 0;
        }
        snprintf(msg, sizeof msg,
                 "time %s is %s: in output mode times are output times, and the output's "
                 "length is known only when given (--length or --duration; or give s, ms "
                 "or f)", pt->time_text, what);
        *rc = rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        return -1;
    }
    if (cfg->frames < 0) {
        snprintf(msg, sizeof msg, "time %s is %s: the input length is needed", pt->time_text,
                 what);
        *rc = rpi_map_set_error(err, err_size, RP_ERR_NEEDS_LENGTH, name, pt->line, msg);
        return -1;
    }
    *end = (double)cfg->frames;
    return 0;
}

/* Resolve units and check values and order. t[], v[] get frames and v. */
int rpi_map_resolve(const rp_map_config *cfg, const rpi_point *pts, size_t n, const char *name,
                    double *t, double *v, char *err, size_t err_size)
{
    size_t j;
    char msg[256];
    double end;
    int rc;
    for (j = 0; j < n; j++) {
        const rpi_point *pt = &pts[j];
        switch (pt->unit) {
        case RPI_UNIT_SECONDS:
        case RPI_UNIT_MS:
            if (!(cfg->rate > 0)) {
                snprintf(msg, sizeof msg, "time %s is in %s: the sample rate is needed",
                         pt->time_text, pt->unit == RPI_UNIT_MS ? "ms" : "seconds");
                return rpi_map_set_error(err, err_size, RP_ERR_NEEDS_RATE, name, pt->line, msg);
            }
            t[j] = pt->time * cfg->rate / (pt->unit == RPI_UNIT_MS ? 1000.0 : 1.0);
            break;
        case RPI_UNIT_FRAMES:
            t[j] = pt->time;
            break;
        case RPI_UNIT_PERCENT:
            if (end_of(cfg, pt, name, "a percentage", &end, err, err_size, &rc) < 0)
                return rc;
            t[j] = pt->time * end / 100.0;
            break;
        }
        if (pt->from_end) {
            if (end_of(cfg, pt, name, "counted from the end", &end, err, err_size, &rc) < 0)
                return rc;
            t[j] = end - t[j];
        }
        if (!(fabs(t[j]) <= T_MAX)) {
            snprintf(msg, sizeof msg, "time %s is out of range", pt->time_text);
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
        v[j] = pt->velocity;
        if (cfg->mode == RP_MODE_OUTPUT) {
            /* over output time: 0 holds a frame, < 0 plays backwards */
            if (!(fabs(v[j]) <= V_MAX)) {
                snprintf(msg, sizeof msg,
                         "velocity %s is out of range (in output mode it must be in "
                         "[-1e6, 1e6])", pt->velocity_text);
                return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
            }
        } else if (!(v[j] >= V_MIN && v[j] <= V_MAX)) {
            snprintf(msg, sizeof msg,
                     "velocity %s is out of range (it must be in [1e-6, 1e6])",
                     pt->velocity_text);
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
        if (j > 0 && t[j] < t[j - 1]) {
            snprintf(msg, sizeof msg, "time %s is before the previous %s",
                     pt->time_text, pts[j - 1].time_text);
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
        if (j > 1 && t[j] == t[j - 1] && t[j] == t[j - 2]) {
            snprintf(msg, sizeof msg,
                     "time %s is the third at the same instant (two make a step)",
                     pt->time_text);
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
    }
    return RP_OK;
}

/* One time of a key into frames: an output time (the output's rules, as
 * a velocity file's times in output mode) or a source time (seconds,
 * percent and end- of the input). */
static int key_time(const rp_map_config *cfg, const rpi_point *pt, int source, double *f,
                    const char *name, char *err, size_t err_size)
{
    rpi_point q = *pt;
    rp_map_config c = *cfg;
    double end;
    int rc;
    char msg[256];
    if (source) {
        q.time = pt->velocity;
        q.unit = pt->src_unit;
        q.from_end = pt->src_from_end;
        memcpy(q.time_text, pt->velocity_text, sizeof q.time_text);
        c.mode = RP_MODE_SOURCE;   /* %, end-: the input's */
    }
    switch (q.unit) {
    case RPI_UNIT_SECONDS:
    case RPI_UNIT_MS:
        if (!(c.rate > 0)) {
            snprintf(msg, sizeof msg, "time %s is in %s: the sample rate is needed",
                     q.time_text, q.unit == RPI_UNIT_MS ? "ms" : "seconds");
            return rpi_map_set_error(err, err_size, RP_ERR_NEEDS_RATE, name, q.line, msg);
        }
        *f = q.time * c.rate / (q.unit == RPI_UNIT_MS ? 1000.0 : 1.0);
        break;
    case RPI_UNIT_FRAMES:
        *f = q.time;
        break;
    case RPI_UNIT_PERCENT:
        if (end_of(&c, &q, name, "a percentage", &end, err, err_size, &rc) < 0)
            return rc;
        *f = q.time * end / 100.0;
        break;
    }
    if (q.from_end) {
        if (end_of(&c, &q, name, "counted from the end", &end, err, err_size, &rc) < 0)
            return rc;
        *f = end - *f;
    }
    if (!(fabs(*f) <= T_MAX)) {
        snprintf(msg, sizeof msg, "time %s is out of range", q.time_text);
        return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, q.line, msg);
    }
    return RP_OK;
}

int rpi_map_resolve_keys(const rp_map_config *cfg, const rpi_point *pts, size_t n,
                         const char *name, double *t, double *s, char *err, size_t err_size)
{
    size_t j;
    char msg[256];
    int rc;
    for (j = 0; j < n; j++) {
        if ((rc = key_time(cfg, &pts[j], 0, &t[j], name, err, err_size)) != RP_OK ||
            (rc = key_time(cfg, &pts[j], 1, &s[j], name, err, err_size)) != RP_OK)
            return rc;
        if (t[j] < 0) {
            snprintf(msg, sizeof msg, "output time %s is before the output's start",
                     pts[j].time_text);
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pts[j].line, msg);
        }
        if (j > 0 && !(t[j] > t[j - 1])) {
            snprintf(msg, sizeof msg,
                     "output time %s is not after the key before (%s): a warp's output "
                     "times rise (a hold is two keys of one source time)",
                     pts[j].time_text, pts[j - 1].time_text);
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pts[j].line, msg);
        }
        /* the warp's slope is its velocity: the range of output mode's,
         * so that no output's kernel is wider than a velocity file can
         * make it (a --map table's own step, or the secant between keys) */
        if (pts[j].has_step ? !(fabs(pts[j].step) <= V_MAX)
                            : j > 0 && !(fabs(s[j] - s[j - 1]) <= V_MAX * (t[j] - t[j - 1]))) {
            snprintf(msg, sizeof msg,
                     "the warp's slope %.6g source frames an output frame is out of range "
                     "(a velocity: it must be in [-1e6, 1e6])",
                     pts[j].has_step ? pts[j].step : (s[j] - s[j - 1]) / (t[j] - t[j - 1]));
            return rpi_map_set_error(err, err_size, RP_ERR_VALUE, name, pts[j].line, msg);
        }
    }
    return RP_OK;
}
