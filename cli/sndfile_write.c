/*
 * sndfile_write.c - audio files written through libsndfile to a seekable
 * output (integer PCM as its values: sndfile_io.c says why): the
 * format's subtype chosen from the request and the input, lossy
 * compression, a plain WAV that would outgrow its header turned RF64,
 * and the writer's blocks, counted clips and finish.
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

typedef struct sf_writer {
    SNDFILE *sf;
    sample_conv conv;
    int channels;
    void *tmp;          /* a converted block */
    long tmp_frames;
    long long room;     /* frames a plain WAV header can still count, or -1 */
} sf_writer;

static int sf_write(writer *w, const void *buf, long n)
{
    sf_writer *s = w->impl;
    sf_count_t put;
    /* a plain WAV's sizes would wrap past 4 GiB: stop rather than write a
     * header that lies (only a plugin's wrong length hint gets here) */
    if (s->room >= 0) {
        if (n > s->room) {
            cli_error("%s: the output passes 4 GiB, more than the announced length that "
                      "chose plain WAV over RF64", w->name);
            return -1;
        }
        s->room -= n;
    }
    while (n > 0) {
        long m = n < s->tmp_frames ? n : s->tmp_frames;
        const void *src = sample_convert(&s->conv, buf, m, s->tmp, &w->clipped, w->frame);
        put = s->conv.out_double ? sf_writef_double(s->sf, src, m)
                                 : sf_writef_float(s->sf, src, m);
        if (put != m) {
            sndfile_fail(w->name, sf_strerror(s->sf));
            return -1;
        }
        buf = (const char *)buf + (size_t)m * (size_t)s->channels * s->conv.in_size;
        w->frame += m;
        n -= m;
    }
    return 0;
}

static void sf_wfree(writer *w)
{
    sf_writer *s = w->impl;
    if (s) {
        if (s->sf)
            sf_close(s->sf);
        free(s->tmp);
        free(s);
    }
    w->impl = NULL;
}

static int sf_finish(writer *w)
{
    sf_writer *s = w->impl;
    char why[256];
    int rc = 0;
    sf_write_sync(s->sf);
    if (sndfile_close(s->sf, why, sizeof why) != 0) {
        sndfile_fail(w->name, why);
        rc = -1;
    }
    s->sf = NULL;
    return rc;
}

static int is_lossy(int sub)
{
    return sub == SF_FORMAT_VORBIS || sub == SF_FORMAT_OPUS || sub == SF_FORMAT_MPEG_LAYER_I ||
           sub == SF_FORMAT_MPEG_LAYER_II || sub == SF_FORMAT_MPEG_LAYER_III;
}

/* -C N, in sox's units, as libsndfile's compression level (0 the best
 * quality or least compression, 1 the most): FLAC level 0-8, MP3 a constant
 * bitrate 32-320 kbps, Vorbis quality -1 to 10, Opus 6-256 kbps a channel
 * (libsndfile: (1 - level) 250 + 6 kbps a channel). 0, or -1 after a
 * message. */
static int set_compression(SNDFILE *sf, int format, double n, const char *name)
{
    int sub = format & SF_FORMAT_SUBMASK, major = format & SF_FORMAT_TYPEMASK;
    double level;
    const char *what;
    if (major == SF_FORMAT_FLAC) {
        what = "FLAC's level is 0 to 8";
        level = n / 8.0;
        if (!(n >= 0 && n <= 8 && n == floor(n)))
            level = -1;
    } else if (sub == SF_FORMAT_MPEG_LAYER_III) {
        int mode = SF_BITRATE_MODE_CONSTANT;
        what = "MP3's bitrate is 32 to 320 kbps";
        level = n >= 32 && n <= 320 ? (320.0 - n) / 288.0 : -1;
        /* libsndfile 1.2.0 answers SF_FALSE even where it took the mode
         * (the file's bitrate says it did: tests/cli/audio.sh) */
        if (level >= 0)
            sf_command(sf, SFC_SET_BITRATE_MODE, &mode, sizeof mode);
    } else if (sub == SF_FORMAT_VORBIS) {
        what = "Ogg Vorbis's quality is -1 to 10";
        level = n >= -1 && n <= 10 ? 1.0 - (n + 1.0) / 11.0 : -1;
    } else if (sub == SF_FORMAT_OPUS) {
        what = "Opus's bitrate is 6 to 256 kbps a channel";
        level = n >= 6 && n <= 256 ? 1.0 - (n - 6.0) / 250.0 : -1;
    } else {
        cli_error("%s: -C is for FLAC, MP3, Ogg Vorbis and Opus; this format has no "
                  "compression to set", name);
        return -1;
    }
    if (level == -1) {
        cli_error("%s: -C %g: %s", name, n, what);
        return -1;
    }
    if (level < 0 ||
        sf_command(sf, SFC_SET_COMPRESSION_LEVEL, &level, sizeof level) != SF_TRUE) {
        cli_error("%s: -C %g: libsndfile did not take it (%s)", name, n, sf_strerror(sf));
        return -1;
    }
    return 0;
}

/* The subtype for `major`: the one the name asked for (.opus), else the
 * input's if the major takes it, else the nearest one it does take. */
static int pick_subtype(int major, int want, const reader *in, int channels, int rate)
{
    static const int prefer_float[] = { SF_FORMAT_FLOAT, SF_FORMAT_PCM_24, SF_FORMAT_PCM_16,
                                        SF_FORMAT_VORBIS, SF_FORMAT_OPUS, 0 };
    static const int prefer_int[] = { SF_FORMAT_PCM_16, SF_FORMAT_PCM_24, SF_FORMAT_FLOAT,
                                      SF_FORMAT_VORBIS, SF_FORMAT_OPUS, 0 };
    SF_INFO t;
    const int *pref;
    int i, sub = in->fmt.kind == FMT_SNDFILE ? (in->sf_format & SF_FORMAT_SUBMASK) : 0;
    memset(&t, 0, sizeof t);
    t.channels = channels;
    t.samplerate = rate;
    if (want) {
        t.format = major | want;
        return sf_format_check(&t) ? t.format : 0;
    }
    /* a lossy codec is kept only in its own container (MP3 to MP3): into
     * another (MP3 to WAV, which libsndfile's check allows but cannot
     * write) the samples go as float, decoded */
    if (sub && !(is_lossy(sub) && (in->sf_format & SF_FORMAT_TYPEMASK) != major)) {
        t.format = major | sub;
        if (sf_format_check(&t))
            return t.format;
    } else if (in->use_double) {
        t.format = major | SF_FORMAT_DOUBLE;
        if (sf_format_check(&t))
            return t.format;
    }
    /* a lossy input is written at the precision it is decoded to, 16 bits,
     * as sox writes it (an MP3 to WAV or FLAC: 16-bit PCM, dithered) */
    pref = (in->int_bits && in->int_bits <= 16) || is_lossy(sub) ? prefer_int : prefer_float;
    for (i = 0; pref[i]; i++) {
        t.format = major | pref[i];
        if (sf_format_check(&t))
            return t.format;
    }
    return 0;
}

/* WAV holds at most 4 GiB. Where the output would not fit, or its length
 * is not known yet (a pipe as the input), it is written as RF64, the EBU's
 * 64-bit WAV; an RF64 of unknown length that ends small is turned back
 * into plain WAV by libsndfile on close. 1 when RF64 was chosen. */
static int wav_or_rf64(SF_INFO *info, const char *name, long long frames)
{
    int major = info->format & SF_FORMAT_TYPEMASK, sub = info->format & SF_FORMAT_SUBMASK;
    SF_INFO t = *info;
    long long bytes;
    if (major != SF_FORMAT_WAV && major != SF_FORMAT_WAVEX)
        return 0;
    t.format = SF_FORMAT_RF64 | sub;
    if (!sf_format_check(&t))
        return 0;
    if (frames < 0) {
        info->format = t.format;
        return 2;
    }
    bytes = (long long)sample_bytes(info->format) * info->channels;
    if (bytes > 0 && frames > (0x7FFFFFFFFFFFFFFFLL / bytes))
        bytes = 0x7FFFFFFFFFFFFFFFLL;
    else
        bytes *= frames;
    if (!wav_too_big(bytes))
        return 0;
    info->format = t.format;
    cli_note("%s: %.1f GiB of samples do not fit in WAV (4 GiB at most): writing RF64", name,
             (double)bytes / (1 << 30));
    return 1;
}

/* What -b/-e ask of `major`, checked: the subtype, 0 when they ask
 * nothing, -1 after a message (what the format holds instead). */
static int chosen_subtype(int major, int codec, const sample_choice *want, const reader *in,
                          int rate, const char *name)
{
    static const int all[] = { SF_FORMAT_PCM_U8, SF_FORMAT_PCM_S8, SF_FORMAT_PCM_16,
                               SF_FORMAT_PCM_24, SF_FORMAT_PCM_32, SF_FORMAT_FLOAT,
                               SF_FORMAT_DOUBLE };
    char holds[200] = "";
    SF_INFO t;
    size_t i;
    int sub = sample_choice_sub(want, in);
    if (!sub)
        return 0;
    memset(&t, 0, sizeof t);
    t.channels = in->channels;
    t.samplerate = rate;
    if (!codec) {
        t.format = major | sub;
        if (sf_format_check(&t))
            return t.format;
        t.format = major | SF_FORMAT_PCM_U8;   /* 8 bits in WAV are unsigned */
        if (sub == SF_FORMAT_PCM_S8 && want->enc == ENC_ANY && sf_format_check(&t))
            return t.format;
    }
    for (i = 0; i < sizeof all / sizeof all[0]; i++) {
        t.format = major | all[i];
        if (!codec && sf_format_check(&t))
            snprintf(holds + strlen(holds), sizeof holds - strlen(holds), "%s%s",
                     *holds ? ", " : "", sample_sub_name(all[i]));
    }
    if (*holds)
        cli_error("%s: this format cannot hold %s samples (-b/-e); it holds %s", name,
                  sample_sub_name(sub), holds);
    else
        cli_error("%s: this format is a lossy codec with no sample depth to choose: -b and -e "
                  "are for PCM and float formats (WAV, FLAC, AIFF ...)", name);
    return -1;
}

int sndfile_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                        const reader *in, long long frames)
{
    SF_INFO info;
    char why[256];
    sf_writer *s;
    const sample_choice *want = &spec->want;
    int major = spec->sf_major, sub = spec->sf_sub;
    int rf64, rate = sample_audio_rate(name, spec->rate > 0 ? spec->rate : in->rate);
    memset(&info, 0, sizeof info);
    if (rate < 0)
        return -1;
    if (major == SF_FORMAT_SD2) {
        /* libsndfile opens SD2 only by a name of its own (the samples go
         * into a resource fork), and every output here goes through a
         * temporary file's descriptor first (safe output) */
        cli_error("%s: libsndfile writes Sound Designer II only by its own file name, and "
                  "reparam writes through a temporary file: write AIFF (-t aiff) and convert",
                  name);
        return -1;
    }
    info.channels = in->channels;
    info.samplerate = rate;
    /* WAV names speakers only in its extensible form */
    if (major == SF_FORMAT_WAV && in->channel_map)
        major = SF_FORMAT_WAVEX;
    info.format = chosen_subtype(major, sub, want, in, rate, name);
    if (info.format < 0)
        return -1;
    if (want->enc == ENC_UNSIGNED && !want->bits && in->int_bits != 8)
        cli_note("%s: -e unsigned writes 8-bit samples (libsndfile's only unsigned type): "
                 "the input's %s go to 8 bits (-b 8 says so and quiets this)", name,
                 in->int_bits ? (in->int_bits == 16 ? "16 bits" : in->int_bits == 24 ? "24 bits"
                                                                                     : "32 bits")
                              : "float samples");
    if (!info.format)
        info.format = pick_subtype(major, sub, in, in->channels, rate);
    if (!info.format) {
        cli_error("%s: this format cannot hold %d channels at %d Hz%s", name, in->channels,
                  rate, sub == SF_FORMAT_OPUS ? " (Opus takes 8, 12, 16, 24 or 48 kHz)" : "");
        return -1;
    }
    rf64 = wav_or_rf64(&info, name, frames);
    s = calloc(1, sizeof *s);
    if (!s) {
        cli_error("out of memory");
        return -1;
    }
    s->channels = in->channels;
    s->room = -1;
    if (!rf64 && sample_bytes(info.format) > 0 &&
        ((info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_WAV ||
         (info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_WAVEX))
        s->room = (0xFFFFFFFFLL - 4096) / (sample_bytes(info.format) * in->channels);
    sample_conv_init(&s->conv, in, info.format);
    sample_conv_dither(&s->conv, want);
    s->tmp_frames = 4096;
    s->tmp = malloc((size_t)s->tmp_frames * (size_t)in->channels * sizeof(double));
    errno = 0;
    s->sf = s->tmp ? sndfile_open(fd, NULL, SFM_WRITE, &info, why, sizeof why) : NULL;
    if (!s->sf) {
        if (s->tmp)
            sndfile_fail(name, why);
        else
            cli_error("out of memory");
        free(s->tmp);
        free(s);
        return -1;
    }
    /* the PEAK chunk holds the time of writing: without it the same input
     * gives the same bytes on every run */
    sf_command(s->sf, SFC_SET_ADD_PEAK_CHUNK, NULL, SF_FALSE);
    if (want->has_compression && set_compression(s->sf, info.format, want->compression, name) < 0) {
        sf_close(s->sf);
        free(s->tmp);
        free(s);
        return -1;
    }
    if (!want->no_tags) {
        /* where the format holds strings (WAV's INFO, AIFF, FLAC's and
         * Ogg's comments, CAF, MP3's ID3); elsewhere libsndfile refuses
         * them, and they are left out */
        int i;
        for (i = 0; i < CLI_TAGS; i++)
            if (in->tags[i])
                sf_set_string(s->sf, SF_STR_FIRST + i, in->tags[i]);
    }
    /* the input's speakers, where the format names them (WAVE extensible,
     * RF64, CAF); others have no place for them */
    if (in->channel_map)
        sf_command(s->sf, SFC_SET_CHANNEL_MAP_INFO, (void *)in->channel_map,
                   (int)((size_t)in->channels * sizeof *in->channel_map));
    if (rf64 == 2)
        sf_command(s->sf, SFC_RF64_AUTO_DOWNGRADE, NULL, SF_TRUE);
    if (s->conv.out_int_bits) {
        sf_command(s->sf, SFC_SET_NORM_FLOAT, NULL, SF_FALSE);
        sf_command(s->sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    }
    w->name = name;
    /* anything but double holds at most a float's range (the integer
     * subtypes clip to their own, in sample_convert) */
    if ((info.format & SF_FORMAT_SUBMASK) != SF_FORMAT_DOUBLE)
        w->finite_max = FLT_MAX;
    w->write = sf_write;
    w->finish = sf_finish;
    w->discard = sf_wfree;
    w->impl = s;
    return 0;
}
