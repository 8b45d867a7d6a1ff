/*
 * sample.c - see sample.h.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <sndfile.h>

#include "sample.h"

int sample_int_bits(int f)
{
    switch (f & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8:
        return 8;
    case SF_FORMAT_PCM_16:
        return 16;
    case SF_FORMAT_PCM_24:
        return 24;
    case SF_FORMAT_PCM_32:
        return 32;
    default:
        return 0;
    }
}

int sample_bytes(int f)
{
    switch (f & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_DOUBLE:
        return 8;
    case SF_FORMAT_FLOAT:
        return 4;
    default:
        return sample_int_bits(f) / 8;
    }
}

/* A RIFF chunk size is 32 bits: the data chunk, and the whole file less
 * 8 bytes, must stay below 2^32. 4 KiB is room for any header we write. */
int wav_too_big(long long bytes)
{
    return bytes > 0xFFFFFFFFLL - 4096;
}

int sample_wants_double(int f)
{
    int sub = f & SF_FORMAT_SUBMASK;
    return sub == SF_FORMAT_DOUBLE || sub == SF_FORMAT_PCM_32;
}

void sample_conv_init(sample_conv *c, const reader *in, int out_format)
{
    double in_full = in->int_bits ? ldexp(1.0, in->int_bits - 1) : 1.0, out_full;
    c->dither = 0;
    c->in_double = in->use_double;
    c->in_size = in->use_double ? sizeof(double) : sizeof(float);
    c->channels = in->channels;
    if (!out_format) {
        c->out_double = in->use_double;
        c->out_int_bits = 0;
        c->factor = 1.0;
        return;
    }
    c->out_int_bits = sample_int_bits(out_format);
    c->out_double = in->use_double || sample_wants_double(out_format);
    out_full = c->out_int_bits ? ldexp(1.0, c->out_int_bits - 1) : 1.0;
    c->factor = out_full / in_full;
}

void sample_conv_dither(sample_conv *c, const sample_choice *want)
{
    c->dither = !want->no_dither && c->out_int_bits > 0 && c->out_int_bits <= 16;
}

/* TPDF noise in (-1, 1) output steps for sample i of the output (frame x
 * channels + channel): the sum of two uniforms from a hash of i
 * (splitmix64's finalizer), so that it depends on the sample's place
 * alone: the same bytes for any block size, -j, and --range pieces. */
static inline double tpdf(unsigned long long i)
{
    unsigned long long z = (i + 1) * 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 32) * 0x1p-32 + (double)(z & 0xFFFFFFFFULL) * 0x1p-32 - 1.0;
}

/* nearbyint(x) in the default rounding (to nearest, ties to even), inline:
 * below 2^51 adding and taking away 1.5 * 2^52 leaves the integer nearest
 * (the same one, its sign kept for a zero); above, x is whole already or
 * libm says. The same values as nearbyint, without a call a sample. */
static inline double round_even(double x)
{
    if (fabs(x) < 0x1p51)
        return copysign((x + 0x1.8p52) - 0x1.8p52, x);
    return nearbyint(x);
}

/* One sample to the output's grid of `bits` (already scaled): dithered
 * unless it is on it, rounded, clipped into [lo, hi] (counted). */
static inline double to_grid(double x, int dither, unsigned long long at, double lo,
                             double hi, long long *clip)
{
    double r = round_even(x);
    if (dither && x != r)
        r = round_even(x + tpdf(at));
    if (r > hi) {
        r = hi;
        (*clip)++;
    } else if (r < lo) {
        r = lo;
        (*clip)++;
    }
    return r;
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define HAVE_GRID4 1
/* The float-to-grid loop four samples at a time with AVX2 where the CPU
 * has it: the scalar loop's operations lane by lane (the hash in 32-bit
 * pieces, the rounding, the dither's test and the clip), so the same
 * values; a block of four with a sample past 2^51 goes the scalar way. */
__attribute__((target("avx2"))) static __m256i mul64(__m256i a, __m256i b)
{
    /* the low 64 bits of a * b: lo lo + ((lo hi + hi lo) << 32) */
    __m256i ah = _mm256_srli_epi64(a, 32), bh = _mm256_srli_epi64(b, 32);
    __m256i cross = _mm256_add_epi64(_mm256_mul_epu32(a, bh), _mm256_mul_epu32(ah, b));
    return _mm256_add_epi64(_mm256_mul_epu32(a, b), _mm256_slli_epi64(cross, 32));
}

/* A 32-bit unsigned part of each lane as doubles, exactly: through the
 * signed range and back. */
__attribute__((target("avx2"))) static __m256d u32_to_pd(__m256i v)
{
    const __m256i shuffle = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
    __m128i lo = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(v, shuffle));
    lo = _mm_xor_si128(lo, _mm_set1_epi32((int)0x80000000u));
    return _mm256_add_pd(_mm256_cvtepi32_pd(lo), _mm256_set1_pd(2147483648.0));
}

__attribute__((target("avx2"))) static __m256d tpdf4(unsigned long long i)
{
    __m256i z = _mm256_add_epi64(_mm256_set1_epi64x((long long)i),
                                 _mm256_setr_epi64x(1, 2, 3, 4));
    __m256d hi, lo;
    z = mul64(z, _mm256_set1_epi64x((long long)0x9E3779B97F4A7C15ULL));
    z = mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)),
              _mm256_set1_epi64x((long long)0xBF58476D1CE4E5B9ULL));
    z = mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)),
              _mm256_set1_epi64x((long long)0x94D049BB133111EBULL));
    z = _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
    hi = u32_to_pd(_mm256_srli_epi64(z, 32));
    lo = u32_to_pd(_mm256_and_si256(z, _mm256_set1_epi64x(0xFFFFFFFFLL)));
    return _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(hi, _mm256_set1_pd(0x1p-32)),
                                       _mm256_mul_pd(lo, _mm256_set1_pd(0x1p-32))),
                         _mm256_set1_pd(1.0));
}

__attribute__((target("avx2"))) static __m256d round4(__m256d x)
{
    const __m256d C = _mm256_set1_pd(0x1.8p52), sign = _mm256_set1_pd(-0.0);
    __m256d r = _mm256_sub_pd(_mm256_add_pd(x, C), C);
    return _mm256_or_pd(_mm256_andnot_pd(sign, r), _mm256_and_pd(sign, x));
}

/* Samples i .. count - 1 in fours; returns where it stopped. */
__attribute__((target("avx2"))) static size_t grid4(const float *in, float *out, size_t count,
                                                     double f, int dither,
                                                     unsigned long long at, double lo,
                                                     double hi, long long *clip)
{
    const __m256d vf = _mm256_set1_pd(f), vlo = _mm256_set1_pd(lo), vhi = _mm256_set1_pd(hi);
    const __m256d big = _mm256_set1_pd(0x1p51), absm = _mm256_castsi256_pd(
                                                    _mm256_set1_epi64x(0x7FFFFFFFFFFFFFFFLL));
    size_t i;
    long long n = 0;
    for (i = 0; i + 4 <= count; i += 4) {
        __m256d x = _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(in + i)), vf), r, m;
        if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_and_pd(x, absm), big, _CMP_LT_OQ)) != 15)
            break;
        r = round4(x);
        if (dither) {
            __m256d xd = _mm256_add_pd(x, tpdf4(at + i)), rd;
            if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_and_pd(xd, absm), big, _CMP_LT_OQ)) !=
                15)
                break;
            rd = round4(xd);
            /* dithered where x is off the grid (x != r: unordered too) */
            m = _mm256_cmp_pd(x, r, _CMP_NEQ_UQ);
            r = _mm256_blendv_pd(r, rd, m);
        }
        m = _mm256_cmp_pd(r, vhi, _CMP_GT_OQ);
        n += __builtin_popcount((unsigned)_mm256_movemask_pd(m));
        r = _mm256_blendv_pd(r, vhi, m);
        m = _mm256_cmp_pd(r, vlo, _CMP_LT_OQ);
        n += __builtin_popcount((unsigned)_mm256_movemask_pd(m));
        r = _mm256_blendv_pd(r, vlo, m);
        _mm_storeu_ps(out + i, _mm256_cvtpd_ps(r));
    }
    *clip += n;
    return i;
}
#endif

const void *sample_convert(const sample_conv *c, const void *buf, long n, void *tmp,
                           long long *clipped, long long frame)
{
    unsigned long long at = (unsigned long long)frame * (unsigned long long)c->channels;
    size_t i, count = (size_t)n * (size_t)c->channels;
    double hi, lo;
    long long clip = 0;
    if (c->factor == 1.0 && !c->out_int_bits && c->out_double == c->in_double)
        return buf;
    hi = c->out_int_bits ? ldexp(1.0, c->out_int_bits - 1) - 1.0 : INFINITY;
    lo = c->out_int_bits ? -ldexp(1.0, c->out_int_bits - 1) : -INFINITY;
    /* round here: libsndfile's own rounding of unnormalized values
     * differs between subtypes. A sample already on the output's grid is
     * not dithered: a run that changes nothing (v = 1, linear) stays bit
     * for bit, and digital silence stays silent. The common case, floats to
     * a grid as floats, in a loop of its own */
    if (!c->in_double && !c->out_double && c->out_int_bits) {
        const float *in = buf;
        float *out = tmp;
        const double f = c->factor;
        const int dither = c->dither;
        i = 0;
#ifdef HAVE_GRID4
        if (__builtin_cpu_supports("avx2"))
            i = grid4(in, out, count, f, dither, at, lo, hi, &clip);
#endif
        if (dither)
            for (; i < count; i++)
                out[i] = (float)to_grid((double)in[i] * f, 1, at + i, lo, hi, &clip);
        else
            for (; i < count; i++)
                out[i] = (float)to_grid((double)in[i] * f, 0, at + i, lo, hi, &clip);
        *clipped += clip;
        return tmp;
    }
    for (i = 0; i < count; i++) {
        double x = c->in_double ? ((const double *)buf)[i] : ((const float *)buf)[i];
        x *= c->factor;
        if (c->out_int_bits)
            x = to_grid(x, c->dither, at + i, lo, hi, &clip);
        if (c->out_double)
            ((double *)tmp)[i] = x;
        else
            ((float *)tmp)[i] = (float)x;
    }
    *clipped += clip;
    return tmp;
}

int sample_choice_sub(const sample_choice *want, const reader *in)
{
    int bits = want->bits;
    if (!bits && want->enc == ENC_ANY)
        return 0;
    if (want->enc == ENC_FLOAT)
        return bits == 64 ? SF_FORMAT_DOUBLE : SF_FORMAT_FLOAT;  /* -b checked: 32 or 64 */
    if (want->enc == ENC_UNSIGNED)
        return SF_FORMAT_PCM_U8;                                  /* -b checked: 8 */
    if (!bits)   /* -e signed alone: the input's depth, 24 from floats */
        bits = in->int_bits >= 16 ? in->int_bits : 24;
    switch (bits) {
    case 8:
        return SF_FORMAT_PCM_S8;
    case 16:
        return SF_FORMAT_PCM_16;
    case 24:
        return SF_FORMAT_PCM_24;
    case 32:
        /* -b 32 alone keeps floats float, as sox does */
        return want->enc == ENC_ANY && !in->int_bits ? SF_FORMAT_FLOAT : SF_FORMAT_PCM_32;
    default:
        return SF_FORMAT_DOUBLE;                                  /* -b 64 */
    }
}

const char *sample_sub_name(int sub)
{
    switch (sub & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8:
        return "8-bit signed";
    case SF_FORMAT_PCM_U8:
        return "8-bit unsigned";
    case SF_FORMAT_PCM_16:
        return "16-bit signed";
    case SF_FORMAT_PCM_24:
        return "24-bit signed";
    case SF_FORMAT_PCM_32:
        return "32-bit signed";
    case SF_FORMAT_FLOAT:
        return "32-bit float";
    case SF_FORMAT_DOUBLE:
        return "64-bit float";
    default:
        return "these";
    }
}

void text_number_fits(char *s, size_t size, double v)
{
    if (fabs(v) > 1e308 && !isfinite(strtod(s, NULL)))
        snprintf(s, size, "%.17g", v);
}

int sample_check_finite(const reader *r, const void *buf, long n, long long first_frame)
{
    size_t i, count = (size_t)n * (size_t)r->channels;
    for (i = 0; i < count; i++) {
        double x = r->use_double ? ((const double *)buf)[i] : (double)((const float *)buf)[i];
        if (!isfinite(x)) {
            cli_error("%s: frame %lld (from 0), channel %d: %s is not a sample", r->name, first_frame + (long long)(i / (size_t)r->channels),
                      (int)(i % (size_t)r->channels) + 1, isnan(x) ? "NaN" : "an infinity");
            return -1;
        }
    }
    return 0;
}

int sample_audio_rate(const char *name, double rate)
{
    if (!(rate > 0)) {
        cli_error("%s: audio output needs a sample rate: give --rate", name);
        return -1;
    }
    if (rate < 0.5 || rate >= 2147483647.5) {
        cli_error("%s: a rate of %g Hz: audio files hold whole rates from 1 to 2147483647 Hz",
                  name, rate);
        return -1;
    }
    /* a header holds a whole rate: one that is not would play at another
     * speed than it was made for (1.5 Hz written as 2) */
    if (fabs(rate - (double)lround(rate)) > 1e-9 * rate) {
        cli_error("%s: a rate of %.10g Hz: audio files hold whole rates (give --out-rate a "
                  "whole number of Hz, such as %ld)", name, rate, lround(rate));
        return -1;
    }
    return (int)lround(rate);
}
