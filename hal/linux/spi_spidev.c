/* SPDX-License-Identifier: MIT */
/* hal/linux: SPI through spidev (qshade_linux.h). */
#define _POSIX_C_SOURCE 200809L
#include "qshade_linux.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

static void say(char *why, const char *fmt, const char *a, int err)
{
    if (!why) return;
    snprintf(why, QS_LINUX_WHY_LEN, fmt, a, strerror(err));
}

size_t qs_linux_spidev_bufsiz(void)
{
    FILE *f = fopen("/sys/module/spidev/parameters/bufsiz", "r");
    unsigned long v = 0;
    if (f) {
        if (fscanf(f, "%lu", &v) != 1) v = 0;
        fclose(f);
    }
    return v ? (size_t)v : 4096u;
}

static qs_err spidev_write(void *ctx, const uint8_t *buf, size_t len)
{
    qs_linux_spi *s = ctx;
    if (s->fd < 0 || !buf || len == 0) return QS_EINVAL;
    while (len) {
        size_t n = len < s->bufsiz ? len : s->bufsiz;
        struct spi_ioc_transfer tr;
        memset(&tr, 0, sizeof tr);
        tr.tx_buf = (uint64_t)(uintptr_t)buf;
        tr.len = (uint32_t)n;
        tr.speed_hz = s->hz;
        tr.bits_per_word = 8;
        int r;
        do r = ioctl(s->fd, SPI_IOC_MESSAGE(1), &tr);
        while (r < 0 && errno == EINTR);
        s->transfers++;
        if (r < 0 || (size_t)r != n) return QS_EIO;
        s->bytes += n;
        buf += n, len -= n;
    }
    return QS_OK;
}

static qs_err spidev_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    qs_linux_spi *s = ctx;
    if (s->fd < 0) return QS_EINVAL;
    if (mode > 3) return QS_ERANGE;
    uint8_t m = mode;
    if (ioctl(s->fd, SPI_IOC_WR_MODE, &m) < 0) return errno == EINVAL ? QS_ERANGE : QS_EIO;
    s->mode = mode;
    if (hz) {
        uint32_t h = hz;
        if (ioctl(s->fd, SPI_IOC_WR_MAX_SPEED_HZ, &h) < 0) return errno == EINVAL ? QS_ERANGE : QS_EIO;
        s->hz = hz;
    }
    return QS_OK;
}

qs_err qs_linux_spi_open(qs_linux_spi *s, const char *dev, uint32_t hz, qs_hal_spi *out,
                         char why[QS_LINUX_WHY_LEN])
{
    if (why) why[0] = 0;
    if (!s || !dev || !out || hz == 0) {
        if (why) snprintf(why, QS_LINUX_WHY_LEN, "spidev: bad arguments");
        return QS_EINVAL;
    }
    memset(s, 0, sizeof *s);
    s->fd = -1;
    int fd = open(dev, O_RDWR | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        int e = errno;
        if (e == ENOENT)
            say(why, "%s: %s (no such SPI device: is spidev enabled, e.g. dtparam=spi=on?)", dev, e);
        else if (e == EACCES || e == EPERM)
            say(why, "%s: %s (permission: run as root or add the user to the 'spi' group)", dev, e);
        else
            say(why, "%s: %s", dev, e);
        return QS_EIO;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) {
        if (why) snprintf(why, QS_LINUX_WHY_LEN, "%s: not a character device (want /dev/spidevB.C)", dev);
        close(fd);
        return QS_EIO;
    }
    uint8_t mode = 0, bits = 8;
    uint32_t speed = hz;
    if (ioctl(fd, SPI_IOC_WR_MODE, &mode) < 0 || ioctl(fd, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0 ||
        ioctl(fd, SPI_IOC_WR_MAX_SPEED_HZ, &speed) < 0) {
        int e = errno;
        say(why, "%s: SPI setup ioctl failed: %s (not a spidev device?)", dev, e);
        close(fd);
        return QS_EIO;
    }
    s->fd = fd;
    s->hz = hz;
    s->mode = 0;
    s->bufsiz = qs_linux_spidev_bufsiz();
    memset(out, 0, sizeof *out);
    out->ctx = s;
    out->write = spidev_write;
    out->write_async = NULL; /* spidev is synchronous */
    out->flush = NULL;
    out->configure = spidev_configure;
    return QS_OK;
}

void qs_linux_spi_close(qs_linux_spi *s)
{
    if (!s) return;
    if (s->fd >= 0) close(s->fd);
    s->fd = -1;
}
