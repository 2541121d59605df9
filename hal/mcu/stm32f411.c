/* SPDX-License-Identifier: MIT */
/* hal/mcu for the STM32F411 (RM0383): SPI1 as a transmit-only master, GPIO outputs through BSRR
 * (one atomic store per edge, no read-modify-write of ODR), the RCC clock enables. Built for the
 * Cortex-M4 target and linked into build/fw/stm32f411/panel.elf and panel-run.elf; the latter
 * runs on QEMU's netduinoplus2 (STM32F405: the same SPI1, RCC and GPIO addresses; QEMU models
 * the SPI block only). Register offsets and bits from RM0383 (SPI: 20.5, GPIO: 8.4, RCC: 6.3). */
#include "qshade_mcu.h"

/* RCC */
#define RCC_AHB1ENR 0x30u /* GPIOAEN 0 .. GPIOEEN 4, GPIOHEN 7 */
#define RCC_APB2ENR 0x44u /* SPI1EN 12 */
/* SPI */
#define SPI_CR1 0x00u /* CPHA 0, CPOL 1, MSTR 2, BR[5:3], SPE 6, LSBFIRST 7, SSI 8, SSM 9, DFF 11 */
#define SPI_SR 0x08u  /* RXNE 0, TXE 1, BSY 7 */
#define SPI_DR 0x0Cu
#define SR_TXE 0x02u
#define SR_BSY 0x80u
/* GPIO */
#define GPIO_MODER 0x00u   /* 2 bits a pin: 00 input, 01 output, 10 alternate */
#define GPIO_OSPEEDR 0x08u /* 11: very high */
#define GPIO_IDR 0x10u
#define GPIO_ODR 0x14u
#define GPIO_BSRR 0x18u    /* low half sets, high half resets */
#define GPIO_AFRL 0x20u    /* 4 bits a pin, pins 0..7; AFRH +0x24 for 8..15 */
#define AF_SPI1 5u

static inline volatile uint32_t *reg(uintptr_t base, uint32_t off)
{
    return (volatile uint32_t *)(base + off);
}

static inline void set_field(volatile uint32_t *r, uint32_t shift, uint32_t width, uint32_t v)
{
    uint32_t mask = ((1u << width) - 1u) << shift;
    *r = (*r & ~mask) | ((v << shift) & mask);
}

/* RCC AHB1ENR bit of a port base: (base - GPIOA) / 0x400 */
static void port_clock_on(uintptr_t rcc, uintptr_t port)
{
    uint32_t n = (uint32_t)((port - QS_STM32_GPIOA_BASE) / 0x400u);
    if (n < 8) *reg(rcc, RCC_AHB1ENR) |= 1u << n;
}

static qs_err stm32_spi_write(void *ctx, const uint8_t *buf, size_t len)
{
    const qs_stm32_spi *s = ctx;
    if (!buf || len == 0) return QS_EINVAL;
    volatile uint32_t *sr = reg(s->spi, SPI_SR);
    /* 8-bit access: with DFF = 0 a byte store to DR queues one frame */
    volatile uint8_t *dr = (volatile uint8_t *)reg(s->spi, SPI_DR);
    for (size_t i = 0; i < len; i++) {
        uint32_t spin = 0;
        while (!(*sr & SR_TXE))
            if (++spin > QS_MCU_SPIN_MAX) return QS_EIO;
        *dr = buf[i];
    }
    /* the last frame shifted out (RM0383 20.3.9: TXE, then BSY low) before DC may change */
    for (uint32_t spin = 0; !(*sr & SR_TXE) || (*sr & SR_BSY); spin++)
        if (spin > QS_MCU_SPIN_MAX) return QS_EIO;
    (void)*reg(s->spi, SPI_DR); /* clear RXNE / overrun: transmit-only, the RX side is unread */
    (void)*sr;
    return QS_OK;
}

static qs_err stm32_spi_configure(void *ctx, uint32_t hz, uint8_t mode)
{
    qs_stm32_spi *s = ctx;
    if (mode > 3 || hz == 0) return QS_ERANGE;
    uint32_t br = 0; /* f = pclk / 2^(br + 1), br 0..7: the first one <= hz */
    while (br < 7 && (s->pclk_hz >> (br + 1)) > hz) br++;
    if ((s->pclk_hz >> (br + 1)) > hz) return QS_ERANGE;
    volatile uint32_t *cr1 = reg(s->spi, SPI_CR1);
    *cr1 = 0; /* SPE off while reprogrammed */
    *cr1 = (1u << 9) | (1u << 8) | (br << 3) | (1u << 2) | ((mode & 2u) ? 2u : 0) | (mode & 1u);
    *cr1 |= 1u << 6; /* SPE */
    s->hz = s->pclk_hz >> (br + 1);
    return QS_OK;
}

static void pin_af(uintptr_t port, uint32_t pin, uint32_t af)
{
    set_field(reg(port, GPIO_MODER), 2 * pin, 2, 2u);
    set_field(reg(port, GPIO_OSPEEDR), 2 * pin, 2, 3u);
    set_field(reg(port, GPIO_AFRL + (pin >= 8 ? 4u : 0u)), 4 * (pin & 7u), 4, af);
}

qs_err qs_stm32_spi_init(qs_stm32_spi *s, qs_hal_spi *spi)
{
    if (!s || !spi || !s->rcc || !s->spi || !s->sck_port || !s->mosi_port || s->pclk_hz == 0) return QS_EINVAL;
    if (s->sck_pin > 15 || s->mosi_pin > 15) return QS_EINVAL;
    *reg(s->rcc, RCC_APB2ENR) |= 1u << 12;
    port_clock_on(s->rcc, s->sck_port);
    port_clock_on(s->rcc, s->mosi_port);
    pin_af(s->sck_port, s->sck_pin, AF_SPI1);
    pin_af(s->mosi_port, s->mosi_pin, AF_SPI1);
    s->hz = 0;
    spi->ctx = s;
    spi->write = stm32_spi_write;
    spi->write_async = 0;
    spi->flush = 0;
    spi->configure = stm32_spi_configure;
    return QS_OK;
}

static qs_err stm32_gpio_set(void *ctx, qs_gpio_line line, bool level)
{
    const qs_stm32_gpio *g = ctx;
    if ((unsigned)line >= QS_GPIO_COUNT || line == QS_GPIO_TE) return QS_EINVAL;
    if (g->pin[line] == QS_STM32_NO_PIN) return QS_ENOTSUP;
    *reg(g->port[line], GPIO_BSRR) = 1u << (g->pin[line] + (level ? 0u : 16u));
    return QS_OK;
}

static qs_err stm32_gpio_get(void *ctx, qs_gpio_line line, bool *level)
{
    const qs_stm32_gpio *g = ctx;
    if (!level || (unsigned)line >= QS_GPIO_COUNT) return QS_EINVAL;
    if (g->pin[line] == QS_STM32_NO_PIN) return QS_ENOTSUP;
    uint32_t r = *reg(g->port[line], line == QS_GPIO_TE ? GPIO_IDR : GPIO_ODR);
    *level = (r >> g->pin[line]) & 1u;
    return QS_OK;
}

qs_err qs_stm32_gpio_init(qs_stm32_gpio *g, qs_hal_gpio *gpio)
{
    if (!g || !gpio || !g->rcc) return QS_EINVAL;
    for (int k = 0; k < QS_GPIO_COUNT; k++)
        if (g->pin[k] != QS_STM32_NO_PIN && (g->pin[k] > 15 || !g->port[k])) return QS_EINVAL;
    for (int k = 0; k < QS_GPIO_COUNT; k++) {
        if (g->pin[k] == QS_STM32_NO_PIN) continue;
        port_clock_on(g->rcc, g->port[k]);
        if (k == QS_GPIO_TE) {
            set_field(reg(g->port[k], GPIO_MODER), 2u * g->pin[k], 2, 0u);
            continue;
        }
        /* the level first (BSRR), then the pin to output: no glitch on RESET or CS */
        bool high = k == QS_GPIO_RESET || k == QS_GPIO_CS;
        *reg(g->port[k], GPIO_BSRR) = 1u << (g->pin[k] + (high ? 0u : 16u));
        set_field(reg(g->port[k], GPIO_MODER), 2u * g->pin[k], 2, 1u);
    }
    gpio->ctx = g;
    gpio->set = stm32_gpio_set;
    gpio->get = stm32_gpio_get;
    return QS_OK;
}
