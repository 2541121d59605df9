/* Profile: phong only (per-pixel lighting), RGB565 only (MCU build with the best shading).
 * The paper's Phong methods default to phong's switch: switched off here, switch one back on
 * to use it (docs/phong-family.md). */
#ifndef QSHADE_PROFILE_PHONG_H
#define QSHADE_PROFILE_PHONG_H
#define QS_CFG_METHOD_FLAT 0
#define QS_CFG_METHOD_GOURAUD 0
#define QS_CFG_METHOD_GOURAUD_INCR 0
#define QS_CFG_METHOD_PHONG 1
#define QS_CFG_FMT_RGB888 0
#define QS_CFG_FMT_GRAY8 0
#define QS_CFG_WRITE_COUNT 0
#define QS_CFG_METHOD_PHONG_SEGMENTS 0
#define QS_CFG_METHOD_PHONG_BISECT 0
#define QS_CFG_METHOD_PHONG_SLERP 0
#define QS_CFG_METHOD_PHONG_PAIR 0
#define QS_CFG_METHOD_QUADRATIC 0
#endif
