/* SPDX-License-Identifier: MIT */
/* firmware/panel: a deterministic, asymmetric test pattern for any band (qs_panel_pattern). */
#include "qshade/panel.h"
#include "qshade/shade.h"

qs_err qs_panel_pattern(const qs_fb *band, uint32_t frame)
{
    if (!band || !band->pixels || band->band_rows == 0) return QS_EINVAL;
    uint32_t bpp = qs_fb_bytes_per_px(band->format);
    if (bpp == 0) return QS_EINVAL;
    for (uint32_t j = 0; j < band->band_rows; j++) {
        uint32_t y = band->band_y0 + j;
        uint8_t *row = band->pixels + (size_t)j * band->pitch_bytes;
        for (uint32_t x = 0; x < band->width_px; x++)
            (void)qs_fb_pack_rgb888(band->format, (uint8_t)x, (uint8_t)y, (uint8_t)(x + y),
                                    row + (size_t)x * bpp);
    }
    static const qs_method pref[3] = {QS_METHOD_GOURAUD_INCR, QS_METHOD_GOURAUD, QS_METHOD_FLAT};
    qs_method m = QS_METHOD_COUNT;
    for (int i = 2; i >= 0; i--)
        if (qs_method_available(pref[i])) m = pref[i];
    if (m == QS_METHOD_COUNT) return QS_OK;
    /* triangle corners as eighths of the frame (28.4), colours turned with the frame number */
    static const uint8_t corner[3][3][2] = {
        {{1, 1}, {7, 2}, {2, 7}}, {{5, 4}, {8, 8}, {3, 8}}, {{0, 5}, {3, 3}, {1, 8}}};
    static const uint8_t colour[4][3] = {{255, 40, 40}, {40, 255, 60}, {50, 70, 255}, {250, 250, 250}};
    int32_t w16 = (int32_t)band->width_px * 2, h16 = (int32_t)band->height_px * 2; /* 16 / 8 */
    for (uint32_t t = 0; t < 3; t++) {
        qs_cvtx v[3];
        for (uint32_t k = 0; k < 3; k++) {
            v[k].p.x_q4 = w16 * corner[t][k][0];
            v[k].p.y_q4 = h16 * corner[t][k][1];
            const uint8_t *c = colour[(t + k + frame) & 3u];
            v[k].rgb[0] = c[0], v[k].rgb[1] = c[1], v[k].rgb[2] = c[2];
        }
        qs_err e = qs_draw_tri(band, m, v);
        if (e != QS_OK) return e;
    }
    return QS_OK;
}
