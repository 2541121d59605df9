/* SPDX-License-Identifier: MIT */
/* HAL image (hal/mcu under QEMU's mps2 boards): one line per check over semihosting, "FAIL ..."
 * for a failed one, a last line "end CHECKS FAILURES"; exit status 0 when all passed. Built for
 * AN385 / AN386 / AN500 (25 MHz, PL022 at 0x40021000, FPGAIO at 0x40028000) or, with
 * FWT_HAL_AN505, for the Cortex-M33 on mps2-an505 (20 MHz, the CLCD PL022 and the FPGAIO at
 * their Secure aliases 0x50206000 and 0x50302000: the image runs Secure).
 *   time    SysTick (qs_mcu_time_init at the board's core clock): monotonic over many
 *           readings; delay_us against the FPGAIO's own 100 Hz counter (another clock of the
 *           model), also across counter wraps (2^24 ticks = 671 ms at 25 MHz, 839 at 20);
 *   pl022   the LCD connector's PL022 in loopback: configure() register values and the chosen
 *           clock (expected values derived from the board's PCLK), errors, bytes looped back
 *           equal the bytes sent;
 *   gpio    the FPGAIO MISC lines: initial levels, set/get, no TE;
 *   panel   qs_panel_init + one banded ST7789 frame through PL022 + MISC + SysTick: every byte
 *           the driver handed to the HAL came back through the PL022 (count and CRC), DC was low
 *           for exactly the driver's command bytes;
 *   stm32   the STM32F411 backend against register blocks in RAM (its registers do not exist
 *           here): RCC enable, pin modes and AF, CR1 per clock and mode, BSRR per level, range
 *           errors and a stuck TXE reported as QS_EIO. */
#include "fwt.h"
#include "qshade/panel.h"
#include "qshade_mcu.h"
#include "semihost.h"

#ifdef FWT_HAL_AN505
#define HAL_FPGAIO QS_MPS2_AN505_FPGAIO_BASE
#define HAL_SPI QS_MPS2_AN505_SPI_CLCD_BASE
#define HAL_PCLK QS_MPS2_AN505_CLK_HZ
#define HAL_CORE_HZ QS_MPS2_AN505_CLK_HZ
#else
#define HAL_FPGAIO QS_MPS2_FPGAIO_BASE
#define HAL_SPI QS_MPS2_SPI_CLCD_BASE
#define HAL_PCLK QS_MPS2_PCLK_HZ
#define HAL_CORE_HZ 25000000u
#endif

static volatile uint32_t *fpgaio(uint32_t off) { return (volatile uint32_t *)(HAL_FPGAIO + off); }
#define CLK100HZ 0x14u
#define MISC 0x4Cu

/* ---- time ------------------------------------------------------------------------------------ */
static qs_mcu_systick st;
static qs_hal_time tm;

/* delay_us(us) against CLK100HZ: the delay took at least us by now_us, and the reference clock
 * agrees within 30 ms (both are QEMU's virtual clock; the slack covers host scheduling). */
static void delay_vs_ref(uint32_t us, const char *what)
{
    uint32_t c0 = *fpgaio(CLK100HZ);
    uint64_t t0 = tm.now_us(tm.ctx);
    tm.delay_us(tm.ctx, us);
    uint64_t t1 = tm.now_us(tm.ctx);
    uint32_t c1 = *fpgaio(CLK100HZ);
    uint32_t dt = (uint32_t)(t1 - t0), dref = (c1 - c0) * 10000u;
    fwt_check(dt >= us, what, dt, us);
    fwt_check(dref + 30000u >= dt && dt + 30000u >= dref, "time: now_us against the FPGAIO 100 Hz clock (us)", dt, dref);
}

static void test_time(void)
{
    fwt_check(qs_mcu_time_init(&st, QS_MCU_SYSTICK_BASE, HAL_CORE_HZ, &tm) == QS_OK, "time: init at the core clock (Hz)", HAL_CORE_HZ, 0);
    qs_mcu_systick bad;
    qs_hal_time bt;
    fwt_check(qs_mcu_time_init(&bad, QS_MCU_SYSTICK_BASE, 25500000u, &bt) == QS_ERANGE, "time: 25.5 MHz refused", 0, 0);
    fwt_check(qs_mcu_time_init(0, QS_MCU_SYSTICK_BASE, 25000000u, &bt) == QS_EINVAL, "time: NULL refused", 0, 0);
    uint64_t prev = tm.now_us(tm.ctx);
    uint32_t back = 0;
    for (int i = 0; i < 20000; i++) {
        uint64_t t = tm.now_us(tm.ctx);
        back += t < prev;
        prev = t;
    }
    fwt_check(back == 0, "time: 20000 readings monotonic (backward steps)", back, 0);
    delay_vs_ref(200000u, "time: delay_us(200 ms) took (us)");
    delay_vs_ref(1500000u, "time: delay_us(1.5 s), across counter wraps, took (us)");
}

/* ---- PL022 ------------------------------------------------------------------------------------ */
#define PL_RX_CAP (320u * 240u * 2u + 4096u)
static uint8_t pl_rx[PL_RX_CAP];
static qs_mps2_spi pl;
static qs_hal_spi spi;

static volatile uint32_t *ssp(uint32_t off) { return (volatile uint32_t *)(HAL_SPI + off); }

static void test_pl022(void)
{
    pl.base = HAL_SPI;
    pl.pclk_hz = HAL_PCLK;
    pl.loopback = true;
    pl.rx = pl_rx;
    pl.rx_cap = sizeof pl_rx;
    fwt_check(qs_mps2_spi_init(&pl, &spi) == QS_OK && spi.write_async == 0, "pl022: init", 0, 0);
    /* PCLK / 2 (12.5 MHz at 25 MHz): CPSDVSR 2, SCR 0. 1 MHz: the divisor is ceil(PCLK / 1 MHz)
     * made even (CPSDVSR is even), 26 at 25 MHz (961538 Hz), 20 at 20 MHz (1 MHz). */
    const uint32_t half = HAL_PCLK / 2u, need = HAL_PCLK / 1000000u + (HAL_PCLK % 1000000u != 0);
    const uint32_t div1 = need + (need & 1u);
    fwt_check(spi.configure(spi.ctx, half, 0) == QS_OK, "pl022: PCLK / 2 mode 0", pl.hz, half);
    fwt_check(pl.hz == half && (*ssp(0) & 0xFFFFu) == 0x0007u && *ssp(0x10) == 2u, "pl022: CR0 CPSR", *ssp(0), *ssp(0x10));
    fwt_check(spi.configure(spi.ctx, 1000000u, 3) == QS_OK && pl.hz == HAL_PCLK / div1, "pl022: 1 MHz mode 3 gives (Hz)", pl.hz, HAL_PCLK / div1);
    fwt_check((*ssp(0) & 0xFFu) == 0xC7u && ((*ssp(0) >> 8) + 1u) * *ssp(0x10) == div1, "pl022: CR0 SPO SPH, divisor", *ssp(0), div1);
    fwt_check(spi.configure(spi.ctx, 300u, 0) == QS_ERANGE, "pl022: 300 Hz refused", 0, 0);
    fwt_check(spi.configure(spi.ctx, 1000000u, 4) == QS_ERANGE, "pl022: mode 4 refused", 0, 0);
    fwt_check(spi.configure(spi.ctx, HAL_PCLK, 0) == QS_OK && pl.hz == half, "pl022: PCLK asked, PCLK / 2 the fastest", pl.hz, half);
    static uint8_t tx[1000];
    for (uint32_t i = 0; i < sizeof tx; i++) tx[i] = (uint8_t)(i * 7u + 3u);
    pl.rx_len = 0;
    qs_err e = spi.write(spi.ctx, tx, sizeof tx);
    uint32_t same = 0;
    for (uint32_t i = 0; i < sizeof tx && i < pl.rx_len; i++) same += pl_rx[i] == tx[i];
    fwt_check(e == QS_OK && pl.rx_len == sizeof tx && same == sizeof tx, "pl022: 1000 bytes looped back equal", (uint32_t)pl.rx_len, same);
    pl.rx_len = 0;
    e = spi.write(spi.ctx, tx + 5, 1);
    fwt_check(e == QS_OK && pl.rx_len == 1 && pl_rx[0] == tx[5], "pl022: one byte", (uint32_t)pl.rx_len, pl_rx[0]);
    fwt_check(spi.write(spi.ctx, tx, 0) == QS_EINVAL, "pl022: empty write refused", 0, 0);
    fwt_check((*ssp(0x0C) & 0x15u) == 0x01u, "pl022: idle after a write (TFE, not BSY, RX empty)", *ssp(0x0C), 0);
}

/* ---- GPIO (FPGAIO MISC) ------------------------------------------------------------------------ */
static qs_mps2_gpio gp;
static qs_hal_gpio gpio;

static void test_gpio(void)
{
    *fpgaio(MISC) = 1u << 1; /* SPI_nSS: another device's select, must survive */
    gp.fpgaio = HAL_FPGAIO;
    fwt_check(qs_mps2_gpio_init(&gp, &gpio) == QS_OK, "gpio: init", 0, 0);
    fwt_check((*fpgaio(MISC) & 0x5Bu) == 0x0Bu, "gpio: RESET, CS high, DC, BL low, SPI_nSS kept", *fpgaio(MISC), 0x0Bu);
    bool lv = false;
    fwt_check(gpio.set(gpio.ctx, QS_GPIO_DC, true) == QS_OK && (*fpgaio(MISC) & 0x10u) && gpio.get(gpio.ctx, QS_GPIO_DC, &lv) == QS_OK && lv,
          "gpio: DC high = CLCD_RS", *fpgaio(MISC), lv);
    fwt_check(gpio.set(gpio.ctx, QS_GPIO_BACKLIGHT, true) == QS_OK && (*fpgaio(MISC) & 0x40u), "gpio: backlight = CLCD_BL_CTRL", *fpgaio(MISC), 0);
    fwt_check(gpio.set(gpio.ctx, QS_GPIO_CS, false) == QS_OK && !(*fpgaio(MISC) & 1u), "gpio: CS low = CLCD_CS 0", *fpgaio(MISC), 0);
    fwt_check(gpio.set(gpio.ctx, QS_GPIO_RESET, false) == QS_OK && !(*fpgaio(MISC) & 8u), "gpio: RESET low", *fpgaio(MISC), 0);
    fwt_check(gpio.set(gpio.ctx, QS_GPIO_TE, true) == QS_ENOTSUP && gpio.get(gpio.ctx, QS_GPIO_TE, &lv) == QS_ENOTSUP, "gpio: no TE", 0, 0);
    fwt_check(gpio.set(gpio.ctx, QS_GPIO_COUNT, true) == QS_EINVAL, "gpio: bad line", 0, 0);
    fwt_check((*fpgaio(MISC) & 2u) != 0, "gpio: SPI_nSS untouched", *fpgaio(MISC), 0);
}

/* ---- a panel frame through the three backends -------------------------------------------------- */
typedef struct {
    uint32_t crc, bytes, writes, dc_low_bytes;
} tee_state;
static tee_state tee;
static qs_hal_spi tee_spi;

/* what the driver hands to the HAL: CRC, bytes, DC level at each write, then the PL022 */
static qs_err tee_write(void *ctx, const uint8_t *buf, size_t len)
{
    (void)ctx;
    bool dc = true;
    gpio.get(gpio.ctx, QS_GPIO_DC, &dc);
    tee.crc = fwt_crc_add(tee.crc, buf, len);
    tee.bytes += (uint32_t)len;
    tee.writes++;
    if (!dc) tee.dc_low_bytes += (uint32_t)len;
    return spi.write(spi.ctx, buf, len);
}
static qs_err tee_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    (void)ctx;
    return spi.configure(spi.ctx, hz, mode);
}

static qs_err render_pattern(void *user, const qs_fb *band)
{
    (void)user;
    return qs_panel_pattern(band, 7);
}

static void test_panel(void)
{
#if QS_CFG_PANEL_ST7789
    const qs_panel_module *mod = qs_panel_module_find("st7789:240x320");
    fwt_check(mod != 0, "panel: module st7789:240x320", 0, 0);
    if (!mod) return;
    tee_spi.ctx = 0, tee_spi.write = tee_write, tee_spi.write_async = 0, tee_spi.flush = 0;
    tee_spi.configure = tee_configure;
    tee.crc = fwt_crc_begin();
    pl.rx_len = 0;
    static qs_panel p;
    qs_panel_config cfg;
    cfg.module = *mod;
    cfg.rotation = QS_PANEL_ROT_0;
    cfg.spi_hz = 12500000u;
    uint64_t t0 = tm.now_us(tm.ctx);
    qs_err e = qs_panel_setup(&p, &cfg, &tee_spi, &gpio, &tm);
    if (e == QS_OK) e = qs_panel_init(&p);
    uint64_t t1 = tm.now_us(tm.ctx);
    fwt_check(e == QS_OK, "panel: init", (uint32_t)e, 0);
    fwt_check(t1 - t0 >= 240000u, "panel: init waited (us, >= 240000: reset 120 ms + sleep-out 120 ms)", (uint32_t)(t1 - t0), 240000u);
    static uint8_t band[QS_PANEL_BAND_BYTES(240, 16)];
    qs_panel_bands b;
    b.buf[0] = band, b.buf[1] = 0, b.buf_bytes = sizeof band, b.band_rows = 16;
    b.frame = QS_PANEL_BANDS_PANEL, b.dither = false;
    uint32_t before = tee.bytes;
    if (e == QS_OK) e = qs_panel_stream(&p, 0, &b, render_pattern, 0);
    fwt_check(e == QS_OK && tee.bytes - before == 11u + 240u * 320u * 2u, "panel: frame bytes (11 + W H 2)", tee.bytes - before, 11u + 240u * 320u * 2u);
    uint32_t crc_rx = fwt_crc_end(fwt_crc_add(fwt_crc_begin(), pl_rx, pl.rx_len < PL_RX_CAP ? pl.rx_len : PL_RX_CAP));
    fwt_check(pl.rx_len == tee.bytes && pl.rx_len == p.stats.bytes, "panel: every byte crossed the PL022", (uint32_t)pl.rx_len, p.stats.bytes);
    fwt_check(crc_rx == fwt_crc_end(tee.crc), "panel: CRC of the bytes through the PL022 = CRC of the driver's", crc_rx, fwt_crc_end(tee.crc));
    fwt_check(tee.dc_low_bytes == p.stats.commands, "panel: DC low for exactly the command bytes", tee.dc_low_bytes, p.stats.commands);
    fwt_check(qs_panel_backlight(&p, true) == QS_OK && (*fpgaio(MISC) & 0x40u), "panel: backlight on", *fpgaio(MISC), 0);
#else
    fwt_check(true, "panel: ST7789 compiled out, skipped", 0, 0);
#endif
}

/* ---- STM32F411 backend on RAM register blocks --------------------------------------------------- */
static uint32_t f_rcc[0x100 / 4], f_spi[0x40 / 4], f_pa[0x40 / 4], f_pb[0x40 / 4];

static void test_stm32(void)
{
    qs_stm32_spi s;
    qs_hal_spi h;
    s.rcc = (uintptr_t)f_rcc, s.spi = (uintptr_t)f_spi, s.sck_port = (uintptr_t)f_pa, s.mosi_port = (uintptr_t)f_pa;
    s.sck_pin = 5, s.mosi_pin = 7, s.pclk_hz = 84000000u;
    f_pa[0] = 0xA8000000u; /* MODER reset value of GPIOA (debug pins PA13..15) */
    fwt_check(qs_stm32_spi_init(&s, &h) == QS_OK, "stm32: spi init", 0, 0);
    fwt_check(f_rcc[0x44 / 4] == 1u << 12, "stm32: RCC APB2ENR SPI1EN", f_rcc[0x44 / 4], 1u << 12);
    fwt_check(f_pa[0] == (0xA8000000u | 2u << 10 | 2u << 14), "stm32: PA5, PA7 alternate, PA13..15 kept", f_pa[0], 0xA8000000u | 2u << 10 | 2u << 14);
    fwt_check(f_pa[0x20 / 4] == (5u << 20 | 5u << 28), "stm32: AFRL AF5 on PA5, PA7", f_pa[0x20 / 4], 5u << 20 | 5u << 28);
    fwt_check(f_pa[0x08 / 4] == (3u << 10 | 3u << 14), "stm32: OSPEEDR very high", f_pa[0x08 / 4], 0);
    fwt_check(h.configure(h.ctx, 42000000u, 0) == QS_OK && s.hz == 42000000u && f_spi[0] == 0x344u, "stm32: 42 MHz mode 0: CR1", f_spi[0], 0x344u);
    fwt_check(h.configure(h.ctx, 20000000u, 3) == QS_OK && s.hz == 10500000u && f_spi[0] == 0x357u, "stm32: 20 MHz mode 3: 10.5 MHz, CR1", f_spi[0], 0x357u);
    fwt_check(h.configure(h.ctx, 100000u, 0) == QS_ERANGE, "stm32: 100 kHz below pclk/256 refused", 0, 0);
    fwt_check(h.configure(h.ctx, 1000000u, 4) == QS_ERANGE, "stm32: mode 4 refused", 0, 0);
    f_spi[0x08 / 4] = 0x02u; /* SR: TXE, not BSY */
    static const uint8_t bytes[3] = {0x2A, 0x00, 0xEF};
    fwt_check(h.write(h.ctx, bytes, 3) == QS_OK && (f_spi[0x0C / 4] & 0xFFu) == 0xEFu, "stm32: write, DR holds the last byte", f_spi[0x0C / 4], 0xEFu);
    f_spi[0x08 / 4] = 0x80u; /* TXE never, BSY: a stuck controller */
    fwt_check(h.write(h.ctx, bytes, 1) == QS_EIO, "stm32: stuck TXE gives QS_EIO", 0, 0);
    qs_stm32_gpio g;
    qs_hal_gpio hg;
    g.rcc = (uintptr_t)f_rcc;
    for (int k = 0; k < QS_GPIO_COUNT; k++) g.port[k] = 0, g.pin[k] = QS_STM32_NO_PIN;
    g.port[QS_GPIO_DC] = (uintptr_t)f_pb, g.pin[QS_GPIO_DC] = 1;
    g.port[QS_GPIO_RESET] = (uintptr_t)f_pb, g.pin[QS_GPIO_RESET] = 2;
    g.port[QS_GPIO_BACKLIGHT] = (uintptr_t)f_pa, g.pin[QS_GPIO_BACKLIGHT] = 9;
    fwt_check(qs_stm32_gpio_init(&g, &hg) == QS_OK, "stm32: gpio init", 0, 0);
    fwt_check(f_pb[0] == (1u << 2 | 1u << 4), "stm32: PB1, PB2 outputs", f_pb[0], 1u << 2 | 1u << 4);
    fwt_check(f_pb[0x18 / 4] == 1u << 2, "stm32: RESET driven high last (BSRR)", f_pb[0x18 / 4], 1u << 2);
    fwt_check(f_pa[0x18 / 4] == 1u << (9 + 16), "stm32: backlight driven low (BSRR reset half)", f_pa[0x18 / 4], 1u << 25);
    fwt_check(hg.set(hg.ctx, QS_GPIO_DC, true) == QS_OK && f_pb[0x18 / 4] == 1u << 1, "stm32: DC high: BSRR set bit", f_pb[0x18 / 4], 1u << 1);
    fwt_check(hg.set(hg.ctx, QS_GPIO_DC, false) == QS_OK && f_pb[0x18 / 4] == 1u << 17, "stm32: DC low: BSRR reset bit", f_pb[0x18 / 4], 1u << 17);
    fwt_check(hg.set(hg.ctx, QS_GPIO_CS, false) == QS_ENOTSUP, "stm32: no CS pin", 0, 0);
    f_pb[0x14 / 4] = 1u << 2; /* ODR */
    bool lv = false;
    fwt_check(hg.get(hg.ctx, QS_GPIO_RESET, &lv) == QS_OK && lv, "stm32: get reads ODR", lv, 1);
    g.pin[QS_GPIO_CS] = 16;
    fwt_check(qs_stm32_gpio_init(&g, &hg) == QS_EINVAL, "stm32: pin 16 refused", 0, 0);
}

int main(void)
{
    test_time();
    test_pl022();
    test_gpio();
    test_panel();
    test_stm32();
    return fwt_check_end();
}
