/* SPDX-License-Identifier: MIT */
/* hal/mcu - Cortex-M backends of the HAL tables (qshade/hal.h): time from SysTick, SPI and GPIO
 * for the STM32F411 (SPI1, GPIO ODR/BSRR; run by `make firmware-test` on QEMU's netduinoplus2,
 * an STM32F405 whose SPI1 is modelled, RCC and GPIO not) and for QEMU's MPS2 boards (PL022 SPI,
 * the FPGAIO MISC lines of the board's LCD connector; run by `make firmware-test`).
 *
 * Freestanding C11 like the firmware: integer only, no heap, no libc. A backend's state is the
 * caller's struct (the table's ctx). Registers are reached through the base addresses held in
 * that state, so a test can point a backend at a register block in RAM. Every wait on a status
 * flag is bounded by QS_MCU_SPIN_MAX polls and then fails with QS_EIO. Only blocking writes:
 * write_async and flush are NULL (the panel driver then sends band by band, single-buffered;
 * a DMA backend would add them). */
#ifndef QSHADE_HAL_MCU_H
#define QSHADE_HAL_MCU_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/hal.h"

/* Polls of a status flag before a transfer is declared stuck (QS_EIO): at least 1e6 core
 * cycles, > 100 ms at 8 MHz SPI for one byte's worth of FIFO space, far above any real wait. */
#define QS_MCU_SPIN_MAX 1000000u

/* ---- time: SysTick as a free-running 24-bit down counter (no interrupt) --------------------- */
typedef struct {
    uintptr_t base;        /* SysTick registers: 0xE000E010 (QS_MCU_SYSTICK_BASE) */
    uint32_t ticks_per_us; /* core_hz / 10^6 */
    uint32_t last;         /* counter value at the previous reading */
    uint32_t rem;          /* ticks not yet counted as a whole microsecond, < ticks_per_us */
    uint64_t us;           /* microseconds since qs_mcu_time_init */
} qs_mcu_systick;

#define QS_MCU_SYSTICK_BASE 0xE000E010u

/* Start SysTick at the core clock (CLKSOURCE = 1), reload 2^24 - 1, no interrupt, and fill t.
 * core_hz: a whole number of MHz, 1..1000 MHz, else QS_ERANGE; QS_EINVAL for NULLs.
 * now_us is monotonic and exact to one tick as long as it (or delay_us, which polls it) is
 * called at least once per 2^24 core cycles (99.9 ms at 168 MHz, 671 ms at 25 MHz); each longer
 * gap loses whole counter periods (time then runs slow, never backwards). delay_us(us) waits at
 * least us microseconds (up to 2^32 - 1). */
qs_err qs_mcu_time_init(qs_mcu_systick *st, uintptr_t base, uint32_t core_hz, qs_hal_time *t);

/* ---- MPS2 (QEMU mps2-an385 / an386 / an500 / an505): PL022 SPI + FPGAIO MISC lines ----------- */
#define QS_MPS2_SPI_CLCD_BASE 0x40021000u /* the PL022 wired to the LCD connector */
#define QS_MPS2_FPGAIO_BASE 0x40028000u   /* MISC at +0x4C: the LCD's control lines */
#define QS_MPS2_PCLK_HZ 25000000u         /* SSPCLK = the 25 MHz peripheral clock */
/* mps2-an505 (Cortex-M33, SSE-200): the same PL022 and FPGAIO blocks elsewhere, given at their
 * Secure aliases (Non-secure: 0x40206000, 0x40302000); MISC's LCD bits as on AN385 */
#define QS_MPS2_AN505_SPI_CLCD_BASE 0x50206000u /* SSP0, the CLCD's PL022 */
#define QS_MPS2_AN505_FPGAIO_BASE 0x50302000u
#define QS_MPS2_AN505_CLK_HZ 20000000u /* core (SysTick) and peripheral clock */

typedef struct {
    uintptr_t base;      /* PL022 registers */
    uint32_t pclk_hz;    /* SSPCLK */
    bool loopback;       /* CR1.LBM: TX looped to RX inside the PL022 (tests) */
    uint8_t *rx;         /* optional: the bytes received (loopback: those sent) are stored */
    size_t rx_cap, rx_len; /* here up to rx_cap (rx_len counts every byte received) */
    uint32_t hz;         /* the clock configure() set: pclk / (CPSDVSR * (1 + SCR)) */
} qs_mps2_spi;

/* Fill spi (the table) for the PL022 at s->base (set base, pclk_hz, loopback, rx first); the
 * controller stays disabled until configure(). QS_EINVAL for NULLs or pclk_hz == 0.
 * configure(hz, mode): 8-bit Motorola frames, SPO/SPH from mode, the fastest clock <= hz
 * (CPSDVSR even 2..254, SCR 0..255); QS_ERANGE for mode > 3 or hz below pclk / 65024.
 * write(): fills the 8-entry TX FIFO, drains the RX FIFO as it goes (a PL022 stalls with a full
 * RX FIFO) and returns once the last bit left (TFE and not BSY). */
qs_err qs_mps2_spi_init(qs_mps2_spi *s, qs_hal_spi *spi);

/* FPGAIO MISC bits (AN385 / AN386 / AN500): CLCD_CS 0, SPI_nSS 1, CLCD_RESET 3, CLCD_RS 4
 * (the panel's D/C), CLCD_RD 5, CLCD_BL_CTRL 6. */
#define QS_MPS2_MISC_CLCD_CS 0u
#define QS_MPS2_MISC_CLCD_RESET 3u
#define QS_MPS2_MISC_CLCD_RS 4u
#define QS_MPS2_MISC_CLCD_BL 6u

typedef struct {
    uintptr_t fpgaio; /* FPGAIO base; the lines are bits of MISC (+0x4C), read-modify-write */
} qs_mps2_gpio;

/* Fill gpio for the MPS2 LCD lines: DC = CLCD_RS, RESET = CLCD_RESET, BACKLIGHT = CLCD_BL_CTRL,
 * CS = CLCD_CS (levels are electrical: CS low selects); TE: QS_ENOTSUP. Drives RESET and CS
 * high, BACKLIGHT and DC low. QS_EINVAL for NULLs. get() reads the driven level back. */
qs_err qs_mps2_gpio_init(qs_mps2_gpio *g, qs_hal_gpio *gpio);

/* ---- STM32F411 (RM0383): SPI1 on PA5 (SCK) / PA7 (MOSI), AF5; GPIO lines by ODR/BSRR -------- */
#define QS_STM32_RCC_BASE 0x40023800u
#define QS_STM32_SPI1_BASE 0x40013000u
#define QS_STM32_GPIOA_BASE 0x40020000u
#define QS_STM32_GPIOB_BASE 0x40020400u
#define QS_STM32_GPIO_PORT(n) (QS_STM32_GPIOA_BASE + 0x400u * (n)) /* A = 0 .. E = 4, H = 7 */
#define QS_STM32_NO_PIN 0xFFu

typedef struct {
    uintptr_t rcc, spi, sck_port, mosi_port; /* register bases (the defaults above) */
    uint8_t sck_pin, mosi_pin;               /* 5 and 7 on GPIOA for SPI1 */
    uint32_t pclk_hz;                        /* APB2 clock: 16 MHz after reset (HSI), 84..100 MHz */
    uint32_t hz;                             /* the clock configure() set: pclk / 2^(BR + 1) */
} qs_stm32_spi;

/* Fill spi for SPI1 with the bases and pins in s (RCC clocks for SPI1 and both ports are
 * enabled, the pins put in AF5, very high speed). configure(hz, mode): master, 8-bit, MSB
 * first, software NSS, CPOL/CPHA from mode, the fastest clock <= hz (prescaler 2..256);
 * QS_ERANGE for mode > 3 or hz < pclk / 256. write(): TXE before each byte, then TXE and not
 * BSY (the last bit sent before the caller may toggle DC). QS_EINVAL for NULLs, bad pins. */
qs_err qs_stm32_spi_init(qs_stm32_spi *s, qs_hal_spi *spi);

typedef struct {
    uintptr_t rcc;
    uintptr_t port[QS_GPIO_COUNT]; /* GPIOx base per line (qs_gpio_line order) */
    uint8_t pin[QS_GPIO_COUNT];    /* 0..15, or QS_STM32_NO_PIN for a line the board lacks */
} qs_stm32_gpio;

/* Fill gpio: outputs (push-pull) for DC, RESET, BACKLIGHT, CS, an input for TE; RESET and CS
 * start high, DC and BACKLIGHT low (BSRR, one store, no read-modify-write); the ports' RCC
 * clocks enabled. set() on a line without a pin: QS_ENOTSUP; set() on TE: QS_EINVAL. get()
 * reads IDR (TE) or ODR (outputs). QS_EINVAL for NULLs or a pin > 15. */
qs_err qs_stm32_gpio_init(qs_stm32_gpio *g, qs_hal_gpio *gpio);

#endif
