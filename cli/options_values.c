/*
 * options_values.c - the values of the options that have a grammar of their
 * own: --length, --lfo HZ:DEPTH[:SHAPE], --range A:B. Each returns 0, or
 * EXIT_USAGE after a message (options_usage_error).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

int options_parse_whole(const char *s, long long lo, long long hi, long long *v)
{
    char *end;
    errno = 0;
    *v = strtoll(s, &end, 10);
    return *s && !*end && errno == 0 && *v >= lo && *v <= hi;
}

/* --length: a whole number of frames, also one too large for strtoll or
 * in E-notation (1e12, 2.2e9). 0, or EXIT_USAGE after a message. */
int options_parse_length(options *o, const char *val)
{
    double x;
    int whole = options_parse_whole(val, LLONG_MIN, LLONG_MAX, &o->length);
    if (!whole && val[strspn(val, "+-0123456789.eE")] == '\0' && parse_real(val, &x) &&
        x == floor(x)) {
        whole = 1;
        o->length = fabs(x) < 1e18 ? (long long)x : (x < 0 ? -1 : LLONG_MAX);
    } else if (!whole &&
               (val[strspn(val, "+-0123456789")] != '\0' || !strpbrk(val, "0123456789"))) {
        return options_usage_error("--length '%s' is not a whole number of frames", val);
    }
    if (!whole || o->length < 1 || o->length > MAX_LENGTH)
        return options_usage_error("--length %s: give 1 to 2^50 (%lld) frames", val, MAX_LENGTH);
    return 0;
}

/* One end of --range: a whole number of frames, or seconds with an s
 * (0.5s), either counted back from the output's end after "end-" or "-"
 * ("end" alone: the end). 1, or 0 if it is neither. */
static int range_end(const char *text, size_t len, double *v, int *sec, int *from_end)
{
    char buf[64];
    long long f;
    *from_end = 0;
    if (len >= 3 && !strncmp(text, "end", 3)) {
        *from_end = 1;
        *sec = 0;
        *v = 0;
        if (len == 3)
            return 1;
        text += 3, len -= 3;
        if (text[0] != '-')
            return 0;
    }
    if (len > 0 && text[0] == '-')
        *from_end = 1, text++, len--;
    if (len == 0 || len >= sizeof buf)
        return 0;
    memcpy(buf, text, len);
    buf[len] = '\0';
    *sec = buf[len - 1] == 's';
    if (*sec) {
        buf[len - 1] = '\0';
        return parse_real(buf, v) && *v >= 0 && *v <= MAX_DURATION;
    }
    if (!options_parse_whole(buf, 0, MAX_LENGTH, &f))
        return 0;
    *v = (double)f;
    return 1;
}

/* --lfo HZ:DEPTH[:SHAPE]: DEPTH a speed (0.01), a percentage of speed 1
 * (1%) or cents (20c: 2^(20/1200) - 1). */
int options_parse_lfo(options *o, const char *val)
{
    char buf[128], *depth, *shape, *end;
    size_t n;
    double x;
    if (strlen(val) >= sizeof buf)
        return options_usage_error("--lfo '%s' is too long", val);
    strcpy(buf, val);
    depth = strchr(buf, ':');
    if (!depth)
        return options_usage_error("--lfo '%s': give HZ:DEPTH[:SHAPE], such as 5:20c (vibrato) or "
                           "0.5:0.2%% (wow)", val);
    *depth++ = '\0';
    shape = strchr(depth, ':');
    if (shape)
        *shape++ = '\0';
    if (!parse_real(buf, &o->lfo.hz) || !(o->lfo.hz > 0))
        return options_usage_error("--lfo '%s': the rate '%s' is not a number of Hz above 0", val, buf);
    n = strlen(depth);
    x = 0;
    end = n > 1 && (depth[n - 1] == '%' || depth[n - 1] == 'c') ? depth + n - 1 : NULL;
    if (end) {
        char unit = *end;
        *end = '\0';
        if (!parse_real(depth, &x) || !(x >= 0))
            return options_usage_error("--lfo '%s': the depth '%s%c' is not a number >= 0", val, depth,
                               unit);
        if (unit == 'c') {
            double c = x;
            x = pow(2.0, c / 1200.0) - 1.0;
            if (!(x <= 1e6))
                return options_usage_error("--lfo '%s': %g cents is a depth of %g, past a "
                                           "speed of 1e6", val, c, x);
            /* cents name the swing's top; the LFO swings the speed by the
             * same amount down (linear): far from 1 that is not the
             * musical ratio below, so a large depth says what it is */
            if (c >= 100)
                cli_note("--lfo %s: %g cents is a speed depth of %.6g: the speed swings from "
                         "%.6g to %.6g (2^(%g/1200) at the top, the same step below)", val, c,
                         x, 1.0 - x, 1.0 + x, c);
        } else {
            x /= 100.0;
        }
    } else if (!parse_real(depth, &x) || !(x >= 0)) {
        return options_usage_error("--lfo '%s': the depth '%s' is not a speed >= 0 (0.01), N%% or "
                           "N cents (20c)", val, depth);
    }
    o->lfo.depth = x;
    o->lfo.shape = RP_LFO_SINE;
    if (shape && !strcmp(shape, "triangle"))
        o->lfo.shape = RP_LFO_TRIANGLE;
    else if (shape && strcmp(shape, "sine"))
        return options_usage_error("--lfo '%s': the shape '%s' is sine or triangle", val, shape);
    return 0;
}

/* --range A:B (B may be left out: to the end). */
int options_parse_range(options *o, const char *val)
{
    const char *colon = strchr(val, ':');
    if (!colon || !range_end(val, (size_t)(colon - val), &o->range.a, &o->range.a_sec,
                             &o->range.a_end))
        return options_usage_error("--range '%s': give A:B, output frames A to B-1 (1000:2000), or "
                           "seconds with s (10s:20s); no B: to the end (10s:); end-A or -A "
                           "counts back from the end (-10s:)", val);
    o->range.b = -1.0;
    o->range.b_sec = o->range.b_end = 0;
    if (colon[1] && !range_end(colon + 1, strlen(colon + 1), &o->range.b, &o->range.b_sec,
                               &o->range.b_end))
        return options_usage_error("--range '%s': '%s' is not a number of frames or of seconds (s)",
                           val, colon + 1);
    if (o->range.b >= 0 && o->range.a_sec == o->range.b_sec &&
        o->range.a_end == o->range.b_end &&
        (o->range.a_end ? o->range.b > o->range.a : o->range.b < o->range.a))
        return options_usage_error("--range '%s': the end comes before the start", val);
    o->range.set = 1;
    return 0;
}
