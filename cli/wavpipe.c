/*
 * wavpipe.c - WAV onto a pipe. libsndfile will not write WAV where it
 * cannot seek back to fill in the lengths, so for stdout reparam writes the
 * header itself, with the "unknown length" sizes that sox writes to a pipe
 * (data size 0x7ffff000), which sox and libsndfile read to the end of the
 * stream. Where the length is known and passes what WAV's 32-bit sizes
 * hold, the header is RF64's instead (a ds64 chunk with the 64-bit sizes),
 * with a note. Samples are little-endian, as WAV is.
 */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sndfile.h>

#include "cli.h"
#include "sample.h"

#define UNKNOWN_DATA 0x7ffff000u
#define BLOCK 4096

typedef struct wavpipe {
    int fd;
    sample_conv conv;
    int channels;
    int bytes;          /* per sample in the file                       */
    int is_float;
    void *tmp;          /* converted block (doubles)                    */
    unsigned char *bytes_out;
} wavpipe;

static int put_all(wavpipe *p, const char *name, const void *buf, size_t n)
{
    const char *b = buf;
    while (n > 0) {
        ssize_t k = write(p->fd, b, n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            cli_error("%s: %s", name, cli_strerror(k < 0 ? errno : EIO));
            return -1;
        }
        b += k;
        n -= (size_t)k;
    }
    return 0;
}

static void le(unsigned char *b, uint64_t v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        b[i] = (unsigned char)(v >> (8 * i));
}

static int wp_write(writer *w, const void *buf, long n)
{
    wavpipe *p = w->impl;
    while (n > 0) {
        long m = n < BLOCK ? n : BLOCK;
        size_t i, count = (size_t)m * (size_t)p->channels;
        const void *src = sample_convert(&p->conv, buf, m, p->tmp, &w->clipped, w->frame);
        unsigned char *o = p->bytes_out;
        for (i = 0; i < count; i++, o += p->bytes) {
            double x = p->conv.out_double ? ((const double *)src)[i]
                                          : (double)((const float *)src)[i];
            if (p->is_float && p->bytes == 8) {
                uint64_t u;
                memcpy(&u, &x, 8);
                le(o, u, 8);
            } else if (p->is_float) {
                float f = (float)x;
                uint32_t u;
                memcpy(&u, &f, 4);
                le(o, u, 4);
            } else if (p->bytes == 1) {
                o[0] = (unsigned char)((int)x + 128); /* WAV 8-bit is unsigned */
            } else {
                le(o, (uint64_t)(int64_t)x, p->bytes);
            }
        }
        if (put_all(p, w->name, p->bytes_out, count * (size_t)p->bytes) < 0)
            return -1;
        buf = (const char *)buf + count * p->conv.in_size;
        w->frame += m;
        n -= m;
    }
    return 0;
}

static void wp_free(writer *w)
{
    wavpipe *p = w->impl;
    if (p) {
        free(p->tmp);
        free(p->bytes_out);
        free(p);
    }
    w->impl = NULL;
}


/* The WAVE extensible channel mask of libsndfile's channel map, or 0 where
 * a channel has no speaker bit or the bits do not rise channel by channel
 * (WAVE's rule): then the header is a plain one. */
static uint32_t channel_mask(const int *map, int channels)
{
    static const struct {
        int speaker;
        uint32_t bit;
    } bits[] = {
        { SF_CHANNEL_MAP_MONO, 0x4 },          { SF_CHANNEL_MAP_LEFT, 0x1 },
        { SF_CHANNEL_MAP_RIGHT, 0x2 },         { SF_CHANNEL_MAP_CENTER, 0x4 },
        { SF_CHANNEL_MAP_FRONT_LEFT, 0x1 },    { SF_CHANNEL_MAP_FRONT_RIGHT, 0x2 },
        { SF_CHANNEL_MAP_FRONT_CENTER, 0x4 },  { SF_CHANNEL_MAP_LFE, 0x8 },
        { SF_CHANNEL_MAP_REAR_LEFT, 0x10 },    { SF_CHANNEL_MAP_REAR_RIGHT, 0x20 },
        { SF_CHANNEL_MAP_FRONT_LEFT_OF_CENTER, 0x40 },
        { SF_CHANNEL_MAP_FRONT_RIGHT_OF_CENTER, 0x80 },
        { SF_CHANNEL_MAP_REAR_CENTER, 0x100 }, { SF_CHANNEL_MAP_SIDE_LEFT, 0x200 },
        { SF_CHANNEL_MAP_SIDE_RIGHT, 0x400 },  { SF_CHANNEL_MAP_TOP_CENTER, 0x800 },
        { SF_CHANNEL_MAP_TOP_FRONT_LEFT, 0x1000 }, { SF_CHANNEL_MAP_TOP_FRONT_CENTER, 0x2000 },
        { SF_CHANNEL_MAP_TOP_FRONT_RIGHT, 0x4000 }, { SF_CHANNEL_MAP_TOP_REAR_LEFT, 0x8000 },
        { SF_CHANNEL_MAP_TOP_REAR_CENTER, 0x10000 }, { SF_CHANNEL_MAP_TOP_REAR_RIGHT, 0x20000 },
    };
    uint32_t mask = 0, last = 0;
    int c;
    size_t i;
    if (!map || channels > 18)
        return 0;
    for (c = 0; c < channels; c++) {
        uint32_t b = 0;
        for (i = 0; i < sizeof bits / sizeof bits[0]; i++)
            if (bits[i].speaker == map[c])
                b = bits[i].bit;
        if (!b || b <= last)
            return 0;
        mask |= b;
        last = b;
    }
    return mask;
}

int wavpipe_writer_open(writer *w, const char *name, int fd, const fmt_spec *spec,
                        const reader *in, long long frames)
{
    const sample_choice *want = &spec->want;
    unsigned char h[128];
    size_t hn, ds = 0;
    uint64_t data = UNKNOWN_DATA;
    uint32_t mask;
    int rf64 = 0;
    wavpipe *p;
    int sub = in->fmt.kind == FMT_SNDFILE ? in->sf_format & SF_FORMAT_SUBMASK : 0;
    int format, rate = sample_audio_rate(name, spec->rate > 0 ? spec->rate : in->rate);
    /* what -b/-e ask (WAV's 8 bits are unsigned), else the input's sample
     * format where WAV has it */
    int asked = sample_choice_sub(want, in);
    if (asked == SF_FORMAT_PCM_S8 && want->enc == ENC_ANY)
        asked = SF_FORMAT_PCM_U8;
    if (rate < 0)
        return -1;
    if (asked) {
        if (asked == SF_FORMAT_PCM_S8) {
            cli_error("%s: WAV cannot hold 8-bit signed samples (-b/-e); its 8 bits are "
                      "unsigned (-e unsigned)", name);
            return -1;
        }
        format = SF_FORMAT_WAV | asked;
    } else if (sub == SF_FORMAT_PCM_U8 || sub == SF_FORMAT_PCM_16 || sub == SF_FORMAT_PCM_24 ||
        sub == SF_FORMAT_PCM_32 || sub == SF_FORMAT_FLOAT || sub == SF_FORMAT_DOUBLE)
        format = SF_FORMAT_WAV | sub;
    else if (sub == SF_FORMAT_PCM_S8)
        format = SF_FORMAT_WAV | SF_FORMAT_PCM_U8;
    else if (in->int_bits == 16 || (in->fmt.kind == FMT_RAW && in->fmt.raw == RAW_S16))
        format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    else
        format = SF_FORMAT_WAV | (in->use_double ? SF_FORMAT_DOUBLE : SF_FORMAT_FLOAT);
    p = calloc(1, sizeof *p);
    if (!p)
        goto nomem;
    p->fd = fd;
    p->channels = in->channels;
    sample_conv_init(&p->conv, in, format);
    sample_conv_dither(&p->conv, want);
    sub = format & SF_FORMAT_SUBMASK;
    p->is_float = sub == SF_FORMAT_FLOAT || sub == SF_FORMAT_DOUBLE;
    p->bytes = sub == SF_FORMAT_DOUBLE ? 8 : sub == SF_FORMAT_FLOAT ? 4
             : sample_int_bits(format) / 8;
    p->tmp = malloc((size_t)BLOCK * (size_t)in->channels * sizeof(double));
    p->bytes_out = malloc((size_t)BLOCK * (size_t)in->channels * (size_t)p->bytes);
    if (!p->tmp || !p->bytes_out)
        goto nomem;
    if (frames >= 0) {
        uint64_t fb = (uint64_t)in->channels * (uint64_t)p->bytes;
        rf64 = (uint64_t)frames > (uint64_t)0x7FFFFFFFFFFFFFFFLL / fb ||
               wav_too_big((long long)((uint64_t)frames * fb));
        if (rf64) {
            data = (uint64_t)frames * fb;
            cli_note("%s: %.1f GiB of samples do not fit in WAV (4 GiB at most): writing RF64",
                     name, (double)data / (1 << 30));
        }
    }
    /* the header: RIFF (or RF64 with its ds64 chunk), fmt (18 bytes for
     * floats, with a fact chunk) */
    memcpy(h, rf64 ? "RF64" : "RIFF", 4);
    memcpy(h + 8, "WAVE", 4);
    hn = 12;
    if (rf64) {
        memcpy(h + 12, "ds64", 4);
        le(h + 16, 28, 4);
        ds = 20;   /* riff size, data size and sample count: filled below */
        le(h + 44, 0, 4);   /* no table of other big chunks */
        hn = 48;
    }
    mask = channel_mask(in->channel_map, in->channels);
    memcpy(h + hn, "fmt ", 4);
    le(h + hn + 4, mask ? 40 : p->is_float ? 18 : 16, 4);
    le(h + hn + 8, mask ? 0xFFFE : p->is_float ? 3 : 1, 2);
    le(h + hn + 10, (uint64_t)in->channels, 2);
    le(h + hn + 12, (uint64_t)rate, 4);
    le(h + hn + 16, (uint64_t)rate * (uint64_t)in->channels * (uint64_t)p->bytes, 4);
    le(h + hn + 20, (uint64_t)in->channels * (uint64_t)p->bytes, 2);
    le(h + hn + 22, (uint64_t)p->bytes * 8, 2);
    hn += 24;
    if (mask) {
        /* WAVE_FORMAT_EXTENSIBLE: valid bits, the speakers, and the
         * subformat GUID (PCM 1 or IEEE float 3, then KSDATAFORMAT's tail) */
        static const unsigned char tail[14] = { 0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 0x80,
                                                0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71 };
        le(h + hn, 22, 2);
        le(h + hn + 2, (uint64_t)p->bytes * 8, 2);
        le(h + hn + 4, mask, 4);
        le(h + hn + 8, p->is_float ? 3 : 1, 2);
        memcpy(h + hn + 10, tail, sizeof tail);
        hn += 24;
    }
    if (p->is_float) {
        if (!mask) {
            le(h + hn, 0, 2);
            hn += 2;
        }
        memcpy(h + hn, "fact", 4);
        le(h + hn + 4, 4, 4);
        le(h + hn + 8, rf64 ? 0xFFFFFFFFu : UNKNOWN_DATA / (uint64_t)(in->channels * p->bytes),
           4);
        hn += 12;
    }
    memcpy(h + hn, "data", 4);
    le(h + hn + 4, rf64 ? 0xFFFFFFFFu : data, 4);
    hn += 8;
    le(h + 4, rf64 ? 0xFFFFFFFFu : data + hn - 8, 4);
    if (rf64) {
        le(h + ds, data + hn - 8, 8);
        le(h + ds + 8, data, 8);
        le(h + ds + 16, (uint64_t)frames, 8);
    }
    w->name = name;
    if (p->bytes < 8)
        w->finite_max = FLT_MAX;
    w->write = wp_write;
    w->discard = wp_free;
    w->impl = p;
    if (put_all(p, name, h, hn) < 0) {
        wp_free(w);
        return -1;
    }
    return 0;
nomem:
    if (p) {
        free(p->tmp);
        free(p->bytes_out);
        free(p);
    }
    cli_error("out of memory");
    return -1;
}
