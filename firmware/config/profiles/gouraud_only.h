/* Profile: Gouraud family only, RGB565 only (smallest MCU build). */
#ifndef QSHADE_PROFILE_GOURAUD_ONLY_H
#define QSHADE_PROFILE_GOURAUD_ONLY_H
#define QS_CFG_METHOD_FLAT 0
#define QS_CFG_METHOD_GOURAUD 0
#define QS_CFG_METHOD_PHONG 0
#define QS_CFG_FMT_RGB888 0
#define QS_CFG_FMT_GRAY8 0
#define QS_CFG_WRITE_COUNT 0
#endif
