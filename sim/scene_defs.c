/* SPDX-License-Identifier: MIT */
/* sim/scene_defs.c - named 3-D scenes (see scene_defs.h). */
#include "scene_defs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const double PI = 3.14159265358979323846;
#define FOVY_DEG 60.0

static void set_err(char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
}

qs_bangle_t qsim_deg_to_bangle(double deg)
{
    double turns = fmod(deg / 360.0, 1.0); /* keeps lround in range for any finite deg */
    if (!isfinite(turns))
        return 0;
    long long b = llround(turns * 4294967296.0);
    return (qs_bangle_t)(uint32_t)((unsigned long long)b & 0xffffffffull);
}

static q16_16_t to_q16(double x)
{
    return (q16_16_t)lround(x * 65536.0);
}

/* Camera, light and material common to every scene. */
static int common(qsim_scene *s, int w, int h, double near, double far, double eye_dist,
                  unsigned shininess, const uint8_t rgb[3], char *err, size_t errlen)
{
    static const int32_t l_dir[3] = {-26214, 32768, 65536}; /* (-0.4, 0.5, 1.0) in Q16.16 */
    static const int32_t v_dir[3] = {0, 0, 65536};
    if (w < 1 || h < 1 || w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM) {
        set_err(err, errlen, "size outside 1..2048");
        return -1;
    }
    if (qs_camera_perspective(&s->cam, qsim_deg_to_bangle(FOVY_DEG), to_q16(near), to_q16(far),
                              (uint16_t)w, (uint16_t)h) != QS_OK) {
        set_err(err, errlen, "camera refused (near/far out of range: mesh too small or too large)");
        return -1;
    }
    if (qs_light_set(&s->light, l_dir, v_dir) != QS_OK) {
        set_err(err, errlen, "light refused");
        return -1;
    }
    s->fovy = qsim_deg_to_bangle(FOVY_DEG);
    memcpy(s->light_dir, l_dir, sizeof l_dir);
    memcpy(s->view_dir, v_dir, sizeof v_dir);
    if (shininess < 1 || shininess > QS_SHININESS_MAX ||
        qs_material_set(&s->mat, 13107, 52429, 32768, shininess, rgb) != QS_OK) {
        set_err(err, errlen, "shininess outside 1..1000");
        return -1;
    }
    s->cull = QS_CULL_BACK;
    s->zbuf = true;
    s->eye_dist_q16 = to_q16(eye_dist);
    return 0;
}

int qsim_scene_sphere_bench(qsim_scene *s, char *err, size_t errlen)
{
    static const uint8_t white[3] = {255, 255, 255};
    if (!s) {
        set_err(err, errlen, "NULL scene");
        return -1;
    }
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "sphere-bench");
    if (common(s, QSIM_SPHERE_BENCH_W, QSIM_SPHERE_BENCH_H, 0.5, 10.0, 2.1, 32, white, err,
               errlen) != 0)
        return -1;
    s->frames = QSIM_SPHERE_BENCH_FRAMES;
    s->tilt = qsim_deg_to_bangle(20.0);
    s->spin = (qs_bangle_t)1 << 23; /* 2^32 / 512: 2 pi / 512 exactly */
    return 0;
}

int qsim_scene_sphere_bench_mesh(qsim_mesh *out)
{
    return qsim_mesh_sphere(32, 32, true, out);
}

int qsim_scene_for_mesh(qsim_scene *s, int w, int h, double radius, double spin_deg,
                        double tilt_deg, unsigned shininess, char *err, size_t errlen)
{
    static const uint8_t tint[3] = {230, 190, 140};
    if (!s) {
        set_err(err, errlen, "NULL scene");
        return -1;
    }
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "mesh");
    if (w < 1 || h < 1 || w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM) {
        set_err(err, errlen, "size outside 1..2048");
        return -1;
    }
    if (!(radius > 0.0) || !isfinite(radius)) {
        set_err(err, errlen, "mesh radius must be > 0");
        return -1;
    }
    if (!isfinite(spin_deg) || !isfinite(tilt_deg)) {
        set_err(err, errlen, "spin and tilt must be finite");
        return -1;
    }
    double half_y = FOVY_DEG / 2.0 * PI / 180.0;
    double half_x = atan(tan(half_y) * (double)w / (double)h);
    double half = half_x < half_y ? half_x : half_y;
    double dist = 1.05 * radius / sin(half);
    double near = dist * 0.5 / 2.1, far = dist * 10.0 / 2.1;
    if (!(far < 32767.0) || !(near * 65536.0 >= 1.0)) {
        set_err(err, errlen, "mesh radius gives a camera outside near/far range (0, 32768)");
        return -1;
    }
    if (common(s, w, h, near, far, dist, shininess, tint, err, errlen) != 0)
        return -1;
    s->frames = 1;
    s->tilt = qsim_deg_to_bangle(tilt_deg);
    s->spin = qsim_deg_to_bangle(spin_deg);
    return 0;
}

int qsim_scene_xform(const qsim_scene *s, uint32_t frame, qs_xform *mv)
{
    if (!s || !mv)
        return -1;
    const q16_16_t d[3] = {0, 0, -s->eye_dist_q16};
    qs_xform_identity(mv);
    if (qs_xform_rotate(mv, 1, (qs_bangle_t)(frame * s->spin)) != QS_OK ||
        qs_xform_rotate(mv, 0, s->tilt) != QS_OK || qs_xform_translate(mv, d) != QS_OK)
        return -1;
    return 0;
}

void qsim_scene_params(const qsim_scene *s, const qs_xform *mv, qs_method method,
                       qs_scene_params *out)
{
    memset(out, 0, sizeof *out);
    out->cam = &s->cam;
    out->mv = mv;
    out->light = &s->light;
    out->mat = &s->mat;
    out->method = method;
    out->cull = s->cull;
}

/* ---- 2-D scenes --------------------------------------------------------------------------- */

static void q14_unit(double x, double y, double z, q1_14_t n[3])
{
    double l = sqrt(x * x + y * y + z * z);
    n[0] = (q1_14_t)lround(x / l * 16384), n[1] = (q1_14_t)lround(y / l * 16384);
    n[2] = (q1_14_t)lround(z / l * 16384);
}

int qsim_scene2d_make(const char *name, unsigned shininess, qsim_scene2d *s, char *err,
                      size_t errlen)
{
    static const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    static const uint8_t rgb[3] = {230, 190, 140};
    if (!s || !name) {
        set_err(err, errlen, "NULL scene");
        return -1;
    }
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", name);
    if (qs_light_set(&s->light, ld, vd) != QS_OK || shininess < 1 || shininess > QS_SHININESS_MAX ||
        qs_material_set(&s->mat, 13107, 52429, 32768, shininess, rgb) != QS_OK) {
        set_err(err, errlen, "shininess outside 1..1000");
        return -1;
    }
    const qs_light *l = &s->light;
    double h[3] = {l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0};
    /* e, f: unit vectors orthogonal to H (e in the x-z plane) */
    double e[3] = {h[2], 0, -h[0]};
    double f[3] = {h[1] * e[2] - h[2] * e[1], h[2] * e[0] - h[0] * e[2], h[0] * e[1] - h[1] * e[0]};
    double el = sqrt(e[0] * e[0] + e[2] * e[2]), fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int k = 0; k < 3; k++) e[k] /= el, f[k] /= fl;
    if (!strcmp(name, "tri-inside")) {
        const qs_pt_q4 p[3] = {{40 * 16 + 3, 20 * 16 + 7}, {290 * 16 + 1, 60 * 16 + 2}, {120 * 16 + 9, 225 * 16 + 5}};
        for (int k = 0; k < 3; k++) {
            double c = cos(2.0944 * k), sn = sin(2.0944 * k), r = 0.3;
            q14_unit(h[0] + r * (c * e[0] + sn * f[0]), h[1] + r * (c * e[1] + sn * f[1]),
                     h[2] + r * (c * e[2] + sn * f[2]), s->tri[0][k].n);
            s->tri[0][k].p = p[k];
        }
        s->ntri = 1;
        return 0;
    }
    if (!strcmp(name, "tri-edge")) {
        const double a = 0.22, sp = 0.35; /* half-angle along the edge, tilt across it */
        q1_14_t n[4][3];
        q14_unit(h[0] - a * e[0], h[1] - a * e[1], h[2] - a * e[2], n[0]);
        q14_unit(h[0] + 0.7 * a * e[0], h[1] + 0.7 * a * e[1], h[2] + 0.7 * a * e[2], n[1]);
        q14_unit(h[0] + sp * f[0], h[1] + sp * f[1], h[2] + sp * f[2], n[2]);
        q14_unit(h[0] - sp * f[0], h[1] - sp * f[1], h[2] - sp * f[2], n[3]);
        const qs_pt_q4 p[4] = {{20 * 16 + 5, 118 * 16 + 3}, {300 * 16 + 9, 124 * 16 + 11}, {150 * 16, 8 * 16},
                               {170 * 16, 232 * 16}};
        const int o[2][3] = {{0, 1, 2}, {1, 0, 3}};
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 3; k++) {
                s->tri[i][k].p = p[o[i][k]];
                for (int c = 0; c < 3; c++) s->tri[i][k].n[c] = n[o[i][k]][c];
            }
        s->ntri = 2;
        return 0;
    }
    if (!strcmp(name, "slivers")) {
        /* top row y = 10, bottom row y = 230, columns every 3 px, the bottom shifted by 1.5 px;
         * normal of a cylinder about the y axis: angle -0.9 .. 0.9 rad across x, around H */
        const int cols = 54;
        qs_nvtx top[54], bot[54];
        for (int i = 0; i < cols; i++) {
            double xt = 80.0 + 3.0 * i, xb = xt + 1.5;
            double at = -0.9 + 1.8 * (xt - 80.0) / 161.0, ab = -0.9 + 1.8 * (xb - 80.0) / 161.0;
            top[i].p.x_q4 = (int32_t)lround(xt * 16), top[i].p.y_q4 = 10 * 16 + 3;
            bot[i].p.x_q4 = (int32_t)lround(xb * 16), bot[i].p.y_q4 = 230 * 16 + 9;
            double nt[3], nb[3];
            for (int k = 0; k < 3; k++) {
                nt[k] = h[k] * cos(at) + e[k] * sin(at) + 0.15 * f[k];
                nb[k] = h[k] * cos(ab) + e[k] * sin(ab) - 0.15 * f[k];
            }
            q14_unit(nt[0], nt[1], nt[2], top[i].n);
            q14_unit(nb[0], nb[1], nb[2], bot[i].n);
        }
        int t = 0;
        for (int i = 0; i + 1 < cols; i++) {
            s->tri[t][0] = top[i], s->tri[t][1] = bot[i], s->tri[t][2] = top[i + 1], t++;
            s->tri[t][0] = top[i + 1], s->tri[t][1] = bot[i], s->tri[t][2] = bot[i + 1], t++;
        }
        s->ntri = t;
        return 0;
    }
    set_err(err, errlen, "unknown 2-D scene (tri-inside, tri-edge, slivers)");
    return -1;
}
