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
