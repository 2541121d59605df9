/* SPDX-License-Identifier: MIT */
/* qshade-trade - the speed/accuracy trade: measurements for `make bench` and the
 * generator of the auto method's table (`make auto-table`). Driven by sim/bench/bench.sh.
 *
 *   qshade-trade measure --out DIR [--quick]
 *       accuracy of every method row (every compiled-in method, auto at E = 1, 2, 4, 8) on
 *       every scene and format against the double reference, wall time (medians, rows
 *       interleaved frame by frame, ratio to gouraud-incr), auto's choices, crops of the
 *       highlight scenes: DIR/acc.tsv, DIR/wall.tsv, DIR/choice.tsv, DIR/crops/SCENE.png
 *   qshade-trade frame --scene S --format F [--frames N]
 *       every row once per frame in trade_row (callgrind --toggle-collect=trade_row
 *       --dump-after=trade_row: one dump per row), then covered pixels (not collected)
 *   qshade-trade tris [--frames N] [--img DIR] [-o FILE]
 *       sphere-bench frames 0..N-1 (default 2) after the vertex pass as text, for the peer
 *       renderer (sim/bench/peer_osmesa.c); --img: qshade's images of them. The report's
 *       peers come from DIR/peer.tsv (bench.sh's peer step)
 *   qshade-trade scenes [--quick]       the scene names, one per line
 *   qshade-trade autocost --method M --format F
 *       auto's cost probe: probe_small / probe_big (callgrind toggles), pixel counts printed
 *   qshade-trade autocost --decide --format F
 *       auto's decision alone on the same triangles: probe_decide (callgrind toggle)
 *   qshade-trade autotable --costs FILE --out auto_table.h [--samples N]
 *       measure every method's error on random triangles, bin it (qshade/introspect.h), write the table
 *   qshade-trade report --dir DIR --docs FILE --plots DIR [--arm FILE] [--quick]
 *       docs/tradeoffs.md and its plots (gnuplot) from the files above
 *       (--curve FILE: the "Cost curve" section from sim/bench/cost_curve.sh's curve.tsv)
 * Progress goes to stderr ("scene, method, percent"). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/scene.h"
#include "qshade/shade.h"
#include "qshade/specular.h"
#include "image.h"
#include "mesh.h"
#include "ref.h"
#include "ref_gouraud.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "qshade/introspect.h"
#include "cli.h"

#if defined(__GNUC__) && !defined(__clang__)
#define NOINL __attribute__((noinline, noipa))
#else
#define NOINL __attribute__((noinline))
#endif

/* ---- method rows ------------------------------------------------------------------------- */

typedef struct { qs_method m; uint32_t e_q8; char name[32]; } row_t;
#define MAX_ROWS 32
/* The highlight crops: tiles of CROP_W x CROP_H px, CROP_COLS per row, CROP_GAP px apart (measure
 * writes them, the report labels them). */
enum { CROP_W = 160, CROP_H = 120, CROP_COLS = 5, CROP_GAP = 4 };

static row_t rows[MAX_ROWS];
static int n_rows;

static void rows_init(void)
{
    n_rows = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (m == QS_METHOD_AUTO || !qs_method_available((qs_method)m)) continue;
        rows[n_rows].m = (qs_method)m, rows[n_rows].e_q8 = 0;
        snprintf(rows[n_rows].name, sizeof rows[0].name, "%s", qs_method_name((qs_method)m));
        n_rows++;
    }
    if (qs_method_available(QS_METHOD_AUTO))
        for (int e = 1; e <= 8; e *= 2) {
            rows[n_rows].m = QS_METHOD_AUTO, rows[n_rows].e_q8 = (uint32_t)e * 256u;
            snprintf(rows[n_rows].name, sizeof rows[0].name, "auto-e%d", e);
            n_rows++;
        }
}

static int row_of(const char *name)
{
    for (int r = 0; r < n_rows; r++)
        if (!strcmp(rows[r].name, name)) return r;
    return -1;
}

/* ---- scenes ------------------------------------------------------------------------------ */

typedef struct {
    const char *name, *spec; /* spec: a mesh for 3-D, a qsim_scene2d name for 2-D */
    bool two_d;
    unsigned n;              /* shininess (0: the scene's own) */
    double tilt;
    const char *what;
} scene_def;

#define MESH_DIR "/usr/share/assimp/models"
static const scene_def scene_defs[] = {
    {"sphere-bench", "sphere-bench", false, 0, 20, "the standard benchmark (UV sphere 32x32, 320x240, n = 32)"},
    {"sphere-n1", "sphere:16:16", false, 1, 20, "screen-filling UV sphere 16x16 (480 triangles), n = 1"},
    {"sphere-n10", "sphere:16:16", false, 10, 20, "the same, n = 10"},
    {"sphere-n100", "sphere:16:16", false, 100, 20, "the same, n = 100"},
    {"sphere-n1000", "sphere:16:16", false, 1000, 20, "the same, n = 1000"},
    {"tri-inside", "tri-inside", true, 32, 0, "one large triangle (about 24,000 px), highlight inside it, n = 32"},
    {"tri-edge", "tri-edge", true, 32, 0, "two large triangles, the highlight crossing their shared edge, n = 32"},
    {"slivers", "slivers", true, 32, 0, "106 slivers 3 px wide and 220 px tall, highlight along them, n = 32"},
    {"spider", MESH_DIR "/OBJ/spider.obj", false, 32, 20, "assimp-testmodels OBJ/spider.obj, n = 32"},
    {"suzanne", MESH_DIR "/BLEND/Suzanne_248.blend", false, 32, -90, "assimp-testmodels BLEND/Suzanne_248.blend, n = 32"},
};
#define N_SCENES (int)(sizeof scene_defs / sizeof scene_defs[0])
static bool scene_quick(int s) { return s == 0 || s == 5 || s == 6; }

typedef struct {
    const scene_def *def;
    qsim_scene sc;   /* 3-D */
    qsim_mesh mesh;
    qsim_scene2d s2; /* 2-D */
    int w, h;
    qs_format fmt;
    uint8_t *px, *wc;
    uint16_t *z;
    void *scratch;
    size_t scratch_bytes;
} scene_t;

static int scene_open(scene_t *s, const scene_def *d, qs_format fmt)
{
    char err[256] = "";
    memset(s, 0, sizeof *s);
    s->def = d, s->fmt = fmt;
    if (d->two_d) {
        if (qsim_scene2d_make(d->spec, d->n, &s->s2, err, sizeof err) != 0) goto fail;
        s->w = QSIM_SCENE2D_W, s->h = QSIM_SCENE2D_H;
    } else {
        if (!strcmp(d->spec, "sphere-bench")) {
            if (qsim_scene_sphere_bench(&s->sc, err, sizeof err) != 0 || qsim_scene_sphere_bench_mesh(&s->mesh) != 0)
                goto fail;
        } else if (qsim_mesh_from_spec(d->spec, &s->mesh, err, sizeof err) != 0 ||
                   qsim_scene_for_mesh(&s->sc, 320, 240, s->mesh.radius, 360.0 / 512.0, d->tilt, d->n ? d->n : 32, err,
                                       sizeof err) != 0)
            goto fail;
        s->w = s->sc.cam.width_px, s->h = s->sc.cam.height_px;
        s->scratch_bytes = (size_t)s->mesh.m.n_vert * QS_SCENE_VTX_BYTES;
        s->scratch = malloc(s->scratch_bytes);
    }
    size_t n = (size_t)s->w * (size_t)s->h;
    s->px = calloc(n, 3), s->wc = calloc(n, 1), s->z = calloc(n, 2);
    if (s->px && s->wc && s->z && (d->two_d || s->scratch)) return 0;
    snprintf(err, sizeof err, "out of memory");
fail:
    fprintf(stderr, "qshade-trade: %s: %s\n", d->name, err);
    qsim_mesh_free(&s->mesh);
    return -1;
}

static void scene_close(scene_t *s)
{
    free(s->px), free(s->wc), free(s->z), free(s->scratch);
    if (!s->def->two_d) qsim_mesh_free(&s->mesh);
}

static int scene_fb(const scene_t *s, qs_fb *fb, bool count)
{
    if (qs_fb_init(fb, s->px, (size_t)s->w * (size_t)s->h * 3, s->fmt, (uint16_t)s->w, (uint16_t)s->h, 0,
                   (uint16_t)s->h, 0) != QS_OK)
        return -1;
    fb->write_count = count ? s->wc : NULL;
    return 0;
}

/* One frame of row r (frame k for 3-D): clear, draw. */
static int scene_frame(const scene_t *s, int r, uint32_t k, bool count)
{
    qs_fb fb;
    qs_shade_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.max_error_q8 = rows[r].e_q8;
    qs_method m = rows[r].m;
    if (scene_fb(s, &fb, count) != 0) return -1;
    if (count) memset(s->wc, 0, (size_t)s->w * (size_t)s->h);
    (void)qs_fb_clear(&fb, 0, 0, 0);
    if (s->def->two_d) {
        qs_target tg = {&fb, NULL, &opts};
        for (int i = 0; i < s->s2.ntri; i++) {
            const qs_nvtx *t = s->s2.tri[i];
            qs_err e;
            if (qs_method_needs_normals(m)) { /* as qs_draw_ptri, with the options */
                qs_vtx v[3];
                for (int j = 0; j < 3; j++) {
                    v[j].p = t[j].p, v[j].depth_q8 = 0;
                    for (int c = 0; c < 3; c++)
                        v[j].n_q29[c] = (int32_t)t[j].n[c] * (1 << 15), v[j].rgb_q16[c] = (uint32_t)s->s2.mat.rgb[c] << 16;
                }
                e = qs_draw_vtx(&tg, m, &s->s2.light, &s->s2.mat, v);
            } else
                e = qs_draw_ptri(&fb, m, &s->s2.light, &s->s2.mat, t);
            if (e != QS_OK) return -1;
        }
        return 0;
    }
    qs_xform mv;
    qs_scene_params sp;
    if (qsim_scene_xform(&s->sc, k, &mv) != 0) return -1;
    qsim_scene_params(&s->sc, &mv, m, &sp);
    if (qs_scene_prepare(&sp, &s->mesh.m, s->scratch, s->scratch_bytes) != QS_OK) return -1;
    qs_target tg = {&fb, s->sc.zbuf ? s->z : NULL, &opts};
    if (tg.zbuf) qs_zbuf_clear(tg.zbuf, (size_t)s->w * (size_t)s->h);
    return qs_scene_draw(&tg, &sp, &s->mesh.m, s->scratch, s->scratch_bytes, NULL) == QS_OK ? 0 : -1;
}

/* The double reference of frame k, quantized into the scene's format, read back as RGB8;
 * cover gets the reference coverage (1 = covered). */
static int scene_ref(const scene_t *s, uint32_t k, uint8_t *rgb, uint8_t *cover, double *dbl)
{
    qsim_ref_image img;
    char err[256];
    if (s->def->two_d) {
        if (qsim_ref_image_alloc(&img, s->w, s->h, s->fmt, false) != 0) return -1;
        if (qsim_ref_ptri_truth(&img, &s->s2.light, &s->s2.mat, (const qs_nvtx(*)[3])s->s2.tri, s->s2.ntri) != 0) {
            qsim_ref_free(&img);
            return -1;
        }
    } else {
        qs_xform mv;
        qs_scene_params sp;
        if (qsim_scene_xform(&s->sc, k, &mv) != 0) return -1;
        qsim_scene_params(&s->sc, &mv, QS_METHOD_PHONG, &sp);
        if (qsim_ref_scene_render(&img, &sp, &s->mesh.m, s->sc.zbuf, s->fmt, QSIM_REF_TRUTH, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-trade: reference: %s\n", err);
            return -1;
        }
    }
    size_t n = (size_t)s->w * (size_t)s->h;
    uint8_t *buf = malloc(n * 3);
    qs_fb rfb;
    int rc = -1;
    if (buf && qs_fb_init(&rfb, buf, n * 3, s->fmt, (uint16_t)s->w, (uint16_t)s->h, 0, (uint16_t)s->h, 0) == QS_OK &&
        qsim_ref_to_fb(&img, false, &rfb) == 0 && qsim_fb_to_rgb8(&rfb, rgb) == 0) {
        for (size_t i = 0; i < n; i++) cover[i] = img.cover[i] != 0;
        if (dbl) memcpy(dbl, img.rgb, n * 3 * sizeof *dbl);
        rc = 0;
    }
    free(buf);
    qsim_ref_free(&img);
    return rc;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static const char *fmt_name(qs_format f) { return f == QS_FMT_RGB888 ? "rgb888" : "rgb565"; }

static int scene_index(const char *name)
{
    for (int s = 0; s < N_SCENES; s++)
        if (!strcmp(scene_defs[s].name, name)) return s;
    return -1;
}

/* ---- measure ----------------------------------------------------------------------------- */

typedef struct {
    size_t n_px, over1, over4, over_e, own_over_e;
    int max_abs, max_lvl; /* max_lvl: RGB565 levels (R, B >> 3, G >> 2 of the read-back) */
    double sum_abs, sum_sq;
    long cover_diff;
} acc_t;

static int ensure_dir(const char *d)
{
    struct stat st;
    if (stat(d, &st) == 0) return 0;
    return mkdir(d, 0777);
}

/* auto's choice per triangle of a 2-D scene, as qs_shade_auto decides it (the 3-D scenes'
 * triangles are made inside qs_scene_draw, out of reach here). */
static void count_choices_2d(const scene_t *s, uint32_t e_q8, long *cnt)
{
    for (int i = 0; i < s->s2.ntri; i++) {
        const qs_nvtx *t = s->s2.tri[i];
        qs_pt_q4 p[3];
        int32_t n[3][3];
        uint32_t c[3][3];
        for (int j = 0; j < 3; j++) {
            p[j] = t[j].p;
            for (int k = 0; k < 3; k++) n[j][k] = (int32_t)t[j].n[k] * (1 << 15), c[j][k] = (uint32_t)s->s2.mat.rgb[k] << 16;
        }
        qs_auto_feat f;
        qs_auto_features(&s->s2.light, &s->s2.mat, p, n, &f);
        int m = qs_auto_choose(&s->s2.mat, c, &f, e_q8, s->fmt != QS_FMT_RGB888, false, NULL); /* drawn one by one */
        cnt[m]++;
    }
}

/* ---- command lines (sim/cli.h) ------------------------------------------------------------- */
enum {
    O_OUT = QSIM_OPT_LONG, O_QUICK, O_SCENE, O_FORMAT, O_FRAMES, O_IMG, O_METHOD, O_DECIDE, O_COSTS, O_SAMPLES,
    O_DIR, O_DOCS, O_PLOTS, O_ARM, O_CURVE
};
#define F_RGB (1u << QS_FMT_RGB888 | 1u << QS_FMT_RGB565_LE)
#define OPT_END QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}
#define TRADE_EXIT "a file could not be read or written, a render failed"
static void usage_measure(FILE *f)
{
    fprintf(f, "usage: qshade-trade measure --out DIR [--quick]\n"
               "  accuracy, wall time and auto's choices of every method row on every scene: DIR/acc.tsv,\n"
               "  DIR/wall.tsv, DIR/choice.tsv, DIR/crops/SCENE.png\n");
}
static void usage_frame(FILE *f)
{
    fprintf(f, "usage: qshade-trade frame --scene S [--format rgb888|rgb565] [--frames N]\n"
               "  every row once per frame in trade_row (callgrind --toggle-collect=trade_row), N 1..100\n");
}
static void usage_tris(FILE *f)
{
    fprintf(f, "usage: qshade-trade tris [--frames N] [--img DIR] [-o FILE]\n"
               "  sphere-bench frames 0..N-1 (N 1..8, default 2) after the vertex pass as text for the peer\n"
               "  renderer (sim/bench/peer_osmesa.c); --img DIR: qshade's images of them\n");
}
static void usage_scenes(FILE *f) { fprintf(f, "usage: qshade-trade scenes [--quick]   the scene names, one per line\n"); }
static void usage_rows(FILE *f) { fprintf(f, "usage: qshade-trade rows   the method rows, one per line\n"); }
static void usage_autocost(FILE *f)
{
    fprintf(f, "usage: qshade-trade autocost (--method M | --decide) [--format rgb888|rgb565]\n"
               "  auto's cost probe (probe_small / probe_big; --decide: probe_decide), for callgrind\n");
}
static void usage_autotable(FILE *f)
{
    fprintf(f, "usage: qshade-trade autotable --costs FILE --out auto_table.h [--samples N]\n"
               "  every method's error on N (>= 10, default 3000) random triangles, binned: auto's table\n");
}
static void usage_report(FILE *f)
{
    fprintf(f, "usage: qshade-trade report --dir DIR --docs FILE.md --plots DIR [--arm FILE] [--curve FILE]\n"
               "                          [--quick]\n"
               "  docs/tradeoffs.md and its plots (gnuplot) from measure's files; --curve: the cost curve\n"
               "  (sim/bench/cost_curve.sh's curve.tsv)\n");
}
static void usage(FILE *f)
{
    usage_measure(f), usage_frame(f), usage_tris(f), usage_scenes(f), usage_rows(f), usage_autocost(f);
    usage_autotable(f), usage_report(f);
    fprintf(f, "  qshade-trade COMMAND --help: that command's usage; progress goes to stderr\n");
    qsim_cli_exit_help(f, TRADE_EXIT);
}
#define USAGE_ALL(name) \
    static void usage_##name##_all(FILE *f) { usage_##name(f), qsim_cli_exit_help(f, TRADE_EXIT); }
USAGE_ALL(measure)
USAGE_ALL(frame)
USAGE_ALL(tris)
USAGE_ALL(scenes)
USAGE_ALL(rows)
USAGE_ALL(autocost)
USAGE_ALL(autotable)
USAGE_ALL(report)

/* the loop of every command: its options into the caller's variables by `handle`; false to exit
 * with cl->status (--help, --version, an error); operands are refused */
#define PARSE_LOOP(cl, argc, argv, ...)                                                          \
    for (int o_; (o_ = qsim_cli_next(&(cl), (argc), (argv))) != QSIM_CLI_END;) {                 \
        bool ok_ = true;                                                                          \
        switch (o_) {                                                                             \
        case QSIM_CLI_STOP: return (cl).status;                                                   \
            __VA_ARGS__                                                                           \
        default: return qsim_cli_usage_error(&(cl), "option '%s' not handled", (cl).name);       \
        }                                                                                         \
        if (!ok_) return (cl).status;                                                             \
    }                                                                                             \
    if (optind < (argc)) return qsim_cli_usage_error(&(cl), "unexpected argument '%s'", (argv)[optind])

static int measure_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"out", required_argument, NULL, O_OUT},
                                             {"quick", no_argument, NULL, O_QUICK}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "measure", usage_measure_all, "", longopts);
    const char *out = NULL;
    bool quick = false;
    PARSE_LOOP(cl, argc, argv, case O_OUT: out = cl.arg; break; case O_QUICK: quick = true; break;);
    if (!out) return qsim_cli_usage_error(&cl, "missing --out DIR");
    char path[1024];
    ensure_dir(out);
    snprintf(path, sizeof path, "%s/crops", out);
    ensure_dir(path);
    snprintf(path, sizeof path, "%s/acc.tsv", out);
    FILE *fa = fopen(path, "w");
    snprintf(path, sizeof path, "%s/wall.tsv", out);
    FILE *fw = fopen(path, "w");
    snprintf(path, sizeof path, "%s/choice.tsv", out);
    FILE *fc = fopen(path, "w");
    if (!fa || !fw || !fc) return 1;
    fprintf(fa, "scene\tformat\trow\tmax\tmean\tpsnr\tover1\tover4\tpx\tcover_diff\tover_e\town_over_e\tframes\tmax_lvl\n");
    fprintf(fw, "scene\tformat\trow\tmedian_ms\tratio\treps\n");
    fprintf(fc, "scene\tformat\trow\tchoice\ttriangles\n");
    const qs_format fmts[2] = {QS_FMT_RGB888, QS_FMT_RGB565_LE};
    int incr = row_of("gouraud-incr"), phong = row_of("phong");
    int total = 0, done = 0;
    for (int s = 0; s < N_SCENES; s++) total += (!quick || scene_quick(s)) ? 2 : 0;
    for (int si = 0; si < N_SCENES; si++) {
        if (quick && !scene_quick(si)) continue;
        const scene_def *d = &scene_defs[si];
        for (int fi = 0; fi < 2; fi++) {
            scene_t sc;
            if (scene_open(&sc, d, fmts[fi]) != 0) return 1;
            size_t n = (size_t)sc.w * (size_t)sc.h;
            uint8_t *ref = malloc(n * 3), *cov = malloc(n), *img = malloc(n * 3), *perr = calloc(n, 1);
            acc_t *acc = calloc((size_t)n_rows, sizeof *acc);
            if (!ref || !cov || !img || !perr || !acc) return 1;
            uint32_t frames3d[4] = {0, 50, 100, 150};
            int nf = d->two_d ? 1 : quick ? 1 : !strcmp(d->name, "sphere-bench") ? 4 : 2;
            if (!d->two_d && nf == 2) frames3d[1] = 37;
            for (int f = 0; f < nf; f++) {
                if (scene_ref(&sc, frames3d[f], ref, cov, NULL) != 0) return 1;
                /* phong first: its per-pixel error, to tell auto's own misses from the input's */
                for (int pass = 0; pass < 2; pass++)
                    for (int r = 0; r < n_rows; r++) {
                        if ((pass == 0) != (r == phong)) continue;
                        fprintf(stderr, "\rmeasure: %-13s %s %-20s frame %d/%d  %3d%%", d->name, fmt_name(fmts[fi]),
                                rows[r].name, f + 1, nf, 100 * done / total);
                        if (scene_frame(&sc, r, frames3d[f], true) != 0) {
                            fprintf(stderr, "\nqshade-trade: %s: %s failed\n", d->name, rows[r].name);
                            return 1;
                        }
                        qs_fb fb;
                        scene_fb(&sc, &fb, false);
                        qsim_fb_to_rgb8(&fb, img);
                        acc_t *a = &acc[r];
                        int e = rows[r].e_q8 ? (int)(rows[r].e_q8 / 256u) : 0;
                        for (size_t i = 0; i < n; i++) {
                            bool fwc = sc.wc[i] != 0;
                            if (fwc != (cov[i] != 0)) a->cover_diff++;
                            if (!fwc || !cov[i]) continue;
                            int worst = 0, lvl = 0;
                            for (int c = 0; c < 3; c++) {
                                int dd = abs((int)img[3 * i + (size_t)c] - (int)ref[3 * i + (size_t)c]);
                                int sh = c == 1 ? 2 : 3, dl = abs((img[3 * i + (size_t)c] >> sh) - (ref[3 * i + (size_t)c] >> sh));
                                worst = dd > worst ? dd : worst;
                                lvl = dl > lvl ? dl : lvl;
                                a->sum_abs += dd, a->sum_sq += (double)dd * dd;
                            }
                            a->max_lvl = lvl > a->max_lvl ? lvl : a->max_lvl;
                            a->max_abs = worst > a->max_abs ? worst : a->max_abs;
                            a->over1 += worst > 1, a->over4 += worst > 4;
                            /* RGB565: a budget E <= 8 allows one 565 level (the rounded
                             * reference is itself up to a level from any value within 8/255) */
                            if (fmts[fi] != QS_FMT_RGB888) worst = lvl > 1 ? 255 : 0;
                            a->n_px++;
                            if (r == phong) perr[i] = (uint8_t)(worst > 255 ? 255 : worst);
                            if (e && worst > e) {
                                a->over_e++;
                                if (perr[i] <= e) a->own_over_e++;
                            }
                        }
                    }
                /* crops of the highlight scenes (RGB888, first frame): around the brightest
                 * reference pixel, every row then the reference, 2x */
                if (fi == 0 && f == 0 && (d->two_d || !strcmp(d->name, "sphere-n100"))) {
                    size_t best = 0;
                    int bv = -1;
                    for (size_t i = 0; i < n; i++) {
                        int v = ref[3 * i] + ref[3 * i + 1] + ref[3 * i + 2];
                        if (cov[i] && v > bv) bv = v, best = i;
                    }
                    const int cw = CROP_W, ch = CROP_H, cols = CROP_COLS, gap = CROP_GAP, zm = 1;
                    int cx = (int)(best % (size_t)sc.w) - cw / 2, cy = (int)(best / (size_t)sc.w) - ch / 2;
                    cx = cx < 0 ? 0 : cx + cw > sc.w ? sc.w - cw : cx;
                    cy = cy < 0 ? 0 : cy + ch > sc.h ? sc.h - ch : cy;
                    int tiles = n_rows + 1, trows = (tiles + cols - 1) / cols;
                    int W = cols * (zm * cw + gap), H = trows * (zm * ch + gap);
                    uint8_t *grid = calloc((size_t)W * (size_t)H * 3, 1);
                    for (int t = 0; grid && t < tiles; t++) {
                        const uint8_t *src = ref;
                        if (t < n_rows) {
                            if (scene_frame(&sc, t, frames3d[f], false) != 0) return 1;
                            qs_fb fb;
                            scene_fb(&sc, &fb, false);
                            qsim_fb_to_rgb8(&fb, img);
                            src = img;
                        }
                        int ox = (t % cols) * (zm * cw + gap), oy = (t / cols) * (zm * ch + gap);
                        for (int y = 0; y < zm * ch; y++)
                            for (int x = 0; x < zm * cw; x++)
                                memcpy(grid + ((size_t)(oy + y) * (size_t)W + (size_t)(ox + x)) * 3,
                                       src + ((size_t)(cy + y / zm) * (size_t)sc.w + (size_t)(cx + x / zm)) * 3, 3);
                    }
                    char err[256];
                    snprintf(path, sizeof path, "%s/crops/%s.png", out, d->name);
                    if (grid && qsim_image_write_rgb8(path, grid, W, H, err, sizeof err) != 0)
                        fprintf(stderr, "\nqshade-trade: %s\n", err);
                    free(grid);
                }
            }
            for (int r = 0; r < n_rows; r++) {
                acc_t *a = &acc[r];
                double nn = 3.0 * (double)(a->n_px ? a->n_px : 1);
                double mse = a->sum_sq / nn;
                fprintf(fa, "%s\t%s\t%s\t%d\t%.4f\t%.2f\t%zu\t%zu\t%zu\t%ld\t%zu\t%zu\t%d\t%d\n", d->name, fmt_name(fmts[fi]),
                        rows[r].name, a->max_abs, a->sum_abs / nn, mse > 0 ? 10.0 * log10(255.0 * 255.0 / mse) : 99.0,
                        a->over1, a->over4, a->n_px, a->cover_diff / nf, a->over_e, a->own_over_e, nf, a->max_lvl);
            }
            /* auto's choices (2-D scenes: per triangle, exactly as auto decides) */
            if (d->two_d)
                for (int r = 0; r < n_rows; r++) {
                    if (rows[r].m != QS_METHOD_AUTO) continue;
                    long cnt[QS_METHOD_COUNT + 1] = {0};
                    count_choices_2d(&sc, rows[r].e_q8, cnt);
                    for (int m = 0; m <= QS_METHOD_COUNT; m++)
                        if (cnt[m])
                            fprintf(fc, "%s\t%s\t%s\t%s\t%ld\n", d->name, fmt_name(fmts[fi]), rows[r].name,
                                    m == QS_AUTO_DIFFUSE_ONLY ? "gouraud-incr (diffuse only)" : qs_method_name((qs_method)m),
                                    cnt[m]);
                }
            /* wall time: every row on the same frame, rows interleaved, reps frames */
            int reps = quick ? 3 : d->two_d ? 31 : 21;
            double *t = calloc((size_t)n_rows * (size_t)reps, sizeof *t);
            if (!t) return 1;
            for (int k = 0; k < reps; k++) {
                fprintf(stderr, "\rwalltime: %-13s %s rep %2d/%d                     %3d%%", d->name, fmt_name(fmts[fi]),
                        k + 1, reps, 100 * done / total);
                for (int q = 0; q < n_rows; q++) {
                    int r = (q + k) % n_rows; /* rotate the order too: no row always first */
                    double t0 = now_s();
                    if (scene_frame(&sc, r, (uint32_t)k, false) != 0) return 1;
                    t[(size_t)r * (size_t)reps + (size_t)k] = now_s() - t0;
                }
            }
            double *med = calloc((size_t)n_rows, sizeof *med);
            for (int r = 0; r < n_rows; r++) {
                qsort(t + (size_t)r * (size_t)reps, (size_t)reps, sizeof *t, cmp_d);
                med[r] = t[(size_t)r * (size_t)reps + (size_t)reps / 2];
            }
            for (int r = 0; r < n_rows; r++)
                fprintf(fw, "%s\t%s\t%s\t%.4f\t%.3f\t%d\n", d->name, fmt_name(fmts[fi]), rows[r].name, med[r] * 1e3,
                        incr >= 0 ? med[r] / med[incr] : 0.0, reps);
            free(t), free(med);
            free(ref), free(cov), free(img), free(perr), free(acc);
            scene_close(&sc);
            done++;
        }
    }
    fprintf(stderr, "\rmeasure: done                                                              100%%\n");
    fclose(fa), fclose(fw), fclose(fc);
    return 0;
}

/* ---- frame: the callgrind unit ----------------------------------------------------------- */

int trade_row(const scene_t *s, int r, uint32_t k);
NOINL int trade_row(const scene_t *s, int r, uint32_t k)
{
    return scene_frame(s, r, k, false);
}

static int frame_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"scene", required_argument, NULL, O_SCENE},
                                             {"format", required_argument, NULL, O_FORMAT},
                                             {"frames", required_argument, NULL, O_FRAMES}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "frame", usage_frame_all, "", longopts);
    const char *names[N_SCENES];
    for (int k = 0; k < N_SCENES; k++) names[k] = scene_defs[k].name;
    long frames = 1;
    qs_format fmt = QS_FMT_RGB888;
    int si = -1;
    PARSE_LOOP(cl, argc, argv, case O_SCENE: ok_ = qsim_cli_pick(&cl, "scene", names, N_SCENES, &si); break;
               case O_FORMAT: ok_ = qsim_cli_format(&cl, F_RGB, &fmt); break;
               case O_FRAMES: ok_ = qsim_cli_long(&cl, 10, 1, 100, &frames); break;);
    if (si < 0) return qsim_cli_usage_error(&cl, "missing --scene S (qshade-trade scenes lists them)");
    scene_t sc;
    if (scene_open(&sc, &scene_defs[si], fmt) != 0) return 1;
    long nf = scene_defs[si].two_d ? 1 : frames;
    /* one call of trade_row per row: with --dump-after=trade_row each row is its own dump */
    for (int r = 0; r < n_rows; r++)
        for (long k = 0; k < nf; k++)
            if (trade_row(&sc, r, (uint32_t)k) != 0) return 1;
    for (int r = 0; r < n_rows; r++) {
        long cov = 0;
        for (long k = 0; k < nf; k++) {
            if (scene_frame(&sc, r, (uint32_t)k, true) != 0) return 1;
            for (size_t i = 0; i < (size_t)sc.w * (size_t)sc.h; i++) cov += sc.wc[i] != 0;
        }
        printf("row=%d name=%s frames=%ld covered_px_total=%ld\n", r, rows[r].name, nf, cov);
    }
    scene_close(&sc);
    return 0;
}

/* ---- tris: one frame's triangles for a peer renderer (sim/bench/peer_osmesa.c) ----------- */

/* Text, one triangle per line, so that a peer draws the triangles qshade draws: from the
 * double reference's twin of the vertex pass (sim/ref_scene.h: the same fixed-point inputs,
 * positions on the same 1/16 px grid, the same cull test) rather than the firmware's scratch,
 * whose layout is private; the two differ by a 1/16 px rounding at a few vertices, so an
 * edge-on sliver may be drawn by one and culled by the other (frame 1: one of 437):
 *   size W H | light Lx Ly Lz Hx Hy Hz (unit, eye space) | material ka kd ks n
 *   frame K tris N qshade_drawn D qshade_covered C      (D, C: the firmware's own counts)
 *   t then per vertex: x y (px) depth (65535 near / -z) lit rgb (0..255, gouraud's vertex
 *     colours) eye normal xyz (unit) base rgb (0..255)   (12 numbers; front faces:
 *     counter-clockwise on the y-down screen, qs_edge_q8 < 0)
 * --img DIR also writes qshade's gouraud-incr and phong images of each frame (RGB888) as
 * DIR/qshade-gouraud-K.png and DIR/qshade-phong-K.png for the peer's image check. */
typedef struct { FILE *o; long n; } tris_out;

static void tris_piece(void *user, const qsim_ref_piece_vtx v[3])
{
    tris_out *t = user;
    fputc('t', t->o);
    for (int k = 0; k < 3; k++)
        fprintf(t->o, " %.4f %.4f %.3f %.4f %.4f %.4f %.6f %.6f %.6f %.0f %.0f %.0f", v[k].x_px, v[k].y_px, v[k].depth,
                v[k].lit[0], v[k].lit[1], v[k].lit[2], v[k].n[0], v[k].n[1], v[k].n[2], v[k].base[0], v[k].base[1],
                v[k].base[2]);
    fputc('\n', t->o);
    t->n++;
}

static int tris_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"img", required_argument, NULL, O_IMG},
                                             {"frames", required_argument, NULL, O_FRAMES}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "tris", usage_tris_all, "o:", longopts);
    const char *out = NULL, *img = NULL;
    long frames = 2;
    PARSE_LOOP(cl, argc, argv, case 'o': out = cl.arg; break; case O_IMG: img = cl.arg; break;
               case O_FRAMES: ok_ = qsim_cli_long(&cl, 10, 1, 8, &frames); break;);
    int gi = row_of("gouraud-incr"), pi = row_of("phong");
    if (gi < 0 || pi < 0) {
        fprintf(stderr, "qshade-trade tris: needs the rows gouraud-incr and phong (compiled out)\n");
        return 1;
    }
    scene_t sc;
    if (scene_open(&sc, &scene_defs[scene_index("sphere-bench")], QS_FMT_RGB888) != 0) return 1;
    FILE *o = out ? fopen(out, "w") : stdout;
    if (!o || (img && ensure_dir(img) != 0)) return 1;
    const qs_light *l = &sc.sc.light;
    const qs_material *mat = &sc.sc.mat;
    fprintf(o, "# qshade-trade tris: sphere-bench after the vertex pass (see tris_main)\nsize %d %d\n", sc.w, sc.h);
    fprintf(o, "light %.9f %.9f %.9f %.9f %.9f %.9f\n", l->l.x / 1073741824.0, l->l.y / 1073741824.0,
            l->l.z / 1073741824.0, l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0);
    fprintf(o, "material %.6f %.6f %.6f %u\n", mat->ka / 65536.0, mat->kd / 65536.0, mat->ks / 65536.0, (unsigned)mat->n);
    size_t n = (size_t)sc.w * (size_t)sc.h;
    uint8_t *rgb = malloc(n * 3);
    int rc = rgb ? 0 : 1;
    for (long k = 0; k < frames && rc == 0; k++) {
        qs_xform mv;
        qs_scene_params sp;
        qs_scene_stats st = {0};
        qsim_ref_scene_stats rst;
        char err[256] = "";
        memset(&rst, 0, sizeof rst);
        /* the firmware's counts of the same frame: pieces drawn, pixels written */
        if (qsim_scene_xform(&sc.sc, (uint32_t)k, &mv) != 0) { rc = 1; break; }
        qsim_scene_params(&sc.sc, &mv, QS_METHOD_GOURAUD_INCR, &sp);
        qs_fb fb;
        scene_fb(&sc, &fb, true);
        memset(sc.wc, 0, n);
        qs_target tg = {&fb, sc.z, NULL};
        qs_zbuf_clear(sc.z, n);
        if (qs_scene_prepare(&sp, &sc.mesh.m, sc.scratch, sc.scratch_bytes) != QS_OK ||
            qs_scene_draw(&tg, &sp, &sc.mesh.m, sc.scratch, sc.scratch_bytes, &st) != QS_OK) { rc = 1; break; }
        long cov = 0;
        for (size_t i = 0; i < n; i++) cov += sc.wc[i] != 0;
        /* the pieces, buffered to know their count first */
        char *buf = NULL;
        size_t len = 0;
        tris_out t = {open_memstream(&buf, &len), 0};
        if (!t.o || qsim_ref_scene_pieces(&sp, &sc.mesh.m, tris_piece, &t, &rst, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-trade: tris: %s\n", t.o ? err : "out of memory");
            if (t.o) fclose(t.o);
            free(buf);
            rc = 1;
            break;
        }
        fclose(t.o);
        fprintf(o, "frame %ld tris %ld qshade_drawn %u qshade_covered %ld\n", k, t.n, st.tris_drawn, cov);
        fwrite(buf, 1, len, o);
        free(buf);
        for (int m = 0; img && m < 2; m++) {
            char path[1024];
            if (scene_frame(&sc, m ? pi : gi, (uint32_t)k, false) != 0) { rc = 1; break; }
            scene_fb(&sc, &fb, false);
            qsim_fb_to_rgb8(&fb, rgb);
            snprintf(path, sizeof path, "%s/qshade-%s-%ld.png", img, m ? "phong" : "gouraud", k);
            if (qsim_image_write_rgb8(path, rgb, sc.w, sc.h, err, sizeof err) != 0) {
                fprintf(stderr, "qshade-trade: %s\n", err);
                rc = 1;
            }
        }
    }
    free(rgb);
    if (out && fclose(o) != 0) rc = 1;
    scene_close(&sc);
    return rc;
}

/* ---- the auto table: cost probe ---------------------------------------------------------- */

static uint32_t lcg;
static double urand(void) /* [0, 1) */
{
    lcg = lcg * 1664525u + 1013904223u;
    return (double)(lcg >> 8) / 16777216.0;
}

static void unit(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++) v[k] /= l;
}

/* a unit vector at angle a from c (unit), in a random direction */
static void around(const double c[3], double a, double out[3])
{
    double t[3] = {urand() - 0.5, urand() - 0.5, urand() - 0.5};
    double d = t[0] * c[0] + t[1] * c[1] + t[2] * c[2];
    for (int k = 0; k < 3; k++) t[k] -= d * c[k];
    unit(t);
    for (int k = 0; k < 3; k++) out[k] = c[k] * cos(a) + t[k] * sin(a);
}

typedef struct { qs_vtx v[3]; } ptri;

/* A random triangle: extent ext px, vertex normals within `spread` rad of a centre at angle
 * `off` from h (off < 0: a random direction facing the viewer), base colour white; placed with
 * its bounding box at (1, 1). */
static void rand_tri(ptri *t, double ext, double spread, double off, const double h[3])
{
    double ax = ext * (0.3 + 0.7 * urand()), ay = ext * (0.3 + 0.7 * urand());
    if (urand() < 0.5) { if (urand() < 0.5) ax = ext; else ay = ext; }
    double px[3], py[3];
    for (int i = 0; i < 3; i++) px[i] = urand() * ax, py[i] = urand() * ay;
    if (urand() < 0.3) { px[0] = 0, py[0] = 0, px[1] = ax, py[1] = ay, px[2] = urand() * ax, py[2] = py[2] * 0.1; }
    double mx = fmin(px[0], fmin(px[1], px[2])), my = fmin(py[0], fmin(py[1], py[2]));
    double c[3];
    if (off < 0) { /* uniform over the hemisphere facing the viewer: silhouettes, N.L = 0 */
        do c[0] = 2 * urand() - 1, c[1] = 2 * urand() - 1, c[2] = urand();
        while (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > 1 || c[0] * c[0] + c[1] * c[1] + c[2] * c[2] < 1e-3);
        unit(c);
    } else
        around(h, off, c);
    for (int i = 0; i < 3; i++) {
        t->v[i].p.x_q4 = (int32_t)lround((px[i] - mx + 1.0) * 16.0);
        t->v[i].p.y_q4 = (int32_t)lround((py[i] - my + 1.0) * 16.0);
        t->v[i].depth_q8 = 0;
        double n[3];
        around(c, spread * (0.4 + 0.6 * urand()), n);
        for (int k = 0; k < 3; k++) {
            t->v[i].n_q29[k] = (int32_t)lround(n[k] * 16384.0) * (1 << 15);
            t->v[i].rgb_q16[k] = 255u << 16;
        }
    }
}

static void probe_light(qs_light *l, double h[3])
{
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    qs_light_set(l, ld, vd);
    h[0] = l->h.x / 1073741824.0, h[1] = l->h.y / 1073741824.0, h[2] = l->h.z / 1073741824.0;
}

/* t with lit colours for the methods that take them (as qs_scene_prepare gives them). */
static void light_probe(qs_method m, const qs_light *l, const qs_material *mat, ptri *t)
{
    qs_vtx *v = t->v;
    if (!qs_method_needs_normals(m))
        for (int i = 0; i < 3; i++) qs_light_normal(l, mat, v[i].n_q29[0], v[i].n_q29[1], v[i].n_q29[2], v[i].rgb_q16);
    if (m == QS_METHOD_FLAT)
        for (int i = 1; i < 3; i++) memcpy(v[i].rgb_q16, v[0].rgb_q16, sizeof v[0].rgb_q16);
}

/* Draw t (unlit: base colours and normals) with m. */
static void draw_lit(const qs_target *tg, qs_method m, const qs_light *l, const qs_material *mat, const ptri *t)
{
    ptri u = *t;
    light_probe(m, l, mat, &u);
    (void)qs_draw_vtx(tg, m, l, mat, u.v);
}

/* Draw a probe triangle t as it is (already lit by light_probe where m takes colours) in the
 * batch b, as the scene pipeline draws: the cost model leaves out the vertex lighting, which
 * auto does for every method anyway. */
static void draw_probe(const qs_draw_batch *b, const ptri *t)
{
    (void)qs_draw_batch_vtx(b, t->v);
}

#define PROBE_SMALL 400
#define PROBE_BIG 12
static ptri probe_s[PROBE_SMALL], probe_b[PROBE_BIG];

void probe_small(const qs_draw_batch *b);
NOINL void probe_small(const qs_draw_batch *b)
{
    for (int i = 0; i < PROBE_SMALL; i++) draw_probe(b, &probe_s[i]);
}
void probe_big(const qs_draw_batch *b);
NOINL void probe_big(const qs_draw_batch *b)
{
    for (int i = 0; i < PROBE_BIG; i++) draw_probe(b, &probe_b[i]);
}

/* auto's decision alone, as qs_shade_auto makes it, on every probe triangle (its cost per
 * triangle is what auto's gate weighs against a saving) */
static int decide_one(const qs_target *tg, const qs_light *l, const qs_material *mat, const ptri *t)
{
    qs_pt_q4 p[3];
    int32_t n[3][3];
    uint32_t c[3][3];
    for (int i = 0; i < 3; i++) {
        p[i] = t->v[i].p;
        for (int k = 0; k < 3; k++) n[i][k] = t->v[i].n_q29[k], c[i][k] = t->v[i].rgb_q16[k];
    }
    qs_auto_feat f;
    qs_auto_features(l, mat, p, (const int32_t(*)[3])n, &f);
    return qs_auto_choose(mat, (const uint32_t(*)[3])c, &f, 0, tg->fb->format != QS_FMT_RGB888, true, NULL);
}
int probe_decide(const qs_target *tg, const qs_light *l, const qs_material *mat);
NOINL int probe_decide(const qs_target *tg, const qs_light *l, const qs_material *mat)
{
    int sum = 0;
    for (int i = 0; i < PROBE_SMALL; i++) sum += decide_one(tg, l, mat, &probe_s[i]);
    for (int i = 0; i < PROBE_BIG; i++) sum += decide_one(tg, l, mat, &probe_b[i]);
    return sum;
}

static long probe_px(const qs_target *tg, qs_method m, const qs_light *l, const qs_material *mat, const ptri *t, int nt)
{
    qs_fb fb = *tg->fb;
    static uint8_t wc[320 * 240];
    long px = 0;
    fb.write_count = wc;
    qs_target t2 = {&fb, NULL, tg->opts};
    qs_draw_batch b;
    if (qs_draw_batch_begin(&b, &t2, m, l, mat) != QS_OK) return 0;
    for (int i = 0; i < nt; i++) {
        memset(wc, 0, sizeof wc);
        draw_probe(&b, &t[i]);
        for (size_t k = 0; k < sizeof wc; k++) px += wc[k] != 0;
    }
    return px;
}

static int autocost_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"method", required_argument, NULL, O_METHOD},
                                             {"format", required_argument, NULL, O_FORMAT},
                                             {"decide", no_argument, NULL, O_DECIDE}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "autocost", usage_autocost_all, "", longopts);
    const char *fname = "rgb888";
    bool decide = false, have_m = false;
    qs_method m = QS_METHOD_AUTO;
    qs_format fmt = QS_FMT_RGB888;
    PARSE_LOOP(cl, argc, argv, case O_METHOD: ok_ = qsim_cli_method(&cl, &m), have_m = true; break;
               case O_FORMAT: ok_ = qsim_cli_format(&cl, F_RGB, &fmt), fname = cl.arg; break;
               case O_DECIDE: decide = true; break;);
    if (decide && have_m) return qsim_cli_usage_error(&cl, "give one of --method M and --decide");
    if (decide) {
        qs_err e = qs_method_parse("auto", &m);
        if (e != QS_OK) {
            fprintf(stderr, "qshade-trade autocost: --decide needs the method auto (%s)\n", qs_err_name(e));
            return 1;
        }
    } else if (!have_m) {
        return qsim_cli_usage_error(&cl, "missing --method M (or --decide)");
    }
    qs_light l;
    double h[3];
    probe_light(&l, h);
    qs_material mat;
    const uint8_t white[3] = {255, 255, 255};
    qs_material_set(&mat, 13107, 52429, 32768, 32, white);
    lcg = 0xc0575eedu;
    for (int i = 0; i < PROBE_SMALL; i++) rand_tri(&probe_s[i], 12.0, 0.15, urand() < 0.3 ? 0.2 : -1, h);
    for (int i = 0; i < PROBE_BIG; i++) rand_tri(&probe_b[i], 200.0, 0.5, urand() < 0.3 ? 0.3 : -1, h);
    for (int i = 0; i < PROBE_SMALL; i++) light_probe(m, &l, &mat, &probe_s[i]);
    for (int i = 0; i < PROBE_BIG; i++) light_probe(m, &l, &mat, &probe_b[i]);
    static uint8_t px[320 * 240 * 3];
    qs_fb fb;
    qs_fb_init(&fb, px, sizeof px, fmt, 320, 240, 0, 240, 0);
    qs_shade_opts opts;
    memset(&opts, 0, sizeof opts);
    qs_target tg = {&fb, NULL, &opts};
    if (decide) {
        printf("method=auto-decide format=%s\ntris=%d\nchoices=%d\n", fname, PROBE_SMALL + PROBE_BIG,
               probe_decide(&tg, &l, &mat));
        return 0;
    }
    qs_draw_batch b;
    if (qs_draw_batch_begin(&b, &tg, m, &l, &mat) != QS_OK) return 1;
    probe_small(&b);
    probe_big(&b);
    printf("method=%s format=%s\nsmall_tris=%d\nsmall_px=%ld\nbig_tris=%d\nbig_px=%ld\n", qs_method_name(m), fname,
           PROBE_SMALL, probe_px(&tg, m, &l, &mat, probe_s, PROBE_SMALL), PROBE_BIG,
           probe_px(&tg, m, &l, &mat, probe_b, PROBE_BIG));
    return 0;
}

/* ---- the auto table: error measurement --------------------------------------------------- */

#define TB_W 260
#define TB_H 260

typedef struct {
    float diff[QS_AUTO_SIZE_BINS][QS_AUTO_SIG_BINS];
    float spec[QS_AUTO_SIZE_BINS][QS_AUTO_Z_BINS][QS_AUTO_P_BINS];
    unsigned nd[QS_AUTO_SIZE_BINS][QS_AUTO_SIG_BINS];
    unsigned ns[QS_AUTO_SIZE_BINS][QS_AUTO_Z_BINS][QS_AUTO_P_BINS];
} err_tab;

/* max over covered pixels of |firmware - double reference| (1/255) of one triangle */
static double tri_err(const qs_target *tg, qs_method m, const qs_light *l, const qs_material *mat, const ptri *t,
                      const qsim_ref_image *ref, uint8_t *wc)
{
    qs_fb fb = *tg->fb;
    memset(wc, 0, TB_W * TB_H);
    fb.write_count = wc;
    qs_target t2 = {&fb, NULL, tg->opts};
    draw_lit(&t2, m, l, mat, t);
    double worst = 0;
    for (size_t i = 0; i < (size_t)TB_W * TB_H; i++) {
        if (!wc[i] || !ref->cover[i]) continue;
        uint8_t rgb[3];
        qs_fb_get_rgb888(&fb, (uint16_t)(i % TB_W), (uint16_t)(i / TB_W), rgb);
        for (int c = 0; c < 3; c++) {
            double d = fabs(rgb[c] - ref->rgb[3 * i + (size_t)c]);
            worst = d > worst ? d : worst;
        }
    }
    return worst;
}

static void ref_tri(qsim_ref_image *img, const qs_light *l, const qs_material *mat, const ptri *t)
{
    qsim_ref_material rm = {mat->ka / 65536.0, mat->kd / 65536.0, mat->ks / 65536.0, mat->n, {255, 255, 255}};
    double L[3] = {l->l.x / 1073741824.0, l->l.y / 1073741824.0, l->l.z / 1073741824.0};
    double H[3] = {l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0};
    qsim_ref_shader sh;
    memset(&sh, 0, sizeof sh);
    sh.kind = QSIM_REF_SHADE_NORMAL, sh.mat = &rm, sh.l = L, sh.h = H;
    qsim_ref_vtx v[3];
    memset(v, 0, sizeof v);
    for (int k = 0; k < 3; k++) {
        v[k].p = t->v[k].p;
        for (int c = 0; c < 3; c++) v[k].n[c] = t->v[k].n_q29[c] / 536870912.0;
    }
    const uint8_t black[3] = {0, 0, 0};
    qsim_ref_image_clear(img, black);
    qsim_ref_draw_vtx(img, v, &sh);
}

/* Monotone in every bin index: a measured bin takes the max of the measured bins below it;
 * an unmeasured one the min of the (fixed) measured bins above it, or unknown. */
static void envelope(float *v, const unsigned *cnt, int nd, const int *dims)
{
    int total = 1;
    for (int d = 0; d < nd; d++) total *= dims[d];
    float *fix = malloc((size_t)total * sizeof *fix);
    for (int i = 0; i < total; i++) {
        int ci[4], x = i;
        for (int d = nd - 1; d >= 0; d--) ci[d] = x % dims[d], x /= dims[d];
        float best = -1;
        if (cnt[i])
            for (int j = 0; j < total; j++) {
                int cj[4], y = j;
                bool below = true;
                for (int d = nd - 1; d >= 0; d--) cj[d] = y % dims[d], y /= dims[d], below = below && cj[d] <= ci[d];
                if (below && cnt[j] && v[j] > best) best = v[j];
            }
        fix[i] = best;
    }
    for (int i = 0; i < total; i++) {
        if (cnt[i]) continue;
        int ci[4], x = i;
        for (int d = nd - 1; d >= 0; d--) ci[d] = x % dims[d], x /= dims[d];
        float best = -1;
        for (int j = 0; j < total; j++) {
            int cj[4], y = j;
            bool above = true;
            for (int d = nd - 1; d >= 0; d--) cj[d] = y % dims[d], y /= dims[d], above = above && cj[d] >= ci[d];
            if (above && cnt[j] && (best < 0 || fix[j] < best)) best = fix[j];
        }
        fix[i] = best;
    }
    memcpy(v, fix, (size_t)total * sizeof *v);
    free(fix);
}

static unsigned enc(float e) /* measured max - 1/2 (rounding), 1/16 steps, up */
{
    if (e < 0) return QS_AUTO_UNKNOWN;
    double u = e - 0.5;
    if (u < 0) u = 0;
    double q = ceil(u * 16.0);
    return q > 254 ? QS_AUTO_UNKNOWN : (unsigned)q;
}

typedef struct { int m; double t[2], a[2]; bool have; } cost_t;

static int autotable_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"costs", required_argument, NULL, O_COSTS},
                                             {"out", required_argument, NULL, O_OUT},
                                             {"samples", required_argument, NULL, O_SAMPLES}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "autotable", usage_autotable_all, "", longopts);
    const char *costs = NULL, *outp = NULL;
    long samples = 3000;
    PARSE_LOOP(cl, argc, argv, case O_COSTS: costs = cl.arg; break; case O_OUT: outp = cl.arg; break;
               case O_SAMPLES: ok_ = qsim_cli_long(&cl, 10, 10, 100000000, &samples); break;);
    if (!costs || !outp) return qsim_cli_usage_error(&cl, "missing --costs FILE or --out FILE");
    cost_t cost[QS_METHOD_COUNT];
    memset(cost, 0, sizeof cost);
    FILE *f = fopen(costs, "r");
    if (!f) {
        fprintf(stderr, "qshade-trade: cannot read %s\n", costs);
        return 1;
    }
    char name[64], fmt[16];
    double t, a;
    while (fscanf(f, "%63s %15s %lf %lf", name, fmt, &t, &a) == 4) {
        qs_method m;
        if (qs_method_parse(name, &m) != QS_OK) continue;
        int fc = !strcmp(fmt, "rgb565");
        cost[m].m = m, cost[m].t[fc] = t, cost[m].a[fc] = a, cost[m].have = true;
    }
    fclose(f);
    if (!cost[QS_METHOD_AUTO].have) {
        fprintf(stderr, "qshade-trade: %s has no auto line (the decision's cost)\n", costs);
        return 1;
    }
    /* the candidates: every compiled-in method with a measured cost, but auto */
    int cand[QS_METHOD_COUNT], nc = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (m != QS_METHOD_AUTO && qs_method_available((qs_method)m) && cost[m].have) cand[nc++] = m;
    /* in order of per-triangle cost: auto then rules out most of the dearer ones by cost alone */
    for (int i = 1; i < nc; i++)
        for (int j = i; j > 0 && cost[cand[j]].t[0] < cost[cand[j - 1]].t[0]; j--) {
            int x = cand[j];
            cand[j] = cand[j - 1], cand[j - 1] = x;
        }
    err_tab *tab = calloc((size_t)nc, sizeof *tab);
    qs_light l;
    double h[3];
    probe_light(&l, h);
    static uint8_t px[TB_W * TB_H * 3], wc[TB_W * TB_H];
    qs_fb fb;
    qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, TB_W, TB_H, 0, TB_H, 0);
    qs_shade_opts opts;
    memset(&opts, 0, sizeof opts);
    qs_target tg = {&fb, NULL, &opts};
    qsim_ref_image ref;
    if (!tab || qsim_ref_image_alloc(&ref, TB_W, TB_H, QS_FMT_RGB888, false) != 0) return 1;
    const uint8_t white[3] = {255, 255, 255};
    lcg = 0x7ab1e5edu;
    for (long s = 0; s < samples; s++) {
        if (s % 50 == 0) fprintf(stderr, "\rauto-table: sample %ld/%ld  %3ld%%", s, samples, 100 * s / samples);
        int sb = (int)(urand() * 3);
        double ext = sb == 0 ? 3 + 21 * urand() : sb == 1 ? 24 + 72 * urand() : 96 + 150 * urand();
        double spread = exp(log(0.002) + (log(1.4) - log(0.002)) * urand());
        unsigned n = (unsigned)lround(exp(log(1000.0) * urand()));
        double off = urand() < 0.3 ? spread * urand() : spread + exp(log(0.002) + (log(1.2) - log(0.002)) * urand());
        if (urand() < 0.4) off = -1;
        ptri tr;
        rand_tri(&tr, ext, spread, off, h);
        qs_material md, ms;
        qs_material_set(&md, 0, 65536, 0, n, white);
        qs_material_set(&ms, 0, 0, 65536, n, white);
        qs_pt_q4 p[3] = {tr.v[0].p, tr.v[1].p, tr.v[2].p};
        int32_t nn[3][3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) nn[i][k] = tr.v[i].n_q29[k];
        qs_auto_feat fd, fs;
        qs_auto_features(&l, &md, p, nn, &fd);
        qs_auto_features(&l, &ms, p, nn, &fs);
        if (!fd.ok || !fs.ok) continue;
        for (int pass = 0; pass < 2; pass++) {
            const qs_material *mat = pass ? &ms : &md;
            ref_tri(&ref, &l, mat, &tr);
            for (int c = 0; c < nc; c++) {
                if (cand[c] == QS_METHOD_FLAT) continue; /* flat's bound is derived (auto.c) */
                double e = tri_err(&tg, (qs_method)cand[c], &l, mat, &tr, &ref, wc);
                err_tab *et = &tab[c];
                if (pass == 0) {
                    float *v = &et->diff[fd.size][fd.sig];
                    if ((float)e > *v) *v = (float)e;
                    et->nd[fd.size][fd.sig]++;
                } else {
                    float *v = &et->spec[fs.size][fs.z][fs.p];
                    if ((float)e > *v) *v = (float)e;
                    et->ns[fs.size][fs.z][fs.p]++;
                }
            }
        }
    }
    fprintf(stderr, "\rauto-table: %ld samples                 100%%\n", samples);
    qsim_ref_free(&ref);
    FILE *o = fopen(outp, "w");
    if (!o) return 1;
    fprintf(o, "/* Generated by `make auto-table` (qshade-trade autotable, %ld random triangles): do not edit.\n"
               " * Per candidate method, in order of per-triangle cost: x86 cost (callgrind of the probe in sim/bench/auto_table.sh), and the\n"
               " * measured max error per bin (qshade/introspect.h) minus the 1/2 step of output rounding, in 1/16 of an\n"
               " * 8-bit step, monotone over the bins; 255 = not measured or >= 16/255 (never chosen).\n"
               " * diffuse: ka 0 kd 1 ks 0, white; specular: ka 0 kd 0 ks 1, white; RGB888. */\n",
            samples);
    fprintf(o, "#ifndef QSHADE_SRC_SHADE_AUTO_TABLE_H\n#define QSHADE_SRC_SHADE_AUTO_TABLE_H\n#include \"qshade/introspect.h\"\n");
    fprintf(o, "#define QS_AUTO_N_CAND %du\n", nc);
    fprintf(o, "static const qs_auto_cand qs_auto_cands[QS_AUTO_N_CAND] = {\n");
    for (int c = 0; c < nc; c++) {
        const cost_t *ct = &cost[cand[c]];
        fprintf(o, "    {%d, {%.0fu, %.0fu}, {%.0fu, %.0fu}}, /* %s */\n", cand[c], fmax(ct->t[0], 1), fmax(ct->t[1], 1),
                fmax(ct->a[0] * 16, 0), fmax(ct->a[1] * 16, 0), qs_method_name((qs_method)cand[c]));
    }
    fprintf(o, "};\n/* auto's decision (qs_auto_features + qs_auto_choose), instructions per triangle: RGB888, RGB565 */\n");
    fprintf(o, "static const uint32_t qs_auto_decide[2] = {%.0fu, %.0fu};\n", cost[QS_METHOD_AUTO].t[0],
            cost[QS_METHOD_AUTO].t[1]);
    fprintf(o, "static const uint8_t qs_auto_diff[QS_AUTO_N_CAND][QS_AUTO_SIZE_BINS][QS_AUTO_SIG_BINS] = {\n");
    for (int c = 0; c < nc; c++) {
        err_tab *et = &tab[c];
        int dims[2] = {QS_AUTO_SIZE_BINS, QS_AUTO_SIG_BINS};
        float *v = &et->diff[0][0];
        for (int i = 0; i < QS_AUTO_SIZE_BINS * QS_AUTO_SIG_BINS; i++)
            if (!(&et->nd[0][0])[i] || cand[c] == QS_METHOD_FLAT) v[i] = -1;
        envelope(v, &et->nd[0][0], 2, dims);
        fprintf(o, "    { /* %s */\n", qs_method_name((qs_method)cand[c]));
        for (int sb = 0; sb < QS_AUTO_SIZE_BINS; sb++) {
            fprintf(o, "        {");
            for (int k = 0; k < QS_AUTO_SIG_BINS; k++) fprintf(o, "%s%u", k ? ", " : "", enc(et->diff[sb][k]));
            fprintf(o, "},\n");
        }
        fprintf(o, "    },\n");
    }
    fprintf(o, "};\nstatic const uint8_t qs_auto_spec[QS_AUTO_N_CAND][QS_AUTO_SIZE_BINS][QS_AUTO_Z_BINS][QS_AUTO_P_BINS] = {\n");
    for (int c = 0; c < nc; c++) {
        err_tab *et = &tab[c];
        int dims[3] = {QS_AUTO_SIZE_BINS, QS_AUTO_Z_BINS, QS_AUTO_P_BINS};
        float *v = &et->spec[0][0][0];
        for (int i = 0; i < QS_AUTO_SIZE_BINS * QS_AUTO_Z_BINS * QS_AUTO_P_BINS; i++)
            if (!(&et->ns[0][0][0])[i] || cand[c] == QS_METHOD_FLAT) v[i] = -1;
        envelope(v, &et->ns[0][0][0], 3, dims);
        fprintf(o, "    { /* %s */\n", qs_method_name((qs_method)cand[c]));
        for (int sb = 0; sb < QS_AUTO_SIZE_BINS; sb++) {
            fprintf(o, "        {");
            for (int z = 0; z < QS_AUTO_Z_BINS; z++) {
                fprintf(o, "%s{", z ? ", " : "");
                for (int p = 0; p < QS_AUTO_P_BINS; p++) fprintf(o, "%s%u", p ? ", " : "", enc(et->spec[sb][z][p]));
                fprintf(o, "}");
            }
            fprintf(o, "},\n");
        }
        fprintf(o, "    },\n");
    }
    fprintf(o, "};\n#endif\n");
    fclose(o);
    /* coverage of the bins, for the report */
    for (int c = 0; c < nc; c++) {
        int md = 0, ms2 = 0;
        for (int i = 0; i < QS_AUTO_SIZE_BINS * QS_AUTO_SIG_BINS; i++) md += (&tab[c].nd[0][0])[i] != 0;
        for (int i = 0; i < QS_AUTO_SIZE_BINS * QS_AUTO_Z_BINS * QS_AUTO_P_BINS; i++) ms2 += (&tab[c].ns[0][0][0])[i] != 0;
        printf("%s: diffuse bins measured %d/%d, specular %d/%d\n", qs_method_name((qs_method)cand[c]), md,
               QS_AUTO_SIZE_BINS * QS_AUTO_SIG_BINS, ms2, QS_AUTO_SIZE_BINS * QS_AUTO_Z_BINS * QS_AUTO_P_BINS);
    }
    free(tab);
    return 0;
}

/* ---- report ------------------------------------------------------------------------------ */

/* one line per (scene, format, row) of every input file */
typedef struct {
    char scene[32], fmt[8], row[32];
    int max, max_lvl;
    double mean, psnr, whole, span, wall, wall_ms;
    long over1, over4, px, over_e, own_over_e, cover_diff, cov_cg;
    bool have_acc, have_cg, have_wall;
} rec_t;
#define MAX_REC 1024
static rec_t recs[MAX_REC];
static int n_recs;

static rec_t *rec_get(const char *scene, const char *fmt, const char *row, bool make)
{
    for (int i = 0; i < n_recs; i++)
        if (!strcmp(recs[i].scene, scene) && !strcmp(recs[i].fmt, fmt) && !strcmp(recs[i].row, row)) return &recs[i];
    if (!make || n_recs == MAX_REC) return NULL;
    rec_t *r = &recs[n_recs++];
    memset(r, 0, sizeof *r);
    snprintf(r->scene, sizeof r->scene, "%s", scene), snprintf(r->fmt, sizeof r->fmt, "%s", fmt);
    snprintf(r->row, sizeof r->row, "%s", row);
    return r;
}

static FILE *open_in(const char *dir, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "r");
    char line[1024];
    if (f && !fgets(line, sizeof line, f)) { fclose(f); return NULL; } /* header */
    return f;
}

/* per-pixel instructions of a record, or NAN */
static double ipp(const rec_t *r) { return r && r->have_cg && r->cov_cg > 0 ? r->whole / (double)r->cov_cg : NAN; }
static double spp(const rec_t *r) { return r && r->have_cg && r->cov_cg > 0 ? r->span / (double)r->cov_cg : NAN; }

typedef struct { char target[16], method[32]; double a, px15, px1; } arm_t;
static arm_t arms[64];
static int n_arms;

static void read_arm(const char *path)
{
    FILE *f = path ? fopen(path, "r") : NULL;
    char line[1024];
    while (f && fgets(line, sizeof line, f)) {
        char *c[20];
        int nc = 0;
        for (char *t = strtok(line, "|"); t && nc < 20; t = strtok(NULL, "|")) c[nc++] = t;
        if (nc < 15 || n_arms == 64) continue;
        arm_t *a = &arms[n_arms];
        if (sscanf(c[0], " %15s", a->target) != 1 || sscanf(c[1], " %31s", a->method) != 1) continue;
        if (sscanf(c[4], "%lf", &a->a) != 1 || sscanf(c[11], "%lf", &a->px15) != 1 || sscanf(c[14], "%lf", &a->px1) != 1)
            continue;
        n_arms++;
    }
    if (f) fclose(f);
}

static const arm_t *arm_get(const char *target, const char *method)
{
    for (int i = 0; i < n_arms; i++)
        if (!strcmp(arms[i].target, target) && !strcmp(arms[i].method, method)) return &arms[i];
    return NULL;
}

static void cell(FILE *o, double v, const char *fmt)
{
    if (isnan(v)) fprintf(o, " - |");
    else {
        fprintf(o, " ");
        fprintf(o, fmt, v);
        fprintf(o, " |");
    }
}

/* Pareto front over the fixed methods of scene/format: lower cost and lower max error. */
static bool on_front(const char *scene, const char *fmt, const rec_t *r)
{
    double c = ipp(r);
    if (isnan(c) || !r->have_acc) return false;
    for (int i = 0; i < n_recs; i++) {
        const rec_t *q = &recs[i];
        if (q == r || strcmp(q->scene, scene) || strcmp(q->fmt, fmt) || !q->have_acc || !strncmp(q->row, "auto", 4))
            continue;
        double cq = ipp(q);
        if (isnan(cq)) continue;
        if (cq <= c && q->max <= r->max && (cq < c || q->max < r->max)) return false;
    }
    return true;
}

/* cheapest row (by whole-frame instructions) of scene/format, not auto, whose error meets E */
static const rec_t *cheapest_meeting(const char *scene, const char *fmt, int e)
{
    const rec_t *best = NULL;
    for (int i = 0; i < n_recs; i++) {
        const rec_t *q = &recs[i];
        if (strcmp(q->scene, scene) || strcmp(q->fmt, fmt) || !q->have_acc || !strncmp(q->row, "auto", 4)) continue;
        bool meets = !strcmp(fmt, "rgb888") ? q->max <= e : q->max_lvl <= 1;
        if (!meets || isnan(ipp(q))) continue;
        if (!best || ipp(q) < ipp(best)) best = q;
    }
    return best;
}

/* max abs error (fraction of full scale) over t in [0, 1] (4097 points): worst over n = 1..1000,
 * how many n stay within 0.03 and the largest of them */
static void spec_claim(qs_spec_method m, double *worst, unsigned *n_ok, unsigned *n_ok_max)
{
    *worst = 0, *n_ok = 0, *n_ok_max = 0;
    for (unsigned n = 1; n <= 1000; n++) {
        qs_specular sp;
        if (qs_specular_setup(&sp, m, n, NULL, 0) != QS_OK) { *worst = NAN; return; }
        double e = 0;
        for (int i = 0; i <= 4096; i++) {
            q1_30_t t = (q1_30_t)((int64_t)i << 18);
            double v = qs_specular_eval_call(&sp, t) / 1073741824.0, x = pow(i / 4096.0, n);
            e = fmax(e, fabs(v - x));
        }
        if (e > *worst) *worst = e;
        if (e <= 0.03) (*n_ok)++, *n_ok_max = n;
    }
}

static void run_gnuplot(const char *script)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "gnuplot '%s' 2>/dev/null", script);
    if (system(cmd) != 0) fprintf(stderr, "qshade-trade: gnuplot failed on %s\n", script);
}

/* plots/crops-SCENE.png: measure's tiles (dir/crops/SCENE.png) with each tile's row name (the
 * last tile: the reference), through gnuplot; without gnuplot the unlabelled copy stays. */
static void crops_labelled(const char *dir, const char *plots, const char *scene)
{
    char in[1024], gp[1024];
    snprintf(in, sizeof in, "%s/crops/%s.png", dir, scene);
    snprintf(gp, sizeof gp, "%s/crops-%s.gp", plots, scene);
    FILE *probe = fopen(in, "rb");
    if (!probe) return;
    fclose(probe);
    const int tiles = n_rows + 1, trows = (tiles + CROP_COLS - 1) / CROP_COLS;
    const int w = CROP_COLS * (CROP_W + CROP_GAP), h = trows * (CROP_H + CROP_GAP);
    FILE *g = fopen(gp, "w");
    if (!g) return;
    fprintf(g, "# SPDX-License-Identifier: MIT\nset terminal pngcairo size %d,%d font ',8'\nset output '%s/crops-%s.png'\n"
               "set lmargin at screen 0; set rmargin at screen 1; set tmargin at screen 1; set bmargin at screen 0\n"
               "unset border; unset tics; unset key\nset xrange [0:%d]; set yrange [%d:0]\n"
               "set style textbox opaque fillcolor rgb '#000000' noborder\n"
               "plot '%s' binary filetype=png flipy with rgbimage, '-' using 1:2:3 with labels left boxed textcolor rgb 'white'\n",
            w, h, plots, scene, w, h, in);
    for (int t = 0; t < tiles; t++)
        fprintf(g, "%d %d %s\n", (t % CROP_COLS) * (CROP_W + CROP_GAP) + 3, (t / CROP_COLS) * (CROP_H + CROP_GAP) + 10,
                t < n_rows ? rows[t].name : "reference");
    fprintf(g, "e\n");
    fclose(g);
    run_gnuplot(gp);
}

static const char *verdict(double measured, double claim_hold, double claim_partly, bool higher_better)
{
    if (isnan(measured)) return "not measured";
    if (higher_better) return measured >= claim_hold ? "holds" : measured >= claim_partly ? "holds partly" : "does not hold";
    return measured <= claim_hold ? "holds" : measured <= claim_partly ? "holds partly" : "does not hold";
}


/* ---- report: the cost curve -------------------------------------------------------------- */

/* One point of sim/bench/cost_curve.sh's curve.tsv: a method on one sphere tessellation and
 * viewport, frame 0; whole, span and clear are x86 instructions (callgrind). */
typedef struct {
    char method[32], fmt[8], sphere[16];
    int w, h;
    double whole, span, clear;
    long cov, drawn, mesh_tri, mesh_vtx;
} curve_pt;
#define CURVE_MAX 128 /* 4 methods x 5 tessellations x 3 viewports = 60 today */

/* the per-triangle / per-vertex part: everything but the span loop and the clears */
static double curve_tri(const curve_pt *p) { return p->whole - p->span - p->clear; }
/* drawn triangles per 1000 covered px: the x axis of the curve */
static double curve_dens(const curve_pt *p) { return p->cov > 0 ? 1000.0 * (double)p->drawn / (double)p->cov : NAN; }

static int curve_by_dens(const void *a, const void *b)
{
    double x = curve_dens(*(const curve_pt *const *)a), y = curve_dens(*(const curve_pt *const *)b);
    return x < y ? -1 : x > y;
}

/* "## Cost curve" from tsv (cost_curve.sh's OUT/curve.tsv; its OUT/info.txt for the time):
 * the table, the plot (plots/cost-curve.png; pl = plots relative to the docs) and where the
 * per-triangle part overtakes the span loop, interpolated from the data. A missing or empty
 * tsv gives a line saying so (the curve is its own bench step, it may have been skipped). */
static void report_curve(FILE *o, const char *tsv, const char *plots, const char *pl)
{
    static curve_pt pts[CURVE_MAX];
    int n = 0;
    FILE *f = tsv ? fopen(tsv, "r") : NULL;
    char line[1024];
    if (f && fgets(line, sizeof line, f)) /* header */
        while (n < CURVE_MAX && fgets(line, sizeof line, f)) {
            curve_pt *p = &pts[n];
            if (sscanf(line, "%31s %7s %15s %d %d %lf %lf %ld %ld %lf %ld %ld", p->method, p->fmt, p->sphere, &p->w, &p->h,
                       &p->whole, &p->span, &p->cov, &p->drawn, &p->clear, &p->mesh_tri, &p->mesh_vtx) == 12 &&
                p->cov > 0 && p->drawn > 0 && p->span > 0)
                n++;
        }
    if (f) fclose(f);
    fprintf(o, "\n## Cost curve\n\n");
    if (!n) {
        fprintf(o, "No cost curve in this run (`sim/bench/cost_curve.sh`, `qshade-trade report --curve FILE`).\n");
        return;
    }
    /* the methods in file order */
    const char *ms[8];
    int nm = 0;
    for (int i = 0; i < n; i++) {
        int k = 0;
        while (k < nm && strcmp(ms[k], pts[i].method)) k++;
        if (k == nm && nm < 8) ms[nm++] = pts[i].method;
    }
    long secs = -1, quick = 0;
    {
        char ip[1024];
        const char *sl = strrchr(tsv, '/');
        snprintf(ip, sizeof ip, "%.*sinfo.txt", sl ? (int)(sl - tsv + 1) : 0, tsv);
        FILE *fi = fopen(ip, "r");
        while (fi && fgets(line, sizeof line, fi))
            if (sscanf(line, "time_curve=%ld", &secs) != 1) sscanf(line, "quick=%ld", &quick);
        if (fi) fclose(fi);
    }
    fprintf(o, "Whole-frame x86 instructions (callgrind, deterministic) of sphere-bench's scene with other UV sphere "
               "tessellations (stacks x slices) and viewports: the same camera, light and material, frame 0, %s, one "
               "callgrind run per point (`sim/bench/cost_curve.sh`, `qshade-bench sphere --sphere SxS --size WxH`; at "
               "32x32 and 320x240 it is sphere-bench itself); %d points",
            !strcmp(pts[0].fmt, "rgb888") ? "RGB888" : pts[0].fmt, n);
    fprintf(o, "; methods ");
    for (int k = 0; k < nm; k++) fprintf(o, "%s`%s`", k ? ", " : "", ms[k]);
    fprintf(o, " (`cost_curve.sh --methods`; its default is gouraud-incr and phong-pair, the cheapest Gouraud and the "
               "best Phong-quality method, and it adds phong-fd when `qshade-bench` accepts it)");
    if (quick) fprintf(o, " (**--quick**: a subset of the grid, a smoke test)");
    if (secs >= 0) fprintf(o, ", measured in %ld s", secs);
    fprintf(o, ". *Span loop* as in the tables above (`cg_spans`: the span callbacks of the walker and the fused "
               "kernels' own loop: pixels, and also rows and span starts, so it grows per pixel as triangles shrink to "
               "a few pixels); *clears* = `qs_fb_clear` + `qs_zbuf_clear` (per viewport pixel); *triangle + vertex* = "
               "the rest: the vertex pass over every vertex, the triangle loop (the culled back half too), clipping "
               "and triangle setup. Drawn triangles = pieces handed to the rasterizer (`qs_scene_stats.tris_drawn`); "
               "from 2.1 radii a camera sees about a quarter of a sphere, so the mesh has 4 to 5 triangles per drawn "
               "one.\n\n");
    fprintf(o, "| method | viewport | sphere | drawn tris | covered px | tris / 1000 px | whole (M instr) | span loop (M) | "
               "clears (M) | triangle + vertex (M) | whole / covered px | span / covered px | tri+vtx / drawn tri | "
               "ratio tri+vtx / span |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 0; i < n; i++) {
        const curve_pt *p = &pts[i];
        double t = curve_tri(p);
        fprintf(o, "| %s | %dx%d | %s | %ld | %ld | %.1f | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.0f | %.2f |\n",
                p->method, p->w, p->h, p->sphere, p->drawn, p->cov, curve_dens(p), p->whole / 1e6, p->span / 1e6,
                p->clear / 1e6, t / 1e6, p->whole / (double)p->cov, p->span / (double)p->cov, t / (double)p->drawn,
                t / p->span);
    }

    /* the plot: per method the span loop, the triangle + vertex part and the whole frame per
     * covered px against drawn triangles per 1000 covered px; the parts cross where the
     * per-triangle cost overtakes */
    char dat[1024], gp[1024];
    snprintf(dat, sizeof dat, "%s/cost-curve.dat", plots);
    snprintf(gp, sizeof gp, "%s/cost-curve.gp", plots);
    FILE *d = fopen(dat, "w"), *g = fopen(gp, "w");
    if (d && g) {
        fprintf(d, "# per method (one index each): drawn tris / 1000 covered px, instr / covered px: span loop, "
                   "triangle + vertex part, whole frame; sphere@viewport\n");
        for (int k = 0; k < nm; k++) {
            const curve_pt *s[CURVE_MAX];
            int ns = 0;
            for (int i = 0; i < n; i++)
                if (!strcmp(pts[i].method, ms[k])) s[ns++] = &pts[i];
            qsort(s, (size_t)ns, sizeof s[0], curve_by_dens);
            fprintf(d, "%s# %s\n", k ? "\n\n" : "", ms[k]);
            for (int i = 0; i < ns; i++)
                fprintf(d, "%.4g %.2f %.2f %.2f %s@%dx%d\n", curve_dens(s[i]), s[i]->span / (double)s[i]->cov,
                        curve_tri(s[i]) / (double)s[i]->cov, s[i]->whole / (double)s[i]->cov, s[i]->sphere, s[i]->w,
                        s[i]->h);
        }
        static const char *const col[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
                                          "#7f7f7f"};
        fprintf(g, "# SPDX-License-Identifier: MIT\nset terminal pngcairo size 1000,640 font ',9'\nset output '%s/cost-curve.png'\n"
                   "set title 'Cost curve, %s, frame 0: span loop (solid) against triangle + vertex part (dashed) per "
                   "covered pixel; thin: whole frame'\n"
                   "set xlabel 'drawn triangles per 1000 covered px (log)'\n"
                   "set ylabel 'x86 instructions per covered pixel (log)'\n"
                   "set logscale xy\nset grid\nset key top left\n",
                plots, !strcmp(pts[0].fmt, "rgb888") ? "RGB888" : pts[0].fmt);
        /* whole decades of density, and on top the same axis as covered px per triangle (gnuplot
         * 5.4 cannot link a log axis through 1000/x, so the ticks are written out) */
        double dmin = INFINITY, dmax = 0;
        for (int i = 0; i < n; i++) dmin = fmin(dmin, curve_dens(&pts[i])), dmax = fmax(dmax, curve_dens(&pts[i]));
        double x0 = pow(10.0, floor(log10(dmin))), x1 = pow(10.0, ceil(log10(dmax)));
        if (!(x1 > x0)) x1 = 10.0 * x0;
        fprintf(g, "set xrange [%g:%g]\nset x2range [%g:%g]\nset logscale x2\nset xtics nomirror\n"
                   "set x2label 'covered px per drawn triangle'\nset x2tics (",
                x0, x1, x0, x1);
        for (double x = x0; x <= x1 * 1.001; x *= 10.0) fprintf(g, "%s\"%g\" %g", x > x0 ? ", " : "", 1000.0 / x, x);
        fprintf(g, ")\nplot ");
        for (int k = 0; k < nm; k++)
            fprintf(g, "%s'%s' index %d u 1:2 w lp lc rgb '%s' lw 2 pt 7 t '%s: span loop', "
                       "'' index %d u 1:3 w lp lc rgb '%s' lw 2 dt 2 pt 5 t '%s: triangle + vertex', "
                       "'' index %d u 1:4 w l lc rgb '%s' lw 1 dt 3 t '%s: whole frame'",
                    k ? ", " : "", dat, k, col[k % 8], ms[k], k, col[k % 8], ms[k], k, col[k % 8], ms[k]);
        fprintf(g, "\n");
    }
    if (d) fclose(d);
    if (g) fclose(g);
    if (d && g) {
        run_gnuplot(gp);
        fprintf(o, "\n![cost curve](%s/cost-curve.png)\n", pl);
    }

    /* where the triangle + vertex part overtakes the span loop: per method and viewport, the
     * first tessellation where it is larger, interpolated linearly in log(density) against
     * log(ratio) between it and the one before */
    fprintf(o, "\n**Where per-triangle cost overtakes per-pixel cost** (triangle + vertex part > span loop; ratio = "
               "triangle + vertex / span loop; computed from the table, the density interpolated log-linearly between "
               "the two tessellations around ratio 1):\n\n");
    double xg[8]; /* per method: geometric mean of its crossover densities, NAN if none in the grid */
    for (int k = 0; k < nm; k++) {
        fprintf(o, "- **%s**:", ms[k]);
        double lo = INFINITY, hi = -INFINITY, lsum = 0;
        int nv = 0, nx = 0;
        for (int i = 0; i < n; i++) {
            if (strcmp(pts[i].method, ms[k])) continue;
            bool seen = false; /* the first point of each viewport starts its row */
            for (int j = 0; j < i; j++) seen |= !strcmp(pts[j].method, ms[k]) && pts[j].w == pts[i].w && pts[j].h == pts[i].h;
            if (seen) continue;
            const curve_pt *s[CURVE_MAX];
            int ns = 0;
            for (int j = 0; j < n; j++)
                if (!strcmp(pts[j].method, ms[k]) && pts[j].w == pts[i].w && pts[j].h == pts[i].h) s[ns++] = &pts[j];
            qsort(s, (size_t)ns, sizeof s[0], curve_by_dens);
            int c = 0;
            while (c < ns && curve_tri(s[c]) <= s[c]->span) c++;
            fprintf(o, "%s at %dx%d ", nv++ ? ";" : "", pts[i].w, pts[i].h);
            if (c == ns) {
                fprintf(o, "not within the grid (ratio %.2f at %s, %.0f drawn tris / 1000 px)", curve_tri(s[ns - 1]) / s[ns - 1]->span,
                        s[ns - 1]->sphere, curve_dens(s[ns - 1]));
            } else if (c == 0) {
                fprintf(o, "already at %s (ratio %.2f, %.1f drawn tris / 1000 px)", s[0]->sphere, curve_tri(s[0]) / s[0]->span,
                        curve_dens(s[0]));
            } else {
                double r0 = log(curve_tri(s[c - 1]) / s[c - 1]->span), r1 = log(curve_tri(s[c]) / s[c]->span);
                double d0 = log(curve_dens(s[c - 1])), d1 = log(curve_dens(s[c]));
                double x = exp(d0 + (0 - r0) / (r1 - r0) * (d1 - d0));
                lo = fmin(lo, x), hi = fmax(hi, x), lsum += log(x), nx++;
                fprintf(o, "between %s (ratio %.2f) and %s (%.2f): ~%.1f drawn tris / 1000 covered px, one triangle per "
                           "~%.0f covered px",
                        s[c - 1]->sphere, exp(r0), s[c]->sphere, exp(r1), x, 1000.0 / x);
            }
        }
        xg[k] = nx ? exp(lsum / nx) : NAN;
        if (isfinite(lo) && 1000.0 / hi < 1000.0 / lo - 0.5)
            fprintf(o, ". Crossover at %.0f..%.0f covered px per drawn triangle", 1000.0 / hi, 1000.0 / lo);
        /* the two parts' own unit costs at the ends of the grid */
        const curve_pt *sp = NULL, *dn = NULL;
        for (int i = 0; i < n; i++) {
            if (strcmp(pts[i].method, ms[k])) continue;
            if (!sp || curve_dens(&pts[i]) < curve_dens(sp)) sp = &pts[i];
            if (!dn || curve_dens(&pts[i]) > curve_dens(dn)) dn = &pts[i];
        }
        fprintf(o, ". Span loop %.1f instr / covered px at the sparsest point (%s at %dx%d, %.0f px per triangle), %.1f "
                   "at the densest (%s at %dx%d, %.1f px per triangle); triangle + vertex part %.0f and %.0f instr per "
                   "drawn triangle there (%.0f and %.0f per mesh triangle).\n",
                sp->span / (double)sp->cov, sp->sphere, sp->w, sp->h, (double)sp->cov / (double)sp->drawn,
                dn->span / (double)dn->cov, dn->sphere, dn->w, dn->h, (double)dn->cov / (double)dn->drawn,
                curve_tri(sp) / (double)sp->drawn, curve_tri(dn) / (double)dn->drawn,
                sp->mesh_tri > 0 ? curve_tri(sp) / (double)sp->mesh_tri : NAN,
                dn->mesh_tri > 0 ? curve_tri(dn) / (double)dn->mesh_tri : NAN);
    }
    /* the summary: crossover per method against its per-pixel and per-triangle costs */
    fprintf(o, "\nIn short (geometric mean over the viewports where the crossover falls within the grid; costs over all "
               "points):");
    for (int k = 0; k < nm; k++) {
        double t0 = INFINITY, t1 = 0, p0 = INFINITY, p1 = 0;
        for (int i = 0; i < n; i++) {
            if (strcmp(pts[i].method, ms[k])) continue;
            double t = curve_tri(&pts[i]) / (double)pts[i].drawn, q = pts[i].span / (double)pts[i].cov;
            t0 = fmin(t0, t), t1 = fmax(t1, t), p0 = fmin(p0, q), p1 = fmax(p1, q);
        }
        fprintf(o, "%s %s", k ? ";" : "", ms[k]);
        if (isnan(xg[k])) fprintf(o, " has no crossover within the grid");
        else fprintf(o, " crosses over at one drawn triangle per ~%.0f covered px", 1000.0 / xg[k]);
        fprintf(o, " (span loop %.0f..%.0f instr / covered px, triangle + vertex part %.0f..%.0f instr / drawn "
                   "triangle)", p0, p1, t0, t1);
    }
    fprintf(o, ". The crossover is where span loop per covered px x covered px per triangle = triangle + vertex part "
               "per triangle");
    /* against the first method: the densest point's per-triangle cost, the sparsest point's
     * per-pixel cost, the crossover */
    const curve_pt *d0 = NULL, *s0 = NULL;
    for (int i = 0; i < n; i++) {
        if (strcmp(pts[i].method, ms[0])) continue;
        if (!d0 || curve_dens(&pts[i]) > curve_dens(d0)) d0 = &pts[i];
        if (!s0 || curve_dens(&pts[i]) < curve_dens(s0)) s0 = &pts[i];
    }
    for (int k = 1; k < nm; k++) {
        const curve_pt *dk = NULL, *sk = NULL;
        for (int i = 0; i < n; i++) {
            if (strcmp(pts[i].method, ms[k])) continue;
            if (!dk || curve_dens(&pts[i]) > curve_dens(dk)) dk = &pts[i];
            if (!sk || curve_dens(&pts[i]) < curve_dens(sk)) sk = &pts[i];
        }
        fprintf(o, "%s %s against %s: %.2fx the triangle + vertex part per drawn triangle at the densest point, %.2fx "
                   "the span loop per covered px at the sparsest",
                k == 1 ? ";" : ",", ms[k], ms[0], (curve_tri(dk) / (double)dk->drawn) / (curve_tri(d0) / (double)d0->drawn),
                (sk->span / (double)sk->cov) / (s0->span / (double)s0->cov));
        if (!isnan(xg[k]) && !isnan(xg[0])) fprintf(o, ", so its crossover comes at %.2fx the covered px per triangle", xg[0] / xg[k]);
    }
    fprintf(o, ".\n");
}

static const char *const auto_doc =
    "## The `auto` method\n\n"
    "`--method auto --max-error E` (qshade-sim `run` and `render`), or in C `qs_shade_opts.max_error_q8 = 256 E` "
    "(Q24.8, 256 = 1/255; 0 = the default 2/255) through `qs_target.opts`, or `qs_exec.opts` for scripts and CAN "
    "commands. Per triangle auto draws with the cheapest compiled-in method whose error bound for this triangle "
    "stays under E (`firmware/src/shade/auto/auto.c`):\n\n"
    "1. **Features** (`qshade/introspect.h`): the unit vertex normals; their spread s = 1 - min u_i.u_j; the vertex lighting "
    "(diffuse factor and specular term, also used by the Gouraud choices, which light the vertices themselves); the "
    "largest specular factor over the triangle p = peak^n: first a cap bound (the interpolated normals lie within "
    "the largest angle rho from the vertex nearest H, so N.H <= cos(theta - rho): one square root), and only when "
    "that leaves p above the lowest bin the peak search of adaptive / gouraud-highlight (`peak.c`: 1 when H lies in "
    "the cone of the normals, else the largest of the vertices and the edge maxima t*); n s; the extent and area "
    "of the triangle.\n"
    "2. **Bound of each candidate** = diffuse part D[method][size][s bin] kd max(C) / 255 + specular part "
    "S[method][size][n s bin][p bin] ks (+ the bound of `mat->spec` when it is an approximation, from "
    "`qs_specular_bound`) + for the methods that interpolate lit colours a product term max|dC| max|dF| / 3 "
    "(per-vertex colours times the diffuse factor) and a clamp term (the largest overshoot above 255 of an unclamped "
    "vertex colour). Lighting is linear in kd C and ks and the clamp is 1-Lipschitz, so the parts add.\n"
    "3. **Derived candidates**: gouraud-incr of the diffuse-only vertex colours (bound D + product + the whole "
    "dropped specular term p ks 255: with ks = 0 no specular is computed at all), and flat = the mean of the lit "
    "vertex colours (bound: gouraud-incr's + the largest distance of a vertex colour from the mean: flat where the "
    "colours agree).\n"
    "4. **Choice**: the cheapest candidate (x86 instructions t + a area, per format class) with bound + 1/4 step "
    "<= E; then every pixel is within E (a value within E - 1/4 of the exact one rounds to within E of the rounded "
    "exact one). The candidates are tried in order of per-triangle cost, each one's cost before its bound, so the "
    "dearer ones are ruled out by cost alone. A zero normal or normals outside a hemisphere (the interpolated "
    "normal may pass through 0): the safe method, phong-fd (phong's pixels; phong itself for the triangles it "
    "cannot bound), or phong without it. RGB565 targets skip gouraud-evenodd and gouraud-packed565, whose RGB565 "
    "kernels round differently from the measured RGB888 ones.\n"
    "5. **The gate**: the decision itself costs about 4,600 x86 instructions per triangle (measured by the table "
    "generator, `qs_auto_decide`). In a batch (the scene pipeline) `qs_draw_batch_begin` computes once the area up "
    "to which no candidate can save that much against the safe method ((t_safe - t_min) + (a_safe - a_min) area, "
    "the smallest t and a over the compiled-in candidates): about 23 px RGB888 with every method. Triangles up to "
    "it are drawn by the safe method without features or choice, so on dense meshes auto costs what phong-fd "
    "costs. Direct `qs_draw_*` calls (the 2-D scenes) always decide, and there phong-fd, whose measured cost is "
    "with its table, is no candidate.\n\n"
    "**The table** `firmware/src/shade/auto/auto_table.h` is generated by `make auto-table` (`sim/bench/auto_table.sh`, "
    "a few minutes; rerun it when methods change: it measures whatever is compiled in): callgrind of a cost probe "
    "per method and format (400 triangles of ~9 px, 12 of ~1900 px, drawn through one batch as the scene pipeline "
    "draws; t and a solved from the two) and of auto's decision alone on the same triangles, then random "
    "triangles (3..250 px, normal spread 0.002..1.4 rad, n = 1..1000, the centre normal inside, near and far from "
    "the highlight; `AUTO_SAMPLES`, default 8000) drawn by every method with a diffuse-only (kd 1) and a "
    "specular-only (ks 1) white material against the double reference: per bin the max of |output - reference| - "
    "1/2 (the output rounding, which the combined render adds once), in 1/16 step, made monotone over the bins "
    "(a measured bin takes the max of the measured bins below it, an unmeasured one the min of the measured ones "
    "above it, else it is never chosen). Bounds are measured maxima, not proofs: the unit test "
    "(`tests/unit/shade/test_auto.c`) asserts the budget E = 1, 2, 4, 8 on every pixel of sphere-bench frames 0 and 100 "
    "(each triangle alone), the three 2-D scenes at n = 1, 32, 1000 and 300 other random triangles, with the 1/4 "
    "step margin of auto's rule as the only slack. Memory: 1 + 48 + 216 bytes of table per candidate method "
    "(about 4 KB with every method).\n\n"
    "**Limits**: the bins stop at 250 px triangles (larger ones use the largest bin), the budget is defined on "
    "8-bit output (RGB565 allows a 565 level), and the cost model is x86 (on Cortex-M the order of the methods is "
    "mostly the same, see the count table).\n\n";

/* The peers table: llvmpipe from DIR/peer.tsv (bench.sh's peer step, sim/bench/peer_osmesa.c:
 * rows "llvmpipe MODEL whole covered instr_px frames cold_first", "# key=value" notes,
 * "# skip=WHY" when it did not run), TinyGL and small3dlib as quoted, every qshade row of
 * sphere-bench (RGB888) with its ratio to llvmpipe's model of the same kind. */
static void peers_section(FILE *o, const char *dir)
{
    typedef struct { double whole, cold, ipp; long cov; char frames[32]; bool have; } peer_row;
    peer_row pr[2]; /* gouraud, phong */
    memset(pr, 0, sizeof pr);
    char path[1024], line[1024], skip[512] = "", renderer[128] = "", version[128] = "", lpn[16] = "?";
    int threads = 0, depth_bits = 0;
    long q_sum = 0, rb_sum = 0, qs_sum = 0, only_one = 0, both = 0, time_s = -1, tris = 0, qs_drawn = 0;
    double img_mean[2] = {-1, -1};
    int img_max[2] = {-1, -1};
    snprintf(path, sizeof path, "%s/peer.tsv", dir);
    FILE *f = fopen(path, "r");
    if (!f) snprintf(skip, sizeof skip, "no %.400s (bench.sh's peer step did not run)", path);
    while (f && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = 0;
        char m[16], fr[32];
        double w, ipp, cold;
        long cov, q, rb, qs, b, u;
        int k, mx;
        if (sscanf(line, "llvmpipe %15s %lf %ld %lf %31s %lf", m, &w, &cov, &ipp, fr, &cold) == 6) {
            peer_row *r = &pr[strcmp(m, "phong") == 0];
            r->whole = w, r->cov = cov, r->ipp = ipp, r->cold = cold, r->have = true;
            snprintf(r->frames, sizeof r->frames, "%s", fr);
        } else if (!strncmp(line, "# skip=", 7)) snprintf(skip, sizeof skip, "%.511s", line + 7);
        else if (!strncmp(line, "# renderer=", 11)) snprintf(renderer, sizeof renderer, "%.127s", line + 11);
        else if (!strncmp(line, "# version=", 10)) snprintf(version, sizeof version, "%.127s", line + 10);
        else if (sscanf(line, "# threads=%d depth_bits=%d lp_num_threads=%15s", &threads, &depth_bits, lpn) == 3) continue;
        else if (sscanf(line, "# covered model=%15s frame=%d query=%ld readback=%ld qshade=%ld tris=%ld qshade_drawn=%ld", m,
                        &k, &q, &rb, &qs, &b, &u) == 7) {
            if (!strcmp(m, "gouraud")) /* phong draws the same triangles */
                q_sum += q, rb_sum += rb, qs_sum += qs, tris += b, qs_drawn += u;
        } else if (sscanf(line, "# image model=%15s frame=%d both=%ld only_one=%ld mean_abs=%lf max_abs=%d", m, &k, &b, &u,
                          &w, &mx) == 6) {
            int i = strcmp(m, "phong") == 0;
            img_mean[i] = w > img_mean[i] ? w : img_mean[i], img_max[i] = mx > img_max[i] ? mx : img_max[i];
            only_one += u, both += i ? 0 : b;
        } else sscanf(line, "# time_s=%ld", &time_s);
    }
    if (f) fclose(f);
    bool have = pr[0].have && pr[1].have && !skip[0];
    if (!have && !skip[0]) snprintf(skip, sizeof skip, "%.400s has no llvmpipe rows", path);
    fprintf(o, "\n## Peers on sphere-bench\n\n");
    if (have) {
        double n_fr = 1; /* frames in the warm figure; their list "0,1" printed "0, 1" */
        char fl[64];
        size_t nl = 0;
        for (const char *c = pr[0].frames; *c && nl + 3 < sizeof fl; c++) {
            n_fr += *c == ',';
            fl[nl++] = *c;
            if (*c == ',') fl[nl++] = ' ';
        }
        fl[nl] = 0;
        fprintf(o, "**llvmpipe** is measured in this run (`sim/bench/peer_osmesa.c`, the peer step of bench.sh): "
                   "renderer `%s`, GL `%s`, through OSMesa, 320x240 RGBA8, %d-bit depth, depth test on; one thread: "
                   "`LP_NUM_THREADS=%s` (llvmpipe then rasterizes in the calling thread and starts none; the process "
                   "had %d; with 1 it starts a rasterizer thread, whose work, most of the frame, a callgrind count "
                   "of the calling thread misses). It draws qshade's triangles of frame%s %s (`qshade-trade tris`: "
                   "the front faces after the vertex pass, from its double twin in `sim/ref_scene.h`: the same inputs, positions on "
                   "the same 1/16 px grid, the same cull; %ld pieces, qshade's rasterizer got %ld, the difference "
                   "being pieces without a pixel row, which qshade rejects first, or edge-on slivers) in pixel space "
                   "(glOrtho, screen-linear interpolation as qshade's): *Gouraud* = fixed function, `GL_SMOOTH`, the "
                   "exact lit vertex colours; *per-pixel Blinn-Phong* = a GLSL fragment shader of qshade's formula "
                   "(the interpolated normal normalized per pixel, the interpolated base colour, the scene's L and "
                   "H, ka .2 kd .8 ks .5 n 32). Whole frame = glClear of colour and depth + glDrawArrays from client "
                   "arrays + glFinish, counted by callgrind on the second pass over the frames: the first pass "
                   "JIT-compiles llvmpipe's variants (its first frame: %.0f M instructions for Gouraud, %.0f M for "
                   "Phong, about %.0f and %.0f warm frames) and is not counted. llvmpipe's frame has no vertex "
                   "transform, lighting or culling (it gets their results); qshade's has.\n\n",
                renderer, version, depth_bits, lpn, threads, n_fr > 1 ? "s" : "", fl, tris, qs_drawn,
                pr[0].cold / 1e6, pr[1].cold / 1e6, pr[0].cold * n_fr / pr[0].whole, pr[1].cold * n_fr / pr[1].whole);
        fprintf(o, "Checks: covered pixels by occlusion query (`GL_SAMPLES_PASSED`) %ld, read back %ld, qshade's %ld. "
                   "Image against qshade's gouraud-incr / phong render of the same frame%s, over the %ld pixels both "
                   "cover: mean abs difference %.4f / %.4f per channel in 1/255 (max %d / %d), %ld pixels covered by "
                   "only one of the two. The peer step took %ld s, nearly all of it valgrind translating Mesa and "
                   "LLVM.\n\n",
                q_sum, rb_sum, qs_sum, n_fr > 1 ? "s" : "", both, img_mean[0], img_mean[1], img_max[0], img_max[1],
                only_one, time_s);
    } else
        fprintf(o, "**llvmpipe: not measured in this run**: %s.\n\n", skip);
    fprintf(o, "TinyGL and small3dlib: figures **quoted** in the issue (measured on this kind of machine with gcc -O2), "
               "not measured here. qshade's from this run (x86, callgrind, RGB888, whole frame including clear and vertex "
               "pass). *Ratio to llvmpipe* = qshade's instructions per covered pixel over llvmpipe's: flat and the "
               "Gouraud family against llvmpipe Gouraud, the Phong family, quadratic and auto (budgets against "
               "per-pixel Blinn-Phong) against llvmpipe per-pixel Blinn-Phong; below 1: fewer instructions than "
               "llvmpipe.\n\n| renderer | model | instr / covered px | ratio to llvmpipe |\n|---|---|---:|---:|\n"
               "| TinyGL (quoted) | Gouraud | ~90 | - |\n| small3dlib (quoted) | Gouraud | ~130 | - |\n");
    static const char *const pm[2] = {"Gouraud", "per-pixel Blinn-Phong"};
    for (int i = 0; i < 2; i++) {
        if (have) fprintf(o, "| llvmpipe (measured) | %s | %.1f | - |\n", pm[i], pr[i].ipp);
        else fprintf(o, "| llvmpipe | %s | not measured | - |\n", pm[i]);
    }
    const char *show[] = {"flat", "gouraud-incr", "gouraud-evenodd", "phong", "phong-segments", "phong-bisect", "phong-slerp",
                          "phong-pair", "phong-fd", "quadratic", "auto-e1", "auto-e2", "auto-e4", "auto-e8"};
    for (size_t i = 0; i < sizeof show / sizeof show[0]; i++) {
        const rec_t *x = rec_get("sphere-bench", "rgb888", show[i], false);
        int r = row_of(show[i]);
        if (!x || isnan(ipp(x)) || r < 0) continue;
        bool px = (qs_method_flags(rows[r].m) & (QS_MF_FAMILY_FLAT | QS_MF_FAMILY_GOURAUD)) == 0;
        fprintf(o, "| qshade | %s (max error %d/255) | %.1f |", show[i], x->max, ipp(x));
        cell(o, have ? ipp(x) / pr[px].ipp : NAN, "%.2f");
        fputc('\n', o);
    }
}

/* ---- report: Pareto plot labels -----------------------------------------------------------
 * Every row's name beside its point, moved up or down (with a leader line) until it overlaps no
 * other label and no marker, so that rows of nearly equal cost and error stay readable. The
 * plot's margins and ranges are fixed here, so data coordinates map to pixels exactly. */
enum { PARETO_W = 1000, PARETO_H = 640 };
#define PARETO_L 0.08
#define PARETO_R 0.97
#define PARETO_B 0.09
#define PARETO_T 0.93
typedef struct { double x, y, lx, ly; const char *name; int front; } pareto_pt;

static int pareto_cmp(const void *a, const void *b)
{
    const pareto_pt *p = a, *q = b;
    return p->x < q->x ? -1 : p->x > q->x ? 1 : p->y > q->y ? -1 : p->y < q->y;
}

static void pareto_place(pareto_pt *pt, int n, double xr[2], double yr[2])
{
    double x0 = 1e30, x1 = 0, y1 = 1;
    for (int i = 0; i < n; i++) {
        if (pt[i].x < x0) x0 = pt[i].x;
        if (pt[i].x > x1) x1 = pt[i].x;
        if (pt[i].y > y1) y1 = pt[i].y;
    }
    if (n == 0) x0 = 10, x1 = 1000;
    xr[0] = pow(10, floor(log10(x0))), xr[1] = pow(10, ceil(log10(x1 * 1.6))); /* room for labels */
    yr[0] = 0.4, yr[1] = pow(10, ceil(log10(y1 * 1.3)));
    const double aw = (PARETO_R - PARETO_L) * PARETO_W, ah = (PARETO_T - PARETO_B) * PARETO_H;
    const double lx0 = log10(xr[0]), lxs = aw / (log10(xr[1]) - lx0), ly0 = log10(yr[0]), lys = ah / (log10(yr[1]) - ly0);
    qsort(pt, (size_t)n, sizeof *pt, pareto_cmp);
    enum { LINE_PX = 11, CHAR_PX = 5, MAX_BOX = 2 * MAX_ROWS };
    double box[MAX_BOX][4]; /* x0 y0 x1 y1 in pixels, y up */
    int nb = 0;
    for (int i = 0; i < n && nb < MAX_BOX; i++) { /* the markers */
        double px = (log10(pt[i].x) - lx0) * lxs, py = (log10(pt[i].y) - ly0) * lys;
        box[nb][0] = px - 4, box[nb][1] = py - 4, box[nb][2] = px + 4, box[nb][3] = py + 4, nb++;
    }
    for (int i = 0; i < n; i++) {
        double px = (log10(pt[i].x) - lx0) * lxs, py = (log10(pt[i].y) - ly0) * lys;
        double wpx = (double)strlen(pt[i].name) * CHAR_PX + 4, best = py + 6;
        for (int k = 0; k < 40; k++) { /* 0, +1, -1, +2, -2 ... lines from the point */
            double dy = (k % 2 ? 1 : -1) * (double)((k + 1) / 2) * LINE_PX, y = py + 6 + dy;
            bool clear = y >= 0 && y + LINE_PX <= ah;
            for (int b = 0; b < nb && clear; b++)
                if (px + 6 < box[b][2] && px + 6 + wpx > box[b][0] && y < box[b][3] && y + LINE_PX > box[b][1]) clear = false;
            if (clear) { best = y; break; }
        }
        if (nb < MAX_BOX) box[nb][0] = px + 6, box[nb][1] = best, box[nb][2] = px + 6 + wpx, box[nb][3] = best + LINE_PX, nb++;
        pt[i].lx = pow(10, lx0 + (px + 6) / lxs);
        pt[i].ly = pow(10, ly0 + (best + LINE_PX / 2.0) / lys);
    }
}

static int report_main(int argc, char **argv)
{
    const char *dir = NULL, *docs = NULL, *plots = NULL, *arm = NULL;
    const char *curve = NULL; /* --curve: cost_curve.sh's curve.tsv */
    bool quick = false;
    static const struct option longopts[] = {
        {"dir", required_argument, NULL, O_DIR}, {"docs", required_argument, NULL, O_DOCS},
        {"plots", required_argument, NULL, O_PLOTS}, {"arm", required_argument, NULL, O_ARM},
        {"curve", required_argument, NULL, O_CURVE}, {"quick", no_argument, NULL, O_QUICK}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "report", usage_report_all, "", longopts);
    PARSE_LOOP(cl, argc, argv, case O_DIR: dir = cl.arg; break; case O_DOCS: docs = cl.arg; break;
               case O_PLOTS: plots = cl.arg; break; case O_ARM: arm = cl.arg; break;
               case O_CURVE: curve = cl.arg; break; case O_QUICK: quick = true; break;);
    if (!dir || !docs || !plots) return qsim_cli_usage_error(&cl, "missing --dir DIR, --docs FILE.md or --plots DIR");
    char sc[64], fm[16], rw[64];
    FILE *f = open_in(dir, "acc.tsv");
    if (!f) { fprintf(stderr, "qshade-trade: no %s/acc.tsv\n", dir); return 1; }
    int mx, fr, ml;
    double mean, psnr;
    long o1, o4, px, cd, oe, ooe;
    while (fscanf(f, "%63s %15s %63s %d %lf %lf %ld %ld %ld %ld %ld %ld %d %d", sc, fm, rw, &mx, &mean, &psnr, &o1, &o4, &px, &cd,
                  &oe, &ooe, &fr, &ml) == 14) {
        rec_t *r = rec_get(sc, fm, rw, true);
        if (!r) break;
        r->have_acc = true, r->max = mx, r->mean = mean, r->psnr = psnr, r->over1 = o1, r->over4 = o4, r->px = px;
        r->cover_diff = cd, r->over_e = oe, r->own_over_e = ooe, r->max_lvl = ml;
    }
    fclose(f);
    if ((f = open_in(dir, "wall.tsv"))) {
        double ms, ratio;
        int reps;
        while (fscanf(f, "%63s %15s %63s %lf %lf %d", sc, fm, rw, &ms, &ratio, &reps) == 6) {
            rec_t *r = rec_get(sc, fm, rw, true);
            if (r) r->have_wall = true, r->wall = ratio, r->wall_ms = ms;
        }
        fclose(f);
    }
    if ((f = open_in(dir, "cg.tsv"))) {
        double w, sp;
        long cov;
        int nf;
        while (fscanf(f, "%63s %15s %63s %lf %lf %ld %d", sc, fm, rw, &w, &sp, &cov, &nf) == 7) {
            rec_t *r = rec_get(sc, fm, rw, true);
            if (r) r->have_cg = true, r->whole = w, r->span = sp, r->cov_cg = cov;
        }
        fclose(f);
    }
    read_arm(arm);
    char info[4096] = "";
    {
        char path[1024];
        snprintf(path, sizeof path, "%s/info.txt", dir);
        FILE *fi = fopen(path, "r");
        if (fi) {
            size_t k = fread(info, 1, sizeof info - 1, fi);
            info[k] = 0;
            fclose(fi);
        }
    }
    FILE *o = fopen(docs, "w");
    if (!o) { fprintf(stderr, "qshade-trade: cannot write %s\n", docs); return 1; }
    const char *pl = strrchr(plots, '/') ? strrchr(plots, '/') + 1 : plots; /* relative to the docs */
    fprintf(o, "# The speed/accuracy trade\n\n"
               "Generated by `make bench` (`sim/bench/bench.sh`, `sim/tools/qshade_trade.c`): every number "
               "below is measured by that run%s. Do not edit by hand: rerun.\n\n",
            quick ? " (**--quick**: three scenes, one frame, few repetitions: a smoke test, not the report)" : "");
    fprintf(o, "Run:\n```\n%s```\n\n", info);
    fprintf(o, "## How it is measured\n\n"
               "- **Rows**: every compiled-in method (`qs_method_available`, in enum order) and `auto` at budgets "
               "E = 1, 2, 4, 8 (`--method auto --max-error E`, `qs_shade_opts.max_error_q8 = 256 E`).\n"
               "- **Accuracy**: the firmware image against the double-precision per-pixel Blinn-Phong reference of the "
               "same fixed-point inputs (`sim/ref_scene.h` for 3-D, `qsim_ref_ptri_truth` for 2-D) quantized into the "
               "same format, over the pixels both cover: max and mean abs error in 1/255 (of the RGB8 read-back: one "
               "RGB565 level is 8/255 for R and B, 4/255 for G), PSNR, pixels with some channel off by more than 1 and "
               "more than 4. 3-D scenes: frames 0, 50, 100, 150 (sphere-bench) or 0, 37 (the others), pooled.\n"
               "- **x86 instructions per covered pixel** (callgrind, deterministic): one process per scene and format "
               "runs every row in `trade_row` (`--toggle-collect=trade_row --dump-after=trade_row`: one profile per "
               "row and frame); *whole frame* = clear + (3-D: vertex pass, z clear) + every draw; *span loop* = every "
               "span callback of the rasterizer's walker (`callgrind_lib.sh`), so per-span work of a method counts, "
               "its triangle setup does not. 3-D: frames 0 and 1.\n"
               "- **Wall time**: median over repetitions of one frame per row, the rows interleaved frame by frame "
               "(rotated each repetition), as a ratio to `gouraud-incr` measured in the same loop. The machine is "
               "shared: treat ratios within about 10 %% as equal.\n"
               "- **Cortex-M4 / M0+**: instructions per covered pixel of sphere-bench frame 0 (RGB565, z-buffer) "
               "from `make count-arm` (QEMU plugin, docs/firmware-targets.md), where its table exists: *span* = the "
               "fitted per-pixel cost a, *frame* = the whole frame in one band / in 15 bands of 16 rows.\n"
               "- **Memory**: `-fstack-usage` of each method's entry function (its triangle state lives there) and "
               "of its span functions, and the static sections of its object file (tables).\n\n");
    fputs(auto_doc, o);
    fprintf(o, "## Scenes\n\n| scene | what |\n|---|---|\n");
    for (int s = 0; s < N_SCENES; s++)
        if (!quick || scene_quick(s)) fprintf(o, "| `%s` | %s |\n", scene_defs[s].name, scene_defs[s].what);
    fprintf(o, "\n320x240 each; light (-0.4, 0.5, 1), viewer (0, 0, 1), ka .2 kd .8 ks .5; the 3-D scenes through "
               "`qs_scene_prepare` / `qs_scene_draw` with back faces culled and the z-buffer on.\n\n");

    /* ---- full tables per scene ---- */
    fprintf(o, "## Results\n\nPer scene and format; **P** marks the Pareto front of whole-frame instructions against max "
               "error (no other row is cheaper and at least as accurate).\n");
    const char *fmts[2] = {"rgb888", "rgb565"};
    for (int s = 0; s < N_SCENES; s++) {
        if (quick && !scene_quick(s)) continue;
        const char *scn = scene_defs[s].name;
        for (int fi = 0; fi < 2; fi++) {
            fprintf(o, "\n### %s, %s\n\n| row | P | instr/px whole | instr/px span | wall / gouraud-incr | max | mean | PSNR dB | px > 1 | px > 4 |%s\n"
                       "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|%s\n",
                    scn, fmts[fi], fi ? " max 565 levels |" : "", fi ? "---:|" : "");
            for (int r = 0; r < n_rows; r++) {
                const rec_t *x = rec_get(scn, fmts[fi], rows[r].name, false);
                if (!x) continue;
                fprintf(o, "| %s | %s |", rows[r].name, strncmp(rows[r].name, "auto", 4) && on_front(scn, fmts[fi], x) ? "P" : "");
                cell(o, ipp(x), "%.1f");
                cell(o, spp(x), "%.1f");
                cell(o, x->have_wall ? x->wall : NAN, "%.2f");
                fprintf(o, " %d | %.3f | %.1f | %ld | %ld |", x->max, x->mean, x->psnr, x->over1, x->over4);
                if (fi) fprintf(o, " %d |", x->max_lvl);
                fprintf(o, "\n");
            }
        }
        /* the plot: cost against max error, RGB888 */
        char dat[1024], gp[1024];
        snprintf(dat, sizeof dat, "%s/pareto-%s.dat", plots, scn);
        snprintf(gp, sizeof gp, "%s/pareto-%s.gp", plots, scn);
        FILE *d = fopen(dat, "w"), *g = fopen(gp, "w");
        if (!d || !g) return 1;
        pareto_pt pts[MAX_ROWS];
        int np = 0;
        for (int r = 0; r < n_rows; r++) {
            const rec_t *x = rec_get(scn, "rgb888", rows[r].name, false);
            if (x && !isnan(ipp(x)) && x->have_acc) {
                pts[np].x = ipp(x), pts[np].y = x->max < 0.5 ? 0.5 : x->max, pts[np].name = rows[r].name;
                pts[np].front = strncmp(rows[r].name, "auto", 4) && on_front(scn, "rgb888", x);
                np++;
            }
        }
        double xr[2], yr[2];
        pareto_place(pts, np, xr, yr);
        fprintf(d, "# instr/px whole frame, max error (1/255; 0 drawn at 0.5), row, on the front, label x, label y\n");
        for (int k = 0; k < np; k++)
            fprintf(d, "%.2f %g %s %d %.4g %.4g\n", pts[k].x, pts[k].y, pts[k].name, pts[k].front, pts[k].lx, pts[k].ly);
        fclose(d);
        fprintf(g, "# SPDX-License-Identifier: MIT\nset terminal pngcairo size %d,%d font ',9'\nset output '%s/pareto-%s.png'\n"
                   "set title '%s, RGB888: cost against max error (Pareto front of the fixed methods in red)'\n"
                   "set xlabel 'x86 instructions per covered pixel, whole frame (log)'\nset ylabel 'max abs error (1/255, log; 0 drawn at 0.5)'\n"
                   "set logscale xy\nset grid\nset key off\nset xrange [%g:%g]\nset yrange [%g:%g]\n"
                   "set lmargin at screen %g; set rmargin at screen %g; set bmargin at screen %g; set tmargin at screen %g\n"
                   "plot '< grep -v \"^#\" %s | awk \"\\$4==1\" | sort -g' u 1:2 w lp lc rgb 'red' lw 2 pt 7, "
                   "'%s' u 1:2 w p pt 6 lc rgb 'blue', '' u 1:2:($5-$1):($6-$2) w vectors nohead lc rgb '#b0b0b0', "
                   "'' u 5:6:3 w labels left offset 0.2,0 font ',7'\n",
                PARETO_W, PARETO_H, plots, scn, scn, xr[0], xr[1], yr[0], yr[1], PARETO_L, PARETO_R, PARETO_B, PARETO_T, dat, dat);
        fclose(g);
        run_gnuplot(gp);
        fprintf(o, "\n![%s: cost against max error](%s/pareto-%s.png)\n", scn, pl, scn);
    }

    /* ---- Cortex-M ---- */
    fprintf(o, "\n## Cortex-M4 and M0+ (sphere-bench frame 0, RGB565, `make count-arm`)\n\n");
    if (!n_arms) fprintf(o, "No count-arm table was found in this run (`make count-arm`, or `make bench BENCH_ARGS=--arm`).\n");
    else {
        fprintf(o, "| method | M4 span /px | M4 frame /px (1 band) | M4 frame /px (15 bands) | M0+ span /px | M0+ frame /px (1 band) | M0+ frame /px (15 bands) |\n|---|---:|---:|---:|---:|---:|---:|\n");
        for (int r = 0; r < n_rows; r++) {
            const arm_t *a4 = arm_get("m4", rows[r].name), *a0 = arm_get("m0plus", rows[r].name);
            if (!a4 && !a0) continue;
            fprintf(o, "| %s |", rows[r].name);
            cell(o, a4 ? a4->a : NAN, "%.1f"), cell(o, a4 ? a4->px1 : NAN, "%.0f"), cell(o, a4 ? a4->px15 : NAN, "%.0f");
            cell(o, a0 ? a0->a : NAN, "%.1f"), cell(o, a0 ? a0->px1 : NAN, "%.0f"), cell(o, a0 ? a0->px15 : NAN, "%.0f");
            fprintf(o, "\n");
        }
        fprintf(o, "\nMethods missing here were not in the count image when `make count-arm` ran (its table is read, "
                   "not rerun: rerun `make count-arm` after adding methods).\n");
    }

    /* ---- cost curve ---- */
    report_curve(o, curve, plots, pl);

    /* ---- auto ---- */
    fprintf(o, "\n## auto against its budget\n\n"
               "For each scene, format and budget E: auto's max error, the pixels over E (RGB565: pixels more than one "
               "565 level off, which is what any E <= 8 allows after the reference's own rounding to 565) and, of "
               "those, the ones where exact `phong` is over E too (the reference's inputs round differently from the "
               "pipeline's: a property of the scene, not of auto); then auto's cost and the cheapest fixed method whose "
               "max error on this scene meets E, with its cost (whole frame, x86).\n\n"
               "| scene | format | E | auto max | px over E | of them also phong | auto instr/px | cheapest fixed meeting E | its instr/px | auto / it |\n"
               "|---|---|---:|---:|---:|---:|---:|---|---:|---:|\n");
    long own_total = 0;
    for (int s = 0; s < N_SCENES; s++) {
        if (quick && !scene_quick(s)) continue;
        for (int fi = 0; fi < 2; fi++)
            for (int e = 1; e <= 8; e *= 2) {
                char rn[32];
                snprintf(rn, sizeof rn, "auto-e%d", e);
                const rec_t *x = rec_get(scene_defs[s].name, fmts[fi], rn, false);
                if (!x) continue;
                const rec_t *c = cheapest_meeting(scene_defs[s].name, fmts[fi], e);
                own_total += x->own_over_e;
                fprintf(o, "| %s | %s | %d | %d | %ld | %ld |", scene_defs[s].name, fmts[fi], e, fi ? x->max_lvl : x->max,
                        x->over_e, x->over_e - x->own_over_e);
                cell(o, ipp(x), "%.1f");
                fprintf(o, " %s |", c ? c->row : "none");
                cell(o, c ? ipp(c) : NAN, "%.1f");
                cell(o, c ? ipp(x) / ipp(c) : NAN, "%.2f");
                fprintf(o, "\n");
            }
    }
    fprintf(o, "\n(RGB565 rows show the max error in 565 levels.) Pixels over budget where exact phong is within it: "
               "**%ld** in all. ", own_total);
    fprintf(o, "auto's choices per triangle on the 2-D scenes (`choice.tsv`):\n\n");
    if ((f = open_in(dir, "choice.tsv"))) {
        char line[512];
        fprintf(o, "| scene | format | row | method chosen | triangles |\n|---|---|---|---|---:|\n");
        while (fgets(line, sizeof line, f)) {
            line[strcspn(line, "\n")] = 0;
            fprintf(o, "| ");
            for (char *c2 = line; *c2; c2++) {
                if (*c2 == '\t') fputs(" | ", o);
                else fputc(*c2, o);
            }
            fprintf(o, " |\n");
        }
        fclose(f);
    }

    /* ---- claims ---- */
    const rec_t *sb_ph = rec_get("sphere-bench", "rgb888", "phong", false), *sb_sl = rec_get("sphere-bench", "rgb888", "phong-slerp", false);
    const rec_t *sb_in = rec_get("sphere-bench", "rgb888", "gouraud-incr", false), *sb_si = rec_get("sphere-bench", "rgb888", "gouraud-sierpinski", false);
    const rec_t *sb_eo = rec_get("sphere-bench", "rgb888", "gouraud-evenodd", false);
    const rec_t *ti_in = rec_get("tri-inside", "rgb888", "gouraud-incr", false), *ti_si = rec_get("tri-inside", "rgb888", "gouraud-sierpinski", false);
    const rec_t *ti_eo = rec_get("tri-inside", "rgb888", "gouraud-evenodd", false);
    const rec_t *te_in = rec_get("tri-edge", "rgb888", "gouraud-incr", false), *te_hl = rec_get("tri-edge", "rgb888", "gouraud-highlight", false);
    const rec_t *ti_ph = rec_get("tri-inside", "rgb888", "phong", false), *ti_sl = rec_get("tri-inside", "rgb888", "phong-slerp", false);
    fprintf(o, "\n## The paper's claims\n\n| claim | measured (this run) | verdict |\n|---|---|---|\n");
    {
        double sp1 = sb_ph && sb_sl ? 1.0 - spp(sb_sl) / spp(sb_ph) : NAN, sp2 = ti_ph && ti_sl ? 1.0 - spp(ti_sl) / spp(ti_ph) : NAN;
        fprintf(o, "| P4: the slerp recurrence makes Phong up to 40 %% faster | span loop of phong-slerp vs phong: "
                   "%.0f %% faster on sphere-bench (%.1f vs %.1f instr/px), %.0f %% on tri-inside (long spans); wall "
                   "ratio to phong on sphere-bench %.2f; max error %d and %d | %s (holds: >= 36 %%, partly: >= 10 %%, "
                   "on the better scene) |\n",
                100 * sp1, spp(sb_sl), spp(sb_ph), 100 * sp2,
                sb_sl && sb_ph && sb_sl->have_wall && sb_ph->have_wall ? sb_sl->wall / sb_ph->wall : NAN, sb_sl ? sb_sl->max : -1,
                ti_sl ? ti_sl->max : -1, verdict(fmax(sp1, sp2), 0.36, 0.10, true));
    }
    {
        unsigned c1, c3, m1, m3, c1l, c3l, m1l, m3l;
        double w1, w3, w1l, w3l;
        spec_claim(QS_SPEC_COSK1_SQRT, &w1, &c1, &m1), spec_claim(QS_SPEC_COSK3_SQRT, &w3, &c3, &m3);
        spec_claim(QS_SPEC_COSK1_LIN, &w1l, &c1l, &m1l), spec_claim(QS_SPEC_COSK3_LIN, &w3l, &c3l, &m3l);
        fprintf(o, "| P1: cos^k(c g) approximates cos^n g within 3 %% with k = 1 and 3 | max abs error over t in [0, 1] "
                   "(4097 points), worst over n = 1..1000: k = 1 %.3f, k = 3 %.3f with c = sqrt(n/k); %.3f and %.3f with "
                   "c = n/k. Within 0.03 for %u of the 1000 n (largest %u) with k = 1 and %u (largest %u) with k = 3 "
                   "(sqrt); %u / %u with c = n/k. Relative errors in docs/specular.md | %s |\n",
                w1, w3, w1l, w3l, c1, m1, c3, m3, c1l, c3l,
                fmin(w1, w3) <= 0.03 ? "holds" : (c1 + c3 > 0) ? "holds partly: only for small n near k" : "does not hold");
    }
    {
        double r1 = sb_in && sb_si ? ipp(sb_in) / ipp(sb_si) : NAN, r2 = ti_in && ti_si ? ipp(ti_in) / ipp(ti_si) : NAN;
        fprintf(o, "| G2: the Sierpinski split speeds Gouraud up (four lanes) | scalar x86, whole frame gouraud-incr / "
                   "sierpinski: %.2fx on sphere-bench, %.2fx on tri-inside (one 24,000 px triangle); the lanes run one "
                   "after the other here, values bit-identical; a 4-lane estimate is in docs/gouraud-family.md | %s on "
                   "a scalar CPU |\n",
                r1, r2, verdict(fmax(r1, r2), 1.5, 1.05, true));
    }
    {
        double r1 = sb_in && sb_eo ? spp(sb_in) / spp(sb_eo) : NAN, r2 = ti_in && ti_eo ? spp(ti_in) / spp(ti_eo) : NAN;
        const arm_t *a = arm_get("m4", "gouraud-incr"), *b = arm_get("m4", "gouraud-evenodd");
        fprintf(o, "| G3: even/odd pixels in one register double the span speed | span loop gouraud-incr / evenodd: "
                   "%.2fx on sphere-bench, %.2fx on tri-inside (x86) | %s (holds: >= 1.8x, partly: >= 1.1x) |\n",
                r1, r2, verdict(fmax(r1, r2), 1.8, 1.1, true));
        if (a && b) {
            fprintf(o, "| G3 on Cortex-M4 | fitted per-pixel cost a: gouraud-incr %.1f, evenodd %.1f instructions: %.2fx | %s |\n",
                    a->a, b->a, a->a / b->a, verdict(a->a / b->a, 1.8, 1.1, true));
        }
    }
    {
        double g = te_in && te_hl ? 1.0 - (double)te_hl->max / (double)te_in->max : NAN;
        fprintf(o, "| G4: splitting at edge highlights improves quality | tri-edge: max error %d -> %d, mean %.2f -> %.2f "
                   "(gouraud-incr -> gouraud-highlight), cost %.1f -> %.1f instr/px | %s (holds: max error at least "
                   "halved, partly: reduced by 20 %%) |\n",
                te_in ? te_in->max : -1, te_hl ? te_hl->max : -1, te_in ? te_in->mean : NAN, te_hl ? te_hl->mean : NAN,
                ipp(te_in), ipp(te_hl), verdict(g, 0.5, 0.2, true));
    }

    /* ---- peers ---- */
    peers_section(o, dir);

    /* ---- memory ---- */
    fprintf(o, "\n## Memory\n\nStack frame (bytes, x86-64 gcc -O2 `-fstack-usage`) of each method's entry "
               "`qs_shade_<name>` (holds the triangle state: planes, setup) and the largest other function of its "
               "file (the span function with its run state, or helpers); static sections of the file's object "
               "(tables; the shared span/plane code is not counted). Cortex-M frames are smaller (4-byte pointers).\n\n"
               "| method | file | entry frame | largest other frame (function) | rodata + data + bss |\n|---|---|---:|---|---:|\n");
    if ((f = open_in(dir, "stack.tsv"))) {
        typedef struct { char file[64], fn[96]; long b; } su_t;
        static su_t su[512];
        int nsu = 0;
        char fl[64], fn[96];
        long b;
        while (nsu < 512 && fscanf(f, "%63s %95s %ld", fl, fn, &b) == 3)
            snprintf(su[nsu].file, 64, "%s", fl), snprintf(su[nsu].fn, 96, "%s", fn), su[nsu].b = b, nsu++;
        fclose(f);
        for (int m = 0; m < QS_METHOD_COUNT; m++) {
            if (!qs_method_available((qs_method)m)) continue;
            char want[96];
            snprintf(want, sizeof want, "qs_shade_%s", qs_method_name((qs_method)m));
            for (char *c2 = want; *c2; c2++)
                if (*c2 == '-') *c2 = '_';
            int e = -1;
            for (int i = 0; i < nsu; i++)
                if (!strcmp(su[i].fn, want)) e = i;
            if (e < 0) continue;
            int other = -1;
            for (int i = 0; i < nsu; i++)
                if (i != e && !strcmp(su[i].file, su[e].file) && (other < 0 || su[i].b > su[other].b)) other = i;
            long sect = 0;
            FILE *fs = open_in(dir, "sections.tsv");
            long r1, d1, b1;
            while (fs && fscanf(fs, "%63s %ld %ld %ld", fl, &r1, &d1, &b1) == 4)
                if (!strcmp(fl, su[e].file)) sect = r1 + d1 + b1;
            if (fs) fclose(fs);
            fprintf(o, "| %s | %s | %ld |", qs_method_name((qs_method)m), su[e].file, su[e].b);
            if (other >= 0) fprintf(o, " %ld (`%s`) |", su[other].b, su[other].fn);
            else fprintf(o, " - |");
            fprintf(o, " %ld |\n", sect);
        }
    }
    fprintf(o, "\nauto adds its decision (features: 3 unit normals, vertex terms; about 100 bytes of locals) to the "
               "chosen method's frame, and its generated table `auto_table.h` (its rodata above).\n");

    /* ---- crops ---- */
    fprintf(o, "\n## Highlight crops\n\nAround the brightest reference pixel (160 x 120 px), RGB888, tiles left to "
               "right, top to bottom: ");
    for (int r = 0; r < n_rows; r++) fprintf(o, "%s%s", r ? ", " : "", rows[r].name);
    fprintf(o, ", then the reference.\n\n");
    for (int s = 0; s < N_SCENES; s++) {
        if (quick && !scene_quick(s)) continue;
        if (!scene_defs[s].two_d && strcmp(scene_defs[s].name, "sphere-n100")) continue;
        crops_labelled(dir, plots, scene_defs[s].name);
        fprintf(o, "### %s\n\n![%s crops](%s/crops-%s.png)\n\n", scene_defs[s].name, scene_defs[s].name, pl, scene_defs[s].name);
    }
    fclose(o);
    return 0;
}

static int scenes_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"quick", no_argument, NULL, O_QUICK}, OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "scenes", usage_scenes_all, "", longopts);
    bool quick = false;
    PARSE_LOOP(cl, argc, argv, case O_QUICK: quick = true; break;);
    for (int s = 0; s < N_SCENES; s++)
        if (!quick || scene_quick(s)) printf("%s\n", scene_defs[s].name);
    return 0;
}

static int rows_main(int argc, char **argv)
{
    static const struct option longopts[] = {OPT_END};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-trade", "rows", usage_rows_all, "", longopts);
    PARSE_LOOP(cl, argc, argv, );
    for (int r = 0; r < n_rows; r++) printf("%s\n", rows[r].name);
    return 0;
}

int main(int argc, char **argv)
{
    rows_init();
    static const qsim_cli_cmd cmds[] = {
        {"measure", measure_main}, {"frame", frame_main}, {"tris", tris_main}, {"scenes", scenes_main},
        {"rows", rows_main}, {"autocost", autocost_main}, {"autotable", autotable_main}, {"report", report_main}};
    return qsim_cli_dispatch(argc, argv, "qshade-trade", usage, cmds, sizeof cmds / sizeof cmds[0], NULL);
}
