/* SPDX-License-Identifier: MIT */
/* gouraud-incr (method G1): per channel one plane, constant increments dI/dx, dI/dy fixed once
 * per triangle; the fused walker carries the planes down the left edge and adds dI/dx per
 * pixel. No division after setup. Error <= 1/32 of an 8-bit step inside a 2048 px clip
 * (raster.h plane bound: 0.5 + 2048 units of 2^-16). The state and span are shared with the
 * methods built on G1 (gouraud_incr.h). */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../kernel/span_simd.h"
#include "../kernel/fill.h"
#include "../method.h"
#include "../needs.h"
#include "gouraud_incr.h"
#if QS_NEED_INCR

void qs_incr_setup(qs_incr_st *g, const qs_tri_job *job, const uint32_t rgb_q16[3][3])
{
    g->job = job;
    for (int k = 0; k < 3; k++) {
        int32_t val[3];
        for (int i = 0; i < 3; i++) val[i] = (int32_t)(rgb_q16[i][k] + QS_PLANE_BIAS_Q16);
        qs_plane_fit(&g->pl[k], &job->basis, val);
    }
}

/* The kernel, over a qs_prun (span.h) of the three biased Q8.16 colour planes. RGB888 takes
 * the bytes straight from the planes: the quantizer's rounding and bias, (floor(V / 2^8) +
 * 128 - QS_PACK_BIAS_Q8) >> 8 = (V + (128 - QS_PACK_BIAS_Q8) 2^8) >> 16 exactly (nested
 * floors), folded into the planes' constant (a constant added to every vertex value moves
 * v_ref by exactly that and leaves the steps: the same pixels, one shift per channel). */
#define INCR_888_FOLD_Q16 ((128u - QS_PACK_BIAS_Q8) << 8)

QS_INLINE void incr_colour_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    c[0] = u->v[0] >> 8, c[1] = u->v[1] >> 8, c[2] = u->v[2] >> 8;
}
QS_INLINE void incr_bytes_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run; /* V + fold <= (255.5 << 16) + 2^15: the byte, no mask needed */
    c[0] = u->v[0] >> 16, c[1] = u->v[1] >> 16, c[2] = u->v[2] >> 16;
}
QS_INLINE void incr_advance_w(void *run)
{
    qs_prun *u = run;
    u->v[0] += u->d[0], u->v[1] += u->d[1], u->v[2] += u->d[2];
}

/* One span through the per-span loop (the methods that cut gouraud-incr's triangle into lanes
 * or leaves): the same kernel, its run started at the span's first pixel. */
void qs_incr_span(void *user, const qs_span *s)
{
    const qs_incr_st *g = user;
    qs_prun run;
    for (int k = 0; k < 3; k++) run.v[k] = qs_plane_at(&g->pl[k], s->x0, s->y), run.d[k] = g->pl[k].dx;
    run.k = 0;
    qs_span_emit(g->job, s, &run, incr_colour_w, incr_advance_w);
}

void qs_incr_draw(const qs_tri_job *job, const uint32_t rgb_q16[3][3])
{
    if (qs_fill_if_one_colour(job, rgb_q16)) return; /* constant planes: the same pixels */
    qs_incr_st g;
    qs_incr_setup(&g, job, rgb_q16);
    if (QS_CFG_FB_RGB888 && job->fb->format == QS_FMT_RGB888) {
        for (int k = 0; k < 3; k++) g.pl[k].v_ref += INCR_888_FOLD_Q16;
        qs_tri_walk_rgb3(job, g.pl, 3, 0, qs_prun_start_none, incr_bytes_w, incr_advance_w, QS_WALK_888,
                         QS_WALK_FAST, true);
        return;
    }
    /* RGB888 went above: every other format (all of them when RGB888 is compiled out); the SIMD
     * head (span_simd.h: the same kernel, 4 px a step) where the ISA has one */
    qs_tri_walk_rgb3(job, g.pl, 3, 0, qs_prun_start_none, incr_colour_w, incr_advance_w,
                     QS_CFG_FB_RGB888 ? QS_WALK_ALL & ~QS_WALK_888 : QS_WALK_ALL, QS_WALK_FAST, false);
}

void qs_shade_gouraud_incr(const qs_tri_job *job, const qs_tri_in *in)
{
    qs_incr_draw(job, in->rgb_q16);
}
#endif
