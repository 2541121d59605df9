/* SPDX-License-Identifier: MIT */
/* Profile: phong only (per-pixel lighting), RGB565 only (MCU build with the best shading). A
 * profile lists what it uses: every method not switched on here is off (QS_CFG_METHOD_DEFAULT
 * 0); switch one of the paper's Phong methods on beside it to use it (docs/phong-family.md). */
#ifndef QSHADE_PROFILE_PHONG_H
#define QSHADE_PROFILE_PHONG_H
#define QS_CFG_METHOD_DEFAULT 0
#define QS_CFG_METHOD_PHONG 1
#define QS_CFG_FB_RGB888 0
#define QS_CFG_FB_GRAY8 0
#define QS_CFG_SHADE_WRITE_COUNT 0
#endif
