/* SPDX-License-Identifier: MIT */
/* hal/sim/qshade_hal_sim.h - simulated SPI/GPIO/time backends (host only).
 *
 * qs_sim_hal: a virtual bus with a virtual clock. Every byte the driver sends is handed, with
 * the DC level it was sent at and its time on the wire, to a sink (the simulated panel,
 * sim/panel_sim.h, or a dump file). SPI bytes take 8 / hz seconds each; delay_us advances the
 * clock; nothing else does (rendering is free in virtual time). Optional asynchronous writes:
 * IMMEDIATE (sent and completed inside write_async) or DEFERRED (the bytes are read from the
 * caller's buffer only when the transfer completes: at flush, at the next bus operation or
 * when the clock passes its end), so a driver that reuses a buffer in flight shows it.
 * Misuse the HAL contract forbids (a second transfer or a GPIO change while one is in flight,
 * empty writes) is counted in `misuse`.
 *
 * qs_sim_tap: passes calls through to other HAL tables (e.g. hal/linux) and reports the same
 * events to a sink, timed by the wrapped clock: records what a real driver run sent.
 * qs_sim_dump: a sink writing the events to a file (QSPD format below), or only the raw bytes
 * (what MOSI carried, in order).
 *
 * QSPD file: "QSPD" then version byte 1; then records, integers little-endian:
 *   'B' dc:u8 t_ns:u64 ns_per_byte:u32 n:u32 bytes[n]   bytes sent with DC = dc
 *   'G' line:u8 level:u8 t_ns:u64                         GPIO output line (qs_gpio_line) set */
#ifndef QSHADE_HAL_SIM_H
#define QSHADE_HAL_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/hal.h"

typedef struct {
    void *user;
    /* n >= 1 bytes sent with DC at dc; byte i starts at t_ns + i * ns_per_byte */
    void (*bytes)(void *user, bool dc, const uint8_t *b, size_t n, uint64_t t_ns, uint32_t ns_per_byte);
    /* an output line was driven (also when the level does not change) */
    void (*gpio)(void *user, qs_gpio_line line, bool level, uint64_t t_ns);
} qs_sim_sink;

/* A sink that forwards to two sinks (either may be NULL). */
typedef struct {
    qs_sim_sink a, b, out;
} qs_sim_tee;
void qs_sim_tee_init(qs_sim_tee *t, const qs_sim_sink *a, const qs_sim_sink *b);

typedef enum { QS_SIM_ASYNC_OFF = 0, QS_SIM_ASYNC_IMMEDIATE = 1, QS_SIM_ASYNC_DEFERRED = 2 } qs_sim_async;

#define QS_SIM_MISUSE_OVERLAP 1u   /* write/write_async while a transfer is in flight */
#define QS_SIM_MISUSE_GPIO_BUSY 2u /* GPIO set while a transfer is in flight */
#define QS_SIM_MISUSE_EMPTY 4u     /* write of 0 bytes or NULL buffer */

#define QS_SIM_ALL_LINES ((1u << QS_GPIO_COUNT) - 1u)

typedef struct {
    qs_hal_spi spi;   /* the tables to hand to the driver (point into this struct) */
    qs_hal_gpio gpio;
    qs_hal_time time;
    qs_sim_sink sink;
    uint32_t lines;   /* bitmask of lines the board has (1 << qs_gpio_line); others: QS_ENOTSUP */
    bool level[QS_GPIO_COUNT];
    uint32_t hz;      /* SPI clock (configure sets it); 0 counts as 1 MHz */
    uint8_t mode;
    qs_sim_async async;
    size_t chunk_bytes;  /* if > 0: `chunks` counts ceil(n / chunk_bytes) per write (spidev bufsiz) */
    uint32_t fail_write_at; /* if > 0: the fail_write_at-th write (1-based) returns QS_EIO, sends nothing */
    uint64_t now_ns;     /* virtual clock */
    /* in flight (DEFERRED) */
    bool in_flight;
    const uint8_t *fl_buf;
    size_t fl_len;
    qs_spi_done_fn fl_done;
    void *fl_user;
    uint64_t fl_end_ns;
    /* counters */
    uint64_t bytes, writes, async_writes, chunks, gpio_sets, wire_ns, delay_ns;
    uint32_t misuse;     /* QS_SIM_MISUSE_* seen */
} qs_sim_hal;

/* Zero everything, clock 0, all lines low, hz (0 = 1 MHz), async OFF; fill h->spi/gpio/time
 * (h->spi.write_async and .flush are NULL while async is OFF). */
void qs_sim_hal_init(qs_sim_hal *h, const qs_sim_sink *sink, uint32_t lines, uint32_t hz);
/* Select the async mode; OFF removes write_async and flush from h->spi. */
void qs_sim_hal_set_async(qs_sim_hal *h, qs_sim_async mode);
/* Complete a transfer in flight (as flush). */
void qs_sim_hal_settle(qs_sim_hal *h);

typedef struct {
    const qs_hal_spi *in_spi;
    const qs_hal_gpio *in_gpio;
    const qs_hal_time *in_time;
    qs_sim_sink sink;
    uint32_t hz;
    bool dc;
    qs_hal_spi spi;   /* hand these to the driver */
    qs_hal_gpio gpio;
    qs_hal_time time;
} qs_sim_tap;

/* Wrap in_* (in_time->now_us times the events; write_async is passed through and reported when
 * started). hz: the clock for ns_per_byte (configure updates it). */
void qs_sim_tap_init(qs_sim_tap *t, const qs_hal_spi *in_spi, const qs_hal_gpio *in_gpio,
                     const qs_hal_time *in_time, const qs_sim_sink *sink, uint32_t hz);

typedef struct {
    void *file;     /* FILE * */
    bool raw;       /* only the bytes (what MOSI carried) */
    bool failed;    /* a write failed */
    uint64_t bytes; /* payload bytes recorded */
    qs_sim_sink sink;
} qs_sim_dump;

/* Create path (QSPD, or raw bytes if raw); 0, or -1 with a message in err. */
int qs_sim_dump_open(qs_sim_dump *d, const char *path, bool raw, char *err, size_t errlen);
/* Close; 0, or -1 if any write failed. Harmless on a closed dump. */
int qs_sim_dump_close(qs_sim_dump *d);

#endif
