/* qshade/config.h - compile-time configuration (like LVGL's lv_conf.h).
 *
 * An application puts its own qshade_config.h on the include path (or defines
 * QS_CONFIG_FILE "path"); every switch it leaves undefined takes the default below.
 * Switching a method or format off removes its code from the link. */
#ifndef QSHADE_CONFIG_H
#define QSHADE_CONFIG_H

#if defined(QS_CONFIG_FILE)
#include QS_CONFIG_FILE
#elif !defined(QS_CONFIG_SKIP)
#include "qshade_config.h"
#endif

#ifndef QS_CFG_METHOD_FLAT
#define QS_CFG_METHOD_FLAT 1
#endif
#ifndef QS_CFG_METHOD_GOURAUD
#define QS_CFG_METHOD_GOURAUD 1
#endif
#ifndef QS_CFG_METHOD_GOURAUD_INCR
#define QS_CFG_METHOD_GOURAUD_INCR 1
#endif
#ifndef QS_CFG_METHOD_PHONG
#define QS_CFG_METHOD_PHONG 1
#endif

/* The paper's Gouraud methods (docs/gouraud-family.md). G2, G3 and G4 share gouraud-incr's
 * planes and default to its switch; adaptive defaults to on when its two paths are in. */
#ifndef QS_CFG_METHOD_GOURAUD_SIERPINSKI
#define QS_CFG_METHOD_GOURAUD_SIERPINSKI QS_CFG_METHOD_GOURAUD_INCR
#endif
#ifndef QS_CFG_METHOD_GOURAUD_EVENODD
#define QS_CFG_METHOD_GOURAUD_EVENODD QS_CFG_METHOD_GOURAUD_INCR
#endif
#ifndef QS_CFG_METHOD_GOURAUD_PACKED565
#define QS_CFG_METHOD_GOURAUD_PACKED565 QS_CFG_METHOD_GOURAUD_INCR
#endif
#ifndef QS_CFG_METHOD_GOURAUD_HIGHLIGHT
#define QS_CFG_METHOD_GOURAUD_HIGHLIGHT QS_CFG_METHOD_GOURAUD_INCR
#endif
/* adaptive's specular path: 0 = phong, 1 = gouraud-highlight */
#ifndef QS_CFG_METHOD_ADAPTIVE_HIGHLIGHT
#define QS_CFG_METHOD_ADAPTIVE_HIGHLIGHT 0
#endif
#ifndef QS_CFG_METHOD_ADAPTIVE
#if QS_CFG_METHOD_ADAPTIVE_HIGHLIGHT
#define QS_CFG_METHOD_ADAPTIVE (QS_CFG_METHOD_GOURAUD_INCR && QS_CFG_METHOD_GOURAUD_HIGHLIGHT)
#else
#define QS_CFG_METHOD_ADAPTIVE (QS_CFG_METHOD_GOURAUD_INCR && QS_CFG_METHOD_PHONG)
#endif
#endif
/* The paper's Phong methods (docs/phong-family.md) default to phong's switch; auto to on
 * when gouraud-incr and phong are on (it chooses among the methods compiled in). */
#ifndef QS_CFG_METHOD_PHONG_SEGMENTS
#define QS_CFG_METHOD_PHONG_SEGMENTS QS_CFG_METHOD_PHONG
#endif
#ifndef QS_CFG_METHOD_PHONG_BISECT
#define QS_CFG_METHOD_PHONG_BISECT QS_CFG_METHOD_PHONG
#endif
#ifndef QS_CFG_METHOD_PHONG_SLERP
#define QS_CFG_METHOD_PHONG_SLERP QS_CFG_METHOD_PHONG
#endif
#ifndef QS_CFG_METHOD_PHONG_PAIR
#define QS_CFG_METHOD_PHONG_PAIR QS_CFG_METHOD_PHONG
#endif
#ifndef QS_CFG_METHOD_QUADRATIC
#define QS_CFG_METHOD_QUADRATIC QS_CFG_METHOD_PHONG
#endif
#ifndef QS_CFG_METHOD_AUTO
#define QS_CFG_METHOD_AUTO (QS_CFG_METHOD_GOURAUD_INCR && QS_CFG_METHOD_PHONG)
#endif
/* G2: split only triangles whose top lane (half the height) spans at least this many rows */
#ifndef QS_CFG_METHOD_SIERPINSKI_MIN_ROWS
#define QS_CFG_METHOD_SIERPINSKI_MIN_ROWS 8
#endif
/* G4: split an edge where exact lighting beats the interpolated one by more than this, in
 * Q16.16 of the 0..255 scale (65536 = 1/255) */
#ifndef QS_CFG_METHOD_HIGHLIGHT_SPLIT_Q16
#define QS_CFG_METHOD_HIGHLIGHT_SPLIT_Q16 65536
#endif
/* G5: the specular path where ks max(N.H)^n * 255 reaches this, Q16.16 (32768 = 1/2 of 1/255) */
#ifndef QS_CFG_METHOD_ADAPTIVE_SPEC_Q16
#define QS_CFG_METHOD_ADAPTIVE_SPEC_Q16 32768
#endif

#ifndef QS_CFG_FMT_RGB888
#define QS_CFG_FMT_RGB888 1
#endif
#ifndef QS_CFG_FMT_RGB565
#define QS_CFG_FMT_RGB565 1 /* both byte orders */
#endif
#ifndef QS_CFG_FMT_GRAY8
#define QS_CFG_FMT_GRAY8 1
#endif
#ifndef QS_CFG_DITHER
#define QS_CFG_DITHER 1
#endif

/* Plane setup on 32-bit targets: the 64/32 divisions by two 32-bit divides (1: about half the
 * triangle setup time on Cortex-M0+, ~200 B more flash) or libgcc's 64-bit division (0). Same
 * values either way. */
#ifndef QS_CFG_PLANE_DIVLU
#define QS_CFG_PLANE_DIVLU 1
#endif

/* 16-bit z-buffer support in the span loops (qs_target.zbuf). */
#ifndef QS_CFG_ZBUF
#define QS_CFG_ZBUF 1
#endif

/* Per-pixel write counter (qs_fb.write_count): one pointer test per span when on. */
#ifndef QS_CFG_WRITE_COUNT
#define QS_CFG_WRITE_COUNT 1
#endif

/* Specular term implementations (qshade/spec.h): each switch removes one family from the
 * link; qs_specular_setup returns QS_ENOTSUP for a method switched off, and
 * qs_specular_choose only considers the ones compiled in. */
#ifndef QS_CFG_SPEC_EXACT
#define QS_CFG_SPEC_EXACT 1 /* exact t^n by squaring */
#endif
#ifndef QS_CFG_SPEC_LUT
#define QS_CFG_SPEC_LUT 1 /* table per material in caller storage, linear interpolation */
#endif
#ifndef QS_CFG_SPEC_COSK
#define QS_CFG_SPEC_COSK 1 /* cos^k(c acos t), c = n/k and c = sqrt(n/k), k = 1..4 */
#endif
#ifndef QS_CFG_SPEC_SCHLICK
#define QS_CFG_SPEC_SCHLICK 1 /* t / (t + n (1 - t)) */
#endif
#ifndef QS_CFG_SPEC_SCHLICK_MOD
#define QS_CFG_SPEC_SCHLICK_MOD 1 /* t^m / (t^m + n (1 - t)), m = 2^j fitted per n */
#endif
#ifndef QS_CFG_SPEC_POLY
#define QS_CFG_SPEC_POLY 1 /* max(0, 1 - c (1 - t))^k, k = 2, 3; c = n/k or fitted */
#endif
#ifndef QS_CFG_SPEC_CHOOSE
#define QS_CFG_SPEC_CHOOSE 1 /* qs_specular_choose / qs_specular_bound and their table */
#endif

/* SPI panel drivers (qshade/panel.h): each controller's table and descriptor; ASYNC keeps the
 * double-buffered band streaming (write_async + flush) in qs_panel_stream. */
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

/* Internal: gcc turns fill/copy loops into memset/memcpy calls, which freestanding code
 * lacks; functions with such loops carry this attribute. */
#if defined(__GNUC__) && !defined(__clang__)
#define QS_NO_LIBC_IDIOMS __attribute__((optimize("no-tree-loop-distribute-patterns")))
#else
#define QS_NO_LIBC_IDIOMS
#endif

#endif
