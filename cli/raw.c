/*
 * raw.c - headerless samples: f32, f64 or s16, interleaved, in the
 * machine's byte order (as sox's -t f32 / -t s16). The rate and channel
 * count come from --rate and --channels.
 */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "sample.h"

static size_t raw_size(raw_type t)
{
    return t == RAW_F64 ? 8 : t == RAW_F32 ? 4 : 2;
}

typedef struct raw_reader {
    FILE *f;
    int own;
    raw_type type;
    size_t frame_bytes;
    int16_t *s16;        /* a block of s16 before conversion */
    long s16_frames;
    long long pos;       /* frames read so far, for messages  */
} raw_reader;

/* Whole frames of bytes into dst; a stream that ends inside a frame is
 * bad data, not silence. */
static long read_frames(reader *r, raw_reader *s, void *dst, long n)
{
    size_t want = (size_t)n * s->frame_bytes;
    size_t got = fread(dst, 1, want, s->f);
    if (ferror(s->f)) {
        cli_error("%s: %s", r->name, cli_strerror(errno));
        return -1;
    }
    if (got % s->frame_bytes != 0) {
        cli_error("%s: the input ends inside a frame (%zu bytes left over)", r->name,
                  got % s->frame_bytes);
        return -1;
    }
    return (long)(got / s->frame_bytes);
}

static long raw_read(reader *r, void *buf, long n)
{
    raw_reader *s = r->impl;
    long done = 0;
    if (s->type != RAW_S16) {
        long got = read_frames(r, s, buf, n);
        if (got > 0 && sample_check_finite(r, buf, got, s->pos) < 0)
            return -1;
        if (got > 0)
            s->pos += got;
        return got;
    }
    while (done < n) {
        long m = n - done < s->s16_frames ? n - done : s->s16_frames;
        long got = read_frames(r, s, s->s16, m);
        size_t i, k;
        if (got < 0)
            return -1;
        for (i = 0, k = (size_t)done * (size_t)r->channels;
             i < (size_t)got * (size_t)r->channels; i++, k++)
            ((float *)buf)[k] = (float)s->s16[i];
        done += got;
        if (got < m)
            break;
    }
    return done;
}

static void raw_rclose(reader *r)
{
    raw_reader *s = r->impl;
    if (s) {
        if (s->own)
            fclose(s->f);
        free(s->s16);
        free(s);
    }
    r->impl = NULL;
}

int raw_reader_open(reader *r, const char *path, int fd, const read_opts *o)
{
    raw_reader *s;
    struct stat sb;
    if (!o->raw) {
        cli_error("%s: raw input needs --raw f32|f64|s16", r->name);
        return -1;
    }
    if (o->rate <= 0) {
        cli_error("%s: raw input needs --rate", r->name);
        return -1;
    }
    if (o->channels <= 0) {
        cli_error("%s: raw input needs --channels", r->name);
        return -1;
    }
    s = calloc(1, sizeof *s);
    if (!s) {
        cli_error("out of memory");
        return -1;
    }
    s->type = o->raw;
    s->frame_bytes = raw_size(o->raw) * (size_t)o->channels;
    if (fd >= 0) {
        s->f = stdin;
    } else {
        s->f = fopen(path, "rb");
        s->own = 1;
        if (!s->f) {
            cli_error("%s: %s", r->name, cli_strerror(errno));
            free(s);
            return -1;
        }
    }
    r->frames = -1;
    if (s->own && fstat(fileno(s->f), &sb) == 0 && S_ISREG(sb.st_mode)) {
        if ((size_t)sb.st_size % s->frame_bytes != 0) {
            cli_error("%s: %lld bytes is not a whole number of %d-channel %s frames",
                      r->name, (long long)sb.st_size, o->channels,
                      o->raw == RAW_F64 ? "f64" : o->raw == RAW_F32 ? "f32" : "s16");
            fclose(s->f);
            free(s);
            return -1;
        }
        r->frames = (long long)((size_t)sb.st_size / s->frame_bytes);
    }
    if (s->type == RAW_S16) {
        s->s16_frames = 4096;
        s->s16 = malloc((size_t)s->s16_frames * s->frame_bytes);
        if (!s->s16) {
            raw_rclose(r);
            cli_error("out of memory");
            return -1;
        }
    }
    r->channels = o->channels;
    r->rate = o->rate;
    r->use_double = o->raw == RAW_F64;
    r->int_bits = o->raw == RAW_S16 ? 16 : 0;
    r->fmt.kind = FMT_RAW;
    r->fmt.raw = o->raw;
    r->read = raw_read;
    r->close = raw_rclose;
    r->impl = s;
    return 0;
}

/* ---- writer --------------------------------------------------------- */

typedef struct raw_writer {
    FILE *f;
    raw_type type;
    sample_conv conv;
    void *tmp;
    int16_t *s16;
} raw_writer;

#define RAW_BLOCK 4096

static int raw_write(writer *w, const void *buf, long n)
{
    raw_writer *s = w->impl;
    while (n > 0) {
        long m = n < RAW_BLOCK ? n : RAW_BLOCK;
        size_t count = (size_t)m * (size_t)s->conv.channels, i;
        const void *src = sample_convert(&s->conv, buf, m, s->tmp, &w->clipped, w->frame);
        size_t put;
        if (s->type == RAW_S16) {
            for (i = 0; i < count; i++)
                s->s16[i] = (int16_t)((const double *)src)[i];
            put = fwrite(s->s16, 2, count, s->f);
        } else {
            put = fwrite(src, s->type == RAW_F64 ? 8 : 4, count, s->f);
        }
        if (put != count) {
            cli_error("%s: %s", w->name, cli_strerror(errno));
            return -1;
        }
        buf = (const char *)buf + count * s->conv.in_size;
        w->frame += m;
        n -= m;
    }
    return 0;
}

static void raw_wfree(writer *w)
{
    raw_writer *s = w->impl;
    if (s) {
        free(s->tmp);
        free(s->s16);
        free(s);
    }
    w->impl = NULL;
}


int raw_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                    const reader *in)
{
    raw_type t = spec->raw;
    const sample_choice *want = &spec->want;
    raw_writer *s = calloc(1, sizeof *s);
    /* the conversion's target: s16 values, or plain floats of the type */
    int out_bits = t == RAW_S16 ? 16 : 0;
    if (!s) {
        cli_error("out of memory");
        return -1;
    }
    s->type = t;
    sample_conv_init(&s->conv, in, 0);
    s->conv.out_double = t != RAW_F32;
    s->conv.out_int_bits = out_bits;
    s->conv.factor = (out_bits ? 32768.0 : 1.0) /
                     (in->int_bits ? (double)(1LL << (in->int_bits - 1)) : 1.0);
    sample_conv_dither(&s->conv, want);
    s->tmp = malloc((size_t)RAW_BLOCK * (size_t)in->channels * sizeof(double));
    s->s16 = t == RAW_S16 ? malloc((size_t)RAW_BLOCK * (size_t)in->channels * 2) : NULL;
    s->f = fdopen(dup(fd), "wb");   /* the outfile keeps fd itself */
    if (!s->tmp || (t == RAW_S16 && !s->s16) || !s->f) {
        cli_error("%s: %s", name, !s->f ? cli_strerror(errno) : "out of memory");
        if (s->f)
            fclose(s->f);
        free(s->tmp);
        free(s->s16);
        free(s);
        return -1;
    }
    w->name = name;
    if (t != RAW_F64)
        w->finite_max = FLT_MAX;
    w->write = raw_write;
    w->discard = raw_wfree;
    w->impl = s;
    w->out = s->f;   /* closed by writer_finish, s->f a name for it */
    return 0;
}
