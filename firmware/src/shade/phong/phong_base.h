/* SPDX-License-Identifier: MIT */
/* Internal: the Phong family's base - a triangle's normal and base-colour planes and phong's
 * exact per-pixel lighting over them, written once for every Phong-family method.
 *
 * Normals are interpolated as exact planes (Q2.29, modulo 2^32; their length does not matter:
 * normalized per pixel), the base colour C per channel (Q16.16) too, so per-vertex colours
 * work. The exact pixel: normalize (rsqrt), N.L and N.H, t^n (or mat->spec), the lighting
 * formula, rounded to the biased Q8.8 of fb/pack.h. */
#ifndef QSHADE_SRC_SHADE_PHONG_BASE_H
#define QSHADE_SRC_SHADE_PHONG_BASE_H

#include <stdint.h>
#include "qshade/light.h"
#include "qshade/raster.h"
#include "../kernel/span.h"
#include "../kernel/fill.h" /* qs_rgb3_equal, qs_n3_equal */

/* Planes pl (normal components, each vertex component scaled by 2^n_shift: n_shift < 0 shifts
 * right) and col (base colour) on the triangle's basis b; n_q29 any length, rgb_q16 <= 255 << 16. A left
 * shift must keep every component inside int32 (the caller's bound). */
void qs_phong_planes(qs_plane pl[3], qs_plane col[3], const qs_plane_basis *b, const int32_t n_q29[3][3],
                     const uint32_t rgb_q16[3][3], int32_t n_shift);

/* The Phong family's pixel once the normal is fixed: per channel
 *   out = min(((C * diff + 2^23) >> 24) + spec, 255 << 16)  (int64; qs_light_combine's sum with
 *   spec = (255 spec_q24 + 2^7) >> 8, and the same sum in every Phong-family kernel),
 *   channel = ((out + 128) >> 8) + QS_PACK_BIAS_Q8 (biased Q8.8),
 * C the base colour (Q16.16) at the pixel. For a triangle whose three normals are equal the
 * normal planes are that vector at every pixel (equal vertex values: v_ref = v0, dx = dy = 0),
 * so a kernel that lights each pixel from its interpolated normal has one diff and one spec for
 * the whole triangle: this draws it with the method's (diff, spec), lit once - one colour
 * filled (kernel/fill.h) when the three base colours are equal too, else the colour planes
 * and the sum per pixel. Cannot fail. */
void qs_phong_lit_const(const qs_tri_job *job, const uint32_t rgb_q16[3][3], int32_t diff_q24, int64_t spec_q16);

/* phong's (diff, spec) of a faceted triangle for qs_phong_lit_const: true when job takes the
 * shortcuts and the three normals are equal; the terms are then qs_phong_colour's at every
 * pixel (the diffuse twin's for ks = 0, qs_job_spec). Cost: 9 compares, one lighting. */
bool qs_phong_const_terms(const qs_tri_job *job, const qs_tri_in *in, int32_t *diff_q24, int64_t *spec_q16);

/* The lighting terms of a normal: qs_light_normal_terms, or for ks = 0 (qs_job_spec) its
 * diffuse twin qs_light_normal_terms_diffuse (the same terms there, without N.H and the power). */
typedef void (*qs_normal_terms_fn)(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                                   int32_t nz, int32_t *diff_q24, int32_t *spec_q24);

/* The running state of the exact kernel along a span. */
typedef struct {
    const qs_light *light;
    const qs_material *mat;
    qs_normal_terms_fn terms; /* chosen once per triangle: the pixel calls it either way */
    uint32_t n[3], dn[3]; /* normal, Q2.29 modulo 2^32, and its per-pixel step */
    uint32_t c[3], dc[3]; /* base colour, Q16.16, and its step */
} qs_phong_run;

/* The run at the first pixel of s; spec: qs_job_spec. */
QS_INLINE void qs_phong_run_at(qs_phong_run *u, const qs_light *light, const qs_material *mat,
                               const qs_plane pl[3], const qs_plane col[3], const qs_span *s, bool spec)
{
    u->light = light, u->mat = mat;
    u->terms = spec ? qs_light_normal_terms : qs_light_normal_terms_diffuse;
    for (int k = 0; k < 3; k++) {
        u->n[k] = qs_plane_at(&pl[k], s->x0, s->y), u->dn[k] = pl[k].dx;
        u->c[k] = qs_plane_at(&col[k], s->x0, s->y), u->dc[k] = col[k].dx;
    }
}

/* The exact pixel of run u (a span.h colour function): biased Q8.8 channels. */
QS_INLINE void qs_phong_colour(void *run, uint32_t c[3])
{
    const qs_phong_run *u = run;
    uint32_t out[3];
    int32_t diff, spec;
    u->terms(u->light, u->mat, qs_u2s(u->n[0]), qs_u2s(u->n[1]), qs_u2s(u->n[2]), &diff, &spec);
    qs_light_combine(u->c, diff, spec, out);
    for (int k = 0; k < 3; k++) c[k] = ((out[k] + 128u) >> 8) + QS_PACK_BIAS_Q8; /* out <= 255 << 16 */
}

/* One pixel to the right (a span.h advance function). */
QS_INLINE void qs_phong_advance(void *run)
{
    qs_phong_run *u = run;
    u->n[0] += u->dn[0], u->n[1] += u->dn[1], u->n[2] += u->dn[2];
    u->c[0] += u->dc[0], u->c[1] += u->dc[1], u->c[2] += u->dc[2];
}

#endif
