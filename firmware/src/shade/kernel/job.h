/* SPDX-License-Identifier: MIT */
/* Internal: what a method is given per triangle - the target and raster state (qs_tri_job)
 * and the triangle's inputs (qs_tri_in) - and the one signature of every method's entry. */
#ifndef QSHADE_SRC_SHADE_KERNEL_JOB_H
#define QSHADE_SRC_SHADE_KERNEL_JOB_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/raster.h"
#include "qshade/shade.h"

/* The target of one triangle, set up once by the draw call. */
typedef struct {
    const qs_fb *fb;
    const qs_raster_tri *t; /* set up, not empty */
    uint16_t *zbuf;         /* band z-buffer or NULL */
    qs_plane_basis basis;   /* what every plane of the triangle shares (qs_plane_fit) */
    qs_plane depth;         /* depth in Q16.8 when zbuf */
    const qs_shade_opts *opts; /* never NULL (the defaults when the target has none) */
} qs_tri_job;

/* The triangle's inputs in the caller's vertex order, validated (colours <= 255 << 16).
 * n_q29 NULL: rgb_q16 are lit colours (light and mat may be NULL); else normals (any length,
 * Q2.29) with base colours rgb_q16, light and mat not NULL. */
typedef struct {
    const qs_light *light;
    const qs_material *mat;
    const int32_t (*n_q29)[3];
    const uint32_t (*rgb_q16)[3];
    const qs_draw_batch *batch; /* the batch drawing it, with what it prepared for the method
                                   (phong-fd's specular table, auto's gate), or NULL */
} qs_tri_in;

/* The shortcuts of docs/scene-cost.md may be taken for job's triangle (not when its target
 * asks for the general path, qs_shade_opts.general). */
static inline bool qs_job_shortcuts(const qs_tri_job *job)
{
    return !job->opts->general;
}

/* The specular kernels for material m: its term can be nonzero (ks != 0), or the general path
 * is asked for; else the diffuse variants, the same pixels without N.H and the power (for
 * ks = 0 the term is (0 * p + 2^21) >> 22 = 0 whatever p). Chosen once per triangle. */
static inline bool qs_job_spec(const qs_tri_job *job, const qs_material *m)
{
    return m->ks != 0 || job->opts->general;
}

/* A method's entry (the ENTRY column of qshade/methods.def). */
typedef void (*qs_method_fn)(const qs_tri_job *job, const qs_tri_in *in);

#endif
