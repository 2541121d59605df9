/* qshade/shade.h - shading methods and the triangle draw calls.
 *
 * A method is a per-triangle setup plus a span kernel; the rasterizer (raster.h) owns the
 * coverage, so every method writes exactly the same pixel set. Methods are chosen at run
 * time by qs_method and compiled in or out by qshade_config.h (QS_CFG_METHOD_*). */
#ifndef QSHADE_SHADE_H
#define QSHADE_SHADE_H

#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fb.h"
#include "qshade/fixed.h"
#include "qshade/light.h"
#include "qshade/raster.h"

typedef enum {
    QS_METHOD_FLAT = 0,         /* one colour per triangle (centroid colour / centroid normal) */
    QS_METHOD_GOURAUD = 1,      /* classic: edge interpolation, one division per span */
    QS_METHOD_GOURAUD_INCR = 2, /* G1: constant plane increments, no division per span */
    QS_METHOD_PHONG = 3,        /* per pixel: interpolated normal, normalized, exact t^n */
    QS_METHOD_COUNT
} qs_method;

/* Coloured vertex for qs_draw_tri: position 28.4, colour 0..255. */
typedef struct { qs_pt_q4 p; uint8_t rgb[3]; } qs_cvtx;
/* Lit vertex for qs_draw_ptri: position 28.4, normal in Q1.14 (need not be unit). */
typedef struct { qs_pt_q4 p; q1_14_t n[3]; } qs_nvtx;

/* A render target: a frame or band (qs_fb) and an optional 16-bit z-buffer holding exactly
 * the band's pixels (width_px * band_rows entries, row-major), or NULL for no depth test.
 * With a z-buffer a pixel is written when its depth is greater than the stored value (clear
 * the buffer to 0 = farthest), and the stored value is updated. */
typedef struct {
    const qs_fb *fb;
    uint16_t *zbuf;
} qs_target;

/* A fully prepared vertex (the pipeline's output): position 28.4; depth in Q16.8 (0..65535.996,
 * larger = nearer; linear in screen space, e.g. 65535 * near / -z); colour (Q16.16,
 * 0..255 << 16): the lit colour for the Gouraud family and flat, the base colour C of the
 * lighting formula for the Phong family (interpolated per pixel, so per-vertex colours work);
 * normal for the Phong family (any length, Q2.29). */
typedef struct {
    qs_pt_q4 p;
    uint32_t depth_q8;
    uint32_t rgb_q16[3];
    int32_t n_q29[3];
} qs_vtx;

/* Stable lower-case name ("gouraud-incr"); "?" for an invalid value. Cannot fail. */
const char *qs_method_name(qs_method m);
/* Parse a name as printed by qs_method_name. QS_EINVAL for an unknown name,
 * QS_ENOTSUP for a known one compiled out. */
qs_err qs_method_parse(const char *name, qs_method *out);
/* true if m is compiled in. */
bool qs_method_available(qs_method m);
/* true if m interpolates normals per pixel (it cannot draw qs_draw_tri colours). */
bool qs_method_is_phong_family(qs_method m);

/* Draw a triangle with per-vertex colours (flat: their mean). QS_EINVAL for a Phong-family
 * method, QS_ENOTSUP if compiled out, QS_ERANGE for coordinates beyond 32767 px. Clips to
 * the fb band; writes nothing on error. */
qs_err qs_draw_tri(const qs_fb *fb, qs_method m, const qs_cvtx v[3]);

/* As qs_draw_tri but colours in Q16.16 0..255 (<= 255 << 16), e.g. from per-vertex lighting.
 * QS_ERANGE for a colour above 255 << 16. */
qs_err qs_draw_tri_q16(const qs_fb *fb, qs_method m, const qs_pt_q4 p[3],
                       const uint32_t rgb_q16[3][3]);

/* Draw a prepared triangle into tg: Gouraud family interpolates rgb_q16, flat uses their
 * mean, the Phong family lights the interpolated n_q29 per pixel with light and mat's ka, kd,
 * ks, n and the interpolated base colour rgb_q16 (light and mat may be NULL for the others). Depth-tested when tg->zbuf. QS_ERANGE for a colour above 255 << 16,
 * a depth >= 2^24 or coordinates beyond 32767 px; QS_EINVAL for NULLs; nothing drawn then. */
qs_err qs_draw_vtx(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                   const qs_vtx v[3]);

/* Draw a lit triangle: Gouraud-family methods light each vertex, Phong-family methods light
 * each pixel, flat lights the normalized mean normal. Errors as qs_draw_tri. */
qs_err qs_draw_ptri(const qs_fb *fb, qs_method m, const qs_light *light, const qs_material *mat,
                    const qs_nvtx v[3]);

#endif
