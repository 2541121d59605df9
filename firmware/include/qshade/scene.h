/* SPDX-License-Identifier: MIT */
/* qshade/scene.h - the 3-D pipeline: transform, light, cull, clip, project, draw.
 *
 * Eye space is right-handed, camera at the origin looking down -z, y up. A model-view
 * transform maps model to eye space: p_eye = R * p_model + t, n_eye = R * n_model (R a
 * rotation in Q1.30, t in Q16.16 eye units). Projection (focal_px = (H/2) / tan(fovy/2)):
 *   x_px = W/2 + focal_px * x / -z,   y_px = H/2 - focal_px * y / -z     (28.4 results)
 *   depth = 65535 * near / -z (16-bit, larger = nearer; z-buffer cleared to 0, a pixel is
 *   written when its depth is greater than the stored one).
 * One reciprocal per vertex. Triangles are clipped (Sutherland-Hodgman, attributes linear in
 * eye space) against the near and far planes and a guard band that keeps projected vertices
 * within +-16384 px of the centre, so nothing is dropped that is partly visible. Back faces
 * (clockwise on screen as seen by the camera, front = counter-clockwise in the model) are culled.
 * Attributes are interpolated linearly in screen space, as Gouraud and Phong are. Lighting is in
 * eye space with qs_light's L and V given in eye space.
 *
 * Two steps, so a frame rendered in bands transforms and lights each vertex once:
 *   qs_scene_prepare()  vertex pass into caller scratch (QS_SCENE_VTX_BYTES per vertex)
 *   qs_scene_draw()     triangles into one band (call once per band, same scratch)
 * Bit-exactness: the same prepared mesh drawn into bands of any height equals the full frame. */
#ifndef QSHADE_SCENE_H
#define QSHADE_SCENE_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fb.h"
#include "qshade/fixed.h"
#include "qshade/light.h"
#include "qshade/mesh.h"
#include "qshade/shade.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    q1_30_t r[3][3]; /* rotation rows, |r| <= 1 */
    q16_16_t t[3];   /* translation, eye units */
} qs_xform;

typedef struct {
    q16_16_t near_q16, far_q16; /* 0 < near < far, eye units */
    q16_16_t focal_px_q16;      /* (H/2) / tan(fovy/2), pixels */
    uint16_t width_px, height_px;
} qs_camera;

typedef enum { QS_CULL_BACK = 0, QS_CULL_NONE = 1, QS_CULL_FRONT = 2 } qs_cull;

/* Per-vertex scratch of qs_scene_prepare, in bytes per vertex. */
#define QS_SCENE_VTX_BYTES 44u

/* Counts accumulated by qs_scene_draw, per call (a frame in bands counts each band):
 *   tris_in       mesh triangles visited
 *   tris_clipped  triangles crossing a clip plane (clipped into a fan of pieces)
 *   tris_outside  triangles wholly outside one clip plane, and triangles (or pieces) with no
 *                 pixel row in the band or no column in the viewport (rejected before setup)
 *   tris_culled   pieces culled by their winding
 *   tris_drawn    pieces handed to the rasterizer (they have a row in the band) */
typedef struct {
    uint32_t tris_in, tris_culled, tris_clipped, tris_outside, tris_drawn;
} qs_scene_stats;

/* Identity transform. Cannot fail. */
void qs_xform_identity(qs_xform *x);
/* x = rotation about axis (0 = X, 1 = Y, 2 = Z) by angle, applied after x (x = R * x), the
 * translation rotated too. QS_EINVAL for a bad axis. */
qs_err qs_xform_rotate(qs_xform *x, int axis, qs_bangle_t angle);
/* x.t += d (eye units, Q16.16). QS_ERANGE on overflow. */
qs_err qs_xform_translate(qs_xform *x, const q16_16_t d[3]);

/* Perspective camera for a w x h viewport. QS_ERANGE unless 0 < near < far < 32768 units and
 * fovy in (0, pi) (binary angle in (0, 2^31)), w, h in 1..2048, and the focal length
 * (h/2) cot(fovy/2) below 32768 px (fovy above about h / 32768 rad); near pi the focal length
 * is at least 2^-16 px. */
qs_err qs_camera_perspective(qs_camera *c, qs_bangle_t fovy, q16_16_t near_q16, q16_16_t far_q16,
                             uint16_t w, uint16_t h);

/* Everything a draw needs besides the mesh and scratch. */
typedef struct {
    const qs_camera *cam;
    const qs_xform *mv;
    const qs_light *light; /* eye space */
    const qs_material *mat;
    qs_method method;
    qs_cull cull;
} qs_scene_params;

/* Vertex pass: transform, project and light (Gouraud family) or pass normals (Phong family)
 * every vertex of m once; the Gouraud family lights only the vertices of triangles that can
 * be drawn (not culled by sp->cull, not wholly outside a clip plane). scratch: caller memory
 * of at least m->n_vert * QS_SCENE_VTX_BYTES bytes, 4-byte aligned. QS_ENOSPC if smaller,
 * QS_EINVAL for NULL/misaligned, errors of qs_mesh_check (the whole mesh is validated here),
 * QS_ERANGE if an eye coordinate leaves int32 (scratch untouched on every error),
 * QS_ENOTSUP for a compiled-out method. O(n_vert + n_tri). */
qs_err qs_scene_prepare(const qs_scene_params *sp, const qs_mesh *m, void *scratch,
                        size_t scratch_bytes);

/* QS_OK when m drawn with sp needs no z-buffer: m's flags say closed and convex
 * (QS_MESH_F_ANALYSED | CLOSED | CONVEX, as qs_mesh_analyze sets them; a wrong flag draws
 * defined but wrong pixels), back faces are culled, and far <= 4096 near (every drawn depth
 * then passes the test against a cleared z-buffer). qs_scene_draw with tg->zbuf NULL then
 * draws the slivers first (triangles whose screen winding rounding may have changed: back
 * faces in eye space, then front faces from edge-on to face-on) and the others over them,
 * the order in which the z-buffer's nearer pixel is drawn last where rounding folds the
 * silhouette: measured equal to the z-buffered frame on every pixel (docs/scene-cost.md), not
 * proven so. QS_ENOTSUP otherwise (keep the z-buffer), QS_EINVAL for NULL. O(1). */
qs_err qs_scene_depth_free(const qs_scene_params *sp, const qs_mesh *m);

/* Draw every triangle of m into tg's band: reject those missing the band, cull, clip,
 * rasterize with sp->method, depth test if tg->zbuf; without one in mesh order, or for a mesh
 * qs_scene_depth_free accepts in its order (slivers first). stats (optional) accumulates.
 * Contract: m, sp and scratch are those of the last successful qs_scene_prepare, unchanged
 * (prepare validated the mesh; draw does not re-check positions or normals, which it never
 * reads). Checked anyway, O(1) before drawing: pointers, alignment, method, sizes (QS_EINVAL,
 * QS_ENOSPC, QS_ENOTSUP, nothing drawn); and every index as it is read: an index >= n_vert
 * (a mesh changed since prepare) gives QS_ERANGE, with the triangles before it drawn. A
 * changed cull mode or light draws defined but wrong colours. O(n_tri + pixels). */
qs_err qs_scene_draw(const qs_target *tg, const qs_scene_params *sp, const qs_mesh *m,
                     const void *scratch, size_t scratch_bytes, qs_scene_stats *stats);

#ifdef __cplusplus
}
#endif

#endif
