/*
 * format_table.c - the table of formats: for each kind, how a named input
 * of it is opened and how an output of it is written, and what a stream's
 * first bytes say it is. io.c (files) and stdin_sniff.c (stdin, FIFOs)
 * both open readers through it, and it knows neither.
 */
#define _POSIX_C_SOURCE 200809L
#include <string.h>
#include <strings.h>

#include <sndfile.h>

#include "cli.h"

/* One row per format: how a named input of it is opened and how an output
 * of it is written. A new format is one row here, its reader and writer in
 * a file of their own, and its names in format.c. */

static int raw_by_name(reader *r, const char *path, const read_opts *o)
{
    fmt_spec spec;
    (void)o;
    fmt_from_name(path, &spec);
    cli_error("%s: raw input needs --raw %s with --rate and --channels", r->name,
              spec.raw == RAW_F32 ? "f32" : spec.raw == RAW_F64 ? "f64" : "s16");
    return -1;
}

static int sndfile_by_name(reader *r, const char *path, const read_opts *o)
{
    (void)o;
    return sndfile_reader_open(r, path, -1);
}

static int text_out(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                    const reader *in, long long frames)
{
    (void)seekable, (void)frames;
    return text_writer_open(w, name, fd, spec, in);
}

static int raw_out(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                   const reader *in, long long frames)
{
    (void)seekable, (void)frames;
    return raw_writer_open(w, name, fd, spec, in);
}

static int sndfile_out(writer *w, const char *name, int fd, int seekable,
                       const fmt_spec *spec, const reader *in, long long frames)
{
    /* WAVEX (what sox writes for 24-bit or many channels) streams as plain
     * WAV, which every reader takes */
    if (!seekable && (spec->sf_major == SF_FORMAT_WAV || spec->sf_major == SF_FORMAT_WAVEX))
        return wavpipe_writer_open(w, name, fd, spec, in, frames);
    return sndfile_writer_open(w, name, fd, spec, in, frames);
}

static int bvh_out(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                   const reader *in, long long frames)
{
    (void)seekable;
    return bvh_writer_open(w, name, fd, spec, in, frames);
}

static const struct fmt_ops {
    fmt_kind kind;
    int (*open_reader)(reader *r, const char *path, const read_opts *o);
    int (*open_writer)(writer *w, const char *name, int fd, int seekable,
                       const fmt_spec *spec, const reader *in, long long frames);
} formats[] = {
    { FMT_SNDFILE, sndfile_by_name, sndfile_out },
    { FMT_TEXT, text_reader_open, text_out },
    { FMT_RAW, raw_by_name, raw_out },
    { FMT_BVH, bvh_reader_open, bvh_out },
};

static const struct fmt_ops *ops_of(fmt_kind kind)
{
    size_t i;
    for (i = 0; i < sizeof formats / sizeof formats[0]; i++)
        if (formats[i].kind == kind)
            return &formats[i];
    return NULL;
}

fmt_kind fmt_probe(const unsigned char *head, size_t n)
{
    size_t i = 0;
    if (n >= 3 && memcmp(head, "\xEF\xBB\xBF", 3) == 0)
        i = 3;
    while (i < n && (head[i] == ' ' || head[i] == '\t' || head[i] == '\r' || head[i] == '\n'))
        i++;
    if (n - i >= 9 && strncasecmp((const char *)head + i, "HIERARCHY", 9) == 0)
        return FMT_BVH;
    for (i = 0; i < n; i++)
        if (head[i] < 0x20 && head[i] != '\t' && head[i] != '\n' && head[i] != '\r')
            return FMT_SNDFILE;
    return n > 0 ? FMT_TEXT : FMT_SNDFILE;
}

int fmt_open_reader(fmt_kind kind, reader *r, const char *path, const read_opts *o)
{
    const struct fmt_ops *f = ops_of(kind);
    return f ? f->open_reader(r, path, o) : sndfile_by_name(r, path, o);
}

int fmt_open_writer(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                    const reader *in, long long frames)
{
    const struct fmt_ops *f = ops_of(spec->kind);
    if (!f) {
        cli_error("%s: unknown output format", name);
        return -1;
    }
    return f->open_writer(w, name, fd, seekable, spec, in, frames);
}
