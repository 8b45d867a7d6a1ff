/*
 * simd.h - the instruction sets the hot loops are built for, and the one
 * table of their copies (doc/DESIGN.md, "Fast paths"), soxr's way: each
 * loop core (fast_core.h: the tent and Keys; fft_core.h: the sinc
 * kernels' first stage; map_loops_core.h: the map's positions) is compiled once per
 * instruction set from a wrapper file of a few lines, CORE_ISA.c, that
 * defines RPI_ISA and includes simd.h and its core; the Makefile gives
 * each wrapper its -m flags. simd.c detects the CPU, applies REPARAM_SIMD,
 * and holds the table: a stream and a map choose their level once, and
 * every loop they run comes from that level's row. All copies give the
 * same bytes; the tests compare them.
 *
 * The ground floor: it knows the loops' types only by name.
 */
#ifndef RPI_SIMD_H
#define RPI_SIMD_H

#include <float.h>
#include <stddef.h>

/* RPI_INLINE forces the loop bodies into each copy of the loops below. */
#if defined(__GNUC__)
#define RPI_INLINE inline __attribute__((always_inline))
#define RPI_INLINE_ATTR __attribute__((always_inline))
#define RPI_NOINLINE __attribute__((noinline))
#else
#define RPI_INLINE inline
#define RPI_INLINE_ATTR
#define RPI_NOINLINE
#endif

/* A sum in double as a float sample: a finite sum past float's range (a
 * Keys or sinc overshoot of a signal at FLT_MAX) is held at +-FLT_MAX, so
 * that finite input gives finite output; an infinity (one the input
 * carried) stays one, as does NaN. The same operations in every copy. */
static inline float rpi_to_float(double y)
{
    return (float)(y > FLT_MAX && y <= DBL_MAX ? FLT_MAX
                   : y < -FLT_MAX && y >= -DBL_MAX ? -FLT_MAX : y);
}
#define RPI_CVT_float(v) rpi_to_float(v)
#define RPI_CVT_double(v) (v)


/* x86-64 with GCC or Clang: the loops also get AVX2 and AVX-512 copies,
 * picked at run time with __builtin_cpu_supports. Elsewhere the plain copy
 * alone. */
#if defined(__x86_64__) && defined(__GNUC__)
#define RPI_HAVE_AVX2 1
#else
#define RPI_HAVE_AVX2 0
#endif

/* The levels, in order: each runs where the CPU has its instructions. */
enum { RPI_SIMD_NONE = 0, RPI_SIMD_AVX2 = 1, RPI_SIMD_AVX512 = 2, RPI_SIMD_LEVELS = 3 };

/* In a wrapper file: RPI_ISA is plain, avx2 or avx512, and RPI_ISA_NAME(f)
 * is f_plain, f_avx2 or f_avx512, the name of that copy's entry point f.
 * A wrapper of avx2 or avx512 builds its core only #if RPI_HAVE_AVX2. */
#define RPI_ISA_CAT2(a, b) a##_##b
#define RPI_ISA_CAT(a, b) RPI_ISA_CAT2(a, b)
#define RPI_ISA_NAME(f) RPI_ISA_CAT(f, RPI_ISA)

struct rp_stream;
struct rp_map;
struct pos_chunk;
struct src_view;
struct rpi_piece;

/* One level's copies of every loop. Where a level has no copy of its own
 * (AVX-512's map loops and widening; its tent and Keys loops for one or
 * two channels, where AVX-512 measured slower), its row names the copy
 * below it that serves. */
typedef struct rpi_simd_ops {
    const char *name;   /* "plain", "avx2", "avx512": REPARAM_SIMD's words */
    /* fast_core.h: the tent and Keys (fast_many: 3 channels and more) */
    void (*fast_run)(const struct rp_stream *st, struct pos_chunk *pos, void *out, size_t cap,
                     size_t *made);
    void (*fast_direct)(const struct rp_stream *st, struct pos_chunk *pos, void *out,
                        size_t cap, size_t *made, const struct src_view *v);
    int fast_many_only;  /* its tent and Keys loops take 3 channels and    */
                         /* more; fewer run the row below's                 */
    void (*widen)(double *dst, const float *src, size_t n);
    /* fft_core.h: the two stages' transform (returns the pair holding the
     * result, re or wre) */
    double *(*fft)(size_t n, int inverse, double *re, double *im, double *wre, double *wim,
                   const double *tw_re, const double *tw_im, size_t tw_n);
    /* two_b_core.h: stage B's weights and sums of one output */
    void (*two_b)(const double *cell, size_t T, double u, const double *rows, size_t ch,
                  double inv, double *y);
    /* two_b_core.h: the gathered sum over K's taps in lanes (stream_sum.c) */
    void (*lanes)(const double *wt, const double *const *xs, size_t n, size_t lane0, int L,
                  size_t ch, double *la, double *acc);
    /* map_loops_core.h: outputs first .. first + n - 1 on one flat piece or
     * one ramp */
    void (*map_flat)(const struct rp_map *map, const struct rpi_piece *pc, long long first,
                     int n, double *p, double *h);
    void (*map_ramp)(const struct rp_map *map, const struct rpi_piece *pc, long long first,
                     int n, double *p, double *h);
} rpi_simd_ops;

/* The best level the CPU has, up to `level`. */
int rpi_simd_best(int level);
/* REPARAM_SIMD=plain|avx2|avx512 caps the level (the tests run each the
 * CPU has); unset or anything else: the best there is. Read at each
 * rp_stream_new and rp_map_new, kept nowhere else. */
int rpi_simd_wanted(void);
/* The row of a level (clamped to those built). */
const rpi_simd_ops *rpi_simd_row(int level);

#endif
