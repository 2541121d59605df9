/* SPDX-License-Identifier: MIT */
/* STM32F411 panel image: an ST7789 240x320 module on SPI1 (PA5 SCK, PA7 MOSI), DC on PB0, RESET
 * on PB1, backlight on PB2, CS tied low; SysTick time at the reset clock (16 MHz HSI, APB2 =
 * 16 MHz, so SPI1 runs at 8 MHz); the library's test pattern streamed in 16-row bands (one
 * 7.5 KB buffer) forever. What a first board bring-up would flash; the link proves the
 * backends, the driver and the library fit the board's map.
 *
 * Built with FWT_PANEL_RUN (stm32f411/panel-run.elf) the same setup runs under QEMU's
 * `netduinoplus2` (an STM32F405: the same SPI1, RCC and GPIO addresses; QEMU models the SPI
 * block, `stm32f2xx-spi`, but not RCC or GPIO: writes ignored, reads 0), streams one frame and
 * checks itself like image_hal.c ("ok ..." / "FAIL ..." lines, a last line "end CHECKS
 * FAILURES", exit status 0 when all passed):
 *   - the SPI model: reset status (TXE, not RXNE, not BSY), CR1 as configure() wrote it (the
 *     register is modelled), after every HAL write TXE and not BSY and RXNE cleared by the
 *     backend's closing DR read, and a bare DR store: RXNE set (the model shifted one frame),
 *     DR reads 0 (nothing on the bus answers), RXNE cleared by that read;
 *   - the driver through the real backends: every HAL call QS_OK, 11 + W H 2 bytes for the
 *     frame, the bytes and calls equal the driver's own counters, DC (as the driver set it
 *     through the STM32 GPIO backend) low for exactly the command bytes; the CRC-32 of the
 *     bytes is printed.
 * Not observable here: the bytes on the wire (no loopback in the model, no device on its bus),
 * the pins (GPIO unmodelled: ODR reads 0, so DC is taken where the driver sets it), clocks and
 * timing (the model shifts a frame at once; QEMU runs the F405's core at a fixed 168 MHz,
 * which the run build gives SysTick). */
#include "qshade/panel.h"
#include "qshade_mcu.h"

#ifdef FWT_PANEL_RUN
#include "fwt.h"
#define CORE_HZ 168000000u /* QEMU netduinoplus2: SYSCLK fixed at 168 MHz (no RCC model) */
#else
#define CORE_HZ 16000000u
#endif
#define PCLK_HZ 16000000u /* APB2 after reset (HSI) */

static uint8_t band[QS_PANEL_BAND_BYTES(240, 16)];

static qs_err render(void *user, const qs_fb *fb)
{
    return qs_panel_pattern(fb, *(const uint32_t *)user);
}

#ifdef FWT_PANEL_RUN
#define SR_RXNE 0x01u
#define SR_TXE 0x02u
#define SR_BSY 0x80u
static volatile uint32_t *spi1(uint32_t off) { return (volatile uint32_t *)(QS_STM32_SPI1_BASE + off); }


/* what the driver hands to the HAL, then the real backends */
static qs_hal_spi real_spi;
static qs_hal_gpio real_gpio;
static struct {
    uint32_t crc, bytes, writes, dc_low_bytes, bad_writes, bad_status;
    bool dc;
} tee = {0, 0, 0, 0, 0, 0, true};

static qs_err tee_write(void *ctx, const uint8_t *buf, size_t len)
{
    (void)ctx;
    tee.crc = fwt_crc_add(tee.crc, buf, len);
    tee.bytes += (uint32_t)len;
    tee.writes++;
    if (!tee.dc) tee.dc_low_bytes += (uint32_t)len;
    qs_err e = real_spi.write(real_spi.ctx, buf, len);
    uint32_t sr = *spi1(0x08);
    if (e != QS_OK) tee.bad_writes++;
    if ((sr & (SR_TXE | SR_BSY | SR_RXNE)) != SR_TXE) tee.bad_status++;
    return e;
}
static qs_err tee_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    (void)ctx;
    return real_spi.configure(real_spi.ctx, hz, mode);
}
static qs_err tee_set(void *ctx, qs_gpio_line line, bool level)
{
    (void)ctx;
    if (line == QS_GPIO_DC) tee.dc = level;
    return real_gpio.set(real_gpio.ctx, line, level);
}
static qs_err tee_get(void *ctx, qs_gpio_line line, bool *level)
{
    (void)ctx;
    return real_gpio.get(real_gpio.ctx, line, level);
}
#endif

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
    s.pclk_hz = PCLK_HZ;
    g.rcc = QS_STM32_RCC_BASE;
    for (int k = 0; k < QS_GPIO_COUNT; k++) g.port[k] = QS_STM32_GPIOB_BASE, g.pin[k] = QS_STM32_NO_PIN;
    g.pin[QS_GPIO_DC] = 0, g.pin[QS_GPIO_RESET] = 1, g.pin[QS_GPIO_BACKLIGHT] = 2;
#ifdef FWT_PANEL_RUN
    uint32_t sr0 = *spi1(0x08);
    fwt_check((sr0 & (SR_TXE | SR_BSY | SR_RXNE)) == SR_TXE, "spi model: reset SR has TXE, not BSY, not RXNE", sr0, SR_TXE);
#endif
    const qs_panel_module *mod = qs_panel_module_find("st7789:240x320");
    if (!mod || qs_mcu_time_init(&st, QS_MCU_SYSTICK_BASE, CORE_HZ, &tm) != QS_OK ||
        qs_stm32_spi_init(&s, &spi) != QS_OK || qs_stm32_gpio_init(&g, &gpio) != QS_OK)
        return 1;
    qs_panel_config cfg;
    cfg.module = *mod;
    cfg.rotation = QS_PANEL_ROT_0;
    cfg.spi_hz = 8000000u;
#ifdef FWT_PANEL_RUN
    /* the driver sees the tees; they count, track DC, and call the real backends */
    real_spi = spi, real_gpio = gpio;
    spi.ctx = 0, spi.write = tee_write, spi.write_async = 0, spi.flush = 0, spi.configure = tee_configure;
    gpio.ctx = 0, gpio.set = tee_set, gpio.get = tee_get;
    tee.crc = fwt_crc_begin();
#endif
    if (qs_panel_setup(&p, &cfg, &spi, &gpio, &tm) != QS_OK || qs_panel_init(&p) != QS_OK) return 2;
    qs_panel_backlight(&p, true);
    qs_panel_bands b;
    b.buf[0] = band, b.buf[1] = 0, b.buf_bytes = sizeof band, b.band_rows = 16;
    b.frame = QS_PANEL_BANDS_PANEL, b.dither = false;
#ifdef FWT_PANEL_RUN
    /* SPI1 at 8 MHz from 16 MHz: BR 0, master, SSM + SSI, mode 0, SPE */
    fwt_check(*spi1(0x00) == 0x344u && s.hz == 8000000u, "spi model: CR1 as configure() wrote it (8 MHz mode 0)", *spi1(0x00), 0x344u);
    fwt_check(tee.bad_writes == 0 && tee.writes > 0, "panel: init: every HAL write QS_OK (writes, failed)", tee.writes, tee.bad_writes);
    uint32_t before = tee.bytes, init_crc = fwt_crc_end(tee.crc);
    uint32_t frame = 0;
    qs_err e = qs_panel_stream(&p, 0, &b, render, &frame);
    fwt_check(e == QS_OK && tee.bad_writes == 0, "panel: frame streamed, every HAL write QS_OK", (uint32_t)e, tee.bad_writes);
    fwt_check(tee.bytes - before == 11u + 240u * 320u * 2u, "panel: frame bytes (11 + W H 2)", tee.bytes - before, 11u + 240u * 320u * 2u);
    fwt_check(tee.bytes == p.stats.bytes && tee.writes == p.stats.writes, "panel: bytes and calls at the HAL = the driver's counters", tee.bytes, p.stats.bytes);
    fwt_check(tee.dc_low_bytes == p.stats.commands, "panel: DC low for exactly the command bytes", tee.dc_low_bytes, p.stats.commands);
    fwt_check(tee.bad_status == 0, "spi model: after every write TXE, not BSY, RXNE cleared (writes, bad)", tee.writes, tee.bad_status);
    /* one bare frame: the model transfers on the DR store and sets RXNE; nothing on its bus */
    *(volatile uint8_t *)spi1(0x0C) = 0xA5u;
    uint32_t sr1 = *spi1(0x08);
    uint32_t dr = *spi1(0x0C);
    uint32_t sr2 = *spi1(0x08);
    fwt_check((sr1 & SR_RXNE) != 0, "spi model: a DR store sets RXNE (one frame shifted)", sr1, SR_RXNE);
    fwt_check(dr == 0 && !(sr2 & SR_RXNE), "spi model: DR reads 0 (no device on the bus), RXNE cleared", dr, sr2);
    fwt_line l;
    fwt_line_start(&l, "info crc-32 init ");
    fwt_line_hex(&l, init_crc);
    fwt_line_str(&l, " init+frame ");
    fwt_line_hex(&l, fwt_crc_end(tee.crc));
    fwt_line_str(&l, " bytes ");
    fwt_line_dec(&l, tee.bytes);
    fwt_line_str(&l, " writes ");
    fwt_line_dec(&l, tee.writes);
    fwt_line_str(&l, " us ");
    fwt_line_dec(&l, (uint32_t)tm.now_us(tm.ctx));
    fwt_line_emit(&l);
    return fwt_check_end();
#else
    for (uint32_t frame = 0;; frame++)
        if (qs_panel_stream(&p, 0, &b, render, &frame) != QS_OK) return 3;
#endif
}
