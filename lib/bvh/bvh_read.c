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
 *
 * This file reads; the clip's object, its accessors and its channel plan
 * are bvh_clip.c.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bvh.h"

#define MAX_FRAMES (1LL << 40)
#define MAX_LAYOUT 4096            /* bytes kept of a separator or the tail */

/* Read one token (a run of non-blanks) into b->tok, the blanks before it
 * into `gap` when given (kept up to MAX_LAYOUT bytes). *nl says whether
 * the blanks held a line end. 1, 0 at the end of the file, -1 on error. */
static int token(rp_bvh *b, bvh_buf *gap, int *nl, long *line)
{
    size_t kept = 0;
    int c;
    *nl = 0;
    while ((c = bvh_next(&b->s)) != EOF && bvh_is_blank(c)) {
        if (c == '\r' || c == '\n')
            *nl = 1;
        if (gap && kept++ < MAX_LAYOUT && bvh_put(gap, c) < 0)
            return -1;
    }
    if (c == EOF)
        return ferror(b->s.f) ? -1 : 0;
    *line = b->s.line;
    b->tok.n = 0;
    for (;;) {
        if (c == '\0') {
            bvh_say(b->msg, "%s:%ld: a NUL byte: this is not a BVH file", b->s.name, b->s.line);
            return -2;
        }
        if (bvh_put(&b->tok, c) < 0)
            return -1;
        c = bvh_peek(&b->s);
        if (c == EOF || bvh_is_blank(c))
            break;
        c = bvh_next(&b->s);
    }
    return 1;
}

/* ---- MOTION, Frames:, Frame Time: ------------------------------------ */

/* Read the next token, which must be `want` (any case); the blanks and the
 * token go into `into`. */
static int expect_word(rp_bvh *b, bvh_buf *into, const char *want, const char *what)
{
    int nl, rc;
    long line = b->s.line;
    rc = token(b, into, &nl, &line);
    if (rc == 1 && strcasecmp(b->tok.p, want) == 0)
        return bvh_puts(into, b->tok.p);
    if (rc == 1)
        bvh_say(b->msg, "%s:%ld: '%.40s' where %s should be", b->s.name, line, b->tok.p, what);
    else if (rc == 0)
        bvh_say(b->msg, "%s:%ld: the file ends before %s", b->s.name, b->s.line, what);
    else if (rc == -1)
        bvh_say(b->msg, "%s: %s", b->s.name, ferror(b->s.f) ? strerror(errno) : "out of memory");
    return -1;
}

static int read_motion_header(rp_bvh *b, double *rate)
{
    bvh_buf mid = { NULL, 0, 0 }, head = { b->meta.head, b->meta.head_len, b->meta.head_len + 1 };
    bvh_numfmt nf;
    double v, ft;
    int nl, rc = -1;
    long line = b->s.line;
    char *end;
    /* "Frames:" and its count; head keeps everything before the count */
    if (expect_word(b, &head, "Frames:", "'Frames:'") < 0)
        goto out;
    if (token(b, &head, &nl, &line) != 1) {
        bvh_say(b->msg, "%s:%ld: the file ends before the frame count", b->s.name, b->s.line);
        goto out;
    }
    errno = 0;
    b->frames = strtoll(b->tok.p, &end, 10);
    if (*end || end == b->tok.p || errno || b->frames < 0 || b->frames > MAX_FRAMES) {
        bvh_say(b->msg, "%s:%ld: Frames: '%.40s' is not a whole number from 1 to 2^40", b->s.name,
                  line, b->tok.p);
        goto out;
    }
    if (b->frames == 0) {
        bvh_say(b->msg, "%s:%ld: Frames: 0: the clip has no frames", b->s.name, line);
        goto out;
    }
    /* "Frame Time:" and the time, kept as written */
    if (expect_word(b, &mid, "Frame", "'Frame Time:'") < 0 ||
        expect_word(b, &mid, "Time:", "'Frame Time:'") < 0)
        goto out;
    if (token(b, &mid, &nl, &line) != 1) {
        bvh_say(b->msg, "%s:%ld: the file ends before the frame time", b->s.name, b->s.line);
        goto out;
    }
    if (!bvh_parse_number(b->tok.p, &ft, &nf) || !(ft > 0)) {
        bvh_say(b->msg, "%s:%ld: Frame Time: '%.40s' is not a time in seconds above 0", b->s.name,
                  line, b->tok.p);
        goto out;
    }
    /* the rates a map takes: a frame time is one over them */
    if (!(1.0 / ft < 1e9) || !(ft <= 1e6)) {
        bvh_say(b->msg, "%s:%ld: Frame Time: %.40s s is a rate of %g Hz: BVH clips here run at "
                  "1e-6 Hz to 1e9 Hz (a frame time from 1e-9 s to 1e6 s)", b->s.name, line,
                  b->tok.p, 1.0 / ft);
        goto out;
    }
    if (bvh_puts(&mid, b->tok.p) < 0)
        goto nomem;
    /* the time is rounded to its digits: if a whole rate fits within that
     * rounding, it is the rate (.0083333 is 120 Hz, 0.033333 is 30 Hz) */
    {
        double unit = pow(10, -(double)nf.decimals), hz = floor(1.0 / ft + 0.5);
        if (nf.ex) {
            const char *e = strpbrk(b->tok.p, "eE");
            unit *= pow(10, strtod(e + 1, NULL));
        }
        v = 1.0 / ft;
        if (hz >= 1 && fabs(1.0 / hz - ft) <= unit / 2 * (1 + 1e-9))
            v = hz;
        *rate = v;
    }
    rc = 0;
    goto out;
nomem:
    bvh_say(b->msg, "out of memory");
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
    int varies;         /* not every value is the first, bit for bit     */
    int neg_zero;       /* "-0.0000" written: its writer keeps the sign  */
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
static int value(rp_bvh *b, int c, long line, long long frame, double *v, learned *l)
{
    bvh_numfmt nf;
    if (!bvh_parse_number(b->tok.p, v, &nf)) {
        bvh_say(b->msg, "%s:%ld: '%.40s' is not a number (frame %lld, channel %s)", b->s.name, line,
                  b->tok.p, frame, b->meta.names[c]);
        return -1;
    }
    if (l) {
        /* a column written both with and without exponents came from a %g
         * writer: it is written back with its significant digits */
        char st = nf.ex ? nf.ex : 'f';
        const char *e = strpbrk(b->tok.p, "eE");
        size_t len = e ? (size_t)(e - b->tok.p) : strlen(b->tok.p);
        if (frame == 1) {
            l->style = st;
            l->fewest = nf.decimals;
            l->zero_end = -1;
        }
        if (*v == 0 && b->tok.p[0] == '-')
            l->neg_zero = 1;
        if (nf.decimals < l->fewest)
            l->fewest = nf.decimals;
        if (nf.decimals > 0 && b->tok.p[len - 1] == '0' && nf.decimals > l->zero_end)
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
static int scan_frames(rp_bvh *b, double *lo, double *hi, learned *l)
{
    const int C = b->meta.channels;
    bvh_buf gap = { NULL, 0, 0 }, mid = { b->meta.mid, b->meta.mid_len, b->meta.mid_len + 1 };
    long long f = 1;
    long line = b->s.line, row_line = 0, last_line = b->s.line;
    int k = 0, nl, rc, result = -1;
    /* the rows' end: the first row's, or another that more rows use (a
     * file of CRLF rows whose first row, added by hand, ends in LF) */
    char *other_end = NULL;
    long long n_first_end = 0, n_other_end = 0;
    for (;;) {
        bvh_buf *g = f == 1 && k == 0 ? &mid : &gap;
        double v;
        gap.n = 0;
        if (gap.p)
            gap.p[0] = '\0';
        rc = token(b, g, &nl, &line);
        if (rc == -1) {
            bvh_say(b->msg, ferror(b->s.f) ? "%s: read error" : "out of memory", b->s.name);
            goto out;
        }
        if (rc == -2)
            goto out;
        if (rc == 0) {
            if (k != 0) {
                bvh_say(b->msg, "%s:%ld: the last frame has %d of the %d values", b->s.name, row_line,
                          k, C);
                goto out;
            }
            if (f - 1 < b->frames) {
                bvh_say(b->msg, "%s:%ld: the file ends after %lld frames, but Frames: says %lld",
                          b->s.name, last_line, f - 1, b->frames);
                goto out;
            }
            if (n_other_end > n_first_end) {
                free(b->meta.row_end);
                b->meta.row_end = other_end;
                other_end = NULL;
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
                bvh_say(b->msg, "%s:%ld: more frames than Frames: says (%lld)", b->s.name, line,
                          b->frames);
                goto out;
            }
            if (f > 1 && !nl) {
                bvh_say(b->msg, b->one_line ? "%s:%ld: more than %d values on a row (the hierarchy "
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
                n_first_end = 1;
            } else if (f > 2) {
                const char *end = gap.p ? gap.p : "";
                if (!strcmp(end, b->meta.row_end))
                    n_first_end++;
                else if (other_end && !strcmp(end, other_end))
                    n_other_end++;
                else if (!other_end) {
                    if (!(other_end = strdup(end)))
                        goto nomem;
                    n_other_end = 1;
                }
            }
            row_line = line;
        } else if (nl) {
            if (f == 1 && k > 0 && b->one_line) {
                b->one_line = 0;    /* the first frame wraps: rows may wrap */
            } else if (b->one_line) {
                bvh_say(b->msg, "%s:%ld: %d values on the row of frame %lld, expected %d (the "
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
        last_line = line;
        if (f == 1)
            b->first[k] = v;
        else if (v != b->first[k] || signbit(v) != signbit(b->first[k]))
            l[k].varies = 1;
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
    bvh_say(b->msg, "out of memory");
out:
    b->meta.mid = mid.p;
    b->meta.mid_len = mid.n;
    free(gap.p);
    free(other_end);
    return result;
}

long rp_bvh_read(rp_bvh *b, double *out, long n)
{
    double *o = out;
    long got = 0;
    int C;
    if (!b || !b->opened || n < 0 || (n > 0 && !out))
        return RP_ERR_ARG;
    C = b->meta.channels;
    while (got < n && b->done < b->frames) {
        int c, nl;
        long line;
        for (c = 0; c < C; c++) {
            int rc = token(b, NULL, &nl, &line);
            if (rc != 1) {
                /* pass 1 saw a whole file: it changed under us */
                bvh_say(b->msg, "%s: the file changed while it was read", b->s.name);
                return RP_ERR_IO;
            }
            if (value(b, c, line, b->done + 1, &o[(size_t)got * (size_t)C + (size_t)c], NULL) < 0)
                return RP_ERR_IO;
        }
        got++;
        b->done++;
    }
    return got;
}

int rp_bvh_open(rp_bvh *b, const char *path, const char *name)
{
    FILE *f;
    if (!b || !path)
        return RP_ERR_ARG;
    bvh_clip_clear(b);
    f = fopen(path, "rb");
    if (!f) {
        bvh_say(b->msg, "%s: %s", name ? name : path, strerror(errno));
        return RP_ERR_IO;
    }
    return rp_bvh_open_file(b, f, name ? name : path);
}

int rp_bvh_open_file(rp_bvh *b, FILE *f, const char *name)
{
    bvh_hier h;
    learned *l = NULL;
    int c, rc = RP_ERR_VALUE;
    if (!b || !f || !name) {
        if (f)
            fclose(f);
        return RP_ERR_ARG;
    }
    bvh_clip_clear(b);
    memset(&h, 0, sizeof h);
    h.msg = b->msg;
    b->s.msg = b->msg;
    b->s.f = f;
    b->name = malloc(strlen(name) + 1);
    if (!b->name) {
        bvh_say(b->msg, "out of memory");
        bvh_clip_keep_message(b);
        return RP_ERR_NOMEM;
    }
    strcpy(b->name, name);
    b->s.name = name = b->name;
    b->s.line = 1;
    h.names = calloc(BVH_MAX_CHANNELS, sizeof *h.names);
    h.rot = calloc(BVH_MAX_CHANNELS, 1);
    h.joint_of = calloc(BVH_MAX_CHANNELS, sizeof *h.joint_of);
    if (!h.names || !h.rot || !h.joint_of)
        goto nomem;
    if (bvh_read_hierarchy(&b->s, &h, &b->meta.head, &b->meta.head_len) < 0)
        goto fail;
    b->meta.names = h.names;    /* the clip owns them from here */
    b->meta.rot = h.rot;
    b->meta.channels = h.channels;
    h.names = NULL;
    h.rot = NULL;
    if (h.channels == 0) {
        bvh_say(b->msg, "%s: the hierarchy has no channels: nothing moves", name);
        goto fail;
    }
    if (read_motion_header(b, &b->rate) < 0)
        goto fail;
    b->meta.style = calloc((size_t)h.channels, 1);
    b->meta.digits = calloc((size_t)h.channels, sizeof(int));
    b->meta.keep = calloc((size_t)h.channels, sizeof(int));
    b->meta.neg_zero = calloc((size_t)h.channels, 1);
    b->lo = calloc((size_t)h.channels, sizeof *b->lo);
    b->hi = calloc((size_t)h.channels, sizeof *b->hi);
    b->varies = calloc((size_t)h.channels, 1);
    l = calloc((size_t)h.channels, sizeof *l);
    b->first = calloc((size_t)h.channels, sizeof *b->first);
    if (!b->meta.style || !b->meta.digits || !b->meta.keep || !b->meta.neg_zero || !b->lo ||
        !b->hi || !b->varies || !l || !b->first)
        goto nomem;
    b->data_pos = b->s.pos;
    b->data_line = b->s.line;
    b->data_prev = b->s.prev;
    b->one_line = 1;
    if (scan_frames(b, b->lo, b->hi, l) < 0)
        goto fail;
    for (c = 0; c < h.channels; c++) {
        b->meta.style[c] = trimmed(&l[c], &b->meta.keep[c]) ? 't' : l[c].style;
        b->meta.neg_zero[c] = (char)l[c].neg_zero;
        b->meta.digits[c] = l[c].style == 'g' || l[c].style == 'G' ? l[c].sig : l[c].decimals;
        b->varies[c] = (unsigned char)l[c].varies;
    }
    if (!b->meta.sep && !(b->meta.sep = strdup(" ")))
        goto nomem;
    if (!b->meta.row_end) {
        /* one frame: the rows end as the file's lines do */
        const char *eol = memchr(b->meta.head, '\r', b->meta.head_len) ? "\r\n" : "\n";
        if (!(b->meta.row_end = strdup(eol)))
            goto nomem;
    }
    if (bvh_triples_of(&b->meta, &h) < 0)
        goto nomem;
    free(l);
    free(h.joint_of);
    bvh_hier_free(&h);
    /* pass 2 starts at the first value */
    if (fseek(b->s.f, (long)b->data_pos, SEEK_SET) != 0) {
        bvh_say(b->msg, "%s: %s", name, strerror(errno));
        bvh_clip_keep_message(b);
        return RP_ERR_IO;
    }
    b->s.pos = b->data_pos;
    b->s.line = b->data_line;
    b->s.prev = b->data_prev;
    b->opened = 1;
    return RP_OK;
nomem:
    bvh_say(b->msg, "out of memory");
    rc = RP_ERR_NOMEM;
fail:
    free(l);
    free(h.rot);
    free(h.joint_of);
    if (h.names) {
        for (c = 0; c < h.channels; c++)
            free(h.names[c]);
        free(h.names);
    }
    bvh_hier_free(&h);
    if (rc == RP_ERR_VALUE && b->s.f && ferror(b->s.f))
        rc = RP_ERR_IO;
    bvh_clip_keep_message(b);
    return rc;
}
