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

/* One row per format: what it is and takes, how a named input of it is
 * opened and how an output of it is written. A new format is one row
 * here, its reader and writer in a file of their own, and its names in
 * format.c (CONTRIBUTING.md, "A new file format"). */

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

/* The frame bytes of each (size_guard.c divides the bound by *ratio). */
#define LOSSLESS_RATIO 4.0   /* FLAC: a lossless coder's best is nearer 2     */
#define LOSSY_RATIO 50.0     /* Ogg Vorbis, Opus, MP3: 64 kbit/s Opus of 48 kHz */
                             /* float stereo                                 */

static double numbers_bytes(const fmt_spec *spec, const reader *in, double *ratio)
{
    /* a sign, a few digits, the decimals the input wrote, a separator */
    int c;
    double per = 2;
    (void)spec;
    *ratio = 1;
    for (c = 0; c < in->channels; c++)
        per += 6 + (in->style ? in->style[c].decimals : 17);
    return per;
}

static double raw_bytes(const fmt_spec *spec, const reader *in, double *ratio)
{
    *ratio = 1;
    return (double)in->channels * (spec->raw == RAW_F64 ? 8 : spec->raw == RAW_F32 ? 4 : 2);
}

static double sndfile_bytes(const fmt_spec *spec, const reader *in, double *ratio)
{
    int per = in->fmt.kind == FMT_SNDFILE ? sample_bytes(in->sf_format) : 0;
    *ratio = spec->sf_major == SF_FORMAT_FLAC                                ? LOSSLESS_RATIO
             : spec->sf_major == SF_FORMAT_OGG || spec->sf_major == SF_FORMAT_MPEG ? LOSSY_RATIO
                                                                             : 1;
    if (per == 0)
        per = in->use_double ? 8 : 4;
    return (double)in->channels * per;
}

static const fmt_row formats[] = {
    { FMT_SNDFILE, "audio", "channel", 0,
      "--rate is for raw and text input: this file has its own rate, %g Hz", NULL, 0, 1, 0,
      "", sndfile_bytes, sndfile_by_name, sndfile_out },
    { FMT_TEXT, "text columns", "column", 1, NULL,
      "-b and -e are for audio files; text is written as numbers", 0, 0, 0, "",
      numbers_bytes, text_reader_open, text_out },
    { FMT_RAW, "raw samples", "channel", 0, NULL,
      "-b and -e are for audio files; raw samples take their type from -t (s16, f32, f64)", 0,
      1, 0, "", raw_bytes, raw_by_name, raw_out },
    { FMT_BVH, "poses", "channel", 0,
      "--rate is for text and raw input: a BVH file's rate is 1 / its Frame Time",
      "-b and -e are for audio files; BVH is written as numbers", 1, 0, 1,
      " (BVH channels are JOINT.Xrotation ...)", numbers_bytes, bvh_reader_open, bvh_out },
};

const fmt_row *fmt_row_of(fmt_kind kind)
{
    size_t i;
    for (i = 0; i < sizeof formats / sizeof formats[0]; i++)
        if (formats[i].kind == kind)
            return &formats[i];
    return &formats[0];   /* libsndfile tells the rest by their content */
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
    return fmt_row_of(kind)->open_reader(r, path, o);
}

int fmt_open_writer(writer *w, const char *name, int fd, int seekable, const fmt_spec *spec,
                    const reader *in, long long frames)
{
    if (spec->kind == FMT_NONE) {
        cli_error("%s: unknown output format", name);
        return -1;
    }
    return fmt_row_of(spec->kind)->open_writer(w, name, fd, seekable, spec, in, frames);
}
