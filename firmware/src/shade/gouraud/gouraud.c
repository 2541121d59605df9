/* SPDX-License-Identifier: MIT */
/* gouraud: the classic baseline. Colours are interpolated down both edges (one slope per edge
 * and channel, fixed per triangle), then along each span with one division per span and
 * channel. Error <= 1/32 of an 8-bit step plus edge rounding (truncated slopes, 2^-16). */
#include "qshade/config.h"
#include "../method.h" /* (also keeps the unit non-empty when the method is compiled out) */
#if QS_CFG_METHOD_GOURAUD
#include "../kernel/span.h"
#include "../kernel/fill.h"
#include "../needs.h"

/* one edge a->b with ya < yb: x and colour as functions of the row centre */
typedef struct {
    int64_t x0_q28, dxdy_q24; /* x in sub-pixel * 2^24; slope per sub-pixel row */
    int64_t i0[3], didy_q16[3];
    int32_t y0_q4;
} edge_interp;

typedef struct {
    const qs_tri_job *job;
    edge_interp e[3]; /* 0: v0-v2 (long), 1: v0-v1, 2: v1-v2 */
} gouraud_st;

typedef struct { uint32_t r, g, b, dr, dg, db; } gouraud_run;

static void edge_interp_setup(edge_interp *e, const qs_pt_q4 *a, const qs_pt_q4 *b,
                              const uint32_t ia[3], const uint32_t ib[3])
{
    int64_t dy = b->y_q4 - a->y_q4;
    if (dy <= 0) dy = 1; /* horizontal edges are never walked: any slope will do */
    e->y0_q4 = a->y_q4;
    e->x0_q28 = (int64_t)a->x_q4 * (1 << 24);
    e->dxdy_q24 = ((int64_t)(b->x_q4 - a->x_q4) * (1 << 24)) / dy; /* |.| < 2^45 */
    for (int k = 0; k < 3; k++) {
        e->i0[k] = ia[k];
        e->didy_q16[k] = (((int64_t)ib[k] - ia[k]) * 65536) / dy; /* |.| < 2^41 */
    }
}

/* x (q28) and colours (biased Q16) where the edge crosses row centre yc (q4) */
static int64_t edge_at(const edge_interp *e, int32_t yc_q4, int64_t col[3])
{
    int64_t t = yc_q4 - e->y0_q4; /* in [0, dy): slope * t <= |b - a| * 2^24 < 2^45 */
    for (int k = 0; k < 3; k++) col[k] = e->i0[k] + ((e->didy_q16[k] * t) >> 16);
    return e->x0_q28 + e->dxdy_q24 * t;
}

/* Span start values and slopes from the edge crossings of row s->y. */
static void gouraud_start(const gouraud_st *g, const qs_span *s, gouraud_run *run)
{
    const qs_raster_tri *t = g->job->t;
    int32_t yc = s->y * QS_SUBPIXEL_ONE + QS_SUBPIXEL_ONE / 2;
    const edge_interp *shrt = yc < t->v[1].y_q4 ? &g->e[1] : &g->e[2];
    const edge_interp *el = t->long_edge_left ? &g->e[0] : shrt;
    const edge_interp *er = t->long_edge_left ? shrt : &g->e[0];
    int64_t cl[3], cr[3];
    int64_t xl = edge_at(el, yc, cl), xr = edge_at(er, yc, cr);
    int64_t w = xr - xl > 0 ? xr - xl : 1; /* > 0 whenever the span is non-empty */
    int64_t off = ((int64_t)s->x0 * QS_SUBPIXEL_ONE + QS_SUBPIXEL_ONE / 2) * (1 << 24) - xl;
    uint32_t v[3], dv[3];
    for (int k = 0; k < 3; k++) {
        /* the division per span: Q16 per pixel (1 px = 2^28 q28 units); |dI| * 2^28 < 2^53,
         * and slope * off <= |dI| * 2^28 since 0 <= off <= w */
        int64_t slope = ((cr[k] - cl[k]) * ((int64_t)1 << 28)) / w;
        dv[k] = (uint32_t)slope;
        v[k] = (uint32_t)(cl[k] + ((slope * off) >> 28));
    }
    run->r = v[0], run->g = v[1], run->b = v[2];
    run->dr = dv[0], run->dg = dv[1], run->db = dv[2];
}

QS_INLINE void gouraud_colour(void *run, uint32_t c[3])
{
    const gouraud_run *u = run;
    c[0] = u->r >> 8, c[1] = u->g >> 8, c[2] = u->b >> 8;
}
QS_INLINE void gouraud_advance(void *run)
{
    gouraud_run *u = run;
    u->r += u->dr, u->g += u->dg, u->b += u->db;
}

static void gouraud_span(void *user, const qs_span *s)
{
    const gouraud_st *g = user;
    gouraud_run run;
    gouraud_start(g, s, &run);
    qs_span_emit(g->job, s, &run, gouraud_colour, gouraud_advance);
}

void qs_shade_gouraud(const qs_tri_job *job, const qs_tri_in *in)
{
    /* one colour: every edge and span slope is 0, each pixel (c + QS_PLANE_BIAS_Q16) >> 8 */
    if (qs_fill_if_one_colour(job, in->rgb_q16)) return;
    gouraud_st g;
    const qs_raster_tri *t = job->t;
    uint32_t c[3][3];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) c[i][k] = in->rgb_q16[t->order[i]][k] + QS_PLANE_BIAS_Q16;
    g.job = job;
    edge_interp_setup(&g.e[0], &t->v[0], &t->v[2], c[0], c[2]);
    edge_interp_setup(&g.e[1], &t->v[0], &t->v[1], c[0], c[1]);
    edge_interp_setup(&g.e[2], &t->v[1], &t->v[2], c[1], c[2]);
    qs_raster_walk(t, gouraud_span, &g);
}
#endif
