/* SPDX-License-Identifier: MIT */
/* sim/ref_scene.h - double-precision reference of one 3-D frame (host only).
 *
 * The twin of qs_scene_prepare + qs_scene_draw (qshade/scene.h), computed in double from the
 * same fixed-point inputs (qs_mesh, qs_xform, qs_camera, qs_light, qs_material converted to
 * double): vertices p_eye = R (pos * scale) + t, normals R n then normalized; triangles
 * clipped (Sutherland-Hodgman, attributes linear in eye space: position, normal, base colour,
 * vertex lighting) against the near and far planes and the +-16384 px guard band, fanned,
 * projected (x = W/2 + f x / -z, y = H/2 - f y / -z, depth = 65535 near / -z), rounded to the
 * 1/16 px grid (lround(x * 16)), culled by qs_edge_q8 of the rounded fan triangle (> 0 is a
 * back face: clockwise on screen, y down), then drawn by qsim_ref_draw_vtx: exact top-left
 * coverage, screen-space barycentric interpolation of depth and attributes, depth test when
 * the image has a depth buffer. Models (ref.h): TRUTH = per-pixel Blinn-Phong of the
 * interpolated, normalized normal with the interpolated base colour; METHOD = the method's
 * model exactly (flat: lighting of the normalized mean of the unit vertex normals with the
 * mean base colour; Gouraud family: exact vertex lighting interpolated; Phong family: TRUTH).
 * The base colour of a vertex is the mesh rgb if present, else the material colour. */
#ifndef QSIM_REF_SCENE_H
#define QSIM_REF_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/scene.h"
#include "ref.h"

/* Mirrors qs_scene_stats plus pixels written. */
typedef struct {
    uint32_t tris_in;      /* mesh triangles */
    uint32_t tris_culled;  /* pieces culled: a piece is an unclipped triangle or one fan
                              triangle of a clipped one; zero-area pieces are not counted */
    uint32_t tris_clipped; /* triangles crossing a clip plane (clipped, not dropped) */
    uint32_t tris_outside; /* triangles wholly outside one plane */
    uint32_t tris_drawn;   /* pieces sent to the rasterizer */
    long px_written;       /* pixel writes (after the depth test) */
} qsim_ref_scene_stats;

/* Guard band half-width in pixels, as documented in scene.h. */
#define QSIM_REF_GUARD_PX 16384.0

/* Draw mesh m with sp (cam, mv, light, mat, method, cull) into img (w, h = the camera's),
 * depth-tested if img->depth. img is not cleared (call qsim_ref_image_clear). stats
 * (optional) accumulates. Returns 0, or -1 with err for NULL / inconsistent input (mesh
 * pointers or indices, image size != camera, near/far/focal <= 0, unknown method). */
int qsim_ref_scene_draw(qsim_ref_image *img, const qs_scene_params *sp, const qs_mesh *m,
                        qsim_ref_model model, qsim_ref_scene_stats *stats, char *err,
                        size_t errlen);

/* One whole frame: allocate img (camera size, format fmt, depth buffer iff zbuf), clear it
 * black, draw. Free with qsim_ref_free. Returns 0 or -1 with err (img zeroed then). */
int qsim_ref_scene_render(qsim_ref_image *img, const qs_scene_params *sp, const qs_mesh *m,
                          bool zbuf, qs_format fmt, qsim_ref_model model,
                          qsim_ref_scene_stats *stats, char *err, size_t errlen);

/* One vertex of a drawn piece as qsim_ref_scene_pieces hands it over. */
typedef struct {
    double x_px, y_px; /* window position on the 1/16 px grid the cull and coverage use */
    double depth;      /* 65535 near / -z, larger = nearer (not rounded) */
    double n[3];       /* eye-space normal: unit at mesh vertices, linear along clipped edges */
    double base[3];    /* base colour 0..255 */
    double lit[3];     /* exact vertex lighting 0..255 (what the Gouraud family interpolates) */
} qsim_ref_piece_vtx;

typedef void (*qsim_ref_piece_fn)(void *user, const qsim_ref_piece_vtx v[3]);

/* Every piece qsim_ref_scene_draw would draw (after clip, projection and cull, in its order,
 * winding kept), handed to fn instead of drawn: the triangles a peer renderer is given to
 * draw the same frame. stats (optional) accumulates as there, px_written stays 0. Returns 0,
 * or -1 with err for the inputs qsim_ref_scene_draw refuses (no image is involved). */
int qsim_ref_scene_pieces(const qs_scene_params *sp, const qs_mesh *m, qsim_ref_piece_fn fn,
                          void *user, qsim_ref_scene_stats *stats, char *err, size_t errlen);

/* Window position (pixels, not rounded) and depth of an eye-space point with z < 0, as the
 * reference projects it. */
void qsim_ref_project(const qs_camera *cam, const double eye[3], double *x_px, double *y_px,
                      double *depth);

#endif
