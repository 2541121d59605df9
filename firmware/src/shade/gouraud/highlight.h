/* SPDX-License-Identifier: MIT */
/* Internal: gouraud-highlight's per-triangle plan (G4), exposed for adaptive and
 * the tests. */
#ifndef QSHADE_SRC_SHADE_HIGHLIGHT_H
#define QSHADE_SRC_SHADE_HIGHLIGHT_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/light.h"
#include "qshade/raster.h"

#define QS_HL_T_BITS 12                 /* split points at t = k / 4096 of an edge */
#define QS_HL_T_ONE (1 << QS_HL_T_BITS)
#define QS_HL_T_MIN 128                 /* t in [1/32, 31/32]: see highlight.c, leaf planes */
#define QS_HL_EXTENT_Q4 (4095 * 16)     /* vertices within 4095 px of the top one, per axis */

/* Edge k joins input vertices k and (k + 1) % 3. */
typedef struct {
    uint32_t lit_q16[3][3];  /* exact lighting of each vertex, Q16.16 0..255 */
    bool split[3];           /* edge k is split */
    uint8_t from[3];         /* edge k's canonical first vertex (smaller (y, x)): t from it */
    uint32_t t[3];           /* split point, Q12 from `from` */
    uint32_t peak_q16[3][3]; /* exact lighting at the split point */
    int32_t excess_q16[3];   /* max over channels of exact - interpolated there */
    int n_split;
} qs_hl_plan;

/* Light the vertices of triangle p (28.4) with normals n_q29 (any length) and base colours
 * base_q16 and find the edges to split: t* of qs_peak_edge from the canonical end, rounded
 * to Q12, inside [QS_HL_T_MIN, 1 - QS_HL_T_MIN], where the exact lighting beats the
 * interpolated one by more than thr_q16 on some channel. No split for a zero normal or a
 * zero-length edge, or when a vertex lies beyond QS_HL_EXTENT_Q4 of the top one. The same
 * edge (same end points, normals, colours) gives the same split point in every triangle that
 * has it, whatever the winding or vertex order. Cannot fail. */
void qs_hl_plan_make(const qs_light *light, const qs_material *mat, const qs_pt_q4 p[3],
                     const int32_t n_q29[3][3], const uint32_t base_q16[3][3], int32_t thr_q16,
                     qs_hl_plan *plan);

#endif
