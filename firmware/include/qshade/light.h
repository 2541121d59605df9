/* SPDX-License-Identifier: MIT */
/* qshade/light.h - directional light, viewer at infinity, Blinn-Phong material.
 *
 * The one lighting formula of qshade, per channel c with base colour C (0..255):
 *   out_c = clamp(C_c/255 * (ka + kd*max(0, N.L)) + ks*max(0, N.H)^n, 0, 1) * 255
 * with H = normalize(L + V); white light, specular neither tinted nor gated by N.L.
 * Results are Q16.16 in 0..255 (1 unit of the 8-bit output = 65536), unrounded, so that
 * Gouraud planes keep the fraction; the pixel packer rounds. */
#ifndef QSHADE_LIGHT_H
#define QSHADE_LIGHT_H

#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fixed.h"
#include "qshade/specular.h"
#include "qshade/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_SHININESS_MAX 1000u

typedef struct {
    qs_vec3_q30 l; /* unit direction to the light */
    qs_vec3_q30 v; /* unit direction to the viewer */
    qs_vec3_q30 h; /* normalize(l + v) */
} qs_light;

typedef struct {
    q16_16_t ka, kd, ks; /* each in [0, 1] (0..65536) */
    uint16_t n;          /* shininess, 1..QS_SHININESS_MAX */
    uint8_t rgb[3];      /* base colour C */
    const qs_specular *spec; /* NULL: exact t^n (qs_powi_q30); else an approximation set up
                                by qs_specular_setup for this n (qshade/specular.h), kept by the
                                caller; qs_material_set resets it to NULL */
} qs_material;

/* Set l and v from any nonzero integer vectors (one common scale each, e.g. Q16.16) and
 * derive h. QS_EDEGEN for a zero vector or for l opposite v: l.v < 0 and sin^2 of their angle
 * below 2^-16 (l within asin(2^-8) = 0.224 deg of -v; h is then ill-conditioned), decided
 * exactly in integers for every int32 input; light unchanged then. Outside it h is within
 * 2^-18 rad of the exact bisector. */
qs_err qs_light_set(qs_light *light, const int32_t l_dir[3], const int32_t v_dir[3]);

/* Fill m after checking ranges: QS_ERANGE for k* outside [0, 65536] or n outside 1..1000. */
qs_err qs_material_set(qs_material *m, q16_16_t ka, q16_16_t kd, q16_16_t ks, uint32_t n,
                       const uint8_t rgb[3]);

/* The formula's two terms for the cosines N.L and N.H of a unit normal: diffuse factor
 * ka + kd max(0, N.L) and specular ks max(0, N.H)^n, both Q8.24 (<= 2^25). Cannot fail. */
void qs_light_terms(const qs_material *m, q1_30_t n_dot_l, q1_30_t n_dot_h, int32_t *diff_q24,
                    int32_t *spec_q24);

/* As qs_light_terms for a normal in any integer scale (normalized here; zero: ambient only). */
void qs_light_normal_terms(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                           int32_t nz, int32_t *diff_q24, int32_t *spec_q24);

/* The diffuse factor alone, as qs_light_terms / qs_light_normal_terms give it (the same
 * arithmetic: qs_light_terms uses this one), without N.H and the power: for a material with
 * ks = 0, whose specular term is then exactly 0 ((0 * p + 2^21) >> 22 for every power p), these
 * and a zero term are those functions' results (docs/scene-cost.md). Cannot fail. */
static inline int32_t qs_light_diffuse(const qs_material *m, q1_30_t n_dot_l)
{
    /* ka + kd max(0, N.L), Q8.24: kd (<= 2^16) * nl (<= 2^30) < 2^47; ka + kd <= 2: <= 2^25 */
    int64_t nl = n_dot_l > 0 ? n_dot_l : 0;
    return (int32_t)(((int64_t)m->ka << 8) + ((m->kd * nl + (1 << 21)) >> 22));
}
int32_t qs_light_normal_diffuse(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                                int32_t nz);
/* qs_light_normal_terms' signature with qs_light_normal_diffuse and *spec_q24 = 0: equal to
 * qs_light_normal_terms when m->ks = 0. Cannot fail. */
void qs_light_normal_terms_diffuse(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                                   int32_t nz, int32_t *diff_q24, int32_t *spec_q24);

/* out[c] = clamp(C_c * diff + 255 * spec) in Q16.16 (0..255 << 16) for base colour C in
 * Q16.16 (0..255 << 16, e.g. interpolated per pixel). Cannot fail. */
void qs_light_combine(const uint32_t c_q16[3], int32_t diff_q24, int32_t spec_q24,
                      uint32_t out_q16[3]);

/* out[c] (Q16.16, 0..255<<16) from the cosines N.L and N.H (Q1.30, any sign) of a unit
 * normal. Power t^n exact (qs_powi_q30) or m->spec's approximation, not evaluated for ks = 0
 * (the term is 0). Error <= 2^-6 of an 8-bit step. Cannot fail. */
void qs_light_from_dots(const qs_material *m, q1_30_t n_dot_l, q1_30_t n_dot_h,
                        uint32_t out_q16[3]);

/* out[c] (as above) for a normal given in any integer scale (Q1.14 mesh normals, Q1.30
 * interpolated ones): normalizes first. A zero normal lights with ambient only. For ks = 0
 * neither N.H nor the power is computed (qs_light_normal_diffuse: the same result). */
void qs_light_normal(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                     int32_t nz, uint32_t out_q16[3]);

#ifdef __cplusplus
}
#endif

#endif
