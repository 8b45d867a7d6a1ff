/*
 * bvh_write.c - a BVH file from what a clip kept of its own (doc/DESIGN.md,
 * "BVH"): the input's hierarchy byte for byte, the Frames: count of the
 * output, the Frame Time line as written (or, for another rate, its time
 * one over the new rate), and each value in its channel's own format,
 * rows laid out as the input's were. At v = 1 the output is the input,
 * byte for byte.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bvh.h"

/* A number printed with too few digits to read back finite (a value near
 * DBL_MAX rounded up past it) is printed with all of them. */
static void number_fits(char *s, size_t size, double v)
{
    if (fabs(v) > 1e308 && !isfinite(strtod(s, NULL)))
        snprintf(s, size, "%.17g", v);
}

/* One value as its channel was written; a tiny negative that rounds to
 * zero is written as 0, unless the column has "-0.0000" of its own (its
 * writer printed the sign: the CMU clip's does). */
static void put_value(FILE *f, const bvh_meta *m, int c, double v)
{
    char s[512];
    char st = m->style[c];
    int n = snprintf(s, sizeof s, st == 'e'   ? "%.*e"
                                  : st == 'E' ? "%.*E"
                                  : st == 'g' ? "%.*g"
                                  : st == 'G' ? "%.*G"
                                              : "%.*f",
                     m->digits[c], v);
    if (n > 0 && n < (int)sizeof s) {
        number_fits(s, sizeof s, v);
        n = (int)strlen(s);
    }
    if (st == 't' && n > 0 && n < (int)sizeof s) {
        /* as the input's writer did: trailing zeros off, down to `keep` */
        char *dot = strchr(s, '.');
        if (dot) {
            int dec = (int)strlen(dot + 1);
            while (dec > m->keep[c] && s[n - 1] == '0')
                s[--n] = '\0', dec--;
            if (dec == 0)
                s[--n] = '\0';
        }
    }
    if (n > 0 && s[0] == '-' && v != 0 && !m->neg_zero[c] &&
        strspn(s + 1, "0.") == strlen(s + 1))
        fputs(s + 1, f);
    else
        fputs(s, f);
}

/* The part after the count as written, or for another rate its Frame
 * Time's number replaced by one over that rate (7 decimals, as exporters
 * write 0.0333333). */
static void put_mid(const bvh_meta *m, FILE *f, double out_rate)
{
    size_t i, j;
    for (i = 0; out_rate > 0 && i + 5 <= m->mid_len; i++)
        if (!memcmp(m->mid + i, "Time:", 5)) {
            for (i += 5; i < m->mid_len && (m->mid[i] == ' ' || m->mid[i] == '\t'); i++)
                ;
            for (j = i; j < m->mid_len && strchr("0123456789.eE+-", m->mid[j]); j++)
                ;
            fwrite(m->mid, 1, i, f);
            fprintf(f, "%.7f", 1.0 / out_rate);
            fwrite(m->mid + j, 1, m->mid_len - j, f);
            return;
        }
    fwrite(m->mid, 1, m->mid_len, f);
}

int rp_bvh_write_head(const rp_bvh *b, FILE *f, long long frames, double out_rate)
{
    if (!b || !b->opened || !f || frames < 0 || !(out_rate >= 0))
        return RP_ERR_ARG;
    fwrite(b->meta.head, 1, b->meta.head_len, f);
    fprintf(f, "%lld", frames);
    put_mid(&b->meta, f, out_rate);
    return ferror(f) ? RP_ERR_IO : RP_OK;
}

int rp_bvh_write_frames(const rp_bvh *b, FILE *f, const double *frames, long n, long long first)
{
    const bvh_meta *m;
    long i;
    int c;
    if (!b || !b->opened || !f || n < 0 || (n > 0 && !frames) || first < 0)
        return RP_ERR_ARG;
    m = &b->meta;
    for (i = 0; i < n; i++) {
        /* rows are separated by what came between the input's first two */
        if (first + i > 0)
            fputs(m->row_end, f);
        for (c = 0; c < m->channels; c++) {
            if (c)
                fputs(m->sep, f);
            put_value(f, m, c, frames[(size_t)i * (size_t)m->channels + (size_t)c]);
        }
    }
    return ferror(f) ? RP_ERR_IO : RP_OK;
}

int rp_bvh_write_tail(const rp_bvh *b, FILE *f, long long written)
{
    if (!b || !b->opened || !f || written < 0)
        return RP_ERR_ARG;
    /* an input without a line end after its last value gets none */
    if (written > 0)
        fputs(b->meta.tail, f);
    return ferror(f) ? RP_ERR_IO : RP_OK;
}

int rp_bvh_save(rp_bvh *b, const char *path, const double *frames, long long n,
                double out_rate)
{
    char *tmp;
    FILE *f;
    int fd, rc, e;
    if (!b || !b->opened || !path || n < 0 || (n > 0 && !frames) || !(out_rate >= 0) ||
        n > LONG_MAX / b->meta.channels)
        return RP_ERR_ARG;
    b->msg[0] = '\0';
    /* beside the target, renamed onto it only when whole */
    tmp = malloc(strlen(path) + 16);
    if (!tmp) {
        bvh_say(b->msg, "out of memory");
        return RP_ERR_NOMEM;
    }
    sprintf(tmp, "%s.tmp-XXXXXX", path);
    fd = mkstemp(tmp);
    /* mkstemp makes it 0600: a clip is a document like any other */
    if (fd < 0 || fchmod(fd, 0644) != 0 || !(f = fdopen(fd, "w"))) {
        e = errno;
        if (fd >= 0)
            close(fd);
        bvh_say(b->msg, "%s: %s", path, strerror(e));
        if (fd >= 0)
            unlink(tmp);
        free(tmp);
        return RP_ERR_IO;
    }
    rc = rp_bvh_write_head(b, f, n, out_rate);
    if (rc == RP_OK)
        rc = rp_bvh_write_frames(b, f, frames, (long)n, 0);
    if (rc == RP_OK)
        rc = rp_bvh_write_tail(b, f, n);
    e = errno;
    if (fclose(f) != 0 && rc == RP_OK) {
        rc = RP_ERR_IO;
        e = errno;
    }
    if (rc == RP_OK && rename(tmp, path) != 0) {
        rc = RP_ERR_IO;
        e = errno;
    }
    if (rc != RP_OK) {
        bvh_say(b->msg, "%s: %s", path, strerror(e));
        unlink(tmp);
    }
    free(tmp);
    return rc;
}
