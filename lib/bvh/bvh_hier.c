/*
 * bvh_hier.c - the HIERARCHY of a BVH file (doc/DESIGN.md, "BVH"): joints,
 * their OFFSETs and CHANNELS, read line by line with the bytes kept
 * verbatim for the writer; and what the reader's two files share: bytes
 * with line numbers, a growing buffer, numbers as BVH writes them.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bvh.h"

#define MAX_HEAD (64L << 20)       /* bytes of hierarchy: far past any rig  */

void bvh_say(char *msg, const char *fmt, ...)
{
    va_list ap;
    if (!msg || msg[0])
        return;
    va_start(ap, fmt);
    vsnprintf(msg, BVH_MSG, fmt, ap);
    va_end(ap);
}

/* ---- bytes with line numbers ------------------------------------------ */

int bvh_next(bvh_src *s)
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

int bvh_peek(bvh_src *s)
{
    int c = getc(s->f);
    if (c != EOF)
        ungetc(c, s->f);
    return c;
}

int bvh_is_blank(int c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

int bvh_put(bvh_buf *b, int c)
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

int bvh_puts(bvh_buf *b, const char *s)
{
    for (; *s; s++)
        if (bvh_put(b, *s) < 0)
            return -1;
    return 0;
}

/* ---- numbers as BVH writes them ---------------------------------------- */

/* A decimal number filling the whole token (no hex, no inf or nan). */
int bvh_parse_number(const char *t, double *v, bvh_numfmt *nf)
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

/* ---- the hierarchy ----------------------------------------------------- */

void bvh_hier_free(bvh_hier *h)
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
        while (*p && bvh_is_blank((unsigned char)*p))
            p++;
        if (!*p || n == max)
            return n;
        w[n++] = p;
        while (*p && !bvh_is_blank((unsigned char)*p))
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

static int open_brace(bvh_hier *h, const char *file, long line)
{
    if (!h->pending) {
        bvh_say(h->msg, "%s:%ld: '{' without a ROOT, JOINT or End Site before it", file, line);
        return -1;
    }
    if (h->depth == BVH_MAX_DEPTH) {
        bvh_say(h->msg, "%s:%ld: joints nested more than %d deep", file, line, BVH_MAX_DEPTH);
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

static int add_channels(bvh_hier *h, char **w, int n, const char *file, long line)
{
    char *end;
    long count;
    int i, k, seen = 0;
    bvh_joint *j = &h->stack[h->depth - 1];
    if (n < 2) {
        bvh_say(h->msg, "%s:%ld: CHANNELS needs a count", file, line);
        return -1;
    }
    count = strtol(w[1], &end, 10);
    if (*end || end == w[1] || count < 0 || count > 6) {
        bvh_say(h->msg, "%s:%ld: CHANNELS '%s': give a count from 0 to 6", file, line, w[1]);
        return -1;
    }
    if (count != n - 2) {
        bvh_say(h->msg, "%s:%ld: CHANNELS %ld, but %d channel names follow", file, line, count, n - 2);
        return -1;
    }
    if (j->end_site) {
        bvh_say(h->msg, "%s:%ld: an End Site has no channels", file, line);
        return -1;
    }
    if (h->has_channels[h->depth - 1]++) {
        bvh_say(h->msg, "%s:%ld: a second CHANNELS line for joint %s", file, line, j->name);
        return -1;
    }
    if (h->channels + count > BVH_MAX_CHANNELS) {
        bvh_say(h->msg, "%s:%ld: more than %d channels in all", file, line, BVH_MAX_CHANNELS);
        return -1;
    }
    for (i = 2; i < n; i++) {
        for (k = 0; k < 6; k++)
            if (!strcasecmp(w[i], channel_names[k]))
                break;
        if (k == 6) {
            bvh_say(h->msg, "%s:%ld: channel '%.40s': use Xposition .. Zposition, Xrotation .. "
                      "Zrotation", file, line, w[i]);
            return -1;
        }
        if (seen & (1 << k)) {
            bvh_say(h->msg, "%s:%ld: channel %s twice for joint %s", file, line, w[i], j->name);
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
            h->rot[h->channels] = k >= 3 ? "XYZ"[k - 3] : 0;
            h->joint_of[h->channels] = h->joints;
            h->channels++;
        }
    }
    h->joints++;
    return 0;
}

/* One line of the hierarchy. 1 at MOTION, 0 to go on, -1 after a message. */
static int hier_line(bvh_hier *h, char *line, const char *file, long lineno)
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
            bvh_say(h->msg, "%s:%ld: not a BVH file: it does not start with HIERARCHY", file, lineno);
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
            bvh_say(h->msg, "%s:%ld: '%s' before the '{' of %s", file, lineno, w[0], h->pending);
            rc = -1;
            goto done;
        }
        if (is_root && h->depth > 0) {
            bvh_say(h->msg, "%s:%ld: ROOT inside joint %s (a '}' is missing)", file, lineno,
                      h->stack[h->depth - 1].name);
            rc = -1;
            goto done;
        }
        if (!is_root && h->depth == 0) {
            bvh_say(h->msg, "%s:%ld: %s outside any ROOT", file, lineno, is_end ? "End Site" : "JOINT");
            rc = -1;
            goto done;
        }
        if (!is_root && h->stack[h->depth - 1].end_site) {
            bvh_say(h->msg, "%s:%ld: an End Site has no joints inside", file, lineno);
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
            bvh_say(h->msg, "%s:%ld: %s without a name", file, lineno, w[0]);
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
                        bvh_say(h->msg, "%s:%ld: '}' before the '{' of %s", file, lineno, h->pending);
                        rc = -1;
                    } else if (h->depth == 0) {
                        bvh_say(h->msg, "%s:%ld: '}' without a '{' (unbalanced braces)", file, lineno);
                        rc = -1;
                    } else {
                        h->depth--;
                        free(h->stack[h->depth].name);
                        h->stack[h->depth].name = NULL;
                    }
                } else {
                    bvh_say(h->msg, "%s:%ld: '%.40s' after a brace", file, lineno, w[i]);
                    rc = -1;
                }
            }
        }
        goto done;
    }
    if (!strcasecmp(w[0], "MOTION")) {
        if (h->pending || h->depth > 0) {
            bvh_say(h->msg, "%s:%ld: MOTION with %d '{' not closed (unbalanced braces)", file, lineno,
                      h->depth + (h->pending != NULL));
            rc = -1;
        } else if (h->roots == 0) {
            bvh_say(h->msg, "%s:%ld: MOTION before any ROOT", file, lineno);
            rc = -1;
        } else if (n > 1) {
            bvh_say(h->msg, "%s:%ld: '%.40s' after MOTION", file, lineno, w[1]);
            rc = -1;
        } else {
            rc = 1;
        }
        goto done;
    }
    if (h->pending || h->depth == 0) {
        bvh_say(h->msg, "%s:%ld: %s outside a joint's braces", file, lineno, w[0]);
        rc = -1;
        goto done;
    }
    if (!strcasecmp(w[0], "OFFSET")) {
        double v;
        bvh_numfmt nf;
        if (n != 4) {
            bvh_say(h->msg, "%s:%ld: OFFSET needs 3 numbers, not %d", file, lineno, n - 1);
            rc = -1;
            goto done;
        }
        for (i = 1; i < 4; i++)
            if (!bvh_parse_number(w[i], &v, &nf)) {
                bvh_say(h->msg, "%s:%ld: OFFSET: '%.40s' is not a number", file, lineno, w[i]);
                rc = -1;
                goto done;
            }
        if (h->has_offset[h->depth - 1]++) {
            bvh_say(h->msg, "%s:%ld: a second OFFSET for %s", file, lineno,
                      h->stack[h->depth - 1].name);
            rc = -1;
        }
        goto done;
    }
    if (!strcasecmp(w[0], "CHANNELS")) {
        rc = add_channels(h, w, n, file, lineno);
        goto done;
    }
    bvh_say(h->msg, "%s:%ld: '%.40s' is not a BVH keyword (ROOT, JOINT, End Site, OFFSET, "
              "CHANNELS, braces, MOTION)", file, lineno, w[0]);
    rc = -1;
done:
    free(copy);
    return rc;
}

int bvh_read_hierarchy(bvh_src *s, bvh_hier *h, char **head_out, size_t *head_len)
{
    bvh_buf head = { NULL, 0, 0 }, line = { NULL, 0, 0 };
    long lineno = 1, last = 1;
    int c, rc = 0;
    for (;;) {
        line.n = 0;
        if (line.p)
            line.p[0] = '\0';
        lineno = s->line;
        while ((c = bvh_next(s)) != EOF) {
            if (bvh_put(&head, c) < 0) {
                rc = -2;
                break;
            }
            if (c == '\0') {
                bvh_say(h->msg, "%s:%ld: a NUL byte: this is not a BVH file", s->name, lineno);
                rc = -1;
                break;
            }
            if (c == '\n')
                break;
            if (c == '\r') {
                if (bvh_peek(s) == '\n' && bvh_put(&head, bvh_next(s)) < 0)
                    rc = -2;
                break;
            }
            if (bvh_put(&line, c) < 0) {
                rc = -2;
                break;
            }
        }
        if (rc)
            break;
        if ((long)head.n > MAX_HEAD) {
            bvh_say(h->msg, "%s: no MOTION in the first %ld MiB: not a BVH file", s->name,
                      MAX_HEAD >> 20);
            rc = -1;
            break;
        }
        /* a UTF-8 byte order mark is not part of the first keyword */
        if (lineno == 1 && line.n >= 3 && memcmp(line.p, "\xEF\xBB\xBF", 3) == 0)
            memmove(line.p, line.p + 3, line.n - 2);
        if (line.n > 0) {
            last = lineno;
            rc = hier_line(h, line.p, s->name, lineno);
            if (rc != 0)
                break;
        }
        if (c == EOF) {
            if (ferror(s->f))
                bvh_say(h->msg, "%s: %s", s->name, strerror(errno));
            else if (!h->seen_hierarchy)
                bvh_say(h->msg, "%s: an empty file", s->name);
            else
                bvh_say(h->msg, "%s:%ld: the file ends before MOTION", s->name, last);
            rc = -1;
            break;
        }
    }
    free(line.p);
    if (rc == -2)
        bvh_say(h->msg, "out of memory");
    if (rc < 0) {
        free(head.p);
        return -1;
    }
    *head_out = head.p;
    *head_len = head.n;
    return 0;
}

