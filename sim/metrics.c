/* SPDX-License-Identifier: MIT */
/* sim/metrics.c - image error statistics (see metrics.h). */
#include "metrics.h"

#include <math.h>
#include <string.h>

typedef struct {
    size_t n_px, over1, over4;
    int max_abs;
    uint64_t sum_abs, sum_sq; /* <= 2048^2-ish * 3 * 255^2: far below 2^64 */
} acc_t;

static void acc_px(acc_t *a, const uint8_t *p, const uint8_t *q)
{
    int worst = 0;
    for (int c = 0; c < 3; c++) {
        int d = (int)p[c] - (int)q[c];
        if (d < 0)
            d = -d;
        if (d > worst)
            worst = d;
        a->sum_abs += (uint64_t)d;
        a->sum_sq += (uint64_t)(d * d);
    }
    if (worst > a->max_abs)
        a->max_abs = worst;
    a->n_px++;
    a->over1 += worst > 1;
    a->over4 += worst > 4;
}

static void acc_done(const acc_t *a, qsim_err_stats *s)
{
    s->n_px = a->n_px;
    s->max_abs = a->max_abs;
    s->n_over1 = a->over1;
    s->n_over4 = a->over4;
    if (a->n_px == 0 || a->sum_sq == 0) {
        s->mean_abs = 0.0;
        s->psnr_db = INFINITY;
        return;
    }
    double n = 3.0 * (double)a->n_px;
    s->mean_abs = (double)a->sum_abs / n;
    double mse = (double)a->sum_sq / n;
    s->psnr_db = 10.0 * log10(255.0 * 255.0 / mse);
}

int qsim_metrics_rgb8(const uint8_t *a, const uint8_t *b, int w, int h, const uint16_t *cover,
                      qsim_metrics *out)
{
    if (!a || !b || !out || w < 1 || h < 1)
        return -1;
    acc_t all, cov;
    memset(&all, 0, sizeof all);
    memset(&cov, 0, sizeof cov);
    size_t n = (size_t)w * (size_t)h;
    for (size_t i = 0; i < n; i++) {
        acc_px(&all, a + 3 * i, b + 3 * i);
        if (cover && cover[i])
            acc_px(&cov, a + 3 * i, b + 3 * i);
    }
    memset(out, 0, sizeof *out);
    acc_done(&all, &out->all);
    acc_done(&cov, &out->covered);
    out->has_cover = cover != NULL;
    return 0;
}

static void print_stats(FILE *f, const qsim_err_stats *s)
{
    fprintf(f, "max %d mean %.4f psnr %.2f dB >1 %zu >4 %zu px %zu", s->max_abs, s->mean_abs,
            s->psnr_db, s->n_over1, s->n_over4, s->n_px);
}

void qsim_metrics_print(FILE *f, const char *label, const qsim_metrics *m)
{
    if (!f || !m)
        return;
    if (label)
        fprintf(f, "%s: ", label);
    print_stats(f, &m->all);
    if (m->has_cover) {
        fputs(" | covered: ", f);
        print_stats(f, &m->covered);
    }
    fputc('\n', f);
}
