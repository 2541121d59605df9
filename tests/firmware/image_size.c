/* SPDX-License-Identifier: MIT */
/* Size image: the smallest application that uses what a qshade_config.h profile offers, for
 * `make size`. Two kinds, 16-row bands of a 320x240 frame handed to a panel stub:
 *   3-D (default): a const mesh (an octahedron) through qs_scene_prepare / qs_scene_draw
 *     with a z-buffer (transform, lighting, clipping, culling: the whole pipeline);
 *   2-D (SIZE_2D): a few triangles with per-vertex colours through qs_draw_tri (Gouraud
 *     family) or lit ones through qs_draw_ptri (Phong), no z-buffer, no 3-D pipeline.
 * with the profile's methods and formats:
 *   profile gouraud_only : gouraud-incr, RGB565 big-endian (the SPI byte order)
 *   profile phong        : phong, RGB565 big-endian
 *   default (all)        : every method and every format, plus (3-D) the 2-D draw calls, the
 *                          command executor and the mesh blob loader: the whole library.
 * RAM: band 10 KB (15 KB with RGB888 compiled in), z-buffer 10 KB (3-D), the vertex
 * scratch; no heap. Not run (sizes only). */
#include "qshade/config.h"
#include "qshade/exec.h"
#include "qshade/scene.h"

#define W 320
#define H 240
#define BAND 16

#if QS_CFG_FB_RGB888
#define BPP 3
#else
#define BPP 2
#endif

static uint8_t band[W * BAND * BPP];
static volatile uint8_t panel_sink; /* stands in for the SPI data register */

static void panel_write(const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) panel_sink = p[i];
}

#if !defined(SIZE_2D)
static const int16_t oct_pos[18] = {16384, 0, 0, -16384, 0, 0, 0, 16384, 0,
                                    0, -16384, 0, 0, 0, 16384, 0, 0, -16384};
static const uint16_t oct_idx[24] = {0, 2, 4, 4, 2, 1, 1, 2, 5, 5, 2, 0,
                                     4, 3, 0, 1, 3, 4, 5, 3, 1, 0, 3, 5};
static const qs_mesh oct = {oct_pos, oct_pos, 0, oct_idx, 6, 8, 4, 0};

static uint16_t zbuf[W * BAND];
static uint32_t scratch[6 * QS_SCENE_VTX_BYTES / 4];

static qs_err frame(const qs_scene_params *sp, qs_format fmt)
{
    qs_err e = qs_scene_prepare(sp, &oct, scratch, sizeof scratch);
    for (uint16_t y0 = 0; e == QS_OK && y0 < H; y0 = (uint16_t)(y0 + BAND)) {
        qs_fb fb;
        e = qs_fb_init(&fb, band, sizeof band, fmt, W, H, y0, BAND, 0);
        if (e == QS_OK) e = qs_fb_clear(&fb, 0, 0, 0);
        qs_zbuf_clear(zbuf, W * BAND);
        qs_target tg = {&fb, zbuf, 0};
        if (e == QS_OK) e = qs_scene_draw(&tg, sp, &oct, scratch, sizeof scratch, 0);
        if (e == QS_OK) panel_write(band, (size_t)fb.pitch_bytes * BAND);
    }
    return e;
}
#endif

#if defined(SIZE_2D)
static const qs_cvtx tris[2][3] = {{{{160, 80}, {255, 0, 0}}, {{4800, 400}, {0, 255, 0}}, {{1600, 3600}, {0, 0, 255}}},
                                   {{{4800, 400}, {0, 255, 0}}, {{5000, 3800}, {90, 90, 90}}, {{1600, 3600}, {0, 0, 255}}}};

static qs_err frame2d(qs_method m, qs_format fmt, const qs_light *light, const qs_material *mat)
{
    qs_err e = QS_OK;
    for (uint16_t y0 = 0; e == QS_OK && y0 < H; y0 = (uint16_t)(y0 + BAND)) {
        qs_fb fb;
        e = qs_fb_init(&fb, band, sizeof band, fmt, W, H, y0, BAND, 0);
        if (e == QS_OK) e = qs_fb_clear(&fb, 0, 0, 0);
        for (int t = 0; t < 2 && e == QS_OK; t++) {
#if QS_CFG_METHOD_PHONG /* only then the lit-triangle call (and the lighting code) */
            if (qs_method_is_phong_family(m)) {
                qs_nvtx nv[3];
                for (int i = 0; i < 3; i++)
                    nv[i].p = tris[t][i].p, nv[i].n[0] = (int16_t)(4000 * i), nv[i].n[1] = 0, nv[i].n[2] = 16000;
                e = qs_draw_ptri(&fb, m, light, mat, nv);
                continue;
            }
#else
            (void)light, (void)mat;
#endif
            e = qs_draw_tri(&fb, m, tris[t]);
        }
        if (e == QS_OK) panel_write(band, (size_t)fb.pitch_bytes * BAND);
    }
    return e;
}

int main(void)
{
#if !QS_CFG_METHOD_FLAT && !QS_CFG_METHOD_GOURAUD && !QS_CFG_METHOD_PHONG
    return frame2d(QS_METHOD_GOURAUD_INCR, QS_FMT_RGB565_BE, 0, 0) == QS_OK ? 0 : 1;
#else
    static const int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    static const uint8_t white[3] = {255, 255, 255};
    qs_light light;
    qs_material mat;
    if (qs_light_set(&light, l, v) != QS_OK ||
        qs_material_set(&mat, 13107, 52429, 32768, 32, white) != QS_OK)
        return 1;
#if !QS_CFG_METHOD_FLAT && !QS_CFG_METHOD_GOURAUD && !QS_CFG_METHOD_GOURAUD_INCR
    return frame2d(QS_METHOD_PHONG, QS_FMT_RGB565_BE, &light, &mat) == QS_OK ? 0 : 1;
#else
    int bad = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        for (int f = 0; f < QS_FMT_COUNT; f++)
            bad |= frame2d((qs_method)m, (qs_format)f, &light, &mat) != QS_OK;
    return bad;
#endif
#endif
}
#else
int main(void)
{
    static const int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    static const uint8_t white[3] = {255, 255, 255};
    static const q16_16_t d[3] = {0, 0, -137626};
    qs_camera cam;
    qs_xform mv;
    qs_light light;
    qs_material mat;
    qs_err e = qs_camera_perspective(&cam, 715827883u, 32768, 655360, W, H);
    if (e == QS_OK) e = qs_light_set(&light, l, v);
    if (e == QS_OK) e = qs_material_set(&mat, 13107, 52429, 32768, 32, white);
    qs_xform_identity(&mv);
    if (e == QS_OK) e = qs_xform_rotate(&mv, 0, 238609294u);
    if (e == QS_OK) e = qs_xform_translate(&mv, d);
    qs_scene_params sp = {&cam, &mv, &light, &mat, QS_METHOD_GOURAUD_INCR, QS_CULL_BACK};
    if (e != QS_OK) return 1;
#if !QS_CFG_METHOD_FLAT && !QS_CFG_METHOD_GOURAUD && !QS_CFG_METHOD_PHONG
    return frame(&sp, QS_FMT_RGB565_BE) == QS_OK ? 0 : 1; /* gouraud_only */
#elif !QS_CFG_METHOD_FLAT && !QS_CFG_METHOD_GOURAUD && !QS_CFG_METHOD_GOURAUD_INCR
    sp.method = QS_METHOD_PHONG; /* phong */
    return frame(&sp, QS_FMT_RGB565_BE) == QS_OK ? 0 : 1;
#else
    int bad = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        for (int f = 0; f < QS_FMT_COUNT; f++) {
            sp.method = (qs_method)m;
            bad |= frame(&sp, (qs_format)f) != QS_OK;
        }
    /* the rest of the API: 2-D calls through the executor, the blob loader */
    static qs_exec ex;
    qs_cmd c;
    c.type = QS_CMD_PTRI;
    for (int i = 0; i < 3; i++) {
        c.u.ptri[i].p.x_q4 = (i == 1 ? 300 : 10) * 16, c.u.ptri[i].p.y_q4 = (i == 2 ? 15 : 1) * 16;
        c.u.ptri[i].n[0] = c.u.ptri[i].n[1] = 0, c.u.ptri[i].n[2] = 16384;
    }
    if (qs_exec_init(&ex, band, sizeof band, 0, BAND) == QS_OK) {
        bad |= qs_exec_apply(&ex, &c) != QS_OK;
        panel_write(band, sizeof band);
    }
    qs_mesh m2;
    bad |= qs_mesh_from_blob(&m2, band, sizeof band) == QS_OK;
    return bad;
#endif
}
#endif
