/*
 * kernel.h - the resampling kernels (doc/DESIGN.md, "Kernels").
 *
 * A kernel is a descriptor: its name, its support S (half-width in units
 * of w), how its gathered sum is ordered (lanes), a scalar weight K(x), and
 * the tables it builds for one stream. K is evaluated at x = (i - p) / w
 * with w = max(1, h): the kernel widens where the signal is compressed.
 * The stream's generic path uses only the descriptor and is the reference
 * every kernel runs on; the fast loops are specializations of it that give
 * the same bytes (tested). The tent and Keys are also inline functions
 * here, for the fast loops of loops.c.
 */
#ifndef RPI_KERNEL_H
#define RPI_KERNEL_H

#include <math.h>
#include <stddef.h>
#include "reparam.h"

typedef struct kernel kernel;

/* A kernel made in two stages (doc/DESIGN.md, "Two stages"; the sinc
 * kernels): stage A, a low-pass at the output's Nyquist (the input's at
 * w <= 1) oversampling the input 2x, or decimating it for wider outputs,
 * and stage B, a short interpolator that is never stretched. */
typedef struct rpi_two_design {
    double a_db;        /* stage A's attenuation                          */
    double a_pass;      /* its passband edge, a fraction of the output's  */
                        /* Nyquist (the stopband starts at it)           */
    int b_half;         /* stage B: 2 b_half taps, in samples of z        */
    double b_cutoff;    /* its cutoff, cycles a sample of z               */
    double b_db;        /* its attenuation                                */
    int b_sub_shift;    /* its table: 2^b_sub_shift cells a sample        */
    double w_max;       /* the widest output the two stages make; wider   */
                        /* outputs are the sum over K                     */
} rpi_two_design;

#define KERNEL_MAX_LANES 16

/* What the loops know of a kernel beyond its weight function: the tent and
 * Keys have inline weights (and closed forms at w = 1) that the fast loops
 * and kernel_weight use; any other kernel goes through its descriptor. */
typedef enum {
    RPI_FAMILY_TENT,
    RPI_FAMILY_KEYS,
    RPI_FAMILY_TABLE    /* K through `weight` (a table, or a formula)        */
} rpi_family;

/* The one place a kernel is described: everything else (the stream, the
 * fast loops, the CLI's -q and --help, the plugin's choices, the tests)
 * learns a kernel from here. */
typedef struct kernel_desc {
    rp_kernel id;
    const char *name;
    const char *summary; /* one line for --help and rp_kernel_info          */
    rpi_family family;
    double support;     /* half-width of K's support in units of w, > 0     */
    /* The gathered sum of one output runs in `lanes` partial sums, tap i
     * into lane i mod lanes, combined pairwise at the end: 1 for the short
     * kernels (one sum, taps ascending), 16 for the sinc kernels (their
     * long sums vectorize). A power of 2, at most KERNEL_MAX_LANES. */
    int lanes;
    /* Build the tables of one instance; RP_OK or RP_ERR_NOMEM. NULL when
     * the kernel has none. */
    int (*init)(kernel *k);
    /* K(x); 0 outside (-support, support). */
    double (*weight)(const kernel *k, double x);
    /* The two stages' design, or NULL: every output is the sum over K. */
    const rpi_two_design *two;
} kernel_desc;

/* One stream's kernel: the descriptor and what init built. */
struct kernel {
    const kernel_desc *d;
    /* kernel_sinc.c: K as a cubic in t on each of `sub` sub-intervals of
     * the 2S unit intervals of x + S, coefficient c of sub-interval s of
     * unit u at table[(s * 4 + c) * units + u] (units contiguous, so that
     * the taps of one output at w = 1 read them in a row) */
    double *table;
    /* the same coefficients by sub-interval j = floor((x + S) * sub), all
     * four together at by_sub[4 j .. 4 j + 3]: the taps of one output at
     * w > 1 fall in scattered sub-intervals, and read one line each. One
     * more piece past the end, j = units * sub, is all zeros: a tap outside
     * the support reads it and weighs +0 with no test after the lookup.
     * Every kernel has it: for those without a table kernel_run.c builds
     * it from the weight function (units, sub, half, scale and limit then
     * describe it), and the run sums read it */
    double *by_sub;
    size_t units;       /* 2S                                               */
    int sub;            /* sub-intervals per unit, a power of 2             */
    int sub_shift;      /* log2(sub)                                        */
    double half;        /* S                                                */
    double scale;       /* sub, as a double: (x + S) * scale indexes        */
    double limit;       /* units * sub: the end of the table                */

    /* Stage B's table (kernel_sinc.c's two_build), kernels with `two`:
     * the cubics of the btaps weights by cell of the fraction, and of
     * their sum */
    double *btab, *bsum;
    int btaps, bsub;
    double bscale;      /* bsub, as a double                              */
};

/* The descriptor of a kernel id, NULL if unknown; the list, by index. */
const kernel_desc *rpi_kernel_find(rp_kernel id);
const kernel_desc *rpi_kernel_at(size_t index);
/* Build k for descriptor d; RP_OK or RP_ERR_NOMEM. rpi_kernel_fini frees what
 * rpi_kernel_init built (and accepts a kernel that was never built). */
int rpi_kernel_init(kernel *k, const kernel_desc *d);
void rpi_kernel_fini(kernel *k);

/* Stage A of a kernel with two stages, for outputs of width w at `up`
 * samples an input frame (2: the oversampled grid; 1: the input's): its
 * half-length m (rpi_two_half), and its 2 m + 1 taps, centred, each of its
 * `up` phases summing to 1 (rpi_two_stage_a; taps holds 2 m + 1). */
long long rpi_two_half(const kernel *k, double w, int up);
long long rpi_two_stage_a(const kernel *k, double w, int up, double *taps);

/* The cubic through v[0 .. 3] at t = 0, 1/3, 2/3, 1, as c0 + t (c1 +
 * t (c2 + t c3)), each coefficient `stride` apart in c (kernel_run.c). */
void rpi_cubic_through(const double *v, double *c, size_t stride);
/* The by-piece table (by_sub) of a kernel that has none from its init;
 * RP_OK, RP_ERR_NOMEM, or RP_ERR_INTERNAL for a support that is not a
 * whole number of units (kernel_run.c). */
int rpi_kernel_run_table(kernel *k);
/* The total weight sum_{m=0}^{n-1} K(x0 + m dx), dx > 0, in steps of K's
 * pieces, not of taps (kernel_run.c, doc/DESIGN.md "Held ends"): within
 * rounding of the tap-by-tap sum, at a cost bounded by the kernel. */
double rpi_kernel_run_sum(const kernel *k, double x0, double dx, long long n);

/* Bytes of the tables init built (for rp_stream_memory, rp_render_memory). */
size_t rpi_kernel_memory(const kernel *k);
/* The most candidate taps an output at width w can have: the frames
 * i0 - ceil(S w) .. i0 + ceil(S w) + 1 around i0 = floor(p). */
long long rpi_kernel_max_taps(const kernel_desc *d, double w);

/* The tent: linear interpolation at w = 1, the paper's method. */
static inline double rpi_tent(double x)
{
    double ax = fabs(x);
    return ax < 1.0 ? 1.0 - ax : 0.0;
}

/* Keys' cubic convolution kernel with a = -0.5 (Catmull-Rom at w = 1):
 * K(0) = 1 and K(+-1) = K(+-2) = 0 exactly, so integer positions give the
 * input sample itself. */
static inline double rpi_keys(double x)
{
    double ax = fabs(x);
    if (ax < 1.0)
        return (1.5 * ax - 2.5) * ax * ax + 1.0;
    if (ax < 2.0)
        return ((-0.5 * ax + 2.5) * ax - 4.0) * ax + 2.0;
    return 0.0;
}

/* Keys' four weights at w = 1 for p in [i0, i0 + 1), i0 >= 3: the values
 * rpi_keys((double)i - p) has for i = i0-1 .. i0+2, without its branches.
 * For i0 >= 3 each i - p is exact (Sterbenz), so the outer two distances
 * lie in [1, 2] and the inner two in [0, 1], where rpi_keys takes these
 * branches (at the ends 1 and 2 both branches give exactly 0). Returns 0
 * when some weight is 0: the caller then takes the general loop, which
 * leaves zeros out of the sum. */
static inline int rpi_keys4(double p, long long i0, double *w)
{
    double a0 = fabs((double)(i0 - 1) - p), a1 = fabs((double)i0 - p);
    double a2 = fabs((double)(i0 + 1) - p), a3 = fabs((double)(i0 + 2) - p);
    w[0] = ((-0.5 * a0 + 2.5) * a0 - 4.0) * a0 + 2.0;
    w[1] = (1.5 * a1 - 2.5) * a1 * a1 + 1.0;
    w[2] = (1.5 * a2 - 2.5) * a2 * a2 + 1.0;
    w[3] = ((-0.5 * a3 + 2.5) * a3 - 4.0) * a3 + 2.0;
    return (w[0] != 0.0) & (w[1] != 0.0) & (w[2] != 0.0) & (w[3] != 0.0);
}

#define RPI_KEYS4_MAX_I0 4503599627370496LL /* 2^52: i0 and p stay exact */

/* K(x) of a stream's kernel: the short kernels inline, others through the
 * descriptor. */
static inline double kernel_weight(const kernel *k, double x)
{
    if (k->d->family == RPI_FAMILY_TENT)
        return rpi_tent(x);
    if (k->d->family == RPI_FAMILY_KEYS)
        return rpi_keys(x);
    return k->d->weight(k, x);
}

#endif
