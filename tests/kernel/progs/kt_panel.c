/* SPDX-License-Identifier: MIT */
/* kt_panel - qshade's panel driver through the hal/linux backends on a real kernel.
 *
 * The driver (firmware/panel) runs on spidev (/dev/spidev0.0 on the qshade_vspi recorder) and
 * libgpiod (a gpio-sim chip). What crossed the kernel is read back: every SPI transfer's bytes
 * with the DC / RESET / BACKLIGHT / CS levels the recorder sampled at its start and its
 * CLOCK_MONOTONIC time, and every GPIO change confirmed in gpio-sim's sysfs while the line is
 * held. That kernel-side stream is then decoded by the simulated panel (sim/panel_sim) and
 * must give the image the library renders for the same frame, with no protocol error; it must
 * also equal, byte for byte and DC for DC, what the driver handed to the HAL (seen through
 * hal/sim's tap). Runs inside the test VM. */
#define _GNU_SOURCE
#include "kt.h"

#include "qshade/fb.h"
#include "qshade/hal.h"
#include "qshade/panel.h"
#include "panel_sim.h"
#include "qshade_hal_sim.h"
#include "qshade_linux.h"

#include <time.h>

static int L[QS_GPIO_COUNT]; /* gpio-sim offsets by qs_gpio_line */
static size_t BUFSIZ_SPI;

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* ---- the GPIO observer: passes set() through, then reads the kernel's level back ---------- */
typedef struct {
    qs_gpio_line line;
    bool level;
    int sysfs;             /* gpio-sim's value right after set() returned, line still held */
    uint64_t t0_ns, t1_ns; /* before set() / after it returned */
} gpio_event;

typedef struct {
    const qs_hal_gpio *in;
    qs_hal_gpio out;
    gpio_event ev[512];
    size_t n;
    int mismatches;
} gpio_obs;

static qs_err obs_set(void *ctx, qs_gpio_line line, bool level)
{
    gpio_obs *o = ctx;
    uint64_t t0 = mono_ns();
    qs_err e = o->in->set(o->in->ctx, line, level);
    uint64_t t1 = mono_ns();
    if (e != QS_OK) return e;
    int v = (unsigned)line < QS_GPIO_COUNT && L[line] >= 0 ? kt_sim_value(L[line]) : -1;
    if (v != (level ? 1 : 0)) o->mismatches++;
    if (o->n < sizeof o->ev / sizeof o->ev[0]) o->ev[o->n++] = (gpio_event){line, level, v, t0, t1};
    return e;
}

static qs_err obs_get(void *ctx, qs_gpio_line line, bool *level)
{
    gpio_obs *o = ctx;
    return o->in->get ? o->in->get(o->in->ctx, line, level) : QS_ENOTSUP;
}

static void obs_init(gpio_obs *o, const qs_hal_gpio *in)
{
    memset(o, 0, sizeof *o);
    o->in = in;
    o->out.ctx = o;
    o->out.set = obs_set;
    o->out.get = in->get ? obs_get : NULL;
}

/* ---- a sink recording the (DC, byte) stream the driver handed to the HAL (via the tap) ------- */
typedef struct {
    uint8_t *b, *dc;
    size_t n, cap;
    size_t writes;
} rec_sink;

static void rec_bytes(void *u, bool dc, const uint8_t *b, size_t n, uint64_t t, uint32_t npb)
{
    (void)t, (void)npb;
    rec_sink *r = u;
    if (r->n + n > r->cap) {
        size_t cap = (r->n + n) * 2;
        r->b = realloc(r->b, cap), r->dc = realloc(r->dc, cap);
        r->cap = cap;
    }
    memcpy(r->b + r->n, b, n);
    memset(r->dc + r->n, dc ? 1 : 0, n);
    r->n += n;
    r->writes++;
}
static void rec_gpio(void *u, qs_gpio_line line, bool level, uint64_t t) { (void)u, (void)line, (void)level, (void)t; }

/* ---- the kernel-side stream -------------------------------------------------------------- */
typedef struct {
    uint8_t *data;
    size_t len;
    kt_xfer *x;
    size_t nx;
} kstream;

static void kstream_read(kstream *k)
{
    k->data = kt_vspi_data(&k->len);
    k->x = kt_vspi_xfers(&k->nx);
}
static void kstream_free(kstream *k) { free(k->data), free(k->x), memset(k, 0, sizeof *k); }
/* watched levels: "DRBC" = DC, RESET, BACKLIGHT, CS */
static int klevel(const kt_xfer *x, int i) { return x->levels[i] == '1' ? 1 : x->levels[i] == '0' ? 0 : -1; }

/* Feed the kernel stream and the observed RESET/CS changes, merged by time, to the model. */
static void decode(qsim_panel *sp, const kstream *k, const gpio_obs *o)
{
    size_t i = 0, j = 0;
    for (;;) {
        const gpio_event *ev = NULL;
        while (j < o->n && o->ev[j].line != QS_GPIO_RESET && o->ev[j].line != QS_GPIO_CS) j++;
        if (j < o->n) ev = &o->ev[j];
        const kt_xfer *x = i < k->nx ? &k->x[i] : NULL;
        if (!ev && !x) break;
        /* an edge counts from when it surely happened: a fall at t1, a rise at t0 (so the
         * model sees the reset pulse no longer than it was) */
        uint64_t te = ev ? (ev->level ? ev->t0_ns : ev->t1_ns) : 0;
        if (ev && (!x || te <= x->t_ns)) {
            qsim_panel_gpio(sp, ev->line, ev->level, te);
            j++;
        } else {
            uint32_t npb = x->hz ? (uint32_t)(8000000000ull / x->hz) : 8000;
            if (x->len && (size_t)x->off + x->len <= k->len)
                qsim_panel_bytes(sp, klevel(x, 0) == 1, k->data + x->off, x->len, x->t_ns, npb);
            i++;
        }
    }
    qsim_panel_finish(sp);
}

static void glass_of(const qs_panel_module *m, qsim_glass *g)
{
    memset(g, 0, sizeof *g);
    g->ctrl = m->drv == &qs_panel_ili9341 ? QSIM_CTRL_ILI9341 : m->drv == &qs_panel_gc9a01 ? QSIM_CTRL_GC9A01
                                                                                          : QSIM_CTRL_ST7789;
    g->vis_w = m->width_px, g->vis_h = m->height_px, g->vis_x = m->x_offset_px, g->vis_y = m->y_offset_px;
    g->mirror_x = m->mirror_x, g->mirror_y = m->mirror_y, g->bgr = m->bgr, g->inverting = m->invert;
}

/* ---- frames ------------------------------------------------------------------------------ */
typedef struct {
    uint32_t frame;
} pat_user;

static qs_err render_band(void *user, const qs_fb *band)
{
    return qs_panel_pattern(band, ((pat_user *)user)->frame);
}

/* The library's render of the whole logical frame (RGB565 values, row-major). */
static uint16_t *expected_frame(uint16_t w, uint16_t h, uint32_t frame)
{
    uint8_t *buf = malloc((size_t)w * h * 2);
    uint16_t *out = malloc((size_t)w * h * sizeof *out);
    qs_fb fb;
    if (!buf || !out || qs_fb_init(&fb, buf, (size_t)w * h * 2, QS_FMT_RGB565_BE, w, h, 0, h, 0) != QS_OK ||
        qs_panel_pattern(&fb, frame) != QS_OK) {
        free(buf), free(out);
        return NULL;
    }
    for (size_t i = 0; i < (size_t)w * h; i++) out[i] = (uint16_t)(buf[2 * i] << 8 | buf[2 * i + 1]);
    free(buf);
    return out;
}

typedef struct {
    const char *module;
    qs_panel_rotation rot;
    uint16_t band_rows;
    uint32_t hz;
    bool full_checks; /* reset pulse, backlight, partial update, shutdown */
} scenario;

static void frame_checks(const scenario *sc, const char *tag, const qs_panel_module *m, qs_panel *p,
                         gpio_obs *obs, rec_sink *rec);

/* Pixels of the model's view that differ from exp (-1 if the model cannot start). */
static long decode_diff(const qsim_glass *g, const kstream *k, const gpio_obs *o, const uint16_t *exp, uint16_t W,
                        uint16_t H, int rot, uint32_t *errors)
{
    qsim_panel sp;
    if (qsim_panel_init(&sp, g) != 0) return -1;
    decode(&sp, k, o);
    int vw, vh;
    qsim_panel_view_size(&sp, rot, &vw, &vh);
    long diff = -1;
    uint16_t *view = malloc((size_t)vw * vh * sizeof *view);
    if (view && vw == W && vh == H) {
        qsim_panel_view565(&sp, rot, view);
        diff = 0;
        for (size_t i = 0; i < (size_t)W * H; i++) diff += view[i] != exp[i];
    }
    *errors = sp.n_errors;
    free(view);
    qsim_panel_free(&sp);
    return diff;
}

/* The comparison is not vacuous: a frame with many colours, and a stream with one pixel byte
 * changed, or one command byte recorded at the wrong DC level, no longer passes. */
static void negative_controls(const qsim_glass *g, const kstream *k, const gpio_obs *o, const uint16_t *exp,
                              uint16_t W, uint16_t H, int rot)
{
    size_t distinct = 0;
    static uint8_t seen[65536 / 8];
    memset(seen, 0, sizeof seen);
    for (size_t i = 0; i < (size_t)W * H; i++)
        if (!(seen[exp[i] >> 3] & (1u << (exp[i] & 7)))) seen[exp[i] >> 3] |= (uint8_t)(1u << (exp[i] & 7)), distinct++;
    KT_CHECK(distinct > 1000, "panel-control-frame-has-content: %zu distinct colours", distinct);

    kstream bad = *k;
    bad.data = malloc(k->len);
    bad.x = malloc(k->nx * sizeof *k->x);
    memcpy(bad.data, k->data, k->len);
    memcpy(bad.x, k->x, k->nx * sizeof *k->x);
    size_t last = k->nx - 1; /* the last pixel chunk */
    bad.data[bad.x[last].off + bad.x[last].len / 2] ^= 0x21;
    uint32_t errs = 0;
    long d1 = decode_diff(g, &bad, o, exp, W, H, rot, &errs);
    KT_CHECK(d1 == 1, "panel-control-one-byte-changed-is-seen: %ld pixels differ (want 1)", d1);
    memcpy(bad.data, k->data, k->len);
    size_t ramwr = 0;
    for (size_t i = 0; i < k->nx; i++)
        if (k->x[i].len == 1 && k->x[i].levels[0] == '0' && k->data[k->x[i].off] == QS_DCS_RAMWR) ramwr = i;
    bad.x[ramwr].levels[0] = '1'; /* the frame's RAMWR recorded as data */
    long d2 = decode_diff(g, &bad, o, exp, W, H, rot, &errs);
    KT_CHECK(ramwr > 0 && (d2 != 0 || errs > 0), "panel-control-wrong-dc-is-seen: %ld pixels differ, %u protocol errors",
             d2, errs);
    free(bad.data), free(bad.x);
}

static void run(const scenario *sc)
{
    char tag[96], why[QS_LINUX_WHY_LEN];
    snprintf(tag, sizeof tag, "%s-rot%d-band%u", sc->module, 90 * (int)sc->rot, sc->band_rows);
    for (char *c = tag; *c; c++)
        if (*c == ':') *c = '-';
    const qs_panel_module *m = qs_panel_module_find(sc->module);
    if (!KT_CHECK(m != NULL, "panel-%s-module: unknown or compiled out", tag)) return;

    /* the project's backends */
    qs_linux_gpio lg;
    qs_linux_spi ls;
    qs_hal_gpio hg;
    qs_hal_spi hs;
    qs_hal_time ht;
    qs_err e = qs_linux_gpio_open(&lg, kt_env("KT_GPIOCHIP", "gpiochip0"), L, &hg, why);
    if (!KT_CHECK(e == QS_OK, "panel-%s-gpio-open: %s: %s", tag, qs_err_name(e), why)) return;
    e = qs_linux_spi_open(&ls, kt_env("KT_SPIDEV", "/dev/spidev0.0"), sc->hz, &hs, why);
    if (!KT_CHECK(e == QS_OK, "panel-%s-spi-open: %s: %s", tag, qs_err_name(e), why)) {
        qs_linux_gpio_close(&lg);
        return;
    }
    qs_linux_time_init(&ht);

    /* observer (sysfs readback) under hal/sim's tap (the HAL-level stream) */
    static gpio_obs obs;
    obs_init(&obs, &hg);
    rec_sink rec = {0};
    qs_sim_sink sink = {&rec, rec_bytes, rec_gpio};
    qs_sim_tap tap;
    qs_sim_tap_init(&tap, &hs, &obs.out, &ht, &sink, sc->hz);

    char watch[160];
    const char *lab = kt_env("KT_GPIOCHIP_LABEL", "qshade-sim");
    snprintf(watch, sizeof watch, "%s:%d,%s:%d,%s:%d,%s:%d", lab, L[QS_GPIO_DC], lab, L[QS_GPIO_RESET], lab,
             L[QS_GPIO_BACKLIGHT], lab, L[QS_GPIO_CS]);
    int we = kt_vspi_watch(watch);
    kt_vspi_clear();

    qs_panel p;
    qs_panel_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.module = *m, cfg.rotation = sc->rot, cfg.spi_hz = sc->hz;
    e = qs_panel_setup(&p, &cfg, &tap.spi, &tap.gpio, &tap.time);
    if (e == QS_OK) e = qs_panel_init(&p);
    if (KT_CHECK(e == QS_OK && we == 0, "panel-%s-init: %s (watch %d)", tag, qs_err_name(e), we))
        frame_checks(sc, tag, m, &p, &obs, &rec);
    free(rec.b), free(rec.dc);
    qs_linux_spi_close(&ls);
    qs_linux_gpio_close(&lg);
    kt_vspi_watch("\n");
}

/* After init: a whole frame, then (full_checks) reset/backlight/partial update/shutdown. */
static void frame_checks(const scenario *sc, const char *tag, const qs_panel_module *m, qs_panel *p,
                         gpio_obs *obs, rec_sink *rec)
{
    qs_err e;
    int bl_after_init = kt_sim_value(L[QS_GPIO_BACKLIGHT]);
    uint32_t init_bytes = p->stats.bytes, init_cmds = p->stats.commands;

    /* one whole frame, band by band, through spidev */
    uint16_t W = p->width_px, H = p->height_px;
    size_t bb = QS_PANEL_BAND_BYTES(W, sc->band_rows);
    uint8_t *band = malloc(bb);
    qs_panel_bands bands = {{band, NULL}, bb, sc->band_rows, QS_PANEL_BANDS_PANEL, false};
    pat_user pu = {0};
    long k_before = kt_vspi_stat("transfers");
    uint32_t w_before = p->stats.writes, b_before = p->stats.bytes;
    uint64_t t0 = mono_ns();
    e = qs_panel_stream(p, NULL, &bands, render_band, &pu);
    uint64_t t_frame = mono_ns() - t0;
    long k_frame = kt_vspi_stat("transfers") - k_before;
    uint32_t frame_writes = p->stats.writes - w_before, frame_bytes = p->stats.bytes - b_before;
    KT_CHECK(e == QS_OK, "panel-%s-stream: %s", tag, qs_err_name(e));

    /* chunking to bufsiz: pixel writes of the frame, each split in ceil(len / bufsiz) transfers */
    kstream k;
    kstream_read(&k);
    size_t big = 0, over = 0, pix_x = 0;
    for (size_t i = 0; i < k.nx; i++) {
        if (k.x[i].len > BUFSIZ_SPI) over++;
        if (k.x[i].len > big) big = k.x[i].len;
    }
    size_t px_bytes = (size_t)W * H * 2, rows_left = H, want_x = 0, want_big = 0;
    while (rows_left) {
        size_t r = rows_left < sc->band_rows ? rows_left : sc->band_rows, len = r * W * 2;
        want_x += (len + BUFSIZ_SPI - 1) / BUFSIZ_SPI;
        if ((len < BUFSIZ_SPI ? len : BUFSIZ_SPI) > want_big) want_big = len < BUFSIZ_SPI ? len : BUFSIZ_SPI;
        rows_left -= r;
    }
    for (size_t i = (size_t)k_before; i < k.nx; i++)
        if (klevel(&k.x[i], 0) == 1 && k.x[i].len > 4) pix_x++; /* pixel chunks (CASET/RASET params are 4) */
    KT_CHECK(over == 0 && big == want_big && pix_x == want_x && (W * H != 240 * 320 || pix_x >= 38),
             "panel-%s-chunking: %zu pixel transfers (want %zu, >= 38 for 240x320), largest %zu (want %zu), %zu over bufsiz %zu",
             tag, pix_x, want_x, big, want_big, over, BUFSIZ_SPI);

    /* the kernel's bytes and DC levels == the driver's (HAL-level) stream */
    size_t first_diff = (size_t)-1, dc_bad = 0, reset_low = 0, cs_high = 0, dc0_long = 0, dc0_n = 0;
    if (rec->n == k.len) {
        for (size_t i = 0; i < k.len && first_diff == (size_t)-1; i++)
            if (k.data[i] != rec->b[i]) first_diff = i;
    }
    for (size_t i = 0; i < k.nx; i++) {
        int dc = klevel(&k.x[i], 0);
        if (klevel(&k.x[i], 1) != 1) reset_low++;
        if (klevel(&k.x[i], 3) != 0) cs_high++;
        if (dc == 0) {
            dc0_n++;
            if (k.x[i].len != 1) dc0_long++;
        }
        for (size_t b = 0; b < k.x[i].len && k.x[i].off + b < rec->n; b++)
            if (rec->dc[k.x[i].off + b] != (dc == 1)) dc_bad++;
    }
    KT_CHECK(rec->n == k.len && first_diff == (size_t)-1,
             "panel-%s-kernel-bytes-equal-driver: kernel %zu bytes, driver %zu, first difference at %zd", tag, k.len,
             rec->n, (ssize_t)first_diff);
    KT_CHECK(dc_bad == 0 && dc0_long == 0 && dc0_n == p->stats.commands,
             "panel-%s-dc-levels: %zu bytes at a wrong DC, %zu command transfers longer than 1 byte, %zu DC=0 "
             "transfers for %u commands",
             tag, dc_bad, dc0_long, dc0_n, p->stats.commands);
    KT_CHECK(reset_low == 0 && cs_high == 0 && bl_after_init == 0,
             "panel-%s-lines-during-transfers: %zu transfers in reset, %zu with CS high, backlight after init %d", tag,
             reset_low, cs_high, bl_after_init);
    KT_CHECK(obs->mismatches == 0, "panel-%s-gpio-sysfs-readback: %d line changes not seen in gpio-sim", tag,
             obs->mismatches);

    /* the kernel-side stream decodes into the library's image */
    qsim_glass g;
    glass_of(m, &g);
    qsim_panel sp;
    int vw = 0, vh = 0;
    uint16_t *exp = expected_frame(W, H, 0), *view = NULL;
    if (qsim_panel_init(&sp, &g) == 0) {
        decode(&sp, &k, obs);
        qsim_panel_view_size(&sp, (int)sc->rot, &vw, &vh);
        view = malloc((size_t)vw * vh * sizeof *view);
        qsim_panel_view565(&sp, (int)sc->rot, view);
        if (sp.n_errors) qsim_panel_print_errors(&sp, stdout, 5);
        long diff = -1;
        if (exp && vw == W && vh == H) {
            diff = 0;
            for (size_t i = 0; i < (size_t)W * H; i++) diff += view[i] != exp[i];
        }
        KT_CHECK(sp.n_errors == 0, "panel-%s-protocol-clean: %u protocol errors in the kernel stream", tag,
                 sp.n_errors);
        KT_CHECK(diff == 0 && sp.display_on && !sp.asleep,
                 "panel-%s-image-equals-render: %ld of %d pixels differ (view %dx%d, frame %ux%u), display %s", tag,
                 diff, W * H, vw, vh, W, H, sp.display_on ? "on" : "off");
        if (sc->full_checks && view && exp) negative_controls(&g, &k, obs, exp, W, H, (int)sc->rot);
    } else {
        KT_CHECK(0, "panel-%s-sim-init: bad glass", tag);
    }
    printf("kt: INFO %s: init %u bytes / %u commands; frame %u bytes in %u HAL writes = %ld spidev transfers "
           "(%zu pixel bytes, bufsiz %zu); %.1f fps at 40 MHz, %.1f at 62.5 MHz (link only); %.0f ms in the VM\n",
           tag, init_bytes, init_cmds, frame_bytes, frame_writes, k_frame, px_bytes, BUFSIZ_SPI,
           40e6 / 8 / frame_bytes, 62.5e6 / 8 / frame_bytes, (double)t_frame / 1e6);

    if (sc->full_checks && view && exp) {
        /* reset pulse as the kernel held it: high, low >= 20 us, high; then >= 120 ms to the first byte */
        const gpio_event *fall = NULL, *rise = NULL;
        for (size_t i = 0; i < obs->n; i++) {
            if (obs->ev[i].line != QS_GPIO_RESET) continue;
            if (!obs->ev[i].level && !fall) fall = &obs->ev[i];
            else if (obs->ev[i].level && fall && !rise) rise = &obs->ev[i];
        }
        uint64_t low_ns = fall && rise ? rise->t0_ns - fall->t1_ns : 0; /* surely low this long */
        uint64_t wait_ns = rise && k.nx ? k.x[0].t_ns - rise->t1_ns : 0;
        KT_CHECK(fall && rise && fall->sysfs == 0 && rise->sysfs == 1 && low_ns >= QS_PANEL_RESET_LOW_US * 1000ull,
                 "panel-reset-pulse: fall %s (sysfs %d), rise %s (sysfs %d), low at least %llu ns (want >= %u us)",
                 fall ? "seen" : "missing", fall ? fall->sysfs : -1, rise ? "seen" : "missing", rise ? rise->sysfs : -1,
                 (unsigned long long)low_ns, QS_PANEL_RESET_LOW_US);
        KT_CHECK(wait_ns >= QS_PANEL_RESET_WAIT_MS * 1000000ull,
                 "panel-reset-wait: first SPI byte %llu us after the reset rise (want >= %u ms)",
                 (unsigned long long)(wait_ns / 1000), QS_PANEL_RESET_WAIT_MS);
        printf("kt: INFO reset pulse: low %llu us (at least), first command %.1f ms after the rise\n",
               (unsigned long long)(low_ns / 1000), (double)wait_ns / 1e6);

        /* backlight: on and off, held levels in gpio-sim, and sampled by the SPI recorder */
        e = qs_panel_backlight(p, true);
        int bl1 = kt_sim_value(L[QS_GPIO_BACKLIGHT]);
        KT_CHECK(e == QS_OK && bl1 == 1, "panel-backlight-on: %s, gpio-sim %d", qs_err_name(e), bl1);

        /* a partial update (dirty rectangle) with the next frame's pattern */
        qs_panel_rect r = {30, 50, 100, 70};
        pu.frame = 1;
        size_t before = k.nx;
        e = qs_panel_stream(p, &r, &bands, render_band, &pu);
        kstream_free(&k);
        kstream_read(&k);
        int bl_samples = 0;
        for (size_t i = before; i < k.nx; i++) bl_samples += klevel(&k.x[i], 2) == 1;
        KT_CHECK(e == QS_OK && bl_samples == (int)(k.nx - before) && k.nx > before,
                 "panel-backlight-held-during-partial: %s, %d of %zu transfers saw it on", qs_err_name(e), bl_samples,
                 k.nx - before);
        uint16_t *exp1 = expected_frame(W, H, 1);
        for (uint16_t y = r.y; exp1 && y < r.y + r.h; y++)
            for (uint16_t x = r.x; x < r.x + r.w; x++) exp[(size_t)y * W + x] = exp1[(size_t)y * W + x];
        free(exp1);

        e = qs_panel_shutdown(p);
        int bl0 = kt_sim_value(L[QS_GPIO_BACKLIGHT]);
        kstream_free(&k);
        kstream_read(&k);
        qsim_panel_free(&sp);
        if (qsim_panel_init(&sp, &g) == 0) {
            decode(&sp, &k, obs);
            /* the image as it was before DISPOFF: read GRAM regardless of display state */
            sp.display_on = true, sp.asleep = false;
            qsim_panel_view565(&sp, (int)sc->rot, view);
            long diff = 0;
            for (size_t i = 0; i < (size_t)W * H; i++) diff += view[i] != exp[i];
            KT_CHECK(diff == 0 && sp.n_errors == 0, "panel-partial-update: %ld pixels differ, %u protocol errors", diff,
                     sp.n_errors);
            if (sp.n_errors) qsim_panel_print_errors(&sp, stdout, 5);
        }
        KT_CHECK(e == QS_OK && bl0 == 0, "panel-shutdown: %s, backlight %d", qs_err_name(e), bl0);
        /* the model saw DISPOFF and SLPIN (it was fed the same stream again: state at the end) */
        qsim_panel sp2;
        if (qsim_panel_init(&sp2, &g) == 0) {
            decode(&sp2, &k, obs);
            KT_CHECK(!sp2.display_on && sp2.asleep, "panel-shutdown-dark: display %s, %s",
                     sp2.display_on ? "on" : "off", sp2.asleep ? "asleep" : "awake");
            qsim_panel_free(&sp2);
        }
    }
    qsim_panel_free(&sp);
    free(view), free(exp), free(band);
    kstream_free(&k);
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    L[QS_GPIO_DC] = kt_env_int("KT_DC", 25), L[QS_GPIO_RESET] = kt_env_int("KT_RESET", 27);
    L[QS_GPIO_BACKLIGHT] = kt_env_int("KT_BACKLIGHT", 18), L[QS_GPIO_CS] = kt_env_int("KT_CS", 8);
    L[QS_GPIO_TE] = -1;
    BUFSIZ_SPI = qs_linux_spidev_bufsiz();
    static const scenario sc[] = {
        {"st7789:240x320", QS_PANEL_ROT_0, 16, 40000000, true},
        {"st7789:240x320", QS_PANEL_ROT_90, 20, 62500000, false},
        {"st7789:135x240", QS_PANEL_ROT_270, 7, 40000000, false},
        {"ili9341:240x320", QS_PANEL_ROT_180, 32, 40000000, false},
        {"gc9a01:240x240", QS_PANEL_ROT_0, 24, 62500000, false},
    };
    for (size_t i = 0; i < sizeof sc / sizeof sc[0]; i++) run(&sc[i]);
    return kt_failures ? 1 : 0;
}
