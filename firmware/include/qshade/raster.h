/* SPDX-License-Identifier: MIT */
/* qshade/raster.h - triangle setup and exact scanline walking, shared by every method.
 *
 * Coordinates: window space, x right, y down, 28.4 sub-pixel fixed point (x_q4 = x * 16),
 * |x_q4|, |y_q4| <= QS_COORD_MAX_Q4 (32767 px). Pixel (i, j) has its centre at
 * (i + 0.5, j + 0.5). Fill rule: top-left (as OpenGL/Direct3D): a centre exactly on a left
 * or top edge is covered, on a right or bottom edge it is not, so triangles sharing an edge
 * cover each pixel on it exactly once. Both windings are filled (culling is the pipeline's
 * job); zero-area triangles cover nothing. Spans are exact: per edge one 64-bit division in
 * setup, then an integer DDA (quotient + remainder) per row, no rounding anywhere. */
#ifndef QSHADE_RASTER_H
#define QSHADE_RASTER_H

#include <stdint.h>
#include <stdbool.h>
#include "qshade/err.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_SUBPIXEL_BITS 4
#define QS_SUBPIXEL_ONE (1 << QS_SUBPIXEL_BITS)
#define QS_COORD_MAX_Q4 (32767 * QS_SUBPIXEL_ONE)

typedef struct { int32_t x_q4, y_q4; } qs_pt_q4;

/* Pixel rectangle [x0, x1) x [y0, y1). */
typedef struct { int32_t x0, y0, x1, y1; } qs_rect;

/* One edge's row walker: px = ceil((x_cross(yc) - 0.5 px) / 1 px) at row centre yc, kept
 * as px and a remainder; den_q4 = 16 * dy_q4 <= 2^25. */
typedef struct {
    int32_t px;       /* first pixel whose centre is at or right of the edge */
    int32_t err;      /* px * den - numerator, in [0, den) */
    int32_t step_px;  /* floor(dx / dy) */
    int32_t step_err; /* remainder of 16*dx over den, in [0, den) */
    int32_t den;
} qs_edge_dda;

typedef struct {
    qs_pt_q4 v[3];        /* vertices sorted by y (then x): v[0] top, v[2] bottom */
    uint8_t order[3];     /* v[k] = input vertex order[k] */
    int64_t det_q8;       /* twice the signed area of the SORTED triangle in 1/256 px^2 */
    bool long_edge_left;  /* edge v0-v2 is the left boundary */
    int32_t row0, row1;   /* rows to walk [row0, row1), already clipped */
    int32_t row_mid;      /* first row whose centre is at or below v[1] */
    qs_rect clip;
    bool empty;           /* nothing to draw (zero area or outside the clip) */
    uint8_t sub_bits;     /* coordinates in 2^-sub_bits px: 4 (qs_raster_setup) or 5 */
} qs_raster_tri;

/* A span: pixels [x0, x1) of row y, x0 < x1, inside the clip. */
typedef struct { int32_t y, x0, x1; } qs_span;

typedef void (*qs_span_fn)(void *user, const qs_span *s);

/* Prepare t for v (any order, any winding) clipped to clip (which must lie within
 * [0, 2048)^2). QS_ERANGE if a coordinate exceeds QS_COORD_MAX_Q4 or the clip is out of
 * range, QS_EINVAL for NULL. Zero area or no row inside the clip gives QS_OK, t->empty. */
qs_err qs_raster_setup(qs_raster_tri *t, const qs_pt_q4 v[3], const qs_rect *clip);

/* As qs_raster_setup for vertices with one more sub-pixel bit (sub_bits = 5: 2^-5 px,
 * |coordinate| <= 2 * QS_COORD_MAX_Q4; sub_bits = 4 is qs_raster_setup), e.g. the exact edge
 * midpoints of a 28.4 triangle: same rule, so sub-triangles that partition a triangle cover
 * exactly its pixels, each once. det_q8 is then in 2^-10 px^2. Such a t walks with
 * qs_raster_walk but must not feed qs_plane_setup (planes are fitted on 28.4 triangles).
 * QS_EINVAL for another sub_bits, else as qs_raster_setup. */
qs_err qs_raster_setup_fine(qs_raster_tri *t, const qs_pt_q4 v[3], int sub_bits, const qs_rect *clip);

/* Call fn once per non-empty span, rows top to bottom. Work: O(rows) + callbacks; at most
 * clip height rows. Cannot fail; does nothing for an empty t. */
void qs_raster_walk(const qs_raster_tri *t, qs_span_fn fn, void *user);

/* The edges of a triangle's walk, for walkers that carry values down the left edge (the
 * shade module's fused span loops): rows [j0, jm) lie between lng and top, rows [jm, j1)
 * between lng and bot (lng continues across jm); lng is the left edge when long_left. Each
 * row's span is [left.px, right.px) clipped to t->clip; qs_edge_step moves an edge one row
 * down. Exactly the spans of qs_raster_walk. */
typedef struct {
    qs_edge_dda lng, top, bot;
    int32_t j0, jm, j1;
    bool long_left;
} qs_raster_edges;

/* Start the edges of t (not empty). Cost: two or three exact edge setups (one 32-bit
 * division each in a 2048 px viewport). Cannot fail. */
void qs_raster_edges_start(const qs_raster_tri *t, qs_raster_edges *e);

/* Next row: N += step_px * den + step_err, keeping err = px * den - N in [0, den); true when
 * the remainder wrapped (px moved by step_px + 1). */
static inline bool qs_edge_step(qs_edge_dda *e)
{
    e->px += e->step_px;
    e->err -= e->step_err;
    if (e->err < 0) {
        e->px += 1;
        e->err += e->den;
        return true;
    }
    return false;
}

/* Twice the signed area of (a, b, c) in 1/256 px^2 (positive when c is clockwise of a->b on
 * screen, y down, i.e. counter-clockwise in math orientation). Exact for coords in range. */
int64_t qs_edge_q8(const qs_pt_q4 *a, const qs_pt_q4 *b, const qs_pt_q4 *c);

/* Linear attribute over a triangle, exact to a fixed point: the value at pixel (i, j) is
 * v_ref + dx * (i - ref_x) + dy * (j - ref_y) computed modulo 2^32, so every stepping order
 * gives bit-identical results. v_ref is the exact plane value at the centre of pixel
 * (ref_x, ref_y) rounded to nearest; dx, dy are the per-pixel gradients rounded to nearest
 * (stored modulo 2^32: slivers' huge gradients wrap but the sums stay exact). The error at a
 * pixel is <= 0.5 + 0.5 * (|i - ref_x| + |j - ref_y|) units; ref is the vertex v[0] clamped
 * into the clip, so the error is <= 0.5 + 2048 units inside a 2048 x 2048 clip. */
typedef struct {
    uint32_t v_ref, dx, dy;
    int32_t ref_x, ref_y;
} qs_plane;

/* What every plane of one triangle shares, set up once (qs_plane_basis_init): the sorted
 * edges (negated when the triangle winds negatively, so every gradient comes out with the
 * sign of a positive determinant), |det|, the reference pixel and its offset from v[0]. */
typedef struct {
    int32_t e1x, e1y, e2x, e2y; /* v1 - v0, v2 - v0 in sub-pixel units, |.| < 2^20 */
    int64_t det;                /* |e1 x e2| > 0, < 2^41 */
    int32_t ox, oy;             /* reference pixel centre - v0, |.| < 2^20 */
    int32_t ref_x, ref_y;
    uint8_t order[3];
} qs_plane_basis;

/* The basis of t (not empty). Cannot fail. */
void qs_plane_basis_init(qs_plane_basis *b, const qs_raster_tri *t);

/* The plane through val (as qs_plane_setup) on basis b: the same values as qs_plane_setup on
 * b's triangle, without repeating the shared work. Cannot fail. */
void qs_plane_fit(qs_plane *p, const qs_plane_basis *b, const int32_t val[3]);

/* Fit the plane through the vertex values val[k] (for input vertex k of t's source, any int32
 * with |val[a] - val[b]| < 2^31), in the units of val. t must not be empty. Cannot fail. */
void qs_plane_setup(qs_plane *p, const qs_raster_tri *t, const int32_t val[3]);

/* Plane value at pixel (i, j), modulo 2^32 (interpret as uint32 or int32 per the units). */
static inline uint32_t qs_plane_at(const qs_plane *p, int32_t i, int32_t j)
{
    return p->v_ref + p->dx * (uint32_t)(i - p->ref_x) + p->dy * (uint32_t)(j - p->ref_y);
}

#ifdef __cplusplus
}
#endif

#endif
