/* SPDX-License-Identifier: MIT */
/* tests/unit/panel/test_panel_hal.c - the panel driver (firmware/src/panel) against a scripted
 * fake HAL that fails the Nth call of a kind (GPIO set, SPI write, write_async, flush,
 * configure) with a chosen error: every failure of init and of each public call is returned,
 * the panel's state is left as it was (not ready, RESET not held low, the window cache
 * dropped), nothing is sent after the failure; argument validation of every call; the async
 * paths (no write_async, no flush, a transfer that fails to start, fails on the wire, or whose
 * completion never comes); the window cache; malformed init tables; the test pattern's
 * errors. The image itself is checked against the simulated controller in test_panel.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "qshade/panel.h"

/* ---- the fake HAL ------------------------------------------------------------------------------ */
typedef enum { K_SET, K_WRITE, K_ASYNC, K_FLUSH, K_CFG, K_COUNT } kind;

typedef enum {
    A_IMMEDIATE, /* done() runs inside write_async */
    A_DEFERRED,  /* done() runs in flush() */
    A_LOST       /* flush() returns without done(): a broken HAL */
} async_mode;

typedef struct {
    int calls[K_COUNT];   /* calls so far, per kind */
    kind fail_kind;       /* the fail_at-th call of this kind returns fail_err (once) */
    int fail_at;          /* 1-based; 0 = never */
    qs_err fail_err;
    unsigned absent;      /* GPIO lines the board lacks (set returns QS_ENOTSUP) */
    bool level[QS_GPIO_COUNT], driven[QS_GPIO_COUNT];
    async_mode am;
    qs_err wire_result;   /* the result the completion reports */
    qs_spi_done_fn done;
    void *user;
    bool pending;
    uint64_t us;
    uint32_t hz;
    uint8_t mode;
    /* what the panel saw */
    uint8_t cmd[512];
    int n_cmd;
    uint32_t data_bytes;   /* parameter and pixel bytes */
    uint32_t pixel_bytes;  /* bytes after RAMWR */
    uint16_t col[2], row[2]; /* the controller's window (CASET, RASET received whole) */
    uint16_t ramwr_col[2], ramwr_row[2]; /* the window the last RAMWR wrote into */
    /* the injected failure and what came after it */
    bool failed;
    kind failed_kind;
    qs_gpio_line failed_line;
    bool failed_level;
    int after[K_COUNT];   /* calls after the failure, per kind */
    int after_other_sets; /* sets after the failure other than RESET high and BACKLIGHT low */
    qs_hal_spi spi;
    qs_hal_gpio gpio;
    qs_hal_time time;
} fake;

/* count a call; true if it is the one to fail */
static bool hit(fake *f, kind k)
{
    f->calls[k]++;
    if (f->failed) f->after[k]++;
    if (!f->failed && f->fail_at && f->fail_kind == k && f->calls[k] == f->fail_at) {
        f->failed = true, f->failed_kind = k;
        return true;
    }
    return false;
}

static qs_err f_set(void *ctx, qs_gpio_line line, bool level)
{
    fake *f = ctx;
    assert_true((unsigned)line < QS_GPIO_COUNT);
    assert_false(f->pending); /* no GPIO while a transfer is in flight */
    bool was_failed = f->failed;
    if (hit(f, K_SET)) {
        f->failed_line = line, f->failed_level = level;
        return f->fail_err;
    }
    if (was_failed && !(line == QS_GPIO_RESET && level) && !(line == QS_GPIO_BACKLIGHT && !level))
        f->after_other_sets++;
    if (f->absent & (1u << line)) return QS_ENOTSUP;
    f->level[line] = level, f->driven[line] = true;
    return QS_OK;
}

static void record(fake *f, const uint8_t *b, size_t n)
{
    assert_non_null(b);
    assert_true(n >= 1);
    if (!f->level[QS_GPIO_DC]) {
        assert_int_equal(n, 1); /* one command byte per transaction */
        if (f->n_cmd < (int)sizeof f->cmd) f->cmd[f->n_cmd] = b[0];
        f->n_cmd++;
        if (b[0] == QS_DCS_RAMWR) memcpy(f->ramwr_col, f->col, 4), memcpy(f->ramwr_row, f->row, 4);
    } else {
        uint8_t c = f->n_cmd ? f->cmd[(f->n_cmd - 1) % (int)sizeof f->cmd] : 0;
        f->data_bytes += (uint32_t)n;
        if (c == QS_DCS_RAMWR) f->pixel_bytes += (uint32_t)n;
        uint16_t *w = c == QS_DCS_CASET ? f->col : c == QS_DCS_RASET ? f->row : NULL;
        if (w && n == 4) w[0] = (uint16_t)(b[0] << 8 | b[1]), w[1] = (uint16_t)(b[2] << 8 | b[3]);
    }
}

static qs_err f_write(void *ctx, const uint8_t *b, size_t n)
{
    fake *f = ctx;
    assert_false(f->pending);
    if (hit(f, K_WRITE)) return f->fail_err;
    record(f, b, n);
    return QS_OK;
}

static void complete(fake *f)
{
    f->pending = false;
    f->done(f->user, f->wire_result);
}

static qs_err f_write_async(void *ctx, const uint8_t *b, size_t n, qs_spi_done_fn done, void *user)
{
    fake *f = ctx;
    assert_false(f->pending); /* at most one transfer in flight */
    assert_non_null(done);
    if (hit(f, K_ASYNC)) return f->fail_err;
    record(f, b, n);
    f->done = done, f->user = user, f->pending = true;
    if (f->am == A_IMMEDIATE) complete(f);
    return QS_OK;
}

static qs_err f_flush(void *ctx)
{
    fake *f = ctx;
    bool fail = hit(f, K_FLUSH);
    if (f->pending && f->am != A_LOST) complete(f);
    if (f->am == A_LOST) f->pending = false; /* the wire is idle, the callback never comes */
    return fail ? f->fail_err : QS_OK;
}

static qs_err f_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    fake *f = ctx;
    if (hit(f, K_CFG)) return f->fail_err;
    f->hz = hz, f->mode = mode;
    return QS_OK;
}

static void f_delay(void *ctx, uint32_t us) { ((fake *)ctx)->us += us; }

static void fake_init(fake *f, async_mode am)
{
    memset(f, 0, sizeof *f);
    f->am = am;
    f->fail_err = QS_EIO;
    f->spi = (qs_hal_spi){f, f_write, f_write_async, f_flush, f_configure};
    f->gpio = (qs_hal_gpio){f, f_set, NULL};
    f->time = (qs_hal_time){f, f_delay, NULL};
}

/* forget the calls so far (a new sweep point counts from here) */
static void fake_mark(fake *f)
{
    memset(f->calls, 0, sizeof f->calls);
    memset(f->after, 0, sizeof f->after);
    f->after_other_sets = 0;
    f->failed = false, f->fail_at = 0;
    f->n_cmd = 0, f->data_bytes = 0, f->pixel_bytes = 0;
}

static void fail_nth(fake *f, kind k, int n, qs_err e)
{
    f->fail_kind = k, f->fail_at = n, f->fail_err = e;
}

static int count_cmd(const fake *f, uint8_t c)
{
    int n = 0;
    for (int i = 0; i < f->n_cmd && i < (int)sizeof f->cmd; i++) n += f->cmd[i] == c;
    return n;
}

static int total_after(const fake *f)
{
    int n = 0;
    for (int k = 0; k < K_COUNT; k++) n += f->after[k];
    return n;
}

static qs_panel_config cfg_of(const char *name, qs_panel_rotation rot, uint32_t hz)
{
    qs_panel_config c;
    memset(&c, 0, sizeof c);
    const qs_panel_module *m = qs_panel_module_find(name);
    assert_non_null(m);
    c.module = *m;
    c.rotation = rot;
    c.spi_hz = hz;
    return c;
}

static void open_panel(qs_panel *p, fake *f, const qs_panel_config *c)
{
    assert_int_equal(qs_panel_setup(p, c, &f->spi, &f->gpio, &f->time), QS_OK);
}

static void ready_panel(qs_panel *p, fake *f, const char *name, async_mode am)
{
    fake_init(f, am);
    qs_panel_config c = cfg_of(name, QS_PANEL_ROT_0, 0);
    open_panel(p, f, &c);
    assert_int_equal(qs_panel_init(p), QS_OK);
    fake_mark(f);
}

static uint8_t px[240 * 320 * 2], px2[240 * 320 * 2];

/* ---- setup: every argument is checked and a refused setup writes nothing -------------------- */
static void test_setup_validation(void **state)
{
    (void)state;
    fake f;
    fake_init(&f, A_DEFERRED);
    const qs_panel_config good = cfg_of("st7789:135x240", QS_PANEL_ROT_0, 0);
    qs_panel p, before;
    memset(&p, 0xA5, sizeof p);
    before = p;
#define REFUSED(want, cfg, spi, gpio, time)                                              \
    do {                                                                                 \
        assert_int_equal(qs_panel_setup(&p, (cfg), (spi), (gpio), (time)), (want));      \
        assert_memory_equal(&p, &before, sizeof p);                                      \
    } while (0)
    assert_int_equal(qs_panel_setup(NULL, &good, &f.spi, &f.gpio, &f.time), QS_EINVAL);
    REFUSED(QS_EINVAL, NULL, &f.spi, &f.gpio, &f.time);
    REFUSED(QS_EINVAL, &good, NULL, &f.gpio, &f.time);
    REFUSED(QS_EINVAL, &good, &f.spi, NULL, &f.time);
    REFUSED(QS_EINVAL, &good, &f.spi, &f.gpio, NULL);
    qs_hal_spi spi = f.spi;
    spi.write = NULL;
    REFUSED(QS_EINVAL, &good, &spi, &f.gpio, &f.time);
    qs_hal_gpio gpio = f.gpio;
    gpio.set = NULL;
    REFUSED(QS_EINVAL, &good, &f.spi, &gpio, &f.time);
    qs_hal_time tm = f.time;
    tm.delay_us = NULL;
    REFUSED(QS_EINVAL, &good, &f.spi, &f.gpio, &tm);
    qs_panel_config c = good;
    c.module.drv = NULL;
    REFUSED(QS_EINVAL, &c, &f.spi, &f.gpio, &f.time);
    qs_panel_driver d = qs_panel_st7789;
    d.api = NULL;
    c = good, c.module.drv = &d;
    REFUSED(QS_EINVAL, &c, &f.spi, &f.gpio, &f.time);
    /* ranges: rotation, empty area, area beyond GRAM in x and in y, SPI mode */
    c = good, c.rotation = (qs_panel_rotation)4;
    REFUSED(QS_ERANGE, &c, &f.spi, &f.gpio, &f.time);
    c = good, c.module.width_px = 0;
    REFUSED(QS_ERANGE, &c, &f.spi, &f.gpio, &f.time);
    c = good, c.module.height_px = 0;
    REFUSED(QS_ERANGE, &c, &f.spi, &f.gpio, &f.time);
    c = good, c.module.x_offset_px = (uint16_t)(240 - 135 + 1);
    REFUSED(QS_ERANGE, &c, &f.spi, &f.gpio, &f.time);
    c = good, c.module.y_offset_px = 81; /* 81 + 240 > 320 */
    REFUSED(QS_ERANGE, &c, &f.spi, &f.gpio, &f.time);
    c = good, c.module.spi_mode = 4;
    REFUSED(QS_ERANGE, &c, &f.spi, &f.gpio, &f.time);
#undef REFUSED
    /* the limits themselves are accepted: the area flush with the GRAM edge, mode 3 */
    c = good, c.module.x_offset_px = 240 - 135, c.module.y_offset_px = 80, c.module.spi_mode = 3;
    c.rotation = QS_PANEL_ROT_270;
    assert_int_equal(qs_panel_setup(&p, &c, &f.spi, &f.gpio, &f.time), QS_OK);
    assert_int_equal(p.width_px, 240);
    assert_int_equal(p.height_px, 135);
    assert_false(p.ready);
    assert_int_equal(f.calls[K_SET] + f.calls[K_WRITE] + f.calls[K_CFG], 0); /* no I/O */
}

/* ---- calls on a panel that is not there or not ready ------------------------------------------ */
static void nop_done(void *user, qs_err e)
{
    (void)e;
    (*(int *)user)++;
}
static qs_err nop_render(void *user, const qs_fb *band)
{
    (void)user, (void)band;
    return QS_OK;
}

static void test_not_ready(void **state)
{
    (void)state;
    fake f;
    fake_init(&f, A_DEFERRED);
    qs_panel_rect r = {0, 0, 2, 2};
    qs_panel_buf_desc d = {sizeof px, 2, 2, 0};
    qs_panel_bands b = {{px, NULL}, sizeof px, 4, QS_PANEL_BANDS_PANEL, false};
    uint8_t s[8];
    int dones = 0;
    /* NULL panel */
    assert_int_equal(qs_panel_init(NULL), QS_EINVAL);
    assert_int_equal(qs_panel_set_rotation(NULL, QS_PANEL_ROT_0), QS_EINVAL);
    assert_int_equal(qs_panel_display(NULL, true), QS_EINVAL);
    assert_int_equal(qs_panel_sleep(NULL, true), QS_EINVAL);
    assert_int_equal(qs_panel_invert(NULL, true), QS_EINVAL);
    assert_int_equal(qs_panel_backlight(NULL, true), QS_EINVAL);
    assert_int_equal(qs_panel_shutdown(NULL), QS_EINVAL);
    assert_int_equal(qs_panel_wait(NULL), QS_EINVAL);
    assert_int_equal(qs_panel_write(NULL, 0, 0, &d, px), QS_EINVAL);
    assert_int_equal(qs_panel_write_async(NULL, 0, 0, &d, px, nop_done, &dones), QS_EINVAL);
    assert_int_equal(qs_panel_fill(NULL, &r, 1, 2, 3, s, sizeof s), QS_EINVAL);
    assert_int_equal(qs_panel_stream(NULL, NULL, &b, nop_render, NULL), QS_EINVAL);
    /* a panel never set up (zeroed), then one whose HAL pointers were lost */
    qs_panel p;
    memset(&p, 0, sizeof p);
    assert_int_equal(qs_panel_init(&p), QS_EINVAL);
    assert_int_equal(qs_panel_display(&p, true), QS_EINVAL);
    assert_int_equal(qs_panel_backlight(&p, true), QS_EINVAL);
    assert_int_equal(qs_panel_wait(&p), QS_EINVAL);
    qs_panel_config c = cfg_of("st7789:240x320", QS_PANEL_ROT_0, 0);
    const qs_panel *pp = &p;
    for (int lose = 0; lose < 3; lose++) {
        open_panel(&p, &f, &c);
        if (lose == 0) p.spi = NULL;
        if (lose == 1) p.gpio = NULL;
        if (lose == 2) p.time = NULL;
        assert_int_equal(qs_panel_init(&p), QS_EINVAL);
        assert_int_equal(qs_panel_display(&p, true), lose == 0 ? QS_EINVAL : QS_EPROTO);
        assert_false(pp->ready);
    }
    assert_int_equal(f.calls[K_SET] + f.calls[K_WRITE], 0);
    /* set up but not initialized: QS_EPROTO from every call that talks to the controller */
    open_panel(&p, &f, &c);
    assert_int_equal(qs_panel_set_rotation(&p, QS_PANEL_ROT_90), QS_EPROTO);
    assert_int_equal(qs_panel_display(&p, true), QS_EPROTO);
    assert_int_equal(qs_panel_sleep(&p, false), QS_EPROTO);
    assert_int_equal(qs_panel_invert(&p, true), QS_EPROTO);
    assert_int_equal(qs_panel_shutdown(&p), QS_EPROTO);
    assert_int_equal(qs_panel_write(&p, 0, 0, &d, px), QS_EPROTO);
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, nop_done, &dones), QS_EPROTO);
    assert_int_equal(qs_panel_fill(&p, &r, 1, 2, 3, s, sizeof s), QS_EPROTO);
    assert_int_equal(qs_panel_stream(&p, NULL, &b, nop_render, NULL), QS_EPROTO);
    assert_int_equal(qs_panel_wait(&p), QS_OK); /* nothing in flight */
    assert_int_equal(f.calls[K_SET] + f.calls[K_WRITE] + f.calls[K_ASYNC], 0);
    assert_int_equal(dones, 0);
    /* the backlight needs no init */
    assert_int_equal(qs_panel_backlight(&p, true), QS_OK);
    assert_true(f.level[QS_GPIO_BACKLIGHT]);
    f.absent = 1u << QS_GPIO_BACKLIGHT;
    assert_int_equal(qs_panel_backlight(&p, false), QS_ENOTSUP);
}

/* ---- init: a failure at any HAL call ------------------------------------------------------------
 * Every failure is returned (except the backlight-off at the start, which is ignored: a board
 * without the line returns QS_ENOTSUP there); then the panel is not ready, its backlight is
 * off, RESET is not left low (unless the very call raising it failed) and no byte is sent
 * after the failure; a second init succeeds. Boards: every line, no RESET (SWRESET path), no
 * CS and no backlight; with and without configure. */
static void init_sweep(const char *name, unsigned absent, bool configure, uint32_t hz, int *points)
{
    fake f;
    qs_panel p;
    qs_panel_config c = cfg_of(name, QS_PANEL_ROT_90, hz);
    /* the reference run: how many calls of each kind init makes */
    fake_init(&f, A_DEFERRED);
    f.absent = absent;
    if (!configure) f.spi.configure = NULL;
    open_panel(&p, &f, &c);
    assert_int_equal(qs_panel_init(&p), QS_OK);
    assert_true(p.ready && p.display_on && !p.asleep);
    assert_int_equal(p.inverted, c.module.invert);
    int n[K_COUNT];
    memcpy(n, f.calls, sizeof n);
    assert_int_equal(n[K_ASYNC] + n[K_FLUSH], 0); /* init is blocking */
    assert_int_equal(n[K_CFG], configure && (hz || c.module.spi_mode) ? 1 : 0);
    if (n[K_CFG]) assert_int_equal(f.hz, hz), assert_int_equal(f.mode, c.module.spi_mode);
    assert_int_equal(count_cmd(&f, QS_DCS_SWRESET), (absent >> QS_GPIO_RESET) & 1u);
    assert_int_equal(count_cmd(&f, QS_DCS_DISPON), 1);
    for (int k = 0; k < K_COUNT; k++)
        for (int i = 1; i <= n[k]; i++) {
            for (int e = 0; e < 2; e++) {
                qs_err err = e ? QS_ERANGE : QS_EIO;
                fake_init(&f, A_DEFERRED);
                f.absent = absent;
                if (!configure) f.spi.configure = NULL;
                fail_nth(&f, (kind)k, i, err);
                open_panel(&p, &f, &c);
                qs_err got = qs_panel_init(&p);
                assert_true(f.failed);
                /* only init's first set is of the backlight: a later backlight-off follows a
                 * failure, and there is one failure */
                if (f.failed_kind == K_SET && f.failed_line == QS_GPIO_BACKLIGHT) {
                    assert_int_equal(got, QS_OK); /* ignored */
                    assert_true(p.ready);
                    continue;
                }
                assert_int_equal(got, err);
                assert_false(p.ready);
                assert_false(f.level[QS_GPIO_BACKLIGHT]);
                bool raising_reset = f.failed_kind == K_SET && f.failed_line == QS_GPIO_RESET && f.failed_level;
                if (!raising_reset) assert_false(f.driven[QS_GPIO_RESET] && !f.level[QS_GPIO_RESET]);
                /* after the failure: no SPI at all; only RESET raised and the backlight off */
                assert_int_equal(f.after[K_WRITE] + f.after[K_ASYNC] + f.after[K_CFG], 0);
                assert_int_equal(f.after_other_sets, 0);
                assert_true(total_after(&f) <= 2);
                /* the panel comes back with a second init */
                fake_mark(&f);
                assert_int_equal(qs_panel_init(&p), QS_OK);
                assert_true(p.ready);
                assert_int_equal(count_cmd(&f, QS_DCS_DISPON), 1);
                (*points)++;
            }
        }
}

static void test_init_fault_sweep(void **state)
{
    (void)state;
    int points = 0;
    init_sweep("st7789:240x240", 0, true, 40000000, &points);                   /* mode 3 */
    init_sweep("st7789:240x320", 1u << QS_GPIO_RESET, true, 0, &points);        /* SWRESET; no configure call */
    init_sweep("ili9341:240x320", (1u << QS_GPIO_CS) | (1u << QS_GPIO_BACKLIGHT), false, 1000000, &points);
    init_sweep("gc9a01:240x240", 1u << QS_GPIO_TE, true, 20000000, &points);
    /* a failing set of every line, of every command, parameter block and wait */
    assert_true(points > 250);
}

/* the init table: malformed tables are refused before the bad entry is sent; a table without
 * SLPOUT gets one from the driver; an empty table too */
static void test_init_tables(void **state)
{
    (void)state;
    static const uint8_t short_hdr[] = {0xB7, 1, 0, 0x35, 0xBB, 1};     /* header cut */
    static const uint8_t too_many[] = {0xB7, 17, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17};
    static const uint8_t cut[] = {0xB7, 1, 0, 0x35, 0xBB, 3, 0, 1, 2}; /* 3 params, 2 there */
    static const uint8_t no_slpout[] = {0xB7, 1, 7, 0x35};
    static const uint8_t max16[] = {0xE0, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                    QS_DCS_SLPOUT, 0, 120};
    const struct {
        const uint8_t *t;
        uint16_t len;
        qs_err want;
        int cmds_before; /* table commands sent before the refusal (or all) */
    } cases[] = {
        {short_hdr, sizeof short_hdr, QS_EINVAL, 1}, {too_many, sizeof too_many, QS_EINVAL, 0},
        {cut, sizeof cut, QS_EINVAL, 1},             {no_slpout, sizeof no_slpout, QS_OK, 1},
        {max16, sizeof max16, QS_OK, 2},             {NULL, 0, QS_OK, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        qs_panel_driver d = qs_panel_st7789;
        d.init_seq = cases[i].t, d.init_len = cases[i].len;
        qs_panel_config c = cfg_of("st7789:240x320", QS_PANEL_ROT_0, 0);
        c.module.drv = &d;
        fake f;
        fake_init(&f, A_DEFERRED);
        qs_panel p;
        open_panel(&p, &f, &c);
        assert_int_equal(qs_panel_init(&p), cases[i].want);
        assert_int_equal(p.ready, cases[i].want == QS_OK);
        /* every init starts with a reset and nothing else: the table's commands follow */
        int table_cmds = f.n_cmd;
        if (cases[i].want == QS_OK) {
            /* table, [SLPOUT], COLMOD, MADCTL, INVON, NORON, DISPON */
            bool own_slpout = cases[i].t != max16;
            assert_int_equal(table_cmds, cases[i].cmds_before + (own_slpout ? 1 : 0) + 5);
            assert_int_equal(count_cmd(&f, QS_DCS_SLPOUT), 1);
            assert_false(p.asleep);
            if (cases[i].t == no_slpout) assert_true(f.us >= 7000u + 2u * 120000u);
        } else {
            assert_int_equal(table_cmds, cases[i].cmds_before);
            assert_int_equal(count_cmd(&f, QS_DCS_DISPON), 0);
        }
    }
}

/* ---- every public call: a failure at any HAL call it makes ------------------------------------- */
typedef enum {
    OP_ROTATE, OP_DISPLAY_OFF, OP_DISPLAY_ON, OP_SLEEP, OP_WAKE, OP_INVERT, OP_SHUTDOWN,
    OP_WRITE_PACKED, OP_WRITE_PITCH, OP_WRITE_ASYNC, OP_FILL, OP_STREAM_ONE, OP_STREAM_TWO,
    OP_STREAM_AREA, OP_COUNT
} op;

static int op_dones;
static void op_done(void *user, qs_err e)
{
    (void)user;
    if (e == QS_OK) op_dones++;
}

static qs_err run_op(qs_panel *p, op o)
{
    static const qs_panel_buf_desc packed = {sizeof px, 20, 6, 0}, pitched = {sizeof px, 7, 5, 40};
    static const qs_panel_rect fr = {3, 4, 30, 20}, area = {10, 20, 50, 40};
    uint8_t scratch[64];
    switch (o) {
    case OP_ROTATE: return qs_panel_set_rotation(p, QS_PANEL_ROT_180);
    case OP_DISPLAY_OFF: return qs_panel_display(p, false);
    case OP_DISPLAY_ON: return qs_panel_display(p, true);
    case OP_SLEEP: return qs_panel_sleep(p, true);
    case OP_WAKE: return qs_panel_sleep(p, false);
    case OP_INVERT: return qs_panel_invert(p, !p->inverted);
    case OP_SHUTDOWN: return qs_panel_shutdown(p);
    case OP_WRITE_PACKED: return qs_panel_write(p, 5, 6, &packed, px);
    case OP_WRITE_PITCH: return qs_panel_write(p, 5, 6, &pitched, px);
    case OP_WRITE_ASYNC: {
        qs_err e = qs_panel_write_async(p, 1, 2, &packed, px, op_done, NULL);
        qs_err w = qs_panel_wait(p);
        return e != QS_OK ? e : w;
    }
    case OP_FILL: return qs_panel_fill(p, &fr, 10, 20, 30, scratch, sizeof scratch);
    case OP_STREAM_ONE:
    case OP_STREAM_TWO: {
        qs_panel_bands b = {{px, o == OP_STREAM_TWO ? px2 : NULL}, sizeof px, 37, QS_PANEL_BANDS_PANEL, false};
        return qs_panel_stream(p, NULL, &b, nop_render, NULL);
    }
    default: {
        qs_panel_bands b = {{px, px2}, QS_PANEL_BAND_BYTES(240, 9), 9, QS_PANEL_BANDS_PANEL, false};
        return qs_panel_stream(p, &area, &b, nop_render, NULL);
    }
    }
}

static void test_op_fault_sweep(void **state)
{
    (void)state;
    int points = 0;
    for (int am = A_IMMEDIATE; am <= A_DEFERRED; am++)
        for (int o = 0; o < OP_COUNT; o++) {
            fake f;
            qs_panel p;
            ready_panel(&p, &f, "st7789:240x320", (async_mode)am);
            op_dones = 0;
            assert_int_equal(run_op(&p, (op)o), QS_OK);
            int n[K_COUNT];
            memcpy(n, f.calls, sizeof n);
            assert_int_equal(op_dones, o == OP_WRITE_ASYNC);
            for (int k = 0; k < K_COUNT; k++)
                for (int i = 1; i <= n[k]; i++) {
                    ready_panel(&p, &f, "st7789:240x320", (async_mode)am);
                    if (o == OP_DISPLAY_ON || o == OP_WAKE) /* start from the other state */
                        assert_int_equal(run_op(&p, o == OP_DISPLAY_ON ? OP_DISPLAY_OFF : OP_SLEEP), QS_OK);
                    fake_mark(&f);
                    qs_panel before = p;
                    fail_nth(&f, (kind)k, i, QS_EIO);
                    op_dones = 0;
                    qs_err got = run_op(&p, (op)o);
                    assert_true(f.failed);
                    assert_int_equal(got, QS_EIO);
                    assert_false(p.busy);
                    assert_false(f.pending);
                    if (f.failed_kind != K_FLUSH) assert_int_equal(op_dones, 0); /* flush completed it */
                    /* a failed call leaves the state flags as they were (the shutdown may
                     * have turned the display off before its SLPIN failed) */
                    if (o != OP_SHUTDOWN) {
                        assert_int_equal(p.display_on, before.display_on);
                        assert_int_equal(p.asleep, before.asleep);
                    }
                    assert_int_equal(p.inverted, before.inverted);
                    assert_int_equal(p.rotation, before.rotation); /* a failed MADCTL: the old geometry */
                    assert_int_equal(p.width_px, before.width_px);
                    assert_int_equal(p.madctl, before.madctl);
                    assert_true(p.ready);
                    if (o == OP_SHUTDOWN && f.failed_kind == K_SET) {
                        /* the backlight: DISPOFF and SLPIN still go out, the error after them */
                        assert_int_equal(count_cmd(&f, QS_DCS_DISPOFF), 1);
                        assert_int_equal(count_cmd(&f, QS_DCS_SLPIN), 1);
                    } else {
                        /* nothing sent after the failure (a flush may wait out a transfer) */
                        assert_int_equal(f.after[K_WRITE] + f.after[K_ASYNC] + f.after[K_CFG], 0);
                        assert_int_equal(f.after_other_sets, 0);
                    }
                    /* the next write lands in its own window: a CASET or RASET lost to the
                     * failure is not taken as sent */
                    fake_mark(&f);
                    assert_int_equal(qs_panel_write(&p, 7, 9, &(qs_panel_buf_desc){sizeof px, 3, 2, 0}, px), QS_OK);
                    assert_int_equal(count_cmd(&f, QS_DCS_RAMWR), 1);
                    assert_int_equal(f.pixel_bytes, 3u * 2u * 2u);
                    const uint16_t *c0 = f.ramwr_col, *r0 = f.ramwr_row;
                    if (p.rotation == QS_PANEL_ROT_0) { /* rotation 180 (a failed MADCTL): mirrored */
                        assert_int_equal(c0[0], 7), assert_int_equal(c0[1], 9);
                        assert_int_equal(r0[0], 9), assert_int_equal(r0[1], 10);
                    }
                    points++;
                }
        }
    assert_true(points > 100);
}

/* ---- the window cache: CASET only when the columns change, RASET when the rows do or after a
 * CASET; the controller's window is always the requested one ----------------------------------- */
static void test_window_cache(void **state)
{
    (void)state;
    fake f;
    qs_panel p;
    ready_panel(&p, &f, "st7789:135x240", A_DEFERRED);
    const struct {
        uint16_t x, y, w, h;
        int caset, raset;
    } seq[] = {
        {0, 0, 10, 10, 1, 1}, {0, 0, 10, 10, 0, 0}, /* same window */
        {0, 5, 10, 5, 0, 1},                        /* rows only (y0 and y1 move) */
        {0, 5, 10, 9, 0, 1},                        /* y1 only */
        {0, 5, 12, 9, 1, 1},                        /* x1 only: a CASET is followed by RASET */
        {2, 5, 10, 9, 1, 1},                        /* x0 only (x1 the same) */
        {2, 6, 10, 8, 0, 1},                        /* y0 only (y1 the same) */
        {3, 0, 4, 1, 1, 1},
    };
    for (size_t i = 0; i < sizeof seq / sizeof *seq; i++) {
        fake_mark(&f);
        qs_panel_buf_desc d = {sizeof px, seq[i].w, seq[i].h, 0};
        assert_int_equal(qs_panel_write(&p, seq[i].x, seq[i].y, &d, px), QS_OK);
        assert_int_equal(count_cmd(&f, QS_DCS_CASET), seq[i].caset);
        assert_int_equal(count_cmd(&f, QS_DCS_RASET), seq[i].raset);
        assert_int_equal(count_cmd(&f, QS_DCS_RAMWR), 1);
        assert_int_equal(f.data_bytes, 4u * (uint32_t)(seq[i].caset + seq[i].raset) + seq[i].w * seq[i].h * 2u);
        /* the controller's window is the requested one, whatever was cached */
        assert_int_equal(f.ramwr_col[0], p.col0 + seq[i].x);
        assert_int_equal(f.ramwr_col[1], p.col0 + seq[i].x + seq[i].w - 1);
        assert_int_equal(f.ramwr_row[0], p.row0 + seq[i].y);
        assert_int_equal(f.ramwr_row[1], p.row0 + seq[i].y + seq[i].h - 1);
        assert_int_equal(f.calls[K_WRITE], 2 * (seq[i].caset + seq[i].raset) + 2); /* packed: one pixel write */
    }
    /* a rotation drops the cache */
    assert_int_equal(qs_panel_set_rotation(&p, QS_PANEL_ROT_90), QS_OK);
    fake_mark(&f);
    qs_panel_buf_desc d = {sizeof px, 4, 1, 0};
    assert_int_equal(qs_panel_write(&p, 3, 0, &d, px), QS_OK);
    assert_int_equal(count_cmd(&f, QS_DCS_CASET) + count_cmd(&f, QS_DCS_RASET), 2);
}

/* ---- arguments of the drawing calls ------------------------------------------------------------ */
static void test_draw_arguments(void **state)
{
    (void)state;
    fake f;
    qs_panel p;
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    uint8_t s[16];
    int dones = 0;
    qs_panel_buf_desc d = {sizeof px, 4, 4, 0};
    assert_int_equal(qs_panel_write(&p, 0, 0, NULL, px), QS_EINVAL);
    assert_int_equal(qs_panel_write(&p, 0, 0, &d, NULL), QS_EINVAL);
    assert_int_equal(qs_panel_write_async(&p, 0, 0, NULL, px, nop_done, &dones), QS_EINVAL);
    d.pitch_bytes = 10; /* async writes take packed rows only */
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, nop_done, &dones), QS_EINVAL);
    d.pitch_bytes = 0;
    /* rectangles: empty in w, in h, past the right and the bottom edge, at the edges */
    const struct { uint16_t x, y, w, h; qs_err want; } rc[] = {
        {0, 0, 0, 4, QS_ERANGE},   {0, 0, 4, 0, QS_ERANGE},   {237, 0, 4, 4, QS_ERANGE},
        {0, 317, 4, 4, QS_ERANGE}, {236, 316, 4, 4, QS_OK},   {0, 0, 240, 320, QS_OK},
    };
    for (size_t i = 0; i < sizeof rc / sizeof *rc; i++) {
        fake_mark(&f);
        qs_panel_buf_desc di = {sizeof px, rc[i].w, rc[i].h, 0};
        qs_panel_rect r = {rc[i].x, rc[i].y, rc[i].w, rc[i].h};
        assert_int_equal(qs_panel_write(&p, rc[i].x, rc[i].y, &di, px), rc[i].want);
        assert_int_equal(qs_panel_fill(&p, &r, 1, 2, 3, s, sizeof s), rc[i].want);
        qs_panel_bands b = {{px, NULL}, sizeof px, 8, QS_PANEL_BANDS_AREA, false};
        assert_int_equal(qs_panel_stream(&p, &r, &b, nop_render, NULL), rc[i].want);
        if (rc[i].want != QS_OK) assert_int_equal(f.calls[K_WRITE] + f.calls[K_SET], 0);
    }
    /* a pitch shorter than a row, a buffer one byte short */
    d.pitch_bytes = 6;
    assert_int_equal(qs_panel_write(&p, 0, 0, &d, px), QS_EINVAL);
    d.pitch_bytes = 12, d.buf_size_bytes = 12 * 3 + 8 - 1;
    assert_int_equal(qs_panel_write(&p, 0, 0, &d, px), QS_ENOSPC);
    d.buf_size_bytes++;
    assert_int_equal(qs_panel_write(&p, 0, 0, &d, px), QS_OK);
    /* fill: NULL rectangle, NULL or 1-byte scratch; an odd scratch uses its even part */
    qs_panel_rect r = {0, 0, 3, 1};
    assert_int_equal(qs_panel_fill(&p, NULL, 0, 0, 0, s, sizeof s), QS_EINVAL);
    assert_int_equal(qs_panel_fill(&p, &r, 0, 0, 0, NULL, sizeof s), QS_EINVAL);
    assert_int_equal(qs_panel_fill(&p, &r, 0, 0, 0, s, 1), QS_EINVAL);
    fake_mark(&f);
    memset(s, 0, sizeof s);
    assert_int_equal(qs_panel_fill(&p, &r, 0xFF, 0x00, 0x08, s, 5), QS_OK);
    assert_int_equal(s[0], 0xF8);
    assert_int_equal(s[1], 0x01);
    assert_int_equal(s[3], 0x01);
    assert_int_equal(s[4], 0); /* the odd byte untouched */
    assert_int_equal(f.calls[K_WRITE] - 2 * 2 - 1, 2); /* 6 bytes in 4 + 2 */
    /* stream: NULL bands, render, first buffer; a frame mode beyond AREA */
    qs_panel_bands b = {{px, NULL}, sizeof px, 8, QS_PANEL_BANDS_PANEL, false};
    assert_int_equal(qs_panel_stream(&p, NULL, NULL, nop_render, NULL), QS_EINVAL);
    assert_int_equal(qs_panel_stream(&p, NULL, &b, NULL, NULL), QS_EINVAL);
    b.buf[0] = NULL, b.buf[1] = px;
    assert_int_equal(qs_panel_stream(&p, NULL, &b, nop_render, NULL), QS_EINVAL);
    b.buf[0] = px, b.frame = (qs_panel_band_frame)2;
    assert_int_equal(qs_panel_stream(&p, NULL, &b, nop_render, NULL), QS_ERANGE);
    assert_int_equal(qs_panel_set_rotation(&p, (qs_panel_rotation)4), QS_ERANGE);
    assert_int_equal(p.rotation, QS_PANEL_ROT_0);
    assert_int_equal(dones, 0);
}

/* a render error and a band qs_fb cannot describe (a controller wider than QS_FB_MAX_DIM) stop
 * the stream after its window, with nothing of the band sent */
static int renders;
static qs_err counting_render(void *user, const qs_fb *band)
{
    (void)band;
    renders++;
    return renders == *(int *)user ? QS_ENOSPC : QS_OK;
}

static void test_stream_errors(void **state)
{
    (void)state;
    static const uint8_t tbl[] = {QS_DCS_SLPOUT, 0, 120};
    qs_panel_driver wide = {"wide", &qs_panel_dcs_api, 4096, 2, tbl, sizeof tbl, 0};
    qs_panel_config c;
    memset(&c, 0, sizeof c);
    c.module.drv = &wide, c.module.width_px = 4096, c.module.height_px = 2;
    fake f;
    fake_init(&f, A_DEFERRED);
    qs_panel p;
    open_panel(&p, &f, &c);
    assert_int_equal(qs_panel_init(&p), QS_OK);
    static uint8_t big[4096 * 2 * 2];
    qs_panel_bands b = {{big, NULL}, sizeof big, 2, QS_PANEL_BANDS_PANEL, false};
    fake_mark(&f);
    renders = 0;
    int never = -1;
    assert_int_equal(qs_panel_stream(&p, NULL, &b, counting_render, &never), QS_ERANGE);
    assert_int_equal(renders, 0);
    assert_int_equal(f.data_bytes, 8u); /* the window's parameters, no pixels */
    /* an area of it narrow enough, as its own frame, streams */
    qs_panel_rect a = {4000, 0, 96, 2};
    b.frame = QS_PANEL_BANDS_AREA;
    assert_int_equal(qs_panel_stream(&p, &a, &b, counting_render, &never), QS_OK);
    assert_int_equal(renders, 1);

    /* the render's error on band 3 of 5, double-buffered: bands 1 and 2 sent, then stop */
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    qs_panel_bands b2 = {{px, px2}, sizeof px, 64, QS_PANEL_BANDS_PANEL, false};
    renders = 0;
    int third = 3;
    assert_int_equal(qs_panel_stream(&p, NULL, &b2, counting_render, &third), QS_ENOSPC);
    assert_int_equal(renders, 3);
    assert_int_equal(p.stats.bands, 2);
    assert_int_equal(f.calls[K_ASYNC], 2);
    assert_false(p.busy);
    assert_int_equal(f.data_bytes, 8u + 2u * 240u * 64u * 2u);
}

/* ---- async paths --------------------------------------------------------------------------------- */
static int last_done_err = -1, done_calls;
static void rec_done(void *user, qs_err e)
{
    (void)user;
    last_done_err = (int)e;
    done_calls++;
}

static void test_async_paths(void **state)
{
    (void)state;
    fake f;
    qs_panel p;
    qs_panel_buf_desc d = {sizeof px, 8, 2, 0};
    /* no write_async: a blocking write, done() before returning; on failure no done() */
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    f.spi.write_async = NULL;
    done_calls = 0;
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    assert_int_equal(done_calls, 1);
    assert_int_equal(last_done_err, QS_OK);
    assert_int_equal(f.calls[K_ASYNC], 0);
    assert_false(p.busy);
    fail_nth(&f, K_WRITE, f.calls[K_WRITE] + 2, QS_EIO); /* RAMWR is cached away: RAMWR, pixels */
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_EIO);
    assert_int_equal(done_calls, 1);
    /* write_async without flush: blocking too */
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    f.spi.flush = NULL;
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    assert_int_equal(done_calls, 2);
    assert_int_equal(f.calls[K_ASYNC], 0);
    /* ... and the bands go one buffer at a time */
    qs_panel_bands b = {{px, px2}, sizeof px, 40, QS_PANEL_BANDS_PANEL, false};
    assert_int_equal(qs_panel_stream(&p, NULL, &b, nop_render, NULL), QS_OK);
    assert_int_equal(f.calls[K_ASYNC], 0);
    /* two identical buffers: one buffer */
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    b.buf[1] = px;
    assert_int_equal(qs_panel_stream(&p, NULL, &b, nop_render, NULL), QS_OK);
    assert_int_equal(f.calls[K_ASYNC], 0);
    assert_int_equal(p.stats.bands, 8);

    /* in flight: every other call first waits for it */
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    done_calls = 0;
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    assert_true(p.busy && f.pending);
    assert_int_equal(done_calls, 0);
    assert_int_equal(qs_panel_display(&p, false), QS_OK);
    assert_int_equal(done_calls, 1);
    assert_int_equal(f.calls[K_FLUSH], 1);
    /* the transfer fails on the wire: done() and the next call report it, nothing more sent */
    f.wire_result = QS_EIO;
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    fake_mark(&f);
    assert_int_equal(qs_panel_invert(&p, false), QS_EIO);
    assert_int_equal(last_done_err, QS_EIO);
    assert_int_equal(f.calls[K_WRITE], 0);
    assert_int_equal(qs_panel_invert(&p, false), QS_OK); /* reported once */
    f.wire_result = QS_OK;
    /* fill waits for a transfer that may own its scratch; the wait's error stops it */
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    fake_mark(&f);
    fail_nth(&f, K_FLUSH, 1, QS_EIO);
    qs_panel_rect r = {0, 0, 2, 2};
    uint8_t s[8];
    assert_int_equal(qs_panel_fill(&p, &r, 1, 2, 3, s, sizeof s), QS_EIO);
    assert_int_equal(f.calls[K_WRITE], 0);
    /* init waits too */
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    fake_mark(&f);
    fail_nth(&f, K_FLUSH, 1, QS_ERANGE);
    assert_int_equal(qs_panel_init(&p), QS_ERANGE);
    assert_false(p.ready);
    assert_int_equal(f.calls[K_WRITE], 0);
    assert_false(f.level[QS_GPIO_BACKLIGHT]);
    assert_int_equal(qs_panel_init(&p), QS_OK);

    /* a HAL whose flush returns before the completion: QS_EPROTO (or flush's own error), and
     * the panel is usable again */
    ready_panel(&p, &f, "st7789:240x320", A_LOST);
    done_calls = 0;
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    assert_int_equal(qs_panel_wait(&p), QS_EPROTO);
    assert_false(p.busy);
    assert_int_equal(qs_panel_wait(&p), QS_OK);
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    fail_nth(&f, K_FLUSH, f.calls[K_FLUSH] + 1, QS_EIO);
    assert_int_equal(qs_panel_wait(&p), QS_EIO);
    assert_int_equal(done_calls, 0);
    /* a HAL that loses its flush while a transfer is in flight: QS_EPROTO, not a hang */
    ready_panel(&p, &f, "st7789:240x320", A_DEFERRED);
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    f.spi.flush = NULL;
    assert_int_equal(qs_panel_wait(&p), QS_EPROTO);
    assert_false(p.busy);
    f.spi.flush = f_flush;
    assert_int_equal(f_flush(&f), QS_OK); /* the transfer ends on the wire */
    assert_int_equal(done_calls, 1);
    /* flush fails but completes the transfer: its error */
    assert_int_equal(qs_panel_write_async(&p, 0, 0, &d, px, rec_done, NULL), QS_OK);
    fail_nth(&f, K_FLUSH, f.calls[K_FLUSH] + 1, QS_EIO);
    assert_int_equal(qs_panel_wait(&p), QS_EIO);
    assert_int_equal(done_calls, 2);
    assert_false(p.busy);
}

/* ---- shutdown: the backlight's error counts only if the rest worked ---------------------------- */
static void test_shutdown(void **state)
{
    (void)state;
    fake f;
    qs_panel p;
    /* no backlight line: fine */
    ready_panel(&p, &f, "gc9a01:240x240", A_DEFERRED);
    f.absent = 1u << QS_GPIO_BACKLIGHT;
    assert_int_equal(qs_panel_shutdown(&p), QS_OK);
    assert_true(p.asleep && !p.display_on);
    /* the backlight line fails: DISPOFF and SLPIN go out, then its error */
    ready_panel(&p, &f, "gc9a01:240x240", A_DEFERRED);
    fail_nth(&f, K_SET, 1, QS_ERANGE);
    f.absent = 0;
    assert_int_equal(qs_panel_backlight(&p, true), QS_ERANGE);
    fake_mark(&f);
    fail_nth(&f, K_SET, 1, QS_ERANGE);
    assert_int_equal(qs_panel_shutdown(&p), QS_ERANGE);
    assert_int_equal(count_cmd(&f, QS_DCS_DISPOFF), 1);
    assert_int_equal(count_cmd(&f, QS_DCS_SLPIN), 1);
    /* DISPOFF fails: its error, and no SLPIN */
    fake_mark(&f);
    fail_nth(&f, K_WRITE, 1, QS_EIO);
    assert_int_equal(qs_panel_shutdown(&p), QS_EIO);
    assert_int_equal(count_cmd(&f, QS_DCS_SLPIN), 0);
}

/* ---- the test pattern's errors ------------------------------------------------------------------ */
static void test_pattern_errors(void **state)
{
    (void)state;
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB565_BE, 16, 16, 0, 16, 0), QS_OK);
    qs_fb bad = fb;
    assert_int_equal(qs_panel_pattern(NULL, 0), QS_EINVAL);
    bad.pixels = NULL;
    assert_int_equal(qs_panel_pattern(&bad, 0), QS_EINVAL);
    bad = fb, bad.band_rows = 0;
    assert_int_equal(qs_panel_pattern(&bad, 0), QS_EINVAL);
    bad = fb, bad.format = QS_FMT_COUNT;
    assert_int_equal(qs_panel_pattern(&bad, 0), QS_EINVAL);
    /* a band the rasterizer refuses (its rows beyond the frame): the ramp is written, the
     * triangles refused with qs_draw_tri's error */
    bad = fb, bad.band_y0 = 10, bad.band_rows = 10;
    memset(px, 0, 32);
    assert_int_equal(qs_panel_pattern(&bad, 0), QS_EINVAL);
    uint8_t want[2]; /* pixel (3, 10) of the ramp: r = x, g = y, b = x + y */
    assert_int_equal(qs_fb_pack_rgb888(QS_FMT_RGB565_BE, 3, 10, 13, want), 2);
    assert_memory_equal(px + 2 * 3, want, 2);
    assert_int_equal(qs_panel_pattern(&fb, 1), QS_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setup_validation), cmocka_unit_test(test_not_ready),
        cmocka_unit_test(test_init_fault_sweep), cmocka_unit_test(test_init_tables),
        cmocka_unit_test(test_op_fault_sweep),   cmocka_unit_test(test_window_cache),
        cmocka_unit_test(test_draw_arguments),   cmocka_unit_test(test_stream_errors),
        cmocka_unit_test(test_async_paths),      cmocka_unit_test(test_shutdown),
        cmocka_unit_test(test_pattern_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
