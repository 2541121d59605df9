/* SPDX-License-Identifier: MIT */
/* firmware/panel: the MIPI-DCS panel driver shared by ST7789, ILI9341 and GC9A01, module
 * presets, and band streaming (qshade/panel.h). */
#include "qshade/panel.h"
#include "qshade/config.h"

/* ---- module presets -------------------------------------------------------------------- */
#if QS_CFG_PANEL_ST7789
#define DRV_ST7789 (&qs_panel_st7789)
#else
#define DRV_ST7789 ((const qs_panel_driver *)0)
#endif
#if QS_CFG_PANEL_ILI9341
#define DRV_ILI9341 (&qs_panel_ili9341)
#else
#define DRV_ILI9341 ((const qs_panel_driver *)0)
#endif
#if QS_CFG_PANEL_GC9A01
#define DRV_GC9A01 (&qs_panel_gc9a01)
#else
#define DRV_GC9A01 ((const qs_panel_driver *)0)
#endif

/* drv, width, height, x_offset, y_offset, mirror_x, mirror_y, bgr, invert, spi_mode */
const qs_panel_module_entry qs_panel_modules[QS_PANEL_MODULE_COUNT] = {
    {"st7789:240x320", {DRV_ST7789, 240, 320, 0, 0, false, false, false, true, 0}},
    {"st7789:240x240", {DRV_ST7789, 240, 240, 0, 0, false, false, false, true, 3}}, /* CS-less: mode 3 */
    {"st7789:135x240", {DRV_ST7789, 135, 240, 52, 40, false, false, false, true, 0}},
    {"st7789:172x320", {DRV_ST7789, 172, 320, 34, 0, false, false, false, true, 0}},
    {"ili9341:240x320", {DRV_ILI9341, 240, 320, 0, 0, true, false, true, false, 0}},
    {"gc9a01:240x240", {DRV_GC9A01, 240, 240, 0, 0, false, false, true, true, 0}},
};

const qs_panel_module *qs_panel_module_find(const char *name)
{
    if (!name) return (const qs_panel_module *)0;
    for (int i = 0; i < QS_PANEL_MODULE_COUNT; i++) {
        const char *a = qs_panel_modules[i].name, *b = name;
        while (*a && *a == *b) a++, b++;
        if (*a == 0 && *b == 0) return qs_panel_modules[i].m.drv ? &qs_panel_modules[i].m : (const qs_panel_module *)0;
    }
    return (const qs_panel_module *)0;
}

/* ---- low level: DC, SPI, delays ------------------------------------------------------------ */
static void delay_ms(qs_panel *p, uint32_t ms)
{
    if (ms) p->time->delay_us(p->time->ctx, ms * 1000u);
}

static qs_err set_dc(qs_panel *p, bool level)
{
    uint8_t l = level ? 1u : 0u;
    if (p->dc == l) return QS_OK;
    qs_err e = p->gpio->set(p->gpio->ctx, QS_GPIO_DC, level);
    if (e != QS_OK) {
        p->dc = 0xFFu;
        return e;
    }
    p->dc = l;
    return QS_OK;
}

static qs_err spi_write(qs_panel *p, const uint8_t *b, size_t n)
{
    p->stats.bytes += (uint32_t)n;
    p->stats.writes++;
    return p->spi->write(p->spi->ctx, b, n);
}

/* async completion: may run in an ISR, touches only busy / async_err */
static void on_done(void *user, qs_err result)
{
    qs_panel *p = (qs_panel *)user;
    p->async_err = result;
    p->busy = false;
    if (p->user_done) {
        qs_spi_done_fn f = p->user_done;
        p->user_done = (qs_spi_done_fn)0;
        f(p->user_done_arg, result);
    }
}

qs_err qs_panel_wait(qs_panel *p)
{
    if (!p || !p->spi) return QS_EINVAL;
    if (!p->busy) return QS_OK;
    qs_err e = p->spi->flush ? p->spi->flush(p->spi->ctx) : QS_EPROTO;
    if (p->busy) {
        /* the HAL's flush returned before its completion callback: a HAL bug */
        p->busy = false;
        return e != QS_OK ? e : QS_EPROTO;
    }
    return e != QS_OK ? e : p->async_err;
}

/* start an async transfer of b (on_done clears busy); QS_OK once it is in flight */
static qs_err spi_write_async(qs_panel *p, const uint8_t *b, size_t n)
{
    p->stats.bytes += (uint32_t)n;
    p->stats.writes++;
    p->async_err = QS_OK;
    p->busy = true;
    qs_err e = p->spi->write_async(p->spi->ctx, b, n, on_done, p);
    if (e != QS_OK) p->busy = false; /* not started: done will not be called */
    return e;
}

static qs_err cmd(qs_panel *p, uint8_t c, const uint8_t *param, size_t n)
{
    qs_err e = qs_panel_wait(p);
    if (e == QS_OK) e = set_dc(p, false);
    if (e == QS_OK) {
        p->stats.commands++;
        e = spi_write(p, &c, 1);
    }
    if (e == QS_OK && n) e = set_dc(p, true);
    if (e == QS_OK && n) e = spi_write(p, param, n);
    return e;
}

static qs_err cmd1(qs_panel *p, uint8_t c, uint8_t v) { return cmd(p, c, &v, 1); }

/* ---- geometry -------------------------------------------------------------------------------- */
/* MADCTL per rotation for a glass that shows GRAM unmirrored (R degrees clockwise) */
static const uint8_t rot_madctl[4] = {
    0u, QS_MADCTL_MX | QS_MADCTL_MV, QS_MADCTL_MX | QS_MADCTL_MY, QS_MADCTL_MY | QS_MADCTL_MV};

static void geometry(qs_panel *p, qs_panel_rotation r)
{
    const qs_panel_module *m = &p->module;
    uint8_t mad = rot_madctl[r];
    if (m->mirror_x) mad ^= QS_MADCTL_MX;
    if (m->mirror_y) mad ^= QS_MADCTL_MY;
    if (m->bgr) mad |= QS_MADCTL_BGR;
    /* GRAM start (in address units) of the visible physical columns / rows */
    uint16_t xs = (mad & QS_MADCTL_MX) ? (uint16_t)(p->drv->gram_w_px - m->x_offset_px - m->width_px)
                                       : m->x_offset_px;
    uint16_t ys = (mad & QS_MADCTL_MY) ? (uint16_t)(p->drv->gram_h_px - m->y_offset_px - m->height_px)
                                       : m->y_offset_px;
    if (mad & QS_MADCTL_MV) { /* CASET walks physical rows, RASET physical columns */
        p->col0 = ys, p->row0 = xs;
        p->width_px = m->height_px, p->height_px = m->width_px;
    } else {
        p->col0 = xs, p->row0 = ys;
        p->width_px = m->width_px, p->height_px = m->height_px;
    }
    p->madctl = mad;
    p->rotation = r;
    p->win_valid = false;
}

qs_err qs_panel_setup(qs_panel *p, const qs_panel_config *cfg, const qs_hal_spi *spi,
                      const qs_hal_gpio *gpio, const qs_hal_time *time)
{
    if (!p || !cfg || !spi || !gpio || !time || !spi->write || !gpio->set || !time->delay_us ||
        !cfg->module.drv || !cfg->module.drv->api)
        return QS_EINVAL;
    const qs_panel_module *m = &cfg->module;
    const qs_panel_driver *d = m->drv;
    if ((unsigned)cfg->rotation > 3u || m->width_px == 0 || m->height_px == 0 ||
        (uint32_t)m->x_offset_px + m->width_px > d->gram_w_px ||
        (uint32_t)m->y_offset_px + m->height_px > d->gram_h_px || m->spi_mode > 3u)
        return QS_ERANGE;
    p->drv = d;
    /* field by field: a struct copy may become a memcpy call */
    p->module.drv = d;
    p->module.width_px = m->width_px, p->module.height_px = m->height_px;
    p->module.x_offset_px = m->x_offset_px, p->module.y_offset_px = m->y_offset_px;
    p->module.mirror_x = m->mirror_x, p->module.mirror_y = m->mirror_y;
    p->module.bgr = m->bgr, p->module.invert = m->invert, p->module.spi_mode = m->spi_mode;
    p->spi = spi, p->gpio = gpio, p->time = time;
    p->dc = 0xFFu;
    p->ready = false, p->display_on = false, p->asleep = true, p->inverted = false;
    p->busy = false, p->async_err = QS_OK;
    p->user_done = (qs_spi_done_fn)0, p->user_done_arg = (void *)0;
    p->stats.bytes = p->stats.writes = p->stats.commands = p->stats.bands = 0;
    p->win[0] = p->win[1] = p->win[2] = p->win[3] = 0;
    p->spi_hz_cfg = cfg->spi_hz;
    geometry(p, cfg->rotation);
    return QS_OK;
}

/* ---- the MIPI-DCS implementation (qs_panel_dcs_api) ------------------------------------------ */
static qs_err dcs_set_window(qs_panel *p, uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1)
{
    qs_err e = QS_OK;
    if (!p->win_valid || p->win[0] != x0 || p->win[2] != x1) {
        uint16_t c0 = (uint16_t)(p->col0 + x0), c1 = (uint16_t)(p->col0 + x1);
        uint8_t b[4] = {(uint8_t)(c0 >> 8), (uint8_t)c0, (uint8_t)(c1 >> 8), (uint8_t)c1};
        p->win_valid = false;
        e = cmd(p, QS_DCS_CASET, b, 4);
    }
    if (e == QS_OK && (!p->win_valid || p->win[1] != y0 || p->win[3] != y1)) {
        uint16_t r0 = (uint16_t)(p->row0 + y0), r1 = (uint16_t)(p->row0 + y1);
        uint8_t b[4] = {(uint8_t)(r0 >> 8), (uint8_t)r0, (uint8_t)(r1 >> 8), (uint8_t)r1};
        p->win_valid = false;
        e = cmd(p, QS_DCS_RASET, b, 4);
    }
    if (e != QS_OK) {
        p->win_valid = false;
        return e;
    }
    p->win[0] = x0, p->win[1] = y0, p->win[2] = x1, p->win[3] = y1;
    p->win_valid = true;
    e = cmd(p, QS_DCS_RAMWR, (const uint8_t *)0, 0);
    if (e == QS_OK) e = set_dc(p, true);
    return e;
}

static qs_err dcs_set_rotation(qs_panel *p, qs_panel_rotation r)
{
    const qs_panel_rotation r0 = p->rotation;
    geometry(p, r);
    qs_err e = cmd1(p, QS_DCS_MADCTL, p->madctl);
    if (e != QS_OK) geometry(p, r0); /* the controller kept (or lost) the old MADCTL: keep ours */
    return e;
}

static qs_err dcs_display(qs_panel *p, bool on)
{
    qs_err e = cmd(p, on ? QS_DCS_DISPON : QS_DCS_DISPOFF, (const uint8_t *)0, 0);
    if (e == QS_OK) {
        p->display_on = on;
        if (on) delay_ms(p, p->drv->dispon_wait_ms);
    }
    return e;
}

static qs_err dcs_sleep(qs_panel *p, bool on)
{
    qs_err e = cmd(p, on ? QS_DCS_SLPIN : QS_DCS_SLPOUT, (const uint8_t *)0, 0);
    if (e == QS_OK) {
        p->asleep = on;
        delay_ms(p, QS_PANEL_SLEEP_WAIT_MS);
    }
    return e;
}

static qs_err dcs_invert(qs_panel *p, bool on)
{
    qs_err e = cmd(p, on ? QS_DCS_INVON : QS_DCS_INVOFF, (const uint8_t *)0, 0);
    if (e == QS_OK) p->inverted = on;
    return e;
}

/* Send an init table: entries cmd, n, delay_ms, params. QS_EINVAL for a malformed table. */
static qs_err send_table(qs_panel *p, const uint8_t *t, uint32_t len)
{
    uint32_t i = 0;
    while (i < len) {
        if (len - i < 3u || t[i + 1] > 16u || len - i - 3u < t[i + 1]) return QS_EINVAL;
        uint8_t c = t[i], n = t[i + 1], ms = t[i + 2];
        qs_err e = cmd(p, c, t + i + 3, n);
        if (e != QS_OK) return e;
        if (c == QS_DCS_SLPOUT) p->asleep = false;
        delay_ms(p, ms);
        i += 3u + n;
    }
    return QS_OK;
}

static qs_err dcs_init(qs_panel *p)
{
    qs_err e = QS_OK;
    if (p->spi->configure && (p->spi_hz_cfg || p->module.spi_mode))
        e = p->spi->configure(p->spi->ctx, p->spi_hz_cfg, p->module.spi_mode);
    if (e != QS_OK) return e;
    (void)p->gpio->set(p->gpio->ctx, QS_GPIO_BACKLIGHT, false); /* QS_ENOTSUP: no backlight line */
    e = p->gpio->set(p->gpio->ctx, QS_GPIO_CS, false);
    if (e != QS_OK && e != QS_ENOTSUP) return e;
    e = set_dc(p, false);
    if (e != QS_OK) return e;
    /* hardware reset, else software reset */
    e = p->gpio->set(p->gpio->ctx, QS_GPIO_RESET, true);
    if (e == QS_OK) {
        p->time->delay_us(p->time->ctx, 1000u);
        e = p->gpio->set(p->gpio->ctx, QS_GPIO_RESET, false);
        if (e == QS_OK) p->time->delay_us(p->time->ctx, QS_PANEL_RESET_LOW_US);
        qs_err e2 = p->gpio->set(p->gpio->ctx, QS_GPIO_RESET, true); /* never leave it in reset */
        if (e == QS_OK) e = e2;
        if (e != QS_OK) return e;
        delay_ms(p, QS_PANEL_RESET_WAIT_MS);
    } else if (e == QS_ENOTSUP) {
        delay_ms(p, QS_PANEL_RESET_WAIT_MS); /* the power-on reset may have just ended */
        e = cmd(p, QS_DCS_SWRESET, (const uint8_t *)0, 0);
        if (e != QS_OK) return e;
        delay_ms(p, QS_PANEL_RESET_WAIT_MS);
    } else {
        return e;
    }
    p->asleep = true, p->display_on = false, p->inverted = false, p->win_valid = false;
    e = send_table(p, p->drv->init_seq, p->drv->init_len);
    if (e == QS_OK && p->asleep) e = dcs_sleep(p, false); /* a table without SLPOUT */
    if (e == QS_OK) e = cmd1(p, QS_DCS_COLMOD, QS_COLMOD_RGB565);
    if (e == QS_OK) e = cmd1(p, QS_DCS_MADCTL, p->madctl);
    if (e == QS_OK) e = dcs_invert(p, p->module.invert);
    if (e == QS_OK) e = cmd(p, QS_DCS_NORON, (const uint8_t *)0, 0);
    if (e == QS_OK) e = dcs_display(p, true);
    return e;
}

const qs_panel_api qs_panel_dcs_api = {dcs_init, dcs_set_window, dcs_set_rotation, dcs_display,
                                       dcs_sleep, dcs_invert};

/* ---- public calls ---------------------------------------------------------------------------- */
static qs_err check_ready(const qs_panel *p)
{
    if (!p || !p->drv || !p->spi) return QS_EINVAL;
    return p->ready ? QS_OK : QS_EPROTO;
}

qs_err qs_panel_init(qs_panel *p)
{
    if (!p || !p->drv || !p->spi || !p->gpio || !p->time) return QS_EINVAL;
    qs_err e = qs_panel_wait(p);
    p->ready = false;
    if (e == QS_OK) e = p->drv->api->init(p);
    if (e != QS_OK) {
        (void)p->gpio->set(p->gpio->ctx, QS_GPIO_BACKLIGHT, false);
        return e;
    }
    p->ready = true;
    return QS_OK;
}

qs_err qs_panel_set_rotation(qs_panel *p, qs_panel_rotation r)
{
    qs_err e = check_ready(p);
    if (e != QS_OK) return e;
    if ((unsigned)r > 3u) return QS_ERANGE;
    return p->drv->api->set_rotation(p, r);
}

qs_err qs_panel_display(qs_panel *p, bool on)
{
    qs_err e = check_ready(p);
    return e != QS_OK ? e : p->drv->api->display(p, on);
}

qs_err qs_panel_sleep(qs_panel *p, bool on)
{
    qs_err e = check_ready(p);
    return e != QS_OK ? e : p->drv->api->sleep(p, on);
}

qs_err qs_panel_invert(qs_panel *p, bool on)
{
    qs_err e = check_ready(p);
    return e != QS_OK ? e : p->drv->api->invert(p, on);
}

qs_err qs_panel_backlight(qs_panel *p, bool on)
{
    if (!p || !p->gpio) return QS_EINVAL;
    return p->gpio->set(p->gpio->ctx, QS_GPIO_BACKLIGHT, on);
}

qs_err qs_panel_shutdown(qs_panel *p)
{
    qs_err e = check_ready(p);
    if (e != QS_OK) return e;
    qs_err eb = p->gpio->set(p->gpio->ctx, QS_GPIO_BACKLIGHT, false);
    e = p->drv->api->display(p, false);
    if (e == QS_OK) e = p->drv->api->sleep(p, true);
    if (e == QS_OK && eb != QS_OK && eb != QS_ENOTSUP) e = eb;
    return e;
}

static qs_err check_rect(const qs_panel *p, uint32_t x, uint32_t y, uint32_t w, uint32_t h)
{
    if (w == 0 || h == 0 || x + w > p->width_px || y + h > p->height_px) return QS_ERANGE;
    return QS_OK;
}

/* validate a descriptor; *pitch gets the row pitch in bytes */
static qs_err check_desc(const qs_panel *p, uint16_t x, uint16_t y, const qs_panel_buf_desc *d,
                         const uint8_t *buf, uint32_t *pitch)
{
    if (!d || !buf) return QS_EINVAL;
    qs_err e = check_rect(p, x, y, d->width_px, d->height_px);
    if (e != QS_OK) return e;
    uint32_t row = (uint32_t)d->width_px * 2u;
    *pitch = d->pitch_bytes ? d->pitch_bytes : row;
    if (*pitch < row) return QS_EINVAL;
    if ((uint64_t)*pitch * (d->height_px - 1u) + row > d->buf_size_bytes) return QS_ENOSPC;
    return QS_OK;
}

qs_err qs_panel_write(qs_panel *p, uint16_t x, uint16_t y, const qs_panel_buf_desc *d,
                      const uint8_t *buf)
{
    qs_err e = check_ready(p);
    uint32_t pitch = 0;
    if (e == QS_OK) e = check_desc(p, x, y, d, buf, &pitch);
    if (e == QS_OK)
        e = p->drv->api->set_window(p, x, y, (uint16_t)(x + d->width_px - 1u),
                                    (uint16_t)(y + d->height_px - 1u));
    if (e != QS_OK) return e;
    uint32_t row = (uint32_t)d->width_px * 2u;
    if (pitch == row) return spi_write(p, buf, (size_t)row * d->height_px);
    for (uint32_t j = 0; j < d->height_px && e == QS_OK; j++)
        e = spi_write(p, buf + (size_t)j * pitch, row);
    return e;
}

qs_err qs_panel_write_async(qs_panel *p, uint16_t x, uint16_t y, const qs_panel_buf_desc *d,
                            const uint8_t *buf, qs_spi_done_fn done, void *user)
{
    qs_err e = check_ready(p);
    uint32_t pitch = 0;
    if (e == QS_OK) e = check_desc(p, x, y, d, buf, &pitch);
    if (e == QS_OK && (pitch != (uint32_t)d->width_px * 2u || !done)) e = QS_EINVAL;
    if (e == QS_OK)
        e = p->drv->api->set_window(p, x, y, (uint16_t)(x + d->width_px - 1u),
                                    (uint16_t)(y + d->height_px - 1u));
    if (e != QS_OK) return e;
    size_t n = (size_t)pitch * d->height_px;
#if QS_CFG_PANEL_ASYNC
    if (p->spi->write_async && p->spi->flush) {
        p->user_done = done, p->user_done_arg = user;
        e = spi_write_async(p, buf, n);
        if (e != QS_OK) p->user_done = (qs_spi_done_fn)0;
        return e;
    }
#endif
    e = spi_write(p, buf, n);
    if (e == QS_OK) done(user, QS_OK);
    return e;
}

QS_NO_LIBC_IDIOMS
qs_err qs_panel_fill(qs_panel *p, const qs_panel_rect *r, uint8_t red, uint8_t green,
                     uint8_t blue, uint8_t *scratch, size_t scratch_bytes)
{
    qs_err e = check_ready(p);
    if (e != QS_OK) return e;
    if (!r || !scratch || scratch_bytes < 2u) return QS_EINVAL;
    e = check_rect(p, r->x, r->y, r->w, r->h);
    if (e != QS_OK) return e;
    e = qs_panel_wait(p); /* scratch may be a buffer still in flight */
    if (e != QS_OK) return e;
    uint32_t v = ((uint32_t)(red >> 3) << 11) | ((uint32_t)(green >> 2) << 5) | (uint32_t)(blue >> 3);
    size_t n = scratch_bytes & ~(size_t)1u;
    for (size_t i = 0; i < n; i += 2) {
        scratch[i] = (uint8_t)(v >> 8);
        scratch[i + 1] = (uint8_t)v;
    }
    e = p->drv->api->set_window(p, r->x, r->y, (uint16_t)(r->x + r->w - 1u), (uint16_t)(r->y + r->h - 1u));
    uint64_t left = (uint64_t)r->w * r->h * 2u;
    while (e == QS_OK && left) {
        size_t k = left < n ? (size_t)left : n;
        e = spi_write(p, scratch, k);
        left -= k;
    }
    return e;
}

/* move row j's columns [x, x + w) of a band of frame_w-wide rows to packed rows of w */
QS_NO_LIBC_IDIOMS
static void compact(uint8_t *buf, uint32_t frame_w, uint32_t x, uint32_t w, uint32_t rows)
{
    for (uint32_t j = 0; j < rows; j++) {
        const uint8_t *s = buf + ((size_t)j * frame_w + x) * 2u;
        uint8_t *d = buf + (size_t)j * w * 2u; /* d <= s: a forward copy is safe */
        for (uint32_t i = 0; i < w * 2u; i++) d[i] = s[i];
    }
}

qs_err qs_panel_stream(qs_panel *p, const qs_panel_rect *area, const qs_panel_bands *bands,
                       qs_panel_band_fn render, void *user)
{
    qs_err e = check_ready(p);
    if (e != QS_OK) return e;
    if (!bands || !render || !bands->buf[0]) return QS_EINVAL;
    uint16_t ax = 0, ay = 0, aw = p->width_px, ah = p->height_px;
    if (area) ax = area->x, ay = area->y, aw = area->w, ah = area->h;
    e = check_rect(p, ax, ay, aw, ah);
    if (e != QS_OK) return e;
    if (bands->band_rows == 0 || (unsigned)bands->frame > 1u) return QS_ERANGE;
    bool whole = bands->frame == QS_PANEL_BANDS_PANEL;
    uint16_t fw = whole ? p->width_px : aw, fh = whole ? p->height_px : ah;
    uint16_t rows = bands->band_rows < ah ? bands->band_rows : ah;
    size_t need = QS_PANEL_BAND_BYTES(fw, rows);
    if (bands->buf_bytes < need) return QS_ENOSPC;
    bool dbl = false;
#if QS_CFG_PANEL_ASYNC
    dbl = bands->buf[1] && bands->buf[1] != bands->buf[0] && p->spi->write_async && p->spi->flush;
#endif
    e = p->drv->api->set_window(p, ax, ay, (uint16_t)(ax + aw - 1u), (uint16_t)(ay + ah - 1u));
    uint32_t k = 0;
    for (uint16_t y = 0; e == QS_OK && y < ah; y = (uint16_t)(y + rows), k++) {
        uint16_t n = (uint16_t)(ah - y < rows ? ah - y : rows);
        uint8_t *buf = bands->buf[dbl ? (k & 1u) : 0u];
        qs_fb fb;
        e = qs_fb_init(&fb, buf, need, QS_FMT_RGB565_BE, fw, fh, (uint16_t)(whole ? ay + y : y), n, 0);
        if (e != QS_OK) break;
        fb.dither = bands->dither;
        /* with two buffers, band k-1 is on the wire meanwhile (from the other buffer) */
        e = render(user, &fb);
        if (e != QS_OK) break;
        p->stats.bands++;
        if (whole && aw != fw) compact(buf, fw, ax, aw, n);
        size_t len = QS_PANEL_BAND_BYTES(aw, n);
        if (dbl) {
            e = qs_panel_wait(p); /* at most one transfer in flight */
            if (e == QS_OK) e = spi_write_async(p, buf, len);
        } else {
            e = spi_write(p, buf, len);
        }
    }
    qs_err ew = qs_panel_wait(p);
    return e != QS_OK ? e : ew;
}
