/*
 * bvh_read.c - motion capture in BVH (doc/DESIGN.md, "BVH"): a HIERARCHY
 * of joints with their channels, then MOTION, Frames:, Frame Time: and one
 * row of values per frame. Each channel is one channel of the stream; the
 * rate is 1 / Frame Time.
 *
 * The reader keeps the file's own bytes around the frames (the hierarchy
 * verbatim, the Frame Time line as written) and learns how each channel's
 * values are written, so that the writer (bvh_write.c) gives a file back
 * byte for byte at v = 1. It makes one pass over the frames first to
 * check every row and learn the decimals and each rotation's range, as
 * the text reader does; memory stays one row, whatever the clip's length.
 *
 * What real files do and this accepts: CR, LF, CRLF and mixed line ends;
 * tabs and runs of blanks anywhere; trailing blanks; no line end at the
 * end; E-notation and -0.0; lines of any length; frame rows that wrap over
 * several lines; '{' on the joint's line or its own; joint names with
 * spaces, ':' or '.'; End Site in any case and with a name after it;
 * 0 to 6 channels per joint in any order; a different order per joint.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

#define MAX_DEPTH 256
#define MAX_HEAD (64L << 20)       /* bytes of hierarchy: far past any rig  */
#define MAX_FRAMES (1LL << 40)
#define MAX_LAYOUT 4096            /* bytes kept of a separator or the tail */

/* ---- bytes with line numbers ------------------------------------------ */

typedef struct src {
    FILE *f;
    const char *name;
    long line;          /* of the next byte                             */
    int prev;           /* the byte before, for CRLF                     */
    long long pos;      /* offset of the next byte                       */
} src;

static int next(src *s)
{
    int c = getc(s->f);
    if (c == EOF)
        return EOF;
    s->pos++;
    if (c == '\r' || (c == '\n' && s->prev != '\r'))
        s->line++;
    s->prev = c;
    return c;
}

static int peek(src *s)
{
    int c = getc(s->f);
    if (c != EOF)
        ungetc(c, s->f);
    return c;
}

static int is_blank(int c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

/* A growing byte buffer. */
typedef struct buf {
    char *p;
    size_t n, cap;
} buf;

static int put(buf *b, int c)
{
    if (b->n + 2 > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 256;
        char *p = realloc(b->p, cap);
        if (!p)
            return -1;
        b->p = p;
        b->cap = cap;
    }
    b->p[b->n++] = (char)c;
    b->p[b->n] = '\0';
    return 0;
}

/* ---- numbers as BVH writes them ---------------------------------------- */

/* How one value was written: decimals, significant digits, exponent. */
typedef struct numfmt {
    int decimals, sig;
    char ex;            /* 0, 'e' or 'E'                                 */
} numfmt;

/* A decimal number filling the whole token (no hex, no inf or nan). */
static int parse_number(const char *t, double *v, numfmt *nf)
{
    const char *p = t;
    int digits = 0, lead = 1;
    char *end;
    nf->decimals = nf->sig = 0;
    nf->ex = 0;
    if (*p == '+' || *p == '-')
        p++;
    for (; isdigit((unsigned char)*p); p++, digits++)
        if (*p != '0' || !lead)
            lead = 0, nf->sig++;
    if (*p == '.')
        for (p++; isdigit((unsigned char)*p); p++, digits++, nf->decimals++)
            if (*p != '0' || !lead)
                lead = 0, nf->sig++;
    if (digits == 0)
        return 0;
    if (*p == 'e' || *p == 'E') {
        nf->ex = *p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!isdigit((unsigned char)*p))
            return 0;
        while (isdigit((unsigned char)*p))
            p++;
    }
    if (*p)
        return 0;
    if (nf->sig == 0)
        nf->sig = 1;
    errno = 0;
    *v = strtod(t, &end);
    return *end == '\0' && isfinite(*v);
}

/* ---- the reader --------------------------------------------------------- */

typedef struct bvh_reader {
    src s;
    bvh_meta meta;
    long long data_pos;   /* offset of the first value                  */
    long data_line;
    int data_prev;
    long long frames;     /* the Frames: count                          */
    int one_line;         /* each frame is one line (else rows wrap)    */
    long long done;       /* frames read in pass 2                      */
    double *row;
    char *tok;
    size_t tok_cap;
} bvh_reader;

static void meta_free(bvh_meta *m)
{
    int c;
    free(m->head);
    free(m->mid);
    free(m->sep);
    free(m->row_end);
    free(m->tail);
    if (m->names)
        for (c = 0; c < m->channels; c++)
            free(m->names[c]);
    free(m->names);
    free(m->style);
    free(m->digits);
    free(m->keep);
}

static void bvh_rclose(reader *r)
{
    bvh_reader *b = r->impl;
    if (b) {
        if (b->s.f)
            fclose(b->s.f);
        meta_free(&b->meta);
        free(b->row);
        free(b->tok);
        free(b);
    }
    angle_plan_free(r->angles);
    r->angles = NULL;
    r->impl = NULL;
}

/* Read one token (a run of non-blanks) into b->tok, the blanks before it
 * into `gap` when given (kept up to MAX_LAYOUT bytes). *nl says whether
 * the blanks held a line end. 1, 0 at the end of the file, -1 on error. */
static int token(bvh_reader *b, buf *gap, int *nl, long *line)
{
    size_t n = 0;
    int c;
    *nl = 0;
    while ((c = next(&b->s)) != EOF && is_blank(c)) {
        if (c == '\r' || c == '\n')
            *nl = 1;
        if (gap && gap->n < MAX_LAYOUT && put(gap, c) < 0)
            return -1;
    }
    if (c == EOF)
        return ferror(b->s.f) ? -1 : 0;
    *line = b->s.line;
    for (;;) {
        if (n + 2 > b->tok_cap) {
            size_t cap = b->tok_cap ? 2 * b->tok_cap : 64;
            char *p = realloc(b->tok, cap);
            if (!p)
                return -1;
            b->tok = p;
            b->tok_cap = cap;
        }
        if (c == '\0') {
            cli_error("%s:%ld: a NUL byte: this is not a BVH file", b->s.name, b->s.line);
            return -2;
        }
        b->tok[n++] = (char)c;
        c = peek(&b->s);
        if (c == EOF || is_blank(c))
            break;
        c = next(&b->s);
    }
    b->tok[n] = '\0';
    return 1;
}

/* ---- the hierarchy ----------------------------------------------------- */

typedef struct joint {
    char *name;
    int end_site;
} joint;

typedef struct hier {
    joint stack[MAX_DEPTH];
    int depth;              /* open braces                              */
    char *pending;          /* a joint named, its '{' not yet seen      */
    int pending_end;
    int roots, seen_hierarchy;
    int channels;
    char **names;
    unsigned char *rot;
    int has_channels[MAX_DEPTH];
    int has_offset[MAX_DEPTH];
} hier;

static void hier_free(hier *h)
{
    int i;
    for (i = 0; i < h->depth; i++)
        free(h->stack[i].name);
    free(h->pending);
}

/* Split a line into words in place; at most max. */
static int words(char *line, char **w, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p && is_blank((unsigned char)*p))
            p++;
        if (!*p || n == max)
            return n;
        w[n++] = p;
        while (*p && !is_blank((unsigned char)*p))
            p++;
        if (*p)
            *p++ = '\0';
    }
}

/* The name after ROOT / JOINT / End Site: the rest of the line, blanks
 * and a '{' at its end taken off (names may hold blanks). Sets *brace. */
static char *name_of(const char *rest, int *brace)
{
    size_t len;
    char *n;
    while (*rest == ' ' || *rest == '\t')
        rest++;
    len = strlen(rest);
    while (len > 0 && (rest[len - 1] == ' ' || rest[len - 1] == '\t'))
        len--;
    *brace = len > 0 && rest[len - 1] == '{';
    if (*brace) {
        len--;
        while (len > 0 && (rest[len - 1] == ' ' || rest[len - 1] == '\t'))
            len--;
    }
    n = malloc(len + 1);
    if (n) {
        memcpy(n, rest, len);
        n[len] = '\0';
    }
    return n;
}

static int open_brace(hier *h, const char *file, long line)
{
    if (!h->pending) {
        cli_error("%s:%ld: '{' without a ROOT, JOINT or End Site before it", file, line);
        return -1;
    }
    if (h->depth == MAX_DEPTH) {
        cli_error("%s:%ld: joints nested more than %d deep", file, line, MAX_DEPTH);
        return -1;
    }
    h->stack[h->depth].name = h->pending;
    h->stack[h->depth].end_site = h->pending_end;
    h->has_channels[h->depth] = h->has_offset[h->depth] = 0;
    h->depth++;
    h->pending = NULL;
    return 0;
}

static const char *const channel_names[] = { "Xposition", "Yposition", "Zposition",
                                             "Xrotation", "Yrotation", "Zrotation" };

static int add_channels(hier *h, char **w, int n, const char *file, long line)
{
    char *end;
    long count;
    int i, k, seen = 0;
    joint *j = &h->stack[h->depth - 1];
    if (n < 2) {
        cli_error("%s:%ld: CHANNELS needs a count", file, line);
        return -1;
    }
    count = strtol(w[1], &end, 10);
    if (*end || end == w[1] || count < 0 || count > 6) {
        cli_error("%s:%ld: CHANNELS '%s': give a count from 0 to 6", file, line, w[1]);
        return -1;
    }
    if (count != n - 2) {
        cli_error("%s:%ld: CHANNELS %ld, but %d channel names follow", file, line, count, n - 2);
        return -1;
    }
    if (j->end_site) {
        cli_error("%s:%ld: an End Site has no channels", file, line);
        return -1;
    }
    if (h->has_channels[h->depth - 1]++) {
        cli_error("%s:%ld: a second CHANNELS line for joint %s", file, line, j->name);
        return -1;
    }
    if (h->channels + count > CLI_MAX_CHANNELS) {
        cli_error("%s:%ld: more than %d channels in all", file, line, CLI_MAX_CHANNELS);
        return -1;
    }
    for (i = 2; i < n; i++) {
        for (k = 0; k < 6; k++)
            if (!strcasecmp(w[i], channel_names[k]))
                break;
        if (k == 6) {
            cli_error("%s:%ld: channel '%.40s': use Xposition .. Zposition, Xrotation .. "
                      "Zrotation", file, line, w[i]);
            return -1;
        }
        if (seen & (1 << k)) {
            cli_error("%s:%ld: channel %s twice for joint %s", file, line, w[i], j->name);
            return -1;
        }
        seen |= 1 << k;
        {
            size_t len = strlen(j->name) + strlen(w[i]) + 2;
            char *full = malloc(len);
            if (!full)
                return -1;
            snprintf(full, len, "%s.%s", j->name, w[i]);
            h->names[h->channels] = full;
            h->rot[h->channels] = k >= 3;
            h->channels++;
        }
    }
    return 0;
}

/* One line of the hierarchy. 1 at MOTION, 0 to go on, -1 after a message. */
static int hier_line(hier *h, char *line, const char *file, long lineno)
{
    char *copy = strdup(line), *w[16];
    int n, i, rc = 0, brace;
    if (!copy)
        return -1;
    n = words(copy, w, 16);
    if (n == 0)
        goto done;
    if (!h->seen_hierarchy) {
        if (strcasecmp(w[0], "HIERARCHY") != 0 || n > 1) {
            cli_error("%s:%ld: not a BVH file: it does not start with HIERARCHY", file, lineno);
            rc = -1;
        }
        h->seen_hierarchy = 1;
        goto done;
    }
    if (!strcasecmp(w[0], "ROOT") || !strcasecmp(w[0], "JOINT") ||
        (!strcasecmp(w[0], "End") && n >= 2 && !strncasecmp(w[1], "Site", 4) &&
         (w[1][4] == '\0' || w[1][4] == '{'))) {
        int is_root = !strcasecmp(w[0], "ROOT"), is_end = !strcasecmp(w[0], "End");
        const char *rest = line + (w[is_end ? 1 : 0] - copy) + (is_end ? 4 : strlen(w[0]));
        if (h->pending) {
            cli_error("%s:%ld: '%s' before the '{' of %s", file, lineno, w[0], h->pending);
            rc = -1;
            goto done;
        }
        if (is_root && h->depth > 0) {
            cli_error("%s:%ld: ROOT inside joint %s (a '}' is missing)", file, lineno,
                      h->stack[h->depth - 1].name);
            rc = -1;
            goto done;
        }
        if (!is_root && h->depth == 0) {
            cli_error("%s:%ld: %s outside any ROOT", file, lineno, is_end ? "End Site" : "JOINT");
            rc = -1;
            goto done;
        }
        if (!is_root && h->stack[h->depth - 1].end_site) {
            cli_error("%s:%ld: an End Site has no joints inside", file, lineno);
            rc = -1;
            goto done;
        }
        h->pending = name_of(rest, &brace);
        h->pending_end = is_end;
        if (!h->pending) {
            rc = -1;
            goto done;
        }
        if (!is_end && !*h->pending) {
            cli_error("%s:%ld: %s without a name", file, lineno, w[0]);
            rc = -1;
            goto done;
        }
        if (is_end) {
            /* an end site's name (some exporters write one) is not a joint's */
            free(h->pending);
            h->pending = strdup("End Site");
            if (!h->pending) {
                rc = -1;
                goto done;
            }
        }
        h->roots += is_root;
        if (brace)
            rc = open_brace(h, file, lineno);
        goto done;
    }
    if (w[0][0] == '{' || w[0][0] == '}') {
        /* a line of braces only: "{", "}", "} }" */
        for (i = 0; i < n && rc == 0; i++) {
            const char *p;
            for (p = w[i]; *p && rc == 0; p++) {
                if (*p == '{') {
                    rc = open_brace(h, file, lineno);
                } else if (*p == '}') {
                    if (h->pending) {
                        cli_error("%s:%ld: '}' before the '{' of %s", file, lineno, h->pending);
                        rc = -1;
                    } else if (h->depth == 0) {
                        cli_error("%s:%ld: '}' without a '{' (unbalanced braces)", file, lineno);
                        rc = -1;
                    } else {
                        h->depth--;
                        free(h->stack[h->depth].name);
                        h->stack[h->depth].name = NULL;
                    }
                } else {
                    cli_error("%s:%ld: '%.40s' after a brace", file, lineno, w[i]);
                    rc = -1;
                }
            }
        }
        goto done;
    }
    if (!strcasecmp(w[0], "MOTION")) {
        if (h->pending || h->depth > 0) {
            cli_error("%s:%ld: MOTION with %d '{' not closed (unbalanced braces)", file, lineno,
                      h->depth + (h->pending != NULL));
            rc = -1;
        } else if (h->roots == 0) {
            cli_error("%s:%ld: MOTION before any ROOT", file, lineno);
            rc = -1;
        } else if (n > 1) {
            cli_error("%s:%ld: '%.40s' after MOTION", file, lineno, w[1]);
            rc = -1;
        } else {
            rc = 1;
        }
        goto done;
    }
    if (h->pending || h->depth == 0) {
        cli_error("%s:%ld: %s outside a joint's braces", file, lineno, w[0]);
        rc = -1;
        goto done;
    }
    if (!strcasecmp(w[0], "OFFSET")) {
        double v;
        numfmt nf;
        if (n != 4) {
            cli_error("%s:%ld: OFFSET needs 3 numbers, not %d", file, lineno, n - 1);
            rc = -1;
            goto done;
        }
        for (i = 1; i < 4; i++)
            if (!parse_number(w[i], &v, &nf)) {
                cli_error("%s:%ld: OFFSET: '%.40s' is not a number", file, lineno, w[i]);
                rc = -1;
                goto done;
            }
        if (h->has_offset[h->depth - 1]++) {
            cli_error("%s:%ld: a second OFFSET for %s", file, lineno,
                      h->stack[h->depth - 1].name);
            rc = -1;
        }
        goto done;
    }
    if (!strcasecmp(w[0], "CHANNELS")) {
        rc = add_channels(h, w, n, file, lineno);
        goto done;
    }
    cli_error("%s:%ld: '%.40s' is not a BVH keyword (ROOT, JOINT, End Site, OFFSET, "
              "CHANNELS, braces, MOTION)", file, lineno, w[0]);
    rc = -1;
done:
    free(copy);
    return rc;
}

/* From the start of the file through the MOTION line, kept in b->meta.head.
 * 0 or -1 after a message. */
static int read_hierarchy(bvh_reader *b, hier *h)
{
    buf head = { NULL, 0, 0 }, line = { NULL, 0, 0 };
    long lineno = 1;
    int c, rc = 0;
    for (;;) {
        line.n = 0;
        if (line.p)
            line.p[0] = '\0';
        lineno = b->s.line;
        while ((c = next(&b->s)) != EOF) {
            if (put(&head, c) < 0) {
                rc = -2;
                break;
            }
            if (c == '\0') {
                cli_error("%s:%ld: a NUL byte: this is not a BVH file", b->s.name, lineno);
                rc = -1;
                break;
            }
            if (c == '\n')
                break;
            if (c == '\r') {
                if (peek(&b->s) == '\n' && put(&head, next(&b->s)) < 0)
                    rc = -2;
                break;
            }
            if (put(&line, c) < 0) {
                rc = -2;
                break;
            }
        }
        if (rc)
            break;
        if ((long)head.n > MAX_HEAD) {
            cli_error("%s: no MOTION in the first %ld MiB: not a BVH file", b->s.name,
                      MAX_HEAD >> 20);
            rc = -1;
            break;
        }
        /* a UTF-8 byte order mark is not part of the first keyword */
        if (lineno == 1 && line.n >= 3 && memcmp(line.p, "\xEF\xBB\xBF", 3) == 0)
            memmove(line.p, line.p + 3, line.n - 2);
        if (line.n > 0) {
            rc = hier_line(h, line.p, b->s.name, lineno);
            if (rc != 0)
                break;
        }
        if (c == EOF) {
            if (ferror(b->s.f))
                cli_error("%s: %s", b->s.name, strerror(errno));
            else if (!h->seen_hierarchy)
                cli_error("%s: an empty file", b->s.name);
            else
                cli_error("%s:%ld: the file ends before MOTION", b->s.name, b->s.line);
            rc = -1;
            break;
        }
    }
    free(line.p);
    if (rc == -2)
        cli_error("out of memory");
    if (rc < 0) {
        free(head.p);
        return -1;
    }
    b->meta.head = head.p;
    b->meta.head_len = head.n;
    return 0;
}

/* ---- MOTION, Frames:, Frame Time: ------------------------------------ */

/* Read the next token, which must be `want` (any case); the blanks and the
 * token go into `into`. */
static int expect_word(bvh_reader *b, buf *into, const char *want, const char *what)
{
    int nl, rc;
    long line = b->s.line;
    size_t i;
    rc = token(b, into, &nl, &line);
    if (rc == 1 && strcasecmp(b->tok, want) == 0) {
        for (i = 0; b->tok[i]; i++)
            if (put(into, b->tok[i]) < 0)
                return -1;
        return 0;
    }
    if (rc == 1)
        cli_error("%s:%ld: '%.40s' where %s should be", b->s.name, line, b->tok, what);
    else if (rc == 0)
        cli_error("%s:%ld: the file ends before %s", b->s.name, b->s.line, what);
    else if (rc == -1)
        cli_error("%s: %s", b->s.name, ferror(b->s.f) ? strerror(errno) : "out of memory");
    return -1;
}

static int read_motion_header(bvh_reader *b, double *rate)
{
    buf mid = { NULL, 0, 0 }, head = { b->meta.head, b->meta.head_len, b->meta.head_len + 1 };
    numfmt nf;
    double v, ft;
    int nl, rc = -1;
    long line = b->s.line;
    size_t i;
    char *end;
    /* "Frames:" and its count; head keeps everything before the count */
    if (expect_word(b, &head, "Frames:", "'Frames:'") < 0)
        goto out;
    if (token(b, &head, &nl, &line) != 1) {
        cli_error("%s:%ld: the file ends before the frame count", b->s.name, b->s.line);
        goto out;
    }
    errno = 0;
    b->frames = strtoll(b->tok, &end, 10);
    if (*end || end == b->tok || errno || b->frames < 0 || b->frames > MAX_FRAMES) {
        cli_error("%s:%ld: Frames: '%.40s' is not a whole number from 1 to 2^40", b->s.name,
                  line, b->tok);
        goto out;
    }
    if (b->frames == 0) {
        cli_error("%s:%ld: Frames: 0: the clip has no frames", b->s.name, line);
        goto out;
    }
    /* "Frame Time:" and the time, kept as written */
    if (expect_word(b, &mid, "Frame", "'Frame Time:'") < 0 ||
        expect_word(b, &mid, "Time:", "'Frame Time:'") < 0)
        goto out;
    if (token(b, &mid, &nl, &line) != 1) {
        cli_error("%s:%ld: the file ends before the frame time", b->s.name, b->s.line);
        goto out;
    }
    if (!parse_number(b->tok, &ft, &nf) || !(ft > 0) || !(1.0 / ft < 1e9)) {
        cli_error("%s:%ld: Frame Time: '%.40s' is not a time in seconds above 0", b->s.name,
                  line, b->tok);
        goto out;
    }
    for (i = 0; b->tok[i]; i++)
        if (put(&mid, b->tok[i]) < 0)
            goto nomem;
    /* the time is rounded to its digits: if a whole rate fits within that
     * rounding, it is the rate (.0083333 is 120 Hz, 0.033333 is 30 Hz) */
    {
        double unit = pow(10, -(double)nf.decimals), hz = floor(1.0 / ft + 0.5);
        if (nf.ex) {
            const char *e = strpbrk(b->tok, "eE");
            unit *= pow(10, strtod(e + 1, NULL));
        }
        v = 1.0 / ft;
        if (hz >= 1 && fabs(1.0 / hz - ft) <= unit / 2 * (1 + 1e-9))
            v = hz;
        *rate = v;
    }
    b->meta.frame_time = ft;
    rc = 0;
    goto out;
nomem:
    cli_error("out of memory");
out:
    b->meta.head = head.p;
    b->meta.head_len = head.n;
    b->meta.mid = mid.p;
    b->meta.mid_len = mid.n;
    if (rc < 0)
        return -1;
    /* the blanks before the first value belong to mid: token() puts them
     * there on the first call of pass 1 */
    return 0;
}

/* ---- the frames ------------------------------------------------------- */

/* What pass 1 learns of one channel's values. */
typedef struct learned {
    char style;         /* 'f', 'e', 'E', or 'g' / 'G' once they mix     */
    int decimals, sig;  /* the most seen                                 */
    int fewest;         /* the fewest decimals seen                      */
    int zero_end;       /* the most decimals of a value ending in 0, -1  */
} learned;

/* A column of fixed decimals whose writer took the trailing zeros off
 * ("12.313" beside "12.3456", "0.0"): some value has fewer decimals than
 * the most, and none ends in a zero it could have dropped. */
static int trimmed(const learned *l, int *keep)
{
    *keep = l->fewest < 1 ? l->fewest : 1;
    return l->style == 'f' && l->fewest < l->decimals && l->zero_end <= *keep;
}

/* Check a value's token, and learn its format when `l` is given; -1 after
 * a message. */
static int value(bvh_reader *b, int c, long line, long long frame, double *v, learned *l)
{
    numfmt nf;
    if (!parse_number(b->tok, v, &nf)) {
        cli_error("%s:%ld: '%.40s' is not a number (frame %lld, channel %s)", b->s.name, line,
                  b->tok, frame, b->meta.names[c]);
        return -1;
    }
    if (l) {
        /* a column written both with and without exponents came from a %g
         * writer: it is written back with its significant digits */
        char st = nf.ex ? nf.ex : 'f';
        const char *e = strpbrk(b->tok, "eE");
        size_t len = e ? (size_t)(e - b->tok) : strlen(b->tok);
        if (frame == 1) {
            l->style = st;
            l->fewest = nf.decimals;
            l->zero_end = -1;
        }
        if (nf.decimals < l->fewest)
            l->fewest = nf.decimals;
        if (nf.decimals > 0 && b->tok[len - 1] == '0' && nf.decimals > l->zero_end)
            l->zero_end = nf.decimals;
        else if (l->style != st && l->style != 'g' && l->style != 'G')
            l->style = st == 'E' || l->style == 'E' ? 'G' : 'g';
        if (nf.decimals > l->decimals)
            l->decimals = nf.decimals;
        if (nf.sig > l->sig)
            l->sig = nf.sig > 17 ? 17 : nf.sig;
    }
    return 0;
}

/* Pass 1: every frame checked, formats, ranges and the row layout learned.
 * `lo` and `hi` get each channel's range. 0 or -1 after a message. */
static int scan_frames(bvh_reader *b, double *lo, double *hi, learned *l)
{
    const int C = b->meta.channels;
    buf gap = { NULL, 0, 0 }, mid = { b->meta.mid, b->meta.mid_len, b->meta.mid_len + 1 };
    long long f = 1;
    long line = b->s.line, row_line = 0;
    int k = 0, nl, rc, result = -1;
    for (;;) {
        buf *g = f == 1 && k == 0 ? &mid : &gap;
        double v;
        gap.n = 0;
        if (gap.p)
            gap.p[0] = '\0';
        rc = token(b, g, &nl, &line);
        if (rc == -1) {
            cli_error(ferror(b->s.f) ? "%s: read error" : "out of memory", b->s.name);
            goto out;
        }
        if (rc == -2)
            goto out;
        if (rc == 0) {
            if (k != 0) {
                cli_error("%s:%ld: the last frame has %d of the %d values", b->s.name, row_line,
                          k, C);
                goto out;
            }
            if (f - 1 < b->frames) {
                cli_error("%s:%ld: the file ends after %lld frames, but Frames: says %lld",
                          b->s.name, b->s.line, f - 1, b->frames);
                goto out;
            }
            /* what follows the last value: its line end, if any */
            free(b->meta.tail);
            b->meta.tail = strdup(gap.p ? gap.p : "");
            if (!b->meta.tail)
                goto nomem;
            break;
        }
        if (k == 0) {
            if (f > b->frames) {
                cli_error("%s:%ld: more frames than Frames: says (%lld)", b->s.name, line,
                          b->frames);
                goto out;
            }
            if (f > 1 && !nl) {
                cli_error(b->one_line ? "%s:%ld: more than %d values on a row (the hierarchy "
                                        "has %d channels)"
                                      : "%s:%ld: a frame's %d values end inside a line: a row "
                                        "is short or long (the hierarchy has %d channels)",
                          b->s.name, line, C, C);
                goto out;
            }
            if (f == 2) {
                b->meta.row_end = strdup(gap.p ? gap.p : "");
                if (!b->meta.row_end)
                    goto nomem;
            }
            row_line = line;
        } else if (nl) {
            if (f == 1 && k > 0 && b->one_line) {
                b->one_line = 0;    /* the first frame wraps: rows may wrap */
            } else if (b->one_line) {
                cli_error("%s:%ld: %d values on the row of frame %lld, expected %d (the "
                          "hierarchy's channels)", b->s.name, row_line, k, f, C);
                goto out;
            }
        }
        if (f == 1 && k == 1) {
            b->meta.sep = strdup(gap.p ? gap.p : " ");
            if (!b->meta.sep)
                goto nomem;
        }
        if (value(b, k, line, f, &v, &l[k]) < 0)
            goto out;
        if (f == 1 || v < lo[k])
            lo[k] = v;
        if (f == 1 || v > hi[k])
            hi[k] = v;
        if (++k == C) {
            k = 0;
            f++;
        }
    }
    result = 0;
    goto out;
nomem:
    cli_error("out of memory");
out:
    b->meta.mid = mid.p;
    b->meta.mid_len = mid.n;
    free(gap.p);
    return result;
}

static long bvh_read(reader *r, void *out, long n)
{
    bvh_reader *b = r->impl;
    double *o = out;
    long got = 0;
    const int C = b->meta.channels;
    while (got < n && b->done < b->frames) {
        int c, nl;
        long line;
        for (c = 0; c < C; c++) {
            int rc = token(b, NULL, &nl, &line);
            if (rc != 1) {
                /* pass 1 saw a whole file: it changed under us */
                cli_error("%s: the file changed while it was read", r->name);
                return -1;
            }
            if (value(b, c, line, b->done + 1, &o[(size_t)got * (size_t)C + (size_t)c], NULL) < 0)
                return -1;
        }
        got++;
        b->done++;
    }
    return got;
}

int bvh_reader_open(reader *r, const char *path, const read_opts *o)
{
    bvh_reader *b = calloc(1, sizeof *b);
    hier h;
    double rate = 0, *lo = NULL, *hi = NULL;
    learned *l = NULL;
    int c;
    memset(&h, 0, sizeof h);
    if (!b) {
        cli_error("out of memory");
        return -1;
    }
    if (o->rate > 0 || o->time_column) {
        cli_error("%s: %s is for text and raw input: a BVH file's rate is 1 / its Frame Time",
                  r->name, o->rate > 0 ? "--rate" : "--time-column");
        free(b);
        return -1;
    }
    r->impl = b;
    r->close = bvh_rclose;
    b->s.name = r->name;
    b->s.line = 1;
    b->s.f = fopen(path, "rb");
    if (!b->s.f) {
        cli_error("%s: %s", r->name, strerror(errno));
        goto fail;
    }
    h.names = calloc(CLI_MAX_CHANNELS, sizeof *h.names);
    h.rot = calloc(CLI_MAX_CHANNELS, 1);
    if (!h.names || !h.rot) {
        cli_error("out of memory");
        goto fail;
    }
    if (read_hierarchy(b, &h) < 0)
        goto fail;
    b->meta.names = h.names;    /* the reader owns them from here */
    b->meta.channels = h.channels;
    h.names = NULL;
    if (h.channels == 0) {
        cli_error("%s: the hierarchy has no channels: nothing moves", r->name);
        goto fail;
    }
    if (read_motion_header(b, &rate) < 0)
        goto fail;
    b->meta.style = calloc((size_t)h.channels, 1);
    b->meta.digits = calloc((size_t)h.channels, sizeof(int));
    b->meta.keep = calloc((size_t)h.channels, sizeof(int));
    lo = calloc((size_t)h.channels, sizeof *lo);
    hi = calloc((size_t)h.channels, sizeof *hi);
    l = calloc((size_t)h.channels, sizeof *l);
    b->row = calloc((size_t)h.channels, sizeof *b->row);
    r->angles = angle_plan_new(h.channels);
    if (!b->meta.style || !b->meta.digits || !b->meta.keep || !lo || !hi || !l || !b->row || !r->angles) {
        cli_error("out of memory");
        goto fail;
    }
    b->data_pos = b->s.pos;
    b->data_line = b->s.line;
    b->data_prev = b->s.prev;
    b->one_line = 1;
    if (scan_frames(b, lo, hi, l) < 0)
        goto fail;
    for (c = 0; c < h.channels; c++) {
        b->meta.style[c] = trimmed(&l[c], &b->meta.keep[c]) ? 't' : l[c].style;
        b->meta.digits[c] = l[c].style == 'g' || l[c].style == 'G' ? l[c].sig : l[c].decimals;
    }
    if (!b->meta.sep && !(b->meta.sep = strdup(" ")))
        goto nomem;
    if (!b->meta.row_end) {
        /* one frame: the rows end as the file's lines do */
        const char *eol = memchr(b->meta.head, '\r', b->meta.head_len) ? "\r\n" : "\n";
        if (!(b->meta.row_end = strdup(eol)))
            goto nomem;
    }
    for (c = 0; c < h.channels; c++)
        if (h.rot[c])
            angle_plan_set(r->angles, c, 360.0, lo[c], hi[c]);
    free(lo);
    free(hi);
    free(l);
    free(h.rot);
    hier_free(&h);
    /* pass 2 starts at the first value */
    if (fseek(b->s.f, (long)b->data_pos, SEEK_SET) != 0) {
        cli_error("%s: %s", r->name, strerror(errno));
        goto fail_nofree;
    }
    b->s.pos = b->data_pos;
    b->s.line = b->data_line;
    b->s.prev = b->data_prev;
    r->channels = b->meta.channels;
    r->rate = rate;
    r->frames = b->frames;
    r->use_double = 1;
    r->int_bits = 0;
    r->fmt.kind = FMT_BVH;
    r->bvh = &b->meta;
    r->read = bvh_read;
    return 0;
nomem:
    cli_error("out of memory");
fail:
    free(lo);
    free(hi);
    free(l);
    free(h.rot);
    if (h.names) {
        for (c = 0; c < h.channels; c++)
            free(h.names[c]);
        free(h.names);
    }
    hier_free(&h);
fail_nofree:
    bvh_rclose(r);
    return -1;
}
