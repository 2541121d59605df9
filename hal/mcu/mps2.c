/* SPDX-License-Identifier: MIT */
/* hal/mcu for QEMU's MPS2 boards (mps2-an385 Cortex-M3, an386 M4, an500 M7): the ARM PL022
 * (PrimeCell SSP, DDI 0194) wired to the board's LCD connector, and the LCD control lines in the
 * FPGAIO MISC register. QEMU 7.2 models both: the PL022 with its 8-entry FIFOs and loopback
 * (no line timing: a byte moves from TX to RX at once, and TX stalls while RX is full), MISC as
 * a plain read/write register (no pins behind it). */
#include "qshade_mcu.h"

/* PL022 */
#define SSP_CR0 0x00u  /* DSS[3:0] = bits - 1, FRF[5:4] = 0 Motorola, SPO 6, SPH 7, SCR[15:8] */
#define SSP_CR1 0x04u  /* LBM 0, SSE 1, MS 2 (0 = master) */
#define SSP_DR 0x08u
#define SSP_SR 0x0Cu   /* TFE 0, TNF 1, RNE 2, RFF 3, BSY 4 */
#define SSP_CPSR 0x10u /* CPSDVSR, even, 2..254 */
#define SR_TFE 0x01u
#define SR_TNF 0x02u
#define SR_RNE 0x04u
#define SR_BSY 0x10u
#define CR1_LBM 0x01u
#define CR1_SSE 0x02u
/* FPGAIO */
#define FPGAIO_MISC 0x4Cu

static inline volatile uint32_t *reg(uintptr_t base, uint32_t off)
{
    return (volatile uint32_t *)(base + off);
}

/* Empty the RX FIFO (at most 8 entries), keeping the bytes if the caller gave room. */
static void drain_rx(qs_mps2_spi *s)
{
    for (int k = 0; k < 8 && (*reg(s->base, SSP_SR) & SR_RNE); k++) {
        uint8_t b = (uint8_t)(*reg(s->base, SSP_DR) & 0xFFu);
        if (s->rx && s->rx_len < s->rx_cap) s->rx[s->rx_len] = b;
        s->rx_len++;
    }
}

static qs_err pl022_write(void *ctx, const uint8_t *buf, size_t len)
{
    qs_mps2_spi *s = ctx;
    if (!buf || len == 0) return QS_EINVAL;
    for (size_t i = 0; i < len; i++) {
        uint32_t spin = 0;
        while (!(*reg(s->base, SSP_SR) & SR_TNF)) { /* TX FIFO full: let RX move it on */
            drain_rx(s);
            if (++spin > QS_MCU_SPIN_MAX) return QS_EIO;
        }
        *reg(s->base, SSP_DR) = buf[i];
        drain_rx(s);
    }
    /* the last frame shifted out: TX empty and the engine idle, RX emptied behind it */
    for (uint32_t spin = 0;; spin++) {
        drain_rx(s);
        uint32_t sr = *reg(s->base, SSP_SR);
        if ((sr & SR_TFE) && !(sr & SR_BSY)) break;
        if (spin > QS_MCU_SPIN_MAX) return QS_EIO;
    }
    drain_rx(s);
    return QS_OK;
}

static qs_err pl022_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    qs_mps2_spi *s = ctx;
    if (mode > 3 || hz == 0) return QS_ERANGE;
    /* the smallest divisor CPSDVSR * (1 + SCR) >= ceil(pclk / hz): the fastest clock <= hz */
    uint32_t need = s->pclk_hz / hz + (s->pclk_hz % hz != 0);
    if (need > 254u * 256u) return QS_ERANGE;
    uint32_t best_cps = 254, best_scr = 255, best = 254u * 256u;
    for (uint32_t cps = 2; cps <= 254; cps += 2) {
        uint32_t scr1 = need / cps + (need % cps != 0); /* 1 + SCR >= 1 */
        if (scr1 == 0) scr1 = 1;
        if (scr1 > 256) continue;
        if (cps * scr1 < best) best = cps * scr1, best_cps = cps, best_scr = scr1 - 1;
    }
    *reg(s->base, SSP_CR1) = 0; /* disabled while reprogrammed */
    *reg(s->base, SSP_CPSR) = best_cps;
    *reg(s->base, SSP_CR0) = (best_scr << 8) | ((mode & 2u) ? 1u << 6 : 0) | ((mode & 1u) ? 1u << 7 : 0) | 7u;
    *reg(s->base, SSP_CR1) = CR1_SSE | (s->loopback ? CR1_LBM : 0);
    s->hz = s->pclk_hz / best;
    drain_rx(s);
    return QS_OK;
}

qs_err qs_mps2_spi_init(qs_mps2_spi *s, qs_hal_spi *spi)
{
    if (!s || !spi || !s->base || s->pclk_hz == 0) return QS_EINVAL;
    s->rx_len = 0;
    s->hz = 0;
    *reg(s->base, SSP_CR1) = 0;
    spi->ctx = s;
    spi->write = pl022_write;
    spi->write_async = 0;
    spi->flush = 0;
    spi->configure = pl022_configure;
    return QS_OK;
}

/* line -> MISC bit, or -1 */
static int misc_bit(qs_gpio_line line)
{
    switch (line) {
    case QS_GPIO_DC: return QS_MPS2_MISC_CLCD_RS;
    case QS_GPIO_RESET: return QS_MPS2_MISC_CLCD_RESET;
    case QS_GPIO_BACKLIGHT: return QS_MPS2_MISC_CLCD_BL;
    case QS_GPIO_CS: return QS_MPS2_MISC_CLCD_CS;
    default: return -1;
    }
}

static qs_err mps2_gpio_set(void *ctx, qs_gpio_line line, bool level)
{
    const qs_mps2_gpio *g = ctx;
    int b = misc_bit(line);
    if (b < 0) return (unsigned)line < QS_GPIO_COUNT ? QS_ENOTSUP : QS_EINVAL;
    volatile uint32_t *misc = reg(g->fpgaio, FPGAIO_MISC);
    uint32_t v = *misc; /* read-modify-write: MISC also holds other devices' selects */
    *misc = level ? v | (1u << b) : v & ~(1u << b);
    return QS_OK;
}

static qs_err mps2_gpio_get(void *ctx, qs_gpio_line line, bool *level)
{
    const qs_mps2_gpio *g = ctx;
    int b = misc_bit(line);
    if (!level) return QS_EINVAL;
    if (b < 0) return (unsigned)line < QS_GPIO_COUNT ? QS_ENOTSUP : QS_EINVAL;
    *level = (*reg(g->fpgaio, FPGAIO_MISC) >> b) & 1u;
    return QS_OK;
}

qs_err qs_mps2_gpio_init(qs_mps2_gpio *g, qs_hal_gpio *gpio)
{
    if (!g || !gpio || !g->fpgaio) return QS_EINVAL;
    gpio->ctx = g;
    gpio->set = mps2_gpio_set;
    gpio->get = mps2_gpio_get;
    mps2_gpio_set(g, QS_GPIO_RESET, true);
    mps2_gpio_set(g, QS_GPIO_CS, true);
    mps2_gpio_set(g, QS_GPIO_BACKLIGHT, false);
    mps2_gpio_set(g, QS_GPIO_DC, false);
    return QS_OK;
}
