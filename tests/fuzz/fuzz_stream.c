/*
 * fuzz_stream.c - libFuzzer target: the first bytes choose the channel
 * count, kernel, input length and two block schedules, the rest is a
 * velocity file. Whenever the map loads, the stream must give the same
 * bytes for both schedules and exactly rp_map_output_length() frames; and
 * the same again in one whole block (which reads the input in place), with
 * the plain copy of the fast loops and with the CPU's best; and the pull
 * renderer the same bytes as the stream. Two bits choose the smooth curve
 * and output mode (whose maps only the renderer takes: in any blocks, and
 * as rp_retime gives them).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "time_map.h"
#include "stream_impl.h"
#include "reparam.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* seed 0: the whole input and output in one call each */
static size_t run(const rp_map *map, int ch, rp_kernel k, const float *x, size_t n, float *y,
                  size_t cap, unsigned seed, int simd)
{
    int err, rc = RP_OK, idle = 0;
    rp_stream *st = rp_stream_new(map, ch, k, RP_SAMPLE_FLOAT, &err);
    size_t pos = 0, made = 0;
    int eoi = 0;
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
        /* end of input, once said, stays said, with all the rest of it
         * (include/reparam.h: 0 after 1 is RP_ERR_STATE) */
        if (nin > n - pos || eoi)
            nin = n - pos;
        eoi = pos + nin == n;
        if (nout > cap - made)
            nout = cap - made;
        rc = rp_stream_process(st, x + pos * (size_t)ch, nin, &u, y + made * (size_t)ch, nout,
                               &m, eoi);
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

/* The renderer's reader over the array; it may only be asked for frames
 * inside it. */
typedef struct array {
    const float *x;
    size_t n;
    int ch;
} array;

static int read_array(void *user, long long first, size_t count, void *frames)
{
    const array *a = user;
    if (first < 0 || (size_t)first + count > a->n)
        abort();
    memcpy(frames, a->x + (size_t)first * (size_t)a->ch, count * (size_t)a->ch * sizeof(float));
    return 0;
}

/* The pull renderer in output blocks from `seed` (0: one call). */
static size_t render(const rp_map *map, int ch, rp_kernel k, const float *x, size_t n, float *y,
                     size_t cap, unsigned seed)
{
    array src;
    int err, rc = RP_OK;
    size_t made = 0;
    rp_render *r;
    src.x = x;
    src.n = n;
    src.ch = ch;
    r = rp_render_new(map, (long long)n, ch, k, RP_SAMPLE_FLOAT, read_array, &src, &err);
    if (!r)
        abort();
    while (rc == RP_OK) {
        size_t m = 0, want = cap - made;
        if (seed) {
            seed = seed * 1103515245u + 12345u;
            want = 1 + (seed >> 8) % 61;
            if (want > cap - made)
                want = cap - made;
        }
        rc = rp_render_process(r, y + made * (size_t)ch, want, &m);
        if (rc < 0 || (m == 0 && rc != RP_END))
            abort();
        made += m;
    }
    rp_render_free(r);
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
    /* the short kernels (the sinc kernels' tables make each run slow);
     * Lanczos-3 runs the generic path alone */
    kern = data[1] & 1 ? RP_KERNEL_CUBIC : data[1] & 2 ? RP_KERNEL_LANCZOS3 : RP_KERNEL_LINEAR;
    n = (size_t)data[2] * 8 + data[3] % 8;
    text = malloc(size - 3);
    memcpy(text, data + 4, size - 4);
    text[size - 4] = '\0';
    rp_map_config_init(&cfg);
    cfg.rate = 100;
    cfg.frames = (long long)n;
    /* bit 1: the smooth curve; bit 2: output mode (freeze, reverse) */
    cfg.curve = data[1] & 2 ? RP_CURVE_SMOOTH : RP_CURVE_LINEAR;
    cfg.mode = data[1] & 4 ? RP_MODE_OUTPUT : RP_MODE_SOURCE;
    map = rp_map_new(&cfg, &err);
    if (!map || rp_map_load_string(map, text, "fuzz") != RP_OK) {
        rp_map_free(map);
        free(text);
        return 0;
    }
    M = (size_t)rp_map_output_length(map, (long long)n);
    /* deep slow motion of a long input, or output mode's fast back and
     * forth (every output a kernel h wide, however short the input):
     * correct but too slow to fuzz */
    if (M > 100000 || (cfg.mode == RP_MODE_OUTPUT && (double)M * (map->h_max + 1) > 2e6)) {
        rp_map_free(map);
        free(text);
        return 0;
    }
    x = malloc((n ? n : 1) * (size_t)ch * sizeof *x);
    a = malloc((M + 1) * (size_t)ch * sizeof *a);
    b = malloc((M + 1) * (size_t)ch * sizeof *b);
    for (i = 0; i < n * (size_t)ch; i++)
        x[i] = (float)((i * 2654435761u) % 2001) / 1000.0f - 1.0f;
    if (cfg.mode == RP_MODE_OUTPUT) {
        /* the renderer: the same bytes in any blocks, and rp_retime's */
        size_t made;
        if (render(map, ch, kern, x, n, a, M + 1, 0) != M ||
            render(map, ch, kern, x, n, b, M + 1, data[2] * 7u + 1) != M ||
            memcmp(a, b, M * (size_t)ch * sizeof *a) != 0 ||
            rp_retime(map, ch, kern, x, n, b, M + 1, &made) != RP_OK || made != M ||
            memcmp(a, b, M * (size_t)ch * sizeof *a) != 0)
            abort();
        goto done;
    }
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
    /* and the renderer gives the stream's bytes */
    if (render(map, ch, kern, x, n, b, M + 1, data[2] * 5u + 3) != M ||
        memcmp(a, b, M * (size_t)ch * sizeof *a) != 0)
        abort();
done:
    free(x);
    free(a);
    free(b);
    rp_map_free(map);
    free(text);
    return 0;
}
