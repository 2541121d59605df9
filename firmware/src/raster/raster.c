/* SPDX-License-Identifier: MIT */
/* Triangle setup and exact scanline walking (see qshade/raster.h). */
#include "qshade/raster.h"

#include "qshade/fb.h"
#include "edge_q8.h"

/* Bounds used throughout (coordinates within +-QS_COORD_MAX_Q4 = +-524272 < 2^19):
 *   dx, dy of an edge      |.| < 2^20
 *   den = 16 * dy          < 2^24, fits int32
 *   numerators             < 2^41 in int64 (x*dy < 2^39, (yc - ya)*dx < 2^40)
 * With one more sub-pixel bit (qs_raster_setup_fine, 2^-5 px: coordinates < 2^20):
 *   dx, dy < 2^21, den = 32 * dy < 2^26, numerators < 2^43 (yc < 2^16 inside the clip).  */

int64_t qs_edge_q8(const qs_pt_q4 *a, const qs_pt_q4 *b, const qs_pt_q4 *c)
{
    return qs_edge_q8_inline(a, b, c);
}

/* ceil(n / d) for d > 0, exact for any int64 n. */
static int64_t ceil_div64(int64_t n, int64_t d)
{
    int64_t q = n / d;
    return (n % d > 0) ? q + 1 : q;
}

/* ceil(n / d) and floor(n / d) in 32 bits, d > 0: one hardware divide on Cortex-M3/M4/M7 and
 * RV32IM, a short libgcc call on Cortex-M0+, where a 64-bit division is a libgcc routine on
 * every 32-bit target. */
static int32_t ceil_div32(int32_t n, int32_t d)
{
    int32_t q = n / d;
    return (n - q * d > 0) ? q + 1 : q;
}

static int32_t floor_div32(int32_t n, int32_t d)
{
    int32_t q = n / d;
    return (n - q * d < 0) ? q - 1 : q;
}

/* First pixel row whose centre (one * (j + 1/2), one = 2^sub_bits) is >= y:
 * ceil((y - one/2) / one) = floor((y - one/2 + one - 1) / one), a shift (arithmetic for
 * negative values, as gcc and clang define >> on signed types), not a 64-bit division.
 * |y| <= 2^20: no overflow in int32. */
static int32_t row_at_or_below(int32_t y, int sub_bits)
{
    const int32_t one = (int32_t)1 << sub_bits;
    return (y - one / 2 + one - 1) >> sub_bits;
}

/* Start the DDA of edge a->b (a->y < b->y) at row j, coordinates in 1/one px:
 * px = ceil((x_cross(yc) - one/2) / one) = ceil(N / den) with
 * N = xa*dy + (yc - ya)*dx - (one/2)*dy, den = one*dy; row j+1 adds one*dx to N. */
static void edge_start(qs_edge_dda *e, const qs_pt_q4 *a, const qs_pt_q4 *b, int32_t j, int32_t one)
{
    int64_t dx = (int64_t)b->x_q4 - a->x_q4;
    int64_t dy = (int64_t)b->y_q4 - a->y_q4;
    int64_t yc = (int64_t)j * one + one / 2;
    int64_t den = dy * one;
    int64_t n = (int64_t)a->x_q4 * dy + (yc - a->y_q4) * dx - (one / 2) * dy;
    /* den < 2^26 and |dx * one| < 2^26 (bounds above): the step always in 32 bits; N in 32
     * bits when it fits (each of its two products is < 2^30 for an edge inside a 2048 px
     * viewport, so nearly always), else in 64. Exact either way: the same integers. */
    int64_t px = n >= INT32_MIN && n <= INT32_MAX ? ceil_div32((int32_t)n, (int32_t)den) : ceil_div64(n, den);
    int64_t step = floor_div32((int32_t)(dx * one), (int32_t)den);
    e->px = (int32_t)px;
    e->err = (int32_t)(px * den - n);
    e->step_px = (int32_t)step;
    e->step_err = (int32_t)(dx * one - step * den);
    e->den = (int32_t)den;
}

static bool pt_below(const qs_pt_q4 *a, const qs_pt_q4 *b)
{
    return a->y_q4 > b->y_q4 || (a->y_q4 == b->y_q4 && a->x_q4 > b->x_q4);
}

static bool coord_ok(const qs_pt_q4 *p, int32_t max)
{
    return p->x_q4 >= -max && p->x_q4 <= max && p->y_q4 >= -max && p->y_q4 <= max;
}

qs_err qs_raster_setup(qs_raster_tri *t, const qs_pt_q4 v[3], const qs_rect *clip)
{
    return qs_raster_setup_fine(t, v, QS_SUBPIXEL_BITS, clip);
}

qs_err qs_raster_setup_fine(qs_raster_tri *t, const qs_pt_q4 v[3], int sub_bits, const qs_rect *clip)
{
    if (!t || !v || !clip) return QS_EINVAL;
    if (sub_bits < QS_SUBPIXEL_BITS || sub_bits > QS_SUBPIXEL_BITS + 1) return QS_EINVAL;
    const int32_t max = QS_COORD_MAX_Q4 << (sub_bits - QS_SUBPIXEL_BITS);
    for (int k = 0; k < 3; k++)
        if (!coord_ok(&v[k], max)) return QS_ERANGE;
    if (clip->x0 < 0 || clip->y0 < 0 || clip->x1 > QS_FB_MAX_DIM || clip->y1 > QS_FB_MAX_DIM ||
        clip->x0 > clip->x1 || clip->y0 > clip->y1)
        return QS_ERANGE;

    uint8_t o[3];
    o[0] = 0, o[1] = 1, o[2] = 2; /* not an initializer: gcc may turn that into memcpy */
    /* three-element sort by (y, x): deterministic order, so shared edges walk identically */
    if (pt_below(&v[o[0]], &v[o[1]])) { uint8_t s = o[0]; o[0] = o[1]; o[1] = s; }
    if (pt_below(&v[o[1]], &v[o[2]])) { uint8_t s = o[1]; o[1] = o[2]; o[2] = s; }
    if (pt_below(&v[o[0]], &v[o[1]])) { uint8_t s = o[0]; o[0] = o[1]; o[1] = s; }
    /* field by field: a struct copy may become a memcpy call, which freestanding code lacks */
    for (int k = 0; k < 3; k++) {
        t->order[k] = o[k];
        t->v[k].x_q4 = v[o[k]].x_q4;
        t->v[k].y_q4 = v[o[k]].y_q4;
    }
    t->clip.x0 = clip->x0;
    t->clip.y0 = clip->y0;
    t->clip.x1 = clip->x1;
    t->clip.y1 = clip->y1;
    t->sub_bits = (uint8_t)sub_bits;
    t->det_q8 = qs_edge_q8(&t->v[0], &t->v[1], &t->v[2]);
    /* det > 0: v1 lies right of the long edge v0->v2 (y down), so that edge is the left one */
    t->long_edge_left = t->det_q8 > 0;
    t->row0 = row_at_or_below(t->v[0].y_q4, sub_bits);
    t->row1 = row_at_or_below(t->v[2].y_q4, sub_bits);
    t->row_mid = row_at_or_below(t->v[1].y_q4, sub_bits);
    if (t->row0 < clip->y0) t->row0 = clip->y0;
    if (t->row1 > clip->y1) t->row1 = clip->y1;
    t->empty = t->det_q8 == 0 || t->row0 >= t->row1 || clip->x0 >= clip->x1;
    return QS_OK;
}

/* Walk rows [j0, j1) between edges l and r, emitting clipped, non-empty spans. */
static void walk_part(const qs_raster_tri *t, qs_edge_dda *l, qs_edge_dda *r, int32_t j0,
                      int32_t j1, qs_span_fn fn, void *user)
{
    qs_span s;
    for (int32_t j = j0; j < j1; j++) {
        s.x0 = l->px < t->clip.x0 ? t->clip.x0 : l->px;
        s.x1 = r->px > t->clip.x1 ? t->clip.x1 : r->px;
        if (s.x0 < s.x1) {
            s.y = j;
            fn(user, &s);
        }
        (void)qs_edge_step(l);
        (void)qs_edge_step(r);
    }
}

void qs_raster_walk(const qs_raster_tri *t, qs_span_fn fn, void *user)
{
    if (!t || t->empty || !fn) return;
    const qs_pt_q4 *v = t->v;
    int32_t mid = t->row_mid;
    if (mid < t->row0) mid = t->row0;
    if (mid > t->row1) mid = t->row1;

    const int32_t one = (int32_t)1 << t->sub_bits;
    qs_edge_dda lng, shrt;
    edge_start(&lng, &v[0], &v[2], t->row0, one);
    qs_edge_dda *l = t->long_edge_left ? &lng : &shrt;
    qs_edge_dda *r = t->long_edge_left ? &shrt : &lng;
    if (t->row0 < mid) {
        edge_start(&shrt, &v[0], &v[1], t->row0, one);
        walk_part(t, l, r, t->row0, mid, fn, user);
    }
    if (mid < t->row1) {
        edge_start(&shrt, &v[1], &v[2], mid, one);
        walk_part(t, l, r, mid, t->row1, fn, user);
    }
}

void qs_raster_edges_start(const qs_raster_tri *t, qs_raster_edges *e)
{
    const qs_pt_q4 *v = t->v;
    int32_t mid = t->row_mid;
    if (mid < t->row0) mid = t->row0;
    if (mid > t->row1) mid = t->row1;
    const int32_t one = (int32_t)1 << t->sub_bits;
    e->j0 = t->row0, e->jm = mid, e->j1 = t->row1;
    e->long_left = t->long_edge_left;
    edge_start(&e->lng, &v[0], &v[2], t->row0, one);
    if (t->row0 < mid) edge_start(&e->top, &v[0], &v[1], t->row0, one);
    if (mid < t->row1) edge_start(&e->bot, &v[1], &v[2], mid, one);
}
