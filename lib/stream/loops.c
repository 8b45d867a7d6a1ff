/*
 * loops.c - the stream's loops: the one place that picks which loop runs a
 * stream's kernel (rpi_loop_pick, for the stream and the renderer alike),
 * and the entry points into them, each call taking the copy of the
 * stream's level from simd.c's one table (simd.h): the tent and Keys loops
 * (fast_core.h); the sinc kernels' loop is their two stages'
 * (two_stage_b.c). All copies give the same bytes.
 */
#include <float.h>

#include "time_map.h"
#include "kernel.h"
#include "stream_impl.h"

/* The row of the stream's level; where that row's tent and Keys loops take
 * 3 channels and more only, one and two take the row below. */
static const rpi_simd_ops *row_for(const rp_stream *st, int tent_or_keys)
{
    const rpi_simd_ops *row = rpi_simd_row(st->simd);
    if (tent_or_keys && row->fast_many_only && st->ch <= 2)
        row = rpi_simd_row(st->simd - 1);
    return row;
}

void rpi_fast_run(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    row_for(st, 1)->fast_run(st, pos, out, cap, made);
}

void rpi_fast_direct(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                     size_t *made, const src_view *v)
{
    row_for(st, 1)->fast_direct(st, pos, out, cap, made, v);
}

void rpi_widen(const rp_stream *st, double *dst, const float *src, size_t n)
{
    row_for(st, 1)->widen(dst, src, n);
}

void rpi_take_doubles(double *dst, const double *src, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double x = src[i];
        /* NaN fails both tests, an infinity the second */
        if (x > RPI_DOUBLE_HELD && x <= DBL_MAX)
            x = RPI_DOUBLE_HELD;
        else if (x < -RPI_DOUBLE_HELD && x >= -DBL_MAX)
            x = -RPI_DOUBLE_HELD;
        dst[i] = x;
    }
}

rpi_loop rpi_loop_pick(const rp_stream *st, int renderer)
{
    const kernel *k = &st->kern;
    if (st->no_fast)
        return NULL;
    if (st->two)
        return rpi_two_run;
    if (!renderer && (k->d->family == RPI_FAMILY_TENT || k->d->family == RPI_FAMILY_KEYS))
        return rpi_fast_run;
    return NULL;
}

int rpi_loop_reads_floats(const rp_stream *st)
{
    return rpi_loop_pick(st, 0) == rpi_fast_run;
}

int rpi_stream_use_simd(rp_stream *st, int level)
{
    return st->simd = rpi_simd_best(level);
}

