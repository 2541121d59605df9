/* SPDX-License-Identifier: MIT */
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

#ifdef __cplusplus
extern "C" {
#endif

/* Method flags (the FLAGS column of qshade/methods.def): one family, plus what it takes. */
#define QS_MF_FAMILY_FLAT 0x01u      /* one colour per triangle */
#define QS_MF_FAMILY_GOURAUD 0x02u   /* interpolated colours (docs/gouraud-family.md) */
#define QS_MF_FAMILY_PHONG 0x04u     /* interpolated normals, lit per pixel (docs/phong-family.md) */
#define QS_MF_FAMILY_QUADRATIC 0x08u /* colours fitted per triangle from exact samples */
#define QS_MF_FAMILY_AUTO 0x10u      /* chooses another method per triangle */
#define QS_MF_NORMALS 0x100u         /* lights the triangle itself from normals and base colours */
#define QS_MF_TRI_COLOUR 0x200u      /* one lit colour per triangle from the mean normal */

/* The methods, values as on the wire (qshade/methods.def). */
typedef enum {
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) QS_METHOD_##ID = WIRE,
#include "qshade/methods.def"
#undef QS_METHOD_DEF
    QS_METHOD_COUNT = 0
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) +1
#include "qshade/methods.def"

#undef QS_METHOD_DEF
} qs_method;

/* Coloured vertex for qs_draw_tri: position 28.4, colour 0..255. */
typedef struct { qs_pt_q4 p; uint8_t rgb[3]; } qs_cvtx;
/* Lit vertex for qs_draw_ptri: position 28.4, normal in Q1.14 (need not be unit). */
typedef struct { qs_pt_q4 p; q1_14_t n[3]; } qs_nvtx;

/* Render settings of the methods that take parameters; a field at 0 takes its default. */
typedef struct qs_shade_opts {
    uint8_t segments_log2;  /* phong-segments: 0 = the adaptive rule, 1..5 = fixed 2^k px */
    uint8_t general;        /* 1: no triangle takes the shortcuts that model only what it needs
                               (docs/scene-cost.md: no specular work for ks = 0, one colour
                               filled, one lighting for equal normals), every one through its
                               method's general path, pixel for pixel the same (tests, benches);
                               0: the shortcuts */
    uint16_t slerp_restart_px; /* phong-slerp: exact restart every this many px, 0 = default */
    uint32_t bisect_tol_q30; /* phong-bisect: stop bisecting under this relative length error
                                of the normal (Q2.30), 0 = default */
    uint32_t max_error_q8;  /* auto: error budget in 8-bit steps, Q24.8 (256 = 1/255), 0 =
                               default */
    uint32_t auto_methods;  /* auto: decide as a build whose compiled-in methods are these
                               (bit m for qs_method m, taken within the compiled-in ones): its
                               candidates, safe method and gate; 0 = every compiled-in one.
                               What `qshade-sim profile` checks a smaller build against */
    uint32_t *auto_picks;   /* auto: if not NULL, auto_picks[m] += 1 for each triangle auto
                               draws with method m (QS_METHOD_COUNT entries + 1, the last for
                               its diffuse-only gouraud-incr): the methods a scene uses */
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
/* The QS_MF_* flags of m (qshade/methods.def); 0 for an invalid value. Cannot fail. */
uint32_t qs_method_flags(qs_method m);
/* true if qs_scene_prepare keeps base colours and normals in qs_vtx for m instead of lit
 * colours: the methods of qs_method_needs_normals and those with one colour per triangle. */
bool qs_method_takes_base(qs_method m);
/* The per-triangle colour step for vertices v holding base colours and normals (as for
 * qs_method_takes_base): for a method with one colour per triangle (flat) every rgb_q16 of v
 * becomes the lighting of the normalized mean of the unit vertex normals with the mean base
 * colour (rounded to 0..255); v is unchanged for the other methods and for NULLs. Cannot fail. */
void qs_method_tri_colour(qs_method m, const qs_light *light, const qs_material *mat, qs_vtx v[3]);
/* As qs_draw_ptri, into a target (depth buffer, method options). */
qs_err qs_draw_ptri_target(const qs_target *tg, qs_method m, const qs_light *light,
                           const qs_material *mat, const qs_nvtx v[3]);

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

#if QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES
/* phong-fd's specular term 255 ks t^n (t = N.H) as a table, built by qs_draw_batch_begin for a
 * material with the exact power (read by the method only). Position of t: (t - t_base) * scale
 * >> 24 in Q16 entries (t <= 1); below t_base the term is <= 255 / 2^16 step and dropped. */
typedef struct {
    int32_t t_base_q30;
    uint32_t scale;
    uint16_t spec_q8[QS_CFG_SHADE_FD_LUT_ENTRIES + 2]; /* Q8.8; the last repeats (i + 1 at t = 1) */
} qs_fd_spec_table;
#endif

/* Many qs_draw_vtx calls into one target with one method and lighting, their common checks
 * made once (the scene pipeline draws a band's triangles through one). */
typedef struct {
    const qs_target *tg;
    qs_method m;
    const qs_light *light;
    const qs_material *mat;
    bool lights; /* m lights from normals: qs_vtx carries base colours and normals */
    bool base;   /* qs_method_takes_base(m) */
    bool tri_colour; /* m has a per-triangle colour step (qs_method_tri_colour) */
#if QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES
    qs_fd_spec_table fd_spec; /* phong-fd's (and auto's) specular term (valid when fd_spec_on) */
    bool fd_spec_on;
#endif
#if QS_CFG_METHOD_AUTO
    uint32_t auto_gate_px; /* auto: triangles of at most this area (px) skip the decision */
#endif
} qs_draw_batch;

/* Check tg, m, light and mat once, as qs_draw_vtx does; errors as qs_draw_vtx's. phong-fd and
 * auto with mat->spec NULL: builds phong-fd's specular table (QS_CFG_SHADE_FD_LUT_ENTRIES + 1
 * powers); auto: its gate (one pass over its cost table). */
qs_err qs_draw_batch_begin(qs_draw_batch *b, const qs_target *tg, qs_method m, const qs_light *light,
                           const qs_material *mat);

/* qs_draw_vtx with b's target, method and lighting for v that the caller has proved in range
 * (coordinates within +-QS_COORD_MAX_Q4, colours <= 255 << 16, depths < 2^24 with a
 * z-buffer; n_q29 read only when b->lights): nothing rechecked. true when qs_draw_vtx would
 * return QS_OK (also for a zero-area triangle or one outside the band: nothing drawn). */
bool qs_draw_batch_vtx(const qs_draw_batch *b, const qs_vtx v[3]);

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
 * QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT), false if diffuse-only gouraud-incr; false for NULLs.
 * Cannot fail. Cost: 3 normalizations, a cone test and up to 3 edge maxima. */
bool qs_adaptive_needs_specular(const qs_light *light, const qs_material *mat, const qs_vtx v[3]);

#ifdef __cplusplus
}
#endif

#endif
