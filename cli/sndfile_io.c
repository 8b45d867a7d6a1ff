/*
 * sndfile_io.c - what the reader (sndfile_read.c) and the writer
 * (sndfile_write.c) of audio files through libsndfile share: opens and
 * closes one at a time under one lock, and libsndfile's messages said in
 * the user's words.
 *
 * Integer PCM is read and written without libsndfile's normalization, as
 * the integer values themselves (12345.0), because libsndfile normalizes
 * reads by 1/0x8000 and writes by 0x7FFF: a 16-bit file would not come
 * back bit for bit at v = 1. The writer rescales between bit depths and
 * clips to the integer range itself, so that it can count what it clips.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "sndfile_io.h"

/* libsndfile keeps the error of a failed open or close in one global
 * (read by sf_strerror(NULL)), and the clips of a batch run side by side
 * (-j with -o): opens and closes go one at a time, each failure's message
 * copied out before the next. */
static pthread_mutex_t sf_global = PTHREAD_MUTEX_INITIALIZER;

SNDFILE *sndfile_open(int fd, const char *path, int mode, SF_INFO *info, char *why,
                     size_t n)
{
    SNDFILE *sf;
    pthread_mutex_lock(&sf_global);
    sf = fd >= 0 ? sf_open_fd(fd, mode, info, 0) : sf_open(path, mode, info);
    if (!sf)
        snprintf(why, n, "%s", sf_strerror(NULL));
    pthread_mutex_unlock(&sf_global);
    return sf;
}

int sndfile_close(SNDFILE *sf, char *why, size_t n)
{
    int rc;
    pthread_mutex_lock(&sf_global);
    rc = sf_close(sf);
    if (rc != 0)
        snprintf(why, n, "%s", sf_strerror(NULL));
    pthread_mutex_unlock(&sf_global);
    return rc;
}

/* libsndfile's own words, with what they mean for the user. */
static const char *explain(const char *text)
{
    static const struct {
        const char *says, *means;
    } known[] = {
        { "SF_INFO struct incomplete",
          "the header is incomplete (a sample rate or channel count of 0?)" },
        { "SD2 file without a file name",
          "SD2 keeps its samples in a resource fork: give the file by its name" },
        { "Format not recognised",
          "not an audio format libsndfile knows, nor text (.csv .tsv .txt) or .bvh by its "
          "name" },
        { "unknown format", "not an audio format libsndfile knows" },
        { "possibly a pipe", "libsndfile could not read it as MPEG audio, nor as any "
                             "other format it knows" },
    };
    size_t i;
    for (i = 0; i < sizeof known / sizeof known[0]; i++)
        if (strstr(text, known[i].says))
            return known[i].means;
    return NULL;
}

/* "name: libsndfile's text", explained where it says little. */
void sndfile_fail(const char *name, const char *text)
{
    const char *means = explain(text);
    /* a write that failed for a full disk: libsndfile's text may name
     * something else (FLAC: "initialization of the flac decoder") */
    if (!means && (errno == ENOSPC || strstr(text, "No space left")))
        means = cli_strerror(ENOSPC);
    else if (!means && strstr(text, "Bad file descriptor"))
        means = cli_strerror(EBADF);
    size_t len = strlen(text);
    while (len > 0 && (text[len - 1] == '.' || text[len - 1] == '\n'))
        len--;
    if (means)
        cli_error("%s: %s (libsndfile: %.*s)", name, means, (int)len, text);
    else
        cli_error("%s: %.*s", name, (int)len, text);
}
