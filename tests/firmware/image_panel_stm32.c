/* SPDX-License-Identifier: MIT */
/* STM32F411 panel image (built, not run: QEMU has no STM32F4 board): an ST7789 240x320 module on
 * SPI1 (PA5 SCK, PA7 MOSI), DC on PB0, RESET on PB1, backlight on PB2, CS tied low; SysTick
 * time at the reset clock (16 MHz HSI, APB2 = 16 MHz, so SPI1 runs at 8 MHz); the library's test
 * pattern streamed in 16-row bands (one 7.5 KB buffer) forever. What a first board bring-up
 * would flash; the link proves the backends, the driver and the library fit the board's map. */
#include "qshade/panel.h"
#include "qshade_mcu.h"

#define CORE_HZ 16000000u

static uint8_t band[QS_PANEL_BAND_BYTES(240, 16)];

static qs_err render(void *user, const qs_fb *fb)
{
    return qs_panel_pattern(fb, *(const uint32_t *)user);
}

int main(void)
{
    static qs_mcu_systick st;
    static qs_stm32_spi s;
    static qs_stm32_gpio g;
    static qs_panel p;
    qs_hal_time tm;
    qs_hal_spi spi;
    qs_hal_gpio gpio;
    s.rcc = QS_STM32_RCC_BASE, s.spi = QS_STM32_SPI1_BASE;
    s.sck_port = s.mosi_port = QS_STM32_GPIOA_BASE, s.sck_pin = 5, s.mosi_pin = 7;
    s.pclk_hz = CORE_HZ;
    g.rcc = QS_STM32_RCC_BASE;
    for (int k = 0; k < QS_GPIO_COUNT; k++) g.port[k] = QS_STM32_GPIOB_BASE, g.pin[k] = QS_STM32_NO_PIN;
    g.pin[QS_GPIO_DC] = 0, g.pin[QS_GPIO_RESET] = 1, g.pin[QS_GPIO_BACKLIGHT] = 2;
    const qs_panel_module *mod = qs_panel_module_find("st7789:240x320");
    if (!mod || qs_mcu_time_init(&st, QS_MCU_SYSTICK_BASE, CORE_HZ, &tm) != QS_OK ||
        qs_stm32_spi_init(&s, &spi) != QS_OK || qs_stm32_gpio_init(&g, &gpio) != QS_OK)
        return 1;
    qs_panel_config cfg;
    cfg.module = *mod;
    cfg.rotation = QS_PANEL_ROT_0;
    cfg.spi_hz = 8000000u;
    if (qs_panel_setup(&p, &cfg, &spi, &gpio, &tm) != QS_OK || qs_panel_init(&p) != QS_OK) return 2;
    qs_panel_backlight(&p, true);
    qs_panel_bands b;
    b.buf[0] = band, b.buf[1] = 0, b.buf_bytes = sizeof band, b.band_rows = 16;
    b.frame = QS_PANEL_BANDS_PANEL, b.dither = false;
    for (uint32_t frame = 0;; frame++)
        if (qs_panel_stream(&p, 0, &b, render, &frame) != QS_OK) return 3;
}
