/* SPDX-License-Identifier: MIT */
/* Profile: gouraud-incr only, RGB565 only (smallest MCU build). A profile lists what it uses:
 * every method not switched on here is off (QS_CFG_METHOD_DEFAULT 0). */
#ifndef QSHADE_PROFILE_GOURAUD_ONLY_H
#define QSHADE_PROFILE_GOURAUD_ONLY_H
#define QS_CFG_METHOD_DEFAULT 0
#define QS_CFG_METHOD_GOURAUD_INCR 1
#define QS_CFG_FB_RGB888 0
#define QS_CFG_FB_GRAY8 0
#define QS_CFG_SHADE_WRITE_COUNT 0
#define QS_CFG_SHADE_FUSED_LOOPS 0 /* smallest: one loop for both byte orders and the dither */
#define QS_CFG_SHADE_ONE_COLOUR_FILL 0 /* smallest: no second walker for one-colour triangles */
#define QS_CFG_RASTER_PLANE_DIVLU 0 /* smallest: libgcc's 64-bit division in plane setup */
#endif
