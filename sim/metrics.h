/* SPDX-License-Identifier: MIT */
/* sim/metrics.h - error of a rendered RGB8 image against a reference RGB8 image.
 *
 * Both images are packed RGB8 of the same size, normally the firmware output and the
 * reference quantized into the same qs_format, both read back with qs_fb_get_rgb888.
 * Errors are in 1/255 units (8-bit steps), over every channel of every pixel considered. */
#ifndef QSIM_METRICS_H
#define QSIM_METRICS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Statistics over one pixel set. */
typedef struct {
    size_t n_px;      /* pixels considered */
    int max_abs;      /* max |a - b| over all channels (0..255) */
    double mean_abs;  /* mean |a - b| over all channels (0 for an empty set) */
    double psnr_db;   /* 10 log10(255^2 / MSE); INFINITY when MSE == 0 (or empty set) */
    size_t n_over1;   /* pixels with some channel off by more than 1 */
    size_t n_over4;   /* pixels with some channel off by more than 4 */
} qsim_err_stats;

typedef struct {
    qsim_err_stats all;     /* every pixel */
    qsim_err_stats covered; /* pixels with cover[i] != 0 (only when has_cover) */
    int has_cover;
} qsim_metrics;

/* Compare a and b (w x h RGB8). cover (w*h counters, e.g. qsim_ref_image.cover) may be NULL;
 * otherwise out->covered is over the pixels with a nonzero count. Returns 0, or -1 for NULL
 * images / out or a non-positive size. */
int qsim_metrics_rgb8(const uint8_t *a, const uint8_t *b, int w, int h, const uint16_t *cover,
                      qsim_metrics *out);

/* Print m on one line to f, prefixed by label (may be NULL), e.g.
 * "gouraud: max 2 mean 0.1234 psnr 51.23 dB >1 12 >4 0 px 76800 | covered: max ... px 3000". */
void qsim_metrics_print(FILE *f, const char *label, const qsim_metrics *m);

#endif
