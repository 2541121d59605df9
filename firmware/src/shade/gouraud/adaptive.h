/* SPDX-License-Identifier: MIT */
/* Internal: adaptive's per-triangle rule (for the public qs_adaptive_needs_specular). */
#ifndef QSHADE_SRC_SHADE_ADAPTIVE_H
#define QSHADE_SRC_SHADE_ADAPTIVE_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/light.h"

/* true when the triangle with normals n_q29 (any length) takes the specular path. */
bool qs_adaptive_specular(const qs_light *light, const qs_material *mat, const int32_t n_q29[3][3]);

#endif
