/*
 * text_write.c - delimited columns out (the reader is text.c): the input's
 * header and each column's decimals from its text_meta, a time column
 * regenerated at the input's rate, a BVH clip's channels named in the
 * header. Fields are joined by the output's delimiter.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#define MAX_COLS TEXT_MAX_COLS

typedef struct text_writer {
    FILE *f;
    text_meta meta;        /* header and decimals from a text input     */
    int from_text;
    int channels;
    int is_double;
    double out_dt;
    long long k;           /* output frames written                     */
} text_writer;

static int text_write(writer *w, const void *buf, long n)
{
    text_writer *t = w->impl;
    long i;
    char sep = t->meta.delim;
    for (i = 0; i < n; i++) {
        int c, k = 0;
        for (c = 0; c < t->meta.cols; c++) {
            double v;
            int dec;
            char num[400];   /* %.*f of the largest double: 309 digits */
            if (c)
                fputc(sep, t->f);
            if (c == t->meta.time_col) {
                v = t->meta.t0 + (double)t->k * t->out_dt;
            } else {
                size_t at = (size_t)i * (size_t)t->channels + (size_t)k++;
                v = t->is_double ? ((const double *)buf)[at] : ((const float *)buf)[at];
            }
            dec = t->meta.decimals[c];
            if (!t->from_text)
                snprintf(num, sizeof num, t->is_double ? "%.17g" : "%.9g", v);
            else if (t->meta.exponent[c])
                /* the column's significant digits, never fewer than %g's */
                snprintf(num, sizeof num, t->meta.exponent[c] == 2 ? "%.*G" : "%.*g",
                         t->meta.sig[c] > 17 ? 17 : t->meta.sig[c] < 6 ? 6 : t->meta.sig[c], v);
            else if (snprintf(num, sizeof num, "%.*f", dec, v == 0 ? 0.0 : v) >= (int)sizeof num)
                /* no "-0.00"; more decimals than num holds: %f is exact,
                 * so it reads back as it is */
                fprintf(t->f, "%.*f", dec, v == 0 ? 0.0 : v), num[0] = '\0';
            if (num[0]) {
                text_number_fits(num, sizeof num, v);
                fputs(num, t->f);
            }
        }
        fputs(t->meta.eol, t->f);
        t->k++;
    }
    if (ferror(t->f)) {
        cli_error("%s: %s", w->name, cli_strerror(errno));
        return -1;
    }
    return 0;
}

static void text_wfree(writer *w)
{
    free(w->impl);
    w->impl = NULL;
}


/* The input's header, its fields joined by the output's delimiter (a
 * header of a .tsv written as .csv gets commas, as its rows do). */
static int put_header(text_writer *t, const text_meta *in)
{
    char *copy, *field[MAX_COLS + 1];
    int n, i;
    if (t->meta.delim == in->delim) {
        fputs(in->header, t->f);
        fputs(t->meta.eol, t->f);
        return 0;
    }
    copy = strdup(in->header);
    if (!copy)
        return -1;
    n = text_split(copy, in->delim, field);
    for (i = 0; i < n && i < MAX_COLS; i++) {
        if (i)
            fputc(t->meta.delim, t->f);
        fputs(field[i], t->f);
    }
    fputs(t->meta.eol, t->f);
    free(copy);
    return 0;
}

int text_writer_open(writer *w, const char *name, int fd, const fmt_spec *out,
                     const reader *in)
{
    text_writer *t = calloc(1, sizeof *t);
    fmt_spec spec;
    if (!t) {
        cli_error("out of memory");
        return -1;
    }
    t->channels = in->channels;
    t->is_double = in->use_double;
    t->k = out->first;   /* --range: the time column of that frame on */
    fmt_from_name(name, &spec);
    if (in->text) {
        t->meta = *in->text;
        t->meta.header = NULL;
        t->from_text = 1;
        if (spec.kind == FMT_TEXT && spec.delim != in->text->delim)
            t->meta.delim = spec.delim;
        t->out_dt = out->rate > 0 && t->meta.dt > 0 ? 1.0 / out->rate : t->meta.dt;
    } else {
        t->meta.delim = spec.kind == FMT_TEXT ? spec.delim : ',';
        t->meta.cols = in->channels;
        t->meta.time_col = -1;
        t->meta.eol = "\n";
        if (in->style) {
            /* numbers as columns (a BVH clip): each channel as its input
             * wrote it */
            int c;
            t->from_text = 1;
            for (c = 0; c < in->channels && c < MAX_COLS; c++) {
                t->meta.decimals[c] = in->style[c].decimals;
                t->meta.exponent[c] = in->style[c].exponent;
                t->meta.sig[c] = in->style[c].sig;
            }
        }
    }
    t->f = fdopen(dup(fd), "w");
    if (!t->f) {
        cli_error("%s: %s", name, cli_strerror(errno));
        free(t);
        return -1;
    }
    if (in->text && in->text->header && put_header(t, in->text) < 0) {
        cli_error("out of memory");
        fclose(t->f);
        free(t);
        return -1;
    }
    w->impl = t;
    w->discard = text_wfree;
    w->out = t->f;   /* closed by writer_finish, t->f a name for it */
    if (!in->text && in->names) {
        /* the header names each channel as its input does (a BVH joint's:
         * Hips.Xrotation); a name that an earlier channel has (two joints
         * called Hips) gets its count (Hips.Xrotation_2), so that every
         * column can be named (the input has no time column: a text input
         * is its own) */
        int c, k, seen;
        for (c = 0; c < in->channels; c++) {
            const char *name = in->names[c] ? in->names[c] : "";
            if (c)
                fputc(t->meta.delim, t->f);
            fputs(name, t->f);
            for (k = 0, seen = 0; k < c; k++)
                seen += in->names[k] && !strcmp(in->names[k], name);
            if (seen)
                fprintf(t->f, "_%d", seen + 1);
        }
        fputs(t->meta.eol, t->f);
    }
    w->name = name;
    w->write = text_write;
    return 0;
}
