/* SPDX-License-Identifier: MIT */
/* kt_hal - qshade's hal/linux backends (spidev SPI, libgpiod GPIO, POSIX time) on a real
 * kernel: gpio-sim lines read back through sysfs while held, spidev transfers read back from
 * the qshade_vspi recorder, and the error paths (missing device, busy line, bad offset) leave
 * nothing behind. Runs inside the test VM. */
#define _GNU_SOURCE
#include "kt.h"

#include "qshade/hal.h"
#include "qshade_linux.h"

#include <gpiod.h>
#include <time.h>

static int L_DC, L_RESET, L_BL, L_CS, L_TE;

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

/* Is a line free (requestable by someone else)? Requests and releases it at once. */
static int line_free(int off)
{
    struct gpiod_chip *c = gpiod_chip_open_by_name(kt_env("KT_GPIOCHIP", "gpiochip0"));
    if (!c) return -1;
    struct gpiod_line *l = gpiod_chip_get_line(c, (unsigned)off);
    int ok = l && gpiod_line_request_input(l, "kt_probe") == 0;
    if (ok) gpiod_line_release(l);
    gpiod_chip_close(c);
    return ok;
}

static void test_gpio(void)
{
    const char *chip = kt_env("KT_GPIOCHIP", "gpiochip0");
    int lines[QS_GPIO_COUNT];
    lines[QS_GPIO_DC] = L_DC, lines[QS_GPIO_RESET] = L_RESET, lines[QS_GPIO_BACKLIGHT] = L_BL;
    lines[QS_GPIO_CS] = L_CS, lines[QS_GPIO_TE] = L_TE;
    char why[QS_LINUX_WHY_LEN];
    qs_linux_gpio g;
    qs_hal_gpio hg;

    /* pulls opposite to the documented initial levels: what shows is what the backend drives */
    kt_sim_pull(L_RESET, "pull-down"), kt_sim_pull(L_CS, "pull-down"), kt_sim_pull(L_BL, "pull-up");
    qs_err e = qs_linux_gpio_open(&g, chip, lines, &hg, why);
    if (!KT_CHECK(e == QS_OK, "hal-gpio-open: %s: %s", qs_err_name(e), why)) return;
    int r = kt_sim_value(L_RESET), c = kt_sim_value(L_CS), b = kt_sim_value(L_BL);
    KT_CHECK(r == 1 && c == 1 && b == 0, "hal-gpio-initial-levels: RESET %d (want 1) CS %d (want 1) BACKLIGHT %d (want 0)",
             r, c, b);

    /* every output: the kernel holds the level set, and get() reads it back */
    int bad = 0;
    char detail[128] = "";
    static const qs_gpio_line outs[4] = {QS_GPIO_DC, QS_GPIO_RESET, QS_GPIO_BACKLIGHT, QS_GPIO_CS};
    for (int i = 0; i < 4; i++)
        for (int lv = 0; lv < 2; lv++) {
            bool got = !lv;
            qs_err se = hg.set(hg.ctx, outs[i], lv != 0);
            int sv = kt_sim_value(lines[outs[i]]);
            qs_err ge = hg.get ? hg.get(hg.ctx, outs[i], &got) : QS_OK;
            if (se != QS_OK || sv != lv || ge != QS_OK || (hg.get && got != (lv != 0))) {
                bad++;
                snprintf(detail, sizeof detail, "line %d set %d: %s, sysfs %d, get %s/%d", lines[outs[i]], lv,
                         qs_err_name(se), sv, qs_err_name(ge), got);
            }
        }
    KT_CHECK(bad == 0, "hal-gpio-set-readback: %d mismatches (%s)", bad, detail);

    /* TE is an input: it follows the simulated pull; set() on it is refused */
    bool t1 = false, t0 = true;
    kt_sim_pull(L_TE, "pull-up");
    qs_err e1 = hg.get ? hg.get(hg.ctx, QS_GPIO_TE, &t1) : QS_ENOTSUP;
    kt_sim_pull(L_TE, "pull-down");
    qs_err e0 = hg.get ? hg.get(hg.ctx, QS_GPIO_TE, &t0) : QS_ENOTSUP;
    KT_CHECK(e1 == QS_OK && e0 == QS_OK && t1 && !t0, "hal-gpio-te-input: up %s/%d down %s/%d", qs_err_name(e1), t1,
             qs_err_name(e0), t0);
    e = hg.set(hg.ctx, QS_GPIO_TE, true);
    KT_CHECK(e != QS_OK, "hal-gpio-te-not-output: set(TE) gave %s", qs_err_name(e));

    /* a second user of the same lines: busy, with a reason naming the holder; nothing held */
    qs_linux_gpio g2;
    qs_hal_gpio hg2;
    int lines2[QS_GPIO_COUNT] = {26, L_RESET, -1, -1, -1}; /* 26 is free, RESET is ours */
    e = qs_linux_gpio_open(&g2, chip, lines2, &hg2, why);
    KT_CHECK(e == QS_EIO && strstr(why, "busy") && strstr(why, "qshade"), "hal-gpio-busy-line: %s: '%s'",
             qs_err_name(e), why);
    KT_CHECK(line_free(26) == 1, "hal-gpio-busy-releases-partial: line 26 still held after the failed open");

    /* bad arguments and missing chips */
    int lines3[QS_GPIO_COUNT] = {40, -1, -1, -1, -1};
    e = qs_linux_gpio_open(&g2, chip, lines3, &hg2, why);
    KT_CHECK(e == QS_ERANGE && strstr(why, "40"), "hal-gpio-offset-out-of-range: %s: '%s'", qs_err_name(e), why);
    e = qs_linux_gpio_open(&g2, "gpiochip9", lines2, &hg2, why);
    KT_CHECK(e == QS_EIO && strstr(why, "gpiochip9"), "hal-gpio-missing-chip: %s: '%s'", qs_err_name(e), why);
    int lines4[QS_GPIO_COUNT] = {L_DC, -1, -1, -1, -1};
    qs_linux_gpio g4;
    qs_hal_gpio hg4;
    e = qs_linux_gpio_open(&g4, kt_env("KT_GPIOCHIP", "gpiochip0"), lines4, &hg4, why); /* DC is busy too */
    KT_CHECK(e == QS_EIO, "hal-gpio-busy-dc: %s", qs_err_name(e));

    /* close: the lines go back to their pull (not held any more) */
    hg.set(hg.ctx, QS_GPIO_RESET, true), hg.set(hg.ctx, QS_GPIO_BACKLIGHT, true);
    qs_linux_gpio_close(&g);
    qs_linux_gpio_close(&g); /* harmless twice */
    r = kt_sim_value(L_RESET), b = kt_sim_value(L_BL); /* pulls: RESET down, BL up */
    kt_sim_pull(L_BL, "pull-down");
    int b2 = kt_sim_value(L_BL);
    KT_CHECK(r == 0 && b == 1 && b2 == 0 && line_free(L_RESET) == 1 && line_free(L_DC) == 1,
             "hal-gpio-close-releases: RESET %d BL %d/%d", r, b, b2);
    kt_sim_pull(L_RESET, "pull-down"), kt_sim_pull(L_CS, "pull-down");

    /* no line at all for a board without it: QS_ENOTSUP */
    int lines5[QS_GPIO_COUNT] = {L_DC, -1, -1, -1, -1};
    e = qs_linux_gpio_open(&g, chip, lines5, &hg, why);
    qs_err ea = e == QS_OK ? hg.set(hg.ctx, QS_GPIO_BACKLIGHT, true) : e;
    KT_CHECK(ea == QS_ENOTSUP, "hal-gpio-absent-line: %s", qs_err_name(ea));
    qs_linux_gpio_close(&g);
}

static void test_spi(void)
{
    const char *dev = kt_env("KT_SPIDEV", "/dev/spidev0.0");
    char why[QS_LINUX_WHY_LEN];
    qs_linux_spi s;
    qs_hal_spi hs;

    size_t bs = qs_linux_spidev_bufsiz();
    KT_CHECK(bs == (size_t)kt_env_int("KT_SPI_BUFSIZ", 4096), "hal-spi-bufsiz: %zu", bs);

    qs_err e = qs_linux_spi_open(&s, "/dev/spidev7.0", 1000000, &hs, why);
    KT_CHECK(e == QS_EIO && strstr(why, "/dev/spidev7.0"), "hal-spi-missing-device: %s: '%s'", qs_err_name(e), why);
    e = qs_linux_spi_open(&s, "/dev/null", 1000000, &hs, why);
    KT_CHECK(e == QS_EIO && why[0], "hal-spi-not-spidev: %s: '%s'", qs_err_name(e), why);

    e = qs_linux_spi_open(&s, dev, 40000000, &hs, why);
    if (!KT_CHECK(e == QS_OK, "hal-spi-open: %s: %s", qs_err_name(e), why)) return;

    /* 10000 bytes: chunked to bufsiz, each chunk its own transfer, bytes exact */
    size_t n = 10000;
    uint8_t *buf = malloc(n);
    for (size_t i = 0; i < n; i++) buf[i] = (uint8_t)(i * 13u + (i >> 9));
    kt_vspi_clear();
    e = hs.write(hs.ctx, buf, n);
    size_t dl = 0, nx = 0;
    uint8_t *d = kt_vspi_data(&dl);
    kt_xfer *x = kt_vspi_xfers(&nx);
    size_t want_x = (n + bs - 1) / bs;
    int lens_ok = nx == want_x;
    for (size_t i = 0; lens_ok && i < nx; i++)
        lens_ok = x[i].len == (i + 1 < nx ? bs : n - (nx - 1) * bs) && x[i].hz == 40000000 && x[i].bits == 8;
    KT_CHECK(e == QS_OK && d && dl == n && memcmp(d, buf, n) == 0, "hal-spi-write-bytes: %s, %zu bytes recorded",
             qs_err_name(e), dl);
    KT_CHECK(lens_ok && s.transfers == want_x && s.bytes == n,
             "hal-spi-chunking: %zu transfers (want %zu), backend counts %llu transfers %llu bytes", nx, want_x,
             (unsigned long long)s.transfers, (unsigned long long)s.bytes);
    free(d), free(x);

    /* configure: mode and clock reach the controller; mode 4 is refused */
    kt_vspi_clear();
    e = hs.configure ? hs.configure(hs.ctx, 62500000, 3) : QS_ENOTSUP;
    qs_err we = hs.write(hs.ctx, buf, 1);
    x = kt_vspi_xfers(&nx);
    KT_CHECK(e == QS_OK && we == QS_OK && nx == 1 && x[0].mode == 3 && x[0].hz == 62500000,
             "hal-spi-configure: %s, mode %u hz %u", qs_err_name(e), nx ? x[0].mode : 9, nx ? x[0].hz : 0);
    free(x);
    e = hs.configure ? hs.configure(hs.ctx, 1000000, 4) : QS_ENOTSUP;
    KT_CHECK(e == QS_ERANGE, "hal-spi-bad-mode: %s", qs_err_name(e));
    e = hs.write(hs.ctx, buf, 0);
    KT_CHECK(e != QS_OK, "hal-spi-empty-write-refused: %s", qs_err_name(e));
    qs_linux_spi_close(&s);
    qs_linux_spi_close(&s);
    e = hs.write(hs.ctx, buf, 1);
    KT_CHECK(e != QS_OK, "hal-spi-write-after-close: %s", qs_err_name(e));
    free(buf);
}

static void test_time(void)
{
    qs_hal_time t;
    qs_linux_time_init(&t);
    uint64_t a = t.now_us(t.ctx), m0 = mono_us();
    t.delay_us(t.ctx, 20000);
    uint64_t b = t.now_us(t.ctx), m1 = mono_us();
    KT_CHECK(b - a >= 20000 && m1 - m0 >= 20000 && b - a < 2000000,
             "hal-time-delay: delay_us(20000) took %llu us by now_us, %llu us by CLOCK_MONOTONIC",
             (unsigned long long)(b - a), (unsigned long long)(m1 - m0));
    uint64_t prev = t.now_us(t.ctx);
    int back = 0;
    for (int i = 0; i < 1000; i++) {
        uint64_t v = t.now_us(t.ctx);
        if (v < prev) back++;
        prev = v;
    }
    KT_CHECK(back == 0, "hal-time-monotonic: went back %d times", back);
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    L_DC = kt_env_int("KT_DC", 25), L_RESET = kt_env_int("KT_RESET", 27), L_BL = kt_env_int("KT_BACKLIGHT", 18);
    L_CS = kt_env_int("KT_CS", 8), L_TE = kt_env_int("KT_TE", 24);
    test_gpio();
    test_spi();
    test_time();
    return kt_failures ? 1 : 0;
}
