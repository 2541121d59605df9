/* SPDX-License-Identifier: MIT */
/* Internal: flat's per-triangle colour step (qs_method_tri_colour). */
#ifndef QSHADE_SRC_SHADE_FLAT_H
#define QSHADE_SRC_SHADE_FLAT_H

#include "qshade/shade.h"

/* Every rgb_q16 of v (base colours, normals n_q29) becomes the lighting of the normalized
 * mean of the unit vertex normals (a zero normal is left out) with the mean base colour. */
void qs_flat_light_tri(const qs_light *light, const qs_material *mat, qs_vtx v[3]);

#endif
