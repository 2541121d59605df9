/* SPDX-License-Identifier: MIT */
/* qshade-panel: render a scene band by band onto a real SPI panel (spidev + libgpiod) or the
 * simulated one (hal/sim + sim/panel_sim), through the firmware panel driver.
 *
 *   qshade-panel --spi /dev/spidev0.0 --gpiochip gpiochip0 --dc 25 --reset 27 --backlight 18
 *                --panel st7789:240x320 [--rotate 90] --mesh FILE --method M [--fps] [--frames N]
 *   qshade-panel --sim OUT.png --panel ... (--mesh FILE --method M | --pattern) [--check]
 *   qshade-panel --decode DUMP.qspd --panel ... --sim OUT.png
 *
 * Order on real hardware: SPI, then GPIO, then panel init; a failure at any step releases
 * what was opened before (lines go back to their pull state, the fd is closed) and exits 1
 * with one line saying what and why; a usage error exits 2 (sim/cli.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "image.h"
#include "mesh.h"
#include "panel_sim.h"
#include "qshade/panel.h"
#include "qshade/scene.h"
#include "qshade_hal_sim.h"
#include "qshade_linux.h"
#include "scene_defs.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig, stop = 1; }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: qshade-panel --panel CTRL:WxH (--mesh FILE|sphere|torus|cube [--method M] | --pattern)\n"
            "         (--spi DEV --gpiochip CHIP --dc N [--reset N] [--backlight N] [--cs N] | --sim OUT.png [--check])\n"
            "         [--rotate 0|90|180|270] [--mirror none|x|y|xy] [--bgr 0|1] [--invert 0|1]\n"
            "         [--hz HZ] [--spi-mode 0..3] [--band ROWS] [--buffers 1|2] [--frames N] [--fps]\n"
            "         [--dump FILE.qspd] [--mosi FILE.bin]\n"
            "       qshade-panel --decode FILE.qspd --panel CTRL:WxH [--rotate R] [--mirror M] --sim OUT.png\n"
            "  panels:");
    qsim_cli_print_panels(f);
    fprintf(f, "\n  defaults: rotate 0, hz 40000000, band 16 rows, 2 buffers, 1 frame (--fps: 100),\n"
               "  method gouraud-incr; --sim OUT.png|OUT.ppm: the simulated glass; --check compares it with\n"
               "  a full-frame render; --dump records the HAL stream (DC level, bytes, GPIO, times) as a\n"
               "  QSPD file --decode replays, --mosi only the bytes\n");
    qsim_cli_exit_help(f, "setup or runtime failure (SPI, GPIO, panel, mesh, output), --check differs, glass errors");
}

typedef struct {
    bool pattern;
    const qs_scene_params *sp;
    const qs_mesh *mesh;
    const void *scratch;
    size_t scratch_bytes;
    uint16_t *zbuf;
    uint32_t frame;
    double render_s; /* time spent rendering bands */
    uint32_t bands;
} band_ctx;

static qs_err band_cb(void *user, const qs_fb *fb)
{
    band_ctx *c = user;
    double t0 = now_s();
    qs_err e;
    if (c->pattern) {
        e = qs_panel_pattern(fb, c->frame);
    } else {
        (void)qs_fb_clear(fb, 0, 0, 0);
        if (c->zbuf) qs_zbuf_clear(c->zbuf, (size_t)fb->width_px * fb->band_rows);
        qs_target tg = {fb, c->zbuf, 0};
        e = qs_scene_draw(&tg, c->sp, c->mesh, c->scratch, c->scratch_bytes, NULL);
    }
    c->render_s += now_s() - t0;
    c->bands++;
    return e;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* sim glass from a module */
static void glass_of(const qs_panel_module *m, qsim_glass *g)
{
    memset(g, 0, sizeof *g);
    g->ctrl = !strcmp(m->drv->name, "st7789") ? QSIM_CTRL_ST7789
              : !strcmp(m->drv->name, "ili9341") ? QSIM_CTRL_ILI9341 : QSIM_CTRL_GC9A01;
    g->vis_w = m->width_px, g->vis_h = m->height_px, g->vis_x = m->x_offset_px, g->vis_y = m->y_offset_px;
    g->mirror_x = m->mirror_x, g->mirror_y = m->mirror_y, g->bgr = m->bgr, g->inverting = m->invert;
}

int main(int argc, char **argv)
{
    enum {
        O_SPI = QSIM_OPT_LONG, O_GPIOCHIP, O_PANEL, O_MESH, O_METHOD, O_SIM, O_DUMP, O_MOSI, O_DECODE, O_MIRROR,
        O_DC, O_RESET, O_BACKLIGHT, O_CS, O_ROTATE, O_HZ, O_SPI_MODE, O_BAND, O_BUFFERS, O_FRAMES, O_BGR, O_INVERT,
        O_PATTERN, O_FPS, O_CHECK
    };
    static const struct option longopts[] = {
        {"spi", required_argument, NULL, O_SPI}, {"gpiochip", required_argument, NULL, O_GPIOCHIP},
        {"panel", required_argument, NULL, O_PANEL}, {"mesh", required_argument, NULL, O_MESH},
        {"method", required_argument, NULL, O_METHOD}, {"sim", required_argument, NULL, O_SIM},
        {"dump", required_argument, NULL, O_DUMP}, {"mosi", required_argument, NULL, O_MOSI},
        {"decode", required_argument, NULL, O_DECODE}, {"mirror", required_argument, NULL, O_MIRROR},
        {"dc", required_argument, NULL, O_DC}, {"reset", required_argument, NULL, O_RESET},
        {"backlight", required_argument, NULL, O_BACKLIGHT}, {"cs", required_argument, NULL, O_CS},
        {"rotate", required_argument, NULL, O_ROTATE}, {"hz", required_argument, NULL, O_HZ},
        {"spi-mode", required_argument, NULL, O_SPI_MODE}, {"band", required_argument, NULL, O_BAND},
        {"buffers", required_argument, NULL, O_BUFFERS}, {"frames", required_argument, NULL, O_FRAMES},
        {"bgr", required_argument, NULL, O_BGR}, {"invert", required_argument, NULL, O_INVERT},
        {"pattern", no_argument, NULL, O_PATTERN}, {"fps", no_argument, NULL, O_FPS},
        {"check", no_argument, NULL, O_CHECK}, QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-panel", NULL, usage, "", longopts);
    const char *spi_dev = NULL, *chip = NULL, *panel_s = NULL, *mesh_s = NULL;
    const char *sim_out = NULL, *dump_s = NULL, *mosi_s = NULL, *decode_s = NULL;
    long lines_l[QS_GPIO_COUNT] = {-1, -1, -1, -1, -1};
    long rotate = 0, hz = 40000000, spi_mode = -1, band = 16, buffers = 2, frames = 0, bgr = -1, invert = -1;
    bool pattern = false, fps = false, check = false;
    int mirror = 0;
    static const char *const mirrors[] = {"none", "x", "y", "xy"};
    const qs_panel_module *pm = NULL;
    qs_method method = QS_METHOD_GOURAUD_INCR;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_SPI: spi_dev = cl.arg; break;
        case O_GPIOCHIP: chip = cl.arg; break;
        case O_PANEL: ok = qsim_cli_panel(&cl, &pm), panel_s = cl.arg; break;
        case O_MESH: mesh_s = cl.arg; break;
        case O_METHOD: ok = qsim_cli_method(&cl, &method); break;
        case O_SIM: ok = qsim_cli_image_out(&cl, cl.name, cl.arg, false), sim_out = cl.arg; break;
        case O_DUMP: dump_s = cl.arg; break;
        case O_MOSI: mosi_s = cl.arg; break;
        case O_DECODE: decode_s = cl.arg; break;
        case O_MIRROR: ok = qsim_cli_pick(&cl, "mirroring", mirrors, 4, &mirror); break;
        case O_DC: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_DC]); break;
        case O_RESET: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_RESET]); break;
        case O_BACKLIGHT: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_BACKLIGHT]); break;
        case O_CS: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_CS]); break;
        case O_ROTATE:
            ok = qsim_cli_long(&cl, 0, 0, 270, &rotate);
            if (ok && rotate % 90) return qsim_cli_bad_value(&cl, "want 0, 90, 180 or 270");
            break;
        case O_HZ: ok = qsim_cli_long(&cl, 0, 1, 200000000, &hz); break;
        case O_SPI_MODE: ok = qsim_cli_long(&cl, 0, 0, 3, &spi_mode); break;
        case O_BAND: ok = qsim_cli_long(&cl, 0, 1, 2048, &band); break;
        case O_BUFFERS: ok = qsim_cli_long(&cl, 0, 1, 2, &buffers); break;
        case O_FRAMES: ok = qsim_cli_long(&cl, 0, 1, 1000000, &frames); break;
        case O_BGR: ok = qsim_cli_long(&cl, 0, 0, 1, &bgr); break;
        case O_INVERT: ok = qsim_cli_long(&cl, 0, 0, 1, &invert); break;
        case O_PATTERN: pattern = true; break;
        case O_FPS: fps = true; break;
        case O_CHECK: check = true; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
        if (!ok) return cl.status;
    }
    /* ---- validate -------------------------------------------------------------------------- */
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    if (!panel_s) return qsim_cli_usage_error(&cl, "--panel CTRL:WxH is required");
    qs_panel_module mod = *pm;
    if (mirror & 1) mod.mirror_x = !mod.mirror_x;
    if (mirror & 2) mod.mirror_y = !mod.mirror_y;
    if (bgr >= 0) mod.bgr = bgr != 0;
    if (invert >= 0) mod.invert = invert != 0;
    if (spi_mode >= 0) mod.spi_mode = (uint8_t)spi_mode;
    bool sim = sim_out != NULL;
    if (decode_s) {
        if (!sim) return qsim_cli_usage_error(&cl, "--decode needs --sim OUT.png");
        qsim_glass g;
        glass_of(&mod, &g);
        qsim_panel sp;
        char err[512];
        if (qsim_panel_init(&sp, &g) != 0) { fprintf(stderr, "qshade-panel: simulated panel: out of memory\n"); return 1; }
        qs_sim_sink s = qsim_panel_sink(&sp);
        int rc = qsim_dump_replay(decode_s, &s, err, sizeof err);
        if (rc != 0) fprintf(stderr, "qshade-panel: %s\n", err);
        qsim_panel_finish(&sp);
        printf("decode: %llu bytes, %llu commands, %llu pixels, %u protocol errors\n",
               (unsigned long long)sp.offset, (unsigned long long)sp.commands, (unsigned long long)sp.pixels,
               (unsigned)sp.n_errors);
        qsim_panel_print_errors(&sp, stdout, 20);
        if (rc == 0 && qsim_panel_write_image(&sp, (int)(rotate / 90), sim_out, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-panel: %s\n", err);
            rc = -1;
        }
        if (rc == 0) printf("wrote %s\n", sim_out);
        bool clean = sp.n_errors == 0;
        qsim_panel_free(&sp);
        return rc == 0 && clean ? 0 : 1;
    }
    if (!pattern == !mesh_s) return qsim_cli_usage_error(&cl, "give exactly one of --mesh and --pattern");
    if (!sim && (!spi_dev || !chip || lines_l[QS_GPIO_DC] < 0))
        return qsim_cli_usage_error(&cl, "a real panel needs --spi, --gpiochip and --dc (or use --sim OUT.png)");
    if (check && !sim) return qsim_cli_usage_error(&cl, "--check needs --sim");
    if (!frames) frames = fps ? 100 : 1;

    /* ---- resources (released in reverse at `out`) ---------------------------------------------- */
    int rc = 1;
    char err[512] = "", why[QS_LINUX_WHY_LEN] = "";
    qsim_mesh mesh;
    memset(&mesh, 0, sizeof mesh);
    qsim_panel sp;
    memset(&sp, 0, sizeof sp);
    qs_sim_hal simh;
    qs_linux_spi lspi;
    qs_linux_gpio lgpio;
    memset(&lspi, 0, sizeof lspi), lspi.fd = -1;
    memset(&lgpio, 0, sizeof lgpio);
    qs_hal_spi hspi;
    qs_hal_gpio hgpio;
    qs_hal_time htime;
    qs_sim_dump dump, mosi;
    memset(&dump, 0, sizeof dump), memset(&mosi, 0, sizeof mosi);
    qs_sim_tee tee_files, tee_all;
    qs_sim_tap tap;
    bool use_tap = false, panel_ready = false;
    qs_panel panel;
    uint8_t *buf[2] = {NULL, NULL};
    uint16_t *zbuf = NULL;
    void *scratch = NULL;
    double *times = NULL;
    uint8_t *ref = NULL;
    uint16_t *view = NULL;
    qs_scene_params sparams;
    qs_xform mv;
    qsim_scene sc;

    if (dump_s && qs_sim_dump_open(&dump, dump_s, false, err, sizeof err) != 0) goto fail;
    if (mosi_s && qs_sim_dump_open(&mosi, mosi_s, true, err, sizeof err) != 0) goto fail;
    qs_sim_tee_init(&tee_files, dump_s ? &dump.sink : NULL, mosi_s ? &mosi.sink : NULL);

    if (sim) {
        qsim_glass g;
        glass_of(&mod, &g);
        if (qsim_panel_init(&sp, &g) != 0) { snprintf(err, sizeof err, "simulated panel: out of memory"); goto fail; }
        qs_sim_sink ps = qsim_panel_sink(&sp);
        qs_sim_tee_init(&tee_all, &ps, &tee_files.out);
        uint32_t lines = (1u << QS_GPIO_DC) | (1u << QS_GPIO_RESET) | (1u << QS_GPIO_BACKLIGHT);
        qs_sim_hal_init(&simh, &tee_all.out, lines, (uint32_t)hz);
        qs_sim_hal_set_async(&simh, buffers == 2 ? QS_SIM_ASYNC_DEFERRED : QS_SIM_ASYNC_OFF);
        hspi = simh.spi, hgpio = simh.gpio, htime = simh.time;
        simh.chunk_bytes = 4096; /* count transfers as spidev's default bufsiz would */
    } else {
        signal(SIGINT, on_signal);
        signal(SIGTERM, on_signal);
        if (qs_linux_spi_open(&lspi, spi_dev, (uint32_t)hz, &hspi, why) != QS_OK) {
            snprintf(err, sizeof err, "%s", why);
            goto fail;
        }
        int lines[QS_GPIO_COUNT];
        for (int i = 0; i < QS_GPIO_COUNT; i++) lines[i] = (int)lines_l[i];
        if (qs_linux_gpio_open(&lgpio, chip, lines, &hgpio, why) != QS_OK) {
            snprintf(err, sizeof err, "%s", why);
            goto fail;
        }
        qs_linux_time_init(&htime);
        if (dump_s || mosi_s) {
            qs_sim_tap_init(&tap, &hspi, &hgpio, &htime, &tee_files.out, (uint32_t)hz);
            use_tap = true;
        }
    }
    qs_panel_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.module = mod;
    cfg.rotation = (qs_panel_rotation)(rotate / 90);
    cfg.spi_hz = (uint32_t)hz;
    const qs_hal_spi *S = use_tap ? &tap.spi : &hspi;
    const qs_hal_gpio *G = use_tap ? &tap.gpio : &hgpio;
    const qs_hal_time *T = use_tap ? &tap.time : &htime;
    qs_err e = qs_panel_setup(&panel, &cfg, S, G, T);
    if (e != QS_OK) { snprintf(err, sizeof err, "panel setup: %s", qs_err_name(e)); goto fail; }
    uint16_t W = panel.width_px, H = panel.height_px;
    if (band > H) band = H;

    /* the scene */
    band_ctx bc;
    memset(&bc, 0, sizeof bc);
    bc.pattern = pattern;
    if (mesh_s) {
        if (qsim_mesh_from_spec(mesh_s, &mesh, err, sizeof err) != 0) goto fail;
        if (qsim_scene_for_mesh(&sc, W, H, mesh.radius, 360.0 / 512.0 * 4, 20.0, 32, err, sizeof err) != 0) goto fail;
        scratch = malloc((size_t)mesh.m.n_vert * QS_SCENE_VTX_BYTES + 1);
        zbuf = sc.zbuf ? malloc((size_t)W * (size_t)band * sizeof *zbuf) : NULL;
        if (!scratch || (sc.zbuf && !zbuf)) { snprintf(err, sizeof err, "out of memory"); goto fail; }
        bc.sp = &sparams, bc.mesh = &mesh.m, bc.scratch = scratch;
        bc.scratch_bytes = (size_t)mesh.m.n_vert * QS_SCENE_VTX_BYTES, bc.zbuf = zbuf;
    }
    size_t band_bytes = QS_PANEL_BAND_BYTES(W, band);
    buf[0] = malloc(band_bytes);
    buf[1] = buffers == 2 ? malloc(band_bytes) : NULL;
    times = calloc((size_t)frames, sizeof *times);
    if (!buf[0] || (buffers == 2 && !buf[1]) || !times) { snprintf(err, sizeof err, "out of memory"); goto fail; }

    printf("panel: %s (%s), %ux%u logical, rotate %ld, MADCTL 0x%02X, offsets col %u row %u, SPI %ld Hz mode %u%s\n",
           panel_s, mod.drv->name, W, H, rotate, panel.madctl, panel.col0, panel.row0, hz, mod.spi_mode,
           sim ? " (simulated)" : "");
    printf("RAM: %ld x %zu B band buffer%s (%ld rows) + %zu B z band + %zu B qs_panel\n", buffers, band_bytes,
           buffers == 2 ? "s" : "", band, zbuf ? (size_t)W * (size_t)band * 2 : 0, sizeof panel);
    double t_init = now_s();
    e = qs_panel_init(&panel);
    if (e != QS_OK) {
        snprintf(err, sizeof err, "panel init failed: %s (SPI or GPIO transfer)", qs_err_name(e));
        goto fail;
    }
    panel_ready = true;
    t_init = now_s() - t_init;
    if (fps) printf("init: %.1f ms%s\n", sim ? (double)simh.now_ns * 1e-6 : t_init * 1e3, sim ? " (virtual time)" : "");

    qs_panel_bands bands = {{buf[0], buf[1]}, band_bytes, (uint16_t)band, QS_PANEL_BANDS_PANEL, false};
    qs_panel_stats st0 = panel.stats;
    uint64_t xfer0 = sim ? simh.chunks : lspi.transfers, vt0 = sim ? simh.now_ns : 0;
    double render_total = 0;
    long done_frames = 0;
    for (long k = 0; k < frames && !stop; k++) {
        double t0 = now_s();
        bc.frame = (uint32_t)k;
        bc.render_s = 0;
        if (mesh_s) {
            if (qsim_scene_xform(&sc, (uint32_t)k, &mv) != 0) { snprintf(err, sizeof err, "scene transform refused"); goto fail; }
            qsim_scene_params(&sc, &mv, method, &sparams);
            e = qs_scene_prepare(&sparams, &mesh.m, scratch, bc.scratch_bytes);
            if (e != QS_OK) { snprintf(err, sizeof err, "frame %ld: prepare: %s", k, qs_err_name(e)); goto fail; }
        }
        e = qs_panel_stream(&panel, NULL, &bands, band_cb, &bc);
        if (e != QS_OK) { snprintf(err, sizeof err, "frame %ld: %s", k, qs_err_name(e)); goto fail; }
        if (k == 0) (void)qs_panel_backlight(&panel, true);
        times[k] = now_s() - t0;
        render_total += bc.render_s;
        done_frames++;
        if (k == 0 && frames > 1) {
            /* steady state from frame 1 on: the window (CASET/RASET) is cached after frame 0 */
            printf("frame 0: %u bytes, %u HAL writes\n", (unsigned)(panel.stats.bytes - st0.bytes),
                   (unsigned)(panel.stats.writes - st0.writes));
            st0 = panel.stats;
            xfer0 = sim ? simh.chunks : lspi.transfers, vt0 = sim ? simh.now_ns : 0;
            render_total = 0;
        }
    }
    long counted = done_frames > 1 ? done_frames - 1 : done_frames;
    if (counted) {
        double nf = (double)counted;
        uint64_t bytes = panel.stats.bytes - st0.bytes, writes = panel.stats.writes - st0.writes;
        uint64_t xfers = (sim ? simh.chunks : lspi.transfers) - xfer0;
        printf("per frame%s: %.0f bytes, %.1f HAL writes, %.1f spidev transfers (bufsiz %zu), %.0f bands of %ld rows\n",
               done_frames > 1 ? " (from frame 1)" : "", (double)bytes / nf, (double)writes / nf, (double)xfers / nf,
               sim ? (size_t)4096 : lspi.bufsiz, (double)(panel.stats.bands - st0.bands) / nf, band);
        double link = (double)bytes / nf * 8.0 / (double)hz;
        printf("link: %.2f ms/frame at %ld Hz = %.1f fps at most\n", link * 1e3, hz, 1.0 / link);
        if (sim) printf("virtual time: %.2f ms/frame\n", (double)(simh.now_ns - vt0) / nf * 1e-6);
        if (fps) {
            qsort(times, (size_t)done_frames, sizeof *times, cmp_double);
            double med = times[done_frames / 2];
            printf("measured: median %.3f ms/frame (%.1f fps), render mean %.3f ms/frame (%.3f ms/band)%s\n", med * 1e3,
                   1.0 / med, render_total / nf * 1e3, render_total / (double)(panel.stats.bands - st0.bands) * 1e3,
                   sim ? " (the simulated link costs no wall time)" : "");
        }
    }
    if (stop) printf("interrupted after %ld frames\n", done_frames);
    rc = 0;
    if (sim) {
        qsim_panel_finish(&sp);
        printf("sim: %llu bytes, %llu commands, %llu pixels, %u protocol errors, HAL misuse 0x%x\n",
               (unsigned long long)sp.offset, (unsigned long long)sp.commands, (unsigned long long)sp.pixels,
               (unsigned)sp.n_errors, (unsigned)simh.misuse);
        qsim_panel_print_errors(&sp, stdout, 20);
        if (sp.n_errors || simh.misuse) rc = 1;
        if (qsim_panel_write_image(&sp, (int)(rotate / 90), sim_out, err, sizeof err) != 0) goto fail;
        printf("wrote %s\n", sim_out);
        if (check && done_frames) {
            /* the last frame rendered as one full-frame band, compared with the glass */
            size_t px = (size_t)W * H;
            ref = malloc(px * 2);
            view = malloc(px * sizeof *view);
            uint16_t *zfull = zbuf ? malloc(px * sizeof *zfull) : NULL;
            qs_fb fb;
            if (!ref || !view || (zbuf && !zfull) ||
                qs_fb_init(&fb, ref, px * 2, QS_FMT_RGB565_BE, W, H, 0, H, 0) != QS_OK) {
                free(zfull);
                snprintf(err, sizeof err, "out of memory");
                goto fail;
            }
            bc.zbuf = zfull;
            e = band_cb(&bc, &fb);
            free(zfull);
            qsim_panel_view565(&sp, (int)(rotate / 90), view);
            size_t diff = 0;
            for (size_t i = 0; i < px; i++) diff += view[i] != (uint16_t)(ref[2 * i] << 8 | ref[2 * i + 1]);
            printf("check: glass %s the framebuffer render (%zu of %zu px differ)\n",
                   e == QS_OK && diff == 0 ? "equals" : "DIFFERS FROM", diff, px);
            if (e != QS_OK || diff) rc = 1;
        }
    }
    goto out;
fail:
    fprintf(stderr, "qshade-panel: %s\n", err[0] ? err : "failed");
    rc = 1;
out:
    if (!sim && panel_ready && rc != 0) (void)qs_panel_backlight(&panel, false);
    if (!sim) {
        qs_linux_gpio_close(&lgpio);
        qs_linux_spi_close(&lspi);
    }
    if (qs_sim_dump_close(&dump) != 0 && dump_s) fprintf(stderr, "qshade-panel: %s: write failed\n", dump_s), rc = 1;
    if (qs_sim_dump_close(&mosi) != 0 && mosi_s) fprintf(stderr, "qshade-panel: %s: write failed\n", mosi_s), rc = 1;
    qsim_panel_free(&sp);
    qsim_mesh_free(&mesh);
    free(buf[0]), free(buf[1]), free(zbuf), free(scratch), free(times), free(ref), free(view);
    return rc;
}
