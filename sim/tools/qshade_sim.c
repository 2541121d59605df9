/* SPDX-License-Identifier: MIT */
/* qshade-sim: host front end. `run` renders a text script (.qss) through the firmware
 * executor, optionally with the double reference, and reports error metrics. `render` renders
 * a mesh or a named 3-D scene through the firmware pipeline (qs_scene_prepare/qs_scene_draw),
 * full frame or in bands, times it, and compares with the double reference (sim/ref_scene).
 * `demo` streams four viewports through the ILI9341 driver, hal/sim and the simulated panel.
 * `profile` runs auto over a product's scenes and writes the qshade_config.h of the methods
 * and switches those scenes use (sim/profile.h). */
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
#include "profile.h"
#include "qshade/exec.h"
#include "qshade/panel.h"
#include "qshade/scene.h"
#include "qshade_hal_sim.h"
#include "ref.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "script.h"

#define MAX_FRAME_BYTES ((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * 3u)

static void usage_run(FILE *f)
{
    fprintf(f, "usage: qshade-sim run SCRIPT.qss [-o OUT.png|OUT.ppm] [--method M] [--ref] [--specular NAME]\n"
               "                  [--writes W.pgm] [--metrics] [--max-error E] [method options]\n"
               "  renders a text script (sim/script.h) through the firmware executor; errors as\n"
               "  SCRIPT.qss:LINE: why\n"
               "  --method M     override the script's methods (");
    char names[512];
    fprintf(f, "%s)\n", qsim_cli_method_names(names, sizeof names));
    fprintf(f, "  --ref          render with the double-precision reference instead\n"
               "  --writes W.pgm how many times the firmware wrote each pixel (.pgm or .png)\n"
               "  --metrics      error against the reference: per-pixel truth and same-model\n"
               "  --specular NAME  the specular term (%s)\n",
            qsim_cli_specular_names(names, sizeof names));
}

static void usage_method_opts(FILE *f)
{
    fprintf(f, "  --max-error E  auto's error budget in 1/255 (0 < E <= 255, e.g. 1.5; default 2)\n"
               "  method options (qs_shade_opts): --segments K (phong-segments: 0 = adaptive rule,\n"
               "               1..5 = fixed 2^K px), --bisect-tol T (phong-bisect: relative length error,\n"
               "               e.g. 6.1e-5), --slerp-restart N (phong-slerp: exact restart every N px)\n");
}

static void usage_render(FILE *f)
{
    fprintf(f, "usage: qshade-sim render --mesh FILE|sphere:32:32|torus|cube | --scene sphere-bench\n"
               "                  [--method M] [--size WxH] [--format rgb565|rgb565be|rgb888|gray8]\n"
               "                  [--frames N] [--spin DEG] [--tilt DEG] [--shininess N]\n"
               "                  [--band ROWS] [--specular NAME] [-o OUT.png|OUT.ppm] [--metrics]\n"
               "                  [--max-error E] [method options]\n"
               "  renders a mesh (a file assimp reads, a .qsm blob or a generator) or a named scene\n"
               "  through the firmware's 3-D pipeline; frame k: mv = T(0, 0, -d) Rx(tilt) Ry(k spin)\n"
               "  defaults: gouraud-incr, 320x240, rgb888, 1 frame (sphere-bench: 200), spin 0.703125\n"
               "  deg/frame, tilt 20 deg, shininess 32, one full-frame band; -o writes the last frame;\n"
               "  --frames N prints the median time per frame and pixels per second\n");
}

static void usage_demo(FILE *f)
{
    fprintf(f, "usage: qshade-sim demo [-o OUT.png|OUT.ppm] [--frames N]\n"
               "  four meshes on a simulated 320x240 ILI9341 through the panel driver (default\n"
               "  build/demo.png, 16 frames per viewport)\n");
}

static void usage_candump(FILE *f)
{
    fprintf(f, "usage: qshade-sim --candump FILE.log [-o OUT.png|OUT.ppm] [--node N] [--verbose]\n"
               "  replays a candump log (candump -L, or candump's plain output) into a simulated node\n"
               "  (docs/protocol.md, section 7); --node N (1..127, default: the first request's node);\n"
               "  -o writes the last frame the node presented (none presented: exit 1); what the\n"
               "  node refused goes to stderr as FILE.log:LINE: why; --verbose decodes every message\n");
}

static void usage_profile(FILE *f)
{
    fprintf(f, "usage: qshade-sim profile --mesh SPEC [--mesh SPEC ...] [--material KA,KD,KS,N[,R,G,B]] ...\n"
               "                  [--specular NAME] [--light X,Y,Z[:HALF:N]] [--view TILT,YAW[:HALF:N]]\n"
               "                  [--spin TILT:STEP:N] [--format F] [--dither off|on|both] [--size WxH]\n"
               "                  [--panel NAME] [--fit F] [--max-error E] [-o qshade_config.h]\n"
               "                  [--checksums FILE]\n"
               "  renders every combination of the meshes, materials, specular terms, lights, views and\n"
               "  formats with auto through the firmware's 3-D pipeline, collects the methods auto draws\n"
               "  with, renders it all again with auto deciding as a build of only those methods would\n"
               "  (qs_shade_opts.auto_methods: candidates, safe method, gate) and adds methods until the\n"
               "  frames are byte for byte the same; writes that build's qshade_config.h (to stdout\n"
               "  without -o; the summary then goes to stderr)\n");
    qsim_profile_usage(f);
    fprintf(f, "  --checksums FILE     one line per frame: its number, the FNV-1a 64 of its pixels and\n"
               "                       z-buffer, and its sample (tests/profile/ compares a build's)\n");
}

static void usage(FILE *f)
{
    usage_run(f);
    usage_render(f);
    usage_method_opts(f);
    usage_demo(f);
    usage_profile(f);
    usage_candump(f);
    fprintf(f, "  TOOL COMMAND --help: that command's usage\n");
    qsim_cli_exit_help(f, "runtime error: unreadable or bad file, refused command, no frame presented");
}

static void usage_run_all(FILE *f)
{
    usage_run(f);
    usage_method_opts(f);
    qsim_cli_exit_help(f, "runtime error: unreadable script, a command the executor refused, unwritable output");
}
static void usage_render_all(FILE *f)
{
    usage_render(f);
    usage_method_opts(f);
    qsim_cli_exit_help(f, "runtime error: the mesh not loaded, a firmware error, unwritable output");
}
static void usage_demo_all(FILE *f)
{
    usage_demo(f);
    qsim_cli_exit_help(f, "runtime error: the panel, a render or the output failed");
}
static void usage_profile_all(FILE *f)
{
    usage_profile(f);
    qsim_cli_exit_help(f, "runtime error: a mesh not loaded, a firmware error, an unwritable output");
}
static void usage_candump_all(FILE *f)
{
    usage_candump(f);
    qsim_cli_exit_help(f, "runtime error: unreadable or malformed log, no frame for the node, none presented (-o)");
}

/* options of the commands (long-only ones from QSIM_OPT_LONG) */
enum {
    O_METHOD = QSIM_OPT_LONG, O_WRITES, O_MAX_ERROR, O_SEGMENTS, O_BISECT_TOL, O_SLERP_RESTART, O_SPECULAR,
    O_REF, O_METRICS, O_MESH, O_SCENE, O_SIZE, O_FORMAT, O_FRAMES, O_SPIN, O_TILT, O_SHININESS, O_BAND,
    O_NODE, O_VERBOSE, O_CHECKSUMS
};
#define METHOD_OPTIONS                                                                                     \
    {"max-error", required_argument, NULL, O_MAX_ERROR}, {"segments", required_argument, NULL, O_SEGMENTS}, \
        {"bisect-tol", required_argument, NULL, O_BISECT_TOL},                                              \
        {"slerp-restart", required_argument, NULL, O_SLERP_RESTART}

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
static bool parse_max_error(qsim_cli *c)
{
    double e;
    if (!qsim_cli_double(c, &e)) return false;
    if (!(e > 0.0) || e > 255.0) {
        qsim_cli_bad_value(c, "want 0 < E <= 255 (1/255 units)");
        return false;
    }
    sim_opts.max_error_q8 = (uint32_t)lround(e * 256.0);
    return true;
}
/* --segments K, --bisect-tol T, --slerp-restart N (run and render): the other qs_shade_opts
 * fields, from option o's value; false after reporting a bad one. */
static bool parse_method_opt(qsim_cli *c, int o)
{
    long k;
    double t;
    switch (o) {
    case O_SEGMENTS:
        if (!qsim_parse_long(c->arg, 10, 0, 5, &k)) {
            qsim_cli_bad_value(c, "want 0 (adaptive) .. 5");
            return false;
        }
        sim_opts.segments_log2 = (uint8_t)k;
        return true;
    case O_BISECT_TOL:
        if (!qsim_cli_double(c, &t)) return false;
        if (!(t > 0.0) || t >= 2.0) {
            qsim_cli_bad_value(c, "want 0 < T < 2 (relative, e.g. 6.1e-5)");
            return false;
        }
        double q = t * 1073741824.0;
        sim_opts.bisect_tol_q30 = q < 1.0 ? 1u : (uint32_t)lround(q);
        return true;
    default: /* O_SLERP_RESTART */
        if (!qsim_parse_long(c->arg, 10, 1, 65535, &k)) {
            qsim_cli_bad_value(c, "want 1 .. 65535 px");
            return false;
        }
        sim_opts.slerp_restart_px = (uint16_t)k;
        return true;
    }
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
    static const struct option longopts[] = {
        {"method", required_argument, NULL, O_METHOD}, {"writes", required_argument, NULL, O_WRITES},
        {"specular", required_argument, NULL, O_SPECULAR}, {"ref", no_argument, NULL, O_REF},
        {"metrics", no_argument, NULL, O_METRICS}, METHOD_OPTIONS, QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-sim", "run", usage_run_all, "o:", longopts);
    const char *script = NULL, *out = NULL, *writes_path = NULL;
    bool use_ref = false, metrics = false, have_method = false;
    qs_method m = QS_METHOD_GOURAUD_INCR;
    static qs_spec_method sm;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case 'o':
            if (!qsim_cli_image_out(&cl, cl.name, cl.arg, false)) return cl.status;
            out = cl.arg;
            break;
        case O_METHOD:
            if (!qsim_cli_method(&cl, &m)) return cl.status;
            have_method = true;
            break;
        case O_WRITES:
            if (!qsim_cli_image_out(&cl, cl.name, cl.arg, true)) return cl.status;
            writes_path = cl.arg;
            break;
        case O_SPECULAR:
            if (!qsim_cli_specular(&cl, &sm)) return cl.status;
            run_spec = &sm;
            break;
        case O_MAX_ERROR:
            if (!parse_max_error(&cl)) return cl.status;
            break;
        case O_SEGMENTS: case O_BISECT_TOL: case O_SLERP_RESTART:
            if (!parse_method_opt(&cl, o)) return cl.status;
            break;
        case O_REF: use_ref = true; break;
        case O_METRICS: metrics = true; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
    }
    if (optind < argc) script = argv[optind++];
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s' (one script)", argv[optind]);
    if (!script) return qsim_cli_usage_error(&cl, "missing the script to run (SCRIPT.qss)");
    char err[512];
    qsim_script s = {0};
    if (qsim_script_load(script, &s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    if (have_method) {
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

static int cmd_render(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"mesh", required_argument, NULL, O_MESH}, {"scene", required_argument, NULL, O_SCENE},
        {"method", required_argument, NULL, O_METHOD}, {"size", required_argument, NULL, O_SIZE},
        {"format", required_argument, NULL, O_FORMAT}, {"frames", required_argument, NULL, O_FRAMES},
        {"spin", required_argument, NULL, O_SPIN}, {"tilt", required_argument, NULL, O_TILT},
        {"shininess", required_argument, NULL, O_SHININESS}, {"band", required_argument, NULL, O_BAND},
        {"specular", required_argument, NULL, O_SPECULAR}, {"metrics", no_argument, NULL, O_METRICS},
        METHOD_OPTIONS, QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-sim", "render", usage_render_all, "o:", longopts);
    const char *mesh_spec = NULL, *scene = NULL, *out = NULL, *band_s = NULL;
    bool metrics = false, have_spec = false, scene_opts = false, have_size = false, have_frames = false;
    qs_method method = QS_METHOD_GOURAUD_INCR;
    qs_format fmt = QS_FMT_RGB888;
    qs_spec_method spec_m = QS_SPEC_EXACT;
    int w = QSIM_SPHERE_BENCH_W, h = QSIM_SPHERE_BENCH_H;
    double spin = 360.0 / 512.0, tilt = 20.0;
    long shin = 32, frames = 0, band = 0;
    static const char *const scenes[] = {"sphere-bench"};
    int scene_i;
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return c.status;
        case O_MESH: mesh_spec = c.arg; break;
        case O_SCENE: ok = qsim_cli_pick(&c, "scene", scenes, 1, &scene_i), scene = c.arg; break;
        case 'o': ok = qsim_cli_image_out(&c, c.name, c.arg, false), out = c.arg; break;
        case O_METHOD: ok = qsim_cli_method(&c, &method); break;
        case O_SIZE: ok = qsim_cli_size(&c, 1, QS_FB_MAX_DIM, &w, &h), have_size = true; break;
        case O_FORMAT: ok = qsim_cli_format(&c, 0xFu, &fmt); break;
        case O_FRAMES: ok = qsim_cli_long(&c, 10, 1, 1000000, &frames), have_frames = true; break;
        case O_SPIN: ok = qsim_cli_double(&c, &spin), scene_opts = true; break;
        case O_TILT: ok = qsim_cli_double(&c, &tilt), scene_opts = true; break;
        case O_SHININESS: ok = qsim_cli_long(&c, 10, 1, QS_SHININESS_MAX, &shin), scene_opts = true; break;
        case O_BAND: band_s = c.arg; break; /* checked against the height below */
        case O_SPECULAR: ok = qsim_cli_specular(&c, &spec_m), have_spec = true; break;
        case O_METRICS: metrics = true; break;
        case O_MAX_ERROR: ok = parse_max_error(&c); break;
        case O_SEGMENTS: case O_BISECT_TOL: case O_SLERP_RESTART: ok = parse_method_opt(&c, o); break;
        default: return qsim_cli_usage_error(&c, "option '%s' not handled", c.name);
        }
        if (!ok) return c.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&c, "unexpected argument '%s'", argv[optind]);
    if (!mesh_spec == !scene) return qsim_cli_usage_error(&c, "give exactly one of --mesh and --scene");
    if (scene && scene_opts)
        return qsim_cli_usage_error(&c, "--spin, --tilt and --shininess apply to --mesh (a scene is fixed)");
    if (scene && have_size && (w != QSIM_SPHERE_BENCH_W || h != QSIM_SPHERE_BENCH_H))
        return qsim_cli_usage_error(&c, "scene %s is %dx%d (--size cannot change it)", scene, QSIM_SPHERE_BENCH_W,
                                    QSIM_SPHERE_BENCH_H);
    band = h;
    if (band_s && !qsim_parse_long(band_s, 10, 1, h, &band))
        return qsim_cli_bad(&c, "--band", band_s, "want rows in 1..%d (the frame height)", h);

    char err[512] = "";
    qsim_mesh mesh;
    qsim_scene sc;
    memset(&mesh, 0, sizeof mesh);
    const char *what;
    if (scene) {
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
    if (have_spec) {
        qs_err se = qs_specular_setup(&spec, spec_m, sc.mat.n, spec_lut, 256);
        if (se != QS_OK) {
            fprintf(stderr, "qshade-sim render: --specular '%s': setup for n = %u failed (%s)\n",
                    qs_specular_name(spec_m), (unsigned)sc.mat.n, qs_err_name(se));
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
    if (have_frames) {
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
    static const struct option longopts[] = {{"frames", required_argument, NULL, O_FRAMES}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-sim", "demo", usage_demo_all, "o:", longopts);
    const char *out = "build/demo.png";
    long frames = 16;
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return c.status;
        case 'o': ok = qsim_cli_image_out(&c, c.name, c.arg, false), out = c.arg; break;
        case O_FRAMES: ok = qsim_cli_long(&c, 10, 1, 100000, &frames); break;
        default: return qsim_cli_usage_error(&c, "option '%s' not handled", c.name);
        }
        if (!ok) return c.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&c, "unexpected argument '%s'", argv[optind]);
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
    static const struct option longopts[] = {{"node", required_argument, NULL, O_NODE},
                                             {"verbose", no_argument, NULL, O_VERBOSE}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-sim", "--candump", usage_candump_all, "o:", longopts);
    const char *log = NULL, *out = NULL;
    long node = 0;
    bool verbose = false;
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return c.status;
        case 'o': ok = qsim_cli_image_out(&c, c.name, c.arg, false), out = c.arg; break;
        case O_NODE: ok = qsim_cli_long(&c, 10, 1, 127, &node); break;
        case O_VERBOSE: verbose = true; break;
        default: return qsim_cli_usage_error(&c, "option '%s' not handled", c.name);
        }
        if (!ok) return c.status;
    }
    if (optind < argc) log = argv[optind++];
    if (optind < argc) return qsim_cli_usage_error(&c, "unexpected argument '%s' (one log)", argv[optind]);
    if (!log) return qsim_cli_usage_error(&c, "missing the log to replay (FILE.log)");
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

/* ---- profile: the methods and switches a product's scenes use (sim/profile.h) -------------- */

/* frames of a and b that differ, plus the methods whose counts differ */
static size_t profile_diff(const uint64_t *a, const uint64_t *b, size_t n, const uint32_t *pa, const uint32_t *pb)
{
    size_t d = 0;
    for (size_t i = 0; i < n; i++) d += a[i] != b[i];
    for (int m = 0; m < QSIM_PROFILE_PICKS; m++) d += pa[m] != pb[m];
    return d;
}

/* the config's name of method m: "GOURAUD_INCR" for "gouraud-incr" */
static void profile_cfg_name(qs_method m, char *buf, size_t cap)
{
    const char *n = qs_method_name(m);
    size_t i = 0;
    for (; n[i] && i + 1 < cap; i++) buf[i] = n[i] == '-' ? '_' : (char)(n[i] >= 'a' && n[i] <= 'z' ? n[i] - 32 : n[i]);
    buf[i] = '\0';
}

static int profile_write(FILE *o, const qsim_profile *p, int argc, char **argv, uint32_t set, const uint32_t *picks,
                         size_t frames, unsigned rounds)
{
    fprintf(o, "/* SPDX-License-Identifier: MIT */\n/* qshade_config.h of a product, written by `qshade-sim profile` from:\n *  ");
    for (int i = 0; i < argc; i++) {
        fputc(' ', o);
        for (const char *q = argv[i]; *q; q++)
            if (!(q[0] == '*' && q[1] == '/') && *q != '\n') fputc(*q, o); /* nothing ends the comment */
    }
    uint64_t tris = 0;
    for (int m = 0; m < QSIM_PROFILE_PICKS; m++) tris += picks[m];
    fprintf(o, "\n * auto at max_error_q8 %u over %zu frames (%llu triangles): the methods it drew with, and\n"
               " * those it weighs them against; with these only, auto draws the same pixels (checked by\n"
               " * rendering every frame both ways, %u round%s). Every method not listed is off. */\n",
            (unsigned)(p->max_error_q8 ? p->max_error_q8 : 512u), frames, (unsigned long long)tris, rounds,
            rounds == 1 ? "" : "s");
    fprintf(o, "#ifndef QSHADE_PRODUCT_CONFIG_H\n#define QSHADE_PRODUCT_CONFIG_H\n#define QS_CFG_METHOD_DEFAULT 0\n");
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!(set >> m & 1u)) continue;
        char name[32];
        profile_cfg_name((qs_method)m, name, sizeof name);
        if (m == QS_METHOD_AUTO)
            fprintf(o, "#define QS_CFG_METHOD_%s 1 /* the scenes' method */\n", name);
        else if (picks[m])
            fprintf(o, "#define QS_CFG_METHOD_%s 1 /* drew %u triangles */\n", name, (unsigned)picks[m]);
        else if (m == QS_METHOD_GOURAUD_INCR && (picks[QS_METHOD_FLAT] || picks[QSIM_PROFILE_PICKS - 1]))
            fprintf(o, "#define QS_CFG_METHOD_%s 1 /* its bound makes flat's and the diffuse-only variant's */\n", name);
        else
            fprintf(o, "#define QS_CFG_METHOD_%s 1 /* drew none: auto's choice or gate differs without it */\n", name);
    }
    if (picks[QSIM_PROFILE_PICKS - 1])
        fprintf(o, "/* auto's diffuse-only gouraud-incr drew %u triangles */\n", (unsigned)picks[QSIM_PROFILE_PICKS - 1]);
    bool f888 = false, f565 = false, fgray = false, spec_used = false;
    for (int i = 0; i < p->n_fmt; i++) {
        f888 |= p->fmt[i] == QS_FMT_RGB888, fgray |= p->fmt[i] == QS_FMT_GRAY8;
        f565 |= p->fmt[i] == QS_FMT_RGB565_LE || p->fmt[i] == QS_FMT_RGB565_BE;
    }
    fprintf(o, "#define QS_CFG_FB_RGB888 %d\n#define QS_CFG_FB_RGB565 %d\n#define QS_CFG_FB_GRAY8 %d\n", f888, f565, fgray);
    fprintf(o, "#define QS_CFG_FB_DITHER %d\n", p->dither != QSIM_DITHER_OFF);
    fprintf(o, "#define QS_CFG_SHADE_ZBUF 1 /* the scenes are depth-tested */\n#define QS_CFG_SHADE_WRITE_COUNT 0\n");
    fprintf(o, "#define QS_CFG_SCENE_DEPTH_FREE 0 /* every draw has its z-buffer */\n");
    /* the specular families of the terms given; auto bounds an approximation's error with
     * qs_specular_bound (the choose table) wherever ks != 0 */
    static const struct { const char *sw; unsigned kinds; } fam[] = {
        {"EXACT", 1u << QS_SPEC_EXACT}, {"LUT", 1u << QS_SPEC_LUT},
        {"COSK", 0xFFu << QS_SPEC_COSK1_LIN}, {"SCHLICK", 1u << QS_SPEC_SCHLICK},
        {"SCHLICK_MOD", 1u << QS_SPEC_SCHLICK_MOD}, {"POLY", 0xFu << QS_SPEC_POLY2}};
    unsigned kinds = 0;
    for (int i = 0; i < p->n_spec; i++) kinds |= 1u << p->spec[i];
    for (int i = 0; i < p->n_mat; i++) spec_used |= p->n_spec && p->mat[i].ks != 0;
    for (size_t i = 0; i < sizeof fam / sizeof fam[0]; i++)
        fprintf(o, "#define QS_CFG_SPECULAR_%s %d\n", fam[i].sw, (kinds & fam[i].kinds) != 0);
    fprintf(o, "#define QS_CFG_SPECULAR_CHOOSE %d\n", spec_used);
    if (p->panel) {
        static const char *const ctrl[] = {"ST7789", "ILI9341", "GC9A01"};
        static const char *const low[] = {"st7789", "ili9341", "gc9a01"};
        for (int i = 0; i < 3; i++)
            fprintf(o, "#define QS_CFG_PANEL_%s %d\n", ctrl[i], p->panel->drv && !strcmp(p->panel->drv->name, low[i]));
    }
    fprintf(o, "#endif\n");
    return ferror(o) ? -1 : 0;
}

static int cmd_profile(int argc, char **argv)
{
    static const struct option longopts[] = {QSIM_PROFILE_OPTIONS, {"checksums", required_argument, NULL, O_CHECKSUMS},
                                             QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-sim", "profile", usage_profile_all, "o:", longopts);
    static qsim_profile p;
    qsim_profile_init(&p);
    const char *out = NULL, *sums_path = NULL;
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        if (o == QSIM_CLI_STOP) return c.status;
        if (o >= QSIM_PROFILE_OPT0 && o < QSIM_PO_END) ok = qsim_profile_option(&p, &c, o);
        else if (o == 'o') out = c.arg;
        else if (o == O_CHECKSUMS) sums_path = c.arg;
        else return qsim_cli_usage_error(&c, "option '%s' not handled", c.name);
        if (!ok) return c.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&c, "unexpected argument '%s'", argv[optind]);
    if (!qsim_profile_finish(&p, &c)) {
        qsim_profile_free(&p);
        return c.status;
    }
    FILE *info = out ? stdout : stderr;
    const size_t n = qsim_profile_frames(&p);
    uint64_t *full = calloc(n, sizeof *full), *mine = calloc(n, sizeof *mine);
    uint32_t pf[QSIM_PROFILE_PICKS] = {0}, pm[QSIM_PROFILE_PICKS];
    char err[512] = "";
    int rc = 1;
    FILE *sf = NULL;
    if (!full || !mine) {
        fprintf(stderr, "qshade-sim profile: out of memory\n");
        goto done;
    }
    if (sums_path && !(sf = fopen(sums_path, "w"))) {
        fprintf(stderr, "qshade-sim profile: %s: cannot write: %s\n", sums_path, strerror(errno));
        goto done;
    }
    /* every compiled-in method: this build's decisions, the ones to reproduce */
    uint32_t all = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (qs_method_available((qs_method)m)) all |= 1u << m;
    if (!(all >> QS_METHOD_AUTO & 1u)) {
        fprintf(stderr, "qshade-sim profile: auto is not compiled in\n");
        goto done;
    }
    if (qsim_profile_render(&p, 0, pf, full, sf, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-sim profile: %s\n", err);
        goto done;
    }
    if (sf && fclose(sf) != 0) {
        sf = NULL;
        fprintf(stderr, "qshade-sim profile: %s: write failed\n", sums_path);
        goto done;
    }
    sf = NULL;
    /* what auto drew with, auto itself, and gouraud-incr where flat or the diffuse-only variant
     * was chosen (auto weighs both against gouraud-incr's bound, a candidate only when on) */
    uint32_t set = 1u << QS_METHOD_AUTO;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (pf[m]) set |= 1u << m;
    if (pf[QS_METHOD_FLAT] || pf[QSIM_PROFILE_PICKS - 1]) set |= 1u << QS_METHOD_GOURAUD_INCR;
    unsigned rounds = 0;
    for (;;) {
        memset(pm, 0, sizeof pm);
        rounds++;
        if (qsim_profile_render(&p, set, pm, mine, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-sim profile: %s\n", err);
            goto done;
        }
        size_t d = profile_diff(full, mine, n, pf, pm);
        if (!d) break;
        fprintf(info, "profile: with %u methods, %zu frames or counts differ; adding one\n",
                (unsigned)__builtin_popcount(set), d);
        /* the candidates' costs set auto's gate and its choice: add the method that brings the
         * decisions closest to this build's (the first of the best) */
        int best = -1;
        size_t best_d = d;
        for (int m = 0; m < QS_METHOD_COUNT && best_d; m++) {
            if ((set >> m & 1u) || !(all >> m & 1u)) continue;
            uint32_t trial[QSIM_PROFILE_PICKS] = {0};
            rounds++;
            if (qsim_profile_render(&p, set | 1u << m, trial, mine, NULL, err, sizeof err) != 0) {
                fprintf(stderr, "qshade-sim profile: %s\n", err);
                goto done;
            }
            size_t dm = profile_diff(full, mine, n, pf, trial);
            if (dm < best_d) best = m, best_d = dm;
        }
        set |= best >= 0 ? 1u << best : all; /* none helps alone: every method (the full build) */
    }
    FILE *o = out ? fopen(out, "w") : stdout;
    if (!o) {
        fprintf(stderr, "qshade-sim profile: %s: cannot write: %s\n", out, strerror(errno));
        goto done;
    }
    int we = profile_write(o, &p, argc, argv, set, pf, n, rounds);
    if ((out && fclose(o) != 0) || we != 0) {
        fprintf(stderr, "qshade-sim profile: %s: write failed\n", out ? out : "stdout");
        goto done;
    }
    fprintf(info, "profile: %zu frames, %dx%d; auto drew with:", n, p.w, p.h);
    for (int m = 0; m < QSIM_PROFILE_PICKS; m++)
        if (pf[m]) fprintf(info, " %s %u", m < QS_METHOD_COUNT ? qs_method_name((qs_method)m) : "diffuse-only", (unsigned)pf[m]);
    fprintf(info, "; the build:");
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (set >> m & 1u) fprintf(info, " %s", qs_method_name((qs_method)m));
    fprintf(info, " (%u rounds)%s%s\n", rounds, out ? "; wrote " : "", out ? out : "");
    rc = 0;
done:
    if (sf) fclose(sf);
    free(full), free(mine);
    qsim_profile_free(&p);
    return rc;
}

int main(int argc, char **argv)
{
    static const qsim_cli_cmd cmds[] = {{"run", cmd_run},        {"render", cmd_render},
                                        {"demo", cmd_demo},      {"profile", cmd_profile},
                                        {"--candump", cmd_candump}};
    return qsim_cli_dispatch(argc, argv, "qshade-sim", usage, cmds, sizeof cmds / sizeof cmds[0], NULL);
}
