/* SPDX-License-Identifier: MIT */
/* qshade/panel.h - SPI panel drivers (ST7789, ILI9341, GC9A01) and band streaming.
 *
 * Model: Zephyr's display API (a driver vtable + a buffer descriptor whose units are stated)
 * and LVGL's flush callback. A qs_panel drives one MIPI-DCS controller through the HAL
 * (qshade/hal.h): 4-wire SPI (MOSI, SCK, optional CS) plus a DC line (0 = command byte,
 * 1 = parameter or pixel bytes) and an optional RESET line. Pixels go on the wire as RGB565
 * big-endian (COLMOD 0x55), the byte order of QS_FMT_RGB565_BE.
 *
 * Geometry. A controller has a frame memory (GRAM) of gram_w x gram_h pixels in its native
 * orientation (ST7789 and ILI9341 240x320, GC9A01 240x240). A module shows the GRAM rectangle
 * [x_offset, x_offset + width) x [y_offset, y_offset + height) on its glass (e.g. 135x240
 * ST7789 modules at (52, 40)), optionally mirrored by its wiring. Rotation R (0/90/180/270)
 * turns the image R degrees clockwise on the glass: the logical frame is width x height for
 * 0/180 and height x width for 90/270, logical pixel (0, 0) is the top-left corner of the
 * upright image. The driver picks MADCTL (MY, MX, MV, BGR) and the CASET/RASET offsets so
 * that logical pixel (x, y) of every write lands where the viewer sees (x, y).
 *
 * Memory: no heap. A qs_panel is sizeof(qs_panel) bytes of caller state (96 B on Cortex-M,
 * 128 B on x86-64); pixels come from caller buffers (see qs_panel_stream). Every call is bounded:
 * O(bytes sent) plus the waits stated below (reset 120 ms, sleep-out 120 ms).
 * Thread/IRQ: a panel is used from one thread; the async SPI completion may run in an ISR and
 * touches only `busy` and `async_err`. */
#ifndef QSHADE_PANEL_H
#define QSHADE_PANEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fb.h"
#include "qshade/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- MIPI DCS commands the drivers send --------------------------------------------------- */
#define QS_DCS_NOP 0x00u
#define QS_DCS_SWRESET 0x01u
#define QS_DCS_SLPIN 0x10u
#define QS_DCS_SLPOUT 0x11u
#define QS_DCS_NORON 0x13u
#define QS_DCS_INVOFF 0x20u
#define QS_DCS_INVON 0x21u
#define QS_DCS_DISPOFF 0x28u
#define QS_DCS_DISPON 0x29u
#define QS_DCS_CASET 0x2Au
#define QS_DCS_RASET 0x2Bu
#define QS_DCS_RAMWR 0x2Cu
#define QS_DCS_MADCTL 0x36u
#define QS_DCS_COLMOD 0x3Au
/* MADCTL bits */
#define QS_MADCTL_MY 0x80u  /* row address order: physical row = gram_h - 1 - row */
#define QS_MADCTL_MX 0x40u  /* column address order: physical column = gram_w - 1 - column */
#define QS_MADCTL_MV 0x20u  /* row/column exchange: CASET addresses rows, RASET columns */
#define QS_MADCTL_ML 0x10u  /* refresh order (not used) */
#define QS_MADCTL_BGR 0x08u /* colour filter order BGR */
#define QS_COLMOD_RGB565 0x55u

/* Waits the drivers keep (datasheets: RESX low >= 10 us; 5 ms after reset before a command,
 * 120 ms before SLPOUT; 5 ms after SLPOUT before a command, 120 ms before SLPIN; this driver
 * waits the full 120 ms after SLPOUT, as the ILI9341 loads its factory values meanwhile). */
#define QS_PANEL_RESET_LOW_US 20u
#define QS_PANEL_RESET_WAIT_MS 120u
#define QS_PANEL_SLEEP_WAIT_MS 120u

typedef enum { QS_PANEL_ROT_0 = 0, QS_PANEL_ROT_90 = 1, QS_PANEL_ROT_180 = 2, QS_PANEL_ROT_270 = 3 } qs_panel_rotation;

typedef struct qs_panel qs_panel;

/* ---- the driver vtable (Zephyr's display_driver_api) ---------------------------------------
 * The three controllers share one MIPI-DCS implementation (qs_panel_dcs_api) and differ in
 * data: GRAM size and the init table. A board-specific controller can supply its own api. */
typedef struct {
    qs_err (*init)(qs_panel *p);       /* reset, init table, COLMOD, MADCTL, INV, NORON, DISPON */
    /* CASET/RASET for the logical rectangle [x0, x1] x [y0, y1] (inclusive), then RAMWR; DC is
     * left high so pixel bytes may follow. */
    qs_err (*set_window)(qs_panel *p, uint16_t x0, uint16_t y0, uint16_t x1, uint16_t y1);
    qs_err (*set_rotation)(qs_panel *p, qs_panel_rotation r); /* MADCTL, offsets */
    qs_err (*display)(qs_panel *p, bool on);                   /* DISPON / DISPOFF */
    qs_err (*sleep)(qs_panel *p, bool on);                     /* SLPIN / SLPOUT + 120 ms */
    qs_err (*invert)(qs_panel *p, bool on);                    /* INVON / INVOFF */
} qs_panel_api;

/* Init table encoding (bytes): entries `cmd, n, delay_ms, p[0] .. p[n-1]`; delay_ms (0..255)
 * is waited after the entry's parameters. n <= 16. */
typedef struct {
    const char *name;            /* "st7789", "ili9341", "gc9a01" */
    const qs_panel_api *api;
    uint16_t gram_w_px, gram_h_px; /* frame memory, native orientation */
    const uint8_t *init_seq;     /* sent after the reset, before COLMOD/MADCTL/INV/DISPON */
    uint16_t init_len;           /* bytes in init_seq */
    uint8_t dispon_wait_ms;      /* wait after DISPON */
} qs_panel_driver;

extern const qs_panel_api qs_panel_dcs_api;
extern const qs_panel_driver qs_panel_st7789;  /* QS_CFG_PANEL_ST7789 */
extern const qs_panel_driver qs_panel_ili9341; /* QS_CFG_PANEL_ILI9341 */
extern const qs_panel_driver qs_panel_gc9a01;  /* QS_CFG_PANEL_GC9A01 */

/* ---- a module: controller + glass --------------------------------------------------------- */
typedef struct {
    const qs_panel_driver *drv;
    uint16_t width_px, height_px;       /* visible area, native orientation */
    uint16_t x_offset_px, y_offset_px;  /* first visible GRAM column / row, native */
    bool mirror_x, mirror_y; /* the glass shows the visible area mirrored (module wiring);
                                the driver compensates in MADCTL */
    bool bgr;                /* colour filter order BGR: MADCTL BGR bit set */
    bool invert;             /* send INVON (IPS glass that inverts, most ST7789 modules) */
    uint8_t spi_mode;        /* 0..3 (some CS-less ST7789 modules need 3) */
} qs_panel_module;

/* Known modules (name "st7789:240x320" etc.), QS_PANEL_MODULE_COUNT entries; the ones whose
 * controller is compiled out have drv == NULL. */
typedef struct {
    const char *name;
    qs_panel_module m;
} qs_panel_module_entry;
#define QS_PANEL_MODULE_COUNT 6
extern const qs_panel_module_entry qs_panel_modules[QS_PANEL_MODULE_COUNT];
/* The module named `name` (exact, e.g. "st7789:135x240"), or NULL. O(entries * length). */
const qs_panel_module *qs_panel_module_find(const char *name);

/* ---- the panel ------------------------------------------------------------------------------ */
typedef struct {
    uint32_t bytes;    /* bytes handed to the SPI HAL (commands, parameters, pixels) */
    uint32_t writes;   /* SPI HAL calls (write or write_async): transactions at the HAL */
    uint32_t commands; /* command bytes (DC low) */
    uint32_t bands;    /* bands rendered by qs_panel_stream (all four wrap modulo 2^32) */
} qs_panel_stats;

typedef struct {
    qs_panel_module module;
    qs_panel_rotation rotation;
    uint32_t spi_hz;           /* SPI clock; 0 = leave the HAL's setting */
} qs_panel_config;

struct qs_panel {
    const qs_panel_driver *drv;
    qs_panel_module module;
    qs_panel_rotation rotation;
    uint32_t spi_hz_cfg;          /* qs_panel_config.spi_hz */
    const qs_hal_spi *spi;
    const qs_hal_gpio *gpio;
    const qs_hal_time *time;
    uint16_t width_px, height_px; /* logical frame, after rotation */
    uint16_t col0, row0;          /* GRAM address (CASET, RASET units) of logical (0, 0) */
    uint16_t win[4];              /* last window sent (logical x0, y0, x1, y1) */
    uint8_t madctl;
    uint8_t dc;                   /* DC level driven last, 0xFF unknown */
    bool ready, win_valid, display_on, asleep, inverted;
    volatile bool busy;           /* async transfer in flight */
    volatile qs_err async_err;
    qs_spi_done_fn user_done;     /* qs_panel_write_async's callback */
    void *user_done_arg;
    qs_panel_stats stats;
};

/* Describe the panel (no I/O): validate cfg (QS_EINVAL for NULLs, a NULL driver or HAL write;
 * QS_ERANGE for a rotation > 270, an empty or out-of-GRAM visible area), compute MADCTL and
 * offsets. Then qs_panel_init() talks to the hardware. */
qs_err qs_panel_setup(qs_panel *p, const qs_panel_config *cfg, const qs_hal_spi *spi,
                      const qs_hal_gpio *gpio, const qs_hal_time *time);

/* Configure SPI (cfg spi_hz, module spi_mode), drive CS low if the board has it, reset
 * (RESET line: high, low 20 us, high, wait 120 ms; without one: 120 ms, SWRESET, 120 ms), the
 * driver's table (SLPOUT + 120 ms, vendor registers), COLMOD 0x55, MADCTL, INVON/INVOFF,
 * NORON, DISPON + the driver's wait. The backlight stays off (GRAM holds garbage until the
 * first frame): call qs_panel_backlight(p, true) after it. About 250 ms. QS_EIO (or the HAL's
 * error) if a transfer or line fails: the panel is then not ready and the backlight off. */
qs_err qs_panel_init(qs_panel *p);

/* MADCTL for rotation r and new offsets; the logical size swaps for 90/270. */
qs_err qs_panel_set_rotation(qs_panel *p, qs_panel_rotation r);
qs_err qs_panel_display(qs_panel *p, bool on);
qs_err qs_panel_sleep(qs_panel *p, bool on); /* waits 120 ms */
qs_err qs_panel_invert(qs_panel *p, bool on);
/* Drive the backlight line; QS_ENOTSUP if the board has none. */
qs_err qs_panel_backlight(qs_panel *p, bool on);
/* DISPOFF, SLPIN (+120 ms), backlight off: leave the panel dark and asleep. */
qs_err qs_panel_shutdown(qs_panel *p);

typedef struct {
    uint16_t x, y, w, h; /* pixels, logical coordinates */
} qs_panel_rect;

/* Buffer descriptor (Zephyr's display_buffer_descriptor, with the unit in every name). */
typedef struct {
    uint32_t buf_size_bytes; /* bytes readable at buf */
    uint16_t width_px;       /* pixels per row to write */
    uint16_t height_px;      /* rows */
    uint32_t pitch_bytes;    /* BYTES between row starts; 0 = width_px * 2 (packed) */
} qs_panel_buf_desc;

/* Write an RGB565 big-endian rectangle at logical (x, y) (LVGL's flush_cb): window, RAMWR,
 * the pixels (one SPI write if packed, else one per row). QS_ERANGE outside the panel,
 * QS_ENOSPC if buf_size_bytes is short, QS_EPROTO before qs_panel_init. */
qs_err qs_panel_write(qs_panel *p, uint16_t x, uint16_t y, const qs_panel_buf_desc *d,
                      const uint8_t *buf);
/* As qs_panel_write but returns once the pixels are in flight (packed buffers only, else
 * QS_EINVAL); done(user, result) is called once when buf may be reused (LVGL: call
 * lv_display_flush_ready there). Without write_async in the HAL it writes blocking and calls
 * done before returning. Every other panel call first waits for the transfer. */
qs_err qs_panel_write_async(qs_panel *p, uint16_t x, uint16_t y, const qs_panel_buf_desc *d,
                            const uint8_t *buf, qs_spi_done_fn done, void *user);
/* Wait for an async transfer in flight (if any); its result. */
qs_err qs_panel_wait(qs_panel *p);

/* Fill a logical rectangle with one colour, sending scratch (>= 2 bytes, even) repeatedly. */
qs_err qs_panel_fill(qs_panel *p, const qs_panel_rect *r, uint8_t red, uint8_t green,
                     uint8_t blue, uint8_t *scratch, size_t scratch_bytes);

/* ---- band streaming (u8g2 pages / LVGL partial buffers) ------------------------------------
 * The frame (or a dirty rectangle of it) is rendered band by band into one or two caller
 * buffers and each band is sent as soon as it is rendered, all under one RAMWR. With two
 * buffers and a HAL with write_async + flush, band k+1 is rendered while band k is on the
 * wire. RAM: buffers * QS_PANEL_BAND_BYTES(band width, band_rows) + sizeof(qs_panel) (+ a
 * z-buffer band of width * band_rows * 2 bytes if the scene uses depth). Example 240x320,
 * 16 rows: 7,680 B per buffer. */
#define QS_PANEL_BAND_BYTES(width_px, band_rows) ((size_t)(width_px) * (size_t)(band_rows) * 2u)

typedef enum {
    /* The band is rows of the whole logical panel frame (qs_fb width = panel width, height =
     * panel height): the scene is drawn as for the full screen and the driver sends only the
     * area's columns (compacting each row in the buffer). Buffers of panel-width rows. */
    QS_PANEL_BANDS_PANEL = 0,
    /* The band is rows of the area as its own frame (qs_fb width = area.w, height = area.h):
     * a viewport with its own camera. Buffers of area-width rows. */
    QS_PANEL_BANDS_AREA = 1
} qs_panel_band_frame;

typedef struct {
    uint8_t *buf[2];       /* band buffers; buf[1] = NULL for one buffer */
    size_t buf_bytes;      /* bytes of EACH buffer */
    uint16_t band_rows;    /* rows per band (the last band may be shorter), >= 1 */
    qs_panel_band_frame frame;
    bool dither;           /* qs_fb.dither of the bands */
} qs_panel_bands;

/* Render into band->pixels (format QS_FMT_RGB565_BE, packed rows) the rows
 * [band->band_y0, band->band_y0 + band->band_rows) of the frame it describes; return QS_OK
 * or an error that stops the stream. */
typedef qs_err (*qs_panel_band_fn)(void *user, const qs_fb *band);

/* Stream the logical rectangle `area` (NULL = the whole panel) band by band: one window +
 * RAMWR, then for each band render(user, fb) and send it. Errors: QS_EINVAL (NULLs),
 * QS_ERANGE (empty area / outside the panel, band_rows 0), QS_ENOSPC (buffer smaller than a
 * band), QS_EPROTO (not initialized), the render callback's error or the HAL's (the panel then
 * holds a partly written area; the next write starts over with its own RAMWR). */
qs_err qs_panel_stream(qs_panel *p, const qs_panel_rect *area, const qs_panel_bands *bands,
                       qs_panel_band_fn render, void *user);

/* A deterministic test pattern for a band of any frame: a per-pixel ramp (r = x, g = y,
 * b = x + y, each mod 256) under three Gouraud triangles whose colours depend on `frame`.
 * Asymmetric, so a wrong rotation or mirror shows. QS_EINVAL for a bad fb. */
qs_err qs_panel_pattern(const qs_fb *band, uint32_t frame);

#ifdef __cplusplus
}
#endif

#endif
