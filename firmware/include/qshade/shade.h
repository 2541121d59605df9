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
    /* the paper's Gouraud methods (docs/gouraud-family.md); numbers above stay as they are */
    QS_METHOD_GOURAUD_SIERPINSKI = 4, /* G2: four half-size lanes at the edge midpoints, values
                                         bit-identical to gouraud-incr */
    QS_METHOD_GOURAUD_EVENODD = 5,    /* G3: even and odd pixels in two 16-bit fields of one
                                         32-bit add per channel */
    QS_METHOD_GOURAUD_PACKED565 = 6,  /* G3 variant: R, G, B of an RGB565 pixel in one 32-bit
                                         accumulator, one add per pixel (RGB565 targets) */
    QS_METHOD_GOURAUD_HIGHLIGHT = 7,  /* G4: split at the specular peak of each edge (t*), exact
                                         lighting there, Gouraud on the parts */
    QS_METHOD_ADAPTIVE = 8,           /* G5: per triangle diffuse-only gouraud-incr where the
                                         specular term stays below a threshold, else phong */
    /* the paper's Phong methods (docs/phong-family.md) */
    QS_METHOD_PHONG_SEGMENTS = 9,     /* P2: exact Phong at the ends of 2^k px segments, linear
                                         inside; k per span (adaptive) or fixed (qs_shade_opts) */
    QS_METHOD_PHONG_BISECT = 10,      /* P3: normalize only at bisection points (z recurrence),
                                         linear in between, to an error bound */
    QS_METHOD_PHONG_SLERP = 11,       /* P4: N.L and N.H along the span by the slerp recurrence */
    QS_METHOD_PHONG_PAIR = 12,        /* P5: two neighbouring pixels per step */
    QS_METHOD_QUADRATIC = 13,         /* Q1: quadratic fitted from six exact samples, forward
                                         differences */
    QS_METHOD_AUTO = 14,              /* per triangle the cheapest method whose error bound meets
                                         qs_shade_opts.max_error_q8 (docs/tradeoffs.md) */
    QS_METHOD_COUNT
} qs_method;

/* Coloured vertex for qs_draw_tri: position 28.4, colour 0..255. */
typedef struct { qs_pt_q4 p; uint8_t rgb[3]; } qs_cvtx;
/* Lit vertex for qs_draw_ptri: position 28.4, normal in Q1.14 (need not be unit). */
typedef struct { qs_pt_q4 p; q1_14_t n[3]; } qs_nvtx;

/* Render settings of the methods that take parameters; a field at 0 takes its default. */
typedef struct qs_shade_opts {
    uint8_t segments_log2;  /* phong-segments: 0 = the adaptive rule, 1..5 = fixed 2^k px */
    uint8_t reserved0;      /* 0 */
    uint16_t slerp_restart_px; /* phong-slerp: exact restart every this many px, 0 = default */
    uint32_t bisect_tol_q30; /* phong-bisect: stop bisecting under this relative length error
                                of the normal (Q2.30), 0 = default */
    uint32_t max_error_q8;  /* auto: error budget in 8-bit steps, Q24.8 (256 = 1/255), 0 =
                               default */
} qs_shade_opts;

/* A render target: a frame or band (qs_fb) and an optional 16-bit z-buffer holding exactly
 * the band's pixels (width_px * band_rows entries, row-major), or NULL for no depth test.
 * With a z-buffer a pixel is written when its depth is greater than the stored value (clear
 * the buffer to 0 = farthest), and the stored value is updated. */
typedef struct {
    const qs_fb *fb;
    uint16_t *zbuf;
    const struct qs_shade_opts *opts; /* method parameters, NULL: the defaults */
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
/* true if m lights the triangle itself from the vertex normals and base colours (the Phong
 * family, gouraud-highlight, adaptive): qs_vtx then carries the base colour in rgb_q16 and the
 * normal in n_q29, and qs_scene_prepare passes both instead of a lit colour. Those of them
 * outside the Phong family draw qs_draw_tri colours as gouraud-incr (no normal, no highlight). */
bool qs_method_needs_normals(qs_method m);

/* Draw a triangle with per-vertex colours (flat: their mean; gouraud-highlight and adaptive:
 * as gouraud-incr). QS_EINVAL for a Phong-family method, QS_ENOTSUP if compiled out,
 * QS_ERANGE for coordinates beyond 32767 px. Clips to the fb band; writes nothing on error. */
qs_err qs_draw_tri(const qs_fb *fb, qs_method m, const qs_cvtx v[3]);

/* As qs_draw_tri but colours in Q16.16 0..255 (<= 255 << 16), e.g. from per-vertex lighting.
 * QS_ERANGE for a colour above 255 << 16. */
qs_err qs_draw_tri_q16(const qs_fb *fb, qs_method m, const qs_pt_q4 p[3],
                       const uint32_t rgb_q16[3][3]);

/* Draw a prepared triangle into tg: Gouraud family interpolates rgb_q16, flat uses their
 * mean; the methods of qs_method_needs_normals light with light and mat's ka, kd, ks, n the
 * normals n_q29 and the base colours rgb_q16 (the Phong family per pixel, gouraud-highlight at
 * the vertices and the edge peaks, adaptive by its rule); light and mat may be NULL for the
 * others. Depth-tested when tg->zbuf. QS_ERANGE for a colour above 255 << 16, a depth >= 2^24
 * or coordinates beyond 32767 px; QS_EINVAL for NULLs; nothing drawn then. */
qs_err qs_draw_vtx(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                   const qs_vtx v[3]);

/* Draw a lit triangle: Gouraud-family methods light each vertex, Phong-family methods light
 * each pixel, flat lights the normalized mean normal, gouraud-highlight and adaptive as in
 * qs_draw_vtx (base colour mat->rgb). Errors as qs_draw_tri. */
qs_err qs_draw_ptri(const qs_fb *fb, qs_method m, const qs_light *light, const qs_material *mat,
                    const qs_nvtx v[3]);

/* ---- what the per-triangle rules of G4 and G5 decide (for profiling and tests) ---------- */

/* Number of edges (0..3) gouraud-highlight splits for the prepared triangle v (base colours
 * and normals as for qs_draw_vtx), with the configured threshold; 0 for NULLs, a zero-area or
 * an out-of-range triangle. Cannot fail. Cost: 3 normalizations and the lighting of up to 3
 * edge points. */
int qs_highlight_split_count(const qs_light *light, const qs_material *mat, const qs_vtx v[3]);

/* true if adaptive shades v with its specular method (phong, or gouraud-highlight when
 * QS_CFG_METHOD_ADAPTIVE_HIGHLIGHT), false if diffuse-only gouraud-incr; false for NULLs.
 * Cannot fail. Cost: 3 normalizations, a cone test and up to 3 edge maxima. */
bool qs_adaptive_needs_specular(const qs_light *light, const qs_material *mat, const qs_vtx v[3]);

#endif
