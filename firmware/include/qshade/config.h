/* SPDX-License-Identifier: MIT */
/* qshade/config.h - compile-time configuration (like LVGL's lv_conf.h).
 *
 * An application puts its own qshade_config.h on the include path (or defines
 * QS_CONFIG_FILE "path"); every switch it leaves undefined takes the default below. Without
 * one (and a compiler with __has_include: gcc 5, clang) every default applies.
 * Switching a method or format off removes its code from the link. */
#ifndef QSHADE_CONFIG_H
#define QSHADE_CONFIG_H

#ifdef __cplusplus
extern "C" {
#endif

#if defined(QS_CONFIG_FILE)
#include QS_CONFIG_FILE
#elif !defined(QS_CONFIG_SKIP)
#if defined(__has_include)
#if __has_include("qshade_config.h")
#include "qshade_config.h"
#endif /* none on the include path: every default below (-I firmware/include alone builds) */
#else
#include "qshade_config.h"
#endif
#endif

/* Every switch and tunable of the library, by module. A knob is QS_CFG_<MODULE>_<KNOB>, a
 * method switch QS_CFG_METHOD_<ID> (qshade/methods.def); each states its unit and range and
 * stops the build when set outside it. */
#define QS_CFG_RANGE_(v, lo, hi) ((v) < (lo) || (v) > (hi))

/* ---- methods (shade) -------------------------------------------------------------------
 * A method switch left undefined takes QS_CFG_METHOD_DEFAULT: 1 (everything, the default
 * build), or 0 in a config that lists the methods it uses (a profile switches methods on,
 * so a method added later stays out of it). A method switched on brings the kernels it
 * draws with (adaptive: phong or gouraud-highlight; auto: gouraud-incr and phong;
 * phong-fd: phong for the triangles it leaves to it). */
#ifndef QS_CFG_METHOD_DEFAULT
#define QS_CFG_METHOD_DEFAULT 1
#endif
#ifndef QS_CFG_METHOD_FLAT
#define QS_CFG_METHOD_FLAT QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_GOURAUD
#define QS_CFG_METHOD_GOURAUD QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_GOURAUD_INCR
#define QS_CFG_METHOD_GOURAUD_INCR QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_PHONG
#define QS_CFG_METHOD_PHONG QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_GOURAUD_SIERPINSKI
#define QS_CFG_METHOD_GOURAUD_SIERPINSKI QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_GOURAUD_EVENODD
#define QS_CFG_METHOD_GOURAUD_EVENODD QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_GOURAUD_PACKED565
#define QS_CFG_METHOD_GOURAUD_PACKED565 QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_GOURAUD_HIGHLIGHT
#define QS_CFG_METHOD_GOURAUD_HIGHLIGHT QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_ADAPTIVE
#define QS_CFG_METHOD_ADAPTIVE QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_PHONG_SEGMENTS
#define QS_CFG_METHOD_PHONG_SEGMENTS QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_PHONG_BISECT
#define QS_CFG_METHOD_PHONG_BISECT QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_PHONG_SLERP
#define QS_CFG_METHOD_PHONG_SLERP QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_PHONG_PAIR
#define QS_CFG_METHOD_PHONG_PAIR QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_QUADRATIC
#define QS_CFG_METHOD_QUADRATIC QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_AUTO
#define QS_CFG_METHOD_AUTO QS_CFG_METHOD_DEFAULT
#endif
#ifndef QS_CFG_METHOD_PHONG_FD
#define QS_CFG_METHOD_PHONG_FD QS_CFG_METHOD_DEFAULT
#endif

/* ---- shade: method tunables --------------------------------------------------------------- */
/* adaptive's specular path: 0 = phong, 1 = gouraud-highlight */
#ifndef QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT
#define QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT 0
#endif
/* adaptive: the specular path where ks max(N.H)^n * 255 reaches this, Q16.16 of the 0..255
 * scale (32768 = 1/2 of 1/255); 1..2^24 */
#ifndef QS_CFG_SHADE_ADAPTIVE_SPEC_Q16
#define QS_CFG_SHADE_ADAPTIVE_SPEC_Q16 32768
#endif
/* gouraud-sierpinski: split only triangles whose top lane (half the height) spans at least
 * this many rows; 1..1024 */
#ifndef QS_CFG_SHADE_SIERPINSKI_MIN_ROWS
#define QS_CFG_SHADE_SIERPINSKI_MIN_ROWS 8
#endif
/* gouraud-highlight: split an edge where exact lighting beats the interpolated one by more
 * than this, Q16.16 of the 0..255 scale (65536 = 1/255); 1..2^24 */
#ifndef QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16
#define QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16 65536
#endif
/* phong-segments: the adaptive rule's error budget for the interpolation, 1/256 of an 8-bit
 * step (96 = 0.375 step: the largest measured to keep 2/255, docs/phong/segments.md); 1..1024 */
#ifndef QS_CFG_SHADE_SEGMENTS_TOL_Q8
#define QS_CFG_SHADE_SEGMENTS_TOL_Q8 96u
#endif
/* phong-pair: budget of the shared normalization, 1/256 of an 8-bit step (0.25 step); 1..1024 */
#ifndef QS_CFG_SHADE_PAIR_TOL_Q8
#define QS_CFG_SHADE_PAIR_TOL_Q8 64u
#endif
/* phong-pair: a span whose specular term is provably below this everywhere drops it (no power
 * per pixel), 1/256 of an 8-bit step (32 = 1/8 step); 0..256 */
#ifndef QS_CFG_SHADE_PAIR_SPEC_CUT_Q8
#define QS_CFG_SHADE_PAIR_SPEC_CUT_Q8 32u
#endif
/* quadratic: triangles under this area (px^2) are shaded as phong (six exact samples cost as
 * much as per-pixel Phong on 2 to 3 px, docs/phong/quadratic.md); 0 (never)..65536 */
#ifndef QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2
#define QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2 4
#endif
/* phong-fd: entries of the specular table a draw batch (the scene pipeline) builds for a
 * material with the exact power (mat->spec NULL): 255 ks t^n in Q8.8 over the N.H where it
 * is >= 1/256 step, linear interpolation; 2 bytes each in qs_draw_batch, one qs_powi_q30 each
 * per batch. Error <= 255 ks 15.4 / entries^2 + 3/512 steps (512: 0.015 ks + 0.006); 0 = the
 * exact power per pixel; 0 or 16..4096 */
#ifndef QS_CFG_SHADE_FD_LUT_ENTRIES
#define QS_CFG_SHADE_FD_LUT_ENTRIES 512
#endif
/* The fused walker's loops (flat, gouraud-incr, phong-fd): 1 = a loop per format (RGB888, RGB565,
 * GRAY8) and depth test, with no branch on either (fastest; gouraud-incr's object is 12.1 KB
 * at -O2 on Cortex-M0+, 5.5 KB with 0), 0 = only the loop shared with the dither and the
 * write counter, which chooses format and depth test per pixel (smallest); 0 or 1 */
#ifndef QS_CFG_SHADE_FUSED_LOOPS
#define QS_CFG_SHADE_FUSED_LOOPS 1
#endif
/* SIMD span kernels where the compiler targets an ISA that has them (today: NEON on aarch64 and
 * Helium (MVE, __ARM_FEATURE_MVE) on Cortex-M55, gouraud-incr's fused loops for RGB888 and RGB565
 * without dither, firmware/src/shade/kernel/neon/ and helium/): 1 = the ISA kernel draws a span's
 * whole 4-px blocks and the portable loop the rest (bit-identical pixels and depth values), 0 =
 * the portable loops only. No effect on a target without such an ISA (x86 builds, Cortex-M
 * without MVE, RISC-V compile no SIMD code); 0 or 1 */
#ifndef QS_CFG_SHADE_SIMD
#define QS_CFG_SHADE_SIMD 1
#endif
/* 16-bit z-buffer support in the span loops (qs_target.zbuf); 0 or 1 */
#ifndef QS_CFG_SHADE_ZBUF
#define QS_CFG_SHADE_ZBUF 1
#endif
/* the Gouraud family fills a triangle of one lit colour with flat's kernel (the same pixels,
 * no planes stepped; docs/scene-cost.md): 1 = on (about 0.9 KB of Cortex-M0+ flash where no
 * flat is compiled in), 0 = every triangle through its method's loop; 0 or 1 */
#ifndef QS_CFG_SHADE_ONE_COLOUR_FILL
#define QS_CFG_SHADE_ONE_COLOUR_FILL 1
#endif
/* a closed convex mesh drawn without a z-buffer in the z-buffer's order (qs_scene_depth_free;
 * about 2 KB of flash on Cortex-M at -Os); 0: qs_scene_depth_free says QS_ENOTSUP and a draw
 * without z-buffer is in mesh order; 0 or 1 */
#ifndef QS_CFG_SCENE_DEPTH_FREE
#define QS_CFG_SCENE_DEPTH_FREE 1
#endif
/* per-pixel write counter (qs_fb.write_count): one pointer test per span when on; 0 or 1 */
#ifndef QS_CFG_SHADE_WRITE_COUNT
#define QS_CFG_SHADE_WRITE_COUNT 1
#endif

/* ---- fb: pixel formats ------------------------------------------------------------------ */
#ifndef QS_CFG_FB_RGB888
#define QS_CFG_FB_RGB888 1
#endif
#ifndef QS_CFG_FB_RGB565
#define QS_CFG_FB_RGB565 1 /* both byte orders */
#endif
#ifndef QS_CFG_FB_GRAY8
#define QS_CFG_FB_GRAY8 1
#endif
/* 4x4 ordered dither to RGB565 (qs_fb.dither); 0 or 1 */
#ifndef QS_CFG_FB_DITHER
#define QS_CFG_FB_DITHER 1
#endif

/* ---- raster ----------------------------------------------------------------------------- */
/* Plane setup on 32-bit targets: the 64/32 divisions by two 32-bit divides (1: about half the
 * triangle setup time on Cortex-M0+, ~200 B more flash) or libgcc's 64-bit division (0). Same
 * values either way. */
#ifndef QS_CFG_RASTER_PLANE_DIVLU
#define QS_CFG_RASTER_PLANE_DIVLU 1
#endif

/* ---- specular (qshade/specular.h) ---------------------------------------------------------
 * Each switch removes one family from the link; qs_specular_setup returns QS_ENOTSUP for a
 * method switched off, and qs_specular_choose only considers the ones compiled in. */
#ifndef QS_CFG_SPECULAR_EXACT
#define QS_CFG_SPECULAR_EXACT 1 /* exact t^n by squaring */
#endif
#ifndef QS_CFG_SPECULAR_LUT
#define QS_CFG_SPECULAR_LUT 1 /* table per material in caller storage, linear interpolation */
#endif
#ifndef QS_CFG_SPECULAR_COSK
#define QS_CFG_SPECULAR_COSK 1 /* cos^k(c acos t), c = n/k and c = sqrt(n/k), k = 1..4 */
#endif
#ifndef QS_CFG_SPECULAR_SCHLICK
#define QS_CFG_SPECULAR_SCHLICK 1 /* t / (t + n (1 - t)) */
#endif
#ifndef QS_CFG_SPECULAR_SCHLICK_MOD
#define QS_CFG_SPECULAR_SCHLICK_MOD 1 /* t^m / (t^m + n (1 - t)), m = 2^j fitted per n */
#endif
#ifndef QS_CFG_SPECULAR_POLY
#define QS_CFG_SPECULAR_POLY 1 /* max(0, 1 - c (1 - t))^k, k = 2, 3; c = n/k or fitted */
#endif
#ifndef QS_CFG_SPECULAR_CHOOSE
#define QS_CFG_SPECULAR_CHOOSE 1 /* qs_specular_choose / qs_specular_bound and their table */
#endif

/* ---- proto: CAN node (qshade/proto.h, qshade/isotp.h) ------------------------------------ */
/* mesh pool slots a node can have; 1..64 */
#ifndef QS_CFG_PROTO_MAX_SLOTS
#define QS_CFG_PROTO_MAX_SLOTS 8u
#endif
/* bytes of pending replies per message (version byte included); 16..4095 */
#ifndef QS_CFG_PROTO_REPLY_MAX
#define QS_CFG_PROTO_REPLY_MAX 192u
#endif
/* authenticated mode of the node (qshade/auth.h, docs/protocol-auth.md): 0 leaves out the
 * receiver state (sizeof qs_auth_rx + 16 bytes of RAM per node) and the code that would pull
 * AES and CMAC into an image; a node configured with a key then fails init (QS_ENOTSUP) */
#ifndef QS_CFG_PROTO_AUTH
#define QS_CFG_PROTO_AUTH 1
#endif
/* ISO-TP: frames queued per on_frame/poll call at most (the default of qs_isotp_cfg); 1..255 */
#ifndef QS_CFG_PROTO_ISOTP_TX_BURST
#define QS_CFG_PROTO_ISOTP_TX_BURST 16u
#endif

/* ---- panel: SPI panel drivers (qshade/panel.h) -------------------------------------------
 * Each controller's table and descriptor; ASYNC keeps the double-buffered band streaming
 * (write_async + flush) in qs_panel_stream. */
#ifndef QS_CFG_PANEL_ST7789
#define QS_CFG_PANEL_ST7789 1
#endif
#ifndef QS_CFG_PANEL_ILI9341
#define QS_CFG_PANEL_ILI9341 1
#endif
#ifndef QS_CFG_PANEL_GC9A01
#define QS_CFG_PANEL_GC9A01 1
#endif
#ifndef QS_CFG_PANEL_ASYNC
#define QS_CFG_PANEL_ASYNC 1
#endif

/* ---- range checks ------------------------------------------------------------------------- */
#define QS_CFG_BOOL_BAD_(v) ((v) != 0 && (v) != 1)
#if QS_CFG_BOOL_BAD_(QS_CFG_METHOD_DEFAULT) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_FLAT) ||              \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_GOURAUD) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_GOURAUD_INCR) ||        \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_PHONG) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_GOURAUD_SIERPINSKI) ||    \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_GOURAUD_EVENODD) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_GOURAUD_PACKED565) || \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_GOURAUD_HIGHLIGHT) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_ADAPTIVE) ||  \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_PHONG_SEGMENTS) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_PHONG_BISECT) || \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_PHONG_SLERP) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_PHONG_PAIR) ||      \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_QUADRATIC) || QS_CFG_BOOL_BAD_(QS_CFG_METHOD_AUTO) ||          \
    QS_CFG_BOOL_BAD_(QS_CFG_METHOD_PHONG_FD)
#error "qshade config: a QS_CFG_METHOD_* switch must be 0 or 1"
#endif
#if QS_CFG_BOOL_BAD_(QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT) || QS_CFG_BOOL_BAD_(QS_CFG_SHADE_ZBUF) ||     \
    QS_CFG_BOOL_BAD_(QS_CFG_SHADE_FUSED_LOOPS) || QS_CFG_BOOL_BAD_(QS_CFG_SCENE_DEPTH_FREE) ||      \
    QS_CFG_BOOL_BAD_(QS_CFG_SHADE_ONE_COLOUR_FILL) || QS_CFG_BOOL_BAD_(QS_CFG_SHADE_SIMD) ||        \
    QS_CFG_BOOL_BAD_(QS_CFG_SHADE_WRITE_COUNT) || QS_CFG_BOOL_BAD_(QS_CFG_FB_RGB888) ||              \
    QS_CFG_BOOL_BAD_(QS_CFG_FB_RGB565) || QS_CFG_BOOL_BAD_(QS_CFG_FB_GRAY8) ||                       \
    QS_CFG_BOOL_BAD_(QS_CFG_FB_DITHER) || QS_CFG_BOOL_BAD_(QS_CFG_RASTER_PLANE_DIVLU) ||             \
    QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_EXACT) || QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_LUT) ||              \
    QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_COSK) || QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_SCHLICK) ||           \
    QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_SCHLICK_MOD) || QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_POLY) ||       \
    QS_CFG_BOOL_BAD_(QS_CFG_SPECULAR_CHOOSE) || QS_CFG_BOOL_BAD_(QS_CFG_PANEL_ST7789) ||             \
    QS_CFG_BOOL_BAD_(QS_CFG_PANEL_ILI9341) || QS_CFG_BOOL_BAD_(QS_CFG_PANEL_GC9A01) ||               \
    QS_CFG_BOOL_BAD_(QS_CFG_PANEL_ASYNC)
#error "qshade config: an on/off switch (QS_CFG_SHADE_ZBUF, QS_CFG_FB_*, ...) must be 0 or 1"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_ADAPTIVE_SPEC_Q16, 1, 16777216)
#error "qshade config: QS_CFG_SHADE_ADAPTIVE_SPEC_Q16 must be 1..2^24"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_SIERPINSKI_MIN_ROWS, 1, 1024)
#error "qshade config: QS_CFG_SHADE_SIERPINSKI_MIN_ROWS must be 1..1024"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16, 1, 16777216)
#error "qshade config: QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16 must be 1..2^24"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_SEGMENTS_TOL_Q8, 1, 1024)
#error "qshade config: QS_CFG_SHADE_SEGMENTS_TOL_Q8 must be 1..1024"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_PAIR_TOL_Q8, 1, 1024)
#error "qshade config: QS_CFG_SHADE_PAIR_TOL_Q8 must be 1..1024"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_PAIR_SPEC_CUT_Q8, 0, 256)
#error "qshade config: QS_CFG_SHADE_PAIR_SPEC_CUT_Q8 must be 0..256"
#endif
#if QS_CFG_RANGE_(QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2, 0, 65536)
#error "qshade config: QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2 must be 0..65536"
#endif
#if QS_CFG_SHADE_FD_LUT_ENTRIES != 0 && (QS_CFG_SHADE_FD_LUT_ENTRIES < 16 || QS_CFG_SHADE_FD_LUT_ENTRIES > 4096)
#error "qshade config: QS_CFG_SHADE_FD_LUT_ENTRIES must be 0 or 16..4096"
#endif
#if QS_CFG_RANGE_(QS_CFG_PROTO_MAX_SLOTS, 1, 64)
#error "qshade config: QS_CFG_PROTO_MAX_SLOTS must be 1..64"
#endif
#if QS_CFG_RANGE_(QS_CFG_PROTO_REPLY_MAX, 16, 4095)
#error "qshade config: QS_CFG_PROTO_REPLY_MAX must be 16..4095"
#endif
#if QS_CFG_RANGE_(QS_CFG_PROTO_AUTH, 0, 1)
#error "qshade config: QS_CFG_PROTO_AUTH must be 0 or 1"
#endif
#if QS_CFG_RANGE_(QS_CFG_PROTO_ISOTP_TX_BURST, 1, 255)
#error "qshade config: QS_CFG_PROTO_ISOTP_TX_BURST must be 1..255"
#endif
#if !QS_CFG_FB_RGB888 && !QS_CFG_FB_RGB565 && !QS_CFG_FB_GRAY8
#error "qshade config: at least one pixel format (QS_CFG_FB_*) must be on"
#endif

/* Internal: gcc turns fill/copy loops into memset/memcpy calls, which freestanding code
 * lacks; functions with such loops carry this attribute. */
#if defined(__GNUC__) && !defined(__clang__)
#define QS_NO_LIBC_IDIOMS __attribute__((optimize("no-tree-loop-distribute-patterns")))
#else
#define QS_NO_LIBC_IDIOMS
#endif

#ifdef __cplusplus
}
#endif

#endif
