/*
 * io.c - choose the reader for an input and the writer for an output:
 * the format table, the output's format (output_format), and the end of a
 * run (finish, commit). The formats call down into fileio.c, not back
 * here.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <float.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sndfile.h>

#include "cli.h"

/* ---- the format table ------------------------------------------------
 * One row per format: how a named input of it is opened and how an output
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
    (void)seekable, (void)spec, (void)frames;
    return text_writer_open(w, name, fd, in);
}

static int raw_out(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                   const reader *in, long long frames)
{
    (void)seekable, (void)frames;
    return raw_writer_open(w, name, fd, spec->raw, in);
}

static int sndfile_out(writer *w, const char *name, int fd, int seekable,
                       const fmt_spec *spec, const reader *in, long long frames)
{
    /* WAVEX (what sox writes for 24-bit or many channels) streams as plain
     * WAV, which every reader takes */
    if (!seekable && (spec->sf_major == SF_FORMAT_WAV || spec->sf_major == SF_FORMAT_WAVEX))
        return wavpipe_writer_open(w, name, fd, in, frames);
    return sndfile_writer_open(w, name, fd, spec->sf_major, spec->sf_sub, in, frames);
}

static int bvh_out(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                   const reader *in, long long frames)
{
    (void)seekable, (void)spec;
    return bvh_writer_open(w, name, fd, in, frames);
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

static int open_any(reader *r, const char *path, const read_opts *o);

/* Options a format has no use for are refused, not ignored: a WAV has its
 * own rate, and only text has columns. */
int reader_open(reader *r, const char *path, const read_opts *o)
{
    int rc = open_any(r, path, o);
    if (rc < 0)
        return rc;
    if (o->time_column && r->fmt.kind != FMT_TEXT) {
        cli_error("%s: --time-column is for text input (.csv .tsv .txt)", r->name);
        reader_close(r);
        return -1;
    }
    if (o->rate > 0 && (r->fmt.kind == FMT_SNDFILE || r->fmt.kind == FMT_BVH)) {
        if (r->fmt.kind == FMT_BVH)
            cli_error("%s: --rate is for text and raw input: a BVH file's rate is 1 / its "
                      "Frame Time", r->name);
        else
            cli_error("%s: --rate is for raw and text input: this file has its own rate, "
                      "%g Hz", r->name, r->rate);
        reader_close(r);
        return -1;
    }
    return 0;
}

static int open_any(reader *r, const char *path, const read_opts *o)
{
    fmt_spec spec;
    struct stat sb;
    int is_stdin = strcmp(path, "-") == 0;
    memset(r, 0, sizeof *r);
    r->name = is_stdin ? "stdin" : path;
    if (o->raw)
        return raw_reader_open(r, path, is_stdin ? 0 : -1, o);
    if (is_stdin)
        return stdin_reader_open(r, o);
    /* a FIFO, <(cmd) or a device cannot be read twice nor reopened: read
     * it as stdin is read (sniffed, text spooled), whatever its name */
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISDIR(sb.st_mode)) {
        int fd = open(path, O_RDONLY), rc;
        if (fd < 0) {
            cli_error("%s: %s", path, cli_strerror(errno));
            return -1;
        }
        rc = stream_reader_open(r, fd, o);
        if (rc < 0)
            close(fd);
        return rc;
    }
    /* by the extension; libsndfile recognizes the rest by their content */
    fmt_from_name(path, &spec);
    return fmt_open_reader(spec.kind, r, path, o);
}

void reader_close(reader *r)
{
    if (r->close)
        r->close(r);
    r->close = NULL;
    chan_plan_free(r->plan);
    r->plan = NULL;
}

int writer_open(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                const reader *in, long long frames)
{
    const struct fmt_ops *f = ops_of(spec->kind);
    memset(w, 0, sizeof *w);
    w->name = name;
    w->finite_max = DBL_MAX;
    if (!f) {
        cli_error("%s: unknown output format", name);
        return -1;
    }
    return f->open_writer(w, name, fd, seekable, spec, in, frames);
}

/* The output format: -t, else the name's extension, else (stdout) the
 * input's kind. */
int output_format(const char *output, const char *type, const reader *in, fmt_spec *spec)
{
    if (type)
        return fmt_from_type(type, spec);
    if (strcmp(output, "-") != 0)
        return fmt_from_name(output, spec);
    *spec = in->fmt;
    return spec->kind == FMT_NONE ? -1 : 0;
}

int output_finish(writer *w, outfile *o, outfile *const *also, int n_also)
{
    outfile *all[1 + FILE_USES_MAX];
    long long clipped = w->clipped;
    const char *name = w->name;
    int i, n = 0;
    all[n++] = o;
    for (i = 0; i < n_also && n < (int)(sizeof all / sizeof all[0]); i++)
        all[n++] = also[i];
    if (w->finish(w) < 0) {
        for (i = 0; i < n; i++)
            if (all[i])
                outfile_discard(all[i]);
        return -1;
    }
    if (outfile_commit_all(all, n) < 0)
        return -1;
    if (clipped > 0)
        cli_note("%s: %lld samples clipped to the format's range", name, clipped);
    return 0;
}
