/* SPDX-License-Identifier: MIT */
/* Internal: gouraud-incr's triangle state and span function, shared by the methods built on
 * it (gouraud-sierpinski, -evenodd, -packed565, -highlight, adaptive). */
#ifndef QSHADE_SRC_SHADE_GOURAUD_INCR_H
#define QSHADE_SRC_SHADE_GOURAUD_INCR_H

#include "../kernel/job.h"

typedef struct {
    const qs_tri_job *job;
    qs_plane pl[3]; /* biased Q16 colour planes (QS_PLANE_BIAS_Q16) */
} qs_incr_st;

/* Planes of the lit colours rgb_q16 (Q16.16, <= 255 << 16) over job's triangle. */
void qs_incr_setup(qs_incr_st *g, const qs_tri_job *job, const uint32_t rgb_q16[3][3]);
/* One span of g (a qs_span_fn). */
void qs_incr_span(void *user, const qs_span *s);
/* gouraud-incr of the lit colours rgb_q16 (what the other methods fall back to). */
void qs_incr_draw(const qs_tri_job *job, const uint32_t rgb_q16[3][3]);

#endif
