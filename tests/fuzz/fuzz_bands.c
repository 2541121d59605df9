/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_bands.c - libFuzzer target for band exactness (qshade/fb.h: "the same scene
 * drawn band by band gives the full-frame result bit for bit"; qshade/scene.h likewise).
 * Build: make fuzz (FUZZ_CC, linked with build/fuzz/libqshade_fuzz.a).
 * Seeds (tests/fuzz/corpus_bands): `make fuzz-seeds`, written by tests/fuzz/gen_seeds.c (auto,
 * phong-fd in a batch with a z-buffer, gouraud-highlight with a cosk power, a mesh through
 * quadratic); regress_* are minimized crashes (kept: each must pass).
 *
 * One input is a frame of up to 96 x 80 px, a format, a method (any compiled-in one, auto
 * included), light, material (exact power or a qs_specular approximation), method options,
 * an optional z-buffer, a list of band heights (1..16 rows, cycled), and either
 *   triangles  up to 8 qs_vtx triples, drawn with qs_draw_vtx or one qs_draw_batch
 *   a mesh     up to 16 vertices and 16 triangles, one qs_scene_prepare, then qs_scene_draw
 * The frame is drawn whole, then again band by band, each band in its own exact-size buffer
 * (and z-buffer slice) so that ASan sees a write outside the band. Checked: every pixel and
 * depth equal, and every call returns the same in every band as for the whole frame. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/scene.h"
#include "qshade/shade.h"
#include "qshade/specular.h"
#include "fuzz_util.h"



enum { W_MAX = 96, H_MAX = 80, TRI_MAX = 8, VERT_MAX = 16, MTRI_MAX = 16, BANDS_MAX = 16 };

static qs_method methods[QS_METHOD_COUNT];
static unsigned n_methods;

/* Everything one draw of the frame (whole or one band) needs. */
typedef struct {
    bool mesh, batch, zbuf;
    qs_method m;
    qs_light light;
    qs_material mat;
    qs_shade_opts opts;
    qs_vtx tri[TRI_MAX][3];
    unsigned n_tri;
    qs_mesh msh;
    qs_scene_params sp;
    void *scratch;
    size_t scratch_bytes;
} scene;

/* Return codes of one draw, in call order: must not depend on the band. */
typedef struct {
    int rc[TRI_MAX + 1];
    unsigned n;
} results;

static void draw(const scene *s, const qs_fb *fb, uint16_t *zbuf, results *res)
{
    qs_target tg = {fb, s->zbuf ? zbuf : NULL, &s->opts};
    res->n = 0;
    if (s->mesh) {
        qs_scene_stats st;
        memset(&st, 0, sizeof st);
        res->rc[res->n++] = qs_scene_draw(&tg, &s->sp, &s->msh, s->scratch, s->scratch_bytes, &st);
        if (res->rc[0] == QS_OK) check(st.tris_in == s->msh.n_tri);
        return;
    }
    if (s->batch) {
        qs_draw_batch b;
        qs_err e = qs_draw_batch_begin(&b, &tg, s->m, &s->light, &s->mat);
        res->rc[res->n++] = e;
        if (e != QS_OK) return;
        for (unsigned k = 0; k < s->n_tri; k++) res->rc[res->n++] = qs_draw_batch_vtx(&b, s->tri[k]);
        return;
    }
    for (unsigned k = 0; k < s->n_tri; k++) res->rc[res->n++] = qs_draw_vtx(&tg, s->m, &s->light, &s->mat, s->tri[k]);
}

static int32_t clamp_q4(int32_t v)
{
    return v > QS_COORD_MAX_Q4 ? QS_COORD_MAX_Q4 : v < -QS_COORD_MAX_Q4 ? -QS_COORD_MAX_Q4 : v;
}

/* A triangle near (or, one time in four, anywhere around) the frame; batch draws need
 * coordinates in range (their contract), single draws also get the out-of-range ones. */
static void rand_vtx(rd *r, qs_vtx v[3], uint16_t w, uint16_t h, bool in_range)
{
    uint32_t sel = take(r, 1);
    for (int i = 0; i < 3; i++) {
        int32_t x, y;
        if ((sel & 3) == 0) {
            x = (int32_t)take(r, 4), y = (int32_t)take(r, 4);
            if (in_range) x = clamp_q4(x), y = clamp_q4(y);
        } else {
            /* within two frames of the frame, any sub-pixel position */
            x = (int32_t)(take(r, 2) % (uint32_t)(w * 16 * 5)) - w * 16 * 2;
            y = (int32_t)(take(r, 2) % (uint32_t)(h * 16 * 5)) - h * 16 * 2;
        }
        v[i].p.x_q4 = x, v[i].p.y_q4 = y;
        v[i].depth_q8 = take(r, 3); /* < 2^24 */
        for (int c = 0; c < 3; c++) {
            v[i].rgb_q16[c] = take(r, 3) % ((255u << 16) + 1u);
            /* normals of any length, as the pipeline hands them over (Q2.29) */
            int32_t n = (int32_t)(int16_t)take(r, 2);
            v[i].n_q29[c] = (sel & 8) ? (int32_t)((uint32_t)n << 16 | take(r, 2))
                            : (sel & 4) ? n * (1 << 14) : n * (int32_t)(1 + (sel >> 4));
        }
    }
}

/* A small mesh in front of the camera; false if the vertex pass refuses it. */
static bool rand_mesh(rd *r, scene *s, qs_camera *cam, qs_xform *mv, int16_t *pos, q1_14_t *nrm,
                      uint8_t *rgb, uint16_t *idx, uint16_t w, uint16_t h)
{
    uint32_t sel = take(r, 1);
    uint16_t nv = (uint16_t)(3 + take(r, 1) % (VERT_MAX - 2)), nt = (uint16_t)(1 + take(r, 1) % MTRI_MAX);
    for (int i = 0; i < 3 * nv; i++) {
        pos[i] = (int16_t)take(r, 2);
        nrm[i] = (q1_14_t)((int16_t)take(r, 2) % 16385);
        rgb[i] = (uint8_t)take(r, 1);
    }
    for (int i = 0; i < 3 * nt; i++) idx[i] = (uint16_t)(take(r, 1) % nv);
    s->msh.pos = pos, s->msh.nrm = nrm, s->msh.rgb = (sel & 1) ? rgb : NULL, s->msh.idx = idx;
    s->msh.n_vert = nv, s->msh.n_tri = nt;
    s->msh.scale = (q16_16_t)(1 + take(r, 2)); /* up to 1 unit per step: |pos * scale| < 2^31 */
    s->msh.flags = 0;
    qs_xform_identity(mv);
    for (int a = 0; a < 3; a++)
        if (qs_xform_rotate(mv, a, (qs_bangle_t)take(r, 4)) != QS_OK) return false;
    const q16_16_t t[3] = {(q16_16_t)(int16_t)take(r, 2) * 16, (q16_16_t)(int16_t)take(r, 2) * 16,
                           -(q16_16_t)(take(r, 3) + 65536)};
    if (qs_xform_translate(mv, t) != QS_OK) return false;
    qs_bangle_t fovy = (qs_bangle_t)(0x08000000u + take(r, 4) % 0x70000000u);
    const q16_16_t near_q16 = (q16_16_t)(1 + take(r, 3));
    const q16_16_t far_q16 = near_q16 + (q16_16_t)(1 + take(r, 4) % (uint32_t)(INT32_MAX - near_q16));
    if (qs_camera_perspective(cam, fovy, near_q16, far_q16, w, h) != QS_OK) return false;
    s->sp.cam = cam, s->sp.mv = mv, s->sp.light = &s->light, s->sp.mat = &s->mat;
    s->sp.method = s->m;
    s->sp.cull = (qs_cull)((sel >> 1) % 3);
    s->scratch_bytes = (size_t)nv * QS_SCENE_VTX_BYTES;
    s->scratch = malloc(s->scratch_bytes);
    return qs_scene_prepare(&s->sp, &s->msh, s->scratch, s->scratch_bytes) == QS_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!n_methods)
        for (int m = 0; m < QS_METHOD_COUNT; m++)
            if (qs_method_available((qs_method)m)) methods[n_methods++] = (qs_method)m;
    rd r = {data, size};
    static scene s;
    memset(&s, 0, sizeof s);
    uint32_t sel = take(&r, 2);
    s.mesh = sel & 1, s.batch = (sel >> 1) & 1, s.zbuf = (sel >> 2) & 1;
    const qs_format fmt = (qs_format)((sel >> 3) % QS_FMT_COUNT);
    const bool dither = (sel >> 5) & 1;
    s.m = methods[take(&r, 1) % n_methods];
    const uint16_t w = (uint16_t)(1 + take(&r, 1) % W_MAX), h = (uint16_t)(1 + take(&r, 1) % H_MAX);

    const int32_t l[3] = {(int16_t)take(&r, 2), (int16_t)take(&r, 2), (int16_t)take(&r, 2)};
    const int32_t v[3] = {(int16_t)take(&r, 2), (int16_t)take(&r, 2), (int16_t)take(&r, 2) | 1};
    if (qs_light_set(&s.light, l, v) != QS_OK) {
        const int32_t l0[3] = {-1, -1, 2}, v0[3] = {0, 0, 1};
        check(qs_light_set(&s.light, l0, v0) == QS_OK);
    }
    const uint8_t rgb[3] = {(uint8_t)take(&r, 1), (uint8_t)take(&r, 1), (uint8_t)take(&r, 1)};
    const q16_16_t ka = (q16_16_t)(take(&r, 3) % 65537u), kd = (q16_16_t)(take(&r, 3) % 65537u),
                   ks = (q16_16_t)(take(&r, 3) % 65537u);
    const uint32_t shin = 1 + take(&r, 2) % QS_SHININESS_MAX;
    check(qs_material_set(&s.mat, ka, kd, ks, shin, rgb) == QS_OK);
    static qs_specular spec;
    static uint16_t lut[1024];
    const uint32_t sm = take(&r, 1), lut_n = 2 + take(&r, 2) % 1023;
    if (sm < QS_SPEC_METHOD_COUNT && qs_specular_setup(&spec, (qs_spec_method)sm, shin, lut, lut_n) == QS_OK)
        s.mat.spec = &spec;
    s.opts.segments_log2 = (uint8_t)(take(&r, 1) % 7);
    s.opts.slerp_restart_px = (uint16_t)take(&r, 2);
    s.opts.bisect_tol_q30 = take(&r, 4) >> (take(&r, 1) % 32);
    s.opts.max_error_q8 = take(&r, 3);

    uint8_t band_h[BANDS_MAX];
    const unsigned n_band_h = 1 + take(&r, 1) % BANDS_MAX;
    for (unsigned i = 0; i < n_band_h; i++) band_h[i] = (uint8_t)(1 + take(&r, 1) % 16);

    static qs_camera cam;
    static qs_xform mv;
    static int16_t pos[3 * VERT_MAX];
    static q1_14_t nrm[3 * VERT_MAX];
    static uint8_t vrgb[3 * VERT_MAX];
    static uint16_t idx[3 * MTRI_MAX];
    if (s.mesh) {
        if (!rand_mesh(&r, &s, &cam, &mv, pos, nrm, vrgb, idx, w, h)) {
            free(s.scratch);
            return 0;
        }
    } else {
        s.n_tri = 1 + take(&r, 1) % TRI_MAX;
        for (unsigned k = 0; k < s.n_tri; k++) rand_vtx(&r, s.tri[k], w, h, s.batch);
    }

    const uint32_t bpp = qs_fb_bytes_per_px(fmt);
    const size_t pitch = (size_t)w * bpp, frame_bytes = pitch * h;
    static uint8_t whole[W_MAX * H_MAX * 3], banded[W_MAX * H_MAX * 3];
    static uint16_t zwhole[W_MAX * H_MAX], zbanded[W_MAX * H_MAX];
    const uint8_t fill = (uint8_t)take(&r, 1);
    memset(whole, fill, frame_bytes);
    memset(banded, 0x5A, frame_bytes);
    const uint16_t zfill = (uint16_t)take(&r, 2);
    for (size_t i = 0; i < (size_t)w * h; i++) zwhole[i] = zfill, zbanded[i] = 0x5A5A;

    qs_fb fb;
    check(qs_fb_init(&fb, whole, frame_bytes, fmt, w, h, 0, h, 0) == QS_OK);
    fb.dither = dither;
    results ref;
    draw(&s, &fb, zwhole, &ref);

    unsigned bi = 0;
    for (uint16_t y0 = 0; y0 < h; bi++) {
        const uint16_t rows = (uint16_t)(band_h[bi % n_band_h] < h - y0 ? band_h[bi % n_band_h] : h - y0);
        const size_t off = (size_t)y0 * pitch, bytes = pitch * rows, zoff = (size_t)y0 * w, zn = (size_t)w * rows;
        /* exact-size copies: a write outside the band is an ASan report */
        uint8_t *band = malloc(bytes);
        uint16_t *zband = malloc(zn * sizeof *zband);
        check(band && zband);
        memset(band, fill, bytes);
        for (size_t i = 0; i < zn; i++) zband[i] = zfill;
        qs_fb bf;
        check(qs_fb_init(&bf, band, bytes, fmt, w, h, y0, rows, 0) == QS_OK);
        bf.dither = dither;
        results got;
        draw(&s, &bf, zband, &got);
        check(got.n == ref.n && memcmp(got.rc, ref.rc, sizeof got.rc[0] * got.n) == 0);
        memcpy(banded + off, band, bytes);
        memcpy(zbanded + zoff, zband, zn * sizeof *zband);
        free(band);
        free(zband);
        y0 = (uint16_t)(y0 + rows);
    }
    /* the band-exactness contract: every pixel (and depth) as the whole frame has it */
    check(memcmp(whole, banded, frame_bytes) == 0);
    if (s.zbuf) check(memcmp(zwhole, zbanded, (size_t)w * h * sizeof *zwhole) == 0);
    free(s.scratch);
    return 0;
}
