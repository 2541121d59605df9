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
 * covered the pixel since the last VIEWPORT, FORMAT or CLEAR (saturating at 65535); 0 means
 * the pixel holds the clear colour. Later triangles overwrite earlier ones (no depth). */
typedef struct {
    int w, h;
    qs_format fmt;
    double *rgb;
    uint16_t *cover;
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
 * for a zero vector or L = -V (|L + V| < 1e-12), outputs untouched then. */
int qsim_ref_dirs(const int32_t l_dir[3], const int32_t v_dir[3], double l[3], double v[3],
                  double h[3]);

/* The lighting formula of light.h in double for the normal n (any length, normalized here;
 * |n| < 1e-9 lights with ambient only) and unit l, h:
 * out[c] = clamp(C_c/255 * (ka + kd*max(0, N.L)) + ks*max(0, N.H)^n, 0, 1) * 255. */
void qsim_ref_shade(const qsim_ref_material *m, const double l[3], const double h[3],
                    const double n[3], double out[3]);

#endif
