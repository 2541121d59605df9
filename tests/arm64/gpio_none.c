/* SPDX-License-Identifier: MIT */
/* tests/arm64/gpio_none.c - the GPIO half of hal/linux for the aarch64 cross build, which has
 * no arm64 libgpiod (Debian ships no libgpiod cross package; its multiarch libgpiod-dev:arm64
 * would need `dpkg --add-architecture arm64`). It stands in for hal/linux/gpio_gpiod.c with
 * the same two functions, so that qshade-panel links: qs_linux_gpio_open() always fails with
 * QS_EIO and says why, qs_linux_gpio_close() releases nothing. Everything else of the tool
 * (the simulated panel, the HAL stream dumps, spidev, time) is the real code. */
#include <stdio.h>
#include <string.h>

#include "qshade_linux.h"

qs_err qs_linux_gpio_open(qs_linux_gpio *g, const char *chip, const int lines[QS_GPIO_COUNT],
                          qs_hal_gpio *out, char why[QS_LINUX_WHY_LEN])
{
    (void)lines, (void)out;
    if (g) memset(g, 0, sizeof *g);
    if (why)
        snprintf(why, QS_LINUX_WHY_LEN, "%s: GPIO not in this build (aarch64 cross build without libgpiod)",
                 chip ? chip : "gpio");
    return QS_EIO;
}

void qs_linux_gpio_close(qs_linux_gpio *g)
{
    if (g) memset(g, 0, sizeof *g);
}
