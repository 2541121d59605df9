/* SPDX-License-Identifier: MIT */
/* examples/hello: a lit, rotated cube rendered with qshade's public API into a frame the caller
 * owns, band by band with a z-buffer band, and written as a binary PPM with plain stdio.
 *   hello [OUT.ppm]    (default hello.ppm; 160 x 120, RGB888)
 * The mesh, the frame, the z-buffer band and the pipeline's scratch are static arrays: qshade
 * allocates nothing. Build: README.md (CMake, make, or one cc line). */
#include <stdint.h>
#include <stdio.h>

#include "qshade.h"

#define W 160
#define H 120
#define BAND 16 /* rows per band: a z-buffer of W x BAND entries serves the whole frame */

/* The cube, corners at +-1 model unit (16384 steps, scale 4 in Q16.16), as 6 faces x 4 corners
 * counter-clockwise seen from outside: corner = n + su u + sv v for (su, sv) = (-1,-1) (1,-1)
 * (1,1) (-1,1) with u x v = n (per axis one of n, u, v is nonzero: every component is +-1).
 * Normals (Q1.14) 2 n + corner, 3:1:1 of length sqrt 11 = 16384 / 4940 steps: bent towards the
 * corners, so that each face shades smoothly; a colour per face. */
static int16_t pos[24 * 3];
static q1_14_t nrm[24 * 3];
static uint8_t rgb[24 * 3];
static uint16_t idx[12 * 3];

static void make_cube(qs_mesh *m)
{
    static const int8_t face[6][3][3] = {
        /* n, u, v */
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},   {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    static const uint8_t colour[6][3] = {{230, 60, 50}, {60, 200, 90}, {70, 110, 230},
                                         {230, 200, 60}, {200, 80, 210}, {80, 210, 220}};
    static const int8_t su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    for (int f = 0; f < 6; f++) {
        for (int c = 0; c < 4; c++) {
            int v = 4 * f + c;
            for (int k = 0; k < 3; k++) {
                int corner = face[f][0][k] + su[c] * face[f][1][k] + sv[c] * face[f][2][k];
                pos[3 * v + k] = (int16_t)(16384 * corner);
                nrm[3 * v + k] = (q1_14_t)(4940 * (2 * face[f][0][k] + corner));
                rgb[3 * v + k] = colour[f][k];
            }
        }
        uint16_t b = (uint16_t)(4 * f);
        uint16_t t[6] = {b, (uint16_t)(b + 1), (uint16_t)(b + 2), b, (uint16_t)(b + 2), (uint16_t)(b + 3)};
        for (int k = 0; k < 6; k++) idx[6 * f + k] = t[k];
    }
    m->pos = pos, m->nrm = nrm, m->rgb = rgb, m->idx = idx;
    m->n_vert = 24, m->n_tri = 12, m->scale = 4;
    m->flags = 0; /* not analysed: qs_mesh_analyze would find closed, convex, faceted */
}

static uint8_t frame[H][W * 3];                               /* the caller's frame */
static uint16_t zband[W * BAND];                              /* one band's depth */
static uint32_t scratch[(24 * QS_SCENE_VTX_BYTES + 3) / 4];   /* per-vertex pipeline state */

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "hello.ppm";
    qs_mesh cube;
    make_cube(&cube);

    qs_camera cam;
    qs_xform mv;
    qs_light light;
    qs_material mat;
    const q16_16_t back[3] = {0, 0, -4 * 65536};                  /* 4 units in front of the eye */
    const int32_t to_light[3] = {-2, 3, 4}, to_eye[3] = {0, 0, 1}; /* eye space, any scale */
    const uint8_t white[3] = {255, 255, 255};
    qs_err e = qs_camera_perspective(&cam, 0x2AAAAAABu /* 60 degrees */, 32768 /* 0.5 */, 20 * 65536, W, H);
    qs_xform_identity(&mv);
    if (e == QS_OK) e = qs_xform_rotate(&mv, 1, 0x1C71C71Cu);     /* 40 degrees about y */
    if (e == QS_OK) e = qs_xform_rotate(&mv, 0, 0x16C16C17u);     /* 32 degrees about x */
    if (e == QS_OK) e = qs_xform_translate(&mv, back);
    if (e == QS_OK) e = qs_light_set(&light, to_light, to_eye);
    if (e == QS_OK) e = qs_material_set(&mat, 9830, 45875, 26214, 24, white); /* ka .15 kd .7 ks .4 n 24 */
    /* per-pixel Phong when compiled in, else Gouraud (e.g. the gouraud-only profile) */
    qs_method method = qs_method_available(QS_METHOD_PHONG) ? QS_METHOD_PHONG : QS_METHOD_GOURAUD_INCR;
    qs_scene_params sp = {&cam, &mv, &light, &mat, method, QS_CULL_BACK};
    if (e == QS_OK) e = qs_scene_prepare(&sp, &cube, scratch, sizeof scratch);
    qs_scene_stats st = {0};
    for (uint16_t y0 = 0; e == QS_OK && y0 < H; y0 += BAND) {
        uint16_t rows = (uint16_t)(H - y0 < BAND ? H - y0 : BAND);
        qs_fb fb;
        e = qs_fb_init(&fb, frame[y0], sizeof frame - (size_t)y0 * sizeof frame[0], QS_FMT_RGB888, W, H, y0, rows, 0);
        if (e == QS_OK) e = qs_fb_clear(&fb, 24, 28, 40);
        qs_zbuf_clear(zband, (size_t)W * rows);
        qs_target tg = {&fb, zband, NULL};
        if (e == QS_OK) e = qs_scene_draw(&tg, &sp, &cube, scratch, sizeof scratch, &st);
    }
    if (e != QS_OK) {
        fprintf(stderr, "hello: %s\n", qs_err_name(e));
        return 1;
    }
    FILE *f = fopen(out, "wb");
    if (!f || fprintf(f, "P6\n%d %d\n255\n", W, H) < 0 || fwrite(frame, 1, sizeof frame, f) != sizeof frame ||
        fclose(f) != 0) {
        perror(out);
        return 1;
    }
    printf("hello: qshade %s, %s, %u triangle draws in %d bands of %d rows -> %s (%dx%d)\n", QS_VERSION_STRING,
           qs_method_name(method), (unsigned)st.tris_drawn, (H + BAND - 1) / BAND, BAND, out, W, H);
    return 0;
}
