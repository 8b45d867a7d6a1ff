/*
 * io.c - choose the reader for an input (a file by its kind, stdin and
 * FIFOs by their first bytes) and the writer for an output, the output's
 * format (output_format), and the end of a run (finish, commit). The
 * table of formats is format_table.c's; the formats call down into
 * fileio.c, not back here.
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

static int open_any(reader *r, const char *path, const read_opts *o);

/* Options a format has no use for are refused, not ignored: a WAV has its
 * own rate, and only text has columns. */
int reader_open(reader *r, const char *path, const read_opts *o)
{
    int rc = open_any(r, path, o);
    const fmt_row *row;
    if (rc < 0)
        return rc;
    row = fmt_row_of(r->fmt.kind);
    if (o->time_column && !row->time_column) {
        cli_error("%s: --time-column is for text input (.csv .tsv .txt)", r->name);
        reader_close(r);
        return -1;
    }
    if (o->rate > 0 && row->own_rate) {
        char why[256];
        snprintf(why, sizeof why, row->own_rate, r->rate);
        cli_error("%s: %s", r->name, why);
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
    rp_channels_free(r->plan);
    r->plan = NULL;
}

int writer_open(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                const reader *in, long long frames)
{
    memset(w, 0, sizeof *w);
    w->name = name;
    w->finite_max = DBL_MAX;
    return fmt_open_writer(w, name, fd, seekable, spec, in, frames);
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

const char *output_choice_refusal(const sample_choice *want, const fmt_spec *spec)
{
    if (want->has_compression && spec->kind != FMT_NONE &&
        !(spec->kind == FMT_SNDFILE &&
          (spec->sf_major == SF_FORMAT_FLAC || spec->sf_major == SF_FORMAT_OGG ||
           spec->sf_major == SF_FORMAT_MPEG)))
        return "-C is for FLAC, MP3, Ogg Vorbis and Opus outputs: this format has no "
               "compression to set";
    if (!want->bits && want->enc == ENC_ANY)
        return NULL;
    return spec->kind == FMT_NONE ? NULL : fmt_row_of(spec->kind)->no_samples;
}

int output_choice(const char *output, const sample_choice *want, fmt_spec *spec)
{
    const char *why = output_choice_refusal(want, spec);
    spec->want = *want;
    if (why) {
        cli_error("%s: %s", output, why);
        return -1;
    }
    return 0;
}

int writer_finish(writer *w)
{
    int rc = w->finish ? w->finish(w) : 0;
    if (w->out && cli_fclose(w->out, w->name) < 0)
        rc = -1;
    w->out = NULL;
    writer_discard(w);
    return rc;
}

void writer_discard(writer *w)
{
    if (w->out)
        fclose(w->out);
    w->out = NULL;
    if (w->discard)
        w->discard(w);
    w->finish = NULL;
    w->discard = NULL;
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
    if (writer_finish(w) < 0) {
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
