/*
 * io.c - choose the reader for an input and the writer for an output.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sndfile.h>

#include "cli.h"

int reader_open(reader *r, const char *path, const read_opts *o)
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
            cli_error("%s: %s", path, strerror(errno));
            return -1;
        }
        rc = stream_reader_open(r, fd, o);
        if (rc < 0)
            close(fd);
        return rc;
    }
    fmt_from_name(path, &spec);
    if (spec.kind == FMT_TEXT)
        return text_reader_open(r, path, o);
    if (spec.kind == FMT_RAW) {
        cli_error("%s: raw input needs --raw %s with --rate and --channels", path,
                  spec.raw == RAW_F32 ? "f32" : spec.raw == RAW_F64 ? "f64" : "s16");
        return -1;
    }
    if (spec.kind == FMT_BVH) {
        cli_error("%s: BVH is not available yet (it comes with the motion-capture issue); "
                  "export the channels as CSV or WAV", path);
        return -1;
    }
    /* libsndfile recognizes formats by their content */
    return sndfile_reader_open(r, path, -1);
}

int writer_open(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                const reader *in, long long frames)
{
    memset(w, 0, sizeof *w);
    w->name = name;
    switch (spec->kind) {
    case FMT_TEXT:
        return text_writer_open(w, name, fd, in);
    case FMT_RAW:
        return raw_writer_open(w, name, fd, spec->raw, in);
    case FMT_SNDFILE:
        /* WAVEX (what sox writes for 24-bit or many channels) streams as
         * plain WAV, which every reader takes */
        if (!seekable && (spec->sf_major == SF_FORMAT_WAV || spec->sf_major == SF_FORMAT_WAVEX))
            return wavpipe_writer_open(w, name, fd, in, frames);
        return sndfile_writer_open(w, name, fd, spec->sf_major, spec->sf_sub, in, frames);
    case FMT_BVH:
        cli_error("%s: BVH is not available yet", name);
        return -1;
    default:
        cli_error("%s: unknown output format", name);
        return -1;
    }
}

int cli_fclose(FILE *f, const char *name)
{
    int rc = 0;
    if (fflush(f) != 0 || ferror(f)) {
        cli_error("%s: %s", name, strerror(errno));
        rc = -1;
    }
    if (fclose(f) != 0 && rc == 0) {
        cli_error("%s: %s", name, strerror(errno));
        rc = -1;
    }
    return rc;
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
