/*
 * sndfile_read.c - audio files and stdin read through libsndfile (the
 * integer values as they are: sndfile_io.c says why): the reader's
 * blocks, its sample range, the frames of a length that is only
 * estimated (MP3), and its close, which reaps a feeder of ours.
 */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sndfile.h>

#include "cli.h"
#include "sample.h"
#include "sndfile_io.h"


typedef struct sf_reader {
    SNDFILE *sf;
    long long pos;      /* frames read so far                            */
    int is_float;       /* float or double samples: NaN and Inf possible */
    int own_fd;         /* a pipe of ours to close, or -1                */
    int feeder;         /* the process that feeds it, to reap, or 0      */
    int *map;           /* the file's channel map, or NULL               */
    char *tags[CLI_TAGS]; /* its strings (reader.tags), ours to free     */
} sf_reader;

static long sf_read(reader *r, void *buf, long n)
{
    sf_reader *s = r->impl;
    sf_count_t got = r->use_double ? sf_readf_double(s->sf, buf, n)
                                   : sf_readf_float(s->sf, buf, n);
    if (got < n && sf_error(s->sf) != SF_ERR_NO_ERROR) {
        cli_error("%s: %s", r->name, sf_strerror(s->sf));
        return -1;
    }
    if (s->is_float && sample_check_finite(r, buf, (long)got, s->pos) < 0)
        return -1;
    s->pos += got;
    return (long)got;
}

/* Each channel's range: one pass over the file, then back to its start
 * (a file only: a pipe cannot go back, and has no range method). */
static int sf_range(reader *r, double *lo, double *hi)
{
    sf_reader *s = r->impl;
    size_t ch = (size_t)r->channels, i;
    double *buf = malloc(4096 * ch * sizeof *buf);
    sf_count_t got, total = 0;
    if (!buf) {
        cli_error("out of memory");
        return -1;
    }
    while ((got = sf_readf_double(s->sf, buf, 4096)) > 0) {
        for (i = 0; i < (size_t)got * ch; i++) {
            size_t c = i % ch;
            if ((total == 0 && i < ch) || buf[i] < lo[c])
                lo[c] = buf[i];
            if ((total == 0 && i < ch) || buf[i] > hi[c])
                hi[c] = buf[i];
        }
        total += got;
    }
    free(buf);
    if (sf_error(s->sf) != SF_ERR_NO_ERROR || sf_seek(s->sf, 0, SEEK_SET) != 0) {
        cli_error("%s: %s", r->name, sf_strerror(s->sf));
        return -1;
    }
    return 0;
}

static void sf_rclose(reader *r)
{
    sf_reader *s = r->impl;
    int i;
    if (s) {
        sf_close(s->sf);
        /* libsndfile does not close a descriptor it was given: the pipe is
         * closed here, which ends a feeder still writing (EPIPE) */
        if (s->own_fd >= 0)
            close(s->own_fd);
        if (s->feeder > 0)
            waitpid(s->feeder, NULL, 0);
        free(s->map);
        for (i = 0; i < CLI_TAGS; i++) {
            free(s->tags[i]);
            r->tags[i] = NULL;
        }
        free(s);
    }
    r->impl = NULL;
}

void sndfile_reader_adopt(reader *r, int fd, int feeder)
{
    sf_reader *s = r->impl;
    s->own_fd = fd;
    s->feeder = feeder;
}

/* The frames that decode, read through once, the file then wound back to
 * its start: -1 where it cannot be. */
static long long count_frames(SNDFILE *sf, int channels)
{
    const sf_count_t chunk = 1024;
    float *buf = malloc((size_t)chunk * (size_t)channels * sizeof *buf);
    sf_count_t got;
    long long n = 0;
    if (!buf)
        return -1;
    while ((got = sf_readf_float(sf, buf, chunk)) > 0)
        n += got;
    free(buf);
    return sf_seek(sf, 0, SEEK_SET) == 0 ? n : -1;
}

int sndfile_reader_open(reader *r, const char *path, int fd)
{
    char why[256];
    struct stat sb;
    SF_INFO info;
    sf_reader *s;
    memset(&info, 0, sizeof info);
    s = calloc(1, sizeof *s);
    if (!s) {
        cli_error("out of memory");
        return -1;
    }
    s->sf = sndfile_open(fd, path, SFM_READ, &info, why, sizeof why);
    if (!s->sf) {
        /* libsndfile says "System error : ..." for a file it cannot open */
        FILE *f = fd < 0 ? fopen(path, "rb") : NULL;
        if (fd < 0 && !f)
            cli_error("%s: %s", r->name, cli_strerror(errno));
        else
            sndfile_fail(r->name, why);
        if (f)
            fclose(f);
        free(s);
        return -1;
    }
    if (info.channels < 1 || info.channels > CLI_MAX_CHANNELS) {
        cli_error("%s: %d channels (reparam takes 1 to %d)", r->name, info.channels,
                  CLI_MAX_CHANNELS);
        sf_close(s->sf);
        free(s);
        return -1;
    }
    r->channels = info.channels;
    r->rate = info.samplerate;
    /* a pipe has no length; libsndfile says SF_COUNT_MAX for a file whose
     * length it cannot tell (a truncated Ogg): unknown, not a length */
    r->frames = (fd >= 0 && !(fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode))) ||
                        info.frames < 0 || info.frames >= SF_COUNT_MAX
                    ? -1 : (long long)info.frames;
    if (r->frames > 0 && (info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG) {
        /* an MP3's length in libsndfile is an estimate where the file has
         * no Xing header (as sox writes it): 266846 frames said, 264960
         * decoded. The frames that decode are counted once, then read. */
        long long n = count_frames(s->sf, info.channels);
        if (n < 0) {
            cli_error("%s: cannot read it through to count its frames", r->name);
            sf_close(s->sf);
            free(s);
            return -1;
        }
        r->frames = n;
    }
    /* a file cut short (its header promises more than it holds): read
     * what is there, and say so, as sox does */
    {
        char log[2048];
        log[0] = '\0';
        sf_command(s->sf, SFC_GET_LOG_INFO, log, sizeof log);
        if (strstr(log, "(should be") && r->frames >= 0)
            cli_note("%s: the file is shorter than its header says (cut short?): reading the "
                     "%lld frames it holds", r->name, r->frames);
    }
    r->sf_format = info.format;
    r->fmt.kind = FMT_SNDFILE;
    r->fmt.sf_major = info.format & SF_FORMAT_TYPEMASK;
    r->int_bits = sample_int_bits(info.format);
    r->use_double = sample_wants_double(info.format);
    s->is_float = (info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_FLOAT ||
                  (info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_DOUBLE;
    if (r->int_bits) {
        sf_command(s->sf, SFC_SET_NORM_FLOAT, NULL, SF_FALSE);
        sf_command(s->sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    }
    /* a layout the file names (5.1 in a WAVE extensible) goes to the output */
    s->map = malloc((size_t)info.channels * sizeof *s->map);
    if (s->map && sf_command(s->sf, SFC_GET_CHANNEL_MAP_INFO, s->map,
                             (int)((size_t)info.channels * sizeof *s->map)) != SF_TRUE) {
        free(s->map);
        s->map = NULL;
    }
    r->channel_map = s->map;
    /* the file's tags, copied: libsndfile's strings live while it is open */
    {
        int i;
        for (i = 0; i < CLI_TAGS; i++) {
            const char *t = sf_get_string(s->sf, SF_STR_FIRST + i);
            if (t && *t && (s->tags[i] = strdup(t)) != NULL)
                r->tags[i] = s->tags[i];
        }
    }
    s->own_fd = -1;
    r->read = sf_read;
    r->range = fd < 0 ? sf_range : NULL;
    r->close = sf_rclose;
    r->impl = s;
    return 0;
}
