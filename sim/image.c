/* SPDX-License-Identifier: MIT */
/* sim/image.c - PNG / PPM / PGM writers and readers (see image.h). PNG goes through libpng
 * when QSIM_WITH_PNG is 1 (the Makefile sets it from pkg-config; left undefined, it is 1 where
 * <png.h> is on the include path); with 0 a .png path is refused with a message saying that
 * libpng is missing, and PPM / PGM work as before. */
#include "image.h"
#include "qshade/crc.h"

#ifndef QSIM_WITH_PNG
#if defined(__has_include)
#if __has_include(<png.h>)
#define QSIM_WITH_PNG 1
#else
#define QSIM_WITH_PNG 0
#endif
#else
#define QSIM_WITH_PNG 1
#endif
#endif

#include <ctype.h>
#include <errno.h>
#if QSIM_WITH_PNG
#include <png.h>
#endif
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IMG_MAX_DIM 65535

static void msg(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void msg(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || !errlen)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

typedef enum { EXT_OTHER, EXT_PNG, EXT_PPM, EXT_PGM } img_ext;

static img_ext path_ext(const char *path)
{
    static const struct { const char *s; img_ext e; } tab[] = {
        {".png", EXT_PNG}, {".ppm", EXT_PPM}, {".pgm", EXT_PGM}};
    const char *dot = strrchr(path, '.');
    if (!dot)
        return EXT_OTHER;
    for (size_t k = 0; k < sizeof tab / sizeof tab[0]; k++) {
        size_t i = 0;
        while (dot[i] && tab[k].s[i] && tolower((unsigned char)dot[i]) == tab[k].s[i])
            i++;
        if (!dot[i] && !tab[k].s[i])
            return tab[k].e;
    }
    return EXT_OTHER;
}

static int check_args(const char *path, const void *data, int w, int h, char *err,
                      size_t errlen)
{
    if (!path || !data) {
        msg(err, errlen, "image: NULL argument");
        return -1;
    }
    if (w < 1 || h < 1 || w > IMG_MAX_DIM || h > IMG_MAX_DIM) {
        msg(err, errlen, "%s: bad image size %dx%d", path, w, h);
        return -1;
    }
    return 0;
}

/* ---- libpng glue ------------------------------------------------------------------------- */
#if QSIM_WITH_PNG

typedef struct {
    char *err;
    size_t errlen;
    const char *path;
} png_ectx;

static void png_err_fn(png_structp png, png_const_charp m)
{
    png_ectx *c = (png_ectx *)png_get_error_ptr(png);
    if (c)
        msg(c->err, c->errlen, "%s: libpng: %s", c->path, m);
    png_longjmp(png, 1);
}

static void png_warn_fn(png_structp png, png_const_charp m)
{
    (void)png;
    (void)m;
}

/* Write w x h 8-bit pixels with `chan` channels (1 grey, 3 RGB) to the open file f. */
static int png_write_file(FILE *f, png_ectx *ctx, const uint8_t *data, int w, int h, int chan)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, png_err_fn,
                                              png_warn_fn);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(png ? &png : NULL, NULL);
        msg(ctx->err, ctx->errlen, "%s: libpng: out of memory", ctx->path);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8,
                 chan == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    size_t stride = (size_t)w * (size_t)chan;
    for (int y = 0; y < h; y++)
        png_write_row(png, (png_const_bytep)(data + (size_t)y * stride));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}
#endif

/* without libpng: the refusal of a .png path, before anything is opened */
static int png_missing(const char *path, const char *instead, char *err, size_t errlen)
{
    if (QSIM_WITH_PNG)
        return 0;
    msg(err, errlen, "%s: PNG needs libpng, which this build lacks: install libpng-dev and rebuild, "
        "or use %s", path, instead);
    return -1;
}

/* Write an image with 1 or 3 channels as PNG or as PNM of the given magic ("P5"/"P6"). */
static int write_image(const char *path, const uint8_t *data, int w, int h, int chan,
                       bool png, char *err, size_t errlen)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        msg(err, errlen, "%s: cannot open for writing: %s", path, strerror(errno));
        return -1;
    }
    int rc = 0;
    if (png) {
#if QSIM_WITH_PNG
        png_ectx ctx = {err, errlen, path};
        rc = png_write_file(f, &ctx, data, w, h, chan);
#else
        rc = png_missing(path, chan == 3 ? "a .ppm file" : "a .pgm file", err, errlen);
#endif
    } else {
        size_t n = (size_t)w * (size_t)h * (size_t)chan;
        if (fprintf(f, "%s\n%d %d\n255\n", chan == 3 ? "P6" : "P5", w, h) < 0 ||
            fwrite(data, 1, n, f) != n) {
            msg(err, errlen, "%s: write error: %s", path, strerror(errno));
            rc = -1;
        }
    }
    if (fclose(f) != 0 && rc == 0) {
        msg(err, errlen, "%s: write error: %s", path, strerror(errno));
        rc = -1;
    }
    if (rc != 0)
        (void)remove(path);
    return rc;
}

bool qsim_image_have_png(void) { return QSIM_WITH_PNG; }

bool qsim_image_path_ok(const char *path, bool gray)
{
    img_ext e = path ? path_ext(path) : EXT_OTHER;
    return (e == EXT_PNG && QSIM_WITH_PNG) || e == (gray ? EXT_PGM : EXT_PPM);
}

int qsim_image_write_rgb8(const char *path, const uint8_t *rgb, int w, int h, char *err,
                          size_t errlen)
{
    if (check_args(path, rgb, w, h, err, errlen) != 0)
        return -1;
    img_ext e = path_ext(path);
    if (e != EXT_PNG && e != EXT_PPM) {
        msg(err, errlen, "%s: unknown RGB image extension (use .png or .ppm)", path);
        return -1;
    }
    if (e == EXT_PNG && png_missing(path, "a .ppm file", err, errlen) != 0)
        return -1;
    return write_image(path, rgb, w, h, 3, e == EXT_PNG, err, errlen);
}

int qsim_image_write_gray8(const char *path, const uint8_t *g, int w, int h, char *err,
                           size_t errlen)
{
    if (check_args(path, g, w, h, err, errlen) != 0)
        return -1;
    img_ext e = path_ext(path);
    if (e != EXT_PNG && e != EXT_PGM) {
        msg(err, errlen, "%s: unknown grey image extension (use .pgm or .png)", path);
        return -1;
    }
    if (e == EXT_PNG && png_missing(path, "a .pgm file", err, errlen) != 0)
        return -1;
    return write_image(path, g, w, h, 1, e == EXT_PNG, err, errlen);
}

int qsim_image_write_counts(const char *path, const uint16_t *count, int w, int h, char *err,
                            size_t errlen)
{
    if (check_args(path, count, w, h, err, errlen) != 0)
        return -1;
    size_t n = (size_t)w * (size_t)h;
    uint8_t *g = malloc(n);
    if (!g) {
        msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    for (size_t i = 0; i < n; i++)
        g[i] = count[i] > 255 ? 255 : (uint8_t)count[i];
    int rc = qsim_image_write_gray8(path, g, w, h, err, errlen);
    free(g);
    return rc;
}

int qsim_fb_to_rgb8(const qs_fb *fb, uint8_t *rgb)
{
    if (!fb || !rgb || fb->band_rows < 1)
        return -1;
    for (uint32_t r = 0; r < fb->band_rows; r++)
        for (uint32_t x = 0; x < fb->width_px; x++) {
            uint8_t *dst = rgb + ((size_t)r * fb->width_px + x) * 3;
            if (qs_fb_get_rgb888(fb, (uint16_t)x, (uint16_t)(fb->band_y0 + r), dst) != QS_OK)
                return -1;
        }
    return 0;
}

int qsim_fb_crc32(const qs_fb *fb, uint32_t *crc)
{
    if (!fb || !crc || fb->width_px < 1 || fb->band_rows < 1) return -1;
    size_t n = (size_t)fb->width_px * fb->band_rows * 3;
    uint8_t *rgb = malloc(n);
    if (!rgb) return -1;
    int rc = qsim_fb_to_rgb8(fb, rgb);
    if (rc == 0) *crc = qs_crc32(rgb, n);
    free(rgb);
    return rc;
}

int qsim_image_write_fb(const char *path, const qs_fb *fb, char *err, size_t errlen)
{
    if (!fb || fb->width_px < 1 || fb->band_rows < 1) {
        msg(err, errlen, "%s: bad framebuffer", path ? path : "(null)");
        return -1;
    }
    size_t n = (size_t)fb->width_px * fb->band_rows * 3;
    uint8_t *rgb = malloc(n);
    if (!rgb) {
        msg(err, errlen, "%s: out of memory", path ? path : "(null)");
        return -1;
    }
    int rc;
    if (qsim_fb_to_rgb8(fb, rgb) != 0) {
        msg(err, errlen, "%s: cannot read the framebuffer back", path ? path : "(null)");
        rc = -1;
    } else {
        rc = qsim_image_write_rgb8(path, rgb, fb->width_px, fb->band_rows, err, errlen);
    }
    free(rgb);
    return rc;
}

/* ---- readers ----------------------------------------------------------------------------- */

static const unsigned char PNG_SIG[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

#if QSIM_WITH_PNG
static int read_png(FILE *f, png_ectx *ctx, uint8_t **out, int *ow, int *oh)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, ctx, png_err_fn,
                                             png_warn_fn);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    uint8_t *volatile buf = NULL;
    png_bytep *volatile rows = NULL;
    if (!png || !info) {
        png_destroy_read_struct(png ? &png : NULL, NULL, NULL);
        msg(ctx->err, ctx->errlen, "%s: libpng: out of memory", ctx->path);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(buf);
        free(rows);
        return -1;
    }
    png_init_io(png, f);
    png_set_sig_bytes(png, 8); /* the caller has read the signature */
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    int depth = png_get_bit_depth(png, info), ct = png_get_color_type(png, info);
    if (w < 1 || h < 1 || w > IMG_MAX_DIM || h > IMG_MAX_DIM)
        png_error(png, "image size out of range");
    if (ct == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if ((ct & PNG_COLOR_MASK_COLOR) == 0 && depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_tRNS_to_alpha(png);
    if (depth == 16)
        png_set_strip_16(png);
    if ((ct & PNG_COLOR_MASK_COLOR) == 0)
        png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    (void)png_set_interlace_handling(png);
    png_read_update_info(png, info);
    size_t stride = (size_t)w * 3;
    if (png_get_rowbytes(png, info) != stride)
        png_error(png, "unexpected row size after conversion to RGB8");
    buf = malloc(stride * h);
    rows = malloc(sizeof(png_bytep) * h);
    if (!buf || !rows)
        png_error(png, "out of memory");
    for (png_uint_32 y = 0; y < h; y++)
        rows[y] = buf + (size_t)y * stride;
    png_read_image(png, rows);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    free(rows);
    *out = buf;
    *ow = (int)w;
    *oh = (int)h;
    return 0;
}
#endif

/* Next PNM header integer, skipping whitespace and '#' comments; -1 if malformed. */
static long pnm_int(FILE *f)
{
    int c = getc(f);
    for (;;) {
        while (c != EOF && isspace(c))
            c = getc(f);
        if (c != '#')
            break;
        while (c != EOF && c != '\n')
            c = getc(f);
    }
    if (c == EOF || !isdigit(c))
        return -1;
    long v = 0;
    while (c != EOF && isdigit(c)) {
        v = v * 10 + (c - '0');
        if (v > 1000000)
            return -1;
        c = getc(f);
    }
    if (c == EOF || !isspace(c)) /* exactly one whitespace ends the token */
        return -1;
    return v;
}

static int read_ppm(FILE *f, const char *path, uint8_t **out, int *ow, int *oh, char *err,
                    size_t errlen)
{
    long w = pnm_int(f), h = pnm_int(f), maxval = pnm_int(f);
    if (w < 1 || h < 1 || w > IMG_MAX_DIM || h > IMG_MAX_DIM || maxval != 255) {
        msg(err, errlen, "%s: bad or unsupported P6 header (need maxval 255)", path);
        return -1;
    }
    size_t n = (size_t)w * (size_t)h * 3;
    uint8_t *buf = malloc(n);
    if (!buf) {
        msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    if (fread(buf, 1, n, f) != n) {
        free(buf);
        msg(err, errlen, "%s: truncated P6 data", path);
        return -1;
    }
    *out = buf;
    *ow = (int)w;
    *oh = (int)h;
    return 0;
}

int qsim_image_read_rgb8(const char *path, uint8_t **rgb, int *w, int *h, char *err,
                         size_t errlen)
{
    if (!path || !rgb || !w || !h) {
        msg(err, errlen, "image: NULL argument");
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        msg(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    unsigned char sig[8];
    size_t got = fread(sig, 1, sizeof sig, f);
    int rc;
    if (got == sizeof sig && memcmp(sig, PNG_SIG, sizeof sig) == 0) {
#if QSIM_WITH_PNG
        png_ectx ctx = {err, errlen, path};
        rc = read_png(f, &ctx, rgb, w, h);
#else
        rc = png_missing(path, "a P6 .ppm file", err, errlen);
#endif
    } else if (got >= 3 && sig[0] == 'P' && sig[1] == '6' && isspace(sig[2])) {
        if (fseek(f, 2, SEEK_SET) == 0) {
            rc = read_ppm(f, path, rgb, w, h, err, errlen);
        } else {
            msg(err, errlen, "%s: seek failed: %s", path, strerror(errno));
            rc = -1;
        }
    } else {
        msg(err, errlen, "%s: not a PNG or P6 PPM file", path);
        rc = -1;
    }
    fclose(f);
    return rc;
}
