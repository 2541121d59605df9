/* SPDX-License-Identifier: MIT */
/* gouraud-sierpinski (method G2): the triangle is cut at its edge midpoints into four lanes,
 *   T1 = (A, Mab, Mca), T2 = (Mab, B, Mbc), T3 = (Mca, Mbc, C), T4 = (Mbc, Mca, Mab),
 * T1..T3 half-size translates of the triangle, T4 turned by 180 degrees. Each lane is walked
 * by the rasterizer with one more sub-pixel bit (2^-5 px), where every midpoint is exact:
 * the lanes then partition the triangle exactly, and the walker's rule (a centre is covered
 * when the point moved by an infinitesimal (e, e^2) is inside) gives every pixel of the
 * plain walk to exactly one lane - also on the inner edges, whatever their slope, and on
 * T4's edges, where a reflected copy of T1 would flip its tie pixels. Values come from the
 * whole triangle's gouraud-incr planes (modulo 2^32, exact at every pixel), so they are
 * bit-identical to gouraud-incr.
 *
 * Lanes replay T1's steps: the edges of all four lanes are parallel to the triangle's, so
 * their DDAs share step_px / step_err / den and differ only in the start remainder (equal
 * start remainders when the vertices sit on the 2-px grid: then T2, T3 are exact pixel
 * translates of T1). A 4-lane machine steps them in lockstep; this scalar code walks the
 * lanes one after the other. Triangles under 2 * QS_CFG_SHADE_SIERPINSKI_MIN_ROWS rows are
 * not split: four walks cost four edge setups and about twice the spans (every row of the
 * triangle crosses two lanes), which only pays where lanes run in parallel, and there only
 * when a lane's spans are long enough to amortize the per-span work
 * (docs/gouraud-family.md). */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../kernel/fill.h"
#include "../method.h"
#include "../needs.h"
#include "gouraud_incr.h"
#include "qshade/introspect.h"
#if QS_CFG_METHOD_GOURAUD_SIERPINSKI

static qs_pt_q4 pt(int32_t x, int32_t y)
{
    qs_pt_q4 p;
    p.x_q4 = x, p.y_q4 = y;
    return p;
}

/* The four lanes of t in 2^-5 px: doubled vertices and edge sums (|.| <= 2 * 2^19, raster.h). */
static void lanes_q5(const qs_raster_tri *t, qs_pt_q4 lane[4][3])
{
    const qs_pt_q4 *v = t->v;
    qs_pt_q4 a = pt(2 * v[0].x_q4, 2 * v[0].y_q4), b = pt(2 * v[1].x_q4, 2 * v[1].y_q4);
    qs_pt_q4 c = pt(2 * v[2].x_q4, 2 * v[2].y_q4);
    qs_pt_q4 mab = pt(v[0].x_q4 + v[1].x_q4, v[0].y_q4 + v[1].y_q4);
    qs_pt_q4 mbc = pt(v[1].x_q4 + v[2].x_q4, v[1].y_q4 + v[2].y_q4);
    qs_pt_q4 mca = pt(v[2].x_q4 + v[0].x_q4, v[2].y_q4 + v[0].y_q4);
    lane[0][0] = a, lane[0][1] = mab, lane[0][2] = mca;
    lane[1][0] = mab, lane[1][1] = b, lane[1][2] = mbc;
    lane[2][0] = mca, lane[2][1] = mbc, lane[2][2] = c;
    lane[3][0] = mbc, lane[3][1] = mca, lane[3][2] = mab;
}

bool qs_sierpinski_splits(const qs_raster_tri *t)
{
    /* the triangle's height in 28.4 (sorted vertices, < 2^20): band-independent on purpose */
    return t->v[2].y_q4 - t->v[0].y_q4 >= 2 * QS_CFG_SHADE_SIERPINSKI_MIN_ROWS * QS_SUBPIXEL_ONE;
}

void qs_shade_gouraud_sierpinski(const qs_tri_job *job, const qs_tri_in *in)
{
    if (qs_fill_if_one_colour(job, in->rgb_q16)) return; /* the lanes' planes are constant */
    qs_incr_st g;
    qs_incr_setup(&g, job, in->rgb_q16);
    if (!qs_sierpinski_splits(job->t)) {
        qs_raster_walk(job->t, qs_incr_span, &g);
        return;
    }
    qs_pt_q4 lane[4][3];
    lanes_q5(job->t, lane);
    for (int k = 0; k < 4; k++) {
        qs_raster_tri sub;
        /* cannot fail: coordinates within 2 * QS_COORD_MAX_Q4, the clip already checked */
        if (qs_raster_setup_fine(&sub, lane[k], QS_SUBPIXEL_BITS + 1, &job->t->clip) == QS_OK)
            qs_raster_walk(&sub, qs_incr_span, &g);
    }
}
#endif
