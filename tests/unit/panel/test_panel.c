/* SPDX-License-Identifier: MIT */
/* tests/unit/panel/test_panel.c - panel drivers (firmware/src/panel) through hal/sim into the
 * simulated controller (sim/panel_sim): the image on the simulated glass equals the library's
 * framebuffer render for every module, rotation, mirror, band height and buffering mode; the
 * bytes and transactions per frame; partial updates; the protocol checker on planted misuse;
 * error paths; QSPD dumps. */
#define _POSIX_C_SOURCE 200809L /* mkstemp */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "panel_sim.h"
#include "qshade/panel.h"
#include "qshade_hal_sim.h"

/* ---- a rig: module + rotation -> hal/sim -> simulated panel --------------------------------- */
typedef struct {
    qsim_panel sp;
    qs_sim_hal hal;
    qs_panel p;
    qs_panel_config cfg;
} rig;

static qsim_ctrl ctrl_of(const qs_panel_driver *d)
{
    return !strcmp(d->name, "st7789") ? QSIM_CTRL_ST7789 : !strcmp(d->name, "ili9341") ? QSIM_CTRL_ILI9341 : QSIM_CTRL_GC9A01;
}

static void glass_of(const qs_panel_module *m, qsim_glass *g)
{
    memset(g, 0, sizeof *g);
    g->ctrl = ctrl_of(m->drv);
    g->vis_w = m->width_px, g->vis_h = m->height_px, g->vis_x = m->x_offset_px, g->vis_y = m->y_offset_px;
    g->mirror_x = m->mirror_x, g->mirror_y = m->mirror_y, g->bgr = m->bgr, g->inverting = m->invert;
}

/* set up (no I/O yet) */
static void rig_open(rig *r, const qs_panel_module *m, qs_panel_rotation rot, uint32_t lines, qs_sim_async am)
{
    memset(r, 0, sizeof *r);
    qsim_glass g;
    glass_of(m, &g);
    assert_int_equal(qsim_panel_init(&r->sp, &g), 0);
    qs_sim_sink sink = qsim_panel_sink(&r->sp);
    qs_sim_hal_init(&r->hal, &sink, lines, 1000000);
    qs_sim_hal_set_async(&r->hal, am);
    r->cfg.module = *m;
    r->cfg.rotation = rot;
    r->cfg.spi_hz = 40000000;
    assert_int_equal(qs_panel_setup(&r->p, &r->cfg, &r->hal.spi, &r->hal.gpio, &r->hal.time), QS_OK);
}

static void rig_init(rig *r, const qs_panel_module *m, qs_panel_rotation rot, qs_sim_async am)
{
    rig_open(r, m, rot, QS_SIM_ALL_LINES & ~(1u << QS_GPIO_CS), am);
    assert_int_equal(qs_panel_init(&r->p), QS_OK);
    assert_int_equal(qs_panel_backlight(&r->p, true), QS_OK);
}

static void rig_close(rig *r) { qsim_panel_free(&r->sp); }

static void expect_clean(rig *r)
{
    qsim_panel_finish(&r->sp);
    if (r->sp.n_errors) qsim_panel_print_errors(&r->sp, stderr, 10);
    assert_int_equal(r->sp.n_errors, 0);
    assert_int_equal(r->hal.misuse, 0);
    assert_false(r->hal.in_flight);
}

static qs_err pattern_cb(void *user, const qs_fb *band) { return qs_panel_pattern(band, *(uint32_t *)user); }

/* full-frame reference of the pattern, as RGB565 values */
static uint16_t *reference(uint16_t w, uint16_t h, uint32_t frame)
{
    uint8_t *buf = malloc((size_t)w * h * 2);
    uint16_t *out = malloc((size_t)w * h * sizeof *out);
    assert_non_null(buf), assert_non_null(out);
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, buf, (size_t)w * h * 2, QS_FMT_RGB565_BE, w, h, 0, h, 0), QS_OK);
    assert_int_equal(qs_panel_pattern(&fb, frame), QS_OK);
    for (size_t i = 0; i < (size_t)w * h; i++) out[i] = (uint16_t)(buf[2 * i] << 8 | buf[2 * i + 1]);
    free(buf);
    return out;
}

/* the glass must show exactly want (w x h) */
static void expect_view(rig *r, const uint16_t *want, const char *what)
{
    int w, h;
    qsim_panel_view_size(&r->sp, (int)r->p.rotation, &w, &h);
    assert_int_equal(w, r->p.width_px);
    assert_int_equal(h, r->p.height_px);
    uint16_t *got = malloc((size_t)w * h * sizeof *got);
    assert_non_null(got);
    qsim_panel_view565(&r->sp, (int)r->p.rotation, got);
    size_t bad = 0, first = 0;
    for (size_t i = 0; i < (size_t)w * h; i++)
        if (got[i] != want[i] && bad++ == 0) first = i;
    if (bad)
        fprintf(stderr, "%s: %zu px differ, first at (%zu, %zu): %04x want %04x\n", what, bad,
                first % (size_t)w, first / (size_t)w, got[first], want[first]);
    free(got);
    assert_int_equal(bad, 0);
}

static uint8_t band_a[320 * 320 * 2], band_b[320 * 320 * 2];

/* stream the pattern (frame f) over the whole panel; returns the HAL writes it took */
static uint64_t stream_pattern(rig *r, uint16_t rows, bool two, uint32_t f)
{
    qs_panel_bands b = {{band_a, two ? band_b : NULL}, sizeof band_a, rows, QS_PANEL_BANDS_PANEL, false};
    uint64_t w0 = r->hal.writes;
    assert_int_equal(qs_panel_stream(&r->p, NULL, &b, pattern_cb, &f), QS_OK);
    return r->hal.writes - w0;
}

static const qs_panel_module *mod(const char *name)
{
    const qs_panel_module *m = qs_panel_module_find(name);
    assert_non_null(m);
    return m;
}

static const char *const module_names[] = {"st7789:240x320", "st7789:240x240", "st7789:135x240",
                                           "st7789:172x320", "ili9341:240x320", "gc9a01:240x240"};

/* ---- the glass equals the framebuffer --------------------------------------------------------- */
static void test_rotations_mirrors_offsets(void **state)
{
    (void)state;
    int cases = 0;
    for (size_t mi = 0; mi < sizeof module_names / sizeof *module_names; mi++)
        for (int mir = 0; mir < 4; mir++)
            for (int rot = 0; rot < 4; rot++) {
                qs_panel_module m = *mod(module_names[mi]);
                m.mirror_x ^= (mir & 1) != 0, m.mirror_y ^= (mir & 2) != 0;
                if (mir == 3) m.bgr = !m.bgr, m.invert = !m.invert; /* the other filter order too */
                rig r;
                rig_init(&r, &m, (qs_panel_rotation)rot, QS_SIM_ASYNC_DEFERRED);
                uint16_t *want = reference(r.p.width_px, r.p.height_px, (uint32_t)rot);
                stream_pattern(&r, 16, true, (uint32_t)rot);
                char what[96];
                snprintf(what, sizeof what, "%s rot %d mirror %d", module_names[mi], rot * 90, mir);
                expect_view(&r, want, what);
                expect_clean(&r);
                free(want);
                rig_close(&r);
                cases++;
            }
    assert_int_equal(cases, 96);
}

/* band heights 1, 7, 16, full; one buffer, two buffers with and without async HAL */
static void test_band_heights_and_buffering(void **state)
{
    (void)state;
    const char *names[] = {"st7789:240x320", "st7789:135x240", "ili9341:240x320"};
    const uint16_t heights[] = {1, 7, 16, 0 /* full */};
    const struct { qs_sim_async am; bool two; } modes[] = {
        {QS_SIM_ASYNC_OFF, false}, {QS_SIM_ASYNC_OFF, true}, {QS_SIM_ASYNC_IMMEDIATE, true},
        {QS_SIM_ASYNC_DEFERRED, true}, {QS_SIM_ASYNC_DEFERRED, false}};
    for (size_t ni = 0; ni < 3; ni++)
        for (int rot = 0; rot < 4; rot += 1 + (ni != 1)) /* 135x240: every rotation */
            for (size_t hi = 0; hi < 4; hi++)
                for (size_t mo = 0; mo < sizeof modes / sizeof *modes; mo++) {
                    rig r;
                    rig_init(&r, mod(names[ni]), (qs_panel_rotation)rot, modes[mo].am);
                    uint16_t W = r.p.width_px, H = r.p.height_px;
                    uint16_t rows = heights[hi] ? heights[hi] : H;
                    uint16_t *want = reference(W, H, 7);
                    uint32_t bytes0 = r.p.stats.bytes;
                    uint64_t writes = stream_pattern(&r, rows, modes[mo].two, 7);
                    uint32_t nb = (uint32_t)((H + rows - 1) / rows);
                    /* CASET, its 4 bytes, RASET, its 4 bytes, RAMWR: 5 writes, then one per band */
                    assert_int_equal(writes, 5 + nb);
                    assert_int_equal(r.p.stats.bytes - bytes0, 11u + (uint32_t)W * H * 2u);
                    char what[96];
                    snprintf(what, sizeof what, "%s rot %d band %u mode %zu", names[ni], rot * 90, rows, mo);
                    expect_view(&r, want, what);
                    if (modes[mo].am != QS_SIM_ASYNC_OFF && modes[mo].two)
                        assert_int_equal(r.hal.async_writes, nb);
                    else
                        assert_int_equal(r.hal.async_writes, 0);
                    /* the next frame: the window is cached, only RAMWR + bands */
                    writes = stream_pattern(&r, rows, modes[mo].two, 8);
                    assert_int_equal(writes, 1 + nb);
                    free(want);
                    want = reference(W, H, 8);
                    expect_view(&r, want, what);
                    expect_clean(&r);
                    free(want);
                    rig_close(&r);
                }
}

/* a driver that reused a buffer still in flight would show: DEFERRED reads it at completion */
static void test_sim_deferred_reads_late(void **state)
{
    (void)state;
    qsim_panel sp;
    qsim_glass g = {QSIM_CTRL_ST7789, 240, 320, 0, 0, false, false, false, false};
    assert_int_equal(qsim_panel_init(&sp, &g), 0);
    qs_sim_hal h;
    qs_sim_sink ps = qsim_panel_sink(&sp);
    qs_sim_hal_init(&h, &ps, QS_SIM_ALL_LINES, 8000000);
    qs_sim_hal_set_async(&h, QS_SIM_ASYNC_DEFERRED);
    h.time.delay_us(h.time.ctx, 300000);
    uint8_t buf[1] = {0x2A};
    assert_int_equal(h.spi.write_async(h.spi.ctx, buf, 1, NULL, NULL), QS_OK);
    buf[0] = 0x29; /* overwritten in flight: the panel sees DISPON, not CASET */
    assert_int_equal(h.spi.flush(h.spi.ctx), QS_OK);
    assert_true(sp.display_on);
    assert_int_equal(h.misuse, 0);
    /* overlap and GPIO while busy are HAL misuse */
    assert_int_equal(h.spi.write_async(h.spi.ctx, buf, 1, NULL, NULL), QS_OK);
    assert_int_equal(h.spi.write(h.spi.ctx, buf, 1), QS_OK);
    assert_true(h.misuse & QS_SIM_MISUSE_OVERLAP);
    assert_int_equal(h.spi.write_async(h.spi.ctx, buf, 1, NULL, NULL), QS_OK);
    assert_int_equal(h.gpio.set(h.gpio.ctx, QS_GPIO_DC, false), QS_OK);
    assert_true(h.misuse & QS_SIM_MISUSE_GPIO_BUSY);
    /* time passing completes a transfer: 1 byte at 8 MHz = 1 us */
    assert_int_equal(h.spi.write_async(h.spi.ctx, buf, 1, NULL, NULL), QS_OK);
    assert_true(h.in_flight);
    h.time.delay_us(h.time.ctx, 2);
    assert_false(h.in_flight);
    assert_int_equal(h.spi.write(h.spi.ctx, buf, 0), QS_EINVAL);
    assert_true(h.misuse & QS_SIM_MISUSE_EMPTY);
    qsim_panel_free(&sp);
}

/* ---- partial updates -------------------------------------------------------------------------- */
static void test_panel_count_done(void *u, qs_err e)
{
    assert_int_equal(e, QS_OK);
    (*(int *)u)++;
}

static void test_partial_updates(void **state)
{
    (void)state;
    for (int rot = 0; rot < 4; rot++) {
        rig r;
        rig_init(&r, mod("st7789:135x240"), (qs_panel_rotation)rot, QS_SIM_ASYNC_DEFERRED);
        uint16_t W = r.p.width_px, H = r.p.height_px;
        stream_pattern(&r, 16, true, 0);
        uint16_t *want = reference(W, H, 0), *f1 = reference(W, H, 1);
        /* a dirty rectangle of the full-screen frame 1 (PANEL bands: compacted rows) */
        qs_panel_rect dirty = {(uint16_t)(W / 5), (uint16_t)(H / 3), (uint16_t)(W / 2), (uint16_t)(H / 4)};
        uint32_t f = 1;
        qs_panel_bands b = {{band_a, band_b}, QS_PANEL_BAND_BYTES(W, 7), 7, QS_PANEL_BANDS_PANEL, false};
        uint32_t bytes0 = r.p.stats.bytes;
        assert_int_equal(qs_panel_stream(&r.p, &dirty, &b, pattern_cb, &f), QS_OK);
        assert_int_equal(r.p.stats.bytes - bytes0, 11u + (uint32_t)dirty.w * dirty.h * 2u);
        for (int y = dirty.y; y < dirty.y + dirty.h; y++)
            for (int x = dirty.x; x < dirty.x + dirty.w; x++) want[y * W + x] = f1[y * W + x];
        expect_view(&r, want, "dirty rect");
        /* a viewport as its own frame (AREA bands), frame 2 of a 31 x 23 frame */
        qs_panel_rect vp = {3, 5, 31, 23};
        f = 2;
        qs_panel_bands ba = {{band_a, NULL}, QS_PANEL_BAND_BYTES(31, 4), 4, QS_PANEL_BANDS_AREA, false};
        assert_int_equal(qs_panel_stream(&r.p, &vp, &ba, pattern_cb, &f), QS_OK);
        uint16_t *v2 = reference(31, 23, 2);
        for (int y = 0; y < 23; y++)
            for (int x = 0; x < 31; x++) want[(vp.y + y) * W + vp.x + x] = v2[y * 31 + x];
        expect_view(&r, want, "viewport");
        /* fill and a Zephyr-style write with a pitch, and the async write */
        qs_panel_rect fr = {(uint16_t)(W - 9), (uint16_t)(H - 5), 9, 5};
        assert_int_equal(qs_panel_fill(&r.p, &fr, 255, 0, 255, band_a, 6), QS_OK);
        for (int y = fr.y; y < fr.y + fr.h; y++)
            for (int x = fr.x; x < fr.x + fr.w; x++) want[y * W + x] = 0xF81F;
        static uint8_t img[10 * 4 * 2];
        for (int i = 0; i < 40; i++) img[2 * i] = (uint8_t)(i * 7), img[2 * i + 1] = (uint8_t)(i * 13);
        qs_panel_buf_desc d = {sizeof img, 3, 4, 20}; /* 3 px of each 10 px row */
        assert_int_equal(qs_panel_write(&r.p, 1, 2, &d, img), QS_OK);
        for (int y = 0; y < 4; y++)
            for (int x = 0; x < 3; x++)
                want[(2 + y) * W + 1 + x] = (uint16_t)(img[y * 20 + 2 * x] << 8 | img[y * 20 + 2 * x + 1]);
        int calls = 0;
        qs_panel_buf_desc da = {sizeof img, 10, 4, 0};
        assert_int_equal(qs_panel_write_async(&r.p, 0, (uint16_t)(H - 4), &da, img,
                                              (qs_spi_done_fn)(void (*)(void))0, NULL), QS_EINVAL);
        assert_int_equal(qs_panel_write_async(&r.p, 0, (uint16_t)(H - 4), &da, img, test_panel_count_done, &calls), QS_OK);
        assert_int_equal(qs_panel_wait(&r.p), QS_OK);
        assert_int_equal(calls, 1);
        for (int y = 0; y < 4; y++)
            for (int x = 0; x < 10; x++)
                want[(H - 4 + y) * W + x] = (uint16_t)(img[y * 20 + 2 * x] << 8 | img[y * 20 + 2 * x + 1]);
        expect_view(&r, want, "fill + write");
        expect_clean(&r);
        free(want), free(f1), free(v2);
        rig_close(&r);
    }
}

/* ---- init: timing, reset, no RESET line, CS line, rotation change, sleep ------------------- */
static void test_init_and_state(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, mod("st7789:240x240"), QS_PANEL_ROT_0, QS_SIM_ASYNC_OFF);
    expect_clean(&r);
    assert_true(r.sp.display_on && !r.sp.asleep && r.sp.inv_on);
    assert_int_equal(r.sp.colmod, 0x55);
    assert_int_equal(r.hal.hz, 40000000);
    assert_int_equal(r.hal.mode, 3); /* the 240x240 preset: SPI mode 3 */
    /* reset 120 ms + sleep-out 120 ms + DISPON 20 ms at least */
    assert_true(r.hal.now_ns >= 260000000ull && r.hal.now_ns < 300000000ull);
    assert_true(r.hal.level[QS_GPIO_RESET] && r.hal.level[QS_GPIO_BACKLIGHT]);
    /* rotate at run time, sleep and wake, shut down */
    assert_int_equal(qs_panel_set_rotation(&r.p, QS_PANEL_ROT_270), QS_OK);
    assert_int_equal(r.p.col0, 80); /* MY: the visible rows are GRAM rows 0..239 */
    uint16_t *want = reference(240, 240, 3);
    stream_pattern(&r, 240, false, 3);
    expect_view(&r, want, "rotated at run time");
    assert_int_equal(qs_panel_sleep(&r.p, true), QS_OK);
    assert_int_equal(qs_panel_sleep(&r.p, false), QS_OK);
    assert_int_equal(qs_panel_invert(&r.p, false), QS_OK);
    assert_false(r.sp.inv_on);
    assert_int_equal(qs_panel_invert(&r.p, true), QS_OK);
    assert_int_equal(qs_panel_display(&r.p, false), QS_OK);
    assert_int_equal(qs_panel_display(&r.p, true), QS_OK);
    expect_view(&r, want, "after sleep");
    assert_int_equal(qs_panel_shutdown(&r.p), QS_OK);
    assert_true(r.sp.asleep && !r.sp.display_on && !r.hal.level[QS_GPIO_BACKLIGHT]);
    expect_clean(&r);
    free(want);
    rig_close(&r);

    /* no RESET line: SWRESET; a CS line: driven low; no backlight: QS_ENOTSUP */
    rig_open(&r, mod("gc9a01:240x240"), QS_PANEL_ROT_90,
             (1u << QS_GPIO_DC) | (1u << QS_GPIO_CS), QS_SIM_ASYNC_OFF);
    assert_int_equal(qs_panel_init(&r.p), QS_OK);
    assert_int_equal(qs_panel_backlight(&r.p, true), QS_ENOTSUP);
    want = reference(240, 240, 5);
    stream_pattern(&r, 13, false, 5);
    expect_view(&r, want, "gc9a01 without reset line");
    expect_clean(&r);
    free(want);
    rig_close(&r);
}

/* ---- the protocol checker: each planted misuse gives its own error --------------------------- */
typedef struct {
    qsim_panel sp;
    qs_sim_hal h;
} raw;

static void raw_open(raw *x, qsim_ctrl c)
{
    qsim_glass g = {c, 240, c == QSIM_CTRL_GC9A01 ? 240 : 320, 0, 0, false, false, false, false};
    assert_int_equal(qsim_panel_init(&x->sp, &g), 0);
    qs_sim_sink s = qsim_panel_sink(&x->sp);
    qs_sim_hal_init(&x->h, &s, QS_SIM_ALL_LINES, 10000000);
    x->h.gpio.set(x->h.gpio.ctx, QS_GPIO_RESET, true);
}
static void raw_cmd(raw *x, uint8_t c, const uint8_t *p, size_t n)
{
    x->h.gpio.set(x->h.gpio.ctx, QS_GPIO_DC, false);
    x->h.spi.write(x->h.spi.ctx, &c, 1);
    x->h.gpio.set(x->h.gpio.ctx, QS_GPIO_DC, true);
    if (n) x->h.spi.write(x->h.spi.ctx, p, n);
}
static void raw_ms(raw *x, uint32_t ms) { x->h.time.delay_us(x->h.time.ctx, ms * 1000u); }
/* a correct start: reset pulse, 120 ms, SLPOUT, 120 ms, COLMOD 16 bit */
static void raw_start(raw *x)
{
    x->h.gpio.set(x->h.gpio.ctx, QS_GPIO_RESET, false);
    x->h.time.delay_us(x->h.time.ctx, 20);
    x->h.gpio.set(x->h.gpio.ctx, QS_GPIO_RESET, true);
    raw_ms(x, 120);
    raw_cmd(x, 0x11, NULL, 0);
    raw_ms(x, 120);
    uint8_t f = 0x55;
    raw_cmd(x, 0x3A, &f, 1);
}
/* exactly one error, of kind k, at stream offset off (or any offset if off < 0) */
static void raw_expect(raw *x, qsim_perr k, long off)
{
    qsim_panel_finish(&x->sp);
    if (x->sp.n_errors != 1 || x->sp.errors[0].kind != k || (off >= 0 && x->sp.errors[0].offset != (uint64_t)off)) {
        fprintf(stderr, "want one %s at %ld, got:\n", qsim_perr_name(k), off);
        qsim_panel_print_errors(&x->sp, stderr, 10);
    }
    assert_int_equal(x->sp.n_errors, 1);
    assert_int_equal(x->sp.errors[0].kind, k);
    if (off >= 0) assert_int_equal(x->sp.errors[0].offset, (uint64_t)off);
    qsim_panel_free(&x->sp);
}

static void test_planted_misuse(void **state)
{
    (void)state;
    raw x;
    const uint8_t win[4] = {0, 0, 0, 1}, px[4] = {0xF8, 0, 0x07, 0xE0};
    /* correct use: nothing flagged (also the baseline of every plant below: offset 3 = after
     * SLPOUT, COLMOD + param) */
    raw_open(&x, QSIM_CTRL_ST7789);
    raw_start(&x);
    raw_cmd(&x, 0x2A, win, 4), raw_cmd(&x, 0x2B, win, 4), raw_cmd(&x, 0x2C, px, 4);
    qsim_panel_finish(&x.sp);
    assert_int_equal(x.sp.n_errors, 0);
    assert_int_equal(x.sp.pixels, 2);
    qsim_panel_free(&x.sp);

    /* pixel data before a window is set (RAMWR at offset 3) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0x2C, px, 4);
    raw_expect(&x, QSIM_PE_NO_WINDOW, 3);
    /* only CASET, no RASET */
    raw_open(&x, QSIM_CTRL_ILI9341), raw_start(&x);
    raw_cmd(&x, 0x2A, win, 4), raw_cmd(&x, 0x2C, px, 4);
    raw_expect(&x, QSIM_PE_NO_WINDOW, 8);
    /* data with no command taking it: after DISPON (offset 3), bytes at 4 */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0x29, px, 4);
    raw_expect(&x, QSIM_PE_DATA_WITHOUT_CMD, 4);
    /* a command 10 ms after SLPOUT (the sleep-out wait is 120 ms): MADCTL at offset 1 */
    raw_open(&x, QSIM_CTRL_ST7789);
    raw_ms(&x, 130);
    raw_cmd(&x, 0x11, NULL, 0), raw_ms(&x, 10);
    uint8_t m = 0;
    raw_cmd(&x, 0x36, &m, 1);
    raw_expect(&x, QSIM_PE_IN_SLPOUT_WAIT, 1);
    /* a command 1 ms after the reset pulse */
    raw_open(&x, QSIM_CTRL_ILI9341);
    x.h.gpio.set(x.h.gpio.ctx, QS_GPIO_RESET, false), x.h.time.delay_us(x.h.time.ctx, 20);
    x.h.gpio.set(x.h.gpio.ctx, QS_GPIO_RESET, true), raw_ms(&x, 1);
    raw_cmd(&x, 0x13, NULL, 0);
    raw_expect(&x, QSIM_PE_TOO_SOON_AFTER_RESET, 0);
    /* SLPOUT 20 ms after SWRESET (needs 120) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0x01, NULL, 0), raw_ms(&x, 20), raw_cmd(&x, 0x11, NULL, 0);
    raw_expect(&x, QSIM_PE_SLPOUT_TOO_SOON, 4);
    /* SLPOUT 50 ms after SLPIN */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x), raw_ms(&x, 1);
    raw_cmd(&x, 0x10, NULL, 0), raw_ms(&x, 50), raw_cmd(&x, 0x11, NULL, 0);
    raw_expect(&x, QSIM_PE_SLPOUT_TOO_SOON, 4);
    /* a window beyond GRAM: column 240 with MV = 0 (RAMWR at offset 13) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    const uint8_t wide[4] = {0, 0, 0, 240};
    raw_cmd(&x, 0x2A, wide, 4), raw_cmd(&x, 0x2B, win, 4), raw_cmd(&x, 0x2C, px, 4);
    raw_expect(&x, QSIM_PE_WINDOW_OUTSIDE_GRAM, 13);
    /* ... but the same columns are fine with MV = 1 (320 columns then) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    m = 0x20;
    raw_cmd(&x, 0x36, &m, 1), raw_cmd(&x, 0x2A, wide, 4), raw_cmd(&x, 0x2B, win, 4), raw_cmd(&x, 0x2C, px, 4);
    qsim_panel_finish(&x.sp);
    assert_int_equal(x.sp.n_errors, 0);
    qsim_panel_free(&x.sp);
    /* start > end */
    raw_open(&x, QSIM_CTRL_GC9A01), raw_start(&x);
    const uint8_t inv[4] = {0, 9, 0, 3};
    raw_cmd(&x, 0x2A, inv, 4), raw_cmd(&x, 0x2B, win, 4), raw_cmd(&x, 0x2C, px, 4);
    raw_expect(&x, QSIM_PE_WINDOW_INVERTED, 13);
    /* wrong parameter byte counts: CASET with 3, MADCTL with 2 (flagged at the command) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0x2A, win, 3), raw_cmd(&x, 0x2B, win, 4);
    raw_expect(&x, QSIM_PE_PARAM_COUNT, 3);
    assert_int_equal(x.sp.errors[0].detail, 3);
    raw_open(&x, QSIM_CTRL_ILI9341), raw_start(&x);
    raw_cmd(&x, 0x36, win, 2);
    raw_expect(&x, QSIM_PE_PARAM_COUNT, 3);
    /* the ILI9341's gamma wants 15 bytes; 14 (the ST7789's count) is wrong */
    raw_open(&x, QSIM_CTRL_ILI9341), raw_start(&x);
    static const uint8_t g14[14] = {0};
    raw_cmd(&x, 0xE0, g14, 14), raw_cmd(&x, 0x00, NULL, 0);
    raw_expect(&x, QSIM_PE_PARAM_COUNT, 3);
    /* a command the controller does not have (ST7789 has no CFh) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0xCF, win, 3);
    raw_expect(&x, QSIM_PE_UNKNOWN_CMD, 3);
    /* more pixels than the window (2 pixels) */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    static const uint8_t px3[6] = {1, 2, 3, 4, 5, 6};
    raw_cmd(&x, 0x2A, win, 4), raw_cmd(&x, 0x2B, (const uint8_t[4]){0, 0, 0, 0}, 4), raw_cmd(&x, 0x2C, px3, 6);
    raw_expect(&x, QSIM_PE_WINDOW_OVERFLOW, 18);
    /* RAMWR ends mid-pixel */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0x2A, win, 4), raw_cmd(&x, 0x2B, win, 4), raw_cmd(&x, 0x2C, px, 3), raw_cmd(&x, 0x00, NULL, 0);
    raw_expect(&x, QSIM_PE_PARTIAL_PIXEL, 17);
    /* 12-bit colour is not modelled */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    m = 0x53;
    raw_cmd(&x, 0x3A, &m, 1);
    raw_expect(&x, QSIM_PE_BAD_COLMOD, 3);
    /* a 7 us reset pulse (>= 5 us: the chip resets, but the datasheet wants 10) */
    raw_open(&x, QSIM_CTRL_ST7789);
    x.h.gpio.set(x.h.gpio.ctx, QS_GPIO_RESET, false), x.h.time.delay_us(x.h.time.ctx, 7);
    x.h.gpio.set(x.h.gpio.ctx, QS_GPIO_RESET, true);
    raw_expect(&x, QSIM_PE_RESET_PULSE_SHORT, 0);
    /* bytes while RESX is low; bytes while CS is high */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    x.h.gpio.set(x.h.gpio.ctx, QS_GPIO_RESET, false), raw_cmd(&x, 0x00, NULL, 0);
    raw_expect(&x, QSIM_PE_BYTES_IN_RESET, 3);
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    x.h.gpio.set(x.h.gpio.ctx, QS_GPIO_CS, true), raw_cmd(&x, 0x00, NULL, 0);
    raw_expect(&x, QSIM_PE_CS_HIGH, 3);
    /* partial mode is accepted but not shown by the model: said so */
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    raw_cmd(&x, 0x12, NULL, 0);
    raw_expect(&x, QSIM_PE_UNMODELED, 3);
}

/* a driver table without the sleep-out wait is caught */
static void test_bad_driver_table(void **state)
{
    (void)state;
    static const uint8_t hasty[] = {QS_DCS_SLPOUT, 0, 5};
    qs_panel_driver d = qs_panel_st7789;
    d.init_seq = hasty, d.init_len = sizeof hasty;
    qs_panel_module m = *mod("st7789:240x320");
    m.drv = &d;
    rig r;
    rig_open(&r, &m, QS_PANEL_ROT_0, QS_SIM_ALL_LINES, QS_SIM_ASYNC_OFF);
    assert_int_equal(qs_panel_init(&r.p), QS_OK);
    qsim_panel_finish(&r.sp);
    assert_true(qsim_panel_count(&r.sp, QSIM_PE_IN_SLPOUT_WAIT) >= 1);
    assert_int_equal(r.sp.errors[0].kind, QSIM_PE_IN_SLPOUT_WAIT);
    assert_int_equal(r.sp.errors[0].cmd, QS_DCS_COLMOD);
    rig_close(&r);
    /* a malformed table is refused */
    static const uint8_t broken[] = {0xB2, 5, 0, 1, 2};
    d.init_seq = broken, d.init_len = sizeof broken;
    rig_open(&r, &m, QS_PANEL_ROT_0, QS_SIM_ALL_LINES, QS_SIM_ASYNC_OFF);
    assert_int_equal(qs_panel_init(&r.p), QS_EINVAL);
    assert_false(r.p.ready);
    rig_close(&r);
}

/* ---- API errors and HAL failures ------------------------------------------------------------ */
static qs_err failing_cb(void *user, const qs_fb *band)
{
    (void)band;
    int *n = user;
    return ++*n == 3 ? QS_ERANGE : QS_OK;
}

static void test_errors(void **state)
{
    (void)state;
    rig r;
    rig_open(&r, mod("st7789:240x320"), QS_PANEL_ROT_0, QS_SIM_ALL_LINES, QS_SIM_ASYNC_DEFERRED);
    qs_panel p;
    qs_panel_config c = r.cfg;
    assert_int_equal(qs_panel_setup(NULL, &c, &r.hal.spi, &r.hal.gpio, &r.hal.time), QS_EINVAL);
    assert_int_equal(qs_panel_setup(&p, &c, NULL, &r.hal.gpio, &r.hal.time), QS_EINVAL);
    c.rotation = (qs_panel_rotation)4;
    assert_int_equal(qs_panel_setup(&p, &c, &r.hal.spi, &r.hal.gpio, &r.hal.time), QS_ERANGE);
    c = r.cfg, c.module.x_offset_px = 1;
    assert_int_equal(qs_panel_setup(&p, &c, &r.hal.spi, &r.hal.gpio, &r.hal.time), QS_ERANGE);
    c = r.cfg, c.module.drv = NULL;
    assert_int_equal(qs_panel_setup(&p, &c, &r.hal.spi, &r.hal.gpio, &r.hal.time), QS_EINVAL);
    /* before init */
    qs_panel_bands b = {{band_a, band_b}, sizeof band_a, 16, QS_PANEL_BANDS_PANEL, false};
    uint32_t f = 0;
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, pattern_cb, &f), QS_EPROTO);
    assert_int_equal(qs_panel_init(&r.p), QS_OK);
    /* bad streams */
    qs_panel_rect out = {200, 0, 41, 10}, empty = {0, 0, 0, 5};
    assert_int_equal(qs_panel_stream(&r.p, &out, &b, pattern_cb, &f), QS_ERANGE);
    assert_int_equal(qs_panel_stream(&r.p, &empty, &b, pattern_cb, &f), QS_ERANGE);
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, NULL, &f), QS_EINVAL);
    b.band_rows = 0;
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, pattern_cb, &f), QS_ERANGE);
    b.band_rows = 16, b.buf_bytes = QS_PANEL_BAND_BYTES(240, 16) - 1;
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, pattern_cb, &f), QS_ENOSPC);
    b.buf_bytes = QS_PANEL_BAND_BYTES(240, 16);
    /* the render callback's error stops the stream; nothing left in flight */
    int n = 0;
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, failing_cb, &n), QS_ERANGE);
    assert_false(r.hal.in_flight);
    assert_false(r.p.busy);
    /* and the next frame is whole again */
    uint16_t *want = reference(240, 320, 4);
    f = 4;
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, pattern_cb, &f), QS_OK);
    expect_view(&r, want, "after a failed frame");
    /* a failing SPI write mid-stream: QS_EIO, nothing in flight */
    r.hal.fail_write_at = (uint32_t)r.hal.writes + 4;
    assert_int_equal(qs_panel_stream(&r.p, NULL, &b, pattern_cb, &f), QS_EIO);
    assert_false(r.hal.in_flight);
    r.hal.fail_write_at = 0;
    qs_panel_buf_desc d = {10, 3, 2, 0};
    assert_int_equal(qs_panel_write(&r.p, 0, 0, &d, band_a), QS_ENOSPC);
    d.buf_size_bytes = 12, d.pitch_bytes = 4;
    assert_int_equal(qs_panel_write(&r.p, 0, 0, &d, band_a), QS_EINVAL);
    d.pitch_bytes = 0;
    assert_int_equal(qs_panel_write(&r.p, 239, 0, &d, band_a), QS_ERANGE);
    free(want);
    rig_close(&r);

    /* SPI failing during init: not ready, backlight off, and a later init works */
    for (uint32_t k = 1; k < 40; k += 7) {
        rig_open(&r, mod("ili9341:240x320"), QS_PANEL_ROT_90, QS_SIM_ALL_LINES, QS_SIM_ASYNC_OFF);
        r.hal.fail_write_at = k;
        assert_int_equal(qs_panel_init(&r.p), QS_EIO);
        assert_false(r.p.ready);
        assert_false(r.hal.level[QS_GPIO_BACKLIGHT]);
        assert_true(r.hal.level[QS_GPIO_RESET]);
        assert_int_equal(qs_panel_stream(&r.p, NULL, &b, pattern_cb, &f), QS_EPROTO);
        r.hal.fail_write_at = 0;
        assert_int_equal(qs_panel_init(&r.p), QS_OK);
        rig_close(&r);
    }
    /* module table */
    assert_null(qs_panel_module_find("st7789:1x1"));
    assert_null(qs_panel_module_find("st7789:240x32"));
    assert_null(qs_panel_module_find(NULL));
    assert_int_equal(mod("st7789:135x240")->x_offset_px, 52);
}

/* ---- the 18-bit path, BGR and inversion of the glass ------------------------------------------ */
static void test_sim_colour_paths(void **state)
{
    (void)state;
    raw x;
    raw_open(&x, QSIM_CTRL_ST7789), raw_start(&x);
    uint8_t f = 0x66, m = 0x08;
    raw_cmd(&x, 0x3A, &f, 1);
    raw_cmd(&x, 0x36, &m, 1); /* BGR on an RGB glass: R and B swap on the glass */
    const uint8_t w[4] = {0, 0, 0, 0};
    const uint8_t px[3] = {0xFC, 0x80, 0x04}; /* r6 63, g6 32, b6 1 */
    raw_cmd(&x, 0x2A, w, 4), raw_cmd(&x, 0x2B, w, 4), raw_cmd(&x, 0x2C, px, 3);
    raw_cmd(&x, 0x29, NULL, 0);
    qsim_panel_finish(&x.sp);
    assert_int_equal(x.sp.n_errors, 0);
    uint16_t *v = malloc(240 * 320 * 2);
    qsim_panel_view565(&x.sp, 0, v);
    assert_int_equal(v[0], (0u << 11) | (32u << 5) | 31u);
    raw_cmd(&x, 0x21, NULL, 0); /* INVON on a non-inverting glass */
    qsim_panel_view565(&x.sp, 0, v);
    assert_int_equal(v[0], (31u << 11) | (31u << 5) | 0u);
    raw_cmd(&x, 0x28, NULL, 0);
    qsim_panel_view565(&x.sp, 0, v);
    assert_int_equal(v[0], 0);
    free(v);
    qsim_panel_free(&x.sp);
}

/* ---- QSPD dumps: record a run, replay it, get the same glass; raw bytes = what was sent ---- */
static void test_dump_replay(void **state)
{
    (void)state;
    char qspd[] = "/tmp/qs_panel_XXXXXX", mosi[] = "/tmp/qs_mosi_XXXXXX";
    int fd1 = mkstemp(qspd), fd2 = mkstemp(mosi);
    assert_true(fd1 >= 0 && fd2 >= 0);
    close(fd1), close(fd2);
    qs_sim_dump d1, d2;
    char err[256];
    assert_int_equal(qs_sim_dump_open(&d1, qspd, false, err, sizeof err), 0);
    assert_int_equal(qs_sim_dump_open(&d2, mosi, true, err, sizeof err), 0);
    qs_sim_tee t1, t2;
    qs_sim_tee_init(&t1, &d1.sink, &d2.sink);
    rig r;
    const qs_panel_module *m = mod("st7789:135x240");
    qsim_glass g;
    glass_of(m, &g);
    memset(&r, 0, sizeof r);
    assert_int_equal(qsim_panel_init(&r.sp, &g), 0);
    qs_sim_sink ps = qsim_panel_sink(&r.sp);
    qs_sim_tee_init(&t2, &ps, &t1.out);
    qs_sim_hal_init(&r.hal, &t2.out, QS_SIM_ALL_LINES, 0);
    qs_sim_hal_set_async(&r.hal, QS_SIM_ASYNC_DEFERRED);
    r.cfg.module = *m, r.cfg.rotation = QS_PANEL_ROT_90, r.cfg.spi_hz = 62500000;
    assert_int_equal(qs_panel_setup(&r.p, &r.cfg, &r.hal.spi, &r.hal.gpio, &r.hal.time), QS_OK);
    assert_int_equal(qs_panel_init(&r.p), QS_OK);
    stream_pattern(&r, 9, true, 6);
    assert_int_equal(qs_sim_dump_close(&d1), 0);
    assert_int_equal(qs_sim_dump_close(&d2), 0);
    assert_int_equal(d2.bytes, r.p.stats.bytes);
    /* replay */
    qsim_panel sp2;
    assert_int_equal(qsim_panel_init(&sp2, &g), 0);
    qs_sim_sink s2 = qsim_panel_sink(&sp2);
    assert_int_equal(qsim_dump_replay(qspd, &s2, err, sizeof err), 0);
    qsim_panel_finish(&sp2);
    assert_int_equal(sp2.n_errors, 0);
    uint16_t *a = malloc(240 * 135 * 2), *b = malloc(240 * 135 * 2);
    qsim_panel_view565(&r.sp, 1, a);
    qsim_panel_view565(&sp2, 1, b);
    assert_memory_equal(a, b, 240 * 135 * 2);
    uint16_t *want = reference(240, 135, 6);
    assert_memory_equal(a, want, 240 * 135 * 2);
    /* the raw file holds exactly the bytes */
    FILE *f = fopen(mosi, "rb");
    fseek(f, 0, SEEK_END);
    assert_int_equal(ftell(f), (long)r.p.stats.bytes);
    fclose(f);
    /* malformed dumps are refused */
    assert_int_equal(qsim_dump_replay(mosi, &s2, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a QSPD"));
    assert_int_equal(qsim_dump_replay("/nonexistent/x", &s2, err, sizeof err), -1);
    free(a), free(b), free(want);
    qsim_panel_free(&sp2);
    rig_close(&r);
    unlink(qspd), unlink(mosi);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotations_mirrors_offsets), cmocka_unit_test(test_band_heights_and_buffering),
        cmocka_unit_test(test_sim_deferred_reads_late),   cmocka_unit_test(test_partial_updates),
        cmocka_unit_test(test_init_and_state),            cmocka_unit_test(test_planted_misuse),
        cmocka_unit_test(test_bad_driver_table),          cmocka_unit_test(test_errors),
        cmocka_unit_test(test_sim_colour_paths),          cmocka_unit_test(test_dump_replay),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
