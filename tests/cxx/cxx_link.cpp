// SPDX-License-Identifier: MIT
// Every public header compiles as C++ and links against the C library (extern "C"): a C++
// program (Arduino, ESP-IDF, any C++ firmware) draws a triangle and reads it back, and seals
// and opens an authenticated message. The umbrella header first, then each header on its own
// (a second include of each must be harmless).
#include "qshade.h"

#include "qshade/auth.h"
#include "qshade/cmac.h"
#include "qshade/config.h"
#include "qshade/crc.h"
#include "qshade/err.h"
#include "qshade/exec.h"
#include "qshade/fb.h"
#include "qshade/fixed.h"
#include "qshade/hal.h"
#include "qshade/introspect.h"
#include "qshade/isotp.h"
#include "qshade/light.h"
#include "qshade/mesh.h"
#include "qshade/panel.h"
#include "qshade/proto.h"
#include "qshade/raster.h"
#include "qshade/scene.h"
#include "qshade/shade.h"
#include "qshade/specular.h"
#include "qshade/vec.h"
#include "qshade/version.h"

#include <cstdio>

int main()
{
    if (qs_version() != (uint32_t)QS_VERSION) return 1;
    static uint8_t px[16 * 16 * 3];
    qs_fb fb;
    if (qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, 16, 16, 0, 16, 0) != QS_OK) return 2;
    qs_cvtx v[3] = {};
    const int32_t xy[3][2] = {{0, 0}, {16, 0}, {0, 16}};
    for (int i = 0; i < 3; i++) {
        v[i].p.x_q4 = xy[i][0] * 16, v[i].p.y_q4 = xy[i][1] * 16;
        v[i].rgb[0] = 200, v[i].rgb[1] = 100, v[i].rgb[2] = 50;
    }
    if (qs_draw_tri(&fb, QS_METHOD_GOURAUD_INCR, v) != QS_OK) return 3;
    uint8_t rgb[3];
    if (qs_fb_get_rgb888(&fb, 2, 2, rgb) != QS_OK || rgb[0] != 200 || rgb[1] != 100 || rgb[2] != 50) return 4;
    if (qs_crc32(px, sizeof px) == 0) return 5;
    // an authenticated message sealed and opened (a capture-less lambda as the C callback)
    static qs_cmac_key key;
    const uint8_t k16[16] = {1, 2, 3};
    if (qs_cmac_key_init(&key, k16) != QS_OK) return 6;
    qs_auth_cfg ac = {&key, 1, QS_AUTH_TAG_DEFAULT, QS_AUTH_RESERVE_DEFAULT,
                      [](void *, uint64_t) { return QS_OK; }, nullptr, 0};
    qs_auth_rx rx;
    const uint8_t rec[6] = {0x03, 0, 3, 1, 2, 3};
    uint8_t msg[32];
    size_t n = 0, rl = 0;
    const uint8_t *rp = nullptr;
    if (qs_auth_rx_init(&rx, &ac, 0) != QS_OK ||
        qs_auth_seal(&ac, QS_AUTH_REQUEST, 1, msg, sizeof msg, rec, sizeof rec, &n) != QS_OK ||
        qs_auth_open(&rx, QS_AUTH_REQUEST, msg, n, &rp, &rl, nullptr, nullptr) != QS_OK || rl != 6)
        return 7;
    std::printf("cxx-link: qshade %s from C++: headers, link, a drawn triangle, an authenticated message\n", QS_VERSION_STRING);
    return 0;
}
