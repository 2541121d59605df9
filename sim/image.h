/* SPDX-License-Identifier: MIT */
/* sim/image.h - 8-bit image files for the simulator: PNG (libpng) / binary PPM / PGM.
 *
 * Buffers are packed rows, no padding: RGB8 is rgb[(y*w + x)*3 + c], grey is g[y*w + x].
 * Sizes 1..65535 per side. Every function returns 0, or -1 with a one-line message in err
 * (if err is not NULL) and never crashes on a bad path or a malformed file. In a build without
 * libpng (QSIM_WITH_PNG 0, see image.c) writing or reading a PNG gives -1 with a message that
 * names the missing library; PPM and PGM need nothing but stdio. */
#ifndef QSIM_IMAGE_H
#define QSIM_IMAGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/fb.h"

/* Write an RGB8 image; the format follows the extension: ".png" (RGB8 PNG) or ".ppm" (P6),
 * case-insensitive. -1 for another extension or an unwritable path. */
int qsim_image_write_rgb8(const char *path, const uint8_t *rgb, int w, int h, char *err,
                          size_t errlen);

/* Whether path has an extension the writer takes: gray = false: qsim_image_write_rgb8's
 * (.png, .ppm), true: qsim_image_write_gray8's (.pgm, .png); case-insensitive; .png only in
 * a build with libpng. Lets a tool
 * refuse an output name before any work. Cannot fail (NULL: false). */
bool qsim_image_path_ok(const char *path, bool gray);

/* Whether this build writes and reads PNG (built with libpng); without it only PNM. */
bool qsim_image_have_png(void);

/* Write an 8-bit grey image: ".pgm" (P5) or ".png" (grey PNG). */
int qsim_image_write_gray8(const char *path, const uint8_t *g, int w, int h, char *err,
                           size_t errlen);

/* Write a count image (e.g. qsim_ref_image.cover) as grey with min(count, 255) per pixel;
 * extensions as qsim_image_write_gray8. */
int qsim_image_write_counts(const char *path, const uint16_t *count, int w, int h, char *err,
                            size_t errlen);

/* Read the band of fb (rows band_y0 .. band_y0+band_rows-1) through qs_fb_get_rgb888 into
 * rgb (width_px * band_rows * 3 bytes, row 0 = frame row band_y0). -1 for a bad fb. */
int qsim_fb_to_rgb8(const qs_fb *fb, uint8_t *rgb);

/* CRC-32 (qs_crc32) of fb's band as qsim_fb_to_rgb8 gives it: the pixels a written image
 * holds, in any format, so two frames compare by value. -1 for a bad fb or out of memory. */
int qsim_fb_crc32(const qs_fb *fb, uint32_t *crc);

/* Write fb's band as an RGB8 image (qsim_fb_to_rgb8 + qsim_image_write_rgb8). */
int qsim_image_write_fb(const char *path, const qs_fb *fb, char *err, size_t errlen);

/* Read a PNG (any colour type/depth, converted to RGB8, alpha dropped) or a P6 PPM with
 * maxval 255, recognized by content. *rgb is malloc'ed (free() it); *w, *h get the size. */
int qsim_image_read_rgb8(const char *path, uint8_t **rgb, int *w, int *h, char *err,
                         size_t errlen);

#endif
