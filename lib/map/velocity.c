/*
 * velocity.c - the velocity-file grammar (doc/guide.md, "The velocity file") -> breakpoints.
 *
 *   file     = [BOM] { line }            LF or CRLF line ends
 *   line     = [ TIME SEP VELOCITY ] [ "#" comment ]
 *   SEP      = blanks | [blanks] "," [blanks]      blanks: spaces, tabs
 *   TIME     = "end" | [ "end-" ] ( number [ "s" | "ms" | "f" | "%" ] | clock )
 *              ("end" alone: the end; "end-2s": 2 s before it)
 *   clock    = [ digits ":" ] digits ":" digits [ "." digits ]   h:mm:ss.s, m:ss.s
 *   VELOCITY = number
 *
 * Warp keys (rpi_keys_parse) are "OUT_TIME SOURCE_TIME" lines, both TIME;
 * the --map table ("k,position,step", then k,p,h rows) reads as keys in
 * frames.
 *   number   = [+-] ( digits ["." digits] | "." digits ) [ (e|E) [+-] digits ]
 *
 * Only the syntax is checked here; units are resolved, and ranges and the
 * order of times checked, where the map knows the rate and the length
 * (map.c), with the line numbers and texts kept in rpi_point.
 */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"

typedef struct parser {
    const char *name;
    long line;
    int keys;          /* warp keys: the second column is a time too   */
    int map_table;     /* keys from a --map table: frames, 3 columns   */
    char *err;
    size_t err_size;
} parser;

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

/* Copy a field into dst for a message: at most 24 visible characters,
 * control and non-ASCII bytes shown as '?', "..." when cut. */
static void quote(char *dst, size_t size, const char *s, size_t len)
{
    size_t i, n = 0, max = 24;
    for (i = 0; i < len && i < max && n + 1 < size; i++) {
        unsigned char c = (unsigned char)s[i];
        dst[n++] = (c < 0x20 || c >= 0x7f) ? '?' : (char)c;
    }
    if (i < len && n + 4 < size) {
        memcpy(dst + n, "...", 3);
        n += 3;
    }
    dst[n] = '\0';
}

static int fail(parser *ps, const char *fmt, const char *a, const char *b)
{
    char msg[256];
    snprintf(msg, sizeof msg, fmt, a, b ? b : "");
    if (ps->line > 0)
        snprintf(ps->err, ps->err_size, "%s:%ld: %s", ps->name, ps->line, msg);
    else
        snprintf(ps->err, ps->err_size, "%s: %s", ps->name, msg);
    return RP_ERR_SYNTAX;
}

/* Length of the longest prefix of s[0..len) that is a decimal number, or 0. */
static size_t scan_number(const char *s, size_t len)
{
    size_t i = 0, digits = 0;
    if (i < len && (s[i] == '+' || s[i] == '-'))
        i++;
    while (i < len && s[i] >= '0' && s[i] <= '9') {
        i++;
        digits++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && s[i] >= '0' && s[i] <= '9') {
            i++;
            digits++;
        }
    }
    if (digits == 0)
        return 0;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1, exp_digits = 0;
        if (j < len && (s[j] == '+' || s[j] == '-'))
            j++;
        while (j < len && s[j] >= '0' && s[j] <= '9') {
            j++;
            exp_digits++;
        }
        if (exp_digits > 0)
            i = j;
    }
    return i;
}

/* Convert a scanned number without depending on the C locale's decimal
 * point (a host may have set one that is a comma). 0 ok, -1 too long. */
static int to_double(const char *s, size_t len, double *out)
{
    char buf[512];
    const struct lconv *lc = localeconv();
    char point = (lc && lc->decimal_point && lc->decimal_point[0])
                     ? lc->decimal_point[0] : '.';
    size_t i;
    if (len >= sizeof buf)
        return -1;
    for (i = 0; i < len; i++)
        buf[i] = (s[i] == '.') ? point : s[i];
    buf[len] = '\0';
    *out = strtod(buf, NULL);
    return 0;
}

/* A clock time, [h:]m:ss[.s], in seconds: the digits and colons of s[0
 * .. len) (1 or 2 colons; minutes and seconds below 60 after the first
 * field). 1 and *sec, 0 when it is not one, -1 when a field is 60 or
 * more. */
static int clock_time(const char *s, size_t len, double *sec)
{
    double field[3] = { 0, 0, 0 }, frac = 0, scale = 0.1;
    size_t i = 0;
    int nf = 0, digits = 0;
    for (; i < len && (s[i] >= '0' && s[i] <= '9'); i++)
        field[0] = field[0] * 10 + (s[i] - '0'), digits++;
    while (i < len && s[i] == ':' && nf < 2 && digits > 0) {
        nf++;
        i++;
        digits = 0;
        for (; i < len && s[i] >= '0' && s[i] <= '9'; i++)
            field[nf] = field[nf] * 10 + (s[i] - '0'), digits++;
        if (digits != 2)
            return 0;
    }
    if (nf == 0 || digits == 0)
        return 0;
    if (i < len && s[i] == '.')
        for (i++; i < len && s[i] >= '0' && s[i] <= '9'; i++, scale /= 10)
            frac += scale * (s[i] - '0');
    if (i != len)
        return 0;
    if (field[nf] >= 60 || (nf == 2 && field[1] >= 60))
        return -1;
    *sec = nf == 1 ? field[0] * 60 + field[1] + frac
                   : field[0] * 3600 + field[1] * 60 + field[2] + frac;
    return 1;
}

static int parse_time(parser *ps, const char *s, size_t len, rpi_point *pt)
{
    char q[40], u[40];
    const char *s0 = s;
    size_t len0 = len, n, ulen;
    const char *unit;
    int clock;
    quote(q, sizeof q, s, len);
    pt->from_end = 0;
    if (len >= 3 && !strncmp(s, "end", 3)) {
        pt->from_end = 1;
        s += 3, len -= 3;
        if (len == 0) {   /* "end" alone */
            pt->unit = RPI_UNIT_FRAMES;
            pt->time = 0;
            quote(pt->time_text, sizeof pt->time_text, s0, len0);
            return RP_OK;
        }
        if (s[0] != '-')
            return fail(ps, "time '%s': after 'end' comes '-' and a time (end-2s)", q, NULL);
        s++, len--;
    }
    clock = clock_time(s, len, &pt->time);
    if (clock < 0)
        return fail(ps, "time '%s': minutes and seconds of a clock time go up to 59", q, NULL);
    if (clock == 0 && memchr(s, ':', len))
        return fail(ps, "time '%s' is not a clock time: give m:ss or h:mm:ss (two digits after "
                    "each colon)", q, NULL);
    if (clock > 0) {
        pt->unit = RPI_UNIT_SECONDS;
        quote(pt->time_text, sizeof pt->time_text, s0, len0);
        return RP_OK;
    }
    n = scan_number(s, len);
    unit = s + n;
    ulen = len - n;
    if (n == 0)
        return fail(ps, "time '%s' is not a number", q, NULL);
    if (ulen == 0 || (ulen == 1 && unit[0] == 's'))
        pt->unit = RPI_UNIT_SECONDS;
    else if (ulen == 2 && unit[0] == 'm' && unit[1] == 's')
        pt->unit = RPI_UNIT_MS;
    else if (ulen == 1 && unit[0] == 'f')
        pt->unit = RPI_UNIT_FRAMES;
    else if (ulen == 1 && unit[0] == '%')
        pt->unit = RPI_UNIT_PERCENT;
    else {
        quote(u, sizeof u, unit, ulen);
        return fail(ps, "time '%s' has an unknown unit '%s' (use s, ms, f or %%)",
                    q, u);
    }
    if (to_double(s, n, &pt->time) != 0)
        return fail(ps, "time '%s' is too long", q, NULL);
    if (!isfinite(pt->time))
        return fail(ps, "time '%s' is out of range", q, NULL);
    if (pt->from_end && (s[0] == '-' || s[0] == '+'))
        return fail(ps, "time '%s': give end-2s, not a signed time after 'end'", q, NULL);
    quote(pt->time_text, sizeof pt->time_text, s0, len0);
    return RP_OK;
}

static int parse_velocity(parser *ps, const char *s, size_t len, rpi_point *pt)
{
    char q[40];
    size_t n = scan_number(s, len);
    quote(q, sizeof q, s, len);
    if (n == 0 || n != len)
        return fail(ps, "velocity '%s' is not a number", q, NULL);
    if (to_double(s, n, &pt->velocity) != 0)
        return fail(ps, "velocity '%s' is too long", q, NULL);
    if (!isfinite(pt->velocity))
        return fail(ps, "velocity '%s' is out of range", q, NULL);
    quote(pt->velocity_text, sizeof pt->velocity_text, s, len);
    return RP_OK;
}

/* One line without its line end. *has_point says whether it held one. */
static int parse_line(parser *ps, const char *s, size_t len, rpi_point *pt,
                      int *has_point)
{
    size_t i = 0, start, tlen, vstart, vlen;
    const char *hash = memchr(s, '#', len);
    char q[40];
    int commas = 0;

    *has_point = 0;
    if (hash)
        len = (size_t)(hash - s);
    for (i = 0; i < len; i++) {
        if (s[i] == '\r')
            return fail(ps, "carriage return inside a line", NULL, NULL);
        if (s[i] == '\0')
            return fail(ps, "NUL byte in the text", NULL, NULL);
    }
    i = 0;
    while (i < len && is_blank(s[i]))
        i++;
    while (len > i && is_blank(s[len - 1]))
        len--;
    if (i == len)
        return RP_OK;

    start = i;
    while (i < len && !is_blank(s[i]) && s[i] != ',')
        i++;
    tlen = i - start;
    if (tlen == 0)
        return fail(ps, "a line starts with ',': expected TIME VELOCITY", NULL, NULL);
    /* separator: blanks, or one comma with optional blanks around it */
    while (i < len && (is_blank(s[i]) || s[i] == ',')) {
        if (s[i] == ',' && ++commas > 1)
            return fail(ps, "two commas: expected TIME VELOCITY", NULL, NULL);
        i++;
    }
    if (i == len) {
        quote(q, sizeof q, s + start, tlen);
        if (parse_time(ps, s + start, tlen, pt) != RP_OK)
            return RP_ERR_SYNTAX;
        return fail(ps, ps->keys ? "missing source time after output time '%s'"
                              : "missing velocity after time '%s'", q, NULL);
    }
    vstart = i;
    while (i < len && !is_blank(s[i]) && s[i] != ',')
        i++;
    vlen = i - vstart;
    if (parse_time(ps, s + start, tlen, pt) != RP_OK)
        return RP_ERR_SYNTAX;
    if (ps->keys) {
        rpi_point src;
        memset(&src, 0, sizeof src);
        if (parse_time(ps, s + vstart, vlen, &src) != RP_OK)
            return RP_ERR_SYNTAX;
        pt->velocity = src.time;
        pt->src_unit = src.unit;
        pt->src_from_end = src.from_end;
        memcpy(pt->velocity_text, src.time_text, sizeof pt->velocity_text);
        if (ps->map_table) {
            /* the table's columns are frames, and its third the step */
            size_t hs, hl;
            pt->unit = pt->src_unit = RPI_UNIT_FRAMES;
            while (i < len && (is_blank(s[i]) || s[i] == ','))
                i++;
            hs = i;
            while (i < len && !is_blank(s[i]) && s[i] != ',')
                i++;
            hl = i - hs;
            if (hl == 0 || scan_number(s + hs, hl) != hl || to_double(s + hs, hl, &pt->step) != 0 ||
                !isfinite(pt->step)) {
                quote(q, sizeof q, s + hs, hl);
                return fail(ps, "the --map table's step '%s' is not a number", q, NULL);
            }
            pt->has_step = 1;
        }
    } else if (parse_velocity(ps, s + vstart, vlen, pt) != RP_OK) {
        return RP_ERR_SYNTAX;
    }
    while (i < len && is_blank(s[i]))
        i++;
    if (i < len) {
        quote(q, sizeof q, s + i, len - i);
        return fail(ps, ps->keys ? "unexpected '%s' after the source time"
                              : "unexpected '%s' after the velocity", q, NULL);
    }
    pt->line = ps->line;
    *has_point = 1;
    return RP_OK;
}

static int parse_text(const char *text, size_t len, const char *name, int keys,
                      rpi_point **points, size_t *count, char *err, size_t err_size)
{
    parser ps;
    rpi_point *pts = NULL, pt;
    size_t n = 0, cap = 0, pos = 0;
    int rc = RP_OK;
    static const char table[] = "k,position,step";

    ps.name = name;
    ps.line = 0;
    ps.err = err;
    ps.err_size = err_size;
    ps.keys = keys;
    ps.map_table = 0;
    *points = NULL;
    *count = 0;

    if (len >= 3 && (unsigned char)text[0] == 0xEF &&
        (unsigned char)text[1] == 0xBB && (unsigned char)text[2] == 0xBF)
        pos = 3;
    while (pos < len) {
        const char *nl = memchr(text + pos, '\n', len - pos);
        size_t end = nl ? (size_t)(nl - text) : len, line_len = end - pos;
        int has_point;
        ps.line++;
        if (line_len > 0 && text[end - 1] == '\r' && nl)
            line_len--;
        memset(&pt, 0, sizeof pt);
        if (keys && ps.line == 1 && line_len == sizeof table - 1 &&
            !memcmp(text + pos, table, line_len)) {
            ps.map_table = 1;   /* --map's header: frames from here on */
            pos = nl ? end + 1 : len;
            continue;
        }
        rc = parse_line(&ps, text + pos, line_len, &pt, &has_point);
        if (rc != RP_OK)
            break;
        if (has_point) {
            if (n == cap) {
                size_t ncap = cap ? cap * 2 : 16;
                rpi_point *np = realloc(pts, ncap * sizeof *np);
                if (!np) {
                    snprintf(err, err_size, "%s: out of memory", name);
                    rc = RP_ERR_NOMEM;
                    break;
                }
                pts = np;
                cap = ncap;
            }
            pts[n++] = pt;
        }
        pos = end + 1;
    }
    if (rc == RP_OK && n == 0) {
        ps.line = 0;
        rc = fail(&ps, keys ? "no keys (expected lines of OUTPUT_TIME SOURCE_TIME)"
                            : "no breakpoints (expected lines of TIME VELOCITY)", NULL, NULL);
    }
    if (rc != RP_OK) {
        free(pts);
        return rc;
    }
    *points = pts;
    *count = n;
    return RP_OK;
}

int rpi_velocity_parse(const char *text, size_t len, const char *name,
                      rpi_point **points, size_t *count, char *err,
                      size_t err_size)
{
    return parse_text(text, len, name, 0, points, count, err, err_size);
}

int rpi_keys_parse(const char *text, size_t len, const char *name, rpi_point **points,
                   size_t *count, char *err, size_t err_size)
{
    return parse_text(text, len, name, 1, points, count, err, err_size);
}
