/* SPDX-License-Identifier: MIT */
/* qshade-node: the CAN display node daemon (docs/protocol.md). Takes draw-command messages on
 * its request ID (0x600 + node), renders them through the executor, answers on 0x680 + node,
 * and presents to a panel (spidev + libgpiod, as qshade-panel), the simulated panel, or an
 * image file.
 *
 *   qshade-node --can can0 --node 5 --sim OUT.png           PRESENT writes the frame to OUT
 *   qshade-node --can can0 --node 5 --panel st7789:240x320 --spi /dev/spidev0.0
 *               --gpiochip gpiochip0 --dc 25 [--reset 27] [--backlight 18] [--rotate 90] ..
 *   qshade-node --can can0 --node 5 --panel st7789:240x320 --sim OUT.png   (simulated glass)
 *   options: [--fd [--brs]] [--bs N] [--stmin CODE] [--isotp-kernel] [--slots N] [--slot-kb K]
 *            [--max-msgs N] [--present-log FILE] [--quiet]
 *            [--key-file KEY [--fresh-file FILE] [--tag-len 4..16] [--reserve N]]   authenticated
 *
 * Transport: the library's ISO-TP (firmware/proto qs_node) on a SocketCAN raw socket, or with
 * --isotp-kernel the kernel's CAN_ISOTP socket and only the message layer (qs_proto_node).
 * SIGINT/SIGTERM end it cleanly (stats printed). Exit 0 on a clean
 * stop, 1 on a setup failure (one line: what and why), 2 for a usage error (sim/cli.h). */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "image.h"
#include "keyfile.h"
#include "panel_sim.h"
#include "qshade/panel.h"
#include "qshade/proto.h"
#include "qshade/scene.h"
#include "qshade_hal_sim.h"
#include "qshade_linux.h"

#define FRAME_BYTES ((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * 3u)
#define MAX_VERT 65536u

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig, stop = 1; }

static void usage(FILE *f)
{
    fprintf(f,
            "usage: qshade-node --can IF --node N (--sim OUT.png | --panel CTRL:WxH (--spi DEV --gpiochip CHIP\n"
            "                   --dc N [--reset N] [--backlight N] [--cs N] | --sim OUT.png))\n"
            "                   [--rotate 0|90|180|270] [--mirror none|x|y|xy] [--bgr 0|1] [--invert 0|1]\n"
            "                   [--hz HZ] [--spi-mode 0..3] [--band ROWS]\n"
            "                   [--fd [--brs]] [--bs N] [--stmin CODE] [--isotp-kernel]\n"
            "                   [--slots N] [--slot-kb K] [--max-msgs N] [--present-log FILE] [--quiet]\n"
            "                   [--key-file KEY [--fresh-file FILE] [--tag-len 4..16] [--reserve N] [--no-stale-check]]\n"
            "  requests on 0x600+N, replies on 0x680+N (N 1..127); --sim OUT.png|OUT.ppm without --panel\n"
            "  writes the frame at every PRESENT (only presented frames: none presented, no file); with\n"
            "  --panel the simulated glass, written at the end; --present-log appends a line per\n"
            "  presented frame (its id, messages and the CRC-32 of its RGB8 pixels, as qshade-sim --crc);\n"
            "  --isotp-kernel uses the kernel's CAN_ISOTP socket; SIGINT/SIGTERM stop it (stats printed)\n"
            "  --key-file: authenticated mode (docs/protocol-auth.md): only messages sealed with this\n"
            "  AES-128 key for node N are applied (the file: 32 hex digits, no access for others, no\n"
            "  group write); the freshness floor survives restarts in --fresh-file (default KEY.fresh,\n"
            "  stored every --reserve messages, default 1024); --tag-len bytes of CMAC (default 8);\n"
            "  --no-stale-check: a failed tag is refused as AUTH at once (half the work per forgery;\n"
            "  replays are then counted as forgeries)\n"
            "  panels:");
    qsim_cli_print_panels(f);
    fprintf(f, "\n  defaults: slots 4 of 1024 KiB, rotate 0, hz 40000000, band 16 rows\n");
    qsim_cli_exit_help(f, "setup or runtime failure (CAN interface, panel, SPI, GPIO, output file)");
}

static uint64_t now_us(void) { return qsim_mono_us(); }

/* ---- presenting ---------------------------------------------------------------------------- */
typedef struct {
    const char *image;       /* --sim without --panel */
    qs_panel *panel;         /* a real or simulated panel */
    qs_panel_bands bands;
    const qs_fb *src;        /* the executor's frame during a present */
    uint32_t presents, present_errors;
    FILE *log;               /* --present-log */
    const qs_proto_node *node; /* the frame being presented */
    bool backlight_on;
    bool quiet;
} present_ctx;

/* a band of the panel from the executor's frame (any format; outside its viewport: black) */
static qs_err band_from_frame(void *user, const qs_fb *band)
{
    present_ctx *c = user;
    for (uint16_t r = 0; r < band->band_rows; r++) {
        uint16_t y = (uint16_t)(band->band_y0 + r);
        uint8_t *row = band->pixels + (size_t)r * band->pitch_bytes;
        for (uint16_t x = 0; x < band->width_px; x++) {
            uint8_t rgb[3] = {0, 0, 0};
            if (x < c->src->width_px && y < c->src->height_px) (void)qs_fb_get_rgb888(c->src, x, y, rgb);
            (void)qs_fb_pack_rgb888(QS_FMT_RGB565_BE, rgb[0], rgb[1], rgb[2], row + 2u * x);
        }
    }
    return QS_OK;
}

static qs_err present(void *user, const qs_fb *fb)
{
    present_ctx *c = user;
    qs_err e = QS_OK;
    if (c->panel) {
        c->src = fb;
        e = qs_panel_stream(c->panel, NULL, &c->bands, band_from_frame, c);
        if (e == QS_OK && !c->backlight_on) e = qs_panel_backlight(c->panel, true), c->backlight_on = e == QS_OK;
    } else if (c->image) {
        char err[256];
        if (qsim_image_write_fb(c->image, fb, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-node: %s\n", err);
            e = QS_EIO;
        }
    }
    c->presents++;
    if (c->log) {
        uint32_t crc = 0;
        if (qsim_fb_crc32(fb, &crc) != 0) e = QS_EIO;
        fprintf(c->log, "present %u frame 0x%04x msgs %u crc32 %08x%s\n", (unsigned)c->presents, (unsigned)c->node->frame.id,
                (unsigned)c->node->frame.msgs + 1u, (unsigned)crc, e == QS_OK ? "" : " failed");
        if (fflush(c->log) != 0) e = QS_EIO;
    }
    if (e != QS_OK) c->present_errors++;
    return e;
}

/* ---- authenticated mode: the floor in the freshness file ------------------------------------- */
typedef struct {
    const char *path;
    unsigned stores;
} fresh_store_ctx;

static qs_err fresh_store(void *user, uint64_t value)
{
    fresh_store_ctx *c = user;
    char err[512];
    if (qsim_fresh_store(c->path, value, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-node: %s\n", err);
        return QS_EIO;
    }
    c->stores++;
    return QS_OK;
}

static void print_stats(const char *ifname, const qs_proto_stats *s, const present_ctx *pc, const qs_linux_can *can,
                        const qs_linux_isotp *kis, const qs_proto_node *pn)
{
    printf("qshade-node: %s: %u messages applied, %u refused, %u transport errors, %u replies dropped, "
           "%u frames presented (%u failed), %u triangles, render us last %u max %u total %u\n",
           ifname, (unsigned)s->msgs_ok, (unsigned)s->msgs_bad, (unsigned)s->transport_errors,
           (unsigned)s->replies_dropped, (unsigned)s->frames, (unsigned)pc->present_errors, (unsigned)s->tris,
           (unsigned)s->render_us_last, (unsigned)s->render_us_max, (unsigned)s->render_us_total);
    if (can && can->fd >= 0)
        printf("qshade-node: CAN %llu frames in, %llu out, %llu error frames, %llu tx queue full, state %s\n",
               (unsigned long long)can->rx_frames, (unsigned long long)can->tx_frames,
               (unsigned long long)can->err_frames, (unsigned long long)can->tx_full,
               qs_linux_can_state_name(can->state));
    if (kis && kis->fd >= 0)
        printf("qshade-node: CAN_ISOTP %llu messages in, %llu replies out, %llu receive errors\n",
               (unsigned long long)kis->rx_msgs, (unsigned long long)kis->tx_msgs, (unsigned long long)kis->rx_errors);
    if (pn->cfg.auth) {
        const qs_auth_rx *a = &pn->auth;
        printf("qshade-node: auth: %u accepted, %u forged, %u stale (replays), %u malformed or plain, %u noise, "
               "%u exhausted, %u store failures; floor %llu, stored %llu\n",
               (unsigned)a->accepted, (unsigned)a->bad_tag, (unsigned)a->stale, (unsigned)a->malformed,
               (unsigned)a->crc, (unsigned)a->exhausted, (unsigned)a->store_failed,
               (unsigned long long)qs_auth_floor(a), (unsigned long long)a->persisted);
    }
    fflush(stdout);
}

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
        O_CAN = QSIM_OPT_LONG, O_NODE, O_SIM, O_PANEL, O_SPI, O_GPIOCHIP, O_DC, O_RESET, O_BACKLIGHT, O_CS, O_ROTATE,
        O_MIRROR, O_BGR, O_INVERT, O_HZ, O_SPI_MODE, O_BAND, O_FD, O_BRS, O_BS, O_STMIN, O_KERNEL, O_SLOTS,
        O_SLOT_KB, O_MAX_MSGS, O_PRESENT_LOG, O_QUIET, O_KEY_FILE, O_FRESH_FILE, O_TAG_LEN, O_RESERVE, O_NO_STALE
    };
    static const struct option longopts[] = {
        {"can", required_argument, NULL, O_CAN}, {"node", required_argument, NULL, O_NODE},
        {"sim", required_argument, NULL, O_SIM}, {"panel", required_argument, NULL, O_PANEL},
        {"spi", required_argument, NULL, O_SPI}, {"gpiochip", required_argument, NULL, O_GPIOCHIP},
        {"dc", required_argument, NULL, O_DC}, {"reset", required_argument, NULL, O_RESET},
        {"backlight", required_argument, NULL, O_BACKLIGHT}, {"cs", required_argument, NULL, O_CS},
        {"rotate", required_argument, NULL, O_ROTATE}, {"mirror", required_argument, NULL, O_MIRROR},
        {"bgr", required_argument, NULL, O_BGR}, {"invert", required_argument, NULL, O_INVERT},
        {"hz", required_argument, NULL, O_HZ}, {"spi-mode", required_argument, NULL, O_SPI_MODE},
        {"band", required_argument, NULL, O_BAND}, {"fd", no_argument, NULL, O_FD}, {"brs", no_argument, NULL, O_BRS},
        {"bs", required_argument, NULL, O_BS}, {"stmin", required_argument, NULL, O_STMIN},
        {"isotp-kernel", no_argument, NULL, O_KERNEL}, {"slots", required_argument, NULL, O_SLOTS},
        {"slot-kb", required_argument, NULL, O_SLOT_KB}, {"max-msgs", required_argument, NULL, O_MAX_MSGS},
        {"present-log", required_argument, NULL, O_PRESENT_LOG}, {"quiet", no_argument, NULL, O_QUIET},
        {"key-file", required_argument, NULL, O_KEY_FILE}, {"fresh-file", required_argument, NULL, O_FRESH_FILE},
        {"tag-len", required_argument, NULL, O_TAG_LEN}, {"reserve", required_argument, NULL, O_RESERVE},
        {"no-stale-check", no_argument, NULL, O_NO_STALE},
        QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-node", NULL, usage, "", longopts);
    const char *ifname = NULL, *sim_out = NULL, *log_path = NULL, *panel_s = NULL, *spi_dev = NULL, *chip = NULL;
    long node_l = 0, bs = 0, stmin = 0, slots = 4, slot_kb = 1024, max_msgs = 0;
    const char *key_path = NULL, *fresh_path = NULL;
    long tag_len = -1, reserve = -1;
    bool no_stale = false;
    long lines_l[QS_GPIO_COUNT] = {-1, -1, -1, -1, -1};
    long rotate = 0, hz = 40000000, spi_mode = -1, band = 16, bgr = -1, invert = -1;
    bool fd = false, brs = false, kernel = false, quiet = false;
    int mirror = 0;
    static const char *const mirrors[] = {"none", "x", "y", "xy"};
    const qs_panel_module *pm = NULL;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_CAN: ifname = cl.arg; break;
        case O_NODE: ok = qsim_cli_long(&cl, 0, 1, 127, &node_l); break;
        case O_SIM: ok = qsim_cli_image_out(&cl, cl.name, cl.arg, false), sim_out = cl.arg; break;
        case O_PANEL: ok = qsim_cli_panel(&cl, &pm), panel_s = cl.arg; break;
        case O_SPI: spi_dev = cl.arg; break;
        case O_GPIOCHIP: chip = cl.arg; break;
        case O_DC: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_DC]); break;
        case O_RESET: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_RESET]); break;
        case O_BACKLIGHT: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_BACKLIGHT]); break;
        case O_CS: ok = qsim_cli_long(&cl, 0, 0, 65535, &lines_l[QS_GPIO_CS]); break;
        case O_ROTATE:
            ok = qsim_cli_long(&cl, 0, 0, 270, &rotate);
            if (ok && rotate % 90) return qsim_cli_bad_value(&cl, "want 0, 90, 180 or 270");
            break;
        case O_MIRROR: ok = qsim_cli_pick(&cl, "mirroring", mirrors, 4, &mirror); break;
        case O_BGR: ok = qsim_cli_long(&cl, 0, 0, 1, &bgr); break;
        case O_INVERT: ok = qsim_cli_long(&cl, 0, 0, 1, &invert); break;
        case O_HZ: ok = qsim_cli_long(&cl, 0, 1, 200000000, &hz); break;
        case O_SPI_MODE: ok = qsim_cli_long(&cl, 0, 0, 3, &spi_mode); break;
        case O_BAND: ok = qsim_cli_long(&cl, 0, 1, 2048, &band); break;
        case O_FD: fd = true; break;
        case O_BRS: brs = true; break;
        case O_BS: ok = qsim_cli_long(&cl, 0, 0, 255, &bs); break;
        case O_STMIN:
            ok = qsim_cli_long(&cl, 0, 0, 255, &stmin);
            if (ok && stmin > 0x7F && (stmin < 0xF1 || stmin > 0xF9))
                return qsim_cli_bad_value(&cl, "a reserved code; want 0..0x7F (ms) or 0xF1..0xF9 (100..900 us)");
            break;
        case O_KERNEL: kernel = true; break;
        case O_SLOTS: ok = qsim_cli_long(&cl, 0, 0, QS_CFG_PROTO_MAX_SLOTS, &slots); break;
        case O_SLOT_KB: ok = qsim_cli_long(&cl, 0, 1, 1344, &slot_kb); break;
        case O_MAX_MSGS: ok = qsim_cli_long(&cl, 0, 1, 1000000000, &max_msgs); break;
        case O_PRESENT_LOG: log_path = cl.arg; break;
        case O_QUIET: quiet = true; break;
        case O_KEY_FILE: key_path = cl.arg; break;
        case O_FRESH_FILE: fresh_path = cl.arg; break;
        case O_TAG_LEN: ok = qsim_cli_long(&cl, 0, QS_AUTH_TAG_MIN, QS_AUTH_TAG_MAX, &tag_len); break;
        case O_RESERVE: ok = qsim_cli_long(&cl, 0, 0, 1000000000, &reserve); break;
        case O_NO_STALE: no_stale = true; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
        if (!ok) return cl.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    if (!ifname || !node_l) return qsim_cli_usage_error(&cl, "--can IF and --node N (1..127) are required");
    if (!sim_out && !panel_s) return qsim_cli_usage_error(&cl, "give --sim OUT.png or --panel (a real or simulated panel)");
    if (panel_s && !sim_out && (!spi_dev || !chip || lines_l[QS_GPIO_DC] < 0))
        return qsim_cli_usage_error(&cl, "a real panel needs --spi, --gpiochip and --dc (or --sim OUT.png)");
    if (brs && !fd) return qsim_cli_usage_error(&cl, "--brs needs --fd");
    if (!key_path && (fresh_path || tag_len >= 0 || reserve >= 0 || no_stale))
        return qsim_cli_usage_error(&cl, "--fresh-file, --tag-len, --reserve and --no-stale-check need --key-file");
    qs_panel_module mod;
    memset(&mod, 0, sizeof mod);
    if (pm) {
        mod = *pm;
        if (mirror & 1) mod.mirror_x = !mod.mirror_x;
        if (mirror & 2) mod.mirror_y = !mod.mirror_y;
        if (bgr >= 0) mod.bgr = bgr != 0;
        if (invert >= 0) mod.invert = invert != 0;
        if (spi_mode >= 0) mod.spi_mode = (uint8_t)spi_mode;
    }
    uint8_t node = (uint8_t)node_l;

    /* ---- resources ------------------------------------------------------------------------ */
    int rc = 1;
    char why[QS_LINUX_WHY_LEN] = "", err[512] = "";
    qs_linux_can can;
    qs_linux_isotp kis;
    memset(&can, 0, sizeof can), can.fd = -1;
    memset(&kis, 0, sizeof kis), kis.fd = -1;
    qs_linux_spi lspi;
    qs_linux_gpio lgpio;
    memset(&lspi, 0, sizeof lspi), lspi.fd = -1;
    memset(&lgpio, 0, sizeof lgpio);
    qsim_panel glass;
    memset(&glass, 0, sizeof glass);
    bool glass_used = false;
    qs_sim_hal simh;
    qs_panel panel;
    present_ctx pc;
    memset(&pc, 0, sizeof pc);
    pc.quiet = quiet;
    uint8_t *frame = calloc(FRAME_BYTES, 1), *rx = malloc(8192), *bandbuf[2] = {NULL, NULL};
    void *scratch = malloc((size_t)MAX_VERT * QS_SCENE_VTX_BYTES);
    uint16_t *zbuf = malloc((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * sizeof *zbuf);
    qs_proto_slot_mem smem[QS_CFG_PROTO_MAX_SLOTS];
    memset(smem, 0, sizeof smem);
    qs_exec *ex = calloc(1, sizeof *ex);
    qs_node *qn = calloc(1, sizeof *qn);
    qs_proto_node *pn = calloc(1, sizeof *pn);
    bool ok = frame && rx && scratch && zbuf && ex && qn && pn;
    for (long i = 0; i < slots && ok; i++) {
        smem[i].cap = (uint32_t)(slot_kb * 1024);
        ok = (smem[i].buf = malloc(smem[i].cap)) != NULL;
    }
    qs_hal_time htime;
    qs_linux_time_init(&htime);
    if (!ok) { snprintf(err, sizeof err, "out of memory"); goto fail; }
    if (qs_exec_init(ex, frame, FRAME_BYTES, 0, 0) != QS_OK ||
        qs_exec_set_scene_mem(ex, scratch, (size_t)MAX_VERT * QS_SCENE_VTX_BYTES, zbuf,
                              (size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM) != QS_OK) {
        snprintf(err, sizeof err, "executor init failed");
        goto fail;
    }

    /* the panel (if any) first: a bad panel setup should not leave a node answering */
    /* the panel keeps pointers to these tables: they live as long as main */
    qs_hal_spi hspi;
    qs_hal_gpio hgpio;
    qs_hal_time ptime = htime;
    if (panel_s) {
        if (sim_out) {
            qsim_glass g;
            glass_of(&mod, &g);
            if (qsim_panel_init(&glass, &g) != 0) { snprintf(err, sizeof err, "simulated panel: out of memory"); goto fail; }
            glass_used = true;
            qs_sim_sink ps = qsim_panel_sink(&glass);
            qs_sim_hal_init(&simh, &ps, (1u << QS_GPIO_DC) | (1u << QS_GPIO_RESET) | (1u << QS_GPIO_BACKLIGHT), (uint32_t)hz);
            hspi = simh.spi, hgpio = simh.gpio, ptime = simh.time;
        } else {
            if (qs_linux_spi_open(&lspi, spi_dev, (uint32_t)hz, &hspi, why) != QS_OK) { snprintf(err, sizeof err, "%s", why); goto fail; }
            int lines[QS_GPIO_COUNT];
            for (int i = 0; i < QS_GPIO_COUNT; i++) lines[i] = (int)lines_l[i];
            if (qs_linux_gpio_open(&lgpio, chip, lines, &hgpio, why) != QS_OK) { snprintf(err, sizeof err, "%s", why); goto fail; }
        }
        qs_panel_config pcfg;
        memset(&pcfg, 0, sizeof pcfg);
        pcfg.module = mod;
        pcfg.rotation = (qs_panel_rotation)(rotate / 90);
        pcfg.spi_hz = (uint32_t)hz;
        qs_err e = qs_panel_setup(&panel, &pcfg, &hspi, &hgpio, &ptime);
        if (e == QS_OK) e = qs_panel_init(&panel);
        if (e != QS_OK) { snprintf(err, sizeof err, "panel: %s", qs_err_name(e)); goto fail; }
        if (band > panel.height_px) band = panel.height_px;
        size_t bb = QS_PANEL_BAND_BYTES(panel.width_px, band);
        bandbuf[0] = malloc(bb), bandbuf[1] = malloc(bb);
        if (!bandbuf[0] || !bandbuf[1]) { snprintf(err, sizeof err, "out of memory"); goto fail; }
        qs_panel_bands b = {{bandbuf[0], bandbuf[1]}, bb, (uint16_t)band, QS_PANEL_BANDS_PANEL, false};
        pc.bands = b;
        pc.panel = &panel;
    } else {
        pc.image = sim_out;
    }
    pc.node = kernel ? pn : &qn->proto;
    if (log_path && !(pc.log = fopen(log_path, "a"))) {
        snprintf(err, sizeof err, "%s: cannot open for appending: %s", log_path, strerror(errno));
        goto fail;
    }

    /* authenticated mode: the key (checked and wiped), the floor the last run stored */
    static qs_cmac_key key;
    static qs_auth_cfg acfg;
    static fresh_store_ctx fsc;
    static char fresh_default[4096];
    uint64_t floor = 0;
    if (key_path) {
        uint8_t raw[QS_AES128_KEY_BYTES];
        if (qsim_key_load(key_path, raw, err, sizeof err) != 0) goto fail;
        qs_err ke = qs_cmac_key_init(&key, raw);
        qsim_wipe(raw, sizeof raw);
        if (ke != QS_OK) { snprintf(err, sizeof err, "key: %s", qs_err_name(ke)); goto fail; }
        if (!fresh_path) {
            if (snprintf(fresh_default, sizeof fresh_default, "%s.fresh", key_path) >= (int)sizeof fresh_default) {
                snprintf(err, sizeof err, "--key-file path too long");
                goto fail;
            }
            fresh_path = fresh_default;
        }
        bool exists = false;
        if (qsim_fresh_load(fresh_path, &floor, &exists, err, sizeof err) != 0) goto fail;
        fsc.path = fresh_path;
        memset(&acfg, 0, sizeof acfg);
        acfg.key = &key, acfg.node_id = node;
        acfg.tag_len = (uint8_t)(tag_len >= 0 ? tag_len : QS_AUTH_TAG_DEFAULT);
        acfg.reserve = (uint32_t)(reserve >= 0 ? reserve : QS_AUTH_RESERVE_DEFAULT);
        acfg.store = fresh_store, acfg.user = &fsc;
        acfg.no_stale_check = no_stale;
        if (!quiet)
            printf("qshade-node: authenticated, %u-byte tags, freshness floor %llu (%s)\n", (unsigned)acfg.tag_len,
                   (unsigned long long)floor, exists ? fresh_path : "new key: no freshness file yet");
    }

    qs_proto_node_cfg pcfg;
    memset(&pcfg, 0, sizeof pcfg);
    pcfg.auth = key_path ? &acfg : NULL;
    pcfg.auth_floor = floor;
    pcfg.ex = ex;
    pcfg.slots = smem;
    pcfg.n_slots = (uint8_t)slots;
    pcfg.present = present;
    pcfg.present_user = &pc;
    pcfg.time = &htime;
    qs_hal_can hcan;
    if (kernel) {
        qs_linux_isotp_opts o;
        memset(&o, 0, sizeof o);
        o.fd = fd, o.brs = brs, o.bs = (uint8_t)bs, o.stmin = (uint8_t)stmin;
        if (qs_linux_isotp_open(&kis, ifname, QS_PROTO_ID_RESP(node), QS_PROTO_ID_REQ(node), &o, why) != QS_OK) {
            snprintf(err, sizeof err, "%s", why);
            goto fail;
        }
        qs_err e = qs_proto_node_init(pn, &pcfg);
        if (e != QS_OK) { snprintf(err, sizeof err, "node init: %s", qs_err_name(e)); goto fail; }
    } else {
        qs_linux_can_opts o;
        memset(&o, 0, sizeof o);
        o.fd = fd;
        o.errors = true;
        o.n_filters = 1;
        o.filter[0].id = QS_PROTO_ID_REQ(node), o.filter[0].mask = 0x7FF;
        if (qs_linux_can_open(&can, ifname, &o, &hcan, why) != QS_OK) { snprintf(err, sizeof err, "%s", why); goto fail; }
        qs_node_cfg c;
        memset(&c, 0, sizeof c);
        c.proto = pcfg;
        qs_isotp_cfg_default(&c.isotp, 0, 0);
        c.isotp.fd = fd, c.isotp.brs = brs, c.isotp.tx_dl = fd ? 64 : 8;
        c.isotp.bs = (uint8_t)bs, c.isotp.stmin = (uint8_t)stmin;
        c.can = &hcan;
        c.node_id = node;
        c.rx_buf = rx;
        c.rx_bytes = QS_ISOTP_FF_DL_MAX_12BIT;
        qs_err e = qs_node_init(qn, &c);
        if (e != QS_OK) { snprintf(err, sizeof err, "node init: %s", qs_err_name(e)); goto fail; }
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal; /* no SA_RESTART: poll returns EINTR */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    printf("qshade-node: node %u on %s (requests 0x%03X, replies 0x%03X), %s%s ISO-TP%s, BS %ld STmin 0x%02lx, "
           "%ld mesh slots of %ld KiB, presenting to %s\n",
           node, ifname, (unsigned)QS_PROTO_ID_REQ(node), (unsigned)QS_PROTO_ID_RESP(node), fd ? "CAN FD" : "classic CAN",
           brs ? " BRS," : "", kernel ? " (kernel CAN_ISOTP)" : " (library)", bs, stmin, slots, slot_kb,
           panel_s ? (sim_out ? "the simulated panel" : panel_s) : sim_out);
    fflush(stdout);

    const qs_proto_stats *st = kernel ? &pn->stats : &qn->proto.stats;
    qs_linux_can_state last_state = QS_LINUX_CAN_ACTIVE;
    while (!stop && (!max_msgs || st->msgs_ok + st->msgs_bad < (uint32_t)max_msgs)) {
        if (kernel) {
            size_t len = 0;
            uint8_t reason = 0;
            qs_err e = qs_linux_isotp_recv(&kis, rx, 8192, &len, 500, &reason);
            if (e == QS_EPROTO) qs_proto_node_transport_error(pn, (qs_isotp_reason)reason);
            else if (e != QS_OK) { snprintf(err, sizeof err, "%s: CAN_ISOTP read failed", ifname); goto fail; }
            else if (len) (void)qs_proto_node_handle(pn, rx, len);
            uint8_t reply[QS_CFG_PROTO_REPLY_MAX];
            size_t rl = qs_proto_node_take_reply(pn, reply, sizeof reply);
            if (rl && qs_linux_isotp_send(&kis, reply, rl, &reason) != QS_OK && !quiet)
                fprintf(stderr, "qshade-node: reply not sent: %s\n", qs_isotp_reason_name((qs_isotp_reason)reason));
            continue;
        }
        uint64_t t = now_us(), dl = qs_node_deadline(qn);
        struct timespec to;
        uint64_t wait = dl == UINT64_MAX ? 500000u : dl > t ? dl - t : 0;
        to.tv_sec = (time_t)(wait / 1000000u), to.tv_nsec = (long)(wait % 1000000u) * 1000L;
        struct pollfd p = {can.fd, POLLIN, 0};
        int r = ppoll(&p, 1, &to, NULL);
        if (r < 0 && errno != EINTR) { snprintf(err, sizeof err, "%s: poll: %s", ifname, strerror(errno)); goto fail; }
        for (int k = 0; k < 256; k++) { /* bounded drain: timers still run under a flood */
            qs_can_frame f;
            bool got = false;
            qs_err e = hcan.recv(hcan.ctx, &f, &got);
            if (got && (f.flags & QS_CAN_FLAG_ERR)) {
                if (can.state != last_state || e != QS_OK) {
                    char txt[128];
                    fprintf(stderr, "qshade-node: %s: %s (controller %s)\n", ifname, qs_linux_can_err_text(&f, txt, sizeof txt),
                            qs_linux_can_state_name(can.state));
                    last_state = can.state;
                }
                continue;
            }
            if (e != QS_OK && !got) { snprintf(err, sizeof err, "%s: CAN read failed (interface gone?)", ifname); goto fail; }
            if (!got) break;
            qs_node_on_frame(qn, &f, now_us());
        }
        qs_node_poll(qn, now_us());
    }
    rc = 0;
    print_stats(ifname, st, &pc, kernel ? NULL : &can, kernel ? &kis : NULL, kernel ? pn : &qn->proto);
    /* --sim without a panel: the file already holds the last presented frame; the executor's
     * buffer may hold a frame still being drawn, which is never shown */
    if (glass_used) {
        qsim_panel_finish(&glass);
        if (glass.n_errors) { qsim_panel_print_errors(&glass, stdout, 10); rc = 1; }
        if (qsim_panel_write_image(&glass, (int)(rotate / 90), sim_out, err, sizeof err) != 0) {
            fprintf(stderr, "qshade-node: %s\n", err);
            rc = 1;
        }
    }
    goto out;
fail:
    fprintf(stderr, "qshade-node: %s\n", err[0] ? err : "failed");
    rc = 1;
out:
    if (pc.panel && !glass_used && rc != 0) (void)qs_panel_backlight(&panel, false);
    if (pc.log) fclose(pc.log);
    qs_linux_can_close(&can);
    qs_linux_isotp_close(&kis);
    qs_linux_gpio_close(&lgpio);
    qs_linux_spi_close(&lspi);
    qsim_panel_free(&glass);
    for (unsigned i = 0; i < QS_CFG_PROTO_MAX_SLOTS; i++) free(smem[i].buf);
    qsim_wipe(&key, sizeof key);
    if (qn) qsim_wipe(&qn->proto.auth, sizeof qn->proto.auth);
    if (pn) qsim_wipe(&pn->auth, sizeof pn->auth);
    free(frame), free(rx), free(scratch), free(zbuf), free(ex), free(qn), free(pn), free(bandbuf[0]), free(bandbuf[1]);
    return rc;
}
