/* SPDX-License-Identifier: MIT */
/* phong: the per-pixel baseline, the Phong family's base kernel as it stands (phong_base.h):
 * per pixel the interpolated normal normalized (rsqrt, no division), N.L and N.H, exact t^n,
 * the lighting formula with the interpolated base colour. Everything the faster Phong
 * methods are measured against. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_NEED_PHONG

typedef struct {
    const qs_tri_job *job;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];  /* normal components */
    qs_plane col[3]; /* base colour per channel, Q16.16 */
    bool spec;       /* qs_job_spec */
} phong_st;

static void phong_span(void *user, const qs_span *s)
{
    const phong_st *p = user;
    qs_phong_run run;
    qs_phong_run_at(&run, p->light, p->mat, p->pl, p->col, s, p->spec);
    qs_span_emit(p->job, s, &run, qs_phong_colour, qs_phong_advance);
}

void qs_shade_phong(const qs_tri_job *job, const qs_tri_in *in)
{
    int32_t diff;
    int64_t spec;
    if (qs_phong_const_terms(job, in, &diff, &spec)) { /* faceted: every pixel's terms are these */
        qs_phong_lit_const(job, in->rgb_q16, diff, spec);
        return;
    }
    phong_st p;
    p.job = job;
    p.light = in->light;
    p.mat = in->mat;
    qs_phong_planes(p.pl, p.col, &job->basis, in->n_q29, in->rgb_q16, 0);
    p.spec = qs_job_spec(job, in->mat); /* ks = 0: the same pixels without N.H and the power */
    qs_raster_walk(job->t, phong_span, &p);
}
#endif
