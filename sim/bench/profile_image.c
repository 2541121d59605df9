/* SPDX-License-Identifier: MIT */
/* sim/bench/profile_image.c - the smallest Cortex-M application of a product of
 * tests/profile/products.sh, for sim/bench/profile_size.sh: a mesh in flash turning about its Y
 * axis, drawn with auto at the default budget through the 3-D pipeline into 16-row bands of
 * IMG_W x IMG_H in IMG_FMT (dithered when IMG_DITHER) with a z-buffer band, each band handed to
 * a volatile register stand-in (the panel's SPI). The mesh is a tetrahedron: its few bytes are
 * the same in every build, so two images of this program differ only in the library code they
 * reach. Linked, not run. */
#include "qshade/scene.h"

#ifndef IMG_W
#define IMG_W 240
#endif
#ifndef IMG_H
#define IMG_H 240
#endif
#ifndef IMG_FMT
#define IMG_FMT QS_FMT_RGB565_BE
#endif
#ifndef IMG_DITHER
#define IMG_DITHER 0
#endif
#define BAND_ROWS 16

static const int16_t pos[] = {0, 8192, 0, -8192, -4096, 8192, 8192, -4096, 8192, 0, -4096, -8192};
static const q1_14_t nrm[] = {0, 16384, 0, -9459, -5461, 11585, 9459, -5461, 11585, 0, -5461, -15447};
static const uint16_t idx[] = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
static const qs_mesh mesh = {pos, nrm, 0, idx, 4, 4, 4, 0};

static uint8_t band[IMG_W * BAND_ROWS * 2]; /* RGB565 */
static uint16_t zbuf[IMG_W * BAND_ROWS];
static uint32_t scratch[4 * QS_SCENE_VTX_BYTES / 4];
static volatile uint32_t spi_reg; /* stands in for the panel's SPI data register */
static volatile uint32_t frames = 1;

int main(void)
{
    static const int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    static const uint8_t rgb[3] = {40, 120, 220};
    static const q16_16_t d[3] = {0, 0, -(3 << 16)};
    qs_camera cam;
    qs_light light;
    qs_material mat;
    qs_shade_opts opts = {0};
    if (qs_camera_perspective(&cam, 1u << 29, 1 << 15, 10 << 16, IMG_W, IMG_H) != QS_OK ||
        qs_light_set(&light, l, v) != QS_OK || qs_material_set(&mat, 13107, 52429, 32768, 32, rgb) != QS_OK)
        return 1;
    for (uint32_t k = 0; k < frames; k++) {
        qs_xform mv;
        qs_xform_identity(&mv);
        if (qs_xform_rotate(&mv, 1, k << 27) != QS_OK || qs_xform_rotate(&mv, 0, 1u << 28) != QS_OK ||
            qs_xform_translate(&mv, d) != QS_OK)
            return 1;
        const qs_scene_params sp = {&cam, &mv, &light, &mat, QS_METHOD_AUTO, QS_CULL_BACK};
        if (qs_scene_prepare(&sp, &mesh, scratch, sizeof scratch) != QS_OK) return 1;
        for (uint16_t y0 = 0; y0 < IMG_H; y0 += BAND_ROWS) {
            const uint16_t rows = IMG_H - y0 < BAND_ROWS ? (uint16_t)(IMG_H - y0) : BAND_ROWS;
            qs_fb fb;
            if (qs_fb_init(&fb, band, sizeof band, IMG_FMT, IMG_W, IMG_H, y0, rows, 0) != QS_OK) return 1;
            fb.dither = IMG_DITHER;
            const qs_target tg = {&fb, zbuf, &opts};
            (void)qs_fb_clear(&fb, 0, 0, 0);
            qs_zbuf_clear(zbuf, (size_t)IMG_W * rows);
            if (qs_scene_draw(&tg, &sp, &mesh, scratch, sizeof scratch, 0) != QS_OK) return 1;
            for (size_t i = 0; i < (size_t)IMG_W * rows * 2u; i++) spi_reg = band[i];
        }
    }
    return 0;
}
