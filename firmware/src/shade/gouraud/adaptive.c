/* SPDX-License-Identifier: MIT */
/* adaptive (method G5): model only what the triangle needs. Per triangle the largest
 * specular term is found exactly for normals interpolated linearly (peak.h): 1 when H lies
 * in the cone of the vertex normals, else the largest of the vertices and the edge maxima
 * (t* of G4). Where ks * max(N.H)^n * 255 stays below QS_CFG_SHADE_ADAPTIVE_SPEC_Q16
 * (default 1/2 of 1/255) the triangle is shaded diffuse-only by gouraud-incr (vertex colours
 * C (ka + kd max(0, N.L)), the specular term dropped: at most that threshold of error from
 * it); otherwise by phong, or gouraud-highlight when QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT.
 * Conservative where the analysis cannot be trusted: a zero vertex normal, or normals not in
 * an open hemisphere (the interpolated normal may pass through zero), take the specular
 * path; the peak cosine is raised by 2^-20 before the power (the fixed-point cosines and t*
 * are exact to a few 2^-30: the margin covers them at n = 1000 with 30x to spare). */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "adaptive.h"
#include "gouraud_incr.h"
#if QS_CFG_METHOD_ADAPTIVE
#include "../kernel/peak.h"

#define AD_COS_MARGIN_Q30 (1 << 10)

bool qs_adaptive_specular(const qs_light *light, const qs_material *mat, const int32_t n_q29[3][3])
{
    if (mat->ks == 0) return false;
    qs_vec3_q30 u[3];
    for (int i = 0; i < 3; i++)
        if (qs_vec3_normalize_q30(n_q29[i][0], n_q29[i][1], n_q29[i][2], &u[i]) != QS_OK) return true;
    bool pointed;
    int64_t c = (int64_t)qs_peak_triangle(u, &light->h, &pointed) + AD_COS_MARGIN_Q30;
    if (!pointed) return true;
    if (c > QS_Q30_ONE) c = QS_Q30_ONE;
    int32_t diff, spec;
    qs_light_terms(mat, 0, (q1_30_t)c, &diff, &spec);
    /* the specular part of qs_light_combine, Q16 of the 0..255 scale */
    int64_t s_q16 = (255 * (int64_t)spec + (1 << 7)) >> 8;
    return s_q16 >= QS_CFG_SHADE_ADAPTIVE_SPEC_Q16;
}

void qs_shade_adaptive(const qs_tri_job *job, const qs_tri_in *in)
{
    if (qs_adaptive_specular(in->light, in->mat, in->n_q29)) {
#if QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT
        qs_shade_gouraud_highlight(job, in);
#else
        qs_shade_phong(job, in);
#endif
        return;
    }
    uint32_t lit[3][3];
    for (int i = 0; i < 3; i++) {
        /* the specular term is dropped here: only the diffuse factor is computed */
        const int32_t diff = qs_light_normal_diffuse(in->light, in->mat, in->n_q29[i][0], in->n_q29[i][1], in->n_q29[i][2]);
        qs_light_combine(in->rgb_q16[i], diff, 0, lit[i]);
    }
    qs_incr_draw(job, (const uint32_t(*)[3])lit);
}
#endif
