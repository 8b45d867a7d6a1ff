/*
 * size_guard.c - a run that would write a huge output says so before the
 * first sample, and one that cannot fit is refused (README, "Safe
 * output"): `-v 1e-6` on three seconds of stereo is 576 GB, and a user
 * should not learn that from a full disk an hour later.
 *
 * The size is estimated from the output length (known before the first
 * sample when the input's length is), the channels and the bytes a frame
 * takes in the output format: exact for PCM, float and raw, close for text
 * and BVH (the digits of each column), and an upper bound for compressed
 * formats (FLAC, Ogg, MP3), which are noted but never refused on it.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <string.h>
#include <sys/statvfs.h>

#include <sndfile.h>

#include "cli.h"

#define NOTE_ABOVE (1LL << 30)         /* bytes: say the size above 1 GiB     */
#define LIMIT (1LL << 40)              /* bytes: refuse above 1 TiB          */

/* Bytes one frame takes in the output. *exact: not an upper bound. */
static double frame_bytes(const fmt_spec *spec, const reader *in, int *exact)
{
    int c, per = 0;
    *exact = 1;
    switch (spec->kind) {
    case FMT_RAW:
        return (double)in->channels * (spec->raw == RAW_F64 ? 8 : spec->raw == RAW_F32 ? 4 : 2);
    case FMT_TEXT:
    case FMT_BVH:
        /* a sign, a few digits, the decimals, a separator */
        for (c = 0; c < in->channels; c++)
            per += 6 + (in->bvh ? in->bvh->digits[c]
                        : in->text && c < in->text->cols ? in->text->decimals[c] : 17);
        return per + 2;
    case FMT_SNDFILE:
        if (spec->sf_major == SF_FORMAT_FLAC || spec->sf_major == SF_FORMAT_OGG ||
            spec->sf_major == SF_FORMAT_MPEG)
            *exact = 0;
        per = in->fmt.kind == FMT_SNDFILE ? sample_bytes(in->sf_format) : 0;
        if (per == 0)
            per = in->use_double ? 8 : 4;
        return (double)in->channels * per;
    default:
        return (double)in->channels * 8;
    }
}

static const char *human(double bytes, char *buf, size_t size)
{
    static const char *unit[] = { "bytes", "kB", "MB", "GB", "TB", "PB", "EB" };
    int u = 0;
    while (bytes >= 1000 && u < 6)
        bytes /= 1000, u++;
    snprintf(buf, size, u ? "%.1f %s" : "%.0f %s", bytes, unit[u]);
    return buf;
}

/* The free bytes of the file system that `path` would be created in. */
static double free_bytes(const char *path)
{
    char real[4096], dir[4096];
    struct statvfs fs;
    char *slash;
    if (path_resolve(path, real, sizeof real) < 0)
        return -1;
    snprintf(dir, sizeof dir, "%s", real);
    slash = strrchr(dir, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    if (statvfs(dir, &fs) != 0)
        return -1;
    return (double)fs.f_bavail * (double)fs.f_frsize;
}

int size_guard(const char *output, const fmt_spec *spec, const reader *in, long long frames,
               int force)
{
    char a[32], b[32];
    int exact;
    double bytes, avail;
    if (frames < 0 || !output)
        return 0;
    bytes = (double)frames * frame_bytes(spec, in, &exact);
    if (bytes <= NOTE_ABOVE)
        return 0;
    if (!force && exact && bytes > (double)LIMIT) {
        cli_error("%s: the output would be %s (%lld frames of %d channels), more than "
                  "reparam writes without --force (1 TiB)", output, human(bytes, a, sizeof a),
                  frames, in->channels);
        return -1;
    }
    if (strcmp(output, "-") != 0 && !force && exact) {
        avail = free_bytes(output);
        if (avail >= 0 && bytes > avail) {
            cli_error("%s: the output would be %s, and its file system has %s free (give "
                      "--force to write anyway)", output, human(bytes, a, sizeof a),
                      human(avail, b, sizeof b));
            return -1;
        }
    }
    cli_note("%s: the output will be %s%s (%lld frames)", output, exact ? "" : "up to ",
             human(bytes, a, sizeof a), frames);
    return 0;
}
