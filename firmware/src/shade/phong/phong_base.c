/* SPDX-License-Identifier: MIT */
/* The Phong family's base (phong_base.h): plane setup. */
#include "qshade/config.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_NEED_PHONG_BASE

/* The constants of qs_phong_lit_const's kernel. */
typedef struct {
    int32_t diff_q24;
    int64_t spec_q16;
} lit_k;

/* One channel of the fixed-normal pixel from the base colour c (Q16.16, as the kernels hold it:
 * uint32, widened unsigned) */
QS_INLINE uint32_t lit_chan(uint32_t c, int32_t diff_q24, int64_t spec_q16)
{
    const int64_t v = (((int64_t)c * diff_q24 + ((int64_t)1 << 23)) >> 24) + spec_q16;
    const uint32_t o = v > (255 << 16) ? (255u << 16) : (uint32_t)v;
    return ((o + 128u) >> 8) + QS_PACK_BIAS_Q8;
}

QS_INLINE void lit_colour(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    const lit_k *k = u->k;
    c[0] = lit_chan(u->v[0], k->diff_q24, k->spec_q16);
    c[1] = lit_chan(u->v[1], k->diff_q24, k->spec_q16);
    c[2] = lit_chan(u->v[2], k->diff_q24, k->spec_q16);
}
QS_INLINE void lit_advance(void *run)
{
    qs_prun *u = run;
    u->v[0] += u->d[0], u->v[1] += u->d[1], u->v[2] += u->d[2];
}

void qs_phong_lit_const(const qs_tri_job *job, const uint32_t rgb_q16[3][3], int32_t diff_q24, int64_t spec_q16)
{
    if (qs_rgb3_equal(rgb_q16)) { /* one colour: the colour planes are constant too */
        uint32_t f[3];
        for (int k = 0; k < 3; k++) f[k] = lit_chan(rgb_q16[0][k], diff_q24, spec_q16);
        qs_fill_q8(job, f);
        return;
    }
    qs_plane col[3];
    for (int k = 0; k < 3; k++) {
        int32_t c[3] = {(int32_t)rgb_q16[0][k], (int32_t)rgb_q16[1][k], (int32_t)rgb_q16[2][k]};
        qs_plane_fit(&col[k], &job->basis, c); /* qs_phong_planes' colour planes */
    }
    const lit_k k = {diff_q24, spec_q16};
    /* the shared loop only (format, dither, depth test per pixel): loops of their own per format
     * would take 6.6 KB more of Cortex-M0+ flash (-Os) for a kernel only a faceted triangle of
     * several colours uses, to save 25 of the 170 instructions per pixel it costs there
     * (sphere-bench --facets, phong: 614 in the general path; docs/scene-cost.md) */
    qs_tri_walk_raw(job, col, 3, &k, lit_colour, lit_advance, QS_WALK_ALL, 0u, false);
}

bool qs_phong_const_terms(const qs_tri_job *job, const qs_tri_in *in, int32_t *diff_q24, int64_t *spec_q16)
{
    if (!qs_job_shortcuts(job) || !qs_n3_equal(in->n_q29)) return false;
    const int32_t *n = in->n_q29[0];
    int32_t spec = 0;
    if (qs_job_spec(job, in->mat)) qs_light_normal_terms(in->light, in->mat, n[0], n[1], n[2], diff_q24, &spec);
    else *diff_q24 = qs_light_normal_diffuse(in->light, in->mat, n[0], n[1], n[2]);
    *spec_q16 = (255 * (int64_t)spec + (1 << 7)) >> 8; /* qs_light_combine's */
    return true;
}

void qs_phong_planes(qs_plane pl[3], qs_plane col[3], const qs_plane_basis *b, const int32_t n_q29[3][3],
                     const uint32_t rgb_q16[3][3], int32_t n_shift)
{
    for (int k = 0; k < 3; k++) {
        int32_t val[3];
        for (int i = 0; i < 3; i++)
            val[i] = n_shift >= 0 ? qs_u2s((uint32_t)n_q29[i][k] << n_shift) : n_q29[i][k] >> -n_shift;
        qs_plane_fit(&pl[k], b, val);
        /* a channel equal at the three vertices: the plane qs_plane_fit gives equal values (its
         * gradients' numerators are 0: v_ref = v0, dx = dy = 0), without its divisions */
        if (rgb_q16[0][k] == rgb_q16[1][k] && rgb_q16[0][k] == rgb_q16[2][k]) {
            col[k].v_ref = rgb_q16[0][k], col[k].dx = 0, col[k].dy = 0;
            col[k].ref_x = b->ref_x, col[k].ref_y = b->ref_y;
            continue;
        }
        int32_t c[3] = {(int32_t)rgb_q16[0][k], (int32_t)rgb_q16[1][k], (int32_t)rgb_q16[2][k]};
        qs_plane_fit(&col[k], b, c);
    }
}
#endif
