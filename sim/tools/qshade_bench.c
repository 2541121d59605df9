/* SPDX-License-Identifier: MIT */
/* qshade-bench - fixed, deterministic scene for instruction-count benchmarks (callgrind).
 *
 *   qshade-bench --method flat|gouraud|gouraud-incr|phong --format rgb888|rgb565 --frames N
 *                [--png FILE]   (write the last frame, for looking at the scene)
 *
 * Scene: a 320x240 frame (dither off) completely covered by a lit height-field mesh: a 40 x 25
 * grid of cells, two triangles each (2000 ptri), interior vertices jittered by up to +-2.5 px
 * and the cell diagonal chosen at random (LCG, fixed seed), smooth per-vertex normals from the
 * analytic gradient of a sum of polynomial bumps. Light (-0.4, 0.5, 1), viewer (0, 0, 1),
 * ka 0.2 kd 0.8 ks 0.5 n 32, white. Only +, *, / and sqrt in double (IEEE, exact rounding),
 * so the mesh is bit-identical on every host.
 *
 * Work: build the mesh, count covered pixels in one extra frame with fb.write_count set
 * (count_frame; it also walks the spans through qs_raster_walk to count them and to cross-check
 * the pixel count), then call render_frame N times: clear + qs_draw_ptri for every triangle.
 * Measure with callgrind --toggle-collect=render_frame (sim/bench/callgrind_foundation.sh):
 * inclusive cost of render_frame = the whole frame, of the method's *_span = the span loop.
 * No clock is read; output is a few key=value lines. --grid GXxGY changes the cell count
 * (G2's size sweep).
 *
 * The other modes (docs/gouraud-family.md) go through the 3-D pipeline (qs_scene_prepare +
 * qs_scene_draw, sim/scene_defs.h scenes):
 *   sphere    N frames of sphere-bench in render_frame3d (noinline: callgrind
 *             --toggle-collect=render_frame3d); covered pixels and drawn triangles counted
 *             outside it, per frame; --sphere SxS and --size WxH change the tessellation and
 *             the viewport of the same scene (the cost curve, sim/bench/cost_curve.sh)
 *   walltime  every method on the same frames, interleaved frame by frame (so drift and
 *             caches hit all alike), median ms per frame and the ratio to gouraud-incr
 *   paths     per drawn triangle: adaptive's path, gouraud-highlight's splits, whether G2
 *             splits (sphere-bench frames and meshes); the triangles are rebuilt from the mesh
 *             with the pipeline's fixed-point normals and the reference's projection
 *   quality   max / mean error against the per-pixel double Phong reference, n = 1..1000,
 *             scenes with highlights on edges and inside triangles; PNG strips */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <time.h>

#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/scene.h"
#include "qshade/shade.h"
#include "image.h"
#include "mesh.h"
#include "metrics.h"
#include "ref_gouraud.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "cli.h"
#include "qshade/introspect.h" /* qs_sierpinski_splits: G2's size rule */

#if defined(__GNUC__) && !defined(__clang__)
#define BENCH_NOINLINE __attribute__((noinline, noipa))
#else
#define BENCH_NOINLINE __attribute__((noinline))
#endif

#define FB_W 320
#define FB_H 240
#define GRID_MAX 80 /* --grid GXxGY, default 40x25; cells of FB_W/GX x FB_H/GY px */
#define NVTX_MAX ((GRID_MAX + 1) * (GRID_MAX + 1))
#define NTRI_MAX (GRID_MAX * GRID_MAX * 2)
static int GRID_X = 40, GRID_Y = 25;
#define JITTER_Q4 40 /* +-2.5 px */
#define SEED 0x5ade5eedu

typedef struct { qs_nvtx v[3]; } bench_tri;

typedef struct {
    const qs_fb *fb;
    qs_method method;
    const qs_light *light;
    const qs_material *mat;
    const bench_tri *tri;
    int ntri;
} bench_scene;

static uint32_t lcg_state;
static uint32_t lcg_next(void)
{
    lcg_state = lcg_state * 1664525u + 1013904223u;
    return lcg_state >> 8; /* 24 good bits */
}
/* uniform integer in [-a, a] */
static int32_t lcg_sym(int32_t a)
{
    return (int32_t)(lcg_next() % (uint32_t)(2 * a + 1)) - a;
}

/* height field: sum of bumps A * (1 - r^2/R^2)^2 for r < R (C1); gradient only */
typedef struct { double cx, cy, r, a; } bump;
#define NBUMP 9
static bump bumps[NBUMP];

static void height_grad(double x, double y, double *gx, double *gy)
{
    *gx = 0.0;
    *gy = 0.0;
    for (int i = 0; i < NBUMP; i++) {
        double dx = x - bumps[i].cx, dy = y - bumps[i].cy;
        double q = (dx * dx + dy * dy) / (bumps[i].r * bumps[i].r);
        if (q >= 1.0) continue;
        /* d/dx A (1 - q)^2 = -4 A (1 - q) dx / R^2 */
        double k = -4.0 * bumps[i].a * (1.0 - q) / (bumps[i].r * bumps[i].r);
        *gx += k * dx;
        *gy += k * dy;
    }
}

static void build_mesh(bench_tri *tri)
{
    static qs_nvtx vtx[NVTX_MAX];
    lcg_state = SEED;
    /* one big dome over the frame centre plus smaller bumps and dents at random places */
    bumps[0] = (bump){160.0, 120.0, 190.0, 110.0};
    for (int i = 1; i < NBUMP; i++) {
        bumps[i].cx = (double)(lcg_next() % FB_W);
        bumps[i].cy = (double)(lcg_next() % FB_H);
        bumps[i].r = 30.0 + (double)(lcg_next() % 50u);
        bumps[i].a = (double)lcg_sym(24) * 0.75 * bumps[i].r / 30.0;
    }
    for (int j = 0; j <= GRID_Y; j++) {
        for (int i = 0; i <= GRID_X; i++) {
            qs_nvtx *v = &vtx[j * (GRID_X + 1) + i];
            int32_t x = (i * FB_W * 16) / GRID_X, y = (j * FB_H * 16 + GRID_Y / 2) / GRID_Y;
            if (i > 0 && i < GRID_X) x += lcg_sym(JITTER_Q4);
            if (j > 0 && j < GRID_Y) y += lcg_sym(JITTER_Q4);
            v->p.x_q4 = x;
            v->p.y_q4 = y;
            double gx, gy;
            height_grad(x / 16.0, y / 16.0, &gx, &gy);
            /* normal of z = h(x, y) seen from +z, screen y down: (-h_x, -h_y, 1) */
            double inv = 1.0 / sqrt(gx * gx + gy * gy + 1.0);
            double n[3] = {-gx * inv, -gy * inv, inv};
            for (int k = 0; k < 3; k++) {
                double s = n[k] * 16384.0;
                v->n[k] = (q1_14_t)(s < 0 ? -(int32_t)(-s + 0.5) : (int32_t)(s + 0.5));
            }
        }
    }
    int t = 0;
    for (int j = 0; j < GRID_Y; j++) {
        for (int i = 0; i < GRID_X; i++) {
            const qs_nvtx *a = &vtx[j * (GRID_X + 1) + i], *b = a + 1;
            const qs_nvtx *c = a + (GRID_X + 1), *d = c + 1;
            if (lcg_next() & 1u) { /* diagonal a-d */
                tri[t++] = (bench_tri){{*a, *b, *d}};
                tri[t++] = (bench_tri){{*a, *d, *c}};
            } else { /* diagonal b-c */
                tri[t++] = (bench_tri){{*a, *b, *c}};
                tri[t++] = (bench_tri){{*b, *d, *c}};
            }
        }
    }
}

/* draw every triangle once; returns the number of failed draws (must be 0) */
static int draw_all(const bench_scene *sc, const qs_fb *fb)
{
    int fails = 0;
    for (int i = 0; i < sc->ntri; i++)
        if (qs_draw_ptri(fb, sc->method, sc->light, sc->mat, sc->tri[i].v) != QS_OK) fails++;
    return fails;
}

/* The measured unit: one whole frame. */
int render_frame(const bench_scene *sc);
BENCH_NOINLINE int render_frame(const bench_scene *sc)
{
    qs_fb_clear(sc->fb, 0, 0, 0);
    return draw_all(sc, sc->fb);
}

static void count_span(void *user, const qs_span *s)
{
    long *acc = user; /* spans, pixels */
    acc[0]++;
    acc[1] += s->x1 - s->x0;
}

/* Not measured: the same frame with the write counter, to count covered pixels exactly, and
 * the spans through the public rasterizer (cross-check of the pixel count). */
long count_frame(const bench_scene *sc, uint8_t *counts, long *overdraw, long *spans);
BENCH_NOINLINE long count_frame(const bench_scene *sc, uint8_t *counts, long *overdraw,
                                long *spans)
{
    qs_fb fb = *sc->fb;
    memset(counts, 0, (size_t)FB_W * FB_H);
    fb.write_count = counts;
    qs_fb_clear(&fb, 0, 0, 0);
    if (draw_all(sc, &fb) != 0) return -1;
    long covered = 0, over = 0;
    for (long i = 0; i < (long)FB_W * FB_H; i++) {
        covered += counts[i] != 0;
        if (counts[i] > 1) over += counts[i] - 1;
    }
    long acc[2] = {0, 0};
    const qs_rect clip = {0, 0, FB_W, FB_H};
    for (int i = 0; i < sc->ntri; i++) {
        qs_raster_tri t;
        const qs_pt_q4 p[3] = {sc->tri[i].v[0].p, sc->tri[i].v[1].p, sc->tri[i].v[2].p};
        if (qs_raster_setup(&t, p, &clip) != QS_OK) return -1;
        qs_raster_walk(&t, count_span, acc);
    }
    if (acc[1] != covered + over) return -1; /* write counter and rasterizer disagree */
    *overdraw = over;
    *spans = acc[0];
    return covered;
}

static void usage_hf(FILE *f)
{
    fprintf(f, "usage: qshade-bench [--method M] [--format rgb888|rgb565] [--frames N] [--grid GXxGY] [--png FILE]\n"
               "         the height field (callgrind: sim/bench/callgrind_foundation.sh); defaults gouraud-incr,\n"
               "         rgb888, 3 frames (1..1000), grid 40x25 (up to 80x80); --png FILE.png|.ppm: the last frame\n");
}
static void usage_sphere(FILE *f)
{
    fprintf(f, "usage: qshade-bench sphere [--method M] [--format rgb888|rgb565|rgb565be] [--frames N]\n"
               "         [--sphere STACKSxSLICES] [--size WxH]   sphere-bench (callgrind: sim/bench/callgrind_gouraud.sh),\n"
               "         or another tessellation (3..255 each) / viewport of it (sim/bench/cost_curve.sh)\n"
               "         [--ks KS] [--white] [--facets] [--general]   what the scene asks for (docs/scene-cost.md):\n"
               "         the material's ks (0..1), one colour (no mesh colours), faceted normals (flat-shaded\n"
               "         mesh); --general: no shortcut (qs_shade_opts.general), the same pixels\n"
               "         [--convex] [--no-zbuf]   the sphere split along its convex diagonals (exactly convex,\n"
               "         qsim_mesh_sphere_convex); no z-buffer: allocated, cleared or tested (qs_scene_depth_free:\n"
               "         a closed convex mesh draws its z-buffered pixels; any other in mesh order)\n");
}
static void usage_walltime(FILE *f)
{
    fprintf(f, "usage: qshade-bench walltime [--frames N] [--format F]   every method interleaved frame by frame,\n"
               "         median ms per frame and the ratio to gouraud-incr (default 200 frames, 1..100000)\n");
}
static void usage_paths(FILE *f)
{
    fprintf(f, "usage: qshade-bench paths [--frames N] [MESH...]   adaptive / highlight / lanes per triangle\n"
               "         (default 200 frames, 1..512; up to 16 meshes or sphere-bench)\n");
}
static void usage_quality(FILE *f)
{
    fprintf(f, "usage: qshade-bench quality [--png DIR]   G4, G5 error vs per-pixel Phong; DIR: PNG strips\n");
}
#define BENCH_EXIT "a setup or draw failed, a mesh could not be loaded"
static void usage(FILE *f)
{
    usage_hf(f), usage_sphere(f), usage_walltime(f), usage_paths(f), usage_quality(f);
    fprintf(f, "  qshade-bench COMMAND --help: that command's usage\n");
    qsim_cli_exit_help(f, BENCH_EXIT);
}
static void usage_hf_all(FILE *f) { usage_hf(f), qsim_cli_exit_help(f, BENCH_EXIT); }
static void usage_sphere_all(FILE *f) { usage_sphere(f), qsim_cli_exit_help(f, BENCH_EXIT); }
static void usage_walltime_all(FILE *f) { usage_walltime(f), qsim_cli_exit_help(f, BENCH_EXIT); }
static void usage_paths_all(FILE *f) { usage_paths(f), qsim_cli_exit_help(f, BENCH_EXIT); }
static void usage_quality_all(FILE *f) { usage_quality(f), qsim_cli_exit_help(f, BENCH_EXIT); }

enum { O_METHOD = QSIM_OPT_LONG, O_FORMAT, O_FRAMES, O_GRID, O_PNG, O_SPHERE, O_SIZE, O_KS, O_WHITE, O_FACETS, O_GENERAL, O_CONVEX,
       O_NO_ZBUF };
#define F_RGB888 (1u << QS_FMT_RGB888)
#define F_RGB565 (1u << QS_FMT_RGB565_LE)
#define F_RGB565BE (1u << QS_FMT_RGB565_BE)

static int height_field_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"method", required_argument, NULL, O_METHOD}, {"format", required_argument, NULL, O_FORMAT},
        {"frames", required_argument, NULL, O_FRAMES}, {"grid", required_argument, NULL, O_GRID},
        {"png", required_argument, NULL, O_PNG}, QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-bench", NULL, usage_hf_all, "", longopts);
    const char *fname = "rgb888", *png = NULL;
    long frames = 3;
    qs_method m = QS_METHOD_GOURAUD_INCR;
    qs_format fmt = QS_FMT_RGB888;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_GRID: ok = qsim_cli_size(&cl, 1, GRID_MAX, &GRID_X, &GRID_Y); break;
        case O_METHOD: ok = qsim_cli_method(&cl, &m); break;
        case O_FORMAT: ok = qsim_cli_format(&cl, F_RGB888 | F_RGB565, &fmt), fname = cl.arg; break;
        case O_PNG: ok = qsim_cli_image_out(&cl, cl.name, cl.arg, false), png = cl.arg; break;
        case O_FRAMES: ok = qsim_cli_long(&cl, 10, 1, 1000, &frames); break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
        if (!ok) return cl.status;
    }
    if (optind < argc)
        return qsim_cli_usage_error(&cl, "unknown command '%s' (commands: sphere walltime paths quality)", argv[optind]);

    static uint8_t pixels[FB_W * FB_H * 3];
    static uint8_t counts[FB_W * FB_H];
    static bench_tri tri[NTRI_MAX];
    qs_fb fb;
    qs_light light;
    qs_material mat;
    const int32_t l_dir[3] = {-26214, 32768, 65536}, v_dir[3] = {0, 0, 65536};
    const uint8_t white[3] = {255, 255, 255};
    if (qs_fb_init(&fb, pixels, sizeof pixels, fmt, FB_W, FB_H, 0, FB_H, 0) != QS_OK ||
        qs_light_set(&light, l_dir, v_dir) != QS_OK ||
        qs_material_set(&mat, 13107, 52429, 32768, 32, white) != QS_OK) {
        fprintf(stderr, "qshade-bench: setup failed\n");
        return 1;
    }
    build_mesh(tri);
    bench_scene sc = {&fb, m, &light, &mat, tri, GRID_X * GRID_Y * 2};

    long overdraw = 0, spans = 0;
    long covered = count_frame(&sc, counts, &overdraw, &spans);
    if (covered < 0) {
        fprintf(stderr, "qshade-bench: a draw failed or the pixel counts disagree\n");
        return 1;
    }
    int fails = 0;
    for (long f = 0; f < frames; f++) fails += render_frame(&sc);
    if (fails) {
        fprintf(stderr, "qshade-bench: %d draws failed\n", fails);
        return 1;
    }
    /* a checksum of the last frame, so the frames cannot be optimized away and runs compare */
    uint32_t sum = 2166136261u;
    for (size_t i = 0; i < (size_t)FB_W * FB_H * qs_fb_bytes_per_px(fmt); i++)
        sum = (sum ^ pixels[i]) * 16777619u;
    if (png) {
        char err[256];
        if (qsim_image_write_fb(png, &fb, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-bench: %s\n", err);
            return 1;
        }
    }
    printf("method=%s format=%s frames=%ld\n", qs_method_name(m), fname, frames);
    printf("covered_px_per_frame=%ld\n", covered);
    printf("overdraw_px_per_frame=%ld\n", overdraw);
    printf("triangles_per_frame=%d\n", GRID_X * GRID_Y * 2);
    printf("spans_per_frame=%ld\n", spans);
    printf("frame_fnv1a=%08x\n", sum);
    return 0;
}

/* ---- the 3-D pipeline modes ------------------------------------------------------------------ */

typedef struct {
    qsim_scene sc;
    qsim_mesh mesh;
    qs_format fmt;
    int w, h;
    uint8_t *px, *wc;
    uint16_t *z;
    void *scratch;
    size_t scratch_bytes;
    qs_shade_opts opts; /* the target's (zero: the defaults; --general) */
} pipe3d;

/* The frame, write counts, z-buffer and vertex scratch of p's scene and mesh: 0, or -1 when
 * out of memory (pipe_close frees what was allocated). */
static int pipe_buffers(pipe3d *p)
{
    p->w = p->sc.cam.width_px, p->h = p->sc.cam.height_px;
    size_t n = (size_t)p->w * (size_t)p->h;
    p->px = calloc(n, 3), p->wc = calloc(n, 1), p->z = calloc(n, 2);
    p->scratch_bytes = (size_t)p->mesh.m.n_vert * QS_SCENE_VTX_BYTES;
    p->scratch = malloc(p->scratch_bytes);
    return p->px && p->wc && p->z && p->scratch ? 0 : -1;
}

static int pipe_open(pipe3d *p, const char *spec, unsigned shininess, double tilt, qs_format fmt)
{
    char err[256] = "";
    memset(p, 0, sizeof *p);
    p->fmt = fmt;
    if (!strcmp(spec, "sphere-bench")) {
        if (qsim_scene_sphere_bench(&p->sc, err, sizeof err) != 0 || qsim_scene_sphere_bench_mesh(&p->mesh) != 0)
            goto fail;
    } else if (qsim_mesh_from_spec(spec, &p->mesh, err, sizeof err) != 0 ||
               qsim_scene_for_mesh(&p->sc, 320, 240, p->mesh.radius, 360.0 / 512.0, tilt, shininess, err, sizeof err) !=
                   0)
        goto fail;
    if (shininess && strcmp(spec, "sphere-bench") != 0) p->sc.mat.n = (uint16_t)shininess;
    if (pipe_buffers(p) == 0) return 0;
    snprintf(err, sizeof err, "out of memory");
fail:
    fprintf(stderr, "qshade-bench: %s: %s\n", spec, err);
    qsim_mesh_free(&p->mesh);
    return -1;
}

static void pipe_close(pipe3d *p)
{
    free(p->px), free(p->wc), free(p->z), free(p->scratch);
    qsim_mesh_free(&p->mesh);
}

static int pipe_fb(const pipe3d *p, qs_fb *fb, bool count)
{
    if (qs_fb_init(fb, p->px, (size_t)p->w * (size_t)p->h * 3, p->fmt, (uint16_t)p->w, (uint16_t)p->h, 0,
                   (uint16_t)p->h, 0) != QS_OK)
        return -1;
    fb->write_count = count ? p->wc : NULL;
    return 0;
}

/* One frame through the pipeline: prepare, clears, draw. */
static int frame3d(const pipe3d *p, qs_method m, uint32_t k, bool count, qs_scene_stats *st)
{
    qs_xform mv;
    qs_scene_params sp;
    qs_fb fb;
    if (qsim_scene_xform(&p->sc, k, &mv) != 0 || pipe_fb(p, &fb, count) != 0) return -1;
    qsim_scene_params(&p->sc, &mv, m, &sp);
    if (qs_scene_prepare(&sp, &p->mesh.m, p->scratch, p->scratch_bytes) != QS_OK) return -1;
    qs_target tg = {&fb, p->sc.zbuf ? p->z : NULL, &p->opts};
    (void)qs_fb_clear(&fb, 0, 0, 0);
    if (tg.zbuf) qs_zbuf_clear(tg.zbuf, (size_t)p->w * (size_t)p->h);
    return qs_scene_draw(&tg, &sp, &p->mesh.m, p->scratch, p->scratch_bytes, st) == QS_OK ? 0 : -1;
}

/* The unit callgrind measures (--toggle-collect=render_frame3d): frame3d, nothing else. */
int render_frame3d(const pipe3d *p, qs_method m, uint32_t k);
BENCH_NOINLINE int render_frame3d(const pipe3d *p, qs_method m, uint32_t k)
{
    return frame3d(p, m, k, false, NULL);
}

/* Covered pixels of frame k and the triangles (clipped pieces) it drew into *drawn (not
 * measured: outside render_frame3d's own frames); -1 if the frame failed. */
static long covered_px(const pipe3d *p, qs_method m, uint32_t k, long *drawn)
{
    qs_scene_stats st;
    memset(&st, 0, sizeof st);
    memset(p->wc, 0, (size_t)p->w * (size_t)p->h);
    if (frame3d(p, m, k, true, &st) != 0) return -1;
    *drawn = st.tris_drawn;
    long n = 0;
    for (size_t i = 0; i < (size_t)p->w * (size_t)p->h; i++) n += p->wc[i] != 0;
    return n;
}

/* sphere-bench with another tessellation (stacks x slices) and viewport: the same light,
 * material, tilt, spin and cull, and the camera qsim_scene_for_mesh gives a radius-1 mesh (eye
 * distance 1.05 / sin(half the smaller field of view): 2.1 at 4:3, so at 320x240 this is the
 * sphere-bench scene field for field, which sphere_main checks; other aspect ratios keep the
 * sphere in view). The radius is 1, not the mesh's quantized radius, as sphere-bench's camera. */
static int pipe_open_sphere(pipe3d *p, int stacks, int slices, int w, int h, qs_format fmt)
{
    static const uint8_t white[3] = {255, 255, 255};
    char err[256] = "";
    memset(p, 0, sizeof *p);
    p->fmt = fmt;
    if (qsim_scene_for_mesh(&p->sc, w, h, 1.0, 360.0 / 512.0, 20.0, 32, err, sizeof err) != 0) goto fail;
    if (qs_material_set(&p->sc.mat, 13107, 52429, 32768, 32, white) != QS_OK) {
        snprintf(err, sizeof err, "material refused");
        goto fail;
    }
    snprintf(p->sc.name, sizeof p->sc.name, "sphere-bench");
    p->sc.frames = QSIM_SPHERE_BENCH_FRAMES;
    /* 3..255 each and at most 65535 vertices / triangles (qs_mesh's uint16 counts): 128x128
     * has 16,641 / 32,512 */
    if (qsim_mesh_sphere(stacks, slices, true, &p->mesh) != 0) {
        snprintf(err, sizeof err, "sphere %dx%d refused (3..255 each, at most 65535 vertices and triangles)", stacks,
                 slices);
        goto fail;
    }
    if (pipe_buffers(p) == 0) return 0;
    snprintf(err, sizeof err, "out of memory");
fail:
    fprintf(stderr, "qshade-bench: sphere %dx%d at %dx%d: %s\n", stacks, slices, w, h, err);
    pipe_close(p);
    return -1;
}

/* What the scene asks of the shading (docs/scene-cost.md): ks (>= 0: the material's, Q16 rounded),
 * white (the mesh's colours dropped: the material colour, white), facets (the mesh made flat-
 * shaded, qsim_mesh_facet; the vertex scratch follows). 0, or -1 with a message. */
static int pipe_scene_asks(pipe3d *p, double ks, bool white, bool facets)
{
    if (ks >= 0) p->sc.mat.ks = (q16_16_t)lround(ks * 65536);
    if (white) {
        free(p->mesh.rgb);
        p->mesh.rgb = NULL, p->mesh.m.rgb = NULL;
    }
    if (facets) {
        qsim_mesh f;
        if (qsim_mesh_facet(&p->mesh.m, &f) != 0) {
            fprintf(stderr, "qshade-bench: --facets: the mesh has more than 21845 triangles\n");
            return -1;
        }
        qsim_mesh_free(&p->mesh);
        p->mesh = f;
        free(p->scratch);
        p->scratch_bytes = (size_t)p->mesh.m.n_vert * QS_SCENE_VTX_BYTES;
        p->scratch = malloc(p->scratch_bytes);
        if (!p->scratch) {
            fprintf(stderr, "qshade-bench: out of memory\n");
            return -1;
        }
    }
    return 0;
}

/* The scene sphere-bench defines (qsim_scene_sphere_bench), field by field except the name */
static bool same_scene(const qsim_scene *a, const qsim_scene *b)
{
    return !memcmp(&a->cam, &b->cam, sizeof a->cam) && !memcmp(&a->light, &b->light, sizeof a->light) &&
           !memcmp(&a->mat, &b->mat, sizeof a->mat) && a->cull == b->cull && a->zbuf == b->zbuf &&
           a->frames == b->frames && a->tilt == b->tilt && a->spin == b->spin && a->eye_dist_q16 == b->eye_dist_q16;
}

/* sphere: frames 0..N-1 in render_frame3d, then their covered pixels and drawn triangles
 * (outside it). --sphere / --size: another tessellation or viewport of the same scene
 * (sim/bench/cost_curve.sh); without them sphere-bench itself (32x32, 320x240). */
static int sphere_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"method", required_argument, NULL, O_METHOD}, {"format", required_argument, NULL, O_FORMAT},
        {"frames", required_argument, NULL, O_FRAMES}, {"sphere", required_argument, NULL, O_SPHERE},
        {"size", required_argument, NULL, O_SIZE}, {"ks", required_argument, NULL, O_KS},
        {"white", no_argument, NULL, O_WHITE}, {"facets", no_argument, NULL, O_FACETS},
        {"general", no_argument, NULL, O_GENERAL}, {"convex", no_argument, NULL, O_CONVEX},
        {"no-zbuf", no_argument, NULL, O_NO_ZBUF},
        QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    bool convex = false, no_zbuf = false;
    qsim_cli_init(&cl, "qshade-bench", "sphere", usage_sphere_all, "", longopts);
    double ks = -1; /* < 0: the scene's own */
    bool white = false, facets = false, general = false;
    const char *fname = "rgb888";
    long frames = 3;
    int stacks = 32, slices = 32, w = QSIM_SPHERE_BENCH_W, h = QSIM_SPHERE_BENCH_H;
    bool custom = false;
    qs_method m = QS_METHOD_GOURAUD_INCR;
    qs_format fmt = QS_FMT_RGB888;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_METHOD: ok = qsim_cli_method(&cl, &m); break;
        case O_FORMAT: ok = qsim_cli_format(&cl, F_RGB888 | F_RGB565 | F_RGB565BE, &fmt), fname = cl.arg; break;
        case O_FRAMES: ok = qsim_cli_long(&cl, 10, 1, 1000, &frames); break;
        case O_SPHERE: ok = qsim_cli_size(&cl, 3, 255, &stacks, &slices), custom = true; break;
        case O_SIZE: ok = qsim_cli_size(&cl, 1, QS_FB_MAX_DIM, &w, &h), custom = true; break;
        case O_KS:
            ok = qsim_cli_double(&cl, &ks);
            if (ok && (ks < 0 || ks > 1)) return qsim_cli_bad_value(&cl, "want a number in 0..1");
            break;
        case O_WHITE: white = true; break;
        case O_FACETS: facets = true; break;
        case O_GENERAL: general = true; break;
        case O_CONVEX: convex = true; break;
        case O_NO_ZBUF: no_zbuf = true; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
        if (!ok) return cl.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    if (convex && facets) return qsim_cli_usage_error(&cl, "--convex and --facets: the faceted copy is not analysed convex");
    pipe3d p;
    if (custom) {
        if (pipe_open_sphere(&p, stacks, slices, w, h, fmt) != 0) return 1;
        qsim_scene ref;
        char err[256];
        if (w == QSIM_SPHERE_BENCH_W && h == QSIM_SPHERE_BENCH_H &&
            (qsim_scene_sphere_bench(&ref, err, sizeof err) != 0 || !same_scene(&p.sc, &ref))) {
            fprintf(stderr, "qshade-bench: the scene at 320x240 is not sphere-bench's (scene_defs.c changed?)\n");
            return 1;
        }
    } else if (pipe_open(&p, "sphere-bench", 0, 0, fmt) != 0) return 1;
    if (convex) { /* the same grid of vertices: the vertex scratch fits */
        qsim_mesh_free(&p.mesh);
        if (qsim_mesh_sphere_convex(stacks, slices, true, &p.mesh) != 0) {
            fprintf(stderr, "qshade-bench: --convex: sphere %dx%d refused\n", stacks, slices);
            pipe_close(&p);
            return 1;
        }
    }
    if (pipe_scene_asks(&p, ks, white, facets) != 0) {
        pipe_close(&p);
        return 1;
    }
    p.opts.general = general;
    bool depth_free = false;
    if (no_zbuf) {
        qs_mesh_info info;
        char err[256];
        if (qsim_mesh_analyze(&p.mesh, &info, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-bench: %s\n", err);
            pipe_close(&p);
            return 1;
        }
        p.sc.zbuf = false;
        free(p.z), p.z = NULL;
        qs_xform mv;
        qs_scene_params sp;
        depth_free = qsim_scene_xform(&p.sc, 0, &mv) == 0 &&
                     (qsim_scene_params(&p.sc, &mv, m, &sp), qs_scene_depth_free(&sp, &p.mesh.m) == QS_OK);
    }
    for (long k = 0; k < frames; k++)
        if (render_frame3d(&p, m, (uint32_t)k) != 0) return 1;
    /* FNV-1a of the last measured frame (before the counting passes redraw the buffer), so runs
     * with and without --sphere / --size compare */
    uint32_t sum = 2166136261u;
    for (size_t i = 0; i < (size_t)p.w * (size_t)p.h * qs_fb_bytes_per_px(fmt); i++) sum = (sum ^ p.px[i]) * 16777619u;
    long cov = 0, drawn = 0;
    for (long k = 0; k < frames; k++) {
        long c, d;
        if ((c = covered_px(&p, m, (uint32_t)k, &d)) < 0) return 1;
        cov += c, drawn += d;
    }
    printf("method=%s format=%s frames=%ld\ncovered_px_total=%ld\n", qs_method_name(m), fname, frames, cov);
    printf("sphere=%dx%d\nsize=%dx%d\nmesh_vertices=%u\nmesh_triangles=%u\n", stacks, slices, p.w, p.h,
           (unsigned)p.mesh.m.n_vert, (unsigned)p.mesh.m.n_tri);
    printf("triangles_drawn_total=%ld\nframe_fnv1a=%08x\n", drawn, sum);
    printf("ks_q16=%d\nwhite=%d\nfacets=%d\ngeneral=%d\n", (int)p.sc.mat.ks, white, facets, general);
    printf("convex=%d\nzbuf=%d\ndepth_free=%d\n", convex, !no_zbuf, depth_free);
    pipe_close(&p);
    return 0;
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

static const qs_method bench_methods[] = {
    QS_METHOD_GOURAUD, QS_METHOD_GOURAUD_INCR, QS_METHOD_GOURAUD_SIERPINSKI, QS_METHOD_GOURAUD_EVENODD,
    QS_METHOD_GOURAUD_PACKED565, QS_METHOD_GOURAUD_HIGHLIGHT, QS_METHOD_ADAPTIVE, QS_METHOD_PHONG};
#define N_BENCH_METHODS (sizeof bench_methods / sizeof bench_methods[0])

/* walltime: frame k of every method, then frame k + 1 ...: median per method */
static int walltime_main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"frames", required_argument, NULL, O_FRAMES}, {"format", required_argument, NULL, O_FORMAT},
        QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-bench", "walltime", usage_walltime_all, "", longopts);
    long frames = 200;
    qs_format fmt = QS_FMT_RGB888;
    const char *fname = "rgb888";
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_FRAMES: ok = qsim_cli_long(&cl, 10, 1, 100000, &frames); break;
        case O_FORMAT: ok = qsim_cli_format(&cl, F_RGB888 | F_RGB565 | F_RGB565BE, &fmt), fname = cl.arg; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
        if (!ok) return cl.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    pipe3d p;
    if (pipe_open(&p, "sphere-bench", 0, 0, fmt) != 0) return 1;
    double *t = calloc(N_BENCH_METHODS * (size_t)frames, sizeof *t);
    if (!t) return 1;
    for (long k = 0; k < frames; k++)
        for (size_t mi = 0; mi < N_BENCH_METHODS; mi++) {
            double t0 = now_s();
            if (render_frame3d(&p, bench_methods[mi], (uint32_t)(k % 512)) != 0) return 1;
            t[mi * (size_t)frames + (size_t)k] = now_s() - t0;
        }
    double med[N_BENCH_METHODS];
    for (size_t mi = 0; mi < N_BENCH_METHODS; mi++) {
        qsort(t + mi * (size_t)frames, (size_t)frames, sizeof *t, cmp_d);
        med[mi] = t[mi * (size_t)frames + (size_t)frames / 2];
    }
    printf("| method | %s ms/frame (median of %ld, interleaved) | ratio to gouraud-incr |\n|---|---:|---:|\n", fname,
           frames);
    for (size_t mi = 0; mi < N_BENCH_METHODS; mi++)
        printf("| %s | %.4f | %.3f |\n", qs_method_name(bench_methods[mi]), med[mi] * 1e3, med[mi] / med[1]);
    free(t);
    pipe_close(&p);
    return 0;
}

/* The drawn triangles of frame k, rebuilt: eye normals exactly as the vertex pass forms them
 * (R n rounded to Q2.29), screen positions and culling as the double reference (no scene
 * here is clipped: all of the mesh lies inside the view). */
typedef void (*tri_visit)(void *user, const qs_vtx v[3], const qs_light *light, const qs_material *mat);

static long visit_frame(const pipe3d *p, uint32_t k, tri_visit fn, void *user)
{
    qs_xform mv;
    if (qsim_scene_xform(&p->sc, k, &mv) != 0) return -1;
    const qs_mesh *m = &p->mesh.m;
    long drawn = 0;
    for (uint32_t t = 0; t < m->n_tri; t++) {
        qs_vtx v[3];
        for (int c = 0; c < 3; c++) {
            uint32_t i = m->idx[3 * t + (uint32_t)c];
            double e[3], x, y, d;
            for (int r = 0; r < 3; r++) {
                e[r] = mv.t[r] / 65536.0;
                int64_t s = 0;
                for (int q = 0; q < 3; q++) {
                    e[r] += mv.r[r][q] / 1073741824.0 * m->pos[3 * i + (uint32_t)q] * (m->scale / 65536.0);
                    s += (int64_t)mv.r[r][q] * m->nrm[3 * i + (uint32_t)q];
                }
                v[c].n_q29[r] = (int32_t)((s + (1 << 14)) >> 15);
            }
            qsim_ref_project(&p->sc.cam, e, &x, &y, &d);
            v[c].p.x_q4 = (int32_t)lround(x * 16), v[c].p.y_q4 = (int32_t)lround(y * 16);
            v[c].depth_q8 = 0;
            for (int q = 0; q < 3; q++)
                v[c].rgb_q16[q] = (uint32_t)(m->rgb ? m->rgb[3 * i + (uint32_t)q] : p->sc.mat.rgb[q]) << 16;
        }
        int64_t det = qs_edge_q8(&v[0].p, &v[1].p, &v[2].p);
        if (det == 0 || (p->sc.cull == QS_CULL_BACK && det > 0)) continue;
        drawn++;
        fn(user, v, &p->sc.light, &p->sc.mat);
    }
    return drawn;
}

typedef struct { long tris, spec, split[4], lanes; } path_count;

static void count_paths(void *user, const qs_vtx v[3], const qs_light *light, const qs_material *mat)
{
    path_count *c = user;
    c->tris++;
    c->spec += qs_adaptive_needs_specular(light, mat, v);
    c->split[qs_highlight_split_count(light, mat, v)]++;
    qs_raster_tri t;
    const qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
    const qs_rect clip = {0, 0, QS_FB_MAX_DIM, QS_FB_MAX_DIM};
    c->lanes += qs_raster_setup(&t, p, &clip) == QS_OK && !t.empty && qs_sierpinski_splits(&t);
}

static int paths_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"frames", required_argument, NULL, O_FRAMES}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-bench", "paths", usage_paths_all, "", longopts);
    long frames = 200;
    const char *specs[16] = {"sphere-bench", "/usr/share/assimp/models/OBJ/spider.obj",
                             "/usr/share/assimp/models/BLEND/Suzanne_248.blend", "torus", "sphere:8:6"};
    int n_specs = 5, given = 0;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_FRAMES:
            if (!qsim_cli_long(&cl, 10, 1, 512, &frames)) return cl.status;
            break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
    }
    for (; optind < argc; optind++) {
        if (given == 16) return qsim_cli_usage_error(&cl, "more than 16 meshes ('%s')", argv[optind]);
        specs[given++] = argv[optind];
    }
    if (given) n_specs = given;
    printf("| scene | n | triangles drawn (all frames) | adaptive: diffuse-only | adaptive: specular | highlight: "
           "0 / 1 / 2 / 3 splits | sierpinski: split |\n|---|---:|---:|---:|---:|---|---:|\n");
    for (int s = 0; s < n_specs; s++) {
        const unsigned ns[] = {32, 1, 10, 100, 1000};
        for (size_t ni = 0; ni < (s == 0 ? 1u : sizeof ns / sizeof ns[0]); ni++) {
            pipe3d p;
            /* Blender is Z-up: tilt -90 stands Suzanne up facing the camera */
            if (pipe_open(&p, specs[s], ns[ni], strstr(specs[s], ".blend") ? -90.0 : 20.0, QS_FMT_RGB888) != 0)
                continue;
            path_count c;
            memset(&c, 0, sizeof c);
            long nf = strcmp(specs[s], "sphere-bench") ? (frames < 16 ? frames : 16) : frames;
            for (long k = 0; k < nf; k++) visit_frame(&p, (uint32_t)(k * (512 / nf)), count_paths, &c);
            const char *base = strrchr(specs[s], '/') ? strrchr(specs[s], '/') + 1 : specs[s];
            double tt = c.tris ? (double)c.tris : 1.0;
            printf("| %s (%ld frames) | %u | %ld | %.1f%% | %.1f%% | %.1f / %.1f / %.1f / %.1f %% | %.1f%% |\n", base, nf,
                   p.sc.mat.n, c.tris, 100.0 * (double)(c.tris - c.spec) / tt, 100.0 * (double)c.spec / tt,
                   100.0 * (double)c.split[0] / tt, 100.0 * (double)c.split[1] / tt, 100.0 * (double)c.split[2] / tt,
                   100.0 * (double)c.split[3] / tt, 100.0 * (double)c.lanes / tt);
            pipe_close(&p);
        }
    }
    return 0;
}

/* ---- quality: G4 / G5 against per-pixel Phong -------------------------------------------------- */

/* Error of method m's frame against the per-pixel double reference (RGB888). */
static int frame_error(const pipe3d *p, qs_method m, uint32_t k, qsim_metrics *out, uint8_t *rgb_fw, uint8_t *rgb_ref)
{
    qs_fb fb, rfb;
    memset(p->wc, 0, (size_t)p->w * (size_t)p->h);
    if (frame3d(p, m, k, true, NULL) != 0 || pipe_fb(p, &fb, false) != 0) return -1;
    if (qsim_fb_to_rgb8(&fb, rgb_fw) != 0) return -1;
    qs_xform mv;
    qs_scene_params sp;
    qsim_ref_image ref;
    char err[200];
    if (qsim_scene_xform(&p->sc, k, &mv) != 0) return -1;
    qsim_scene_params(&p->sc, &mv, m, &sp);
    if (qsim_ref_scene_render(&ref, &sp, &p->mesh.m, p->sc.zbuf, QS_FMT_RGB888, QSIM_REF_TRUTH, NULL, err, sizeof err) != 0)
        return -1;
    size_t n = (size_t)p->w * (size_t)p->h;
    uint8_t *buf = malloc(n * 3);
    int rc = -1;
    if (buf && qs_fb_init(&rfb, buf, n * 3, QS_FMT_RGB888, (uint16_t)p->w, (uint16_t)p->h, 0, (uint16_t)p->h, 0) == QS_OK &&
        qsim_ref_to_fb(&ref, false, &rfb) == 0 && qsim_fb_to_rgb8(&rfb, rgb_ref) == 0) {
        /* over the pixels both cover (coverage is measured elsewhere) */
        uint16_t *both = calloc(n, sizeof *both);
        for (size_t i = 0; both && i < n; i++) both[i] = (uint16_t)(ref.cover[i] && p->wc[i]);
        rc = both ? qsim_metrics_rgb8(rgb_fw, rgb_ref, p->w, p->h, both, out) : -1;
        free(both);
    }
    free(buf);
    qsim_ref_free(&ref);
    return rc;
}

/* ---- 2-D scenes: a highlight exactly on a shared edge, and one inside a triangle ---------- */

static void q14_unit(double x, double y, double z, q1_14_t n[3])
{
    double l = sqrt(x * x + y * y + z * z);
    n[0] = (q1_14_t)lround(x / l * 16384), n[1] = (q1_14_t)lround(y / l * 16384), n[2] = (q1_14_t)lround(z / l * 16384);
}

/* scene 0 "edge": two triangles sharing A-B, their vertex normals on either side of H along
 * the edge (the peak of N.H lies on A-B, off the vertices); scene 1 "inside": one triangle
 * whose normals surround H (the peak at its centre). Returns the triangle count. */
static int scene2d(int which, const qs_light *l, qs_nvtx t[2][3])
{
    double h[3] = {l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0};
    double e[3] = {h[2], 0, -h[0]}, f[3] = {h[1] * e[2] - h[2] * e[1], h[2] * e[0] - h[0] * e[2], h[0] * e[1] - h[1] * e[0]};
    double el = sqrt(e[0] * e[0] + e[2] * e[2]), fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int k = 0; k < 3; k++) e[k] /= el, f[k] /= fl;
    q1_14_t n[4][3];
    if (which == 0) {
        const double a = 0.22, s = 0.35; /* half-angle along the edge, tilt across it */
        q14_unit(h[0] - a * e[0], h[1] - a * e[1], h[2] - a * e[2], n[0]);
        q14_unit(h[0] + 0.7 * a * e[0], h[1] + 0.7 * a * e[1], h[2] + 0.7 * a * e[2], n[1]);
        q14_unit(h[0] + s * f[0], h[1] + s * f[1], h[2] + s * f[2], n[2]);
        q14_unit(h[0] - s * f[0], h[1] - s * f[1], h[2] - s * f[2], n[3]);
        const qs_pt_q4 p[4] = {{20 * 16 + 5, 118 * 16 + 3}, {300 * 16 + 9, 124 * 16 + 11}, {150 * 16, 8 * 16}, {170 * 16, 232 * 16}};
        int o[2][3] = {{0, 1, 2}, {1, 0, 3}};
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 3; k++) t[i][k].p = p[o[i][k]], memcpy(t[i][k].n, n[o[i][k]], sizeof n[0]);
        return 2;
    }
    for (int k = 0; k < 3; k++) {
        double c = cos(2.0944 * k), sn = sin(2.0944 * k), r = 0.3;
        q14_unit(h[0] + r * (c * e[0] + sn * f[0]), h[1] + r * (c * e[1] + sn * f[1]), h[2] + r * (c * e[2] + sn * f[2]),
                 t[0][k].n);
    }
    const qs_pt_q4 p[3] = {{40 * 16 + 3, 20 * 16 + 7}, {290 * 16 + 1, 60 * 16 + 2}, {120 * 16 + 9, 225 * 16 + 5}};
    for (int k = 0; k < 3; k++) t[0][k].p = p[k];
    return 1;
}

/* m's image of the 2-D scene and the per-pixel reference, RGB8 320x240; error stats */
static int frame2d(int which, unsigned n, qs_method m, uint8_t *fw, uint8_t *rf, qsim_metrics *out)
{
    qs_light l;
    qs_material mat;
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t rgb[3] = {230, 190, 140};
    if (qs_light_set(&l, ld, vd) != QS_OK || qs_material_set(&mat, 13107, 52429, 32768, n, rgb) != QS_OK) return -1;
    qs_nvtx t[2][3];
    int nt = scene2d(which, &l, t);
    static uint8_t px[320 * 240 * 3], wc[320 * 240];
    qs_fb fb;
    if (qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, 320, 240, 0, 240, 0) != QS_OK) return -1;
    memset(wc, 0, sizeof wc);
    fb.write_count = wc;
    (void)qs_fb_clear(&fb, 0, 0, 0);
    for (int i = 0; i < nt; i++)
        if (qs_draw_ptri(&fb, m, &l, &mat, t[i]) != QS_OK) return -1;
    if (qsim_fb_to_rgb8(&fb, fw) != 0) return -1;
    qsim_ref_image img;
    if (qsim_ref_image_alloc(&img, 320, 240, QS_FMT_RGB888, false) != 0) return -1;
    if (qsim_ref_ptri_truth(&img, &l, &mat, (const qs_nvtx(*)[3])t, nt) != 0) {
        qsim_ref_free(&img);
        return -1;
    }
    static uint8_t rb[320 * 240 * 3];
    qs_fb rfb;
    int rc = -1;
    if (qs_fb_init(&rfb, rb, sizeof rb, QS_FMT_RGB888, 320, 240, 0, 240, 0) == QS_OK && qsim_ref_to_fb(&img, false, &rfb) == 0 &&
        qsim_fb_to_rgb8(&rfb, rf) == 0)
        rc = qsim_metrics_rgb8(fw, rf, 320, 240, img.cover, out);
    qsim_ref_free(&img);
    return rc;
}

static int quality2d(const char *dir)
{
    static const char *const names[] = {"edge", "inside"};
    static const unsigned ns[] = {1, 10, 100, 1000};
    static const qs_method ms[] = {QS_METHOD_GOURAUD, QS_METHOD_GOURAUD_HIGHLIGHT, QS_METHOD_ADAPTIVE, QS_METHOD_PHONG};
    static uint8_t fw[320 * 240 * 3], rf[320 * 240 * 3], strip[320 * 5 * 240 * 3];
    for (int sc = 0; sc < 2; sc++)
        for (size_t ni = 0; ni < 4; ni++) {
            printf("| %s (2-D) | %u |", names[sc], ns[ni]);
            for (size_t mi = 0; mi < 4; mi++) {
                qsim_metrics mt;
                if (frame2d(sc, ns[ni], ms[mi], fw, rf, &mt) != 0) return -1;
                printf(" %d / %.3f |", mt.covered.max_abs, mt.covered.mean_abs);
                for (int y = 0; y < 240; y++) {
                    memcpy(strip + ((size_t)y * 1600 + mi * 320) * 3, fw + (size_t)y * 960, 960);
                    if (mi == 3) memcpy(strip + ((size_t)y * 1600 + 1280) * 3, rf + (size_t)y * 960, 960);
                }
            }
            printf("\n");
            if (dir) {
                char path[512], err[256];
                snprintf(path, sizeof path, "%s/quality_%s_n%u.png", dir, names[sc], ns[ni]);
                if (qsim_image_write_rgb8(path, strip, 1600, 240, err, sizeof err) != 0) fprintf(stderr, "qshade-bench: %s\n", err);
            }
        }
    return 0;
}

static int quality_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"png", required_argument, NULL, O_PNG}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-bench", "quality", usage_quality_all, "", longopts);
    const char *dir = NULL;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_PNG: dir = cl.arg; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    /* coarse spheres: the highlight falls inside big triangles and across their edges as the
     * mesh turns; sphere-bench's 32x32 and a torus for the usual case */
    static const char *const specs[] = {"sphere:6:6", "sphere:10:10", "sphere-bench", "torus:24:12"};
    static const unsigned ns[] = {1, 10, 100, 1000};
    static const qs_method ms[] = {QS_METHOD_GOURAUD, QS_METHOD_GOURAUD_HIGHLIGHT, QS_METHOD_ADAPTIVE, QS_METHOD_PHONG};
    const uint32_t frames[] = {0, 21, 43};
    /* G3 against gouraud-incr on sphere-bench: how many pixels the fields' rounding moves */
    const qs_method g3[] = {QS_METHOD_GOURAUD_SIERPINSKI, QS_METHOD_GOURAUD_EVENODD, QS_METHOD_GOURAUD_PACKED565};
    const qs_format g3f[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE};
    static uint8_t a8[320 * 240 * 3], b8[320 * 240 * 3];
    for (size_t fi = 0; fi < 2; fi++)
        for (size_t mi = 0; mi < 3; mi++) {
            pipe3d p;
            if (pipe_open(&p, "sphere-bench", 0, 0, g3f[fi]) != 0) return 1;
            long differ = 0, cov = 0;
            int worst = 0;
            for (uint32_t k = 0; k < 200; k += 10) {
                qs_fb fb;
                if (frame3d(&p, QS_METHOD_GOURAUD_INCR, k, false, NULL) != 0 || pipe_fb(&p, &fb, false) != 0 ||
                    qsim_fb_to_rgb8(&fb, a8) != 0)
                    return 1;
                memset(p.wc, 0, (size_t)p.w * (size_t)p.h);
                if (frame3d(&p, g3[mi], k, true, NULL) != 0 || qsim_fb_to_rgb8(&fb, b8) != 0) return 1;
                for (size_t i = 0; i < (size_t)p.w * (size_t)p.h; i++) {
                    int d = 0;
                    for (int c = 0; c < 3; c++) d = abs(a8[3 * i + (size_t)c] - b8[3 * i + (size_t)c]) > d ? abs(a8[3 * i + (size_t)c] - b8[3 * i + (size_t)c]) : d;
                    cov += p.wc[i] != 0, differ += d != 0, worst = d > worst ? d : worst;
                }
            }
            printf("G3 vs gouraud-incr, sphere-bench frames 0, 10, .., 190, %s: %s differs on %.3f%% of the covered px, "
                   "max %d/255\n", g3f[fi] == QS_FMT_RGB888 ? "rgb888" : "rgb565", qs_method_name(g3[mi]),
                   100.0 * (double)differ / (double)cov, worst);
            pipe_close(&p);
        }
    printf("\n");
    printf("max / mean error against per-pixel Blinn-Phong (1/255, RGB888, pixels both cover; worst and mean over "
           "frames 0, 21, 43)\n\n");
    printf("| scene | n | gouraud | gouraud-highlight | adaptive | phong |\n|---|---:|---|---|---|---|\n");
    if (quality2d(dir) != 0) return 1;

    for (size_t s = 0; s < sizeof specs / sizeof specs[0]; s++)
        for (size_t ni = 0; ni < 4; ni++) {
            pipe3d p;
            if (pipe_open(&p, specs[s], ns[ni], 20.0, QS_FMT_RGB888) != 0) return 1;
            p.sc.mat.n = (uint16_t)ns[ni];
            size_t n = (size_t)p.w * (size_t)p.h;
            uint8_t *fw = malloc(n * 3), *rf = malloc(n * 3), *strip = malloc(n * 3 * 5);
            printf("| %s | %u |", specs[s], ns[ni]);
            for (size_t mi = 0; mi < 4; mi++) {
                int worst = 0;
                double mean = 0;
                for (size_t f = 0; f < 3; f++) {
                    qsim_metrics mt;
                    if (frame_error(&p, ms[mi], frames[f], &mt, fw, rf) != 0) return 1;
                    worst = mt.covered.max_abs > worst ? mt.covered.max_abs : worst;
                    mean += mt.covered.mean_abs / 3.0;
                    if (f == 0 && strip) /* the strip: gouraud | highlight | adaptive | phong | reference */
                        for (int y = 0; y < p.h; y++) {
                            memcpy(strip + ((size_t)y * (size_t)p.w * 5 + mi * (size_t)p.w) * 3, fw + (size_t)y * p.w * 3,
                                   (size_t)p.w * 3);
                            if (mi == 3)
                                memcpy(strip + ((size_t)y * (size_t)p.w * 5 + 4 * (size_t)p.w) * 3,
                                       rf + (size_t)y * p.w * 3, (size_t)p.w * 3);
                        }
                }
                printf(" %d / %.3f |", worst, mean);
            }
            printf("\n");
            if (dir && strip) {
                char path[512], err[256];
                snprintf(path, sizeof path, "%s/quality_%s_n%u.png", dir, specs[s], ns[ni]);
                for (char *c = path + strlen(dir) + 1; *c; c++)
                    if (*c == ':') *c = '-';
                if (qsim_image_write_rgb8(path, strip, p.w * 5, p.h, err, sizeof err) != 0)
                    fprintf(stderr, "qshade-bench: %s\n", err);
            }
            free(fw), free(rf), free(strip);
            pipe_close(&p);
        }
    return 0;
}

int main(int argc, char **argv)
{
    static const qsim_cli_cmd cmds[] = {
        {"sphere", sphere_main}, {"walltime", walltime_main}, {"paths", paths_main}, {"quality", quality_main}};
    return qsim_cli_dispatch(argc, argv, "qshade-bench", usage, cmds, sizeof cmds / sizeof cmds[0], height_field_main);
}
