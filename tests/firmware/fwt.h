/* SPDX-License-Identifier: MIT */
/* tests/firmware/fwt.h - the firmware test set, shared by the target images (run under QEMU)
 * and the host program that prints the expected list (same sources, same library).
 *
 * Everything here is freestanding C11 and integer-only like the library: the scenes are
 * built from integers with the library's own helpers, procedural meshes are generated with
 * qs_sin_q30/qs_cos_q30, and the only mesh given as data is sphere-bench's (a header made by
 * build/qshade-mesh). Output is one text line at a time through fwt_out(), which the
 * platform provides (semihosting on targets, stdout on the host). */
#ifndef QSHADE_TESTS_FIRMWARE_FWT_H
#define QSHADE_TESTS_FIRMWARE_FWT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/scene.h"

/* Platform: write one line (no newline in s; the platform adds it). */
void fwt_out(const char *s);

/* A line under construction (truncates silently beyond its buffer). */
typedef struct {
    char buf[192];
    size_t n;
} fwt_line;
void fwt_line_start(fwt_line *l, const char *s);
void fwt_line_str(fwt_line *l, const char *s);
void fwt_line_dec(fwt_line *l, uint32_t v);
void fwt_line_hex(fwt_line *l, uint32_t v); /* 8 lower-case hex digits */
void fwt_line_emit(fwt_line *l);

/* The checks of a self-checking image (the HAL and panel images): one line "ok   WHAT A B" or
 * "FAIL WHAT A B" per check, counted; fwt_check_end prints "end CHECKS FAILURES" and returns 1
 * if any failed, else 0. */
void fwt_check(bool ok, const char *what, uint32_t a, uint32_t b);
int fwt_check_end(void);

/* Streaming CRC-32 with qs_crc32's definition: crc = fwt_crc_begin(); crc = fwt_crc_add(crc,
 * p, n) ...; fwt_crc_end(crc) equals qs_crc32 over the concatenated bytes. */
uint32_t fwt_crc_begin(void);
uint32_t fwt_crc_add(uint32_t crc, const uint8_t *p, size_t n);
uint32_t fwt_crc_end(uint32_t crc);

/* Test set. FWT_SET_SMALL leaves out sphere-bench (the set that fits 16 KB of RAM).
 * Prints one line per (scene, method, format) and a last line "end <lines> <failures>";
 * returns the number of failures (an unexpected error code, a band render differing from
 * the full-frame one): 0 on success. */
#define FWT_SET_SMALL 1u
unsigned fwt_run(unsigned flags);

/* ---- sphere-bench (sim/scene_defs.h), built from integers --------------------------------- */
#define FWT_SB_FOVY 715827883u         /* lround(60 / 360 * 2^32) */
#define FWT_SB_NEAR 32768              /* 0.5 in Q16.16 */
#define FWT_SB_FAR 655360              /* 10 */
#define FWT_SB_EYE 137626              /* lround(2.1 * 65536) */
#define FWT_SB_TILT 238609294u         /* lround(20 / 360 * 2^32) */
#define FWT_SB_SPIN (1u << 23)         /* 2^32 / 512 */
#define FWT_SB_W 320
#define FWT_SB_H 240

typedef struct {
    qs_camera cam;
    qs_xform mv;
    qs_light light;
    qs_material mat;
    qs_scene_params sp;
} fwt_scene3d;

/* sphere-bench camera (w x h, sphere-bench's fovy, near, far), light, material and the
 * model-view of frame `frame` for method m. QS_OK or the library's error. */
qs_err fwt_sb_setup(fwt_scene3d *s, uint16_t w, uint16_t h, uint32_t frame, qs_method m);

/* The sphere-bench mesh (sphere 32 x 32 with colour by position), const data; NULL when the
 * image was built without it (FWT_NO_SPHERE_BENCH). */
const qs_mesh *fwt_sb_mesh(void);
/* sphere-bench's vertices with the convex triangulation's indices (flags 0); false without
 * sphere-bench. */
bool fwt_sb_mesh_convex(qs_mesh *out);

/* Optional hooks around the measured parts of a banded frame (the count image sets begin and
 * end to its marker functions; NULL elsewhere). After each begin/end pair, note() says what
 * it was: part 0 prepare, 1 clear (colour + depth of one band), 2 draw (one band, with the
 * band's covered pixels and triangles drawn). */
typedef struct {
    void (*begin)(void);
    void (*end)(void);
    void (*note)(uint32_t part, uint32_t band, uint32_t px, uint32_t tris);
} fwt_hooks;

/* Render a frame of s with mesh m in bands of band_rows rows, format fmt (cleared to black,
 * z-buffer cleared to 0 per band) using caller memory: band (pitch * band_rows bytes), zbuf
 * (w * band_rows entries), scratch (m->n_vert * QS_SCENE_VTX_BYTES). *crc: qs_crc32 of the
 * whole frame (streamed band by band), *px: covered pixels (non-zero depth), *tris: triangles
 * drawn (summed over bands). QS_OK or the first error. */
qs_err fwt_render_banded(const fwt_scene3d *s, const qs_mesh *m, qs_format fmt, bool dither,
                         uint16_t band_rows, uint8_t *band, size_t band_bytes, uint16_t *zbuf,
                         void *scratch, size_t scratch_bytes, const fwt_hooks *hooks,
                         uint32_t *crc, uint32_t *px, uint32_t *tris);

#endif
