/* SPDX-License-Identifier: MIT */
/* hal/sim: the virtual SPI/GPIO/time bus, the tap and the dump sink (qshade_hal_sim.h). */
#include "qshade_hal_sim.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

static uint32_t eff_hz(uint32_t hz) { return hz ? hz : 1000000u; }
static uint32_t ns_per_byte(uint32_t hz) { return (uint32_t)((8000000000ull + eff_hz(hz) / 2u) / eff_hz(hz)); }
static uint64_t wire_ns(uint32_t hz, size_t n) { return ((uint64_t)n * 8000000000ull) / eff_hz(hz); }

/* ---- tee -------------------------------------------------------------------------------------- */
static void tee_bytes(void *u, bool dc, const uint8_t *b, size_t n, uint64_t t, uint32_t npb)
{
    qs_sim_tee *te = u;
    if (te->a.bytes) te->a.bytes(te->a.user, dc, b, n, t, npb);
    if (te->b.bytes) te->b.bytes(te->b.user, dc, b, n, t, npb);
}
static void tee_gpio(void *u, qs_gpio_line line, bool level, uint64_t t)
{
    qs_sim_tee *te = u;
    if (te->a.gpio) te->a.gpio(te->a.user, line, level, t);
    if (te->b.gpio) te->b.gpio(te->b.user, line, level, t);
}
void qs_sim_tee_init(qs_sim_tee *t, const qs_sim_sink *a, const qs_sim_sink *b)
{
    memset(t, 0, sizeof *t);
    if (a) t->a = *a;
    if (b) t->b = *b;
    t->out.user = t;
    t->out.bytes = tee_bytes;
    t->out.gpio = tee_gpio;
}

/* ---- the virtual bus ---------------------------------------------------------------------- */
static void deliver(qs_sim_hal *h, bool dc, const uint8_t *b, size_t n, uint64_t t)
{
    if (h->sink.bytes) h->sink.bytes(h->sink.user, dc, b, n, t, ns_per_byte(h->hz));
}

/* finish the transfer in flight: its bytes are read from the caller's buffer now */
static void complete(qs_sim_hal *h)
{
    if (!h->in_flight) return;
    uint64_t start = h->fl_end_ns - wire_ns(h->hz, h->fl_len);
    h->in_flight = false;
    deliver(h, h->level[QS_GPIO_DC], h->fl_buf, h->fl_len, start);
    if (h->now_ns < h->fl_end_ns) h->now_ns = h->fl_end_ns;
    qs_spi_done_fn done = h->fl_done;
    h->fl_done = NULL;
    if (done) done(h->fl_user, QS_OK);
}

void qs_sim_hal_settle(qs_sim_hal *h) { complete(h); }

static void busy_check(qs_sim_hal *h, uint32_t what)
{
    if (h->in_flight) {
        h->misuse |= what;
        complete(h);
    }
}

static qs_err count_write(qs_sim_hal *h, const uint8_t *buf, size_t len)
{
    if (!buf || len == 0) {
        h->misuse |= QS_SIM_MISUSE_EMPTY;
        return QS_EINVAL;
    }
    h->writes++;
    if (h->fail_write_at && h->writes == h->fail_write_at) return QS_EIO;
    h->bytes += len;
    h->chunks += h->chunk_bytes ? (len + h->chunk_bytes - 1) / h->chunk_bytes : 1;
    h->wire_ns += wire_ns(h->hz, len);
    return QS_OK;
}

static qs_err sim_write(void *ctx, const uint8_t *buf, size_t len)
{
    qs_sim_hal *h = ctx;
    busy_check(h, QS_SIM_MISUSE_OVERLAP);
    qs_err e = count_write(h, buf, len);
    if (e != QS_OK) return e;
    deliver(h, h->level[QS_GPIO_DC], buf, len, h->now_ns);
    h->now_ns += wire_ns(h->hz, len);
    return QS_OK;
}

static qs_err sim_write_async(void *ctx, const uint8_t *buf, size_t len, qs_spi_done_fn done, void *user)
{
    qs_sim_hal *h = ctx;
    if (h->async == QS_SIM_ASYNC_OFF) return QS_ENOTSUP;
    busy_check(h, QS_SIM_MISUSE_OVERLAP);
    qs_err e = count_write(h, buf, len);
    if (e != QS_OK) return e;
    h->async_writes++;
    h->in_flight = true;
    h->fl_buf = buf, h->fl_len = len, h->fl_done = done, h->fl_user = user;
    h->fl_end_ns = h->now_ns + wire_ns(h->hz, len);
    if (h->async == QS_SIM_ASYNC_IMMEDIATE) complete(h);
    return QS_OK;
}

static qs_err sim_flush(void *ctx)
{
    complete(ctx);
    return QS_OK;
}

static qs_err sim_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    qs_sim_hal *h = ctx;
    if (mode > 3) return QS_ERANGE;
    busy_check(h, QS_SIM_MISUSE_OVERLAP);
    if (hz) h->hz = hz;
    h->mode = mode;
    return QS_OK;
}

static qs_err sim_gpio_set(void *ctx, qs_gpio_line line, bool level)
{
    qs_sim_hal *h = ctx;
    if ((unsigned)line >= QS_GPIO_COUNT) return QS_EINVAL;
    if (!(h->lines & (1u << line)) || line == QS_GPIO_TE) return QS_ENOTSUP;
    busy_check(h, QS_SIM_MISUSE_GPIO_BUSY);
    h->gpio_sets++;
    h->level[line] = level;
    if (h->sink.gpio) h->sink.gpio(h->sink.user, line, level, h->now_ns);
    return QS_OK;
}

static qs_err sim_gpio_get(void *ctx, qs_gpio_line line, bool *level)
{
    qs_sim_hal *h = ctx;
    if ((unsigned)line >= QS_GPIO_COUNT || !level) return QS_EINVAL;
    if (!(h->lines & (1u << line))) return QS_ENOTSUP;
    *level = h->level[line];
    return QS_OK;
}

static void advance(qs_sim_hal *h, uint64_t ns)
{
    h->now_ns += ns;
    if (h->in_flight && h->now_ns >= h->fl_end_ns) complete(h);
}

static void sim_delay_us(void *ctx, uint32_t us)
{
    qs_sim_hal *h = ctx;
    h->delay_ns += (uint64_t)us * 1000u;
    advance(h, (uint64_t)us * 1000u);
}

static uint64_t sim_now_us(void *ctx)
{
    qs_sim_hal *h = ctx;
    advance(h, 0);
    return h->now_ns / 1000u;
}

void qs_sim_hal_init(qs_sim_hal *h, const qs_sim_sink *sink, uint32_t lines, uint32_t hz)
{
    memset(h, 0, sizeof *h);
    if (sink) h->sink = *sink;
    h->lines = lines;
    h->hz = hz;
    h->spi.ctx = h;
    h->spi.write = sim_write;
    h->spi.configure = sim_configure;
    h->gpio.ctx = h;
    h->gpio.set = sim_gpio_set;
    h->gpio.get = sim_gpio_get;
    h->time.ctx = h;
    h->time.delay_us = sim_delay_us;
    h->time.now_us = sim_now_us;
}

void qs_sim_hal_set_async(qs_sim_hal *h, qs_sim_async mode)
{
    complete(h);
    h->async = mode;
    h->spi.write_async = mode == QS_SIM_ASYNC_OFF ? NULL : sim_write_async;
    h->spi.flush = mode == QS_SIM_ASYNC_OFF ? NULL : sim_flush;
}

/* ---- tap ------------------------------------------------------------------------------------ */
static uint64_t tap_now_ns(const qs_sim_tap *t)
{
    return t->in_time && t->in_time->now_us ? t->in_time->now_us(t->in_time->ctx) * 1000u : 0;
}

static qs_err tap_write(void *ctx, const uint8_t *buf, size_t len)
{
    qs_sim_tap *t = ctx;
    uint64_t now = tap_now_ns(t);
    qs_err e = t->in_spi->write(t->in_spi->ctx, buf, len);
    if (e == QS_OK && len && t->sink.bytes) t->sink.bytes(t->sink.user, t->dc, buf, len, now, ns_per_byte(t->hz));
    return e;
}

static qs_err tap_write_async(void *ctx, const uint8_t *buf, size_t len, qs_spi_done_fn done, void *user)
{
    qs_sim_tap *t = ctx;
    uint64_t now = tap_now_ns(t);
    /* reported before it starts: the buffer is intact now */
    if (len && t->sink.bytes) t->sink.bytes(t->sink.user, t->dc, buf, len, now, ns_per_byte(t->hz));
    return t->in_spi->write_async(t->in_spi->ctx, buf, len, done, user);
}

static qs_err tap_flush(void *ctx)
{
    qs_sim_tap *t = ctx;
    return t->in_spi->flush(t->in_spi->ctx);
}

static qs_err tap_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    qs_sim_tap *t = ctx;
    qs_err e = t->in_spi->configure ? t->in_spi->configure(t->in_spi->ctx, hz, mode) : QS_OK;
    if (e == QS_OK && hz) t->hz = hz;
    return e;
}

static qs_err tap_set(void *ctx, qs_gpio_line line, bool level)
{
    qs_sim_tap *t = ctx;
    qs_err e = t->in_gpio->set(t->in_gpio->ctx, line, level);
    if (e == QS_OK) {
        if (line == QS_GPIO_DC) t->dc = level;
        if (t->sink.gpio) t->sink.gpio(t->sink.user, line, level, tap_now_ns(t));
    }
    return e;
}

static qs_err tap_get(void *ctx, qs_gpio_line line, bool *level)
{
    qs_sim_tap *t = ctx;
    return t->in_gpio->get ? t->in_gpio->get(t->in_gpio->ctx, line, level) : QS_ENOTSUP;
}

void qs_sim_tap_init(qs_sim_tap *t, const qs_hal_spi *in_spi, const qs_hal_gpio *in_gpio,
                     const qs_hal_time *in_time, const qs_sim_sink *sink, uint32_t hz)
{
    memset(t, 0, sizeof *t);
    t->in_spi = in_spi, t->in_gpio = in_gpio, t->in_time = in_time;
    if (sink) t->sink = *sink;
    t->hz = hz;
    t->spi.ctx = t;
    t->spi.write = tap_write;
    t->spi.write_async = in_spi->write_async && in_spi->flush ? tap_write_async : NULL;
    t->spi.flush = in_spi->write_async && in_spi->flush ? tap_flush : NULL;
    t->spi.configure = tap_configure;
    t->gpio.ctx = t;
    t->gpio.set = tap_set;
    t->gpio.get = tap_get;
    t->time = *in_time;
}

/* ---- dump ------------------------------------------------------------------------------------ */
static void put_le(uint8_t *p, uint64_t v, int n)
{
    for (int i = 0; i < n; i++) p[i] = (uint8_t)(v >> (8 * i));
}

static void dump_bytes(void *u, bool dc, const uint8_t *b, size_t n, uint64_t t, uint32_t npb)
{
    qs_sim_dump *d = u;
    if (!d->file) return;
    FILE *f = d->file;
    if (!d->raw) {
        uint8_t hdr[18];
        hdr[0] = 'B', hdr[1] = dc ? 1 : 0;
        put_le(hdr + 2, t, 8);
        put_le(hdr + 10, npb, 4);
        put_le(hdr + 14, (uint64_t)n, 4);
        if (fwrite(hdr, 1, sizeof hdr, f) != sizeof hdr) d->failed = true;
    }
    if (fwrite(b, 1, n, f) != n) d->failed = true;
    d->bytes += n;
}

static void dump_gpio(void *u, qs_gpio_line line, bool level, uint64_t t)
{
    qs_sim_dump *d = u;
    if (!d->file || d->raw) return;
    uint8_t rec[11];
    rec[0] = 'G', rec[1] = (uint8_t)line, rec[2] = level ? 1 : 0;
    put_le(rec + 3, t, 8);
    if (fwrite(rec, 1, sizeof rec, d->file) != sizeof rec) d->failed = true;
}

int qs_sim_dump_open(qs_sim_dump *d, const char *path, bool raw, char *err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    FILE *f = fopen(path, "wb");
    if (!f) {
        if (err) snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    d->file = f;
    d->raw = raw;
    d->sink.user = d;
    d->sink.bytes = dump_bytes;
    d->sink.gpio = dump_gpio;
    if (!raw && fwrite("QSPD\1", 1, 5, f) != 5) d->failed = true;
    return 0;
}

int qs_sim_dump_close(qs_sim_dump *d)
{
    if (!d->file) return d->failed ? -1 : 0;
    if (fclose(d->file) != 0) d->failed = true;
    d->file = NULL;
    return d->failed ? -1 : 0;
}
