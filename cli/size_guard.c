/*
 * size_guard.c - a run that would write a huge output says so before the
 * first sample, and one that cannot fit is refused (doc/DESIGN.md, "Safe
 * output"): `-v 1e-6` on three seconds of stereo is 576 GB, and a user
 * should not learn that from a full disk an hour later.
 *
 * The size is estimated from the output length (known before the first
 * sample when the input's length is), the channels and the bytes a frame
 * takes in the output format: exact for PCM, float and raw, close for text
 * and BVH (the digits of each column), and an upper bound for compressed
 * formats, the size of their PCM. Those are refused only where even a
 * good coder's ratio would not fit them: FLAC at a quarter of that bound
 * (a lossless coder's best on real audio is nearer a half), Ogg Vorbis,
 * Opus and MP3 at a fiftieth (64 kbit/s Opus of 48 kHz float stereo).
 * Free space is that of the output's file system, for an output of any
 * size; stdout is tested only when it is a regular file (fstatvfs), never
 * a pipe or a device.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <sndfile.h>

#include "outfile.h"

#define NOTE_ABOVE (1LL << 30)         /* bytes: say the size above 1 GiB     */
#define LIMIT (1LL << 40)              /* bytes: refuse above 1 TiB          */

static const char *human(double bytes, char *buf, size_t size)
{
    static const char *unit[] = { "bytes", "kB", "MB", "GB", "TB", "PB", "EB" };
    int u = 0;
    while (bytes >= 1000 && u < 6)
        bytes /= 1000, u++;
    snprintf(buf, size, u ? "%.1f %s" : "%.0f %s", bytes, unit[u]);
    return buf;
}

/* The free bytes of the file system that `path` would be created in;
 * for stdout ("-"), of the regular file it is, else -1 (a pipe, a
 * terminal, a device: nothing to test). */
static double free_bytes(const char *path)
{
    char real[4096], dir[4096];
    struct statvfs fs;
    struct stat sb;
    char *slash;
    if (!strcmp(path, "-")) {
        if (fstat(STDOUT_FILENO, &sb) != 0 || !S_ISREG(sb.st_mode) ||
            fstatvfs(STDOUT_FILENO, &fs) != 0)
            return -1;
        return (double)fs.f_bavail * (double)fs.f_frsize;
    }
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
    char a[32], b[32], c[32];
    const char *name = output && !strcmp(output, "-") ? "stdout" : output;
    double bytes, avail, ratio;
    if (frames < 0 || !output)
        return 0;
    bytes = (double)frames * fmt_row_of(spec->kind)->frame_bytes(spec, in, &ratio);
    if (!force && bytes / ratio > (double)LIMIT) {
        cli_error("%s: the output would be %s%s (%lld frames of %d channels), more than "
                  "reparam writes without --force (1 TiB%s)", name, ratio > 1 ? "up to " : "",
                  human(bytes, a, sizeof a), frames, in->channels,
                  ratio > 1 ? " after the format's best compression" : "");
        return -1;
    }
    if (!force) {
        avail = free_bytes(output);
        if (avail >= 0 && bytes / ratio > avail) {
            if (ratio > 1)
                cli_error("%s: the output would be up to %s, at least %s even compressed "
                          "%g:1, and its file system has %s free (give --force to write "
                          "anyway)", name, human(bytes, a, sizeof a),
                          human(bytes / ratio, c, sizeof c), ratio, human(avail, b, sizeof b));
            else
                cli_error("%s: the output would be %s, and its file system has %s free (give "
                          "--force to write anyway)", name, human(bytes, a, sizeof a),
                          human(avail, b, sizeof b));
            return -1;
        }
    }
    /* every output is held to the free space above; only a large one is
     * worth a word */
    if (bytes > NOTE_ABOVE)
        cli_note("%s: the output will be %s%s (%lld frames)", name, ratio > 1 ? "up to " : "",
                 human(bytes, a, sizeof a), frames);
    return 0;
}
