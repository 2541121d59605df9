/* SPDX-License-Identifier: MIT */
/* An outside project using an installed qshade (find_package or pkg-config): one Gouraud
 * triangle into a 32x32 RGB565 band, read back. tests/consumer/check.sh builds it both ways. */
#include <stdio.h>

#include "qshade/fb.h"
#include "qshade/shade.h"
#include "qshade/version.h"

int main(void)
{
    static uint8_t px[32 * 32 * 2];
    qs_fb fb;
    if (qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB565_BE, 32, 32, 0, 32, 0) != QS_OK) return 1;
    qs_cvtx v[3] = {{{0, 0}, {255, 0, 0}}, {{32 * 16, 0}, {0, 255, 0}}, {{0, 32 * 16}, {0, 0, 255}}};
    if (qs_draw_tri(&fb, QS_METHOD_GOURAUD_INCR, v) != QS_OK) return 2;
    uint8_t rgb[3];
    if (qs_fb_get_rgb888(&fb, 1, 1, rgb) != QS_OK || rgb[0] < 200) return 3;
    printf("consumer: qshade %s, pixel (1,1) = %u %u %u\n", QS_VERSION_STRING, rgb[0], rgb[1], rgb[2]);
    return 0;
}
