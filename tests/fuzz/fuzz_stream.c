/*
 * fuzz_stream.c - libFuzzer target: the first bytes choose the channel
 * count, kernel, input length and two block schedules, the rest is a
 * velocity file. Whenever the map loads, the stream must give the same
 * bytes for both schedules and exactly rp_map_output_length() frames; and
 * the same again in one whole block (which reads the input in place), with
 * the plain copy of the fast loops and with the CPU's best.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "reparam.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* seed 0: the whole input and output in one call each */
static size_t run(const rp_map *map, int ch, rp_kernel k, const float *x, size_t n, float *y,
                  size_t cap, unsigned seed, int simd)
{
    int err, rc = RP_OK, idle = 0;
    rp_stream *st = rp_stream_new(map, ch, k, RP_SAMPLE_FLOAT, &err);
    size_t pos = 0, made = 0;
    if (!st)
        abort();
    rpi_stream_use_simd(st, simd);
    while (rc != RP_END) {
        size_t u = 0, m = 0, nin = n, nout = cap;
        if (seed) {
            seed = seed * 1103515245u + 12345u;
            nin = 1 + (seed >> 16) % 97;
            nout = 1 + (seed >> 8) % 61;
        }
        if (nin > n - pos)
            nin = n - pos;
        if (nout > cap - made)
            nout = cap - made;
        rc = rp_stream_process(st, x + pos * (size_t)ch, nin, &u, y + made * (size_t)ch, nout,
                               &m, pos + nin == n);
        if (rc < 0)
            abort();
        pos += u;
        made += m;
        idle = (u == 0 && m == 0) ? idle + 1 : 0;
        if (idle > 3)
            abort(); /* no progress */
    }
    rp_stream_free(st);
    return made;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rp_map_config cfg;
    rp_map *map;
    char *text;
    int err, ch;
    rp_kernel kern;
    size_t n, M, i;
    float *x, *a, *b;
    if (size < 4)
        return 0;
    ch = 1 + data[0] % 4 + (data[0] & 0x80 ? 60 : 0); /* 1-4, or 61-64 */
    kern = data[1] & 1 ? RP_KERNEL_CUBIC : RP_KERNEL_LINEAR;
    n = (size_t)data[2] * 8 + data[3] % 8;
    text = malloc(size - 3);
    memcpy(text, data + 4, size - 4);
    text[size - 4] = '\0';
    rp_map_config_init(&cfg);
    cfg.rate = 100;
    cfg.frames = (long long)n;
    map = rp_map_new(&cfg, &err);
    if (!map || rp_map_load_string(map, text, "fuzz") != RP_OK) {
        rp_map_free(map);
        free(text);
        return 0;
    }
    M = (size_t)rp_map_output_length(map, (long long)n);
    if (M > 100000) { /* deep slow motion of a long input: too slow to fuzz */
        rp_map_free(map);
        free(text);
        return 0;
    }
    x = malloc((n ? n : 1) * (size_t)ch * sizeof *x);
    a = malloc((M + 1) * (size_t)ch * sizeof *a);
    b = malloc((M + 1) * (size_t)ch * sizeof *b);
    for (i = 0; i < n * (size_t)ch; i++)
        x[i] = (float)((i * 2654435761u) % 2001) / 1000.0f - 1.0f;
    if (run(map, ch, kern, x, n, a, M + 1, data[1] | 1u, RPI_SIMD_AVX512) != M ||
        run(map, ch, kern, x, n, b, M + 1, data[2] * 7u + 1, RPI_SIMD_AVX512) != M ||
        memcmp(a, b, M * (size_t)ch * sizeof *a) != 0)
        abort();
    if (run(map, ch, kern, x, n, b, M + 1, 0, RPI_SIMD_NONE) != M ||
        memcmp(a, b, M * (size_t)ch * sizeof *a) != 0)
        abort();
    if (run(map, ch, kern, x, n, b, M + 1, 0, RPI_SIMD_AVX512) != M ||
        memcmp(a, b, M * (size_t)ch * sizeof *a) != 0)
        abort();
    free(x);
    free(a);
    free(b);
    rp_map_free(map);
    free(text);
    return 0;
}
