/*
 * map.c - the time map (doc/DESIGN.md, "The time map"): breakpoints -> pieces -> tau, p, h, the
 * length rule, the rescales and the region table.
 *
 * Source mode: tau(s) = integral_0^s du / v(u), in closed form on every
 * piece (curve.c). Paper mode: piece i (the paper's region r_i) spans
 * Delta_c * Delta_r = L_i^2 / Delta_n output frames instead of
 * integral 1/v, and inside it positions keep the source-mode density
 * stretched to that span. Both are one list of pieces, each with its own
 * output start t0 and stretch `scale`, so the evaluation below serves both
 * (and will serve the smooth curve and output mode, which differ only in
 * how pieces are made).
 *
 * Positions are computed from the piece's own start for each k, never by
 * stepping from the previous frame: the error does not grow with k.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expm1.h"
#include "internal.h"

#define V_MIN 1e-6
#define V_MAX 1e6
#define T_MAX 9007199254740992.0 /* 2^53 frames: beyond, frames are not exact */

void rp_map_config_init(rp_map_config *config)
{
    if (!config)
        return;
    memset(config, 0, sizeof *config);
    config->struct_size = sizeof *config;
    config->mode = RP_MODE_SOURCE;
    config->curve = RP_CURVE_LINEAR;
    config->rate = 0.0;
    config->frames = -1;
    config->rescale = RP_RESCALE_NONE;
    config->length = -1;
}

/* ---- building ------------------------------------------------------- */

typedef struct built {
    rp_piece *pieces;
    size_t n_pieces;
    rp_region *regions;
    size_t n_regions;
    double c, inv_c, h_max, h_change;
    long long length;
} built;

static void built_free(built *b)
{
    free(b->pieces);
    free(b->regions);
}

/* Velocity just after s and just before s, on the breakpoints t[], v[]
 * (a step at s has both values; the curve holds its end values outside). */
static double v_after(const double *t, const double *v, size_t n, double s)
{
    size_t lo = 0, hi = n, j;
    if (s < t[0])
        return v[0];
    if (s >= t[n - 1])
        return v[n - 1];
    while (hi - lo > 1) { /* last j with t[j] <= s */
        size_t mid = (lo + hi) / 2;
        if (t[mid] <= s)
            lo = mid;
        else
            hi = mid;
    }
    j = lo;
    if (t[j] == s)
        return v[j];
    return v[j] + (v[j + 1] - v[j]) * ((s - t[j]) / (t[j + 1] - t[j]));
}

static double v_before(const double *t, const double *v, size_t n, double s)
{
    size_t lo = 0, hi = n - 1, j;
    if (s <= t[0])
        return v[0];
    if (s > t[n - 1])
        return v[n - 1];
    while (lo < hi) { /* first j with t[j] >= s */
        size_t mid = (lo + hi) / 2;
        if (t[mid] >= s)
            hi = mid;
        else
            lo = mid + 1;
    }
    j = lo;
    if (t[j] == s)
        return v[j];
    return v[j - 1] + (v[j] - v[j - 1]) * ((s - t[j - 1]) / (t[j] - t[j - 1]));
}

static int set_error(char *err, size_t size, int code, const char *name,
                     long line, const char *msg)
{
    if (line > 0)
        snprintf(err, size, "%s:%ld: %s", name, line, msg);
    else
        snprintf(err, size, "%s: %s", name, msg);
    return code;
}

/* Resolve units and check values and order. t[], v[] get frames and v. */
static int resolve(const rp_map_config *cfg, const rp_point *pts, size_t n,
                   const char *name, double *t, double *v, char *err,
                   size_t err_size)
{
    size_t j;
    char msg[256];
    for (j = 0; j < n; j++) {
        const rp_point *pt = &pts[j];
        switch (pt->unit) {
        case RP_UNIT_SECONDS:
        case RP_UNIT_MS:
            if (!(cfg->rate > 0)) {
                snprintf(msg, sizeof msg, "time %s is in %s: the sample rate is needed",
                         pt->time_text, pt->unit == RP_UNIT_MS ? "ms" : "seconds");
                return set_error(err, err_size, RP_ERR_NEEDS_RATE, name, pt->line, msg);
            }
            t[j] = pt->time * cfg->rate / (pt->unit == RP_UNIT_MS ? 1000.0 : 1.0);
            break;
        case RP_UNIT_FRAMES:
            t[j] = pt->time;
            break;
        case RP_UNIT_PERCENT:
            if (cfg->frames < 0) {
                snprintf(msg, sizeof msg,
                         "time %s is a percentage: the input length is needed",
                         pt->time_text);
                return set_error(err, err_size, RP_ERR_NEEDS_LENGTH, name, pt->line, msg);
            }
            t[j] = pt->time * (double)cfg->frames / 100.0;
            break;
        }
        if (!(fabs(t[j]) <= T_MAX)) {
            snprintf(msg, sizeof msg, "time %s is out of range", pt->time_text);
            return set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
        v[j] = pt->velocity;
        if (!(v[j] >= V_MIN && v[j] <= V_MAX)) {
            snprintf(msg, sizeof msg,
                     "velocity %s is out of range (it must be in [1e-6, 1e6])",
                     pt->velocity_text);
            return set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
        if (j > 0 && t[j] < t[j - 1]) {
            snprintf(msg, sizeof msg, "time %s is before the previous %s",
                     pt->time_text, pts[j - 1].time_text);
            return set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
        if (j > 1 && t[j] == t[j - 1] && t[j] == t[j - 2]) {
            snprintf(msg, sizeof msg,
                     "time %s is the third at the same instant (two make a step)",
                     pt->time_text);
            return set_error(err, err_size, RP_ERR_VALUE, name, pt->line, msg);
        }
    }
    return RP_OK;
}

/* Cut [0, inf) at every breakpoint inside it and at N: one piece per
 * stretch where v is linear. Fills b->pieces (unmerged), b->regions. */
static int make_pieces(const rp_map_config *cfg, const double *t,
                       const double *v, size_t n, built *b)
{
    size_t cap = n + 3, nc = 0, j;
    double *cut = malloc(cap * sizeof *cut);
    double n_clip = cfg->frames >= 0 ? (double)cfg->frames : INFINITY;
    double t0 = 0.0;
    int paper = cfg->mode == RP_MODE_PAPER;

    if (!cut)
        return RP_ERR_NOMEM;
    cut[nc++] = 0.0;
    for (j = 0; j < n; j++) {
        double s = t[j];
        if (cfg->frames >= 0 && s > n_clip && cut[nc - 1] < n_clip)
            cut[nc++] = n_clip;
        if (s > cut[nc - 1])
            cut[nc++] = s;
    }
    if (cfg->frames > 0 && cut[nc - 1] < n_clip)
        cut[nc++] = n_clip;

    b->pieces = malloc(nc * sizeof *b->pieces);
    b->regions = malloc(nc * sizeof *b->regions);
    if (!b->pieces || !b->regions) {
        free(cut);
        return RP_ERR_NOMEM;
    }
    for (j = 0; j < nc; j++) {
        rp_piece *pc = &b->pieces[j];
        double a = cut[j], e = j + 1 < nc ? cut[j + 1] : INFINITY;
        double va = v_after(t, v, n, a);
        double vb = isfinite(e) ? v_before(t, v, n, e) : va;
        double len = e - a, span_src, span_mode;
        pc->a = a;
        pc->b = e;
        pc->va = va;
        pc->m = (isfinite(e) && vb != va) ? (vb - va) / len : 0.0;
        pc->t0 = t0;
        pc->scale = 1.0;
        if (isfinite(e)) {
            double delta_n = 0.5 * (va + vb) * len;
            rp_region *rg = &b->regions[j];
            span_src = rpi_seg_time(va, pc->m, len);
            span_mode = span_src;
            if (paper && pc->m != 0.0) {
                span_mode = len * (len / delta_n);
                pc->scale = span_src / span_mode;
            }
            rg->start = a;
            rg->end = e;
            rg->frames_in = (long long)ceil(e) - (long long)ceil(a);
            rg->delta_c = len;
            rg->delta_n = delta_n;
            rg->delta_r = len / delta_n;
            rg->out_source = span_src;
            rg->out_paper = len * rg->delta_r;
            rg->out_frames = span_mode; /* rescaled below */
            t0 += span_mode;
        } else {
            rp_region *rg = &b->regions[j];
            rg->start = a;
            rg->end = INFINITY;
            rg->frames_in = -1;
            rg->delta_c = rg->delta_n = rg->out_source = rg->out_paper = INFINITY;
            rg->out_frames = INFINITY;
            rg->delta_r = 1.0 / va;
        }
    }
    b->n_pieces = nc;
    /* the region table: what lies inside [0, N) (everything if N unknown) */
    b->n_regions = 0;
    for (j = 0; j < nc; j++)
        if (b->regions[j].start < n_clip && b->regions[j].end > b->regions[j].start)
            b->n_regions = j + 1;
    free(cut);
    return RP_OK;
}

/* Output position before the rescale for source position s. */
static double tau0(const rp_piece *pcs, size_t n, double s)
{
    size_t lo = 0, hi = n;
    const rp_piece *pc;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (pcs[mid].a <= s)
            lo = mid;
        else
            hi = mid;
    }
    pc = &pcs[lo];
    if (s < pc->a) /* before 0: the first velocity, held */
        return pc->t0 + (s - pc->a) / pc->va;
    return pc->t0 + rpi_seg_time(pc->va, pc->m, s - pc->a) / pc->scale;
}

/* Merge neighbours that are flat at the same velocity: the evaluation then
 * takes one piece where the map is one line, so v = 1 gives p(k) = k
 * exactly however many breakpoints say 1. */
static void merge_flat(built *b)
{
    size_t j, n = 0;
    for (j = 0; j < b->n_pieces; j++) {
        rp_piece *pc = &b->pieces[j];
        if (n > 0) {
            rp_piece *prev = &b->pieces[n - 1];
            if (prev->m == 0.0 && pc->m == 0.0 && prev->va == pc->va &&
                prev->scale == 1.0 && pc->scale == 1.0) {
                prev->b = pc->b;
                continue;
            }
        }
        b->pieces[n++] = *pc;
    }
    b->n_pieces = n;
}

static int rescale(const rp_map_config *cfg, built *b, char *err,
                   size_t err_size, const char *name)
{
    long long N = cfg->frames, M;
    b->c = 1.0;
    b->length = -1;
    if (N < 0)
        return RP_OK;
    if (N == 0) {
        b->length = 0;
        return RP_OK;
    }
    if (cfg->rescale == RP_RESCALE_KEEP_ENDS) {
        double last = tau0(b->pieces, b->n_pieces, (double)(N - 1));
        M = cfg->length > 0 ? cfg->length : (long long)floor(last + 0.5) + 1;
        if (last > 0 && M > 1)
            b->c = (double)(M - 1) / last;
    } else if (cfg->rescale == RP_RESCALE_LENGTH) {
        double T = tau0(b->pieces, b->n_pieces, (double)N);
        M = cfg->length;
        if (M <= 0) {
            return set_error(err, err_size, RP_ERR_ARG, name, 0,
                             "the rescale needs a length of at least one frame");
        }
        b->c = (double)M / T;
    } else {
        double T = tau0(b->pieces, b->n_pieces, (double)N);
        if (!(T < 4.0e15)) {
            return set_error(err, err_size, RP_ERR_VALUE, name, 0,
                             "the output would be longer than 4e15 frames");
        }
        M = (long long)floor(T + 0.5);
    }
    if (!(b->c > 0 && isfinite(b->c)))
        return set_error(err, err_size, RP_ERR_VALUE, name, 0, "the rescale is not finite");
    b->length = M;
    return RP_OK;
}

static void finish(const rp_map_config *cfg, built *b)
{
    size_t j;
    double n_clip = cfg->frames >= 0 ? (double)cfg->frames : INFINITY;
    b->inv_c = 1.0 / b->c;
    b->h_max = 0.0;
    b->h_change = 0.0;
    for (j = 0; j < b->n_regions; j++)
        b->regions[j].out_frames *= b->c;
    for (j = 0; j < b->n_pieces; j++) {
        const rp_piece *pc = &b->pieces[j];
        double hs = pc->va * pc->scale * b->inv_c;
        double he = isfinite(pc->b) ? (pc->va + pc->m * (pc->b - pc->a)) * pc->scale * b->inv_c : hs;
        double hm = hs > he ? hs : he;
        if (pc->a < n_clip && hm > b->h_max)
            b->h_max = hm;
        /* in the merged list every boundary is a change of h */
        if (b->n_pieces > 1 && hm > b->h_change)
            b->h_change = hm;
    }
    if (b->h_max == 0.0)
        b->h_max = b->pieces[0].va * b->inv_c;
}

static int build(rp_map *map, const rp_point *pts, size_t n, const char *name)
{
    built b;
    double *t = malloc(n * sizeof *t), *v = malloc(n * sizeof *v);
    int rc;
    memset(&b, 0, sizeof b);
    if (!t || !v) {
        free(t);
        free(v);
        set_error(map->error, sizeof map->error, RP_ERR_NOMEM, name, 0, "out of memory");
        return RP_ERR_NOMEM;
    }
    rc = resolve(&map->config, pts, n, name, t, v, map->error, sizeof map->error);
    if (rc == RP_OK) {
        rc = make_pieces(&map->config, t, v, n, &b);
        if (rc == RP_ERR_NOMEM)
            set_error(map->error, sizeof map->error, rc, name, 0, "out of memory");
    }
    if (rc == RP_OK) {
        merge_flat(&b);
        rc = rescale(&map->config, &b, map->error, sizeof map->error, name);
    }
    free(t);
    free(v);
    if (rc != RP_OK) {
        built_free(&b);
        return rc;
    }
    finish(&map->config, &b);
    free(map->pieces);
    free(map->regions);
    map->pieces = b.pieces;
    map->n_pieces = b.n_pieces;
    map->regions = b.regions;
    map->n_regions = b.n_regions;
    map->c = b.c;
    map->inv_c = b.inv_c;
    map->length = b.length;
    map->h_max = b.h_max;
    map->h_change = b.h_change;
    map->error[0] = '\0';
    return RP_OK;
}

/* ---- the object ----------------------------------------------------- */

rp_map *rp_map_new(const rp_map_config *config, int *error)
{
    rp_map *map;
    rp_point one;
    int rc;
    int dummy;
    if (!error)
        error = &dummy;
    if (!config || config->struct_size < sizeof(rp_map_config) ||
        !(config->rate >= 0) || !isfinite(config->rate) || config->frames < -1 ||
        (config->mode != RP_MODE_SOURCE && config->mode != RP_MODE_OUTPUT &&
         config->mode != RP_MODE_PAPER) ||
        (config->curve != RP_CURVE_LINEAR && config->curve != RP_CURVE_SMOOTH) ||
        (config->rescale != RP_RESCALE_NONE && config->rescale != RP_RESCALE_LENGTH &&
         config->rescale != RP_RESCALE_KEEP_ENDS) ||
        (config->rescale == RP_RESCALE_LENGTH && config->length < 1)) {
        *error = RP_ERR_ARG;
        return NULL;
    }
    if (config->mode == RP_MODE_OUTPUT || config->curve == RP_CURVE_SMOOTH) {
        *error = RP_ERR_UNSUPPORTED;
        return NULL;
    }
    if (config->rescale != RP_RESCALE_NONE && config->frames < 0) {
        *error = RP_ERR_NEEDS_LENGTH;
        return NULL;
    }
    map = calloc(1, sizeof *map);
    if (!map) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    map->config = *config;
    map->config.struct_size = sizeof map->config;
    memset(&one, 0, sizeof one);
    one.unit = RP_UNIT_FRAMES;
    one.velocity = 1.0;
    one.line = 0;
    strcpy(one.time_text, "0f");
    strcpy(one.velocity_text, "1");
    rc = build(map, &one, 1, "identity");
    if (rc != RP_OK) {
        *error = rc;
        rp_map_free(map);
        return NULL;
    }
    *error = RP_OK;
    return map;
}

void rp_map_free(rp_map *map)
{
    if (!map)
        return;
    free(map->pieces);
    free(map->regions);
    free(map);
}

rp_map *rpi_map_clone(const rp_map *map, int *error)
{
    rp_map *copy = calloc(1, sizeof *copy);
    if (!copy) {
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    *copy = *map;
    copy->pieces = malloc(map->n_pieces * sizeof *copy->pieces);
    copy->regions = malloc((map->n_regions ? map->n_regions : 1) * sizeof *copy->regions);
    if (!copy->pieces || !copy->regions) {
        free(copy->pieces);
        free(copy->regions);
        free(copy);
        *error = RP_ERR_NOMEM;
        return NULL;
    }
    memcpy(copy->pieces, map->pieces, map->n_pieces * sizeof *copy->pieces);
    memcpy(copy->regions, map->regions, map->n_regions * sizeof *copy->regions);
    *error = RP_OK;
    return copy;
}

int rp_map_load_string(rp_map *map, const char *text, const char *name)
{
    rp_point *pts;
    size_t n;
    int rc;
    if (!map)
        return RP_ERR_ARG;
    if (!name)
        name = "<string>";
    if (!text) {
        set_error(map->error, sizeof map->error, RP_ERR_ARG, name, 0, "no text");
        return RP_ERR_ARG;
    }
    rc = rpi_velocity_parse(text, strlen(text), name, &pts, &n, map->error,
                           sizeof map->error);
    if (rc != RP_OK)
        return rc;
    rc = build(map, pts, n, name);
    free(pts);
    return rc;
}

int rp_map_load_file(rp_map *map, const char *path)
{
    FILE *f;
    char *text = NULL;
    size_t len = 0, cap = 0;
    rp_point *pts;
    size_t n;
    int rc;
    if (!map)
        return RP_ERR_ARG;
    if (!path) {
        set_error(map->error, sizeof map->error, RP_ERR_ARG, "(null)", 0, "no path");
        return RP_ERR_ARG;
    }
    f = fopen(path, "rb");
    if (!f) {
        set_error(map->error, sizeof map->error, RP_ERR_IO, path, 0, strerror(errno));
        return RP_ERR_IO;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            size_t ncap = cap ? cap * 2 : 4096;
            char *nt = realloc(text, ncap);
            if (!nt) {
                free(text);
                fclose(f);
                set_error(map->error, sizeof map->error, RP_ERR_NOMEM, path, 0, "out of memory");
                return RP_ERR_NOMEM;
            }
            text = nt;
            cap = ncap;
        }
        got = fread(text + len, 1, cap - len, f);
        len += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        int e = errno;
        free(text);
        fclose(f);
        set_error(map->error, sizeof map->error, RP_ERR_IO, path, 0,
                  e ? strerror(e) : "read error");
        return RP_ERR_IO;
    }
    fclose(f);
    rc = rpi_velocity_parse(text, len, path, &pts, &n, map->error, sizeof map->error);
    free(text);
    if (rc != RP_OK)
        return rc;
    rc = build(map, pts, n, path);
    free(pts);
    return rc;
}

int rp_map_set_points(rp_map *map, const double *times, const double *velocity,
                      size_t n)
{
    rp_point *pts;
    size_t j;
    int rc;
    if (!map)
        return RP_ERR_ARG;
    if (!times || !velocity || n == 0) {
        set_error(map->error, sizeof map->error, RP_ERR_ARG, "points", 0,
                  "no breakpoints");
        return RP_ERR_ARG;
    }
    pts = calloc(n, sizeof *pts);
    if (!pts) {
        set_error(map->error, sizeof map->error, RP_ERR_NOMEM, "points", 0, "out of memory");
        return RP_ERR_NOMEM;
    }
    for (j = 0; j < n; j++) {
        pts[j].time = times[j];
        pts[j].unit = RP_UNIT_FRAMES;
        pts[j].velocity = velocity[j];
        pts[j].line = (long)j + 1;
        snprintf(pts[j].time_text, sizeof pts[j].time_text, "%.17g", times[j]);
        snprintf(pts[j].velocity_text, sizeof pts[j].velocity_text, "%.17g", velocity[j]);
        if (!isfinite(times[j]) || !isfinite(velocity[j])) {
            char msg[96];
            snprintf(msg, sizeof msg, "point %lu is not finite", (unsigned long)j + 1);
            free(pts);
            return set_error(map->error, sizeof map->error, RP_ERR_VALUE, "points", 0, msg);
        }
    }
    rc = build(map, pts, n, "points");
    free(pts);
    return rc;
}

const char *rp_map_error(const rp_map *map)
{
    return map ? map->error : "no map";
}

const rp_map_config *rp_map_get_config(const rp_map *map)
{
    return map ? &map->config : NULL;
}

/* ---- evaluation ----------------------------------------------------- */

static size_t find_output(const rp_map *map, double kk, size_t hint)
{
    const rp_piece *pcs = map->pieces;
    size_t n = map->n_pieces, lo, hi;
    if (hint >= n)
        hint = 0;
    /* the common case: the same piece as last time, or the next one */
    if (pcs[hint].t0 <= kk && (hint + 1 == n || kk < pcs[hint + 1].t0))
        return hint;
    if (hint + 1 < n && pcs[hint + 1].t0 <= kk &&
        (hint + 2 == n || kk < pcs[hint + 2].t0))
        return hint + 1;
    lo = 0;
    hi = n;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (pcs[mid].t0 <= kk)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Ramps: the exponential of output k from that of its anchor.
 *
 * On a ramp, p(k) needs expm1(y) with y = m t(k), once per output. Where y
 * moves slowly (by at most ANCHOR_STEP across ANCHOR outputs; any ramp of
 * audio or motion), it is built from the anchor A, k rounded down to a
 * multiple of ANCHOR, when A lies on the same piece:
 *     expm1(y) = expm1(yA) + (expm1(yA) + 1) expm1(y - yA),
 * with expm1(y - yA) by its Taylor series to the 6th power (the first term
 * left out is below 1e-18 relative for |y - yA| <= ANCHOR_STEP). yA and y
 * have the same sign, so the two terms do not cancel: about 3 ulps. Every
 * output of an anchor's run shares expm1(yA), so the vector loop computes
 * it once for them. p(k) stays a function of k alone: rp_map_position,
 * the runs and the stream all take this same formula. */
#define ANCHOR 32
#define ANCHOR_STEP 0.004

static RPI_INLINE int ramp_anchored(const rp_map *map, const rp_piece *pc)
{
    return fabs(pc->m * pc->scale * map->inv_c) * ANCHOR <= ANCHOR_STEP;
}

/* The anchor of output k and its t (negative: not on this piece). */
static RPI_INLINE double anchor_t(const rp_map *map, const rp_piece *pc, double k,
                                  double *a_k)
{
    double A = floor(k * (1.0 / ANCHOR)) * ANCHOR;
    *a_k = A;
    return ((map->c == 1.0 ? A : A * map->inv_c) - pc->t0) * pc->scale;
}

/* expm1(y) from the anchor's eA = expm1(yA). */
static RPI_INLINE double expm1_from(double eA, double yA, double y)
{
    double u = y - yA;
    double q = 1.0 / 720.0;
    q = 1.0 / 120.0 + u * q;
    q = 1.0 / 24.0 + u * q;
    q = 1.0 / 6.0 + u * q;
    q = 0.5 + u * q;
    return eA + (eA + 1.0) * (u + u * u * q);
}

/* The distance d(t) of output k on ramp pc (t >= 0, m != 0). */
static double ramp_distance(const rp_map *map, const rp_piece *pc, double k, double t)
{
    double y = pc->m * t, A, tA;
    if (fabs(y) <= RPI_EXPM1_MAX && ramp_anchored(map, pc) &&
        (tA = anchor_t(map, pc, k, &A)) >= 0) {
        double yA = pc->m * tA, ex = expm1_from(rpi_expm1_core(yA), yA, y);
        double e = fabs(y) < 1e-300 ? 1.0 : ex / y;
        return pc->va * t * e;
    }
    return rpi_seg_distance(pc->va, pc->m, t);
}

static void eval_at(const rp_map *map, double k, size_t *hint, double *p, double *h)
{
    double kk = map->c == 1.0 ? k : k * map->inv_c;
    size_t j = find_output(map, kk, hint ? *hint : 0);
    const rp_piece *pc = &map->pieces[j];
    double t = (kk - pc->t0) * pc->scale;
    double d = t >= 0 && pc->m != 0.0 ? ramp_distance(map, pc, k, t) : pc->va * t;
    if (hint)
        *hint = j;
    *p = pc->a + d;
    if (h)
        *h = (pc->va + pc->m * d) * pc->scale * map->inv_c;
    /* keep-ends: the last output frame is the last input frame, exactly */
    if (map->config.rescale == RP_RESCALE_KEEP_ENDS && map->length > 1 &&
        k == (double)(map->length - 1))
        *p = (double)(map->config.frames - 1);
}

/* eval_at for the integers first .. first+count-1, each value the same as
 * eval_at gives (the same expressions, the piece lookup hoisted): p stays a
 * pure function of k, whatever runs it is computed in. */
/* How many of the outputs first + i .. first + count - 1, from i on, fall
 * before hi_t (in the same piece as output first + i). The scaled times
 * grow with k, so a binary search on the exact test suffices. */
static size_t run_length(const rp_map *map, long long first, size_t i, size_t count,
                         double hi_t)
{
    size_t lo = i + 1, hi = count; /* output i is in the piece */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        double k = (double)(first + (long long)mid);
        double kk = map->c == 1.0 ? k : k * map->inv_c;
        if (kk < hi_t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo - i;
}

/* Outputs first .. first + n - 1 on one flat piece: p = a + va t, h fixed
 * (on a flat piece m d is +-0 and va + m d is va). Written without calls
 * or branches so that it vectorizes: this runs once per output. k is
 * formed as (double)first + q, which equals (double)(first + q) below 2^53
 * (the caller checks). */
static RPI_INLINE void flat_loop(const rp_map *map, const rp_piece *pc, long long first,
                                 int n, double *p, double *h)
{
    const double kf = (double)first, a = pc->a, va = pc->va, t0 = pc->t0;
    const double scale = pc->scale, inv_c = map->inv_c;
    const double hv = pc->va * pc->scale * map->inv_c;
    int q;
    if (map->c == 1.0) {
        for (q = 0; q < n; q++)
            p[q] = a + va * (((kf + (double)q) - t0) * scale);
    } else {
        for (q = 0; q < n; q++)
            p[q] = a + va * (((kf + (double)q) * inv_c - t0) * scale);
    }
    for (q = 0; q < n; q++)
        h[q] = hv;
}

/* Outputs first .. first + n - 1 on a ramp, t >= 0 and |m t| within
 * RPI_EXPM1_MAX throughout (the caller checks both ends; t and m t are
 * monotone): rpi_seg_distance and the step, inlined into a loop without
 * calls, which vectorizes. The same operations as eval_one. */
static RPI_INLINE void ramp_loop(const rp_map *map, const rp_piece *pc, long long first,
                                 int n, double *p, double *h)
{
    const double kf = (double)first, a = pc->a, va = pc->va, m = pc->m, t0 = pc->t0;
    const double scale = pc->scale, inv_c = map->inv_c, c = map->c;
    const int anchored = ramp_anchored(map, pc);
    int q = 0;
    while (q < n) {
        /* the outputs up to the next anchor share this one's eA */
        double A, tA = anchor_t(map, pc, kf + (double)q, &A), yA = m * tA, eA;
        int end = (int)(A + ANCHOR - kf), r;
        if (end > n)
            end = n;
        if (anchored && tA >= 0) {
            eA = rpi_expm1_core(yA);
            for (r = q; r < end; r++) {
                double k = kf + (double)r;
                double kk = c == 1.0 ? k : k * inv_c;
                double t = (kk - t0) * scale, y = m * t;
                double e = fabs(y) < 1e-300 ? 1.0 : expm1_from(eA, yA, y) / y;
                double d = va * t * e;
                p[r] = a + d;
                h[r] = (va + m * d) * scale * inv_c;
            }
        } else {
            for (r = q; r < end; r++) {
                double k = kf + (double)r;
                double kk = c == 1.0 ? k : k * inv_c;
                double t = (kk - t0) * scale, y = m * t;
                double e = fabs(y) < 1e-300 ? 1.0 : rpi_expm1_core(y) / y;
                double d = va * t * e;
                p[r] = a + d;
                h[r] = (va + m * d) * scale * inv_c;
            }
        }
        q = end;
    }
}

/* Each loop once plain and once for AVX2 (the same operations, so the same
 * values), chosen per call: flat pieces, or ramps (`ramp`). */
#if RPI_HAVE_AVX2
RPI_AVX2 static void flat_avx2(const rp_map *map, const rp_piece *pc, long long first,
                               int n, double *p, double *h)
{
    flat_loop(map, pc, first, n, p, h);
}

RPI_AVX2 static void ramp_avx2(const rp_map *map, const rp_piece *pc, long long first,
                               int n, double *p, double *h)
{
    ramp_loop(map, pc, first, n, p, h);
}
#endif

static void eval_piece(const rp_map *map, const rp_piece *pc, long long first, int n,
                       double *p, double *h, int ramp)
{
#if RPI_HAVE_AVX2
    if (__builtin_cpu_supports("avx2")) {
        (ramp ? ramp_avx2 : flat_avx2)(map, pc, first, n, p, h);
        return;
    }
#endif
    if (ramp)
        ramp_loop(map, pc, first, n, p, h);
    else
        flat_loop(map, pc, first, n, p, h);
}

/* Whether the ramp loop may take outputs first .. last of piece pc. */
static int ramp_fits(const rp_map *map, const rp_piece *pc, long long first, long long last)
{
    double k0 = (double)first, k1 = (double)last;
    double t0 = ((map->c == 1.0 ? k0 : k0 * map->inv_c) - pc->t0) * pc->scale;
    double t1 = ((map->c == 1.0 ? k1 : k1 * map->inv_c) - pc->t0) * pc->scale;
    return t0 >= 0 && fabs(pc->m * t0) <= RPI_EXPM1_MAX && fabs(pc->m * t1) <= RPI_EXPM1_MAX;
}

/* One output on any piece: the defining formulas. */
static void eval_one(const rp_map *map, const rp_piece *pc, long long k_int, double *p,
                     double *h)
{
    double k = (double)k_int;
    double kk = map->c == 1.0 ? k : k * map->inv_c;
    double t = (kk - pc->t0) * pc->scale;
    /* on a flat piece the distance is va * t * 1.0: the same value */
    double d = t >= 0 && pc->m != 0.0 ? ramp_distance(map, pc, k, t) : pc->va * t;
    *p = pc->a + d;
    *h = (pc->va + pc->m * d) * pc->scale * map->inv_c;
}

#define RUN_EXACT_K 9007199254740992LL /* 2^53: (double)first + q is exact below */

void rpi_map_eval_run(const rp_map *map, long long first, size_t count, size_t *hint,
                      double *p, double *h)
{
    size_t i = 0, j = *hint < map->n_pieces ? *hint : 0;
    long long keep_last = map->config.rescale == RP_RESCALE_KEEP_ENDS && map->length > 1
                              ? map->length - 1 : -1;
    while (i < count) {
        double k = (double)(first + (long long)i);
        double kk = map->c == 1.0 ? k : k * map->inv_c;
        const rp_piece *pc;
        double hi_t;
        size_t n, q;
        j = find_output(map, kk, j);
        pc = &map->pieces[j];
        hi_t = j + 1 < map->n_pieces ? map->pieces[j + 1].t0 : INFINITY;
        n = run_length(map, first, i, count, hi_t);
        if (pc->m == 0.0 && first + (long long)(i + n) < RUN_EXACT_K && n <= 65536) {
            eval_piece(map, pc, first + (long long)i, (int)n, p + i, h + i, 0);
        } else if (first + (long long)(i + n) < RUN_EXACT_K && n <= 65536 &&
                   ramp_fits(map, pc, first + (long long)i, first + (long long)(i + n) - 1)) {
            eval_piece(map, pc, first + (long long)i, (int)n, p + i, h + i, 1);
        } else {
            for (q = i; q < i + n; q++)
                eval_one(map, pc, first + (long long)q, p + q, h + q);
        }
        i += n;
    }
    if (keep_last >= first && keep_last - first < (long long)count)
        p[keep_last - first] = (double)(map->config.frames - 1);
    *hint = j;
}

double rp_map_position(const rp_map *map, double k)
{
    double p;
    if (!map)
        return NAN;
    eval_at(map, k, NULL, &p, NULL);
    return p;
}

double rp_map_step(const rp_map *map, double k)
{
    double p, h;
    if (!map)
        return NAN;
    eval_at(map, k, NULL, &p, &h);
    return h;
}

void rp_map_positions(const rp_map *map, long long first, size_t count,
                      double *p, double *h)
{
    size_t i, hint = 0;
    double hh[64];
    if (!map || !p)
        return;
    for (i = 0; i < count; i += 64) {
        size_t n = count - i < 64 ? count - i : 64;
        rpi_map_eval_run(map, first + (long long)i, n, &hint, p + i, hh);
        if (h)
            memcpy(h + i, hh, n * sizeof *hh);
    }
}

double rp_map_tau(const rp_map *map, double s)
{
    if (!map)
        return NAN;
    return tau0(map->pieces, map->n_pieces, s) * map->c;
}

double rp_map_velocity(const rp_map *map, double s)
{
    size_t lo = 0, hi;
    const rp_piece *pc;
    if (!map)
        return NAN;
    hi = map->n_pieces;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (map->pieces[mid].a <= s)
            lo = mid;
        else
            hi = mid;
    }
    pc = &map->pieces[lo];
    if (s < pc->a)
        return pc->va;
    return pc->va + pc->m * (s - pc->a);
}

long long rp_map_output_length(const rp_map *map, long long frames)
{
    double T;
    if (!map || frames < 0)
        return -1;
    if (frames == 0)
        return 0;
    if (frames == map->config.frames && map->length >= 0)
        return map->length;
    if (map->config.rescale == RP_RESCALE_KEEP_ENDS) {
        T = tau0(map->pieces, map->n_pieces, (double)(frames - 1)) * map->c;
        return (long long)floor(T + 0.5) + 1;
    }
    T = tau0(map->pieces, map->n_pieces, (double)frames) * map->c;
    return (long long)floor(T + 0.5);
}

double rp_map_scale(const rp_map *map)
{
    return map ? map->c : NAN;
}

size_t rp_map_region_count(const rp_map *map)
{
    return map ? map->n_regions : 0;
}

int rp_map_region(const rp_map *map, size_t index, rp_region *region)
{
    if (!map || !region || index >= map->n_regions)
        return RP_ERR_ARG;
    *region = map->regions[index];
    return RP_OK;
}
