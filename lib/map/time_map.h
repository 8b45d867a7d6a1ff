/*
 * time_map.h - the time map's inside (doc/DESIGN.md, "The time map"): the
 * velocity grammar's points, the pieces and their closed forms, the map
 * object and what the files of lib/map/ share; the stream reads the map
 * through it, the LFO's one shape is here for the live stream too. Hosts
 * never see it.
 */
#ifndef RPI_TIME_MAP_H
#define RPI_TIME_MAP_H

#include <stddef.h>
#include "reparam.h"
#include "simd.h"

/* ---- velocity.c: the velocity-file grammar -------------------------- */

typedef enum { RPI_UNIT_SECONDS, RPI_UNIT_MS, RPI_UNIT_FRAMES, RPI_UNIT_PERCENT } rpi_unit;

/* One breakpoint as written, before units are resolved. The texts are kept
 * so that messages quote what the user wrote. */
typedef struct rpi_point {
    double time;           /* in `unit`                                  */
    rpi_unit unit;
    int from_end;          /* "end-2s": `time` before the end (the input's;
                            * in output mode the output's, if known)   */
    double velocity;       /* the second column: a velocity, or (warp
                            * keys) a source time in src_unit           */
    rpi_unit src_unit;
    int src_from_end;
    double step;           /* a --map table's third column, when has_step */
    int has_step;
    long line;             /* 1-based; for arrays, the point's index + 1 */
    char time_text[32];
    char velocity_text[32];
} rpi_point;

/* Parse a whole velocity text of `len` bytes. On success *points (malloc'd,
 * caller frees) and *count; on failure a message "NAME:LINE: ..." in err.
 * Returns RP_OK, RP_ERR_SYNTAX or RP_ERR_NOMEM. */
int rpi_velocity_parse(const char *text, size_t len, const char *name,
                      rpi_point **points, size_t *count, char *err,
                      size_t err_size);
/* The same for warp keys, "OUT_TIME SOURCE_TIME" lines (both times, with
 * units): the second column's time goes into velocity and src_unit. The
 * --map table reads as keys too: its header "k,position,step" makes the
 * columns frames, and its third column (the step) is kept. */
int rpi_keys_parse(const char *text, size_t len, const char *name, rpi_point **points,
                   size_t *count, char *err, size_t err_size);

/* ---- curve.c: integrals of a linear velocity segment ---------------- */

/* Source distance d covered from a segment start where v = va with slope
 * m (dv/ds) in local output time t: d(t) = va t E(m t), E(y) = expm1(y)/y.
 * And the inverse, t(d) = (d / va) L(m d / va), L(x) = log1p(x)/x. Both are
 * closed forms: nothing is stepped, so nothing drifts. */
double rpi_seg_distance(double va, double m, double t);
double rpi_seg_time(double va, double m, double d);

/* ---- map.c ----------------------------------------------------------- */

/* One piece of the map: on source [a, b) the velocity is va + m (s - a).
 * Its output starts at t0 (before the rescale). In paper mode a piece is
 * traversed with the source-mode density stretched to the paper's span:
 * local source-rule time = (output offset) * scale. */
typedef struct rpi_piece {
    double a, b;
    double va, m;
    double t0;
    double scale;
    /* the smooth curve: v = va + u (m + u (c2 + u c3)) with u = s - a; a
     * piece with nk > 0 is a cubic, its tau from map_smooth.c's table of
     * nk cells at tab + k0 (starts, then T at each) */
    double c2, c3;
    size_t k0, nk;
} rpi_piece;

/* v on a piece at distance u from its start. */
static inline double rpi_piece_v(const rpi_piece *pc, double u)
{
    return pc->va + u * (pc->m + u * (pc->c2 + u * pc->c3));
}

/* map_smooth.c: the table of a cubic piece of length len appended to
 * *tab (RP_OK or RP_ERR_NOMEM); T(u) = integral_0^u 1/v; and its inverse,
 * the distance covered in local output time t. */
int rpi_cubic_table(rpi_piece *pc, double len, double **tab, size_t *ntab);
double rpi_cubic_time(const rpi_piece *pc, const double *tab, double u);
double rpi_cubic_distance(const rpi_piece *pc, const double *tab, double t);

/* One piece of an output-mode map (map_output.c): from output time ta on,
 * v = w0 + u (w1 + u (w2 + u w3)) and p = pa + u (q0 + u (q1 + u (q2 +
 * u q3))) with u = t - ta (q the integrated w). */
typedef struct rpi_opiece {
    double ta, pa;
    double w[4], q[4];
} rpi_opiece;

struct rp_map {
    rp_map_config config;
    rpi_piece *pieces;      /* evaluation pieces, flat neighbours merged  */
    size_t n_pieces;
    rpi_opiece *opieces;    /* output mode's pieces instead (map_output.c) */
    size_t n_opieces;
    double *stab;           /* the cubic pieces' tables (map_smooth.c)    */
    size_t n_stab;
    double *bp;             /* the breakpoints: n_bp times (frames), then */
    size_t n_bp;            /* n_bp velocities                            */
    rp_region *regions;
    size_t n_regions;
    double c, inv_c;       /* rescale: tau = c * tau0                    */
    long long length;      /* M for config.frames, -1 if unknown         */
    double h_max;          /* largest step h anywhere on [0, N)          */
    double h_change;       /* largest h where h changes (ramps, steps)   */
    double h_max_curve, h_change_curve; /* the same for the curve alone  */
    double h_min_curve;    /* its smallest step (source and paper modes)  */
    /* the LFO (map_lfo.c): h + lfo_depth * shape(2 pi lfo_c k), k the
     * output frame; depth 0: none */
    double lfo_depth;
    long double lfo_c;     /* hz / the output's rate, cycles a frame     */
    rp_lfo_shape lfo_shape;
    double rate_f;         /* rp_map_set_output_rate: out_rate / rate, the
                            * output's frames per input frame of time; 0:
                            * the input's rate                           */
    long long warp_length; /* warp keys (map_warp.c): the output's length
                            * they give, the last key's frame + 1; -1 for
                            * a velocity curve                           */
    double last_point;     /* the last breakpoint, source frames         */
    int simd;              /* the copy of the loops it runs: RPI_SIMD_*  */
    int no_antialias;      /* rp_map_set_antialias(map, 0): kernels never */
                           /* widen (the stream reads w = 1, pos_fill)   */
    char error[512];
};

/* Output position before the rescale for source position s: the pieces'
 * closed forms (map.c; the evaluation uses it too). */
double rpi_map_tau0(const rpi_piece *pcs, size_t n, const double *tab, double s);
/* The output frames that the first n input frames bound, for a stream
 * that does not know its length yet: rp_map_output_length(map, n), or
 * LLONG_MAX where that passes a long long (no bound yet). */
long long rpi_bound_of(const rp_map *map, long long n);

/* ---- map_lfo.c: the LFO ------------------------------------------------ */

/* The one LFO (the map's and the live stream's): at frame k of an LFO
 * of c cycles a frame, its offset to the position (depth times the
 * shape's integral from the cycle's start; 0 at k = 0) and its speed
 * (depth times the shape, which rises from 0 at k = 0). */
void rpi_lfo_shape_at(rp_lfo_shape shape, long double c, double depth, long double k,
                      long double *offset, double *speed);
/* Add the map's LFO to p (and to h, which may be NULL) at output frame
 * k; over the frames first .. first+count-1. */
void rpi_lfo_at(const rp_map *map, double k, double *p, double *h);
void rpi_lfo_run(const rp_map *map, long long first, size_t count, double *p, double *h);
/* h_max and h_change from the curve's and the LFO's depth. */
void rpi_lfo_widen(rp_map *map);

/* ---- map.c: the builders map_load.c hands parsed points to ----------- */

/* A velocity curve, or (keys) warp keys, into map: RP_OK, or an error with
 * its message in the map, which is then as it was. */
int rpi_map_build(rp_map *map, const rpi_point *pts, size_t n, const char *name);
int rpi_map_build_keys(rp_map *map, const rpi_point *pts, size_t n, const char *name);

/* ---- map_warp.c: warp keys -------------------------------------------- */

/* An output-mode map from warp keys: t[] output frames (rising), s[]
 * source frames, h[] the step after each key (a --map table's), or NULL
 * for the slopes the keys give. RP_OK, RP_ERR_NOMEM. */
int rpi_warp_build(rp_map *map, const double *t, const double *s, const double *h,
                   size_t n);

/* ---- map_points.c: the breakpoints ----------------------------------- */

/* "NAME:LINE: msg" (or "NAME: msg" for line 0) into err; returns code. */
int rpi_map_set_error(char *err, size_t size, int code, const char *name, long line,
                      const char *msg);
/* Warp keys: t[] gets output frames (rising), s[] source frames. RP_OK,
 * or an error code with its message in err. */
int rpi_map_resolve_keys(const rp_map_config *cfg, const rpi_point *pts, size_t n,
                         const char *name, double *t, double *s, char *err, size_t err_size);
/* Resolve units and check values and order: t[] gets frames, v[] the
 * velocities. RP_OK, or an error code with its message in err. */
int rpi_map_resolve(const rp_map_config *cfg, const rpi_point *pts, size_t n, const char *name,
                    double *t, double *v, char *err, size_t err_size);
/* The interval of ascending x[0 .. n) that holds u: the last j <= n - 2
 * with x[j] <= u (x[0] <= u < x[n - 1] for a true answer; 0 below, n - 2
 * above). One binary search for the breakpoints, the curve and the cells
 * of a cubic piece. */
static inline size_t rpi_interval_of(const double *x, size_t n, double u)
{
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (x[mid] <= u)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* The velocity just after and just before s on breakpoints t[], v[] (a
 * step at s has both; the curve holds its end values outside). */
double rpi_v_after(const double *t, const double *v, size_t n, double s);
double rpi_v_before(const double *t, const double *v, size_t n, double s);

/* smooth.c: the smooth curve's cubic on the piece [a, e) (inside one
 * interval between breakpoints, or a held end), about a: v(a + u) =
 * w0 + u (w1 + u (w2 + u w3)). Intervals shorter than
 * RPI_SMOOTH_MIN_GAP frames (the map's precision) are straight lines. */
#define RPI_SMOOTH_MIN_GAP 1e-9
void rpi_smooth_coeffs(const double *t, const double *v, size_t n, double a, double e,
                       double w[4]);

/* ---- map_output.c: output mode --------------------------------------- */

/* Pieces, regions and length of an output-mode map from resolved
 * breakpoints (output frames, velocities), into map. RP_OK, RP_ERR_NOMEM,
 * RP_ERR_VALUE (an output past 4e15 frames). */
int rpi_output_build(rp_map *map, const double *t, const double *v, size_t n);
/* The rest of an output-mode map once its pieces are made (pcs is taken
 * over): regions cut at t[0 .. n), h_max, and length M (-1 unknown). */
int rpi_output_finish(rp_map *map, rpi_opiece *pcs, size_t np, const double *t, size_t n,
                      long long M);
/* p and h at output time t: raw (unclamped, h = v), and as the map gives
 * them (clamped into [0, N-1], h = 0 where held). */
void rpi_output_eval_raw(const rpi_opiece *pcs, size_t n, double t, size_t *hint, double *p,
                         double *h);
void rpi_output_eval(const rp_map *map, double t, size_t *hint, double *p, double *h);
/* The first output time at which p passes source position s (NaN if
 * none); every such time below the output's end (count, the first cap
 * stored); the output length for `frames`; v at output time t. */
double rpi_output_tau(const rp_map *map, double s);
size_t rpi_output_times(const rp_map *map, double s, double *times, size_t cap);
long long rpi_output_length(const rp_map *map, long long frames);
double rpi_output_velocity(const rp_map *map, double t);

/* A deep copy, for streams that must not see later loads. */
rp_map *rpi_map_clone(const rp_map *map, int *error);

/* p(k) and h(k) for integer k, starting the piece search at *hint (which
 * is updated). The one evaluation every caller shares. */
void rpi_map_eval_run(const rp_map *map, long long first, size_t count, size_t *hint,
                      double *p, double *h);

/* The distinct steps h of the map's pieces of constant speed with
 * h_lo < h <= h_hi (|h| in output mode; none under an LFO), each the value
 * rpi_map_eval_run gives on it, into out (cap at most); how many. The
 * two stages' filters of constant speeds (lib/stream/two_stage.c). */
size_t rpi_map_flat_steps(const rp_map *map, double h_lo, double h_hi, double *out, size_t cap);

/* Which level of the loops' copies (simd.h) a map takes: by default the
 * best the CPU has, at most what REPARAM_SIMD allows; it asks for `level`,
 * takes the best the CPU has up to it, and returns the level taken. */
int rpi_map_use_simd(rp_map *map, int level);

#endif
