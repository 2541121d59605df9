/* SPDX-License-Identifier: MIT */
/* An outside project using the installed Linux HAL (qshade::linux, or pkg-config qshade_linux):
 * open spidev, libgpiod lines and the POSIX clock, bring a panel up through the firmware's
 * driver and fill it with the test pattern, band by band.
 *   consumer_linux [SPIDEV GPIOCHIP DC RESET BACKLIGHT]   e.g. /dev/spidev0.0 gpiochip0 25 27 18
 * Without arguments it opens a device that does not exist and expects the one-line refusal
 * (tests/consumer/check.sh runs it so, built both ways): no SPI, GPIO or panel needed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/panel.h"
#include "qshade_linux.h"

static qs_err pattern_band(void *user, const qs_fb *band)
{
    (void)user;
    return qs_panel_pattern(band, 0);
}

int main(int argc, char **argv)
{
    const char *dev = argc > 5 ? argv[1] : "/nonexistent/spidev0.0";
    const char *chip = argc > 5 ? argv[2] : "gpiochip0";
    int lines[QS_GPIO_COUNT] = {-1, -1, -1, -1, -1}; /* DC, RESET, BACKLIGHT, CS, TE; -1 absent */
    if (argc > 5) lines[QS_GPIO_DC] = atoi(argv[3]), lines[QS_GPIO_RESET] = atoi(argv[4]), lines[QS_GPIO_BACKLIGHT] = atoi(argv[5]);

    const qs_panel_module *module = qs_panel_module_find("st7789:240x320"); /* qs_panel_modules[] */
    if (!module) return 1;
    /* the backends' state: it must outlive the HAL tables that point into it */
    static qs_linux_spi spi_state;
    static qs_linux_gpio gpio_state;
    qs_hal_spi spi;
    qs_hal_gpio gpio;
    qs_hal_time clock;
    char why[QS_LINUX_WHY_LEN] = "";
    qs_linux_time_init(&clock);
    if (qs_linux_spi_open(&spi_state, dev, 40000000, &spi, why) != QS_OK) {
        printf("consumer-linux: %s\n", why);
        return argc > 5 || !strstr(why, dev) ? 1 : 0; /* the missing device: refused by name */
    }
    if (qs_linux_gpio_open(&gpio_state, chip, lines, &gpio, why) != QS_OK) {
        printf("consumer-linux: %s\n", why);
        qs_linux_spi_close(&spi_state);
        return 1;
    }
    qs_panel_config cfg = {*module, QS_PANEL_ROT_0, 40000000};
    static qs_panel panel;
    static uint8_t band[2][QS_PANEL_BAND_BYTES(240, 16)]; /* two 16-row RGB565 bands */
    qs_panel_bands bands = {{band[0], band[1]}, sizeof band[0], 16, QS_PANEL_BANDS_PANEL, false};
    qs_err e = qs_panel_setup(&panel, &cfg, &spi, &gpio, &clock);
    if (e == QS_OK) e = qs_panel_init(&panel);
    if (e == QS_OK) e = qs_panel_stream(&panel, NULL, &bands, pattern_band, NULL);
    if (e == QS_OK) e = qs_panel_backlight(&panel, true);
    printf("consumer-linux: %s: %s\n", dev, qs_err_name(e));
    qs_linux_gpio_close(&gpio_state);
    qs_linux_spi_close(&spi_state);
    return e == QS_OK ? 0 : 1;
}
