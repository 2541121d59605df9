/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_shade_args.c - the checks at the entry of the draw calls and the method
 * registry (firmware/src/shade/draw.c, registry.c): every argument refused with its
 * documented error and nothing drawn then; the per-triangle rule queries on triangles the
 * methods never see; names, flags and parsing of every method; auto's analysis of what it
 * cannot analyse and its choice for a material with a specular approximation (its bound
 * included, or the safe method when the approximation has no measured bound); the lighting
 * helper qs_light_from_dots; qs_specular_eval_call; qs_version. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "qshade/introspect.h"
#include "qshade/shade.h"
#include "qshade/specular.h"
#include "qshade/version.h"

#define W 64
#define H 48
static uint8_t px[W * H * 3], snap[W * H * 3];
static uint16_t zb[W * H];

static void light_mat(qs_light *l, qs_material *mat, unsigned n, q16_16_t ks)
{
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t rgb[3] = {230, 190, 140};
    assert_int_equal(qs_light_set(l, ld, vd), QS_OK);
    assert_int_equal(qs_material_set(mat, 13107, 52429, ks, n, rgb), QS_OK);
}

/* a triangle across the frame, normals around the light's half vector, mid-grey colours */
static void tri(qs_vtx v[3], const qs_light *l)
{
    const int32_t xy[3][2] = {{3, 2}, {60, 9}, {20, 45}};
    for (int i = 0; i < 3; i++) {
        v[i].p.x_q4 = xy[i][0] * 16 + 5, v[i].p.y_q4 = xy[i][1] * 16 + 3;
        v[i].depth_q8 = 1000u * (uint32_t)(i + 1);
        v[i].n_q29[0] = (l->h.x >> 1) + (i - 1) * (1 << 26);
        v[i].n_q29[1] = (l->h.y >> 1) + (i == 2) * (1 << 26);
        v[i].n_q29[2] = l->h.z >> 1;
        for (int k = 0; k < 3; k++) v[i].rgb_q16[k] = (uint32_t)(100 + 40 * i) << 16;
    }
}

static bool unchanged(void) { return memcmp(px, snap, sizeof px) == 0; }

/* ---- draw entry checks ------------------------------------------------------------------------- */
static void test_draw_checks(void **state)
{
    (void)state;
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    memset(px, 0x33, sizeof px);
    memcpy(snap, px, sizeof px);
    qs_light l;
    qs_material mat;
    light_mat(&l, &mat, 40, 40000);
    qs_vtx v[3];
    tri(v, &l);
    qs_target tg = {&fb, NULL, NULL}, tz = {&fb, zb, NULL};
    qs_fb bad = fb;
    bad.pixels = NULL;
    qs_target tb = {&bad, NULL, NULL};
    const qs_method nm[] = {QS_METHOD_PHONG, QS_METHOD_GOURAUD_HIGHLIGHT, QS_METHOD_AUTO, QS_METHOD_QUADRATIC};
    for (size_t i = 0; i < sizeof nm / sizeof *nm; i++) {
        if (!qs_method_available(nm[i])) continue;
        assert_int_equal(qs_draw_vtx(NULL, nm[i], &l, &mat, v), QS_EINVAL);
        assert_int_equal(qs_draw_vtx(&tb, nm[i], &l, &mat, v), QS_EINVAL);
        assert_int_equal(qs_draw_vtx(&tg, nm[i], NULL, &mat, v), QS_EINVAL); /* lights from normals */
        assert_int_equal(qs_draw_vtx(&tg, nm[i], &l, NULL, v), QS_EINVAL);
        assert_int_equal(qs_draw_vtx(&tg, nm[i], &l, &mat, NULL), QS_EINVAL);
    }
    assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_COUNT, &l, &mat, v), QS_EINVAL);
    assert_int_equal(qs_draw_vtx(&tg, (qs_method)255, &l, &mat, v), QS_EINVAL);
    /* a method that takes lit colours needs no light */
    qs_vtx lit[3];
    memcpy(lit, v, sizeof lit);
    /* colours: 255 << 16 is the top, one above refused */
    lit[1].rgb_q16[2] = (255u << 16) + 1u;
    assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_GOURAUD, NULL, NULL, lit), QS_ERANGE);
    /* depths: below 2^24 with a z-buffer, anything without */
    memcpy(lit, v, sizeof lit);
    lit[2].depth_q8 = 1u << 24;
    assert_int_equal(qs_draw_vtx(&tz, QS_METHOD_GOURAUD, NULL, NULL, lit), QS_ERANGE);
    assert_true(unchanged());
    assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_GOURAUD, NULL, NULL, lit), QS_OK);
    assert_false(unchanged());
    memcpy(px, snap, sizeof px);
    lit[2].depth_q8 = (1u << 24) - 1u;
    memset(zb, 0, sizeof zb);
    assert_int_equal(qs_draw_vtx(&tz, QS_METHOD_GOURAUD, NULL, NULL, lit), QS_OK);
    assert_false(unchanged());
    memcpy(px, snap, sizeof px);
    /* batch: NULL batch, the same checks as qs_draw_vtx */
    qs_draw_batch b;
    assert_int_equal(qs_draw_batch_begin(NULL, &tg, QS_METHOD_PHONG, &l, &mat), QS_EINVAL);
    assert_int_equal(qs_draw_batch_begin(&b, &tb, QS_METHOD_PHONG, &l, &mat), QS_EINVAL);
    assert_int_equal(qs_draw_batch_begin(&b, &tg, QS_METHOD_COUNT, &l, &mat), QS_EINVAL);
    assert_int_equal(qs_draw_batch_begin(&b, &tg, QS_METHOD_PHONG, NULL, &mat), QS_EINVAL);
    /* the colour calls */
    qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
    uint32_t c[3][3] = {{1u << 16, 2u << 16, 3u << 16}, {4u << 16, 5u << 16, 6u << 16}, {7u << 16, 8u << 16, 9u << 16}};
    assert_int_equal(qs_draw_tri_q16(&fb, QS_METHOD_GOURAUD, NULL, (const uint32_t(*)[3])c), QS_EINVAL);
    assert_int_equal(qs_draw_tri_q16(&fb, QS_METHOD_GOURAUD, p, NULL), QS_EINVAL);
    assert_int_equal(qs_draw_tri_q16(&fb, QS_METHOD_PHONG, p, (const uint32_t(*)[3])c), QS_EINVAL);
    assert_int_equal(qs_draw_tri_q16(&bad, QS_METHOD_GOURAUD, p, (const uint32_t(*)[3])c), QS_EINVAL);
    c[2][0] = (255u << 16) + 1u;
    assert_int_equal(qs_draw_tri_q16(&fb, QS_METHOD_GOURAUD, p, (const uint32_t(*)[3])c), QS_ERANGE);
    assert_int_equal(qs_draw_tri(&fb, QS_METHOD_GOURAUD, NULL), QS_EINVAL);
    /* the normal calls */
    qs_nvtx nv[3];
    for (int i = 0; i < 3; i++) nv[i].p = v[i].p, nv[i].n[0] = 0, nv[i].n[1] = 0, nv[i].n[2] = 16384;
    assert_int_equal(qs_draw_ptri_target(NULL, QS_METHOD_PHONG, &l, &mat, nv), QS_EINVAL);
    assert_int_equal(qs_draw_ptri_target(&tg, QS_METHOD_PHONG, &l, &mat, NULL), QS_EINVAL);
    assert_int_equal(qs_draw_ptri_target(&tg, QS_METHOD_PHONG, NULL, &mat, nv), QS_EINVAL);
    assert_int_equal(qs_draw_ptri_target(&tg, QS_METHOD_PHONG, &l, NULL, nv), QS_EINVAL);
    assert_int_equal(qs_draw_ptri(&bad, QS_METHOD_GOURAUD, &l, &mat, nv), QS_EINVAL);
    assert_true(unchanged());
    /* and the good calls draw */
    assert_int_equal(qs_draw_ptri(&fb, QS_METHOD_PHONG, &l, &mat, nv), QS_OK);
    assert_false(unchanged());
}

/* ---- the rule queries: a triangle the methods never see splits nothing and needs nothing ------- */
static void test_rule_queries(void **state)
{
    (void)state;
    qs_light l;
    qs_material mat;
    light_mat(&l, &mat, 200, 65536);
    qs_vtx v[3];
    tri(v, &l);
    /* the highlight is inside: gouraud-highlight splits, adaptive needs the specular method */
    const int splits = qs_highlight_split_count(&l, &mat, v);
    const bool spec = qs_adaptive_needs_specular(&l, &mat, v);
    if (qs_method_available(QS_METHOD_GOURAUD_HIGHLIGHT)) assert_true(splits > 0);
    if (qs_method_available(QS_METHOD_ADAPTIVE)) assert_true(spec);
    assert_int_equal(qs_highlight_split_count(NULL, &mat, v), 0);
    assert_int_equal(qs_highlight_split_count(&l, NULL, v), 0);
    assert_int_equal(qs_highlight_split_count(&l, &mat, NULL), 0);
    assert_false(qs_adaptive_needs_specular(NULL, &mat, v));
    assert_false(qs_adaptive_needs_specular(&l, NULL, v));
    assert_false(qs_adaptive_needs_specular(&l, &mat, NULL));
    /* each coordinate one beyond the raster's range, on either side; a colour above 255;
     * zero area */
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 5; k++) {
            qs_vtx w[3];
            memcpy(w, v, sizeof w);
            switch (k) {
            case 0: w[i].p.x_q4 = QS_COORD_MAX_Q4 + 1; break;
            case 1: w[i].p.x_q4 = -QS_COORD_MAX_Q4 - 1; break;
            case 2: w[i].p.y_q4 = QS_COORD_MAX_Q4 + 1; break;
            case 3: w[i].p.y_q4 = -QS_COORD_MAX_Q4 - 1; break;
            default: w[i].rgb_q16[1] = (255u << 16) + 1u; break;
            }
            assert_int_equal(qs_highlight_split_count(&l, &mat, w), 0);
            assert_false(qs_adaptive_needs_specular(&l, &mat, w));
        }
    qs_vtx z[3];
    memcpy(z, v, sizeof z);
    z[2].p = z[0].p;
    assert_int_equal(qs_highlight_split_count(&l, &mat, z), 0);
    assert_false(qs_adaptive_needs_specular(&l, &mat, z));
    /* the limits themselves are seen */
    memcpy(z, v, sizeof z);
    z[1].p.x_q4 = QS_COORD_MAX_Q4, z[2].p.y_q4 = QS_COORD_MAX_Q4, z[0].p.x_q4 = -QS_COORD_MAX_Q4;
    z[0].p.y_q4 = -QS_COORD_MAX_Q4;
    (void)qs_highlight_split_count(&l, &mat, z); /* any count: it is analysed */
}

/* ---- the registry --------------------------------------------------------------------------------- */
static void test_registry(void **state)
{
    (void)state;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        const char *n = qs_method_name((qs_method)m);
        assert_string_not_equal(n, "?");
        qs_method out = QS_METHOD_COUNT;
        qs_err e = qs_method_parse(n, &out);
        if (qs_method_available((qs_method)m)) {
            assert_int_equal(e, QS_OK);
            assert_int_equal(out, m);
        } else {
            assert_int_equal(e, QS_ENOTSUP);
        }
        assert_int_not_equal(qs_method_flags((qs_method)m), 0);
        for (int k = 0; k < m; k++) assert_string_not_equal(n, qs_method_name((qs_method)k));
    }
    assert_string_equal(qs_method_name(QS_METHOD_COUNT), "?");
    assert_string_equal(qs_method_name((qs_method)200), "?");
    assert_int_equal(qs_method_flags(QS_METHOD_COUNT), 0);
    qs_method out = QS_METHOD_FLAT;
    assert_int_equal(qs_method_parse(NULL, &out), QS_EINVAL);
    assert_int_equal(qs_method_parse("phong", NULL), QS_EINVAL);
    assert_int_equal(qs_method_parse("phon", &out), QS_EINVAL);
    assert_int_equal(qs_method_parse("phong-", &out), QS_EINVAL);
    assert_int_equal(qs_method_parse("", &out), QS_EINVAL);
    assert_int_equal(out, QS_METHOD_FLAT);
    assert_false(qs_method_available(QS_METHOD_COUNT));
    assert_false(qs_method_is_phong_family(QS_METHOD_COUNT));
    assert_false(qs_method_needs_normals(QS_METHOD_COUNT));
    assert_false(qs_method_takes_base(QS_METHOD_COUNT));
    /* the per-triangle colour step: flat's only; NULLs change nothing */
    qs_light l;
    qs_material mat;
    light_mat(&l, &mat, 20, 30000);
    qs_vtx v[3], w[3];
    tri(v, &l);
    memcpy(w, v, sizeof w);
    qs_method_tri_colour(QS_METHOD_GOURAUD, &l, &mat, w);
    assert_memory_equal(w, v, sizeof w);
    qs_method_tri_colour(QS_METHOD_FLAT, NULL, &mat, w);
    qs_method_tri_colour(QS_METHOD_FLAT, &l, NULL, w);
    qs_method_tri_colour(QS_METHOD_FLAT, &l, &mat, NULL);
    assert_memory_equal(w, v, sizeof w);
    if (qs_method_available(QS_METHOD_FLAT)) {
        qs_method_tri_colour(QS_METHOD_FLAT, &l, &mat, w);
        assert_memory_not_equal(w, v, sizeof w);
        for (int k = 0; k < 3; k++) /* one colour for the triangle */
            assert_int_equal(w[0].rgb_q16[k], w[1].rgb_q16[k]), assert_int_equal(w[0].rgb_q16[k], w[2].rgb_q16[k]);
    }
}

/* ---- auto: what it cannot analyse, and a material with a specular approximation ----------------- */
static void feats(const qs_light *l, const qs_material *mat, const qs_vtx v[3], qs_auto_feat *f,
                  uint32_t c[3][3])
{
    qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
    int32_t n[3][3];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k], c[i][k] = v[i].rgb_q16[k];
    qs_auto_features(l, mat, p, (const int32_t(*)[3])n, f);
}

static void test_auto_edges(void **state)
{
    (void)state;
    if (!qs_method_available(QS_METHOD_AUTO)) skip();
    const int safe = qs_method_available(QS_METHOD_PHONG_FD) ? QS_METHOD_PHONG_FD : QS_METHOD_PHONG;
    qs_light l;
    qs_material mat;
    light_mat(&l, &mat, 32, 32768);
    qs_vtx v[3];
    tri(v, &l);
    qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
    int32_t n[3][3];
    uint32_t c[3][3];
    qs_auto_feat f;
    feats(&l, &mat, v, &f, c);
    assert_true(f.ok);
    /* NULLs: nothing analysed, every feature 0 */
    for (int k = 0; k < 4; k++) {
        memset(&f, 0x77, sizeof f);
        qs_auto_features(k == 0 ? NULL : &l, k == 1 ? NULL : &mat, k == 2 ? NULL : p,
                         k == 3 ? NULL : (const int32_t(*)[3])n, &f);
        assert_false(f.ok);
        assert_int_equal(f.area_px, 0);
        assert_int_equal(f.peak_q30, 0);
        assert_int_equal(f.spread_q30, 0);
        for (int i = 0; i < 3; i++) assert_int_equal(f.diff_q24[i], 0), assert_int_equal(f.spec_q24[i], 0);
    }
    /* an unanalysed triangle, NULL material or colours: the safe method, no bound */
    uint32_t b = 0;
    assert_int_equal(qs_auto_choose(&mat, (const uint32_t(*)[3])c, &f, 0, false, false, &b), safe);
    assert_int_equal(b, UINT32_MAX);
    feats(&l, &mat, v, &f, c);
    b = 0;
    assert_int_equal(qs_auto_choose(NULL, (const uint32_t(*)[3])c, &f, 0, false, false, &b), safe);
    assert_int_equal(b, UINT32_MAX);
    assert_int_equal(qs_auto_choose(&mat, NULL, &f, 0, false, true, &b), safe);

    /* a specular approximation: the choice's bound includes the approximation's own bound */
    qs_material ms = mat;
    qs_specular sp;
    if (qs_specular_setup(&sp, QS_SPEC_SCHLICK, mat.n, NULL, 0) == QS_OK) {
        ms.spec = &sp;
        uint32_t sb;
        assert_int_equal(qs_specular_bound(QS_SPEC_SCHLICK, mat.n, 1, &sb), QS_OK);
        const uint32_t extra = (uint32_t)(((uint64_t)sb * (uint32_t)ms.ks + 32768u) >> 16);
        int picked = 0;
        for (uint32_t e = 256; e <= 8192; e *= 2) {
            feats(&l, &ms, v, &f, c);
            int m = qs_auto_choose(&ms, (const uint32_t(*)[3])c, &f, e, false, false, &b);
            if (m != safe && m != QS_AUTO_DIFFUSE_ONLY) {
                assert_true(b >= extra);
                assert_true(b + QS_AUTO_MARGIN_Q8 <= e);
                picked++;
            }
        }
        assert_true(picked > 0);
        /* without specular (ks = 0) the approximation changes nothing: same choice, same bound */
        qs_material m0 = mat, m0s = ms;
        m0.ks = m0s.ks = 0;
        uint32_t b0, b0s;
        feats(&l, &m0, v, &f, c);
        const int c0 = qs_auto_choose(&m0, (const uint32_t(*)[3])c, &f, 1024, false, false, &b0);
        feats(&l, &m0s, v, &f, c);
        assert_int_equal(qs_auto_choose(&m0s, (const uint32_t(*)[3])c, &f, 1024, false, false, &b0s), c0);
        assert_int_equal(b0s, b0);
        assert_int_not_equal(c0, safe);
    }
    /* a table smaller than any measured: no bound for it, the safe method */
    uint16_t lut[8];
    assert_int_equal(qs_specular_setup(&sp, QS_SPEC_LUT, mat.n, lut, 8), QS_OK);
    uint32_t sb;
    assert_int_equal(qs_specular_bound(QS_SPEC_LUT, mat.n, 8, &sb), QS_ERANGE);
    ms.spec = &sp;
    feats(&l, &ms, v, &f, c);
    assert_true(f.ok);
    assert_int_equal(qs_auto_choose(&ms, (const uint32_t(*)[3])c, &f, 8192, false, false, &b), safe);
    assert_int_equal(b, UINT32_MAX);

    /* drawn in a batch (no phong-fd table with an approximation) and alone: the same pixels */
    if (qs_specular_setup(&sp, QS_SPEC_SCHLICK, mat.n, NULL, 0) != QS_OK) return;
    ms.spec = &sp;
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    qs_target tg = {&fb, NULL, NULL};
    memset(px, 0, sizeof px);
    assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_AUTO, &l, &ms, v), QS_OK);
    memcpy(snap, px, sizeof px);
    memset(px, 0, sizeof px);
    qs_draw_batch bt;
    assert_int_equal(qs_draw_batch_begin(&bt, &tg, QS_METHOD_AUTO, &l, &ms), QS_OK);
#if QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES
    assert_false(bt.fd_spec_on);
#endif
    assert_true(qs_draw_batch_vtx(&bt, v));
    assert_memory_equal(px, snap, sizeof px);
    size_t lit = 0;
    for (size_t i = 0; i < sizeof px; i++) lit += px[i] != 0;
    assert_true(lit > 1000);
}

/* ---- small public helpers ---------------------------------------------------------------------- */
static void test_helpers(void **state)
{
    (void)state;
    assert_int_equal(qs_version(), (uint32_t)QS_VERSION);
    assert_int_equal(qs_version(), (QS_VERSION_MAJOR << 16) | (QS_VERSION_MINOR << 8) | QS_VERSION_PATCH);
    /* the colour of a unit normal from its two cosines: diffuse only, then a full highlight */
    const uint8_t rgb[3] = {200, 100, 50};
    qs_material m;
    assert_int_equal(qs_material_set(&m, 0, 65536, 0, 10, rgb), QS_OK);
    uint32_t out[3];
    qs_light_from_dots(&m, 1 << 29, 0, out); /* N.L = 1/2 */
    for (int k = 0; k < 3; k++) assert_true(out[k] >= ((uint32_t)rgb[k] << 15) - 2 && out[k] <= ((uint32_t)rgb[k] << 15) + 2);
    qs_light_from_dots(&m, -(1 << 30), 1 << 30, out); /* behind the light: black */
    for (int k = 0; k < 3; k++) assert_int_equal(out[k], 0);
    assert_int_equal(qs_material_set(&m, 0, 0, 65536, 10, rgb), QS_OK);
    qs_light_from_dots(&m, 0, 1 << 30, out); /* N = H: ks 255 */
    for (int k = 0; k < 3; k++) assert_int_equal(out[k], 255u << 16);
    assert_int_equal(qs_material_set(&m, 65536, 65536, 65536, 10, rgb), QS_OK);
    qs_light_from_dots(&m, 1 << 30, 1 << 30, out); /* clamped */
    for (int k = 0; k < 3; k++) assert_int_equal(out[k], 255u << 16);
    /* qs_specular_eval_call is qs_specular_eval, for every method compiled in */
    for (int s = 0; s < QS_SPEC_METHOD_COUNT; s++) {
        qs_specular sp;
        uint16_t lut[64];
        if (qs_specular_setup(&sp, (qs_spec_method)s, 37, lut, 64) != QS_OK) continue;
        for (int32_t t = -(1 << 30); t <= (1 << 30); t += 1 << 22)
            assert_int_equal(qs_specular_eval_call(&sp, t), qs_specular_eval(&sp, t));
        assert_int_equal(qs_specular_eval_call(&sp, 1 << 30), qs_specular_eval(&sp, 1 << 30));
    }
    /* info and bound: NULL, a bad method, n outside 1..1000 */
    qs_spec_choice ch;
    uint32_t b;
    assert_int_equal(qs_specular_info(QS_SPEC_EXACT, 10, 0, NULL), QS_EINVAL);
    assert_int_equal(qs_specular_info(QS_SPEC_METHOD_COUNT, 10, 0, &ch), QS_EINVAL);
    assert_int_equal(qs_specular_info(QS_SPEC_EXACT, 0, 0, &ch), QS_ERANGE);
    assert_int_equal(qs_specular_info(QS_SPEC_EXACT, QS_SPEC_N_MAX + 1, 0, &ch), QS_ERANGE);
    assert_int_equal(qs_specular_bound(QS_SPEC_EXACT, 10, 0, NULL), QS_EINVAL);
    assert_int_equal(qs_specular_bound(QS_SPEC_METHOD_COUNT, 10, 0, &b), QS_EINVAL);
    assert_int_equal(qs_specular_info(QS_SPEC_EXACT, QS_SPEC_N_MAX, 0, &ch), QS_OK);
    assert_int_equal(ch.method, QS_SPEC_EXACT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_draw_checks), cmocka_unit_test(test_rule_queries),
        cmocka_unit_test(test_registry),    cmocka_unit_test(test_auto_edges),
        cmocka_unit_test(test_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
