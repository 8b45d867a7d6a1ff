/*
 * batch.c - whole arrays in one call, over the same stream (so a batch
 * run and a streamed run give the same bytes).
 */
#include "internal.h"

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
