/* SPDX-License-Identifier: MIT */
/* kt_raw - baseline checks of the VM's simulated hardware with raw kernel interfaces (spidev
 * ioctls, libgpiod 1.6), independent of qshade's backends: if these fail, the VM is broken,
 * not the library. Runs inside the test VM (see tests/kernel/guest/init). */
#define _GNU_SOURCE
#include "kt.h"

#include <gpiod.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>

static int spi_xfer(int fd, const uint8_t *tx, uint8_t *rx, size_t len, uint32_t hz)
{
    struct spi_ioc_transfer t;
    memset(&t, 0, sizeof t);
    t.tx_buf = (uintptr_t)tx;
    t.rx_buf = (uintptr_t)rx;
    t.len = (uint32_t)len;
    t.speed_hz = hz;
    t.bits_per_word = 8;
    return ioctl(fd, SPI_IOC_MESSAGE(1), &t) < 0 ? -errno : 0;
}

static void test_spidev(void)
{
    const char *dev = kt_env("KT_SPIDEV", "/dev/spidev0.0");
    long bufsiz = kt_read_long("/sys/module/spidev/parameters/bufsiz", -1);
    KT_CHECK(bufsiz == 4096, "raw-spidev-bufsiz: bufsiz %ld (want 4096)", bufsiz);
    if (bufsiz <= 0) bufsiz = 4096;

    int fd = open(dev, O_RDWR);
    if (!KT_CHECK(fd >= 0, "raw-spidev-open: %s: %s", dev, strerror(errno))) return;
    uint8_t mode = SPI_MODE_0, bits = 8;
    uint32_t hz = 40000000;
    KT_CHECK(ioctl(fd, SPI_IOC_WR_MODE, &mode) == 0 && ioctl(fd, SPI_IOC_WR_BITS_PER_WORD, &bits) == 0 &&
                 ioctl(fd, SPI_IOC_WR_MAX_SPEED_HZ, &hz) == 0,
             "raw-spidev-setup: %s", strerror(errno));

    /* one full-bufsiz transfer: looped back, recorded byte for byte, speed as asked */
    size_t n = (size_t)bufsiz;
    uint8_t *tx = malloc(n + 1), *rx = malloc(n + 1);
    for (size_t i = 0; i <= n; i++) tx[i] = (uint8_t)(i * 31u + 7u);
    kt_vspi_clear();
    int e = spi_xfer(fd, tx, rx, n, 40000000);
    size_t dl = 0, nx = 0;
    uint8_t *d = kt_vspi_data(&dl);
    kt_xfer *x = kt_vspi_xfers(&nx);
    KT_CHECK(e == 0 && memcmp(rx, tx, n) == 0, "raw-spidev-loopback: err %d", e);
    KT_CHECK(d && dl == n && memcmp(d, tx, n) == 0, "raw-vspi-records-bytes: recorded %zu of %zu", dl, n);
    KT_CHECK(x && nx == 1 && x[0].len == n && x[0].hz == 40000000 && x[0].bits == 8 && x[0].mode == 0,
             "raw-vspi-records-xfer: %zu records, first len %u hz %u", nx, nx ? x[0].len : 0, nx ? x[0].hz : 0);
    free(d); free(x);

    /* more than bufsiz in one transfer: spidev refuses it (EMSGSIZE), nothing crosses */
    kt_vspi_clear();
    e = spi_xfer(fd, tx, rx, n + 1, 40000000);
    KT_CHECK(e == -EMSGSIZE && kt_vspi_stat("transfers") == 0, "raw-spidev-emsgsize: err %d (%s), transfers %ld",
             e, strerror(-e), kt_vspi_stat("transfers"));

    /* mode 3 is what the controller sees */
    mode = SPI_MODE_3;
    kt_vspi_clear();
    e = ioctl(fd, SPI_IOC_WR_MODE, &mode) < 0 ? -errno : spi_xfer(fd, tx, NULL, 16, 1000000);
    x = kt_vspi_xfers(&nx);
    KT_CHECK(e == 0 && nx == 1 && x[0].mode == 3 && x[0].hz == 1000000, "raw-spidev-mode3: err %d, mode %u",
             e, nx ? x[0].mode : 99);
    free(x);
    mode = SPI_MODE_0;
    ioctl(fd, SPI_IOC_WR_MODE, &mode);

    /* a 240x320 RGB565 frame chunked to bufsiz: ceil(153600 / 4096) = 38 transfers */
    size_t frame = 240 * 320 * 2;
    uint8_t *f = malloc(frame);
    for (size_t i = 0; i < frame; i++) f[i] = (uint8_t)(i ^ (i >> 8));
    kt_vspi_clear();
    size_t sent = 0, chunks = 0;
    while (sent < frame && e == 0) {
        size_t c = frame - sent < n ? frame - sent : n;
        e = spi_xfer(fd, f + sent, NULL, c, 62500000);
        sent += c; chunks++;
    }
    d = kt_vspi_data(&dl);
    KT_CHECK(e == 0 && chunks == 38 && kt_vspi_stat("transfers") == 38 && dl == frame && memcmp(d, f, frame) == 0,
             "raw-spidev-frame-38-transfers: err %d, %zu chunks, %ld transfers, %zu bytes", e, chunks,
             kt_vspi_stat("transfers"), dl);
    free(d); free(f); free(tx); free(rx);
    close(fd);
}

static void test_gpio(void)
{
    const char *chipname = kt_env("KT_GPIOCHIP", "gpiochip0");
    int dc = kt_env_int("KT_DC", 25), te = kt_env_int("KT_TE", 24);
    struct gpiod_chip *chip = gpiod_chip_open_by_name(chipname);
    if (!KT_CHECK(chip != NULL, "raw-gpiod-open: %s: %s", chipname, strerror(errno))) return;
    KT_CHECK(gpiod_chip_num_lines(chip) == 32 && strcmp(gpiod_chip_label(chip), "qshade-sim") == 0,
             "raw-gpiod-chip: %u lines, label %s", gpiod_chip_num_lines(chip), gpiod_chip_label(chip));

    /* an output's level shows in gpio-sim's sysfs while it is held */
    struct gpiod_line *l = gpiod_chip_get_line(chip, (unsigned)dc);
    int ok = l && gpiod_line_request_output(l, "kt_raw", 1) == 0;
    int v1 = kt_sim_value(dc);
    ok = ok && gpiod_line_set_value(l, 0) == 0;
    int v0 = kt_sim_value(dc);
    KT_CHECK(ok && v1 == 1 && v0 == 0, "raw-gpio-output-readback: held 1 -> %d, 0 -> %d", v1, v0);

    /* a released line goes back to its pull */
    kt_sim_pull(dc, "pull-up");
    if (l) gpiod_line_release(l);
    int vr = kt_sim_value(dc);
    kt_sim_pull(dc, "pull-down");
    int vd = kt_sim_value(dc);
    KT_CHECK(vr == 1 && vd == 0, "raw-gpio-release-to-pull: pull-up %d, pull-down %d", vr, vd);

    /* an input reads what the simulator's pull drives */
    struct gpiod_line *t = gpiod_chip_get_line(chip, (unsigned)te);
    ok = t && gpiod_line_request_input(t, "kt_raw") == 0;
    kt_sim_pull(te, "pull-up");
    int i1 = ok ? gpiod_line_get_value(t) : -1;
    kt_sim_pull(te, "pull-down");
    int i0 = ok ? gpiod_line_get_value(t) : -1;
    KT_CHECK(ok && i1 == 1 && i0 == 0, "raw-gpio-input-pull: up %d, down %d", i1, i0);
    if (t) gpiod_line_release(t);

    /* the SPI recorder samples a watched line per transfer: the (DC, bytes) pairing */
    char spec[64];
    snprintf(spec, sizeof spec, "%s:%d", kt_env("KT_GPIOCHIP_LABEL", "qshade-sim"), dc);
    int we = kt_vspi_watch(spec);
    int fd = open(kt_env("KT_SPIDEV", "/dev/spidev0.0"), O_RDWR);
    l = gpiod_chip_get_line(chip, (unsigned)dc);
    ok = we == 0 && fd >= 0 && l && gpiod_line_request_output(l, "kt_raw", 0) == 0;
    kt_vspi_clear();
    const uint8_t cmd = 0x2C, data[3] = {1, 2, 3};
    ok = ok && spi_xfer(fd, &cmd, NULL, 1, 1000000) == 0 && gpiod_line_set_value(l, 1) == 0 &&
         spi_xfer(fd, data, NULL, 3, 1000000) == 0;
    size_t nx = 0;
    kt_xfer *x = kt_vspi_xfers(&nx);
    KT_CHECK(ok && nx == 2 && strcmp(x[0].levels, "0") == 0 && strcmp(x[1].levels, "1") == 0,
             "raw-vspi-samples-dc: watch %d, %zu records, levels %s %s", we, nx, nx > 0 ? x[0].levels : "?",
             nx > 1 ? x[1].levels : "?");
    free(x);
    kt_vspi_watch("\n");
    if (l) gpiod_line_release(l);
    if (fd >= 0) close(fd);
    gpiod_chip_close(chip);
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    test_spidev();
    test_gpio();
    return kt_failures ? 1 : 0;
}
