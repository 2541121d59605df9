/* SPDX-License-Identifier: MIT */
/* Internal: where the specular term N.H / |N| peaks over an edge or a triangle whose normals
 * are interpolated linearly (G4, G5), shared by gouraud-highlight and adaptive.
 * All Q1.30, integer, no division except the one per edge for t*. */
#ifndef QSHADE_SRC_SHADE_PEAK_H
#define QSHADE_SRC_SHADE_PEAK_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/vec.h"

/* Normals interpolated along an edge whose cosine 1 - cos f is below this (2^-20) count as
 * equal: then |N(t).H - linear| <= n (1 - cos f) / 8 < 0.06 of an 8-bit step for n <= 1000,
 * nothing to find. */
#define QS_PEAK_FLAT_Q30 (1 << 10)

/* The interior maximum of N(t).H / |N(t)| for N(t) = (1 - t) na + t nb, na and nb unit
 * vectors (Q1.30), h the unit half vector. With cos b = na.h, cos g = nb.h, cos f = na.nb:
 *   t* = (cos g - cos f cos b) / ((1 - cos f) (cos b + cos g))      (from na's end)
 * Returns true and t* (Q1.30, in (0, 2^30)) and the cosine there (Q1.30, of the normalized
 * N(t*)) when t* lies in (0, 1) and the cosine there beats both ends; false for equal normals
 * (QS_PEAK_FLAT_Q30), cos b + cos g = 0 (no interior extremum), t* outside (0, 1), an
 * interior minimum, or N(t*) = 0 (opposite normals). t* is exact to 2^-30 of the Q1.30
 * cosines' values. Cannot fail. */
bool qs_peak_edge(const qs_vec3_q30 *na, const qs_vec3_q30 *nb, const qs_vec3_q30 *h, uint32_t *t_q30,
                  int32_t *cos_q30);

/* The largest N.H / |N| (Q1.30) over the triangle of unit normals n[0..2] interpolated
 * linearly: 2^30 when h lies in their cone (h = sum w_k n_k with w_k >= 0, by the signs of
 * three triple products, with a margin of 2^-24 toward "inside"), else the largest of the
 * vertices and the edge maxima of qs_peak_edge. *pointed = false when the normals do not lie
 * in an open hemisphere (their interpolation may pass through zero: the direction is then
 * anything, and a caller must assume a peak of 1). Cannot fail. */
int32_t qs_peak_triangle(const qs_vec3_q30 n[3], const qs_vec3_q30 *h, bool *pointed);

#endif
