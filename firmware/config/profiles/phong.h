/* Profile: Phong only (per-pixel lighting), RGB565 only (MCU build with the best shading). */
#ifndef QSHADE_PROFILE_PHONG_H
#define QSHADE_PROFILE_PHONG_H
#define QS_CFG_METHOD_FLAT 0
#define QS_CFG_METHOD_GOURAUD 0
#define QS_CFG_METHOD_GOURAUD_INCR 0
#define QS_CFG_METHOD_PHONG 1
#define QS_CFG_FMT_RGB888 0
#define QS_CFG_FMT_GRAY8 0
#define QS_CFG_WRITE_COUNT 0
#endif
