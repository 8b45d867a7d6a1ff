/*
 * simd.c - the one table of the loops' copies, the CPU's level and the
 * REPARAM_SIMD override (simd.h). A new instruction set is one row here,
 * one wrapper file per loop core (CORE_ISA.c) and its -m flags in the
 * Makefile (CONTRIBUTING.md, "A new instruction set").
 */
#include <stdlib.h>
#include <string.h>

#include "simd.h"

/* Every copy's entry points, by the wrapper files' names (RPI_ISA_NAME). */
#define RPI_SIMD_DECLARE(ISA)                                                              \
    void rpi_fast_run_##ISA(const struct rp_stream *st, struct pos_chunk *pos, void *out,   \
                            size_t cap, size_t *made);                                     \
    void rpi_fast_direct_##ISA(const struct rp_stream *st, struct pos_chunk *pos,          \
                               void *out, size_t cap, size_t *made,                        \
                               const struct src_view *v);                                  \
    void rpi_fast_widen_##ISA(double *dst, const float *src, size_t n);                    \
    double *rpi_fft_run_##ISA(size_t n, int inverse, double *re, double *im, double *wre,   \
                              double *wim, const double *tw_re, const double *tw_im,       \
                              size_t tw_n);                                                \
    void rpi_two_b_sum_##ISA(const double *cell, size_t T, double u, const double *rows,    \
                             size_t ch, double inv, double *y);                            \
    void rpi_two_b_lanes_##ISA(const double *wt, const double *const *xs, size_t n,         \
                               size_t lane0, int L, size_t ch, double *la, double *acc);
RPI_SIMD_DECLARE(plain)
void rpi_map_flat_plain(const struct rp_map *map, const struct rpi_piece *pc, long long first,
                        int n, double *p, double *h);
void rpi_map_ramp_plain(const struct rp_map *map, const struct rpi_piece *pc, long long first,
                        int n, double *p, double *h);
#if RPI_HAVE_AVX2
RPI_SIMD_DECLARE(avx2)
RPI_SIMD_DECLARE(avx512)
void rpi_map_flat_avx2(const struct rp_map *map, const struct rpi_piece *pc, long long first,
                       int n, double *p, double *h);
void rpi_map_ramp_avx2(const struct rp_map *map, const struct rpi_piece *pc, long long first,
                       int n, double *p, double *h);
#endif

/* indexed by RPI_SIMD_* */
static const rpi_simd_ops rows[] = {
    { "plain", rpi_fast_run_plain, rpi_fast_direct_plain, 0, rpi_fast_widen_plain,
      rpi_fft_run_plain, rpi_two_b_sum_plain, rpi_two_b_lanes_plain,
      rpi_map_flat_plain, rpi_map_ramp_plain },
#if RPI_HAVE_AVX2
    { "avx2", rpi_fast_run_avx2, rpi_fast_direct_avx2, 0, rpi_fast_widen_avx2,
      rpi_fft_run_avx2, rpi_two_b_sum_avx2, rpi_two_b_lanes_avx2,
      rpi_map_flat_avx2, rpi_map_ramp_avx2 },
    { "avx512", rpi_fast_run_avx512, rpi_fast_direct_avx512, 1, rpi_fast_widen_avx2,
      rpi_fft_run_avx512, rpi_two_b_sum_avx512, rpi_two_b_lanes_avx512,
      rpi_map_flat_avx2, rpi_map_ramp_avx2 },
#endif
};

#define N_ROWS (sizeof rows / sizeof rows[0])

const rpi_simd_ops *rpi_simd_row(int level)
{
    size_t i = level > 0 ? (size_t)level : 0;
    return &rows[i < N_ROWS ? i : N_ROWS - 1];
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

int rpi_simd_wanted(void)
{
    const char *e = getenv("REPARAM_SIMD");
    size_t i;
    for (i = 0; e && i < N_ROWS; i++)
        if (!strcmp(e, rows[i].name))
            return (int)i;
    return RPI_SIMD_LEVELS - 1;
}
