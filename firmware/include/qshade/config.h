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

/* 16-bit z-buffer support in the span loops (qs_target.zbuf). */
#ifndef QS_CFG_ZBUF
#define QS_CFG_ZBUF 1
#endif

/* Per-pixel write counter (qs_fb.write_count): one pointer test per span when on. */
#ifndef QS_CFG_WRITE_COUNT
#define QS_CFG_WRITE_COUNT 1
#endif

/* Internal: gcc turns fill/copy loops into memset/memcpy calls, which freestanding code
 * lacks; functions with such loops carry this attribute. */
#if defined(__GNUC__) && !defined(__clang__)
#define QS_NO_LIBC_IDIOMS __attribute__((optimize("no-tree-loop-distribute-patterns")))
#else
#define QS_NO_LIBC_IDIOMS
#endif

#endif
