/*
 * batch.c - whole arrays in one call, over the same stream (so a batch
 * run and a streamed run give the same bytes); output-mode maps over the
 * pull renderer.
 */
#include <string.h>

#include "time_map.h"

/* An array in memory as the renderer's reader. */
typedef struct array_src {
    const char *base;
    size_t frame_bytes;
} array_src;

static int read_array(void *user, long long first, size_t count, void *frames)
{
    const array_src *a = user;
    memcpy(frames, a->base + (size_t)first * a->frame_bytes, count * a->frame_bytes);
    return 0;
}

/* An output-mode map: through the renderer, which reads out of order. */
static int render_all(const rp_map *map, int channels, rp_kernel kernel, rp_sample type,
                      const void *in, size_t n_in, void *out, size_t M)
{
    array_src a;
    rp_render *r;
    size_t got = 0;
    int rc;
    a.base = in;
    a.frame_bytes = (size_t)channels * (type == RP_SAMPLE_FLOAT ? sizeof(float) : sizeof(double));
    r = rp_render_new(map, (long long)n_in, channels, kernel, type, read_array, &a, &rc);
    if (!r)
        return rc;
    rc = rp_render_process(r, out, M, &got);
    rp_render_free(r);
    if (rc < 0)
        return rc;
    return rc == RP_END && got == M ? RP_OK : RP_ERR_INTERNAL;
}

static int retime(const rp_map *map, int channels, rp_kernel kernel, rp_sample type,
                  const void *in, size_t n_in, void *out, size_t out_capacity,
                  size_t *made)
{
    rp_stream *st;
    long long M;
    size_t used = 0, got = 0;
    int rc;
    if (made)
        *made = 0;
    if (!map || !made || (!in && n_in > 0))
        return RP_ERR_ARG;
    if (map->config.frames >= 0 && (long long)n_in != map->config.frames)
        return RP_ERR_LENGTH;
    M = rp_map_output_length(map, (long long)n_in);
    if (M < 0 || (size_t)M > out_capacity || (!out && M > 0))
        return RP_ERR_ARG;
    if (map->config.mode == RP_MODE_OUTPUT) {
        rc = render_all(map, channels, kernel, type, in, n_in, out, (size_t)M);
        if (rc == RP_OK)
            *made = (size_t)M;
        return rc;
    }
    st = rp_stream_new(map, channels, kernel, type, &rc);
    if (!st)
        return rc;
    if (type == RP_SAMPLE_FLOAT)
        rc = rp_stream_process(st, in, n_in, &used, out, (size_t)M, &got, 1);
    else
        rc = rp_stream_process_double(st, in, n_in, &used, out, (size_t)M, &got, 1);
    rp_stream_free(st);
    if (rc < 0)
        return rc;
    if (rc != RP_END || got != (size_t)M)
        return RP_ERR_INTERNAL;
    *made = got;
    return RP_OK;
}

int rp_retime(const rp_map *map, int channels, rp_kernel kernel, const float *in,
              size_t n_in, float *out, size_t out_capacity, size_t *made)
{
    return retime(map, channels, kernel, RP_SAMPLE_FLOAT, in, n_in, out, out_capacity, made);
}

int rp_retime_double(const rp_map *map, int channels, rp_kernel kernel,
                     const double *in, size_t n_in, double *out,
                     size_t out_capacity, size_t *made)
{
    return retime(map, channels, kernel, RP_SAMPLE_DOUBLE, in, n_in, out, out_capacity,
                  made);
}
