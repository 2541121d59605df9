/* SPDX-License-Identifier: MIT */
/* qshade/hal.h - the small hardware interfaces the firmware drives (SPI, GPIO, time, CAN).
 *
 * Firmware code (panel drivers, the CAN node) only calls these function tables; backends in
 * hal/linux (spidev, libgpiod, SocketCAN), hal/mcu (Cortex-M) and hal/sim (the simulator)
 * fill them. No heap: a backend's state is the caller's `ctx`. Every call returns a qs_err
 * (QS_EIO for a failed transfer) and never blocks longer than its documented bound. */
#ifndef QSHADE_HAL_H
#define QSHADE_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- SPI: a write-only link to a panel (MOSI, SCK, optional CS) ---------------------------- */
typedef void (*qs_spi_done_fn)(void *user, qs_err result);

typedef struct {
    void *ctx;
    /* Send len bytes (any len >= 1; the backend chunks to its own limits). Blocking. */
    qs_err (*write)(void *ctx, const uint8_t *buf, size_t len);
    /* Optional (NULL if absent): start sending and return; done(user, result) is called once
     * when buf may be reused (possibly before write_async returns, possibly from an interrupt;
     * not at all if write_async returns an error). At most one transfer in flight. */
    qs_err (*write_async)(void *ctx, const uint8_t *buf, size_t len, qs_spi_done_fn done, void *user);
    /* Optional: wait until the async transfer in flight (if any) has completed. */
    qs_err (*flush)(void *ctx);
    /* Clock in Hz and SPI mode 0..3; QS_ERANGE if unsupported. */
    qs_err (*configure)(void *ctx, uint32_t hz, uint8_t mode);
} qs_hal_spi;

/* ---- GPIO: a few named output/input lines ------------------------------------------------- */
typedef enum {
    QS_GPIO_DC = 0,      /* data (1) / command (0) */
    QS_GPIO_RESET = 1,   /* panel reset, active low */
    QS_GPIO_BACKLIGHT = 2,
    QS_GPIO_CS = 3,      /* chip select, active low (if not driven by the SPI controller) */
    QS_GPIO_TE = 4,      /* tearing-effect input (optional) */
    QS_GPIO_COUNT
} qs_gpio_line;

typedef struct {
    void *ctx;
    /* Drive an output line; QS_ENOTSUP for a line the board does not have. */
    qs_err (*set)(void *ctx, qs_gpio_line line, bool level);
    /* Read a line (inputs, or the driven level of outputs). Optional (NULL). */
    qs_err (*get)(void *ctx, qs_gpio_line line, bool *level);
} qs_hal_gpio;

/* ---- time ---------------------------------------------------------------------------------- */
typedef struct {
    void *ctx;
    void (*delay_us)(void *ctx, uint32_t us); /* at least us microseconds */
    uint64_t (*now_us)(void *ctx);            /* monotonic microseconds */
} qs_hal_time;

/* ---- CAN (classic and FD frames) ------------------------------------------------------------ */
#define QS_CAN_FLAG_EXT 1u /* 29-bit identifier */
#define QS_CAN_FLAG_FD 2u  /* CAN FD frame (len up to 64) */
#define QS_CAN_FLAG_BRS 4u /* FD bit-rate switch */
#define QS_CAN_FLAG_ERR 8u /* error frame (receive only) */

typedef struct {
    uint32_t id;      /* 11 or 29 bits */
    uint8_t len;      /* 0..8 classic; 0..8, 12, 16, 20, 24, 32, 48, 64 FD */
    uint8_t flags;    /* QS_CAN_FLAG_* */
    uint8_t data[64];
} qs_can_frame;

typedef struct {
    void *ctx;
    /* Queue one frame for transmission; QS_ENOSPC if the queue is full (no blocking). */
    qs_err (*send)(void *ctx, const qs_can_frame *f);
    /* Take one received frame if one is pending (*got = true, *f filled), else *got = false.
     * Never blocks; QS_EIO for a bus or socket failure. */
    qs_err (*recv)(void *ctx, qs_can_frame *f, bool *got);
} qs_hal_can;

#ifdef __cplusplus
}
#endif

#endif
