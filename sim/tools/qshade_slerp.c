/* SPDX-License-Identifier: MIT */
/* qshade-slerp - measurements of phong-slerp (P4, docs/phong/slerp.md).
 *
 *   qshade-slerp curve [--trials N] [--dat FILE]
 *       Error versus span of the recurrence alone: for theta (per-pixel angle) from 1e-4 rad to
 *       the rule's cap pi/8 and spans L = 2..2048 px (phi = theta (L - 1) <= pi/2, the rule's
 *       cap), N random great circles (default 40; random L and H), the max abs error of N.L and
 *       N.H over the span against the double slerp of the same end normals, for four formats:
 *         q14-2cos  16-bit state Q1.14, coefficient 2 cos(theta) Q2.14, 32-bit products
 *         q22-2cos  24-bit state Q1.22 (in int32), coefficient Q2.22, 64-bit products
 *         q30-2cos  32-bit state Q1.30, coefficient 2 cos(theta) Q2.30, 64-bit products
 *         fw        the firmware kernel (qshade/introspect.h): Q3.61 difference form, d normalized
 *       The first three start from x(0), x(1) rounded from double (their best case); fw from
 *       qs_slerp_start on the Q30 ends. Also checks the model bound E of qs_slerp_piece_ok
 *       against dense double sampling. --dat writes "theta L err..." rows for gnuplot.
 *   qshade-slerp scene --mesh SPEC|--scene sphere-bench [--method M] [--size WxH] [--shininess N]
 *       [--restart R] [--specular NAME] [--frames N] [--format rgb888|rgb565] [--metrics]
 *       N frames (default 1) in render_frames (noinline: callgrind --toggle-collect=render_frames),
 *       then, outside it, the covered pixels (write counts) and with --metrics the last frame
 *       against the double per-pixel Blinn-Phong reference (all pixels, covered pixels, and the
 *       pixels both cover: shading error without silhouette coverage differences) and against
 *       the firmware's phong on the same frame. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/scene.h"
#include "qshade/shade.h"
#include "qshade/specular.h"
#include "image.h"
#include "mesh.h"
#include "metrics.h"
#include "ref.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "qshade/introspect.h"
#include "cli.h"

#if defined(__GNUC__) && !defined(__clang__)
#define TOOL_NOINLINE __attribute__((noinline, noipa))
#else
#define TOOL_NOINLINE __attribute__((noinline))
#endif

static const double PI = 3.14159265358979323846;

#define SLERP_EXIT "a file could not be written, a mesh could not be loaded, a render failed"
static void usage_curve(FILE *f)
{
    fprintf(f, "usage: qshade-slerp curve [--trials N] [--dat FILE]\n"
               "  error versus span of the slerp recurrence in four formats (N random great circles per\n"
               "  theta and span, 1..100000, default 40); --dat writes \"theta L err...\" rows for gnuplot\n");
}
static void usage_scene(FILE *f)
{
    fprintf(f, "usage: qshade-slerp scene --mesh SPEC | --scene sphere-bench [--method M] [--size WxH]\n"
               "                    [--shininess N] [--restart R] [--specular NAME] [--frames N]\n"
               "                    [--format rgb888|rgb565] [--metrics]\n"
               "  N frames (1..1000, default 1) in render_frames (callgrind --toggle-collect=render_frames),\n"
               "  then the covered pixels and with --metrics the error against the double reference;\n"
               "  defaults phong-slerp, 320x240, shininess 32 (1..1000), restart 0 (0..65535: the default)\n");
}
static void usage(FILE *f)
{
    usage_curve(f), usage_scene(f);
    fprintf(f, "  qshade-slerp COMMAND --help: that command's usage\n");
    qsim_cli_exit_help(f, SLERP_EXIT);
}
static void usage_curve_all(FILE *f) { usage_curve(f), qsim_cli_exit_help(f, SLERP_EXIT); }
static void usage_scene_all(FILE *f) { usage_scene(f), qsim_cli_exit_help(f, SLERP_EXIT); }
enum {
    O_TRIALS = QSIM_OPT_LONG, O_DAT, O_MESH, O_SCENE, O_METHOD, O_SPECULAR, O_FORMAT, O_SHININESS, O_FRAMES,
    O_RESTART, O_SIZE, O_METRICS
};

/* ---- curve ------------------------------------------------------------------------------------ */

static uint64_t rng = 0x2545F4914F6CDD1Du;
static double urand(void)
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}
static void rand_unit(double v[3])
{
    double n;
    do {
        for (int k = 0; k < 3; k++) v[k] = 2 * urand() - 1;
        n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (n < 0.1 || n > 1);
    for (int k = 0; k < 3; k++) v[k] /= n;
}
static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void to_q30(const double v[3], qs_vec3_q30 *o)
{
    o->x = (int32_t)lround(v[0] * 1073741824.0);
    o->y = (int32_t)lround(v[1] * 1073741824.0);
    o->z = (int32_t)lround(v[2] * 1073741824.0);
}

/* Max abs error over t = 0..len-1 of the plain three-term recurrence with `frac` fraction bits
 * (state and coefficient), products in 64 bits (the 16-bit one in 32: |c x| < 2^31). */
static double plain_err(int frac, double a_dot, double b_dot, double th, int len)
{
    const double one = ldexp(1.0, frac);
    int64_t c = llround(2 * cos(th) * one);
    int64_t x0 = llround(a_dot * one), x1 = llround((a_dot * cos(th) + b_dot * sin(th)) * one);
    double e = fabs((double)x0 / one - a_dot);
    for (int t = 1; t < len; t++) {
        double ex = a_dot * cos(t * th) + b_dot * sin(t * th);
        e = fmax(e, fabs((double)x1 / one - ex));
        int64_t p = c * x1; /* 16-bit: |c| < 2^15, |x| < 2^15 */
        int64_t x2 = ((p + ((int64_t)1 << (frac - 1))) >> frac) - x0;
        x0 = x1, x1 = x2;
    }
    return e;
}

static int curve_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"trials", required_argument, NULL, O_TRIALS},
                                             {"dat", required_argument, NULL, O_DAT}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-slerp", "curve", usage_curve_all, "", longopts);
    long trials = 40;
    const char *dat = NULL;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_TRIALS:
            if (!qsim_cli_long(&cl, 10, 1, 100000, &trials)) return cl.status;
            break;
        case O_DAT: dat = cl.arg; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    FILE *df = dat ? fopen(dat, "w") : NULL;
    if (dat && !df) {
        perror(dat);
        return 1;
    }
    if (df) fprintf(df, "# theta L q14-2cos q22-2cos q30-2cos fw   (max abs error of N.L, N.H)\n");
    static const double thetas[] = {1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.2, 0.3926};
    static const int lens[] = {2, 3, 4, 8, 16, 32, 64, 128, 256, 320, 512, 1024, 2048};
    const int nt = (int)(sizeof thetas / sizeof thetas[0]), nl = (int)(sizeof lens / sizeof lens[0]);
    printf("max abs error of N.L and N.H over the span (units of 1e-9), %ld random circles per cell\n", trials);
    printf("| theta rad | L px | q14-2cos | q22-2cos | q30-2cos | fw (Q3.61 diff.) |\n|---:|---:|---:|---:|---:|---:|\n");
    double fw_worst[16] = {0};
    for (int it = 0; it < nt; it++)
        for (int il = 0; il < nl; il++) {
            const double th = thetas[it];
            const int len = lens[il];
            const double phi = th * (len - 1);
            if (phi > PI / 2 + 1e-12) continue;
            double e[4] = {0, 0, 0, 0};
            for (long tr = 0; tr < trials; tr++) {
                double a[3], u[3], ld[3], hd[3];
                rand_unit(a), rand_unit(u), rand_unit(ld), rand_unit(hd);
                double d = dot3(a, u);
                for (int k = 0; k < 3; k++) u[k] -= d * a[k];
                double un = sqrt(dot3(u, u));
                if (un < 1e-3) { tr--; continue; }
                for (int k = 0; k < 3; k++) u[k] /= un;
                double b[3];
                for (int k = 0; k < 3; k++) b[k] = cos(phi) * a[k] + sin(phi) * u[k];
                /* light with the exact directions ld, hd (qs_light_set normalizes them) */
                qs_light light;
                int32_t li[3], hi[3];
                for (int k = 0; k < 3; k++) li[k] = (int32_t)lround(ld[k] * 1e9), hi[k] = (int32_t)lround(hd[k] * 1e9);
                if (qs_light_set(&light, li, li) != QS_OK) continue;
                qs_light lh;
                if (qs_light_set(&lh, hi, hi) != QS_OK) continue;
                light.h = lh.l; /* any unit vector serves as "H" for the kernel */
                double lq[3] = {light.l.x / 1073741824.0, light.l.y / 1073741824.0, light.l.z / 1073741824.0};
                double hq[3] = {light.h.x / 1073741824.0, light.h.y / 1073741824.0, light.h.z / 1073741824.0};
                for (int w = 0; w < 2; w++) {
                    const double *v = w ? hq : lq;
                    e[0] = fmax(e[0], plain_err(14, dot3(a, v), dot3(u, v), th, len));
                    e[1] = fmax(e[1], plain_err(22, dot3(a, v), dot3(u, v), th, len));
                    e[2] = fmax(e[2], plain_err(30, dot3(a, v), dot3(u, v), th, len));
                }
                qs_vec3_q30 qa, qb;
                to_q30(a, &qa), to_q30(b, &qb);
                qs_slerp_end ea, eb;
                qs_slerp_end_unit(&ea, &light, &qa), qs_slerp_end_unit(&eb, &light, &qb);
                uint32_t ph = qs_slerp_angle(&ea, &eb);
                qs_slerp_coef kc;
                qs_slerp_acc al, ah;
                qs_slerp_start(&ea, &eb, ph, (uint32_t)(len - 1), &kc, &al, &ah);
                for (int t = 0; t < len; t++) {
                    double n[3];
                    for (int k = 0; k < 3; k++) n[k] = cos(t * th) * a[k] + sin(t * th) * u[k];
                    e[3] = fmax(e[3], fabs(qs_slerp_hi(&al) / 1073741824.0 - dot3(n, lq)));
                    e[3] = fmax(e[3], fabs(qs_slerp_hi(&ah) / 1073741824.0 - dot3(n, hq)));
                    qs_slerp_step(&al, &kc), qs_slerp_step(&ah, &kc);
                }
            }
            fw_worst[il] = fmax(fw_worst[il], e[3]);
            printf("| %.4g | %d | %.3g | %.3g | %.3g | %.3g |\n", th, len, e[0] * 1e9, e[1] * 1e9, e[2] * 1e9, e[3] * 1e9);
            if (df) fprintf(df, "%.6g %d %.6g %.6g %.6g %.6g\n", th, len, e[0], e[1], e[2], e[3]);
        }
    printf("\nfw: worst over theta per span length (units of 1e-9):");
    for (int il = 0; il < nl; il++) printf(" %d:%.3g", lens[il], fw_worst[il] * 1e9);
    printf("\n");
    /* the model bound: E = phi (|sb - sa| / (8 min) + phi^2 / 48) against dense sampling */
    double worst_ratio = 0;
    long cases = 0;
    for (int ip = 0; ip < 60; ip++)
        for (int ir = 0; ir < 40; ir++) {
            double phi = PI / 2 * (ip + 1) / 60.0 * (ip < 20 ? 0.05 : 1.0);
            double rho = exp((ir - 20) * 0.1); /* 0.13 .. 7.4 */
            double m = 0;
            for (int i = 1; i < 4000; i++) {
                double s = i / 4000.0;
                double x = (1 - s) + s * rho * cos(phi), y = s * rho * sin(phi);
                m = fmax(m, fabs(atan2(y, x) - s * phi));
            }
            double sa = 1, sb = rho * rho;
            double est = phi * (fabs(sb - sa) / (8 * fmin(sa, sb)) + phi * phi / 48);
            worst_ratio = fmax(worst_ratio, m / est);
            cases++;
        }
    printf("model bound: max over %ld (phi, rho) cases of true deviation / E = %.4f (must be <= 1)\n", cases,
           worst_ratio);
    if (df) fclose(df);
    return worst_ratio <= 1.0 ? 0 : 1;
}

/* ---- scene ------------------------------------------------------------------------------------ */

typedef struct {
    qsim_scene sc;
    qsim_mesh mesh;
    qs_format fmt;
    int w, h;
    uint8_t *px, *wc;
    uint16_t *z;
    void *scratch;
    size_t scratch_bytes;
    qs_shade_opts opts;
} scene_run;

static int frame(const scene_run *r, qs_method m, uint32_t k, bool count)
{
    qs_xform mv;
    qs_scene_params sp;
    qs_fb fb;
    if (qsim_scene_xform(&r->sc, k, &mv) != 0) return -1;
    if (qs_fb_init(&fb, r->px, (size_t)r->w * (size_t)r->h * 3, r->fmt, (uint16_t)r->w, (uint16_t)r->h, 0,
                   (uint16_t)r->h, 0) != QS_OK)
        return -1;
    fb.write_count = count ? r->wc : NULL;
    qsim_scene_params(&r->sc, &mv, m, &sp);
    if (qs_scene_prepare(&sp, &r->mesh.m, r->scratch, r->scratch_bytes) != QS_OK) return -1;
    qs_target tg = {&fb, r->sc.zbuf ? r->z : NULL, &r->opts};
    (void)qs_fb_clear(&fb, 0, 0, 0);
    if (tg.zbuf) qs_zbuf_clear(tg.zbuf, (size_t)r->w * (size_t)r->h);
    return qs_scene_draw(&tg, &sp, &r->mesh.m, r->scratch, r->scratch_bytes, NULL) == QS_OK ? 0 : -1;
}

/* The unit callgrind measures (--toggle-collect=render_frames). */
int render_frames(const scene_run *r, qs_method m, long frames);
TOOL_NOINLINE int render_frames(const scene_run *r, qs_method m, long frames)
{
    for (long k = 0; k < frames; k++)
        if (frame(r, m, (uint32_t)k, false) != 0) return -1;
    return 0;
}

/* Firmware frame k of method m as RGB8 (and write counts in r->wc). */
static int frame_rgb8(const scene_run *r, qs_method m, uint32_t k, uint8_t *rgb)
{
    memset(r->wc, 0, (size_t)r->w * (size_t)r->h);
    if (frame(r, m, k, true) != 0) return -1;
    qs_fb fb;
    if (qs_fb_init(&fb, r->px, (size_t)r->w * (size_t)r->h * 3, r->fmt, (uint16_t)r->w, (uint16_t)r->h, 0,
                   (uint16_t)r->h, 0) != QS_OK)
        return -1;
    return qsim_fb_to_rgb8(&fb, rgb);
}

static void both_stats(const uint8_t *a, const uint8_t *b, const uint8_t *wc, const uint16_t *cover, size_t n,
                       int *max, double *mean, double *psnr, long *over2, long *count)
{
    double s = 0, s2 = 0;
    long c = 0, o2 = 0;
    *max = 0;
    for (size_t i = 0; i < n; i++) {
        if (!wc[i] || (cover && !cover[i])) continue;
        int pm = 0;
        for (int k = 0; k < 3; k++) {
            int d = abs((int)a[i * 3 + k] - (int)b[i * 3 + k]);
            s += d, s2 += (double)d * d;
            pm = d > pm ? d : pm;
        }
        *max = pm > *max ? pm : *max;
        o2 += pm > 2;
        c++;
    }
    *mean = c ? s / (3.0 * (double)c) : 0;
    *psnr = s2 > 0 ? 10 * log10(255.0 * 255.0 / (s2 / (3.0 * (double)c))) : INFINITY;
    *over2 = o2, *count = c;
}

static int scene_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"mesh", required_argument, NULL, O_MESH}, {"scene", required_argument, NULL, O_SCENE},
        {"method", required_argument, NULL, O_METHOD}, {"specular", required_argument, NULL, O_SPECULAR},
        {"format", required_argument, NULL, O_FORMAT}, {"shininess", required_argument, NULL, O_SHININESS},
        {"frames", required_argument, NULL, O_FRAMES}, {"restart", required_argument, NULL, O_RESTART},
        {"size", required_argument, NULL, O_SIZE}, {"metrics", no_argument, NULL, O_METRICS}, QSIM_CLI_STD_OPTIONS,
        {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-slerp", "scene", usage_scene_all, "", longopts);
    static const char *const scenes[] = {"sphere-bench"};
    const char *mesh_s = NULL, *spec_s = NULL;
    int w = 320, h = 240, scene_k;
    long shin = 32, frames = 1, restart = 0;
    bool metrics = false, bench = false;
    qs_method m = QS_METHOD_PHONG_SLERP;
    qs_spec_method sm_parsed;
    scene_run r;
    memset(&r, 0, sizeof r);
    r.fmt = QS_FMT_RGB888;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_METRICS: metrics = true; break;
        case O_MESH: mesh_s = cl.arg; break;
        case O_SCENE: ok = qsim_cli_pick(&cl, "scene", scenes, 1, &scene_k), bench = true; break;
        case O_METHOD: ok = qsim_cli_method(&cl, &m); break;
        case O_SPECULAR: ok = qsim_cli_specular(&cl, &sm_parsed), spec_s = cl.arg; break;
        case O_FORMAT: ok = qsim_cli_format(&cl, 1u << QS_FMT_RGB888 | 1u << QS_FMT_RGB565_LE, &r.fmt); break;
        case O_SHININESS: ok = qsim_cli_long(&cl, 10, 1, 1000, &shin); break;
        case O_FRAMES: ok = qsim_cli_long(&cl, 10, 1, 1000, &frames); break;
        case O_RESTART: ok = qsim_cli_long(&cl, 10, 0, 65535, &restart); break;
        case O_SIZE: ok = qsim_cli_size(&cl, 1, 2048, &w, &h); break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
        if (!ok) return cl.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    if (!mesh_s == !bench) return qsim_cli_usage_error(&cl, "give exactly one of --mesh and --scene");
    if (!qs_method_available(m)) {
        fprintf(stderr, "qshade-slerp scene: %s is not compiled in\n", qs_method_name(m));
        return 1;
    }
    r.opts.slerp_restart_px = (uint16_t)restart;
    char err[256] = "";
    if (bench) {
        if (qsim_scene_sphere_bench(&r.sc, err, sizeof err) != 0 || qsim_scene_sphere_bench_mesh(&r.mesh) != 0) {
            fprintf(stderr, "qshade-slerp: sphere-bench: %s\n", err);
            return 1;
        }
    } else if (qsim_mesh_from_spec(mesh_s, &r.mesh, err, sizeof err) != 0 ||
               qsim_scene_for_mesh(&r.sc, w, h, r.mesh.radius, 360.0 / 512.0, 20, (unsigned)shin, err, sizeof err) !=
                   0) {
        fprintf(stderr, "qshade-slerp: %s: %s\n", mesh_s, err);
        qsim_mesh_free(&r.mesh);
        return 1;
    }
    static qs_specular spec;
    static uint16_t lut[256];
    if (spec_s) {
        qs_spec_method sm;
        if (qs_specular_parse(spec_s, &sm) != QS_OK || qs_specular_setup(&spec, sm, r.sc.mat.n, lut, 256) != QS_OK) {
            fprintf(stderr, "qshade-slerp: --specular %s: unknown or off\n", spec_s);
            return 1;
        }
        r.sc.mat.spec = &spec;
    }
    r.w = r.sc.cam.width_px, r.h = r.sc.cam.height_px;
    size_t n = (size_t)r.w * (size_t)r.h;
    r.px = calloc(n, 3), r.wc = calloc(n, 1), r.z = calloc(n, 2);
    r.scratch_bytes = (size_t)r.mesh.m.n_vert * QS_SCENE_VTX_BYTES;
    r.scratch = malloc(r.scratch_bytes);
    uint8_t *img = malloc(n * 3), *ph = malloc(n * 3), *ref8 = malloc(n * 3), *phwc = malloc(n);
    int rc = 1;
    if (!r.px || !r.wc || !r.z || !r.scratch || !img || !ph || !ref8 || !phwc) goto done;
    if (render_frames(&r, m, frames) != 0) goto done;
    long cov = 0;
    for (long k = 0; k < frames; k++) {
        memset(r.wc, 0, n);
        if (frame(&r, m, (uint32_t)k, true) != 0) goto done;
        for (size_t i = 0; i < n; i++) cov += r.wc[i] != 0;
    }
    printf("scene=%s method=%s size=%dx%d n=%u specular=%s restart=%ld frames=%ld\ncovered_px_total=%ld\n",
           bench ? "sphere-bench" : mesh_s, qs_method_name(m), r.w, r.h, (unsigned)r.sc.mat.n, spec_s ? spec_s : "exact",
           restart, frames, cov);
    if (metrics) {
        uint32_t last = (uint32_t)(frames - 1);
        if (frame_rgb8(&r, QS_METHOD_PHONG, last, ph) != 0) goto done;
        memcpy(phwc, r.wc, n);
        if (frame_rgb8(&r, m, last, img) != 0) goto done;
        qs_xform mv;
        qs_scene_params sp;
        qsim_ref_image ref = {0};
        if (qsim_scene_xform(&r.sc, last, &mv) != 0) goto done;
        qsim_scene_params(&r.sc, &mv, m, &sp);
        if (qsim_ref_scene_render(&ref, &sp, &r.mesh.m, r.sc.zbuf, r.fmt, QSIM_REF_TRUTH, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "reference: %s\n", err);
            goto done;
        }
        qs_fb rfb;
        if (qs_fb_init(&rfb, ref8, n * 3, r.fmt, (uint16_t)r.w, (uint16_t)r.h, 0, (uint16_t)r.h, 0) != QS_OK ||
            qsim_ref_to_fb(&ref, false, &rfb) != 0) {
            qsim_ref_free(&ref);
            goto done;
        }
        uint8_t *tmp = malloc(n * 3);
        if (!tmp || qsim_fb_to_rgb8(&rfb, tmp) != 0) {
            free(tmp);
            qsim_ref_free(&ref);
            goto done;
        }
        memcpy(ref8, tmp, n * 3);
        free(tmp);
        qsim_metrics mt;
        qsim_metrics_rgb8(img, ref8, r.w, r.h, ref.cover, &mt);
        qsim_metrics_print(stdout, "vs truth", &mt);
        int mx;
        double mean, psnr;
        long o2, c;
        both_stats(img, ref8, r.wc, ref.cover, n, &mx, &mean, &psnr, &o2, &c);
        printf("vs truth, pixels both cover: max %d mean %.4f psnr %.2f dB >2 %ld px %ld\n", mx, mean, psnr, o2, c);
        both_stats(ph, ref8, phwc, ref.cover, n, &mx, &mean, &psnr, &o2, &c);
        printf("phong vs truth, pixels both cover: max %d mean %.4f psnr %.2f dB >2 %ld px %ld\n", mx, mean, psnr, o2, c);
        both_stats(img, ph, r.wc, NULL, n, &mx, &mean, &psnr, &o2, &c);
        printf("vs phong (same frame): max %d mean %.4f psnr %.2f dB >2 %ld px %ld\n", mx, mean, psnr, o2, c);
        qsim_ref_free(&ref);
    }
    rc = 0;
done:
    if (rc) fprintf(stderr, "qshade-slerp: scene failed\n");
    free(r.px), free(r.wc), free(r.z), free(r.scratch), free(img), free(ph), free(ref8), free(phwc);
    qsim_mesh_free(&r.mesh);
    return rc;
}

int main(int argc, char **argv)
{
    static const qsim_cli_cmd cmds[] = {{"curve", curve_main}, {"scene", scene_main}};
    return qsim_cli_dispatch(argc, argv, "qshade-slerp", usage, cmds, sizeof cmds / sizeof cmds[0], NULL);
}
