/*
 * unwrap.c - --unwrap LIST[:PERIOD]: channels of any input that are angles
 * (doc/DESIGN.md, "Angles and held channels"). LIST is comma-separated:
 * 1-based numbers (the column of a text file, as --time-column counts, or
 * the channel of audio and BVH), ranges N-M, or names (a text header's
 * column, a BVH channel such as Hips.Yrotation). One channel given the
 * same way (--plot-channel) is reader_channel's, at the end. PERIOD is one turn in
 * the channels' unit: 360 (degrees) unless given, 6.283185307179586 for
 * radians.
 *
 * The channels are wrapped back into the range the input used, which the
 * reader tells where it can (text from its first pass, audio files by a
 * pass of their own); on a pipe they go into [-PERIOD/2, PERIOD/2).
 *
 * Every format is asked the same way, through the reader (formats.h): the
 * fields a user counts (a text file's columns, its time column too; else
 * the channels), their names, and the table's row for what a field is
 * called and whether names are JOINT.Channel (BVH).
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* The fields a user counts, and the channel field f is (-1: the time
 * column), 0-based; the field of channel c. */
static long n_fields(const reader *r)
{
    return r->fields > 0 ? r->fields : r->channels;
}

static int field_channel(const reader *r, long f)
{
    long tc = r->time_column - 1;
    if (tc >= 0 && f == tc)
        return -1;
    return (int)(tc >= 0 && f > tc ? f - 1 : f);
}

static long channel_field(const reader *r, int c)
{
    long tc = r->time_column - 1;
    return tc >= 0 && c >= tc ? c + 1 : c;
}

/* Field f's name, "" where it has none. */
static const char *field_name(const reader *r, long f)
{
    return r->names && r->names[f] ? r->names[f] : "";
}

/* What a field is called ("channel", "column"), and whether its names are
 * JOINT.Channel (BVH): the format table's columns. */
static const char *field_word(const reader *r)
{
    return fmt_row_of(r->fmt.kind)->field;
}

static int joint_names(const reader *r)
{
    return fmt_row_of(r->fmt.kind)->joints && r->names;
}

/* Add number n to a list of matches ("4, 10"), while it has room. */
static void list_add(char *list, size_t cap, long n)
{
    size_t at = strlen(list);
    if (at + 24 < cap)
        snprintf(list + at, cap - at, "%s%ld", at ? ", " : "", n);
    else if (at + 5 < cap && !strstr(list, "..."))
        snprintf(list + at, cap - at, ", ...");
}

/* The channel a name is: a text header's field or a BVH channel; -1, -2
 * for the time column, or -3 when it names more than one (two joints
 * called Hips, two columns called a): `matches` then lists their numbers
 * (BVH channels, or text columns, 1-based), and which one was meant is not
 * ours to guess. */
/* A BVH channel name without its joint's namespace: "mixamorig:Hips.Yposition"
 * is "Hips.Yposition" (Mixamo, MotionBuilder and Maya prefix joints so). */
static const char *without_namespace(const char *name)
{
    const char *dot = strchr(name, '.'), *s, *after = name;
    for (s = name; *s && (!dot || s < dot); s++)
        if (*s == ':')
            after = s + 1;
    return after;
}

/* Whether channel name `full` (JOINT.Channel) is of joint `joint`, its
 * namespace or not. */
static int of_joint(const char *full, const char *joint)
{
    const char *j = without_namespace(full), *dot = strchr(full, '.');
    size_t n = strlen(joint);
    if (!dot)
        return 0;
    return ((size_t)(dot - full) == n && !strncmp(full, joint, n)) ||
           ((size_t)(dot - j) == n && !strncmp(j, joint, n));
}

static int named_channel(const reader *r, const char *name, char *matches, size_t cap)
{
    int found = -1, more = 0, pass, passes = joint_names(r) ? 3 : 1;
    long f;
    matches[0] = '\0';
    /* the name as it is; then, for joints, without the joints' namespaces;
     * then a joint's name alone, which is its first channel */
    for (pass = 0; pass < passes && found == -1; pass++)
        for (f = 0; f < n_fields(r); f++) {
            const char *cn = field_name(r, f);
            int hit = pass == 0   ? cn[0] && !strcmp(cn, name)
                      : pass == 1 ? !strcmp(without_namespace(cn), without_namespace(name))
                                  : !strchr(name, '.') && of_joint(cn, name);
            int c = field_channel(r, f);
            if (!hit)
                continue;
            if (pass == 2) {
                found = c;
                break;
            }
            list_add(matches, cap, f + 1);
            more += found != -1;
            if (found == -1)
                found = c >= 0 ? c : -2;
        }
    return more ? -3 : found;
}

/* A pattern ('*rotation', 'LeftArm.*', 'Hips.?position'): every channel
 * whose name it matches (fnmatch: * ? and [...]) into want; how many. */
static int glob_channels(const reader *r, const char *pat, unsigned char *want)
{
    int n = 0;
    long f;
    for (f = 0; r->names && f < n_fields(r); f++)
        if (field_channel(r, f) >= 0 && fnmatch(pat, field_name(r, f), 0) == 0)
            want[field_channel(r, f)] = 1, n++;
    return n;
}

/* Up to six channel names that hold `name` (its part after a namespace,
 * or its joint), any case, for a message: " (close: a, b)" or "". */
static void close_names(const reader *r, const char *name, char *buf, size_t cap)
{
    char want[128], *dot;
    int c, n = 0;
    buf[0] = '\0';
    if (!joint_names(r))
        return;
    snprintf(want, sizeof want, "%s", without_namespace(name));
    dot = strchr(want, '.');
    for (c = 0; c < r->channels && n < 6; c++) {
        const char *cn = field_name(r, channel_field(r, c));
        int hit = 0;
        size_t i, k, lw = dot ? (size_t)(dot - want) : strlen(want);
        /* the joint part, or the whole name, appears in the channel's */
        for (i = 0; cn[i] && !hit; i++) {
            for (k = 0; k < lw && cn[i + k] &&
                        tolower((unsigned char)cn[i + k]) == tolower((unsigned char)want[k]);
                 k++)
                ;
            hit = lw > 0 && k == lw;
        }
        if (hit)
            snprintf(buf + strlen(buf), cap - strlen(buf), "%s%s", n++ ? ", " : " (close: ", cn);
    }
    if (n)
        snprintf(buf + strlen(buf), cap - strlen(buf), ")");
}

/* The message for a name that named_channel found more than once. */
static void ambiguous(const reader *r, const char *opt, const char *spec, const char *name,
                      const char *matches)
{
    cli_error("%s %s: '%s' names more than one %s of %s (%s): give the %s's number", opt, spec,
              name, field_word(r), r->name, matches, field_word(r));
}

/* The list's shape, before any input is open: items between commas, each
 * a number from 1, a rising range N-M, or a name; a period, if any, after
 * the last ':' and above 0. 0, or -1 after a message (a usage error). */
int unwrap_syntax(const char *spec)
{
    const char *colon = strrchr(spec, ':'), *s = spec, *stop;
    char *end;
    double p;
    errno = 0;
    stop = spec + strlen(spec);
    if (colon) {
        p = strtod(colon + 1, &end);
        if (end != colon + 1 && !*end) {
            if (!(p > 0) || !isfinite(p) || errno) {
                cli_error("--unwrap %s: the period must be a number above 0 (360 for "
                          "degrees, 6.283185307179586 for radians)", spec);
                return -1;
            }
            stop = colon;
        }
    }
    if (stop == spec) {
        cli_error("--unwrap %s: no channels before the period: give LIST:PERIOD (4-6:360)",
                  spec);
        return -1;
    }
    while (s <= stop) {
        const char *e = memchr(s, ',', (size_t)(stop - s));
        size_t len;
        long a, b;
        char item[64];
        if (!e)
            e = stop;
        len = (size_t)(e - s);
        if (len == 0) {
            cli_error("--unwrap %s: an empty item%s: give channels between the commas", spec,
                      s == spec ? " at the start" : e == stop ? " at the end" : "");
            return -1;
        }
        snprintf(item, sizeof item, "%.*s", (int)(len < 63 ? len : 63), s);
        a = strtol(item, &end, 10);
        if (end != item && (!*end || (*end == '-' && end[1]))) {
            b = a;
            if (*end == '-')
                b = strtol(end + 1, &end, 10);
            if (!*end && a < 1) {
                cli_error("--unwrap %s: '%s': channels count from 1", spec, item);
                return -1;
            }
            if (!*end && b < a) {
                cli_error("--unwrap %s: '%s': a range runs upward (%ld-%ld)", spec, item, b, a);
                return -1;
            }
        }
        s = e + 1;
    }
    return 0;
}

int unwrap_option(reader *r, const char *spec)
{
    char *list = strdup(spec), *colon, *item, *save = NULL;
    char matches[128];
    double period = 360.0, *lo = NULL, *hi = NULL;
    unsigned char *want = NULL;
    int c, rc = -1, have_range = 0;
    if (!list) {
        cli_error("out of memory");
        return -1;
    }
    colon = strrchr(list, ':');
    /* a BVH name holds no ':' of its own, but Mixamo's do: a period is a
     * number after the last ':' */
    if (colon) {
        char *end;
        double p;
        errno = 0;
        p = strtod(colon + 1, &end);
        if (end != colon + 1 && !*end) {
            if (!(p > 0) || !isfinite(p) || errno) {
                cli_error("--unwrap %s: the period must be a number above 0 (360 for "
                          "degrees, 6.283185307179586 for radians)", spec);
                goto out;
            }
            period = p;
            *colon = '\0';
        }
    }
    want = calloc((size_t)r->channels, 1);
    lo = calloc((size_t)r->channels, sizeof *lo);
    hi = calloc((size_t)r->channels, sizeof *hi);
    if (!want || !lo || !hi) {
        cli_error("out of memory");
        goto out;
    }
    for (item = strtok_r(list, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        char *end;
        long a = strtol(item, &end, 10), b = a;
        if (end != item && *end == '-' && end[1])
            b = strtol(end + 1, &end, 10);
        if (end != item && !*end) {
            long n = n_fields(r), k;
            if (a < 1 || b < a || b > n) {
                cli_error("--unwrap %s: '%s': %s has %ld %ss", spec, item, r->name, n,
                          field_word(r));
                rc = -2;
                goto out;
            }
            for (k = a - 1; k < b; k++) {
                int ch = field_channel(r, k);
                if (ch < 0) {
                    cli_error("--unwrap %s: column %ld is the time column", spec, k + 1);
                    rc = -2;
                    goto out;
                }
                want[ch] = 1;
            }
            continue;
        }
        if (strpbrk(item, "*?[")) {
            if (glob_channels(r, item, want) == 0) {
                cli_error("--unwrap %s: '%s' matches no channel of %s%s", spec, item, r->name,
                          fmt_row_of(r->fmt.kind)->names_hint);
                rc = -2;
                goto out;
            }
            continue;
        }
        c = named_channel(r, item, matches, sizeof matches);
        rc = c < 0 ? -2 : -1;   /* a channel that is not there: a usage error */
        if (c == -3) {
            ambiguous(r, "--unwrap", spec, item, matches);
            goto out;
        }
        if (c == -2) {
            cli_error("--unwrap %s: %s is the time column", spec, item);
            goto out;
        }
        if (c < 0) {
            char close[512];
            close_names(r, item, close, sizeof close);
            cli_error("--unwrap %s: %s has no channel named '%s'%s%s", spec, r->name, item,
                      r->names ? "" : " (it has no names: give numbers)", close);
            goto out;
        }
        want[c] = 1;
    }
    rc = -1;
    if (r->range) {
        if (r->range(r, lo, hi) < 0)
            goto out;
        have_range = 1;
    }
    if (!r->plan) {
        r->plan = rp_channels_new(r->channels);
        if (!r->plan) {
            cli_error("out of memory");
            goto out;
        }
    }
    for (c = 0; c < r->channels; c++)
        if (want[c] && rp_channels_kind(r->plan, c) == RP_CHANNEL_PLAIN) {
            if (have_range)
                rp_channels_set_angle(r->plan, c, period, lo[c], hi[c]);
            else
                rp_channels_set_angle(r->plan, c, period, -period / 2, period / 2);
        }
    rc = 0;
out:
    free(list);
    free(want);
    free(lo);
    free(hi);
    return rc;
}

/* ---- one channel by number or name (--plot-channel) ------------------- */


void channel_name(const reader *r, int c, char *buf, size_t cap)
{
    long f = channel_field(r, c);
    snprintf(buf, cap, "%s", field_name(r, f));
    if (!buf[0])
        snprintf(buf, cap, "%s %ld", field_word(r), f + 1);
}

int reader_channel(const reader *r, const char *item, const char *opt)
{
    char *end, matches[128];
    long a = strtol(item, &end, 10);
    int c;
    if (end != item && !*end) {
        long n = n_fields(r);
        if (a < 1 || a > n) {
            cli_error("%s %s: %s has %ld %ss", opt, item, r->name, n, field_word(r));
            return -1;
        }
        c = field_channel(r, a - 1);
        if (c < 0) {
            cli_error("%s %s: column %ld is the time column", opt, item, a);
            return -1;
        }
        return c;
    }
    c = named_channel(r, item, matches, sizeof matches);
    if (c == -3) {
        ambiguous(r, opt, item, item, matches);
        return -1;
    }
    if (c == -2) {
        cli_error("%s %s: %s is the time column", opt, item, item);
        return -1;
    }
    if (c < 0) {
        char close[512];
        close_names(r, item, close, sizeof close);
        cli_error("%s %s: %s has no channel named '%s'%s%s", opt, item, r->name, item,
                  r->names ? "" : " (it has no names: give a number)", close);
    }
    return c;
}
