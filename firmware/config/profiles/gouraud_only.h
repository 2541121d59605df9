/* Profile: gouraud-incr only, RGB565 only (smallest MCU build). The paper's other Gouraud
 * methods default to gouraud-incr's switch: switched off here, switch one back on to use it. */
#ifndef QSHADE_PROFILE_GOURAUD_ONLY_H
#define QSHADE_PROFILE_GOURAUD_ONLY_H
#define QS_CFG_METHOD_FLAT 0
#define QS_CFG_METHOD_GOURAUD 0
#define QS_CFG_METHOD_PHONG 0
#define QS_CFG_FMT_RGB888 0
#define QS_CFG_FMT_GRAY8 0
#define QS_CFG_WRITE_COUNT 0
#define QS_CFG_METHOD_GOURAUD_SIERPINSKI 0
#define QS_CFG_METHOD_GOURAUD_EVENODD 0
#define QS_CFG_METHOD_GOURAUD_PACKED565 0
#define QS_CFG_METHOD_GOURAUD_HIGHLIGHT 0
#define QS_CFG_METHOD_ADAPTIVE 0
#define QS_CFG_PLANE_DIVLU 0 /* smallest: libgcc's 64-bit division in plane setup */
#endif
