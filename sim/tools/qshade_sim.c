/* SPDX-License-Identifier: MIT */
/* qshade-sim: host front end. `run` renders a text script (.qss) through the firmware
 * executor, optionally with the double reference, and reports error metrics. `render` renders
 * a mesh or a named 3-D scene through the firmware pipeline (qs_scene_prepare/qs_scene_draw),
 * full frame or in bands, times it, and compares with the double reference (sim/ref_scene).
 * `demo` streams four viewports through the ILI9341 driver, hal/sim and the simulated panel. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "candump.h"
#include "image.h"
#include "mesh.h"
#include "metrics.h"
#include "panel_sim.h"
#include "qshade/exec.h"
#include "qshade/panel.h"
#include "qshade/scene.h"
#include "qshade_hal_sim.h"
#include "ref.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "script.h"

#define MAX_FRAME_BYTES ((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * 3u)

static void usage(FILE *f)
{
    fprintf(f, "usage: qshade-sim run SCRIPT [-o OUT.png|OUT.ppm] [--method M] [--ref] [--specular NAME]\n"
               "                  [--writes W.pgm] [--metrics] [--max-error E] [method options]\n"
               "       qshade-sim --candump FILE.log [-o OUT.png|OUT.ppm] [--node N] [--verbose]\n"
               "       qshade-sim render --mesh FILE|sphere:32:32|torus|cube | --scene sphere-bench\n"
               "                  [--method M] [--size WxH] [--format rgb565|rgb565be|rgb888|gray8]\n"
               "                  [--frames N] [--spin DEG] [--tilt DEG] [--shininess N]\n"
               "                  [--band ROWS] [--specular NAME] [-o OUT.png|OUT.ppm] [--metrics]\n"
               "                  [--max-error E] [method options]\n"
               "  --method M   override the script's methods / render's method (");
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (qs_method_available((qs_method)m)) fprintf(f, "%s%s", m ? " " : "", qs_method_name((qs_method)m));
    fprintf(f, ")\n  --max-error E  auto's error budget in 1/255 (0 < E <= 255, e.g. 1.5; default 2)\n"
               "  method options (qs_shade_opts): --segments K (phong-segments: 0 = adaptive rule,\n"
               "               1..5 = fixed 2^K px), --bisect-tol T (phong-bisect: relative length error,\n"
               "               e.g. 6.1e-5), --slerp-restart N (phong-slerp: exact restart every N px)\n"
               "  --ref        render with the double-precision reference instead\n"
               "  --writes F   PGM of how many times the firmware wrote each pixel\n"
               "  --metrics    error against the reference: per-pixel truth and same-model\n"
               "render: default gouraud-incr, 320x240, rgb888, 1 frame (sphere-bench: 200),\n"
               "  spin 0.703125 deg/frame, tilt 20 deg, shininess 32, one full-frame band;\n"
               "  --frames N prints the median time per frame and pixels per second\n"
               "--candump: -o writes the last frame the node presented (none: exit 1); what the node\n"
               "  refused goes to stderr as FILE:LINE: why (docs/protocol.md, section 7)\n");
}

static const char *why(qs_err e, const qs_cmd *c, qs_method m)
{
    if (e == QS_EINVAL && c->type == QS_CMD_TRI && qs_method_is_phong_family(m))
        return "tri needs a Gouraud-family or flat method: this method lights per pixel, use ptri";
    switch (e) {
    case QS_ERANGE: return "value out of range";
    case QS_ENOSPC: return "viewport too large for the frame buffer";
    case QS_ENOTSUP: return "not compiled in";
    case QS_EDEGEN: return "degenerate direction (zero vector, or light opposite to view)";
    default: return "invalid command";
    }
}

/* Render through the firmware executor into fb (the executor's own descriptor). */
/* --specular: the approximation set up again for every material's n (spec NULL: exact) */
static const qs_spec_method *run_spec;
/* --max-error E (run and render): auto's budget, qs_shade_opts.max_error_q8 = round(256 E) */
static qs_shade_opts sim_opts;
static int parse_max_error(const char *v)
{
    char *end;
    double e = strtod(v, &end);
    if (*end || !(e > 0.0) || e > 255.0) {
        fprintf(stderr, "qshade-sim: --max-error '%s': want 0 < E <= 255 (1/255 units)\n", v);
        return -1;
    }
    sim_opts.max_error_q8 = (uint32_t)lround(e * 256.0);
    return 0;
}
/* --segments K, --bisect-tol T, --slerp-restart N (run and render): the other qs_shade_opts
 * fields. 1 if a was one of them (value parsed, -1 on a bad one), 0 otherwise. */
static int parse_method_opt(const char *a, const char *v)
{
    char *end;
    if (!strcmp(a, "--segments")) {
        long k = strtol(v, &end, 10);
        if (*end || k < 0 || k > 5) {
            fprintf(stderr, "qshade-sim: --segments '%s': want 0 (adaptive) .. 5\n", v);
            return -1;
        }
        sim_opts.segments_log2 = (uint8_t)k;
        return 1;
    }
    if (!strcmp(a, "--bisect-tol")) {
        double t = strtod(v, &end);
        if (*end || !(t > 0.0) || t >= 2.0) {
            fprintf(stderr, "qshade-sim: --bisect-tol '%s': want 0 < T < 2 (relative, e.g. 6.1e-5)\n", v);
            return -1;
        }
        double q = t * 1073741824.0;
        sim_opts.bisect_tol_q30 = q < 1.0 ? 1u : (uint32_t)lround(q);
        return 1;
    }
    if (!strcmp(a, "--slerp-restart")) {
        long n = strtol(v, &end, 10);
        if (*end || n < 1 || n > 65535) {
            fprintf(stderr, "qshade-sim: --slerp-restart '%s': want 1 .. 65535 px\n", v);
            return -1;
        }
        sim_opts.slerp_restart_px = (uint16_t)n;
        return 1;
    }
    return 0;
}
static bool is_method_opt(const char *a)
{
    return !strcmp(a, "--segments") || !strcmp(a, "--bisect-tol") || !strcmp(a, "--slerp-restart");
}
static void run_apply_spec(qs_exec *ex)
{
    static qs_specular spec;
    static uint16_t lut[256];
    if (run_spec && qs_specular_setup(&spec, *run_spec, ex->mat.n, lut, 256) == QS_OK)
        ex->mat.spec = &spec;
}

static int run_firmware(const qsim_script *s, qs_exec *ex, uint8_t *buf, uint8_t *writes,
                        char *err, size_t errlen)
{
    if (qs_exec_init(ex, buf, MAX_FRAME_BYTES, 0, 0) != QS_OK)
        return qsim_script_errorf(s, s->n, err, errlen, "executor init failed");
    ex->fb.write_count = writes;
    ex->opts = &sim_opts;
    run_apply_spec(ex);
    for (size_t i = 0; i < s->n; i++) {
        qs_err e = qs_exec_apply(ex, &s->cmds[i]);
        if (e != QS_OK)
            return qsim_script_errorf(s, i, err, errlen, "%s: %s (%s)", qsim_cmd_name(s->cmds[i].type),
                                      why(e, &s->cmds[i], ex->method), qs_err_name(e));
        if (s->cmds[i].type == QS_CMD_MATERIAL) run_apply_spec(ex);
    }
    return 0;
}

static int metrics_line(const char *label, const qs_fb *fw, const qs_cmd *cmds, size_t n,
                        qsim_ref_model model, bool dither)
{
    qsim_ref_image ref = {0};
    char err[256] = "";
    if (qsim_ref_render(cmds, n, model, &ref, err, sizeof err) != 0) {
        fprintf(stderr, "reference: %s\n", err);
        qsim_ref_free(&ref);
        return -1;
    }
    size_t px = (size_t)ref.w * (size_t)ref.h;
    uint8_t *rbuf = malloc(px * 3u), *a = malloc(px * 3u), *b = malloc(px * 3u);
    qs_fb rfb;
    int rc = -1;
    if (rbuf && a && b &&
        qs_fb_init(&rfb, rbuf, px * 3u, ref.fmt, (uint16_t)ref.w, (uint16_t)ref.h, 0,
                   (uint16_t)ref.h, 0) == QS_OK &&
        qsim_ref_to_fb(&ref, dither, &rfb) == 0 && qsim_fb_to_rgb8(fw, a) == 0 &&
        qsim_fb_to_rgb8(&rfb, b) == 0) {
        qsim_metrics m;
        qsim_metrics_rgb8(a, b, ref.w, ref.h, ref.cover, &m);
        qsim_metrics_print(stdout, label, &m);
        rc = 0;
    }
    free(rbuf), free(a), free(b);
    qsim_ref_free(&ref);
    return rc;
}

static int cmd_run(int argc, char **argv)
{
    const char *script = NULL, *out = NULL, *writes_path = NULL, *method = NULL;
    bool use_ref = false, metrics = false;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(a, "--method") && i + 1 < argc) method = argv[++i];
        else if (!strcmp(a, "--writes") && i + 1 < argc) writes_path = argv[++i];
        else if (!strcmp(a, "--max-error") && i + 1 < argc) {
            if (parse_max_error(argv[++i]) != 0) return 2;
        }
        else if (is_method_opt(a) && i + 1 < argc) {
            if (parse_method_opt(a, argv[++i]) < 0) return 2;
        }
        else if (!strcmp(a, "--specular") && i + 1 < argc) {
            static qs_spec_method sm;
            if (qs_specular_parse(argv[++i], &sm) != QS_OK) {
                fprintf(stderr, "qshade-sim run: --specular '%s' is unknown\n", argv[i]);
                return 2;
            }
            run_spec = &sm;
        }
        else if (!strcmp(a, "--ref")) use_ref = true;
        else if (!strcmp(a, "--metrics")) metrics = true;
        else if (a[0] != '-' && !script) script = a;
        else {
            fprintf(stderr, "qshade-sim run: unexpected argument '%s'\n", a);
            usage(stderr);
            return 2;
        }
    }
    if (!script) {
        usage(stderr);
        return 2;
    }
    char err[512];
    qsim_script s = {0};
    if (qsim_script_load(script, &s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    if (method) {
        qs_method m;
        qs_err e = qs_method_parse(method, &m);
        if (e != QS_OK) {
            fprintf(stderr, "qshade-sim: --method '%s' is %s\n", method,
                    e == QS_ENOTSUP ? "not compiled in" : "unknown");
            qsim_script_free(&s);
            return 2;
        }
        /* override: every method command, plus one before the first triangle */
        qs_cmd *c = realloc(s.cmds, (s.n + 1) * sizeof *c);
        size_t *l = realloc(s.lines, (s.n + 1) * sizeof *l);
        if (!c || !l) { free(c ? c : s.cmds); s.cmds = NULL; qsim_script_free(&s); return 1; }
        s.cmds = c, s.lines = l;
        size_t at = (s.n && s.cmds[0].type == QS_CMD_VIEWPORT) ? 1 : 0;
        memmove(&s.cmds[at + 1], &s.cmds[at], (s.n - at) * sizeof *c);
        memmove(&s.lines[at + 1], &s.lines[at], (s.n - at) * sizeof *l);
        s.n++;
        s.cmds[at].type = QS_CMD_METHOD;
        s.lines[at] = at ? s.lines[0] : 1;
        for (size_t i = 0; i < s.n; i++)
            if (s.cmds[i].type == QS_CMD_METHOD) s.cmds[i].u.method = m;
    }

    int rc = 0;
    uint8_t *buf = calloc(MAX_FRAME_BYTES, 1);
    uint8_t *wr = calloc((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM, 1);
    qs_exec *ex = calloc(1, sizeof *ex);
    if (!buf || !wr || !ex) { fprintf(stderr, "qshade-sim: out of memory\n"); rc = 1; goto done; }
    if (run_firmware(&s, ex, buf, wr, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        rc = 1;
        goto done;
    }
    if (writes_path &&
        qsim_image_write_gray8(writes_path, wr, ex->fb.width_px, ex->fb.height_px, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-sim: %s\n", err);
        rc = 1;
        goto done;
    }
    if (out) {
        int w;
        if (use_ref) {
            qsim_ref_image ref = {0};
            w = qsim_ref_render(s.cmds, s.n, QSIM_REF_TRUTH, &ref, err, sizeof err) == 0 ? 0 : -1;
            if (w == 0) {
                /* quantize the reference exactly as the panel format would hold it */
                qs_fb rfb;
                size_t bytes = (size_t)ref.w * (size_t)ref.h * 3u;
                uint8_t *rb = malloc(bytes);
                w = rb && qs_fb_init(&rfb, rb, bytes, ref.fmt, (uint16_t)ref.w, (uint16_t)ref.h, 0,
                                     (uint16_t)ref.h, 0) == QS_OK &&
                            qsim_ref_to_fb(&ref, false, &rfb) == 0
                        ? qsim_image_write_fb(out, &rfb, err, sizeof err)
                        : -1;
                free(rb);
            }
            qsim_ref_free(&ref);
        } else {
            w = qsim_image_write_fb(out, &ex->fb, err, sizeof err);
        }
        if (w != 0) {
            fprintf(stderr, "qshade-sim: %s\n", err);
            rc = 1;
            goto done;
        }
    }
    if (metrics) {
        printf("qshade-sim: %u triangles, %ux%u %s\n", (unsigned)ex->tris_drawn, ex->fb.width_px,
               ex->fb.height_px, script);
        if (metrics_line("vs truth (per-pixel Blinn-Phong)", &ex->fb, s.cmds, s.n, QSIM_REF_TRUTH,
                         ex->fb.dither) != 0 ||
            metrics_line("vs exact same model", &ex->fb, s.cmds, s.n, QSIM_REF_METHOD, ex->fb.dither) != 0)
            rc = 1;
    }
done:
    free(buf), free(wr), free(ex);
    qsim_script_free(&s);
    return rc;
}

/* ---- render: the 3-D pipeline ------------------------------------------------------------ */

typedef struct {
    const qsim_scene *sc;
    const qs_mesh *mesh;
    qs_method method;
    qs_format fmt;
    int w, h, band;        /* band rows (h: one full-frame band) */
    uint32_t bpp;
    uint8_t *frame;        /* w * h * bpp: the full image */
    uint8_t *band_px;      /* band * w * bpp (NULL when band == h: draw into frame) */
    uint16_t *zbuf;        /* band * w */
    void *scratch;
    size_t scratch_bytes;
    uint8_t *writes;       /* w * h write counters (counted frame only) */
} render_ctx;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Render frame k: prepare once, then clear + draw each band (band copies into the full image
 * are not timed). *secs gets the pipeline time; st the stats summed over the bands. */
__attribute__((noinline)) static qs_err render_frame(const render_ctx *r, uint32_t k, bool count, double *secs,
                           qs_scene_stats *st)
{
    qs_xform mv;
    qs_scene_params sp;
    if (qsim_scene_xform(r->sc, k, &mv) != 0) return QS_ERANGE;
    qsim_scene_params(r->sc, &mv, r->method, &sp);
    memset(st, 0, sizeof *st);
    double t = 0, t0 = now_s();
    qs_err e = qs_scene_prepare(&sp, r->mesh, r->scratch, r->scratch_bytes);
    t += now_s() - t0;
    if (e != QS_OK) return e;
    size_t row_bytes = (size_t)r->w * r->bpp;
    for (int y0 = 0; y0 < r->h; y0 += r->band) {
        int rows = r->h - y0 < r->band ? r->h - y0 : r->band;
        uint8_t *dst = r->band_px ? r->band_px : r->frame + (size_t)y0 * row_bytes;
        qs_fb fb;
        t0 = now_s();
        e = qs_fb_init(&fb, dst, (size_t)rows * row_bytes, r->fmt, (uint16_t)r->w, (uint16_t)r->h,
                       (uint16_t)y0, (uint16_t)rows, 0);
        if (e != QS_OK) return e;
        if (count) {
            fb.write_count = r->writes + (size_t)y0 * (size_t)r->w;
            memset(fb.write_count, 0, (size_t)rows * (size_t)r->w);
        }
        qs_target tg = {&fb, r->sc->zbuf ? r->zbuf : NULL, &sim_opts};
        (void)qs_fb_clear(&fb, 0, 0, 0);
        if (tg.zbuf) qs_zbuf_clear(tg.zbuf, (size_t)rows * (size_t)r->w);
        e = qs_scene_draw(&tg, &sp, r->mesh, r->scratch, r->scratch_bytes, st);
        t += now_s() - t0;
        if (e != QS_OK) return e;
        if (r->band_px) memcpy(r->frame + (size_t)y0 * row_bytes, r->band_px, (size_t)rows * row_bytes);
    }
    if (secs) *secs = t;
    return QS_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Reference of frame k with `model`, quantized like the firmware output, compared with it. */
static int render_metrics(const render_ctx *r, uint32_t k, const qs_fb *fw, const char *label,
                          qsim_ref_model model, long *cover_diff, qsim_metrics *mout)
{
    qs_xform mv;
    qs_scene_params sp;
    qsim_ref_image ref = {0};
    char err[256] = "";
    if (qsim_scene_xform(r->sc, k, &mv) != 0) return -1;
    qsim_scene_params(r->sc, &mv, r->method, &sp);
    if (qsim_ref_scene_render(&ref, &sp, r->mesh, r->sc->zbuf, r->fmt, model, NULL, err,
                              sizeof err) != 0) {
        fprintf(stderr, "reference: %s\n", err);
        return -1;
    }
    size_t px = (size_t)r->w * (size_t)r->h;
    uint8_t *rbuf = malloc(px * 3u), *a = malloc(px * 3u), *b = malloc(px * 3u);
    qs_fb rfb;
    int rc = -1;
    if (rbuf && a && b &&
        qs_fb_init(&rfb, rbuf, px * 3u, r->fmt, (uint16_t)r->w, (uint16_t)r->h, 0, (uint16_t)r->h,
                   0) == QS_OK &&
        qsim_ref_to_fb(&ref, false, &rfb) == 0 && qsim_fb_to_rgb8(fw, a) == 0 &&
        qsim_fb_to_rgb8(&rfb, b) == 0) {
        qsim_metrics m;
        qsim_metrics_rgb8(a, b, r->w, r->h, ref.cover, &m);
        if (label) qsim_metrics_print(stdout, label, &m);
        if (mout) *mout = m;
        long d = 0;
        for (size_t i = 0; i < px; i++) d += (r->writes[i] != 0) != (ref.cover[i] != 0);
        *cover_diff = d;
        rc = 0;
    }
    free(rbuf), free(a), free(b);
    qsim_ref_free(&ref);
    return rc;
}

/* strtod/strtol with the whole string consumed */
static bool parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v)) return false;
    *out = v;
    return true;
}

static bool parse_long(const char *s, long lo, long hi, long *out)
{
    return qsim_parse_long(s, 10, lo, hi, out);
}

static bool parse_format(const char *s, qs_format *f)
{
    static const struct { const char *name; qs_format f; } names[] = {
        {"rgb888", QS_FMT_RGB888}, {"rgb565", QS_FMT_RGB565_LE}, {"rgb565le", QS_FMT_RGB565_LE},
        {"rgb565be", QS_FMT_RGB565_BE}, {"gray8", QS_FMT_GRAY8}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(s, names[i].name)) {
            *f = names[i].f;
            return true;
        }
    return false;
}

static const char *format_name(qs_format f)
{
    switch (f) {
    case QS_FMT_RGB888: return "rgb888";
    case QS_FMT_RGB565_LE: return "rgb565";
    case QS_FMT_RGB565_BE: return "rgb565be";
    case QS_FMT_GRAY8: return "gray8";
    default: return "?";
    }
}

static int render_usage(const char *fmt, const char *arg)
{
    fprintf(stderr, "qshade-sim render: ");
    fprintf(stderr, fmt, arg);
    fputc('\n', stderr);
    usage(stderr);
    return 2;
}

static int cmd_render(int argc, char **argv)
{
    const char *mesh_spec = NULL, *scene = NULL, *out = NULL, *method_s = "gouraud-incr";
    const char *size_s = NULL, *format_s = "rgb888", *frames_s = NULL, *spin_s = NULL;
    const char *tilt_s = NULL, *shin_s = NULL, *band_s = NULL, *spec_s = NULL;
    bool metrics = false;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char **slot = NULL;
        if (!strcmp(a, "--metrics")) { metrics = true; continue; }
        if (!strcmp(a, "--mesh")) slot = &mesh_spec;
        else if (!strcmp(a, "--scene")) slot = &scene;
        else if (!strcmp(a, "-o")) slot = &out;
        else if (!strcmp(a, "--method")) slot = &method_s;
        else if (!strcmp(a, "--size")) slot = &size_s;
        else if (!strcmp(a, "--format")) slot = &format_s;
        else if (!strcmp(a, "--frames")) slot = &frames_s;
        else if (!strcmp(a, "--spin")) slot = &spin_s;
        else if (!strcmp(a, "--tilt")) slot = &tilt_s;
        else if (!strcmp(a, "--shininess")) slot = &shin_s;
        else if (!strcmp(a, "--band")) slot = &band_s;
        else if (!strcmp(a, "--specular")) slot = &spec_s;
        else if (!strcmp(a, "--max-error")) {
            if (i + 1 >= argc) return render_usage("%s needs a value", a);
            if (parse_max_error(argv[++i]) != 0) return 2;
            continue;
        }
        else if (is_method_opt(a)) {
            if (i + 1 >= argc) return render_usage("%s needs a value", a);
            if (parse_method_opt(a, argv[++i]) < 0) return 2;
            continue;
        }
        else return render_usage("unexpected argument '%s'", a);
        if (i + 1 >= argc) return render_usage("%s needs a value", a);
        *slot = argv[++i];
    }
    if (!mesh_spec == !scene) return render_usage("%s", "give exactly one of --mesh and --scene");
    if (scene && (spin_s || tilt_s || shin_s))
        return render_usage("%s", "--spin, --tilt and --shininess apply to --mesh (a scene is fixed)");

    /* values: bad ones are errors (exit 1) with a clear message */
    qs_method method;
    qs_err me = qs_method_parse(method_s, &method);
    if (me != QS_OK) {
        fprintf(stderr, "qshade-sim render: --method '%s' is %s (", method_s,
                me == QS_ENOTSUP ? "not compiled in" : "unknown");
        for (int m = 0; m < QS_METHOD_COUNT; m++)
            if (qs_method_available((qs_method)m))
                fprintf(stderr, "%s%s", m ? " " : "", qs_method_name((qs_method)m));
        fprintf(stderr, ")\n");
        return 1;
    }
    qs_format fmt;
    if (!parse_format(format_s, &fmt)) {
        fprintf(stderr, "qshade-sim render: --format '%s' is unknown (rgb565 rgb565be rgb888 gray8)\n",
                format_s);
        return 1;
    }
    int w = QSIM_SPHERE_BENCH_W, h = QSIM_SPHERE_BENCH_H;
    if (size_s) {
        char xc, extra;
        if (sscanf(size_s, "%d%c%d%c", &w, &xc, &h, &extra) != 3 || xc != 'x' || w < 1 || h < 1 ||
            w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM) {
            fprintf(stderr, "qshade-sim render: --size '%s': want WxH with W, H in 1..%d\n", size_s,
                    QS_FB_MAX_DIM);
            return 1;
        }
    }
    if (scene && (w != QSIM_SPHERE_BENCH_W || h != QSIM_SPHERE_BENCH_H)) {
        fprintf(stderr, "qshade-sim render: scene %s is %dx%d (--size cannot change it)\n", scene,
                QSIM_SPHERE_BENCH_W, QSIM_SPHERE_BENCH_H);
        return 1;
    }
    double spin = 360.0 / 512.0, tilt = 20.0;
    long shin = 32, frames = 0, band = h;
    if (spin_s && !parse_double(spin_s, &spin)) {
        fprintf(stderr, "qshade-sim render: --spin '%s' is not a number (degrees per frame)\n", spin_s);
        return 1;
    }
    if (tilt_s && !parse_double(tilt_s, &tilt)) {
        fprintf(stderr, "qshade-sim render: --tilt '%s' is not a number (degrees)\n", tilt_s);
        return 1;
    }
    if (shin_s && !parse_long(shin_s, 1, QS_SHININESS_MAX, &shin)) {
        fprintf(stderr, "qshade-sim render: --shininess '%s': want an integer in 1..%u\n", shin_s,
                QS_SHININESS_MAX);
        return 1;
    }
    if (frames_s && !parse_long(frames_s, 1, 1000000, &frames)) {
        fprintf(stderr, "qshade-sim render: --frames '%s': want an integer in 1..1000000\n", frames_s);
        return 1;
    }
    if (band_s && !parse_long(band_s, 1, h, &band)) {
        fprintf(stderr, "qshade-sim render: --band '%s': want rows in 1..%d (the frame height)\n",
                band_s, h);
        return 1;
    }

    char err[512] = "";
    qsim_mesh mesh;
    qsim_scene sc;
    memset(&mesh, 0, sizeof mesh);
    const char *what;
    if (scene) {
        if (strcmp(scene, "sphere-bench") != 0) {
            fprintf(stderr, "qshade-sim render: unknown scene '%s' (known: sphere-bench)\n", scene);
            return 1;
        }
        if (qsim_scene_sphere_bench(&sc, err, sizeof err) != 0 ||
            qsim_scene_sphere_bench_mesh(&mesh) != 0) {
            fprintf(stderr, "qshade-sim render: sphere-bench: %s\n", err[0] ? err : "mesh failed");
            qsim_mesh_free(&mesh);
            return 1;
        }
        what = scene;
    } else {
        if (qsim_mesh_from_spec(mesh_spec, &mesh, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-sim render: %s\n", err[0] ? err : "cannot load the mesh");
            qsim_mesh_free(&mesh);
            return 1;
        }
        if (qsim_scene_for_mesh(&sc, w, h, mesh.radius, spin, tilt, (unsigned)shin, err,
                                sizeof err) != 0) {
            fprintf(stderr, "qshade-sim render: %s: %s\n", mesh_spec, err);
            qsim_mesh_free(&mesh);
            return 1;
        }
        what = mesh_spec;
    }
    if (!frames) frames = (long)sc.frames;
    /* --specular NAME: the specular module's approximation for the material's n (the double
     * reference stays exact: --metrics then measures the approximation's error too) */
    static qs_specular spec;
    static uint16_t spec_lut[256];
    if (spec_s) {
        qs_spec_method sm;
        qs_err se = qs_specular_parse(spec_s, &sm);
        if (se == QS_OK) se = qs_specular_setup(&spec, sm, sc.mat.n, spec_lut, 256);
        if (se != QS_OK) {
            fprintf(stderr, "qshade-sim render: --specular '%s': %s\n", spec_s,
                    se == QS_ENOTSUP ? "not compiled in" : "unknown (see qshade/specular.h names)");
            qsim_mesh_free(&mesh);
            return 1;
        }
        sc.mat.spec = &spec;
    }

    render_ctx r;
    memset(&r, 0, sizeof r);
    r.sc = &sc;
    r.mesh = &mesh.m;
    r.method = method;
    r.fmt = fmt;
    r.w = w, r.h = h, r.band = (int)band;
    r.bpp = qs_fb_bytes_per_px(fmt);
    size_t px = (size_t)w * (size_t)h;
    r.frame = calloc(px, r.bpp);
    r.band_px = band < h ? calloc((size_t)band * (size_t)w, r.bpp) : NULL;
    r.zbuf = calloc((size_t)band * (size_t)w, sizeof *r.zbuf);
    r.scratch_bytes = (size_t)mesh.m.n_vert * QS_SCENE_VTX_BYTES;
    r.scratch = malloc(r.scratch_bytes);
    r.writes = calloc(px, 1);
    double *times = calloc((size_t)frames, sizeof *times);
    int rc = 0;
    if (!r.frame || (band < h && !r.band_px) || !r.zbuf || !r.scratch || !r.writes || !times) {
        fprintf(stderr, "qshade-sim render: out of memory\n");
        rc = 1;
        goto done;
    }
    printf("render: %s, %u vertices, %u triangles, %dx%d %s, %s, band %ld rows, %ld frame%s\n", what,
           (unsigned)mesh.m.n_vert, (unsigned)mesh.m.n_tri, w, h, format_name(fmt),
           qs_method_name(method), band, frames, frames == 1 ? "" : "s");
    qs_scene_stats st;
    for (long k = 0; k < frames; k++) {
        qs_err e = render_frame(&r, (uint32_t)k, false, &times[k], &st);
        if (e != QS_OK) {
            fprintf(stderr, "qshade-sim render: frame %ld: firmware error %s\n", k, qs_err_name(e));
            rc = 1;
            goto done;
        }
    }
    /* the last frame again, untimed, counting pixel writes (deterministic: same image) */
    uint32_t last = (uint32_t)(frames - 1);
    qs_err e = render_frame(&r, last, true, NULL, &st);
    if (e != QS_OK) {
        fprintf(stderr, "qshade-sim render: frame %u: firmware error %s\n", last, qs_err_name(e));
        rc = 1;
        goto done;
    }
    long covered = 0, writes = 0;
    for (size_t i = 0; i < px; i++) covered += r.writes[i] != 0, writes += r.writes[i];
    printf("frame %u: covered %ld px, %ld pixel writes; triangles: %u in, %u culled, %u clipped, "
           "%u outside, %u drawn%s\n",
           last, covered, writes, st.tris_in, st.tris_culled, st.tris_clipped, st.tris_outside,
           st.tris_drawn, band < h ? " (summed over bands)" : "");
    if (frames_s) {
        qsort(times, (size_t)frames, sizeof *times, cmp_double);
        double med = frames % 2 ? times[frames / 2] : 0.5 * (times[frames / 2 - 1] + times[frames / 2]);
        printf("time: median %.4f ms/frame (min %.4f, max %.4f) over %ld frames, %.2f Mpx/s "
               "(covered px of frame %u / median)\n",
               med * 1e3, times[0] * 1e3, times[frames - 1] * 1e3, frames,
               med > 0 ? (double)covered / med * 1e-6 : 0.0, last);
    }
    qs_fb full;
    if (qs_fb_init(&full, r.frame, px * r.bpp, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0) !=
        QS_OK) {
        fprintf(stderr, "qshade-sim render: frame descriptor refused\n");
        rc = 1;
        goto done;
    }
    if (out && qsim_image_write_fb(out, &full, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-sim render: %s\n", err);
        rc = 1;
        goto done;
    }
    if (metrics) {
        long d_truth = 0, d_model = 0;
        if (render_metrics(&r, last, &full, "vs truth (per-pixel Blinn-Phong)", QSIM_REF_TRUTH,
                           &d_truth, NULL) != 0 ||
            render_metrics(&r, last, &full, "vs exact same model", QSIM_REF_METHOD, &d_model,
                           NULL) != 0) {
            rc = 1;
            goto done;
        }
        printf("coverage vs reference: %ld px differ (%.3f%% of %ld covered)\n", d_model,
               covered ? 100.0 * (double)d_model / (double)covered : 0.0, covered);
    }
done:
    free(r.frame), free(r.band_px), free(r.zbuf), free(r.scratch), free(r.writes), free(times);
    qsim_mesh_free(&mesh);
    return rc;
}

/* ---- demo: what the library is for, on a 320x240 RGB565 panel ------------------------------ */

typedef struct {
    const char *mesh, *fallback; /* a real mesh from assimp-testmodels, or a procedural one */
    qs_method method;
    double tilt_deg, spin_deg; /* spin per frame about the model's Y axis */
    unsigned shininess;
    uint8_t rgb[3];
} demo_panel;

/* band callback of the demo: one viewport's last frame, band by band */
typedef struct {
    const render_ctx *r;
    qs_scene_params sp;
} demo_band;

static qs_err demo_band_cb(void *user, const qs_fb *band)
{
    const demo_band *d = user;
    qs_target tg = {band, d->r->sc->zbuf ? d->r->zbuf : NULL, NULL};
    (void)qs_fb_clear(band, 0, 0, 0);
    if (tg.zbuf) qs_zbuf_clear(tg.zbuf, (size_t)band->width_px * band->band_rows);
    return qs_scene_draw(&tg, &d->sp, d->r->mesh, d->r->scratch, d->r->scratch_bytes, NULL);
}

static int cmd_demo(int argc, char **argv)
{
    const char *out = "build/demo.png";
    long frames = 16;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--frames") && i + 1 < argc && parse_long(argv[i + 1], 1, 100000, &frames)) i++;
        else {
            fprintf(stderr, "usage: qshade-sim demo [-o OUT.png] [--frames N]\n");
            return 2;
        }
    }
    /* four 160x120 viewports of one 320x240 panel, each a mesh with its own method */
    const demo_panel panels[4] = {
        /* Blender is Z-up: tilt -90 stands Suzanne up facing the camera */
        {"/usr/share/assimp/models/BLEND/Suzanne_248.blend", "sphere:24:24", QS_METHOD_GOURAUD_INCR, -90, 0, 24, {240, 150, 60}},
        {"/usr/share/assimp/models/OBJ/WusonOBJ.obj", "torus", QS_METHOD_PHONG, 15, 5.625, 64, {120, 170, 255}},
        {"torus", "torus", QS_METHOD_GOURAUD, 35, 5.625, 16, {90, 210, 110}},
        {"/usr/share/assimp/models/OBJ/spider.obj", "cube", QS_METHOD_FLAT, 25, 5.625, 8, {200, 120, 230}},
    };
    enum { PW = 160, PH = 120, BAND = 16 };
    /* the panel: an ILI9341 240x320 module turned 90 degrees (320x240), driven by the firmware
     * driver through hal/sim (62.5 MHz, double-buffered async bands) into the simulated panel */
    qsim_panel glass;
    const qs_panel_module *pm = qs_panel_module_find("ili9341:240x320");
    qsim_glass g = {QSIM_CTRL_ILI9341, 240, 320, 0, 0, false, false, false, false};
    if (!pm) return 1;
    g.mirror_x = pm->mirror_x, g.mirror_y = pm->mirror_y, g.bgr = pm->bgr, g.inverting = pm->invert;
    if (qsim_panel_init(&glass, &g) != 0) return 1;
    qs_sim_sink sink = qsim_panel_sink(&glass);
    static qs_sim_hal hal;
    qs_sim_hal_init(&hal, &sink, QS_SIM_ALL_LINES & ~(1u << QS_GPIO_CS), 62500000);
    qs_sim_hal_set_async(&hal, QS_SIM_ASYNC_DEFERRED);
    hal.chunk_bytes = 4096;
    qs_panel_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.module = *pm, cfg.rotation = QS_PANEL_ROT_90, cfg.spi_hz = 62500000;
    static qs_panel lcd;
    static uint8_t band_buf[2][PW * BAND * 2];
    if (qs_panel_setup(&lcd, &cfg, &hal.spi, &hal.gpio, &hal.time) != QS_OK || qs_panel_init(&lcd) != QS_OK ||
        lcd.width_px != 320 || lcd.height_px != 240) {
        fprintf(stderr, "demo: panel init failed\n");
        qsim_panel_free(&glass);
        return 1;
    }
    qs_panel_stats st0 = lcd.stats;
    uint64_t chunks0 = hal.chunks, t0_ns = hal.now_ns;
    /* the same frames composed directly in memory, to check the glass against */
    static uint8_t panel_px[320 * 240 * 2];
    printf("qshade demo: 320x240 RGB565 (big-endian, as sent to an SPI panel), %ld frames per "
           "viewport, error of the last frame against the per-pixel double reference\n", frames);
    printf("%-26s %-13s %6s %8s %9s %5s %7s %7s\n", "mesh", "method", "tris", "covered", "ms/frame",
           "max", "mean", "PSNR");
    int rc = 0;
    for (int p = 0; p < 4 && rc == 0; p++) {
        const demo_panel *d = &panels[p];
        char err[512] = "";
        qsim_mesh mesh;
        memset(&mesh, 0, sizeof mesh);
        const char *name = d->mesh;
        if (qsim_mesh_from_spec(d->mesh, &mesh, err, sizeof err) != 0) {
            qsim_mesh_free(&mesh);
            name = d->fallback; /* assimp-testmodels missing: say so and go on */
            fprintf(stderr, "demo: %s (using %s)\n", err, name);
            if (qsim_mesh_from_spec(name, &mesh, err, sizeof err) != 0) {
                fprintf(stderr, "demo: %s\n", err);
                qsim_panel_free(&glass);
                return 1;
            }
        }
        qsim_scene sc;
        render_ctx r;
        memset(&r, 0, sizeof r);
        double *times = calloc((size_t)frames, sizeof *times);
        r.sc = &sc, r.mesh = &mesh.m, r.method = d->method, r.fmt = QS_FMT_RGB565_BE;
        r.w = PW, r.h = PH, r.band = PH, r.bpp = 2;
        r.frame = calloc((size_t)PW * PH, 2);
        r.zbuf = calloc((size_t)PW * PH, sizeof *r.zbuf);
        r.writes = calloc((size_t)PW * PH, 1);
        r.scratch_bytes = (size_t)mesh.m.n_vert * QS_SCENE_VTX_BYTES;
        r.scratch = malloc(r.scratch_bytes);
        qs_scene_stats st;
        qsim_metrics m;
        long cov_diff = 0, covered = 0;
        qs_fb view;
        if (!times || !r.frame || !r.zbuf || !r.writes || !r.scratch ||
            /* 0.8 of the bounding radius: the camera a little closer than "all of it in view" */
            qsim_scene_for_mesh(&sc, PW, PH, 0.8 * mesh.radius, d->spin_deg, d->tilt_deg, d->shininess,
                                err, sizeof err) != 0) {
            fprintf(stderr, "demo: %s: %s\n", name, err[0] ? err : "out of memory");
            rc = 1;
        }
        for (int k = 0; k < 3; k++) sc.mat.rgb[k] = d->rgb[k];
        for (long k = 0; rc == 0 && k < frames; k++)
            if (render_frame(&r, (uint32_t)k, false, &times[k], &st) != QS_OK) rc = 1;
        if (rc == 0 && (render_frame(&r, (uint32_t)(frames - 1), true, NULL, &st) != QS_OK ||
                        qs_fb_init(&view, r.frame, (size_t)PW * PH * 2, r.fmt, PW, PH, 0, PH, 0) != QS_OK ||
                        render_metrics(&r, (uint32_t)(frames - 1), &view, NULL, QSIM_REF_TRUTH,
                                       &cov_diff, &m) != 0))
            rc = 1;
        /* the viewport on the panel: the last frame, streamed in 16-row bands of its own
         * 160x120 frame (the scratch still holds that frame's prepared vertices) */
        int ox = (p % 2) * PW, oy = (p / 2) * PH;
        demo_band db;
        db.r = &r;
        qs_xform mv;
        if (rc == 0 && qsim_scene_xform(&sc, (uint32_t)(frames - 1), &mv) != 0) rc = 1;
        if (rc == 0) {
            qsim_scene_params(&sc, &mv, d->method, &db.sp);
            qs_panel_rect area = {(uint16_t)ox, (uint16_t)oy, PW, PH};
            qs_panel_bands bands = {{band_buf[0], band_buf[1]}, sizeof band_buf[0], BAND, QS_PANEL_BANDS_AREA, false};
            if (qs_panel_stream(&lcd, &area, &bands, demo_band_cb, &db) != QS_OK) rc = 1;
        }
        if (rc == 0) {
            for (size_t i = 0; i < (size_t)PW * PH; i++) covered += r.writes[i] != 0;
            qsort(times, (size_t)frames, sizeof *times, cmp_double);
            const char *base = strrchr(name, '/') ? strrchr(name, '/') + 1 : name;
            printf("%-26s %-13s %6u %8ld %9.3f %5d %7.3f %7.2f\n", base, qs_method_name(d->method),
                   (unsigned)mesh.m.n_tri, covered, times[frames / 2] * 1e3, m.covered.max_abs,
                   m.covered.mean_abs, m.covered.psnr_db);
            for (int y = 0; y < PH; y++)
                memcpy(panel_px + ((size_t)(oy + y) * 320 + (size_t)ox) * 2, r.frame + (size_t)y * PW * 2,
                       (size_t)PW * 2);
        } else {
            fprintf(stderr, "demo: %s: rendering failed\n", name);
        }
        free(times), free(r.frame), free(r.zbuf), free(r.writes), free(r.scratch);
        qsim_mesh_free(&mesh);
    }
    (void)qs_panel_backlight(&lcd, true);
    qsim_panel_finish(&glass);
    if (rc == 0) {
        /* the glass must show exactly what the framebuffer holds */
        static uint16_t seen[320 * 240];
        qsim_panel_view565(&glass, QS_PANEL_ROT_90, seen);
        long diff = 0;
        for (size_t i = 0; i < 320u * 240u; i++) diff += seen[i] != (uint16_t)(panel_px[2 * i] << 8 | panel_px[2 * i + 1]);
        uint32_t bytes = lcd.stats.bytes - st0.bytes, writes = lcd.stats.writes - st0.writes;
        printf("panel: ili9341:240x320 rotated 90, driver -> hal/sim (62.5 MHz, 2 x %d-row async bands, %zu B "
               "each) -> simulated ILI9341: %u bytes, %u HAL writes (%llu spidev transfers), %.2f ms on the "
               "link; %u protocol errors; glass %s the framebuffer (%ld px differ)\n",
               BAND, sizeof band_buf[0], (unsigned)bytes, (unsigned)writes,
               (unsigned long long)(hal.chunks - chunks0), (double)(hal.now_ns - t0_ns) * 1e-6,
               (unsigned)glass.n_errors, diff ? "DIFFERS FROM" : "equals", diff);
        if (glass.n_errors) qsim_panel_print_errors(&glass, stderr, 10);
        if (diff || glass.n_errors || hal.misuse) rc = 1;
    }
    char err[256];
    if (rc == 0 && qsim_panel_write_image(&glass, QS_PANEL_ROT_90, out, err, sizeof err) != 0) {
        fprintf(stderr, "demo: %s\n", err);
        rc = 1;
    }
    if (rc == 0) printf("wrote %s\n", out);
    qsim_panel_free(&glass);
    return rc;
}

/* ---- --candump: replay a can-utils candump log into the simulated node (sim/candump.h) ---- */
static int cmd_candump(int argc, char **argv)
{
    const char *log = NULL, *out = NULL;
    long node = 0;
    bool verbose = false;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--node") && i + 1 < argc && parse_long(argv[i + 1], 1, 127, &node)) i++;
        else if (!strcmp(argv[i], "--verbose")) verbose = true;
        else if (argv[i][0] != '-' && !log) log = argv[i];
        else {
            fprintf(stderr, "qshade-sim --candump: unexpected argument '%s' (--node wants 1..127)\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (!log) { usage(stderr); return 2; }
    char err[512];
    qsim_can_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.node_id = (uint8_t)node;
    qsim_can_node *n = calloc(1, sizeof *n);
    qsim_candump_stats st;
    if (!n || qsim_candump_replay(log, &cfg, n, &st, stderr, verbose ? stdout : NULL, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-sim: %s\n", n ? err : "out of memory");
        free(n);
        return 1;
    }
    const qs_proto_stats *ps = &n->node.proto.stats;
    printf("candump: %llu lines, %llu frames (%llu to node %u, %llu other, %llu error frames)\n",
           (unsigned long long)st.lines, (unsigned long long)st.frames, (unsigned long long)st.node_frames, st.node_id,
           (unsigned long long)st.other_frames, (unsigned long long)st.error_frames);
    printf("node: %u messages applied, %u refused, %u transport errors, %u presents, %u triangles, %ux%u\n",
           (unsigned)ps->msgs_ok, (unsigned)ps->msgs_bad, (unsigned)ps->transport_errors, (unsigned)ps->frames,
           (unsigned)n->ex.tris_drawn, n->ex.fb.width_px, n->ex.fb.height_px);
    if (st.errors)
        printf("node: %llu ERROR replies, on stderr by log line (the first: %s:%llu)\n", (unsigned long long)st.errors,
               log, (unsigned long long)st.first_error_line);
    if (st.lost_replies)
        printf("node: %llu reply records lost in its full reply buffer (on stderr)\n", (unsigned long long)st.lost_replies);
    int rc = 0;
    if (!out) {
        /* nothing to write: a log without PRESENT is fine to decode */
    } else if (!n->shown_count) {
        /* the executor's buffer is not what a panel showed: never write it */
        fprintf(stderr, "qshade-sim: %s: no frame was presented (no PRESENT the node applied): %s not written\n", log, out);
        rc = 1;
    } else if (qsim_image_write_fb(out, &n->shown_fb, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-sim: %s\n", err);
        rc = 1;
    } else {
        printf("wrote %s (the frame presented by %s:%llu, %ux%u)\n", out, log, (unsigned long long)st.present_line,
               n->shown_fb.width_px, n->shown_fb.height_px);
    }
    qsim_can_node_free(n);
    free(n);
    return rc;
}

int main(int argc, char **argv)
{
    if (qsim_cli_version(argc, argv, "qshade-sim")) return 0;
    if (argc >= 2 && !strcmp(argv[1], "--candump")) return cmd_candump(argc - 2, argv + 2);
    if (argc >= 2 && !strcmp(argv[1], "demo")) return cmd_demo(argc - 2, argv + 2);
    if (argc >= 2 && !strcmp(argv[1], "run")) return cmd_run(argc - 2, argv + 2);
    if (argc >= 2 && !strcmp(argv[1], "render")) return cmd_render(argc - 2, argv + 2);
    if (argc >= 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        usage(stdout);
        return 0;
    }
    usage(stderr);
    return 2;
}
