/*
 * bvh_write.c - a BVH file from what the BVH reader kept (doc/DESIGN.md,
 * "BVH"): the input's hierarchy byte for byte, the Frames: count of the
 * output, the Frame Time line as written (or, with --out-rate, its time
 * one over the new rate), and
 * each value in its channel's own format, rows laid out as the input's
 * were. At v = 1 the output is the input, byte for byte.
 *
 * The count comes before the frames: when the output length is not known
 * in advance (a plugin that does not say), the rows are spooled to an
 * unnamed temporary file and copied after the header at the end.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

typedef struct bvh_writer {
    FILE *f;               /* the output                                  */
    FILE *rows;            /* the spool when the count is not known, or f */
    const bvh_meta *m;
    int is_double;
    long long announced;   /* the count written, -1 until the end        */
    long long k;           /* frames written                             */
    double out_rate;       /* --out-rate: the Frame Time is 1 / this     */
} bvh_writer;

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
        text_number_fits(s, sizeof s, v);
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

static int bvh_write(writer *w, const void *buf, long n)
{
    bvh_writer *b = w->impl;
    const bvh_meta *m = b->m;
    long i;
    int c;
    for (i = 0; i < n; i++) {
        /* rows are separated by what came between the input's first two */
        if (b->k > 0)
            fputs(m->row_end, b->rows);
        for (c = 0; c < m->channels; c++) {
            size_t at = (size_t)i * (size_t)m->channels + (size_t)c;
            double v = b->is_double ? ((const double *)buf)[at] : ((const float *)buf)[at];
            if (c)
                fputs(m->sep, b->rows);
            put_value(b->rows, m, c, v);
        }
        b->k++;
    }
    if (ferror(b->rows)) {
        cli_error("%s: %s", w->name, cli_strerror(errno));
        return -1;
    }
    return 0;
}

static void bvh_wfree(writer *w)
{
    bvh_writer *b = w->impl;
    if (b) {
        if (b->rows && b->rows != b->f)
            fclose(b->rows);
        free(b);
    }
    w->impl = NULL;
}

/* The part after the count as written, or with --out-rate its Frame
 * Time's number replaced by one over the new rate (7 decimals, as
 * exporters write 0.0333333). */
static void put_mid(bvh_writer *b)
{
    const bvh_meta *m = b->m;
    size_t i, j;
    for (i = 0; b->out_rate > 0 && i + 5 <= m->mid_len; i++)
        if (!memcmp(m->mid + i, "Time:", 5)) {
            for (i += 5; i < m->mid_len && (m->mid[i] == ' ' || m->mid[i] == '\t'); i++)
                ;
            for (j = i; j < m->mid_len && strchr("0123456789.eE+-", m->mid[j]); j++)
                ;
            fwrite(m->mid, 1, i, b->f);
            fprintf(b->f, "%.7f", 1.0 / b->out_rate);
            fwrite(m->mid + j, 1, m->mid_len - j, b->f);
            return;
        }
    fwrite(m->mid, 1, m->mid_len, b->f);
}

static int put_header(bvh_writer *b, long long frames)
{
    const bvh_meta *m = b->m;
    fwrite(m->head, 1, m->head_len, b->f);
    fprintf(b->f, "%lld", frames);
    put_mid(b);
    b->announced = frames;
    return ferror(b->f) ? -1 : 0;
}

static int bvh_finish(writer *w)
{
    bvh_writer *b = w->impl;
    int rc = 0;
    if (b->announced < 0) {
        char chunk[65536];
        size_t k;
        if (put_header(b, b->k) < 0 || fflush(b->rows) != 0 || fseek(b->rows, 0, SEEK_SET) != 0)
            rc = -1;
        while (rc == 0 && (k = fread(chunk, 1, sizeof chunk, b->rows)) > 0)
            if (fwrite(chunk, 1, k, b->f) != k)
                rc = -1;
        if (rc == 0 && ferror(b->rows))
            rc = -1;
        if (rc < 0)
            cli_error("%s: %s", w->name, cli_strerror(errno));
    } else if (b->k != b->announced) {
        cli_error("%s: %lld frames written, but its Frames: line says %lld", w->name, b->k,
                  b->announced);
        rc = -1;
    }
    /* an input without a line end after its last value gets none */
    if (rc == 0 && b->k > 0)
        fputs(b->m->tail, b->f);
    if (b->rows != b->f)
        fclose(b->rows);
    b->rows = NULL;
    return rc;
}

int bvh_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                    const reader *in, long long frames)
{
    bvh_writer *b;
    if (!in->bvh) {
        cli_error("%s: BVH output needs a BVH input: the hierarchy comes from it", name);
        return -1;
    }
    b = calloc(1, sizeof *b);
    if (!b) {
        cli_error("out of memory");
        return -1;
    }
    b->m = in->bvh;
    b->out_rate = spec->rate;
    b->is_double = in->use_double;
    b->announced = -1;
    b->f = fdopen(dup(fd), "w");
    if (!b->f) {
        cli_error("%s: %s", name, cli_strerror(errno));
        free(b);
        return -1;
    }
    w->impl = b;
    w->out = b->f;   /* closed by writer_finish, b->f a name for it */
    w->name = name;
    w->write = bvh_write;
    w->finish = bvh_finish;
    w->discard = bvh_wfree;
    if (frames >= 0) {
        b->rows = b->f;
        if (put_header(b, frames) < 0) {
            cli_error("%s: %s", name, cli_strerror(errno));
            bvh_wfree(w);
            return -1;
        }
    } else {
        b->rows = tmpfile();
        if (!b->rows) {
            cli_error("%s: cannot make a temporary file for the frames: %s", name,
                      cli_strerror(errno));
            bvh_wfree(w);
            return -1;
        }
    }
    return 0;
}
