/* SPDX-License-Identifier: MIT */
/* Framebuffer/band descriptors and the public pixel packer (see qshade/fb.h). */
#include "qshade/fb.h"

#include "pack.h"

static bool format_available(qs_format f)
{
    switch (f) {
    case QS_FMT_RGB888: return QS_CFG_FB_RGB888;
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: return QS_CFG_FB_RGB565;
    case QS_FMT_GRAY8: return QS_CFG_FB_GRAY8;
    default: return false;
    }
}

uint32_t qs_fb_bytes_per_px(qs_format fmt)
{
    switch (fmt) {
    case QS_FMT_RGB888: return 3;
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: return 2;
    case QS_FMT_GRAY8: return 1;
    default: return 0;
    }
}

qs_err qs_fb_init(qs_fb *fb, void *buf, size_t buf_bytes, qs_format fmt, uint16_t width_px,
                  uint16_t height_px, uint16_t band_y0, uint16_t band_rows, uint32_t pitch_bytes)
{
    if (!fb || !buf) return QS_EINVAL;
    uint32_t bpp = qs_fb_bytes_per_px(fmt);
    if (bpp == 0) return QS_EINVAL;
    if (!format_available(fmt)) return QS_ENOTSUP;
    if (width_px == 0 || height_px == 0 || width_px > QS_FB_MAX_DIM || height_px > QS_FB_MAX_DIM ||
        band_rows == 0 || (uint32_t)band_y0 + band_rows > height_px)
        return QS_ERANGE;
    uint32_t row_bytes = (uint32_t)width_px * bpp;
    if (pitch_bytes == 0) pitch_bytes = row_bytes;
    if (pitch_bytes < row_bytes) return QS_ERANGE;
    /* pitch * rows < 2^32 * 2^11: computed in 64 bits, compared against size_t */
    if ((uint64_t)pitch_bytes * (band_rows - 1u) + row_bytes > (uint64_t)buf_bytes) return QS_ENOSPC;
    fb->pixels = (uint8_t *)buf;
    fb->pitch_bytes = pitch_bytes;
    fb->width_px = width_px;
    fb->height_px = height_px;
    fb->band_y0 = band_y0;
    fb->band_rows = band_rows;
    fb->format = fmt;
    fb->dither = false;
    fb->write_count = 0;
    return QS_OK;
}

qs_err qs_fb_check(const qs_fb *fb)
{
    if (!fb || !fb->pixels) return QS_EINVAL;
    const uint32_t bpp = qs_fb_bytes_per_px(fb->format);
    if (bpp == 0) return QS_EINVAL;
    if (!format_available(fb->format)) return QS_ENOTSUP;
    if (fb->width_px == 0 || fb->height_px == 0 || fb->width_px > QS_FB_MAX_DIM || fb->height_px > QS_FB_MAX_DIM ||
        (uint32_t)fb->band_y0 + fb->band_rows > fb->height_px ||
        fb->pitch_bytes < (uint32_t)fb->width_px * bpp)
        return QS_ERANGE;
    return QS_OK;
}

static bool fb_ok(const qs_fb *fb) { return qs_fb_check(fb) == QS_OK; }

/* 32-bit stores into the caller's byte buffer: may_alias makes that defined for gcc/clang */
typedef uint32_t __attribute__((may_alias)) qs_word_alias;

/* Fill n bytes at p with the pattern pat[0..plen) repeated (plen 1, 2 or 3). When p is 4-byte
 * aligned (the usual case): a period of one word (plen 1, 2: four stores a step, 16 bytes) or
 * of three words (plen 3: 12 bytes a step), then bytes for the tail; bytes otherwise. About
 * 0.3 instructions a byte on Cortex-M4 against ~2.5 for byte stores. */
static QS_NO_LIBC_IDIOMS void fill_pattern(uint8_t *p, size_t n, const uint8_t *pat, uint32_t plen)
{
    size_t i = 0;
    if (QS_CFG_FB_RGB888 && plen == 3 && pat[0] == pat[1] && pat[1] == pat[2]) plen = 1; /* grey: period 1 */
    if (((uintptr_t)p & 3u) == 0 && n >= 12) {
        uint8_t b[12];
        for (uint32_t k = 0; k < 12; k++) b[k] = pat[k % plen];
        qs_word_alias w[3];
        for (uint32_t k = 0; k < 3; k++) /* byte order as in memory, either endianness */
            w[k] = *(const qs_word_alias *)(const void *)&b[4 * k];
        qs_word_alias *d = (qs_word_alias *)(void *)p;
        if (plen != 3) { /* 4-byte period: every word is w[0] */
            const uint32_t v = w[0];
            for (; i + 16 <= n; i += 16, d += 4) d[0] = v, d[1] = v, d[2] = v, d[3] = v;
            for (; i + 4 <= n; i += 4, d++) d[0] = v;
        } else {
            for (; i + 12 <= n; i += 12, d += 3) d[0] = w[0], d[1] = w[1], d[2] = w[2];
        }
    }
    for (; i < n; i++) p[i] = pat[i % plen];
}

qs_err qs_fb_clear(const qs_fb *fb, uint8_t r, uint8_t g, uint8_t b)
{
    const qs_err e = qs_fb_check(fb);
    if (e != QS_OK) return e;
    uint8_t px[3];
    uint32_t bpp = qs_fb_pack_rgb888(fb->format, r, g, b, px);
    size_t row_bytes = (size_t)fb->width_px * bpp;
    if (fb->pitch_bytes == row_bytes) { /* packed rows: one run (the pattern period divides a row) */
        fill_pattern(fb->pixels, row_bytes * fb->band_rows, px, bpp);
        return QS_OK;
    }
    for (uint32_t y = 0; y < fb->band_rows; y++)
        fill_pattern(fb->pixels + (size_t)y * fb->pitch_bytes, row_bytes, px, bpp);
    return QS_OK;
}

uint32_t qs_fb_pack_rgb888(qs_format fmt, uint8_t r, uint8_t g, uint8_t b, uint8_t *dst)
{
    return qs_px_pack_q8(fmt, false, 0, 0, (uint32_t)r << 8, (uint32_t)g << 8, (uint32_t)b << 8, dst);
}

static uint8_t expand5(uint32_t c5) { return (uint8_t)((c5 * 255u + 15u) / 31u); }
static uint8_t expand6(uint32_t c6) { return (uint8_t)((c6 * 255u + 31u) / 63u); }

qs_err qs_fb_get_rgb888(const qs_fb *fb, uint16_t x, uint16_t y, uint8_t rgb[3])
{
    if (!fb_ok(fb) || !rgb) return QS_EINVAL;
    if (x >= fb->width_px || y < fb->band_y0 || y >= fb->band_y0 + fb->band_rows) return QS_ERANGE;
    const uint8_t *p = fb->pixels + (size_t)(y - fb->band_y0) * fb->pitch_bytes +
                       (size_t)x * qs_fb_bytes_per_px(fb->format);
    uint32_t v;
    switch (fb->format) {
    case QS_FMT_RGB888: rgb[0] = p[0]; rgb[1] = p[1]; rgb[2] = p[2]; return QS_OK;
    case QS_FMT_GRAY8: rgb[0] = rgb[1] = rgb[2] = p[0]; return QS_OK;
    case QS_FMT_RGB565_LE: v = p[0] | ((uint32_t)p[1] << 8); break;
    default: v = ((uint32_t)p[0] << 8) | p[1]; break;
    }
    rgb[0] = expand5(v >> 11);
    rgb[1] = expand6((v >> 5) & 63u);
    rgb[2] = expand5(v & 31u);
    return QS_OK;
}

uint32_t qs_px_pack_q8(qs_format fmt, bool dither, uint16_t x, uint16_t y, uint32_t r_q8,
                       uint32_t g_q8, uint32_t b_q8, uint8_t *dst)
{
    /* clamp to the packer's precondition, then bias (see pack.h) */
    r_q8 = (r_q8 > 65280u ? 65280u : r_q8) + QS_PACK_BIAS_Q8;
    g_q8 = (g_q8 > 65280u ? 65280u : g_q8) + QS_PACK_BIAS_Q8;
    b_q8 = (b_q8 > 65280u ? 65280u : b_q8) + QS_PACK_BIAS_Q8;
    uint32_t half = dither ? qs_bayer_half(x, y) : (1u << 24);
    switch (fmt) {
    case QS_FMT_RGB888: qs_pack_888(dst, r_q8, g_q8, b_q8); return 3;
    case QS_FMT_RGB565_LE: qs_put16_le(dst, qs_pack_565(r_q8, g_q8, b_q8, half)); return 2;
    case QS_FMT_RGB565_BE: qs_put16_be(dst, qs_pack_565(r_q8, g_q8, b_q8, half)); return 2;
    case QS_FMT_GRAY8: dst[0] = qs_pack_gray(r_q8, g_q8, b_q8); return 1;
    default: return 0;
    }
}

/* Word stores (two pixels each, four words a step): ~0.6 instructions a pixel on Cortex-M4
 * against 4.6 for 16-bit stores. zbuf is 2-byte aligned (uint16_t); a leading pixel aligns it
 * to 4. may_alias: the uint16_t objects written through a uint32_t lvalue. */
typedef uint32_t __attribute__((may_alias)) zbuf_word;

QS_NO_LIBC_IDIOMS void qs_zbuf_clear(uint16_t *zbuf, size_t n_px)
{
    if (!zbuf || n_px == 0) return;
    if ((uintptr_t)zbuf & 2u) *zbuf++ = 0, n_px--;
    zbuf_word *w = (zbuf_word *)(void *)zbuf;
    size_t nw = n_px / 2, k = 0;
    for (; k + 4 <= nw; k += 4) w[k] = 0, w[k + 1] = 0, w[k + 2] = 0, w[k + 3] = 0;
    for (; k < nw; k++) w[k] = 0;
    if (n_px & 1u) zbuf[n_px - 1] = 0;
}
