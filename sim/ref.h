/* SPDX-License-Identifier: MIT */
/* sim/ref.h - double-precision reference renderer for qs_cmd lists (host only).
 *
 * An implementation independent of the firmware's raster/shade/light code, so that tests and
 * `--metrics` can compare the two. Coverage is exact (int64 edge functions on the 1/16 px grid,
 * top-left rule, both windings, clipped to the viewport); values are double per channel in
 * [0, 255]. State, defaults and command validation mirror qs_exec (exec.h): a rejected command
 * changes nothing and rendering goes on with the next one. The only firmware code used is
 * qs_method_available / qs_method_is_phong_family (which method exists / is per-pixel) and the
 * pixel packer qs_px_pack_q8 (qsim_ref_to_fb), so both sides quantize identically. */
#ifndef QSIM_REF_H
#define QSIM_REF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/exec.h"
#include "qshade/fb.h"
#include "qshade/raster.h"
#include "qshade/shade.h"

typedef enum {
    QSIM_REF_TRUTH = 0, /* per-pixel Blinn-Phong for every PTRI whatever the method; TRI
                           colours interpolated barycentrically (also under flat) */
    QSIM_REF_METHOD = 1 /* the current method's model computed exactly: flat = lighting of the
                           normalized mean normal (TRI: mean colour), Gouraud family = exact
                           vertex lighting interpolated, Phong family = as TRUTH */
} qsim_ref_model;

/* Reference image: rgb[(y*w + x)*3 + c] in [0, 255]; cover[y*w + x] = how many triangles
 * wrote the pixel since the last VIEWPORT, FORMAT or CLEAR (saturating at 65535); 0 means
 * the pixel holds the clear colour. Without depth (the 2-D renderer) later triangles
 * overwrite earlier ones; with depth (depth != NULL, qsim_ref_image_alloc(..., true), the 3-D
 * reference) a pixel is written only where the interpolated depth is greater than the stored
 * one (cleared to 0), as the firmware z-buffer does. */
typedef struct {
    int w, h;
    qs_format fmt;
    double *rgb;
    uint16_t *cover;
    double *depth; /* w*h, larger = nearer; NULL: no depth test */
} qsim_ref_image;

/* Material in double: ka, kd, ks in [0, 1], shininess n >= 1, base colour rgb. */
typedef struct {
    double ka, kd, ks;
    unsigned n;
    uint8_t rgb[3];
} qsim_ref_material;

/* Complete renderer state (the double twin of qs_exec). */
typedef struct {
    qsim_ref_model model;
    qsim_ref_image img;
    qs_method method;
    int32_t light_dir[3], view_dir[3]; /* as given */
    double l[3], v[3], h[3];           /* unit light, view and half vectors */
    qsim_ref_material mat;
    uint32_t tris_drawn, cmds_failed;
} qsim_ref_state;

/* Initialize st with qs_exec_init's defaults (320x240 cleared black, rgb888 or the first
 * format compiled in, method gouraud-incr or the first non-Phong one compiled in, light =
 * view = (0,0,1), ka 0.2 kd 0.8 ks 0.5 n 32, white). Allocates the image. Returns 0, or -1
 * (with err) on NULL / out of memory. */
int qsim_ref_init(qsim_ref_state *st, qsim_ref_model model, char *err, size_t errlen);

/* Validate and apply one command like qs_exec_apply (same error codes, except that VIEWPORT
 * never gives QS_ENOSPC: the reference has no buffer limit). VIEWPORT and FORMAT clear to
 * black as the executor does; CLEAR fills; both reset cover. On error nothing changes,
 * st->cmds_failed is incremented and err (if not NULL) gets a one-line reason. */
qs_err qsim_ref_apply(qsim_ref_state *st, const qs_cmd *cmd, char *err, size_t errlen);

/* Free the state's image (the state may be re-initialized afterwards). */
void qsim_ref_state_free(qsim_ref_state *st);

/* Render cmds[0..n) from the defaults into img (allocated here; free with qsim_ref_free).
 * Rejected commands are skipped as the executor skips them. Returns the number of rejected
 * commands (0 = all applied; err holds the first reason), or -1 on NULL / out of memory. */
int qsim_ref_render(const qs_cmd *cmds, size_t n, qsim_ref_model model, qsim_ref_image *img,
                    char *err, size_t errlen);

/* Free img's buffers and zero it. NULL is allowed. */
void qsim_ref_free(qsim_ref_image *img);

/* Allocate a w x h image (1..QS_FB_MAX_DIM) cleared black, with a depth buffer (cleared to 0)
 * if with_depth. Returns 0, or -1 for a bad size / out of memory (img zeroed then). */
int qsim_ref_image_alloc(qsim_ref_image *img, int w, int h, qs_format fmt, bool with_depth);

/* Fill img with rgb, reset cover and (if present) depth to 0. Cannot fail for a valid img. */
void qsim_ref_image_clear(qsim_ref_image *img, const uint8_t rgb[3]);

/* ---- triangle entry for the 3-D reference (sim/ref_scene.c) -------------------------------- */

/* How a triangle's pixels get their value. */
typedef enum {
    QSIM_REF_SHADE_CONST = 0,  /* sh->k everywhere */
    QSIM_REF_SHADE_COLOR = 1,  /* vertex colours v[k].rgb interpolated (screen barycentric) */
    QSIM_REF_SHADE_NORMAL = 2, /* normals v[k].n interpolated, normalized and lit per pixel with
                                  sh->mat, sh->l, sh->h; base colour v[k].rgb interpolated when
                                  sh->vertex_rgb, else sh->mat->rgb */
    QSIM_REF_SHADE_HIGHLIGHT = 3 /* gouraud-highlight's model (ref_gouraud.h) of the normals
                                    v[k].n and base colours (as NORMAL) */
} qsim_ref_shading;

typedef struct {
    qsim_ref_shading kind;
    double k[3];                   /* CONST: colour 0..255 */
    const qsim_ref_material *mat;  /* NORMAL */
    const double *l, *h;           /* NORMAL: unit light and half vectors (3 each) */
    bool vertex_rgb;               /* NORMAL: per-vertex base colours */
} qsim_ref_shader;

/* A window-space vertex: position already on the 1/16 px grid, depth, attributes. */
typedef struct {
    qs_pt_q4 p;
    double depth;  /* larger = nearer; used when the image has depth */
    double rgb[3]; /* COLOR: colour 0..255; NORMAL: base colour 0..255 */
    double n[3];   /* NORMAL: normal, any length */
} qsim_ref_vtx;

/* Rasterize triangle v (any winding) into img with the exact coverage of qsim_ref_cover_tri;
 * per covered pixel the barycentric weights (in screen space, from the 1/16 px positions)
 * interpolate depth and attributes; with depth the pixel is written only if its depth is
 * greater than the stored one (which it then replaces). Returns the number of pixels written,
 * or -1 for NULL / a coordinate beyond QS_COORD_MAX_Q4 (nothing drawn). */
long qsim_ref_draw_vtx(qsim_ref_image *img, const qsim_ref_vtx v[3], const qsim_ref_shader *sh);

/* qsim_ref_shade with a per-pixel base colour (0..255, double) instead of m->rgb. */
void qsim_ref_shade_rgb(const qsim_ref_material *m, const double base[3], const double l[3],
                        const double h[3], const double n[3], double out[3]);

/* Quantize img into the caller-initialized fb (same width, height and format as img; any band
 * and pitch): Q8.8 = lround(v * 256) clamped to [0, 65535], packed by qs_px_pack_q8 with
 * `dither` for covered pixels and without for cover == 0 (qs_fb_clear never dithers);
 * fb->dither is ignored, fb->write_count untouched. Returns 0, or -1 on mismatch. */
int qsim_ref_to_fb(const qsim_ref_image *img, bool dither, qs_fb *fb);

/* Add 1 (saturating) to cover[y*w + x] for every pixel of the w x h viewport that triangle v
 * (any winding) covers. Returns the number of pixels covered, or -1 if a coordinate exceeds
 * QS_COORD_MAX_Q4 in magnitude or w, h are outside 1..QS_FB_MAX_DIM. */
long qsim_ref_cover_tri(const qs_pt_q4 v[3], int w, int h, uint16_t *cover);

/* true if triangle v covers pixel (i, j) by the top-left rule (no viewport: any i, j with
 * |i|, |j| <= 65535; coordinates must be within QS_COORD_MAX_Q4, else false). */
bool qsim_ref_covers(const qs_pt_q4 v[3], int32_t i, int32_t j);

/* Unit light, view and half vectors from the integer directions (any scale). Returns 0, or -1
 * for a zero vector or L opposite V as light.h defines it (exact, 128-bit), outputs untouched
 * then. */
int qsim_ref_dirs(const int32_t l_dir[3], const int32_t v_dir[3], double l[3], double v[3],
                  double h[3]);

/* The lighting formula of light.h in double for the normal n (any length, normalized here;
 * |n| < 1e-9 lights with ambient only) and unit l, h:
 * out[c] = clamp(C_c/255 * (ka + kd*max(0, N.L)) + ks*max(0, N.H)^n, 0, 1) * 255. */
void qsim_ref_shade(const qsim_ref_material *m, const double l[3], const double h[3],
                    const double n[3], double out[3]);

#endif
