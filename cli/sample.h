/*
 * sample.h - sample scales and conversions between a reader and a
 * writer: integer PCM travels as its integer values, floats as they are;
 * the writer rescales to its own depth and clips, counting what it clips.
 */
#ifndef RPI_CLI_SAMPLE_H
#define RPI_CLI_SAMPLE_H

#include <stddef.h>

#include "cli.h"

/* 8, 16, 24 or 32 for integer PCM subtypes of libsndfile, else 0. */
int sample_int_bits(int sf_format);
/* Whether float would lose precision: double and 32-bit PCM. */
int sample_wants_double(int sf_format);

typedef struct sample_conv {
    int in_double;
    size_t in_size;       /* bytes of one input sample                  */
    int channels;
    int out_double;
    int out_int_bits;     /* clip to this integer range, 0 for none     */
    double factor;        /* output value per input value               */
    int dither;           /* TPDF dither before rounding (<= 16 bits)   */
} sample_conv;

/* For a writer of libsndfile format `out_format` (0: the same scale and
 * type as the reader, no clipping). */
void sample_conv_init(sample_conv *c, const reader *in, int out_format);

/* Dither on for a conversion to 16 bits or fewer, unless --no-dither
 * (doc/DESIGN.md, "Output samples"). */
void sample_conv_dither(sample_conv *c, const sample_choice *want);

/* Convert n frames of buf, the first of them output frame `frame`, for
 * the writer: returns buf itself when nothing changes, else tmp (which
 * holds n frames of doubles). Adds the samples clipped to *clipped. */
const void *sample_convert(const sample_conv *c, const void *buf, long n, void *tmp,
                           long long *clipped, long long frame);

/* The libsndfile subtype -b and -e ask for (0: they ask nothing), before
 * a format is checked for it: an 8-bit choice without -e is signed, and
 * the caller tries unsigned where the format holds only that (WAV). */
int sample_choice_sub(const sample_choice *want, const reader *in);
/* "16-bit signed" for a subtype, in a message. */
const char *sample_sub_name(int sub);

/* The whole rate in Hz an audio file of `name` is written with: rate
 * rounded, refused (with the limits) where audio files cannot hold it.
 * The rate, or -1 after a message. */
int sample_audio_rate(const char *name, double rate);

/* Refuse a block with a NaN or an infinity, naming the frame (first_frame
 * is the block's first) and the channel, 1-based. 0, or -1 after a
 * message. */
int sample_check_finite(const reader *r, const void *buf, long n, long long first_frame);

#endif
