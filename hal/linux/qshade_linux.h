/* hal/linux/qshade_linux.h - Linux backends for the qshade HAL (qshade/hal.h).
 *
 *   SPI  : spidev (/dev/spidevB.C) through SPI_IOC_MESSAGE, chunked to spidev's bufsiz
 *          (read from /sys/module/spidev/parameters/bufsiz, 4096 if unreadable).
 *   GPIO : libgpiod 1.6 (the v1 API Debian 12 ships). libgpiod 2.x is NOT supported
 *          (different, request-based API); building against 2.x fails with an #error.
 *   time : clock_gettime(CLOCK_MONOTONIC) / nanosleep.
 *
 * No heap: the caller owns the state structs. Open functions either succeed completely or
 * leave nothing open (no partial state). On failure they return a qs_err and, if `why` is
 * given, write a one-line human-readable reason (errno text, path, line) into it. Close is
 * safe on a zeroed or already-closed struct. The qs_hal_* tables filled by open point into
 * the state struct: it must outlive them and must not be moved. */
#ifndef QSHADE_HAL_LINUX_H
#define QSHADE_HAL_LINUX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/hal.h"

#define QS_LINUX_WHY_LEN 160

/* ---- SPI (spidev) ---------------------------------------------------------------------- */
typedef struct {
    int fd;            /* -1 when closed */
    uint32_t hz;       /* speed_hz per transfer */
    uint8_t mode;      /* SPI mode 0..3 */
    size_t bufsiz;     /* max bytes per spi_ioc_transfer */
    uint64_t bytes;    /* bytes written since open (counters, for tests and --fps) */
    uint64_t transfers;/* SPI_IOC_MESSAGE ioctls issued since open */
} qs_linux_spi;

/* Open dev (e.g. "/dev/spidev0.0"), set mode 0, 8 bits per word, max speed hz.
 * QS_EIO (missing device, permission, ioctl failure: see why), QS_EINVAL (NULL args). */
qs_err qs_linux_spi_open(qs_linux_spi *s, const char *dev, uint32_t hz, qs_hal_spi *out,
                         char why[QS_LINUX_WHY_LEN]);
void qs_linux_spi_close(qs_linux_spi *s);
/* spidev's bufsiz as the backend reads it (sysfs, else 4096). */
size_t qs_linux_spidev_bufsiz(void);

/* ---- GPIO (libgpiod 1.6) ----------------------------------------------------------------- */
typedef struct {
    void *chip;                     /* struct gpiod_chip *, NULL when closed */
    void *line[QS_GPIO_COUNT];      /* struct gpiod_line *, NULL if absent */
    bool level[QS_GPIO_COUNT];      /* last driven level of outputs */
} qs_linux_gpio;

/* Open chip (a name "gpiochip0", or a path "/dev/gpiochip0"), and request the lines given by
 * offset in lines[] (-1 = absent; index by qs_gpio_line) with consumer "qshade":
 * DC, RESET (initial 1 = not in reset), BACKLIGHT (initial 0), CS (initial 1) as outputs,
 * TE as input. On any failure (missing chip, line busy, permission, offset out of range)
 * every line already requested is released and the chip closed. set() on an absent line
 * returns QS_ENOTSUP. */
qs_err qs_linux_gpio_open(qs_linux_gpio *g, const char *chip, const int lines[QS_GPIO_COUNT],
                          qs_hal_gpio *out, char why[QS_LINUX_WHY_LEN]);
void qs_linux_gpio_close(qs_linux_gpio *g); /* releases the lines (they return to their pull) */

/* ---- time ------------------------------------------------------------------------------- */
/* Fill a qs_hal_time using CLOCK_MONOTONIC and nanosleep (restarted on EINTR). No state. */
void qs_linux_time_init(qs_hal_time *out);

#endif
