/* SPDX-License-Identifier: MIT */
/* Internal: qs_edge_q8's body, inline for the scene's cull of every triangle (a call there
 * costs as much as the two products). */
#ifndef QSHADE_SRC_RASTER_EDGE_Q8_H
#define QSHADE_SRC_RASTER_EDGE_Q8_H

#include <stdint.h>
#include "qshade/raster.h"

/* Twice the signed area of (a, b, c) in 1/256 px^2, as qs_edge_q8: each difference < 2^20,
 * each product < 2^40, exact in int64. */
static inline int64_t qs_edge_q8_inline(const qs_pt_q4 *a, const qs_pt_q4 *b, const qs_pt_q4 *c)
{
    return (int64_t)(b->x_q4 - a->x_q4) * (c->y_q4 - a->y_q4) -
           (int64_t)(b->y_q4 - a->y_q4) * (c->x_q4 - a->x_q4);
}

#endif
