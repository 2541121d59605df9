/* SPDX-License-Identifier: MIT */
/* Internal: which shared kernels the configuration compiles in. A method may be switched off
 * while another draws with its code: gouraud-incr's span serves G2, G3, G4, adaptive, auto
 * and, for triangles given colours without normals (TRI), quadratic; phong's serves adaptive, quadratic, auto and phong-fd (its fallback); the peak search serves G4, adaptive,
 * phong-segments and auto. */
#ifndef QSHADE_SRC_SHADE_NEEDS_H
#define QSHADE_SRC_SHADE_NEEDS_H

#include "qshade/config.h"

#define QS_NEED_INCR                                                                        \
    (QS_CFG_METHOD_GOURAUD_INCR || QS_CFG_METHOD_GOURAUD_SIERPINSKI ||                       \
     QS_CFG_METHOD_GOURAUD_EVENODD || QS_CFG_METHOD_GOURAUD_PACKED565 ||                     \
     QS_CFG_METHOD_GOURAUD_HIGHLIGHT || QS_CFG_METHOD_ADAPTIVE || QS_CFG_METHOD_AUTO ||      \
     QS_CFG_METHOD_QUADRATIC)
#define QS_NEED_PHONG \
    (QS_CFG_METHOD_PHONG || (QS_CFG_METHOD_ADAPTIVE && !QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT) || \
     QS_CFG_METHOD_AUTO || QS_CFG_METHOD_QUADRATIC || QS_CFG_METHOD_PHONG_FD)
/* the Phong family's base (phong/phong_base.c): every Phong-family method and phong's users */
#define QS_NEED_PHONG_BASE                                                                   \
    (QS_NEED_PHONG || QS_CFG_METHOD_PHONG_SEGMENTS || QS_CFG_METHOD_PHONG_BISECT ||           \
     QS_CFG_METHOD_PHONG_SLERP || QS_CFG_METHOD_PHONG_PAIR)
/* the one-colour fill (kernel/fill.c): flat's kernel, and the shortcut of every Gouraud- and
 * Phong-family method for a triangle of one colour (docs/scene-cost.md) */
#define QS_NEED_FILL (QS_CFG_METHOD_FLAT || QS_CFG_METHOD_GOURAUD || QS_NEED_INCR || QS_NEED_PHONG_BASE)
#define QS_NEED_HIGHLIGHT \
    (QS_CFG_METHOD_GOURAUD_HIGHLIGHT || (QS_CFG_METHOD_ADAPTIVE && QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT))
/* phong-fd's specular table, built by a draw batch for phong-fd and auto (draw.c) */
#define QS_NEED_FD_TABLE (QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES)
#define QS_NEED_PEAK \
    (QS_CFG_METHOD_GOURAUD_HIGHLIGHT || QS_CFG_METHOD_ADAPTIVE || QS_CFG_METHOD_PHONG_SEGMENTS || \
     QS_CFG_METHOD_AUTO)

#endif
