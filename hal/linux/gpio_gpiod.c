/* SPDX-License-Identifier: MIT */
/* hal/linux: GPIO through libgpiod 1.6 (the v1 API Debian 12 ships) (qshade_linux.h).
 * libgpiod 2.x has a different, request-based API and is not supported. */
#define _POSIX_C_SOURCE 200809L
#include "qshade_linux.h"

#include <errno.h>
#include <gpiod.h>
#include <stdio.h>
#include <string.h>

#ifndef GPIOD_LINE_BULK_MAX_LINES
#error "hal/linux/gpio_gpiod.c needs libgpiod 1.x (v1 API, e.g. 1.6 in Debian 12); libgpiod 2.x is not supported"
#endif

static const char *const line_name[QS_GPIO_COUNT] = {"DC", "RESET", "BACKLIGHT", "CS", "TE"};

static qs_err gpiod_set(void *ctx, qs_gpio_line line, bool level)
{
    qs_linux_gpio *g = ctx;
    if ((unsigned)line >= QS_GPIO_COUNT) return QS_EINVAL;
    if (!g->line[line] || line == QS_GPIO_TE) return QS_ENOTSUP;
    if (gpiod_line_set_value(g->line[line], level ? 1 : 0) < 0) return QS_EIO;
    g->level[line] = level;
    return QS_OK;
}

static qs_err gpiod_get(void *ctx, qs_gpio_line line, bool *level)
{
    qs_linux_gpio *g = ctx;
    if ((unsigned)line >= QS_GPIO_COUNT || !level) return QS_EINVAL;
    if (!g->line[line]) return QS_ENOTSUP;
    int v = gpiod_line_get_value(g->line[line]);
    if (v < 0) return QS_EIO;
    *level = v != 0;
    return QS_OK;
}

void qs_linux_gpio_close(qs_linux_gpio *g)
{
    if (!g) return;
    for (int i = 0; i < QS_GPIO_COUNT; i++) {
        if (g->line[i]) gpiod_line_release(g->line[i]);
        g->line[i] = NULL;
    }
    if (g->chip) gpiod_chip_close(g->chip);
    g->chip = NULL;
}

qs_err qs_linux_gpio_open(qs_linux_gpio *g, const char *chip, const int lines[QS_GPIO_COUNT],
                          qs_hal_gpio *out, char why[QS_LINUX_WHY_LEN])
{
    if (why) why[0] = 0;
    if (!g || !chip || !lines || !out) {
        if (why) snprintf(why, QS_LINUX_WHY_LEN, "gpio: bad arguments");
        return QS_EINVAL;
    }
    memset(g, 0, sizeof *g);
    for (int i = 0; i < QS_GPIO_COUNT; i++)
        for (int j = 0; j < i; j++)
            if (lines[i] >= 0 && lines[i] == lines[j]) {
                if (why)
                    snprintf(why, QS_LINUX_WHY_LEN, "gpio: line %d given for both %s and %s", lines[i],
                             line_name[j], line_name[i]);
                return QS_EINVAL;
            }
    struct gpiod_chip *c = gpiod_chip_open_lookup(chip);
    if (!c) {
        int e = errno;
        if (why)
            snprintf(why, QS_LINUX_WHY_LEN, "%s: %s%s", chip, strerror(e),
                     e == EACCES || e == EPERM ? " (permission: run as root or join the 'gpio' group)"
                     : e == ENOENT || e == ENODEV ? " (no such GPIO chip; see gpiodetect)" : "");
        return QS_EIO;
    }
    g->chip = c;
    unsigned n = gpiod_chip_num_lines(c);
    for (int i = 0; i < QS_GPIO_COUNT; i++) {
        if (lines[i] < 0) continue;
        if ((unsigned)lines[i] >= n) {
            if (why)
                snprintf(why, QS_LINUX_WHY_LEN, "%s: %s line %d out of range (chip has %u lines)", chip,
                         line_name[i], lines[i], n);
            qs_linux_gpio_close(g);
            return QS_ERANGE;
        }
        struct gpiod_line *l = gpiod_chip_get_line(c, (unsigned)lines[i]);
        int r = -1, e = 0;
        if (l) {
            bool initial = i == QS_GPIO_RESET || i == QS_GPIO_CS; /* not in reset, deselected */
            r = i == QS_GPIO_TE ? gpiod_line_request_input(l, "qshade")
                                : gpiod_line_request_output(l, "qshade", initial ? 1 : 0);
            e = errno;
            if (r == 0) g->level[i] = initial;
        } else {
            e = errno;
        }
        if (r < 0) {
            if (why) {
                if (e == EBUSY && l) {
                    const char *who = NULL;
                    if (gpiod_line_update(l) == 0) who = gpiod_line_consumer(l);
                    snprintf(why, QS_LINUX_WHY_LEN, "%s: %s line %d is busy (used by '%s')", chip,
                             line_name[i], lines[i], who ? who : "another program");
                } else {
                    snprintf(why, QS_LINUX_WHY_LEN, "%s: %s line %d: %s%s", chip, line_name[i], lines[i],
                             strerror(e), e == EACCES || e == EPERM ? " (permission)" : "");
                }
            }
            qs_linux_gpio_close(g);
            return QS_EIO;
        }
        g->line[i] = l;
    }
    memset(out, 0, sizeof *out);
    out->ctx = g;
    out->set = gpiod_set;
    out->get = gpiod_get;
    return QS_OK;
}
