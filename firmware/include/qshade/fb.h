/* SPDX-License-Identifier: MIT */
/* qshade/fb.h - framebuffer and band descriptors, pixel formats, pixel packing.
 *
 * A qs_fb describes caller-owned pixel memory holding rows [band_y0, band_y0 + band_rows)
 * of a width_px x height_px frame (a full frame is the band 0..height_px). Drawing clips to
 * the band, so the same scene drawn band by band gives the full-frame result bit for bit.
 * Units: *_px are pixels, pitch_bytes is BYTES between row starts (not pixels). */
#ifndef QSHADE_FB_H
#define QSHADE_FB_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "qshade/err.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    QS_FMT_RGB888 = 0,    /* 3 bytes R, G, B */
    QS_FMT_RGB565_LE = 1, /* 16-bit R5G6B5, little-endian in memory (MCU native) */
    QS_FMT_RGB565_BE = 2, /* 16-bit R5G6B5, big-endian: the byte order SPI panels take */
    QS_FMT_GRAY8 = 3,     /* 1 byte luma, Y = (77 R + 150 G + 29 B) / 256 */
    QS_FMT_COUNT
} qs_format;

typedef struct {
    uint8_t *pixels;      /* byte 0 of frame row band_y0, column 0 */
    uint32_t pitch_bytes; /* bytes between row starts, >= width_px * bytes per pixel */
    uint16_t width_px;    /* frame width, 1..QS_FB_MAX_DIM */
    uint16_t height_px;   /* frame height, 1..QS_FB_MAX_DIM */
    uint16_t band_y0;     /* first frame row held in pixels */
    uint16_t band_rows;   /* rows held, >= 1, band_y0 + band_rows <= height_px */
    qs_format format;
    bool dither;          /* 4x4 ordered dither when reducing to RGB565 (ignored otherwise) */
    uint8_t *write_count; /* optional (NULL): one byte per band pixel, +1 (saturating) per
                             pixel write; for tests and `--writes`; QS_CFG_SHADE_WRITE_COUNT */
} qs_fb;

#define QS_FB_MAX_DIM 2048

/* Bytes per pixel of fmt (1, 2 or 3); 0 for an invalid fmt. Cannot fail. */
uint32_t qs_fb_bytes_per_px(qs_format fmt);

/* Describe buf as a band of rows [band_y0, band_y0+band_rows) of a w x h frame, packed rows
 * when pitch_bytes == 0. QS_EINVAL for NULL/bad format, QS_ERANGE for sizes out of range,
 * QS_ENOSPC when buf_bytes < pitch * (band_rows - 1) + width * bytes per pixel (the last
 * row needs no padding: nothing writes past its pixels), QS_ENOTSUP for a compiled-out
 * format. */
qs_err qs_fb_init(qs_fb *fb, void *buf, size_t buf_bytes, qs_format fmt, uint16_t width_px,
                  uint16_t height_px, uint16_t band_y0, uint16_t band_rows, uint32_t pitch_bytes);

/* A descriptor as qs_fb_init makes them (for hand-built ones): QS_EINVAL for NULL, no pixels
 * or a bad format, QS_ENOTSUP for a compiled-out format, QS_ERANGE for a width or height
 * outside 1..QS_FB_MAX_DIM, a band outside the frame or a pitch below a row; else QS_OK.
 * A band of 0 rows passes (nothing is drawn into it: a validation pass). The buffer's size
 * cannot be checked here. */
qs_err qs_fb_check(const qs_fb *fb);

/* Fill the band with one colour (0..255 channels). Errors as qs_fb_check; nothing written then. */
qs_err qs_fb_clear(const qs_fb *fb, uint8_t r, uint8_t g, uint8_t b);

/* Read frame pixel (x, y) back as 8-bit RGB (RGB565 expanded by rn(c5*255/31), GRAY8 as
 * R=G=B). QS_ERANGE if (x, y) is outside the band. */
qs_err qs_fb_get_rgb888(const qs_fb *fb, uint16_t x, uint16_t y, uint8_t rgb[3]);

/* Pack an 8-bit RGB colour into dst in format fmt (no dither); returns bytes written, 0 for
 * a bad fmt. Cannot fail otherwise. */
uint32_t qs_fb_pack_rgb888(qs_format fmt, uint8_t r, uint8_t g, uint8_t b, uint8_t *dst);

/* Pack one pixel given channels in Q8.8 (0..65280 = 0..255; larger values are clamped) into dst in format fmt:
 * RGB888/GRAY8 round to nearest, RGB565 rounds c*31/255 (c*63/255) to nearest, or adds the
 * 4x4 Bayer threshold for frame pixel (x, y) when dither. The one quantizer every method and
 * the host reference use. Returns bytes written (0 for a bad fmt). */
uint32_t qs_px_pack_q8(qs_format fmt, bool dither, uint16_t x, uint16_t y, uint32_t r_q8,
                       uint32_t g_q8, uint32_t b_q8, uint8_t *dst);

/* Fill a 16-bit z-buffer band (qs_target.zbuf) of n_px entries with 0 (farthest), two
 * entries per 32-bit store. Does nothing for NULL. Cannot fail. */
void qs_zbuf_clear(uint16_t *zbuf, size_t n_px);

#ifdef __cplusplus
}
#endif

#endif
