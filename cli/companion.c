/*
 * companion.c - files that travel with a clip, retimed by the same map
 * (doc/guide.md, "Companion files"): an Audacity label track (--retime-labels)
 * and a plain column of times (--retime-times), both in seconds of the
 * source, written in seconds of the output.
 *
 * Audacity's label format: one label a line, START<TAB>END<TAB>TEXT, the
 * times with 6 decimals, START = END for a point label; a line starting
 * with '\' after a label holds its spectral range and is kept as it is.
 * The text, the line ends (LF or CRLF) and a byte order mark are kept byte
 * for byte; only the times change. A column of times keeps its '#'
 * comments, blank lines and what follows each time on its line; its times
 * may carry the velocity file's units (none or s: seconds, ms, f: frames),
 * and are written back in the unit they had.
 *
 * In output mode (a curve over output time that freezes or reverses) a
 * source time can be shown at several output times or at none: every
 * one is written, in time order, and the ones never shown are left out
 * with a note.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run.h"

#define MAX_BYTES (64L << 20)

/* A time: a decimal number filling [s, e); its decimals. */
static int time_of(const char *s, const char *e, double *t, int *decimals)
{
    char buf[128], *end;
    const char *dot;
    size_t n = (size_t)(e - s);
    if (n == 0 || n >= sizeof buf)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    if (strpbrk(buf, "xXnN"))  /* no hex, inf or nan */
        return 0;
    errno = 0;
    *t = strtod(buf, &end);
    if (end == buf || *end || !isfinite(*t))
        return 0;
    *decimals = 0;
    dot = strchr(buf, '.');
    if (dot)
        while (isdigit((unsigned char)dot[1 + *decimals]))
            (*decimals)++;
    return 1;
}

typedef struct pass {
    const char *name;
    const rp_map *map;
    double duration;          /* of the input in s, or -1 unknown         */
    long outside;             /* times outside [0, duration]              */
    long unseen;              /* output mode: times the output never shows */
    int output_mode;
    FILE *out;
} pass;

static int retime(pass *p, double *t, size_t n, long line)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (t[i] < 0 || (p->duration >= 0 && t[i] > p->duration * (1 + 1e-12)))
            p->outside++;
    if (rp_map_to_output(p->map, t, n, t, RP_UNIT_SECONDS) != RP_OK) {
        cli_error("%s:%ld: the time cannot be mapped (the input has no rate: give --rate)",
                  p->name, line);
        return -1;
    }
    return 0;
}

/* ---- output mode: a source time may be shown several times, or never --- */

#define MAX_PASSES 4096

/* Every output time (s) at which the map passes source time src (s). */
static size_t passes(const pass *p, double src, double *t, size_t cap)
{
    double r = rp_map_get_config(p->map)->rate;
    size_t n = rp_map_output_times(p->map, src * r, t, cap), i;
    for (i = 0; i < n && i < cap; i++)
        t[i] /= r;
    return n < cap ? n : cap;
}

static void put_label(pass *p, double a, double b, const char *text, const char *eol)
{
    fprintf(p->out, "%.6f\t%.6f", a, b);
    if (text) {
        fputc('\t', p->out);
        fputs(text, p->out);
    }
    fputs(eol, p->out);
}

/* A label in output mode: a point label once at every output time that
 * shows its instant; a region label over every stretch of output time
 * whose source positions lie inside it (cut where the map crosses its
 * ends; a frozen or reversed stretch inside it stays inside). */
static void output_label(pass *p, const double *t, const char *text, const char *eol)
{
    double cut[2 * MAX_PASSES + 2];   /* on the stack: clips run side by side */
    double r = rp_map_get_config(p->map)->rate, end;
    long long M = rp_map_output_length(p->map, rp_map_get_config(p->map)->frames);
    size_t n, i, j;
    int shown = 0;
    if (t[0] == t[1]) {
        n = passes(p, t[0], cut, MAX_PASSES);
        for (i = 0; i < n; i++)
            put_label(p, cut[i], cut[i], text, eol);
        p->unseen += n == 0;
        return;
    }
    end = M >= 0 ? (double)M / r : INFINITY;
    n = 0;
    cut[n++] = 0.0;
    n += passes(p, t[0], cut + n, MAX_PASSES);
    n += passes(p, t[1], cut + n, MAX_PASSES);
    /* in time order (two sorted runs: an insertion sort is enough) */
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && cut[j - 1] > cut[j]; j--) {
            double x = cut[j];
            cut[j] = cut[j - 1];
            cut[j - 1] = x;
        }
    if (isfinite(end))
        cut[n++] = end;
    for (i = 0; i + 1 < n; i++) {
        double a = cut[i], b = cut[i + 1], mid = 0.5 * (a + b), s;
        if (!(b > a))
            continue;
        s = rp_map_position(p->map, mid * r) / r;
        if (s < t[0] || s > t[1])
            continue;
        /* join with the stretches after it that are inside too */
        while (i + 2 < n) {
            double m2 = 0.5 * (cut[i + 1] + cut[i + 2]), s2;
            s2 = rp_map_position(p->map, m2 * r) / r;
            if (s2 < t[0] || s2 > t[1])
                break;
            i++;
        }
        put_label(p, a, cut[i + 1], text, eol);
        shown = 1;
    }
    p->unseen += !shown;
}

/* One label line (without its end). 0, or -1 after a message. */
static int label_line(pass *p, const char *s, long line, const char *eol)
{
    const char *tab1 = strchr(s, '\t'), *tab2, *text = NULL;
    double t[2];
    int d;
    if (*s == '\\' || *s == '\0') {
        /* a spectral range, or an empty line: kept */
        fputs(s, p->out);
        fputs(eol, p->out);
        return 0;
    }
    if (!tab1) {
        cli_error("%s:%ld: a label is START<TAB>END<TAB>TEXT (Audacity's export); this line "
                  "has no tab", p->name, line);
        return -1;
    }
    tab2 = strchr(tab1 + 1, '\t');
    if (tab2)
        text = tab2 + 1;
    else
        tab2 = tab1 + strlen(tab1);
    if (!time_of(s, tab1, &t[0], &d)) {
        cli_error("%s:%ld: '%.*s' is not a time in seconds", p->name, line,
                  (int)(tab1 - s > 40 ? 40 : tab1 - s), s);
        return -1;
    }
    if (!time_of(tab1 + 1, tab2, &t[1], &d)) {
        cli_error("%s:%ld: '%.*s' is not a time in seconds", p->name, line,
                  (int)(tab2 - tab1 - 1 > 40 ? 40 : tab2 - tab1 - 1), tab1 + 1);
        return -1;
    }
    if (t[1] < t[0]) {
        cli_error("%s:%ld: the label ends (%.6f) before it starts (%.6f)", p->name, line, t[1],
                  t[0]);
        return -1;
    }
    if (p->output_mode) {
        output_label(p, t, text, eol);
        return 0;
    }
    if (retime(p, t, 2, line) < 0)
        return -1;
    /* a point label stays a point: both times are one instant */
    if (t[1] < t[0])
        t[1] = t[0];
    fprintf(p->out, "%.6f\t%.6f", t[0], t[1]);
    if (text) {
        fputc('\t', p->out);
        fputs(text, p->out);
    }
    fputs(eol, p->out);
    return 0;
}

/* One line of a column of times. */
static int time_line(pass *p, const char *s, long line, const char *eol)
{
    const char *a = s, *e, *num_end, *unit = "";
    double t, scale = 1.0;
    int d;
    while (*a == ' ' || *a == '\t')
        a++;
    if (*a == '\0' || *a == '#' || *a == '\r') {
        fputs(s, p->out);
        fputs(eol, p->out);
        return 0;
    }
    /* the time ends at a blank, a comma or a stray carriage return (kept
     * with the rest of the line) */
    for (e = a; *e && *e != ' ' && *e != '\t' && *e != ',' && *e != '\r'; e++)
        ;
    num_end = e;
    if (e - a > 2 && !strncmp(e - 2, "ms", 2))
        num_end = e - 2, unit = "ms", scale = 1e-3;
    else if (e - a > 1 && e[-1] == 's')
        num_end = e - 1, unit = "s";
    else if (e - a > 1 && e[-1] == 'f') {
        double rate = rp_map_get_config(p->map)->rate;
        if (!(rate > 0)) {
            cli_error("%s:%ld: '%.*s' is in frames, and the input has no rate: give --rate",
                      p->name, line, (int)(e - a > 40 ? 40 : e - a), a);
            return -1;
        }
        num_end = e - 1, unit = "f", scale = 1.0 / rate;
    }
    if (!time_of(a, num_end, &t, &d)) {
        cli_error("%s:%ld: '%.*s' is not a time (seconds, or a number with s, ms or f)",
                  p->name, line, (int)(e - a > 40 ? 40 : e - a), a);
        return -1;
    }
    t *= scale;
    if (p->output_mode) {
        /* one line for every time the output shows it */
        double ts[MAX_PASSES];
        size_t k, n = passes(p, t, ts, MAX_PASSES);
        for (k = 0; k < n; k++)
            fprintf(p->out, "%.*s%.*f%s%s%s", (int)(a - s), s, d > 6 ? d : 6, ts[k] / scale,
                    unit, e, eol);
        p->unseen += n == 0;
        return 0;
    }
    if (retime(p, &t, 1, line) < 0)
        return -1;
    fprintf(p->out, "%.*s%.*f%s%s%s", (int)(a - s), s, d > 6 ? d : 6, t / scale, unit, e, eol);
    return 0;
}

int companion_write(const char *in, outfile *o, const rp_map *map, const reader *r,
                    int labels)
{
    FILE *f = fopen(in, "rb");
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    long lineno = 0, total = 0;
    int rc = 0;
    pass p;
    if (!f) {
        cli_error("%s: %s", in, cli_strerror(errno));
        return -1;
    }
    p.name = in;
    p.map = map;
    p.duration = r->frames >= 0 && r->rate > 0 ? (double)r->frames / r->rate : -1;
    p.outside = 0;
    p.unseen = 0;
    p.output_mode = rp_map_get_config(map)->mode == RP_MODE_OUTPUT;
    p.out = fdopen(dup(o->fd), "w");
    if (!p.out) {
        cli_error("%s: %s", o->target, cli_strerror(errno));
        fclose(f);
        return -1;
    }
    if (!(r->rate > 0)) {
        cli_error("%s: label and event times are in seconds, and %s has no rate (give "
                  "--rate)", in, r->name);
        rc = -1;
    }
    while (rc == 0 && (n = getline(&line, &cap, f)) > 0) {
        const char *eol = "";
        char *s = line;
        lineno++;
        total += n;
        if (total > MAX_BYTES || memchr(line, '\0', (size_t)n)) {
            cli_error("%s:%ld: %s", in, lineno,
                      total > MAX_BYTES ? "past 64 MiB: not a label file" : "a NUL byte: not "
                                                                          "a text file");
            rc = -1;
            break;
        }
        if (n > 0 && line[n - 1] == '\n') {
            line[--n] = '\0';
            eol = "\n";
            if (n > 0 && line[n - 1] == '\r') {
                line[--n] = '\0';
                eol = "\r\n";
            }
        }
        /* a byte order mark is the file's, not the first time's */
        if (lineno == 1 && n >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) {
            fputs("\xEF\xBB\xBF", p.out);
            s += 3;
        }
        rc = labels ? label_line(&p, s, lineno, eol) : time_line(&p, s, lineno, eol);
    }
    if (rc == 0 && ferror(f)) {
        cli_error("%s: %s", in, cli_strerror(errno));
        rc = -1;
    }
    free(line);
    fclose(f);
    if (cli_fclose(p.out, o->target) < 0)
        rc = -1;
    if (rc == 0 && p.unseen > 0)
        cli_note("%s: %ld of its times the output never shows (output mode: the curve does "
                 "not pass them): left out", in, p.unseen);
    if (rc == 0 && p.outside > 0 && !p.output_mode)
        cli_note("%s: %ld time%s outside the input (0 .. %.6f s): mapped by the curve's "
                 "held ends", in, p.outside, p.outside > 1 ? "s lie" : " lies", p.duration);
    return rc;
}

/* A companion file's name for one input: "{}" becomes the input's name
 * without its directory and extension (clips/walk.bvh: walk). malloc'd. */
char *companion_name(const char *pattern, const char *input)
{
    const char *base = strrchr(input, '/'), *dot, *at = strstr(pattern, "{}");
    size_t stem, n;
    char *out;
    base = base ? base + 1 : input;
    dot = strrchr(base, '.');
    stem = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    if (!at)
        return strdup(pattern);
    n = strlen(pattern) - 2 + stem + 1;
    out = malloc(n);
    if (out)
        snprintf(out, n, "%.*s%.*s%s", (int)(at - pattern), pattern, (int)stem, base, at + 2);
    return out;
}
