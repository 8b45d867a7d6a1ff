/*
 * plot_svg.c - the picture of --plot (doc/DESIGN.md, "Pictures"): the
 * paper's Figures 3-6 in three panels, each over its own time axis:
 *   input    the plotted channel over the source's time, the curve's
 *            regions shaded and numbered (the paper's Figs. 4 and 5);
 *   velocity the curve with its breakpoints marked, and the smooth curve
 *            over the polygon when there is one (Fig. 3);
 *   output   the retimed channel over the output's time, with the same
 *            regions mapped through tau (Fig. 6): where time was
 *            stretched a region is wider, where it was squeezed narrower.
 * Long signals are drawn as the min and max of each pixel column, so the
 * file stays small whatever the signal's length. Each panel carries its
 * axes as data-* attributes (frames and pixels at both ends), and each
 * region and breakpoint its frames, so that a test can check that every
 * mark is where the map puts it. A small SVG writer of our own: the
 * format is text.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot.h"

#define WIDTH 1100.0
#define LEFT 80.0
#define PW 1000.0     /* a panel's plot area */
#define PH 170.0
#define TOP 64.0      /* the title */
#define BLOCK 240.0   /* a panel with its title and axis */
#define MAX_TICKS 40  /* nice_step makes about 10 */

static const char *FILL[2] = { "#dce9f7", "#f7e7d3" };

typedef struct axis {
    double f0, f1;    /* frames at the left and the right edge   */
    double x0, x1;    /* and their pixels                        */
    double v0, v1;    /* values at the bottom and the top        */
    double y0, y1;    /* and their pixels                        */
    double rate;      /* Hz; 0: the axis is in frames            */
} axis;

static double ax_x(const axis *a, double f)
{
    return a->x0 + (f - a->f0) / (a->f1 - a->f0) * (a->x1 - a->x0);
}

/* Half of hi - lo, which never overflows (the halves are exact), where
 * hi - lo itself can: a channel from -1e308 to 1e308. */
static double half_span(double lo, double hi)
{
    return hi / 2 - lo / 2;
}

static double ax_y(const axis *a, double v)
{
    return a->y0 + half_span(a->v0, v) / half_span(a->v0, a->v1) * (a->y1 - a->y0);
}

/* The length of the valid UTF-8 sequence at s (1 to 4), or 0 when it is
 * not one: a stray continuation byte, a cut or overlong sequence, a
 * surrogate, past U+10FFFF, or one of XML's two non-characters U+FFFE and
 * U+FFFF. */
static int utf8_length(const unsigned char *s)
{
    unsigned c = s[0], cp;
    int n, i;
    if (c < 0x80)
        return 1;
    n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xC2 && c <= 0xDF ? 2 : 0;
    if (!n)
        return 0;
    cp = c & (0x7F >> n);
    for (i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80)
            return 0;   /* also stops at the string's end */
        cp = cp << 6 | (s[i] & 0x3F);
    }
    if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp == 0xFFFE || cp == 0xFFFF)
        return 0;
    return n;
}

/* Text with XML's five characters escaped, control bytes as '?', and
 * bytes that are not UTF-8 (a file name, a CSV header) as U+FFFD, so that
 * the file stays well-formed whatever the names hold. */
static void put_text(FILE *f, const char *text)
{
    const unsigned char *s = (const unsigned char *)text;
    while (*s) {
        int n = utf8_length(s);
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default:
            if (n == 0)
                fputs("\xEF\xBF\xBD", f);   /* U+FFFD, the replacement character */
            else if (*s < 0x20)
                fputc('?', f);               /* control bytes are not XML */
            else
                fwrite(s, 1, (size_t)n, f);
        }
        s += n ? n : 1;
    }
}

static void label(FILE *f, double x, double y, const char *anchor, const char *cls,
                  const char *text)
{
    fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"%s\" class=\"%s\">", x, y, anchor,
            cls);
    put_text(f, text);
    fputs("</text>\n", f);
}

/* A step of 1, 2 or 5 times a power of ten giving about n (>= 2) ticks
 * over [lo, hi]. */
static double nice_step(double lo, double hi, int n)
{
    double raw = half_span(lo, hi) / n * 2, mag, r;
    if (!(raw > 0) || !isfinite(raw))
        return 1;
    mag = pow(10, floor(log10(raw)));
    r = raw / mag;
    return (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
}

/* The panel's frame, title and axes; its group stays open. */
static void panel_begin(FILE *f, const char *id, const char *title, const axis *a)
{
    double per = a->rate > 0 ? a->rate : 1, t0 = a->f0 / per, t1 = a->f1 / per;
    double step = nice_step(t0, t1, 10), t, vstep = nice_step(a->v0, a->v1, 4), v;
    char buf[64];
    int count;
    fprintf(f, "<g class=\"panel\" id=\"%s\" data-f0=\"%.17g\" data-f1=\"%.17g\" "
               "data-x0=\"%.2f\" data-x1=\"%.2f\" data-v0=\"%.17g\" data-v1=\"%.17g\" "
               "data-y0=\"%.2f\" data-y1=\"%.2f\">\n",
            id, a->f0, a->f1, a->x0, a->x1, a->v0, a->v1, a->y0, a->y1);
    label(f, a->x0, a->y1 - 10, "start", "panel-title", title);
    /* every tick loop stops after MAX_TICKS, and where a step no longer
     * moves the value (a step below its ulp) */
    for (t = ceil(t0 / step) * step, count = 0; isfinite(t) && t <= t1 + step * 1e-9 &&
         count < MAX_TICKS;
         t = t + step > t ? t + step : INFINITY, count++) {
        double x = ax_x(a, t * per);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" class=\"tick\"/>\n", x,
                a->y0, x, a->y0 + 5);
        snprintf(buf, sizeof buf, "%g", fabs(t) < step * 1e-9 ? 0.0 : t);
        label(f, x, a->y0 + 18, "middle", "tick-label", buf);
        if (a->rate > 0) {
            /* the frame there, as timing editors count */
            snprintf(buf, sizeof buf, "%.0f", fabs(t) < step * 1e-9 ? 0.0 : t * per);
            label(f, x, a->y0 + 31, "middle", "tick-frame", buf);
        }
    }
    label(f, a->x1, a->y0 + 45, "end", "axis-label",
          a->rate > 0 ? "time (s), and frame below it" : "time (frames)");
    for (v = ceil(a->v0 / vstep) * vstep, count = 0; isfinite(v) && v <= a->v1 + vstep * 1e-9 &&
         count < MAX_TICKS; v = v + vstep > v ? v + vstep : INFINITY, count++) {
        double y = ax_y(a, v);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" class=\"grid\"/>\n",
                a->x0, y, a->x1, y);
        snprintf(buf, sizeof buf, "%g", fabs(v) < vstep * 1e-9 ? 0.0 : v);
        label(f, a->x0 - 6, y + 4, "end", "tick-label", buf);
    }
}

/* The panel's frame, over what it holds, and the end of its group. */
static void panel_end(FILE *f, const axis *a)
{
    fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" class=\"frame\"/>\n"
               "</g>\n", a->x0, a->y1, a->x1 - a->x0, a->y0 - a->y1);
}

/* Region i over frames [from, to] of the panel, shaded and numbered. */
static void region(FILE *f, const axis *a, size_t i, double from, double to)
{
    double x0, x1;
    char num[32];
    if (from < a->f0)
        from = a->f0;
    if (to > a->f1)
        to = a->f1;
    if (!(to > from))
        return;
    x0 = ax_x(a, from);
    x1 = ax_x(a, to);
    fprintf(f, "<rect class=\"region\" data-region=\"%zu\" data-from=\"%.17g\" "
               "data-to=\"%.17g\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
               "fill=\"%s\" fill-opacity=\"0.8\"/>\n",
            i + 1, from, to, x0, a->y1, x1 - x0, a->y0 - a->y1, FILL[i % 2]);
    if (x1 - x0 >= 12) {
        snprintf(num, sizeof num, "%zu", i + 1);
        label(f, 0.5 * (x0 + x1), a->y1 + 14, "middle", "region-label", num);
    }
}

/* The regions on a panel over source frames (through = 0) or over output
 * frames (through = 1: source spans mapped through tau; output mode's
 * regions are in output time already). */
static void regions(FILE *f, const axis *a, const rp_map *map, int through)
{
    size_t i, n = rp_map_region_count(map);
    int out_mode = rp_map_get_config(map)->mode == RP_MODE_OUTPUT;
    for (i = 0; i < n; i++) {
        rp_region r;
        double from, to;
        if (rp_map_region(map, i, &r) != RP_OK)
            return;
        from = r.start;
        to = r.end;
        if (through && !out_mode) {
            from = rp_map_tau(map, from);
            to = isfinite(to) ? rp_map_tau(map, to) : INFINITY;
        }
        region(f, a, i, from, to);
    }
}

/* The envelope: a line through the frames where there are few, else the
 * min-to-max of each pixel column. */
static void signal(FILE *f, const axis *a, const envelope *e)
{
    long long F = e->frames;
    size_t c;
    if (e->n == 0)
        return;
    fputs("<path class=\"signal\" d=\"", f);
    if (e->per == 1 && F <= (long long)(2 * PW)) {
        for (c = 0; c < e->n; c++)
            fprintf(f, "%s%.2f %.2f", c ? "L" : "M", ax_x(a, (double)c), ax_y(a, e->lo[c]));
    } else {
        for (c = 0; c < (size_t)PW; c++) {
            double fa = (double)c * (double)F / PW, fb = (double)(c + 1) * (double)F / PW;
            size_t b0 = (size_t)(fa / (double)e->per), b1 = (size_t)ceil(fb / (double)e->per), b;
            double lo = INFINITY, hi = -INFINITY, x = a->x0 + (double)c + 0.5;
            if (b1 > e->n)
                b1 = e->n;
            for (b = b0; b < b1; b++) {
                lo = e->lo[b] < lo ? e->lo[b] : lo;
                hi = e->hi[b] > hi ? e->hi[b] : hi;
            }
            if (lo > hi)
                continue;
            /* at least a pixel tall, so that a flat stretch shows */
            fprintf(f, "M%.2f %.2fV%.2f", x, ax_y(a, lo) + 0.5, ax_y(a, hi) - 0.5);
        }
    }
    fputs("\"/>\n", f);
}

/* The time warp: the source frame each output frame shows (as the map
 * gives it: clamped into the input in output mode), and beside it v = 1
 * from the start, dashed: the curve every timing editor draws. */
static void warp(FILE *f, const axis *a, const rp_map *map, double M)
{
    int c, n = (int)PW;
    if (a->v1 >= a->f0)
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" class=\"unit\"/>\n",
                ax_x(a, 0), ax_y(a, 0), ax_x(a, fmin(M, a->v1)), ax_y(a, fmin(M, a->v1)));
    fputs("<path class=\"warp\" d=\"", f);
    for (c = 0; c <= n; c++) {
        double k = M * c / n;
        fprintf(f, "%s%.2f %.2f", c ? "L" : "M", ax_x(a, k), ax_y(a, rp_map_position(map, k)));
    }
    fputs("\"/>\n", f);
}

/* The velocity curve over [0, D] frames of its own time axis. */
static void velocity(FILE *f, const axis *a, const rp_map *map, const double *t, const double *v,
                     size_t n, int smooth)
{
    size_t j;
    int c;
    double y1 = ax_y(a, 1.0);
    if (1.0 >= a->v0 && 1.0 <= a->v1)
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" class=\"unit\"/>\n",
                a->x0, y1, a->x1, y1);
    if (0.0 > a->v0)
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" class=\"zero\"/>\n",
                a->x0, ax_y(a, 0.0), a->x1, ax_y(a, 0.0));
    /* the polygon through the breakpoints, held at both ends */
    fprintf(f, "<path class=\"%s\" d=\"M%.2f %.2f", smooth ? "polygon" : "curve", a->x0,
            ax_y(a, n ? (t[0] > a->f0 ? v[0] : rp_map_velocity(map, a->f0)) : 1.0));
    for (j = 0; j < n; j++)
        if (t[j] >= a->f0 && t[j] <= a->f1)
            fprintf(f, "L%.2f %.2f", ax_x(a, t[j]), ax_y(a, v[j]));
    fprintf(f, "L%.2f %.2f\"/>\n", a->x1,
            ax_y(a, n && t[n - 1] < a->f1 ? v[n - 1] : rp_map_velocity(map, a->f1)));
    if (smooth) {
        /* the smooth curve, from the map itself, every half pixel */
        fputs("<path class=\"curve\" d=\"", f);
        for (c = 0; c <= 2 * (int)PW; c++) {
            double fr = a->f0 + (a->f1 - a->f0) * c / (2 * PW);
            fprintf(f, "%s%.2f %.2f", c ? "L" : "M", ax_x(a, fr),
                    ax_y(a, rp_map_velocity(map, fr)));
        }
        fputs("\"/>\n", f);
    }
    for (j = 0; j < n; j++)
        if (t[j] >= a->f0 && t[j] <= a->f1)
            fprintf(f, "<circle class=\"breakpoint\" data-t=\"%.17g\" data-v=\"%.17g\" "
                       "cx=\"%.2f\" cy=\"%.2f\" r=\"3.5\"/>\n",
                    t[j], v[j], ax_x(a, t[j]), ax_y(a, v[j]));
}

/* The value range both signal panels share, a little wider. */
static void value_range(const plot *p, double *lo, double *hi)
{
    size_t i;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (i = 0; i < p->in.n; i++) {
        *lo = p->in.lo[i] < *lo ? p->in.lo[i] : *lo;
        *hi = p->in.hi[i] > *hi ? p->in.hi[i] : *hi;
    }
    for (i = 0; i < p->out.n; i++) {
        *lo = p->out.lo[i] < *lo ? p->out.lo[i] : *lo;
        *hi = p->out.hi[i] > *hi ? p->out.hi[i] : *hi;
    }
    if (!(*lo <= *hi)) {
        *lo = -1;
        *hi = 1;
    } else if (half_span(*lo, *hi) < 0.5e-12 * (fabs(*hi) + 1)) {
        double d = fabs(*hi) > 0 ? 0.5 * fabs(*hi) : 1;
        *lo -= d;
        *hi += d;
    } else {
        double d = 0.12 * half_span(*lo, *hi);
        *lo -= d;
        *hi += d;
    }
    /* widened, a range near the doubles' own stays finite */
    *lo = *lo < -DBL_MAX ? -DBL_MAX : *lo;
    *hi = *hi > DBL_MAX ? DBL_MAX : *hi;
}

static void set_axis(axis *a, int panel, double f1, double v0, double v1, double rate)
{
    a->f0 = 0;
    a->f1 = f1 > 0 ? f1 : 1;
    a->x0 = LEFT;
    a->x1 = LEFT + PW;
    a->v0 = v0;
    a->v1 = v1;
    a->y1 = TOP + 30 + panel * BLOCK;
    a->y0 = a->y1 + PH;
    a->rate = rate;
}

int plot_write(plot *p, FILE *f, const rp_map *map, const plot_info *in)
{
    double *t, *v, lo, hi, vlo = 0, vhi = 1, N = (double)in->frames_in,
                           M = (double)in->frames_out;
    size_t nb = rp_map_breakpoints(map, NULL, NULL, 0), j;
    int out_mode = in->mode == RP_MODE_OUTPUT, smooth = in->curve == RP_CURVE_SMOOTH, c;
    axis a;
    char title[1200], sub[256];
    /* every breakpoint (a file may have a million) */
    t = malloc((nb ? nb : 1) * sizeof *t);
    v = malloc((nb ? nb : 1) * sizeof *v);
    if (!t || !v) {
        free(t);
        free(v);
        errno = ENOMEM;
        return -1;
    }
    rp_map_breakpoints(map, t, v, nb);
    env_finish(&p->in);
    env_finish(&p->out);
    value_range(p, &lo, &hi);
    for (j = 0; j < nb; j++) {
        vlo = v[j] < vlo ? v[j] : vlo;
        vhi = v[j] > vhi ? v[j] : vhi;
    }
    if (smooth) /* the smooth curve stays inside the points' range */
        for (c = 0; c <= 200; c++) {
            double x = rp_map_velocity(map, (out_mode ? M : N) * c / 200);
            vlo = x < vlo ? x : vlo;
            vhi = x > vhi ? x : vhi;
        }
    vhi += 0.08 * (vhi - vlo);
    if (vlo < 0)
        vlo -= 0.08 * (vhi - vlo);
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
               "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n",
            WIDTH, TOP + 4 * BLOCK + 20, WIDTH, TOP + 4 * BLOCK + 20);
    fputs("<style>.frame{fill:none;stroke:#555;stroke-width:1}"
          ".tick{stroke:#555}.grid{stroke:#e4e4e4}.tick-label{font-size:12px;fill:#333}"
          ".tick-frame{font-size:10px;fill:#777}.warp{fill:none;stroke:#2a7a3b;stroke-width:2}"
          ".axis-label{font-size:12px;fill:#555}.panel-title{font-size:14px;fill:#111}"
          ".title{font-size:17px;font-weight:bold}.subtitle{font-size:13px;fill:#444}"
          ".region-label{font-size:12px;fill:#345}"
          ".signal{fill:none;stroke:#1f4e8c;stroke-width:1.2}"
          ".curve{fill:none;stroke:#b5381f;stroke-width:2}"
          ".polygon{fill:none;stroke:#999;stroke-width:1;stroke-dasharray:4 3}"
          ".breakpoint{fill:#fff;stroke:#b5381f;stroke-width:1.5}"
          ".unit{stroke:#888;stroke-dasharray:6 4}.zero{stroke:#555}</style>\n"
          "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n", f);
    snprintf(title, sizeof title, "%s retimed by %s", in->input, in->velocity);
    label(f, LEFT, 26, "start", "title", title);
    if (in->rate > 0)
        snprintf(sub, sizeof sub, "%s mode, %s curve: %lld frames (%.3f s) in, %lld frames "
                 "(%.3f s) out, at %g Hz", out_mode ? "output" : in->mode == RP_MODE_PAPER
                 ? "paper" : "source", smooth ? "smooth" : "linear", in->frames_in,
                 N / in->rate, in->frames_out, M / in->rate, in->rate);
    else
        snprintf(sub, sizeof sub, "%s mode, %s curve: %lld frames in, %lld frames out",
                 out_mode ? "output" : in->mode == RP_MODE_PAPER ? "paper" : "source",
                 smooth ? "smooth" : "linear", in->frames_in, in->frames_out);
    label(f, LEFT, 46, "start", "subtitle", sub);

    /* Figs. 4 and 5: the input and the regions over it */
    set_axis(&a, 0, N, lo, hi, in->rate);
    snprintf(title, sizeof title, out_mode ? "Input: %s" : "Input: %s, with the regions of "
             "the velocity curve", p->name);
    panel_begin(f, "input", title, &a);
    if (!out_mode)
        regions(f, &a, map, 0);
    signal(f, &a, &p->in);
    panel_end(f, &a);
    if (ferror(f))
        goto end;   /* a full disk: stop at the first failed write */

    /* Fig. 3: the curve */
    set_axis(&a, 1, out_mode ? M : N, vlo, vhi, in->rate);
    panel_begin(f, "velocity", out_mode ? "Velocity over the output's time (0 holds, below 0 "
                "plays backwards)" : smooth ? "Velocity: the smooth curve through the "
                "breakpoints (dashed: the polygon)" : "Velocity over the source's time, "
                "breakpoints marked", &a);
    regions(f, &a, map, 0);
    velocity(f, &a, map, t, v, nb, smooth);
    panel_end(f, &a);
    if (ferror(f))
        goto end;

    /* Fig. 6: the result, regions through tau */
    set_axis(&a, 2, M, lo, hi, in->rate);
    snprintf(title, sizeof title, out_mode ? "Output: %s, over the output's time" : "Output: "
             "%s, over the output's time, the regions mapped through tau", p->name);
    panel_begin(f, "output", title, &a);
    regions(f, &a, map, 1);
    signal(f, &a, &p->out);
    panel_end(f, &a);
    if (ferror(f))
        goto end;

    /* the time warp: source frame against output frame */
    set_axis(&a, 3, M, 0, N > 1 ? N - 1 : 1, in->rate);
    panel_begin(f, "warp", "Time warp: the source frame each output frame shows (dashed: "
                "v = 1)", &a);
    regions(f, &a, map, 1);
    warp(f, &a, map, M);
    panel_end(f, &a);
    fputs("</svg>\n", f);
end:
    free(t);
    free(v);
    return ferror(f) ? -1 : 0;
}
