/*
 * fast.c - which copy of the tent and Keys loops a stream runs: the table
 * of copies, one per instruction set (fast_plain.c, fast_avx2.c,
 * fast_avx512.c, each the core fast_core.h compiled with its flags), and
 * the choice of a stream's (and a map's) copy. All copies give the same
 * bytes.
 */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "kernel.h"
#include "stream_impl.h"

typedef struct fast_copy {
    void (*run)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made);
    void (*direct)(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made,
                   const src_view *v);
    void (*widen)(double *restrict dst, const float *restrict src, size_t n);
} fast_copy;

#define FAST_DECLARE(ISA)                                                               \
    void rpi_fast_run_##ISA(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,  \
                            size_t *made);                                              \
    void rpi_fast_direct_##ISA(const rp_stream *st, pos_chunk *pos, void *out,         \
                               size_t cap, size_t *made, const src_view *v);            \
    void rpi_fast_widen_##ISA(double *restrict dst, const float *restrict src, size_t n);
FAST_DECLARE(plain)
#if RPI_HAVE_AVX2
FAST_DECLARE(avx2)
FAST_DECLARE(avx512)
#endif

/* indexed by RPI_SIMD_*; the AVX-512 copy has the loops of 3 channels and
 * more, and widens as the AVX2 one does */
static const fast_copy copies[] = {
    { rpi_fast_run_plain, rpi_fast_direct_plain, rpi_fast_widen_plain },
#if RPI_HAVE_AVX2
    { rpi_fast_run_avx2, rpi_fast_direct_avx2, rpi_fast_widen_avx2 },
    { rpi_fast_run_avx512, rpi_fast_direct_avx512, rpi_fast_widen_avx2 },
#endif
};

static const fast_copy *copy_for(const rp_stream *st)
{
    size_t level = (size_t)st->simd;
    if (level >= sizeof copies / sizeof copies[0])
        level = 0;
    if (level == RPI_SIMD_AVX512 && st->ch <= 2)
        level = RPI_SIMD_AVX2;
    return &copies[level];
}

void rpi_fast_run(const rp_stream *st, pos_chunk *pos, void *out, size_t cap, size_t *made)
{
    copy_for(st)->run(st, pos, out, cap, made);
}

void rpi_fast_direct(const rp_stream *st, pos_chunk *pos, void *out, size_t cap,
                     size_t *made, const src_view *v)
{
    copy_for(st)->direct(st, pos, out, cap, made, v);
}

void rpi_widen(const rp_stream *st, double *dst, const float *src, size_t n)
{
    copy_for(st)->widen(dst, src, n);
}

int rpi_simd_best(int level)
{
#if RPI_HAVE_AVX2
    if (level >= RPI_SIMD_AVX512 && __builtin_cpu_supports("avx512f"))
        return RPI_SIMD_AVX512;
    if (level >= RPI_SIMD_AVX2 && __builtin_cpu_supports("avx2"))
        return RPI_SIMD_AVX2;
#else
    (void)level;
#endif
    return RPI_SIMD_NONE;
}

/* REPARAM_SIMD=plain|avx2|avx512 caps the copy of the loops (the tests run
 * each the CPU has); unset or anything else: the best there is. Read at
 * each rp_stream_new and rp_map_new, kept nowhere else. */
int rpi_simd_wanted(void)
{
    const char *e = getenv("REPARAM_SIMD");
    if (e && !strcmp(e, "plain"))
        return RPI_SIMD_NONE;
    if (e && !strcmp(e, "avx2"))
        return RPI_SIMD_AVX2;
    return RPI_SIMD_AVX512;
}

int rpi_stream_use_simd(rp_stream *st, int level)
{
    return st->simd = rpi_simd_best(level);
}

int rpi_map_use_simd(rp_map *map, int level)
{
    return map->simd = rpi_simd_best(level);
}
