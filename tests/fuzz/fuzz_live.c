/*
 * fuzz_live.c - libFuzzer target: the live stream (rp_live). The first
 * bytes choose the channels, kernel, latency and maximum lag; the rest is
 * a program of control events (speed, ramp, LFO, tape) between blocks of
 * input. Run twice, once in the program's blocks and once frame by frame
 * with the events at the same frames, the two outputs must have the same
 * bytes, every sample must be finite (the input is), and the head must
 * stay within the buffer's ends.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "reparam.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_FRAMES 4096

static const rp_kernel kernels[] = { RP_KERNEL_LINEAR, RP_KERNEL_CUBIC, RP_KERNEL_LANCZOS3,
                                     RP_KERNEL_SINC, RP_KERNEL_SINC_BEST };

/* Run the program; step 0: in its blocks, else frame by frame. */
static size_t play(const uint8_t *p, size_t n, int ch, rp_kernel k, long long lat,
                   long long lag, const float *x, float *y, int by_frame)
{
    int err;
    rp_live *L = rp_live_new(ch, k, 48000, lat, lag, &err);
    size_t at = 0, i;
    if (!L)
        abort();
    for (i = 0; i + 3 <= n && at < MAX_FRAMES; i += 3) {
        unsigned op = p[i] & 3, a = p[i + 1], b = p[i + 2];
        size_t blk = 1 + (size_t)(p[i] >> 2) * 7, j;
        if (op == 0 && rp_live_set_speed(L, ((double)a - 128.0) / 32.0, (long long)b * 13) != RP_OK)
            abort();
        if (op == 1 && rp_live_set_lfo(L, (double)a / 10.0, (double)b / 1024.0, (rp_lfo_shape)(a & 1)) != RP_OK)
            abort();
        if (op == 2)
            rp_live_set_tape(L, a & 1);
        if (at + blk > MAX_FRAMES)
            blk = MAX_FRAMES - at;
        for (j = 0; j < (by_frame ? blk : 1); j++) {
            size_t m = by_frame ? 1 : blk;
            long long f;
            double frac;
            if (rp_live_process(L, x + (at + j * m) * (size_t)ch, y + (at + j * m) * (size_t)ch,
                                m) != RP_OK)
                abort();
            if (rp_live_head(L, &f, &frac) != RP_OK || !(frac >= 0.0 && frac < 1.0))
                abort();
        }
        at += blk;
    }
    rp_live_free(L);
    return at;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int ch;
    rp_kernel k;
    long long lat, lag;
    size_t n, i, a, b;
    float *x, *y0, *y1;
    if (size < 4)
        return 0;
    ch = 1 + data[0] % 3;
    k = kernels[data[1] % 5];
    lat = data[2] * 4;
    lag = lat + data[3] * 16;
    x = malloc((size_t)MAX_FRAMES * (size_t)ch * sizeof *x);
    y0 = calloc((size_t)MAX_FRAMES * (size_t)ch, sizeof *y0);
    y1 = calloc((size_t)MAX_FRAMES * (size_t)ch, sizeof *y1);
    if (!x || !y0 || !y1)
        abort();
    for (i = 0; i < (size_t)MAX_FRAMES * (size_t)ch; i++)
        x[i] = (float)sin(0.001 * (double)(i * i % 100003));
    a = play(data + 4, size - 4, ch, k, lat, lag, x, y0, 0);
    b = play(data + 4, size - 4, ch, k, lat, lag, x, y1, 1);
    if (a != b || memcmp(y0, y1, a * (size_t)ch * sizeof *y0) != 0)
        abort();
    for (n = 0; n < a * (size_t)ch; n++)
        if (!isfinite(y0[n]))
            abort();
    free(x);
    free(y0);
    free(y1);
    return 0;
}
