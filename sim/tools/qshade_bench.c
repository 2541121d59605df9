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
 * No clock is read; output is a few key=value lines. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/shade.h"
#include "image.h"

#if defined(__GNUC__) && !defined(__clang__)
#define BENCH_NOINLINE __attribute__((noinline, noipa))
#else
#define BENCH_NOINLINE __attribute__((noinline))
#endif

#define FB_W 320
#define FB_H 240
#define GRID_X 40
#define GRID_Y 25
#define NVTX ((GRID_X + 1) * (GRID_Y + 1))
#define NTRI (GRID_X * GRID_Y * 2)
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
    static qs_nvtx vtx[NVTX];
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

static int usage(void)
{
    fprintf(stderr, "usage: qshade-bench --method flat|gouraud|gouraud-incr|phong "
                    "--format rgb888|rgb565 --frames N [--png FILE]\n");
    return 2;
}

int main(int argc, char **argv)
{
    const char *mname = "gouraud-incr", *fname = "rgb888", *png = NULL;
    long frames = 3;
    for (int i = 1; i < argc; i++) {
        if (i + 1 < argc && !strcmp(argv[i], "--method")) mname = argv[++i];
        else if (i + 1 < argc && !strcmp(argv[i], "--format")) fname = argv[++i];
        else if (i + 1 < argc && !strcmp(argv[i], "--png")) png = argv[++i];
        else if (i + 1 < argc && !strcmp(argv[i], "--frames")) {
            char *end;
            frames = strtol(argv[++i], &end, 10);
            if (*end || frames < 1 || frames > 1000) return usage();
        } else return usage();
    }
    qs_method m;
    if (qs_method_parse(mname, &m) != QS_OK) {
        fprintf(stderr, "qshade-bench: unknown or compiled-out method '%s'\n", mname);
        return 2;
    }
    qs_format fmt;
    if (!strcmp(fname, "rgb888")) fmt = QS_FMT_RGB888;
    else if (!strcmp(fname, "rgb565")) fmt = QS_FMT_RGB565_LE;
    else return usage();

    static uint8_t pixels[FB_W * FB_H * 3];
    static uint8_t counts[FB_W * FB_H];
    static bench_tri tri[NTRI];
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
    bench_scene sc = {&fb, m, &light, &mat, tri, NTRI};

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
    printf("triangles_per_frame=%d\n", NTRI);
    printf("spans_per_frame=%ld\n", spans);
    printf("frame_fnv1a=%08x\n", sum);
    return 0;
}
