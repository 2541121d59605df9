/* SPDX-License-Identifier: MIT */
/* A product's scenes rendered with auto (profile.h). */
#include "profile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/scene.h"
#include "scene_defs.h"

#define PI 3.14159265358979323846
#define GOLDEN_ANGLE_RAD 2.39996322972865332 /* pi (3 - sqrt 5): the sunflower spiral */

void qsim_profile_usage(FILE *f)
{
    fprintf(f, "  --mesh SPEC          a mesh (a file assimp reads, a .qsm blob, sphere:S:S, torus, cube);\n"
               "                       repeat for several (at most %d)\n"
               "  --material KA,KD,KS,N[,R,G,B]  a material (0..1, shininess 1..%u, colour 0..255 for\n"
               "                       meshes without colours); repeat (default .2,.8,.5,32,230,190,140)\n"
               "  --specular NAME      the materials' specular term by this approximation; repeat (default\n"
               "                       none: the exact power)\n"
               "  --light X,Y,Z[:HALF:N]  an eye-space light direction, or N directions in the cone of\n"
               "                       HALF degrees around it (a sunflower spiral); repeat (default -0.4,0.5,1)\n"
               "  --view TILT,YAW[:HALF:N]  a model orientation Rx(TILT) Ry(YAW) in degrees, or N of them\n"
               "                       in a cone of HALF degrees around it (TILT + r cos a, YAW + r sin a,\n"
               "                       the same spiral); repeat (default 20,0)\n"
               "  --spin TILT:STEP:N   N orientations Rx(TILT) Ry(k STEP), k = 0..N-1 (a turning model)\n"
               "  --format F           rgb888|rgb565|rgb565be|gray8; repeat (default rgb565be)\n"
               "  --dither off|on|both 4x4 ordered dither of the RGB565 formats (default off)\n"
               "  --size WxH           frame size (default 320x240, or the --panel's)\n"
               "  --panel NAME         the panel module (its controller is kept in the config):",
            QSIM_PROFILE_MAX_MESHES, (unsigned)QS_SHININESS_MAX);
    qsim_cli_print_panels(f);
    fprintf(f, "\n"
               "  --fit F              the camera frames F times the mesh's radius (0.1..10, default 1)\n"
               "  --max-error E        auto's error budget in 1/255 (0 < E <= 255; default 2)\n");
}

void qsim_profile_init(qsim_profile *p)
{
    memset(p, 0, sizeof *p);
    p->w = 320, p->h = 240, p->fit = 1.0;
}

/* n doubles separated by commas, all of s up to end (or the string's end) */
static bool parse_doubles(const char *s, const char *end, double *v, int lo, int hi, int *n)
{
    int k = 0;
    const char *q = s;
    if (!end) end = s + strlen(s);
    while (q < end && k < hi) {
        char *e;
        v[k] = strtod(q, &e);
        if (e == q || !isfinite(v[k])) return false;
        k++;
        q = e;
        if (q < end && *q != ',') return false;
        if (q < end) q++;
    }
    if (q != end || k < lo) return false;
    *n = k;
    return true;
}

/* ":HALF:N" after a direction: half-angle in degrees (0..90), N samples (1..max) */
static bool parse_cone(const char *s, double *half, long *n, long max)
{
    char *e;
    *half = strtod(s, &e);
    if (e == s || *e != ':' || !(*half >= 0.0 && *half <= 90.0)) return false;
    return qsim_parse_long(e + 1, 10, 1, max, n);
}

/* sample i of n in the unit disc (r, a) of the sunflower spiral: equal areas per sample */
static void spiral(long i, long n, double *r, double *a)
{
    *r = n == 1 ? 0.0 : sqrt(((double)i + 0.5) / (double)n);
    *a = (double)i * GOLDEN_ANGLE_RAD;
}

static bool add_light(qsim_profile *p, const double d[3])
{
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 1e-9) || p->n_light >= QSIM_PROFILE_MAX_LIGHTS) return false;
    for (int k = 0; k < 3; k++) p->light[p->n_light][k] = (int32_t)lround(d[k] / len * 65536.0);
    p->n_light++;
    return true;
}

static bool opt_light(qsim_profile *p, qsim_cli *c)
{
    const char *colon = strchr(c->arg, ':');
    double d[3], half = 0;
    long n = 1;
    int k;
    if (!parse_doubles(c->arg, colon, d, 3, 3, &k) || (colon && !parse_cone(colon + 1, &half, &n, QSIM_PROFILE_MAX_LIGHTS))) {
        qsim_cli_bad_value(c, "want X,Y,Z or X,Y,Z:HALF:N (HALF 0..90 degrees, N 1..%d)", QSIM_PROFILE_MAX_LIGHTS);
        return false;
    }
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(len > 1e-9)) {
        qsim_cli_bad_value(c, "want a nonzero direction");
        return false;
    }
    for (k = 0; k < 3; k++) d[k] /= len;
    /* an orthonormal frame (u, v) around the axis d */
    double u[3] = {0, 0, 0}, v[3];
    int ax = fabs(d[0]) < 0.9 ? 0 : 1;
    u[ax] = 1.0;
    double dot = u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
    for (k = 0; k < 3; k++) u[k] -= dot * d[k];
    double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (k = 0; k < 3; k++) u[k] /= ul;
    v[0] = d[1] * u[2] - d[2] * u[1], v[1] = d[2] * u[0] - d[0] * u[2], v[2] = d[0] * u[1] - d[1] * u[0];
    for (long i = 0; i < n; i++) {
        double r, a, s[3];
        spiral(i, n, &r, &a);
        const double th = r * half * PI / 180.0;
        for (k = 0; k < 3; k++) s[k] = cos(th) * d[k] + sin(th) * (cos(a) * u[k] + sin(a) * v[k]);
        if (!add_light(p, s)) {
            qsim_cli_bad_value(c, "more than %d light directions in all", QSIM_PROFILE_MAX_LIGHTS);
            return false;
        }
    }
    return true;
}

static bool add_view(qsim_profile *p, double tilt, double yaw)
{
    if (p->n_view >= QSIM_PROFILE_MAX_VIEWS) return false;
    p->view[p->n_view].tilt_deg = tilt, p->view[p->n_view].yaw_deg = yaw;
    p->n_view++;
    return true;
}

static bool opt_view(qsim_profile *p, qsim_cli *c)
{
    const char *colon = strchr(c->arg, ':');
    double d[2], half = 0;
    long n = 1;
    int k;
    if (!parse_doubles(c->arg, colon, d, 2, 2, &k) || (colon && !parse_cone(colon + 1, &half, &n, QSIM_PROFILE_MAX_VIEWS))) {
        qsim_cli_bad_value(c, "want TILT,YAW or TILT,YAW:HALF:N (degrees; HALF 0..90, N 1..%d)", QSIM_PROFILE_MAX_VIEWS);
        return false;
    }
    for (long i = 0; i < n; i++) {
        double r, a;
        spiral(i, n, &r, &a);
        if (!add_view(p, d[0] + r * half * cos(a), d[1] + r * half * sin(a))) {
            qsim_cli_bad_value(c, "more than %d views in all", QSIM_PROFILE_MAX_VIEWS);
            return false;
        }
    }
    return true;
}

static bool opt_spin(qsim_profile *p, qsim_cli *c)
{
    char *e, *e2;
    const double tilt = strtod(c->arg, &e);
    const double step = e != c->arg && *e == ':' ? strtod(e + 1, &e2) : NAN;
    long n;
    if (!isfinite(tilt) || !isfinite(step) || *e2 != ':' || !qsim_parse_long(e2 + 1, 10, 1, QSIM_PROFILE_MAX_VIEWS, &n)) {
        qsim_cli_bad_value(c, "want TILT:STEP:N (degrees, N 1..%d)", QSIM_PROFILE_MAX_VIEWS);
        return false;
    }
    for (long k = 0; k < n; k++)
        if (!add_view(p, tilt, (double)k * step)) {
            qsim_cli_bad_value(c, "more than %d views in all", QSIM_PROFILE_MAX_VIEWS);
            return false;
        }
    return true;
}

static bool opt_material(qsim_profile *p, qsim_cli *c)
{
    double v[7];
    int n;
    bool ok = parse_doubles(c->arg, NULL, v, 4, 7, &n) && n != 5 && n != 6 && p->n_mat < QSIM_PROFILE_MAX_MATS;
    for (int k = 0; ok && k < 3; k++) ok = v[k] >= 0.0 && v[k] <= 1.0;
    ok = ok && v[3] >= 1.0 && v[3] <= (double)QS_SHININESS_MAX && v[3] == floor(v[3]);
    for (int k = 4; ok && k < n; k++) ok = v[k] >= 0.0 && v[k] <= 255.0 && v[k] == floor(v[k]);
    if (!ok) {
        qsim_cli_bad_value(c, "want KA,KD,KS,N[,R,G,B] (0..1, 1..%u, 0..255; at most %d materials)",
                           (unsigned)QS_SHININESS_MAX, QSIM_PROFILE_MAX_MATS);
        return false;
    }
    qsim_profile_mat *m = &p->mat[p->n_mat++];
    m->ka = (q16_16_t)lround(v[0] * 65536.0), m->kd = (q16_16_t)lround(v[1] * 65536.0);
    m->ks = (q16_16_t)lround(v[2] * 65536.0), m->n = (uint32_t)v[3];
    static const uint8_t tint[3] = {230, 190, 140};
    for (int k = 0; k < 3; k++) m->rgb[k] = n == 7 ? (uint8_t)v[4 + k] : tint[k];
    return true;
}

bool qsim_profile_option(qsim_profile *p, qsim_cli *c, int o)
{
    switch (o) {
    case QSIM_PO_MESH:
        if (p->n_mesh >= QSIM_PROFILE_MAX_MESHES) {
            qsim_cli_bad_value(c, "at most %d meshes", QSIM_PROFILE_MAX_MESHES);
            return false;
        }
        p->mesh_spec[p->n_mesh++] = c->arg;
        return true;
    case QSIM_PO_MATERIAL: return opt_material(p, c);
    case QSIM_PO_SPECULAR:
        if (p->n_spec >= QSIM_PROFILE_MAX_SPECS) {
            qsim_cli_bad_value(c, "at most %d specular terms", QSIM_PROFILE_MAX_SPECS);
            return false;
        }
        return qsim_cli_specular(c, &p->spec[p->n_spec++]);
    case QSIM_PO_LIGHT: return opt_light(p, c);
    case QSIM_PO_VIEW: return opt_view(p, c);
    case QSIM_PO_SPIN: return opt_spin(p, c);
    case QSIM_PO_FORMAT: {
        qs_format f;
        if (!qsim_cli_format(c, 0xFu, &f)) return false;
        for (int i = 0; i < p->n_fmt; i++)
            if (p->fmt[i] == f) return true;
        p->fmt[p->n_fmt++] = f; /* 4 formats at most: a repeat is dropped above */
        return true;
    }
    case QSIM_PO_DITHER: {
        static const char *const modes[] = {"off", "on", "both"};
        int i;
        if (!qsim_cli_pick(c, "dither mode", modes, 3, &i)) return false;
        p->dither = (qsim_dither_mode)i;
        return true;
    }
    case QSIM_PO_SIZE: return p->have_size = true, qsim_cli_size(c, 1, QS_FB_MAX_DIM, &p->w, &p->h);
    case QSIM_PO_FIT:
        if (!qsim_cli_double(c, &p->fit)) return false;
        if (!(p->fit >= 0.1 && p->fit <= 10.0)) {
            qsim_cli_bad_value(c, "want 0.1..10");
            return false;
        }
        return true;
    case QSIM_PO_MAX_ERROR: {
        double e;
        if (!qsim_cli_double(c, &e)) return false;
        if (!(e > 0.0 && e <= 255.0)) {
            qsim_cli_bad_value(c, "want 0 < E <= 255 (in 1/255)");
            return false;
        }
        p->max_error_q8 = (uint32_t)lround(e * 256.0);
        if (!p->max_error_q8) p->max_error_q8 = 1;
        return true;
    }
    case QSIM_PO_PANEL: return qsim_cli_panel(c, &p->panel);
    default: return false;
    }
}

bool qsim_profile_finish(qsim_profile *p, qsim_cli *c)
{
    if (!p->n_mesh) {
        qsim_cli_usage_error(c, "give at least one --mesh");
        return false;
    }
    if (!p->n_mat) {
        qsim_profile_mat *m = &p->mat[p->n_mat++];
        m->ka = 13107, m->kd = 52429, m->ks = 32768, m->n = 32;
        m->rgb[0] = 230, m->rgb[1] = 190, m->rgb[2] = 140;
    }
    if (!p->n_light) {
        static const double d[3] = {-0.4, 0.5, 1.0};
        (void)add_light(p, d);
    }
    if (!p->n_view) (void)add_view(p, 20.0, 0.0);
    if (!p->n_fmt) p->fmt[p->n_fmt++] = QS_FMT_RGB565_BE;
    if (p->panel && !p->have_size) p->w = p->panel->width_px, p->h = p->panel->height_px;
    bool rgb565 = false;
    for (int i = 0; i < p->n_fmt; i++) rgb565 |= p->fmt[i] == QS_FMT_RGB565_LE || p->fmt[i] == QS_FMT_RGB565_BE;
    if (p->dither != QSIM_DITHER_OFF && !rgb565) {
        qsim_cli_usage_error(c, "--dither needs an RGB565 --format");
        return false;
    }
    for (int i = 0; i < p->n_mesh; i++) {
        char err[512] = "";
        if (qsim_mesh_from_spec(p->mesh_spec[i], &p->mesh[i], err, sizeof err) != 0) {
            fprintf(stderr, "%s: %s\n", c->prefix, err[0] ? err : "cannot load the mesh");
            c->status = QSIM_EXIT_FAIL;
            return false;
        }
    }
    return true;
}

static size_t n_dither(const qsim_profile *p)
{
    return p->dither == QSIM_DITHER_BOTH ? 2u : 1u;
}

size_t qsim_profile_frames(const qsim_profile *p)
{
    return (size_t)p->n_mesh * (size_t)p->n_mat * (size_t)(p->n_spec ? p->n_spec : 1) * (size_t)p->n_light *
           (size_t)p->n_view * (size_t)p->n_fmt * n_dither(p);
}

static uint64_t fnv1a(uint64_t h, const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static void set_err(char *err, size_t errlen, const char *what, qs_err e)
{
    if (err && errlen) snprintf(err, errlen, "%s: %s", what, qs_err_name(e));
}

int qsim_profile_render(const qsim_profile *p, uint32_t auto_methods, uint32_t *picks, uint64_t *sums,
                        FILE *lines, char *err, size_t errlen)
{
    const size_t px = (size_t)p->w * (size_t)p->h;
    uint8_t *frame = malloc(px * 3u);
    uint16_t *zbuf = malloc(px * sizeof *zbuf);
    static uint16_t spec_lut[256];
    qs_shade_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.max_error_q8 = p->max_error_q8, opts.auto_methods = auto_methods, opts.auto_picks = picks;
    int rc = -1;
    size_t at = 0;
    if (!frame || !zbuf) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    for (int mi = 0; mi < p->n_mesh; mi++) {
        const qs_mesh *mesh = &p->mesh[mi].m;
        const size_t scratch_bytes = (size_t)mesh->n_vert * QS_SCENE_VTX_BYTES;
        void *scratch = malloc(scratch_bytes ? scratch_bytes : 1);
        if (!scratch) {
            snprintf(err, errlen, "out of memory");
            goto done;
        }
        for (int ma = 0; ma < p->n_mat; ma++)
            for (int si = 0; si < (p->n_spec ? p->n_spec : 1); si++)
                for (int li = 0; li < p->n_light; li++)
                    for (int vi = 0; vi < p->n_view; vi++) {
                        const qsim_profile_mat *pm = &p->mat[ma];
                        const qsim_profile_view *pv = &p->view[vi];
                        qsim_scene sc;
                        qs_specular spec;
                        qs_xform mv;
                        qs_scene_params sp;
                        char e2[256] = "";
                        qs_err e;
                        if (qsim_scene_for_mesh(&sc, p->w, p->h, p->fit * p->mesh[mi].radius, pv->yaw_deg,
                                                pv->tilt_deg, pm->n, e2, sizeof e2) != 0) {
                            snprintf(err, errlen, "%s: %s", p->mesh_spec[mi], e2);
                            free(scratch);
                            goto done;
                        }
                        if ((e = qs_material_set(&sc.mat, pm->ka, pm->kd, pm->ks, pm->n, pm->rgb)) != QS_OK ||
                            (e = qs_light_set(&sc.light, p->light[li], sc.view_dir)) != QS_OK ||
                            (p->n_spec && (e = qs_specular_setup(&spec, p->spec[si], pm->n, spec_lut, 256)) != QS_OK)) {
                            set_err(err, errlen, "material, light or specular term refused", e);
                            free(scratch);
                            goto done;
                        }
                        if (p->n_spec) sc.mat.spec = &spec;
                        if (qsim_scene_xform(&sc, 1, &mv) != 0) {
                            snprintf(err, errlen, "%s: model-view refused", p->mesh_spec[mi]);
                            free(scratch);
                            goto done;
                        }
                        qsim_scene_params(&sc, &mv, QS_METHOD_AUTO, &sp);
                        if ((e = qs_scene_prepare(&sp, mesh, scratch, scratch_bytes)) != QS_OK) {
                            set_err(err, errlen, "qs_scene_prepare", e);
                            free(scratch);
                            goto done;
                        }
                        for (int fi = 0; fi < p->n_fmt; fi++)
                            for (size_t di = 0; di < n_dither(p); di++, at++) {
                                const qs_format fmt = p->fmt[fi];
                                const size_t bytes = px * qs_fb_bytes_per_px(fmt);
                                qs_fb fb;
                                if ((e = qs_fb_init(&fb, frame, bytes, fmt, (uint16_t)p->w, (uint16_t)p->h, 0,
                                                    (uint16_t)p->h, 0)) != QS_OK) {
                                    set_err(err, errlen, "qs_fb_init", e);
                                    free(scratch);
                                    goto done;
                                }
                                fb.dither = p->dither == QSIM_DITHER_ON || (p->dither == QSIM_DITHER_BOTH && di == 1);
                                qs_target tg = {&fb, zbuf, &opts};
                                (void)qs_fb_clear(&fb, 0, 0, 0);
                                qs_zbuf_clear(zbuf, px);
                                if ((e = qs_scene_draw(&tg, &sp, mesh, scratch, scratch_bytes, NULL)) != QS_OK) {
                                    set_err(err, errlen, "qs_scene_draw", e);
                                    free(scratch);
                                    goto done;
                                }
                                uint64_t h = fnv1a(14695981039346656037ull, frame, bytes);
                                h = fnv1a(h, (const uint8_t *)zbuf, px * sizeof *zbuf);
                                if (sums) sums[at] = h;
                                if (lines)
                                    fprintf(lines, "%zu %016llx mesh=%d mat=%d spec=%d light=%d view=%d fmt=%d dither=%d\n",
                                            at, (unsigned long long)h, mi, ma, si, li, vi, (int)fmt, (int)fb.dither);
                            }
                    }
        free(scratch);
    }
    rc = 0;
done:
    free(frame), free(zbuf);
    return rc;
}

void qsim_profile_free(qsim_profile *p)
{
    for (int i = 0; i < p->n_mesh; i++) qsim_mesh_free(&p->mesh[i]);
}
