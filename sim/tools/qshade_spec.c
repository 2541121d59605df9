/* SPDX-License-Identifier: MIT */
/* qshade-spec - measures the specular implementations of qshade/specular.h (P1).
 *
 *   qshade-spec fit OUT.h       fit the per-n constants of "schlick-mod" (numerator exponent
 *                               m = 2^j) and "poly2-fit"/"poly3-fit" (slope factor a) on the
 *                               double-precision models; write OUT.h (spec_fit.h) if changed
 *   qshade-spec report [--jobs J] [--table OUT.h] [--docs DOC.md] [--plots DIR] [--quick]
 *                               measure every method for every n in 1..1000, print the tables;
 *                               --table writes spec_table.h (bounds and costs for
 *                               qs_specular_choose), --docs rewrites the generated sections of
 *                               DOC.md, --plots writes PNGs with gnuplot; --quick: 8 n only,
 *                               no cost runs, no outputs (development)
 *   qshade-spec cost-driver ROW (internal: run under callgrind by report)
 *
 * Error: for each method and n, against double pow(t, n) of the same fixed-point t, over
 * every t = k << 14 (k = 0..65536, the grid the unit test uses) plus 32769 t spread evenly
 * over [1 - 24/n, 1] (the highlight, where t^n > e^-24), then 4097 full-precision t around
 * the arg max of each error: max abs error (1/255 of full scale) and max relative error
 * where t^n >= 0.5. The double-precision model of each approximation is measured on the same
 * t, so model error and fixed-point error can be told apart.
 * Cost: x86 instructions per eval counted by callgrind (client requests around a loop of 512
 * evals, one dump per n and distribution), minus the same loop with the eval replaced by a
 * load: t in the highlight (t^n >= 1/255, "lit") and t uniform in [0, 1] ("all").
 * Double precision is allowed here (host code). */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <valgrind/callgrind.h>
#pragma GCC diagnostic pop

#include "qshade/fixed.h"
#include "qshade/specular.h"
#include "cli.h"

#if defined(__GNUC__) && !defined(__clang__)
#define NOINLINE __attribute__((noinline, noipa))
#else
#define NOINLINE __attribute__((noinline))
#endif

#define NMAX 1000
#define ONE30 1073741824.0
#define G1 65537  /* t = k << 14 */
#define G2 32769  /* [1 - 24/n, 1] */
#define NREF 4097 /* refinement around an arg max */
#define NPTS (G1 + G2)
#define NCOST 512 /* evals per (row, n, distribution) */
#define LUT_MAX 1024
#define ERR_UNIT 65280.0 /* QS_SPEC_ERR_UNIT */

/* ---- what is measured ------------------------------------------------------------------ */
typedef struct {
    qs_spec_method m;
    uint32_t lut; /* entries, "lut" only */
    const char *label;
    int cost_row; /* row of k_cost */
} var_t;

enum { C_EXACT, C_LUT, C_COS1L, C_COS2L, C_COS3L, C_COS4L, C_COS1S, C_COS2S, C_COS3S, C_COS4S,
       C_SCH, C_SMOD, C_P2, C_P3, C_P2F, C_P3F, C_ACOS, NCROW };
static const char *const k_cost_label[NCROW] = {
    "exact", "lut", "cosk1-lin", "cosk2-lin", "cosk3-lin", "cosk4-lin", "cosk1-sqrt",
    "cosk2-sqrt", "cosk3-sqrt", "cosk4-sqrt", "schlick", "schlick-mod", "poly2", "poly3",
    "poly2-fit", "poly3-fit", "acos alone"};

static const var_t k_var[] = {
    {QS_SPEC_EXACT, 0, "exact", C_EXACT},
    {QS_SPEC_LUT, 16, "lut16", C_LUT},
    {QS_SPEC_LUT, 32, "lut32", C_LUT},
    {QS_SPEC_LUT, 64, "lut64", C_LUT},
    {QS_SPEC_LUT, 128, "lut128", C_LUT},
    {QS_SPEC_LUT, 256, "lut256", C_LUT},
    {QS_SPEC_LUT, 512, "lut512", C_LUT},
    {QS_SPEC_LUT, 1024, "lut1024", C_LUT},
    {QS_SPEC_COSK1_LIN, 0, "cosk1-lin", C_COS1L},
    {QS_SPEC_COSK2_LIN, 0, "cosk2-lin", C_COS2L},
    {QS_SPEC_COSK3_LIN, 0, "cosk3-lin", C_COS3L},
    {QS_SPEC_COSK4_LIN, 0, "cosk4-lin", C_COS4L},
    {QS_SPEC_COSK1_SQRT, 0, "cosk1-sqrt", C_COS1S},
    {QS_SPEC_COSK2_SQRT, 0, "cosk2-sqrt", C_COS2S},
    {QS_SPEC_COSK3_SQRT, 0, "cosk3-sqrt", C_COS3S},
    {QS_SPEC_COSK4_SQRT, 0, "cosk4-sqrt", C_COS4S},
    {QS_SPEC_SCHLICK, 0, "schlick", C_SCH},
    {QS_SPEC_SCHLICK_MOD, 0, "schlick-mod", C_SMOD},
    {QS_SPEC_POLY2, 0, "poly2", C_P2},
    {QS_SPEC_POLY3, 0, "poly3", C_P3},
    {QS_SPEC_POLY2_FIT, 0, "poly2-fit", C_P2F},
    {QS_SPEC_POLY3_FIT, 0, "poly3-fit", C_P3F},
};
#define NV ((int)(sizeof k_var / sizeof k_var[0]))

static const qs_spec_method k_cost_method[NCROW - 1] = {
    QS_SPEC_EXACT, QS_SPEC_LUT, QS_SPEC_COSK1_LIN, QS_SPEC_COSK2_LIN, QS_SPEC_COSK3_LIN,
    QS_SPEC_COSK4_LIN, QS_SPEC_COSK1_SQRT, QS_SPEC_COSK2_SQRT, QS_SPEC_COSK3_SQRT,
    QS_SPEC_COSK4_SQRT, QS_SPEC_SCHLICK, QS_SPEC_SCHLICK_MOD, QS_SPEC_POLY2, QS_SPEC_POLY3,
    QS_SPEC_POLY2_FIT, QS_SPEC_POLY3_FIT};

static int cosk_k(qs_spec_method m, int *sqrt_reading)
{
    if (m >= QS_SPEC_COSK1_LIN && m <= QS_SPEC_COSK4_LIN) {
        *sqrt_reading = 0;
        return (int)m - (int)QS_SPEC_COSK1_LIN + 1;
    }
    if (m >= QS_SPEC_COSK1_SQRT && m <= QS_SPEC_COSK4_SQRT) {
        *sqrt_reading = 1;
        return (int)m - (int)QS_SPEC_COSK1_SQRT + 1;
    }
    return 0;
}

/* ---- ranges of n (shared by spec_fit.h and spec_table.h) ---------------------------------- */
#define NB_MAX 96
static int g_nb;
static int g_bhi[NB_MAX]; /* upper n of each range */

static void make_buckets(void)
{
    g_nb = 0;
    for (int n = 1; n <= 16; n++) g_bhi[g_nb++] = n;
    for (int j = 1;; j++) {
        int hi = (int)lround(16.0 * pow(2.0, j / 8.0));
        if (hi >= NMAX) break;
        if (hi > g_bhi[g_nb - 1]) g_bhi[g_nb++] = hi;
    }
    g_bhi[g_nb++] = NMAX;
}

static int bucket_lo(int b)
{
    return b == 0 ? 1 : g_bhi[b - 1] + 1;
}

/* ---- double-precision models ------------------------------------------------------------ */
static double smod_model(double t, int n, double m)
{
    double u = pow(t, m);
    return u / (u + n * (1.0 - t));
}

static double smodB_model(double t, int n, double m) /* t^m / (1 + (n - m)(1 - t)) */
{
    return pow(t, m) / (1.0 + (n - m) * (1.0 - t));
}

static double poly_model(double t, double c, int k)
{
    double w = 1.0 - c * (1.0 - t);
    return w <= 0.0 ? 0.0 : pow(w, k);
}

static double cosk_model(double t, double c, int k)
{
    double a = c * acos(t);
    return a >= M_PI / 2 ? 0.0 : pow(cos(a), k);
}

/* Model of a set-up spec at t in (0, 1); NAN for "lut" (no separate model). */
static double model(const qs_specular *s, uint32_t n, double t)
{
    qs_spec_method m = (qs_spec_method)s->method;
    int sq, k = cosk_k(m, &sq);
    if (t <= 0.0) return 0.0;
    if (t >= 1.0) return 1.0;
    if (k) return cosk_model(t, sq ? sqrt((double)n / k) : (double)n / k, k);
    switch (m) {
    case QS_SPEC_EXACT:
        return pow(t, n);
    case QS_SPEC_SCHLICK:
    case QS_SPEC_SCHLICK_MOD:
        return s->sh ? smodB_model(t, (int)n, ldexp(1.0, s->k))
                     : smod_model(t, (int)n, ldexp(1.0, s->k));
    case QS_SPEC_POLY2:
    case QS_SPEC_POLY3:
        return poly_model(t, (double)n / s->k, s->k);
    case QS_SPEC_POLY2_FIT:
    case QS_SPEC_POLY3_FIT:
        return poly_model(t, s->c / 1048576.0, s->k); /* the fitted slope as set up */
    default:
        return NAN;
    }
}

/* Max abs error of f against t^n over a grid dense in the highlight: 1500 t evenly in
 * [max(0, 1 - 40/n), 1] and 400 in [0, 1]. Used by the fits (double only). */
typedef double (*model_fn)(double t, int n, double p);
static double fit_err(model_fn f, int n, double p)
{
    double e = 0.0;
    double lo = n > 40 ? 1.0 - 40.0 / n : 0.0;
    for (int i = 0; i <= 1900; i++) {
        double t = i <= 1500 ? lo + (1.0 - lo) * i / 1500.0 : (i - 1501) / 399.0;
        if (t < 0.0) t = 0.0;
        double d = fabs(f(t, n, p) - pow(t, n));
        if (d > e) e = d;
    }
    return e;
}

static double poly2_fn(double t, int n, double a)
{
    return poly_model(t, a * n / 2.0, 2);
}
static double poly3_fn(double t, int n, double a)
{
    return poly_model(t, a * n / 3.0, 3);
}
static double smod_fn(double t, int n, double m)
{
    return smod_model(t, n, m);
}
static double smodB_fn(double t, int n, double m)
{
    return smodB_model(t, n, m);
}

static double bucket_err(model_fn f, int b, double a, int sparse)
{
    double e = 0.0;
    int lo = bucket_lo(b), hi = g_bhi[b];
    for (int n = lo; n <= hi; n++) {
        if (sparse && n != lo && n != hi && n != (lo + hi) / 2) continue;
        double d = fit_err(f, n, a);
        if (d > e) e = d;
    }
    return e;
}

/* slope factor a minimizing the max over the range's n of the max abs error */
static double fit_alpha(model_fn f, int b)
{
    double best = 1.0, be = 1e9;
    for (int i = 0; i <= 120; i++) { /* coarse: a = 0.4 .. 1.6 */
        double a = 0.4 + 0.01 * i;
        double e = bucket_err(f, b, a, 1);
        if (e < be) {
            be = e;
            best = a;
        }
    }
    double lo = best - 0.012, hi = best + 0.012;
    const double g = 0.6180339887498949;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = bucket_err(f, b, x1, 0), f2 = bucket_err(f, b, x2, 0);
    for (int it = 0; it < 30; it++) {
        if (f1 < f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = bucket_err(f, b, x1, 0);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = bucket_err(f, b, x2, 0);
        }
    }
    return 0.5 * (lo + hi);
}

/* exponent j (m = 2^j <= n) of form A u / (u + n (1 - t)) (form 0), or with form = 1 of
 * both forms, A and B u / (1 + (n - m)(1 - t)), with the least max abs error; *form_out gets
 * the form (ties: A, then the smaller j) */
static int fit_smod(int n, int forms, double *err, int *form_out)
{
    int bj = 0, bf = 0;
    double be = 1e9;
    for (int f = 0; f <= forms; f++)
        for (int j = 0; (1 << j) <= n; j++) {
            double e = fit_err(f ? smodB_fn : smod_fn, n, ldexp(1.0, j));
            if (e < be - 1e-12) {
                be = e;
                bj = j;
                bf = f;
            }
        }
    *err = be;
    if (form_out) *form_out = bf;
    return bj;
}

static int fit_smod_j(int n, double *err)
{
    return fit_smod(n, 0, err, NULL);
}

/* write path only if its content differs; 0 unchanged, 1 written, -1 error */
static int write_if_changed(const char *path, const char *text)
{
    FILE *f = fopen(path, "rb");
    if (f) {
        size_t len = strlen(text);
        char *old = malloc(len + 2);
        size_t got = old ? fread(old, 1, len + 1, f) : 0;
        fclose(f);
        int same = old && got == len && memcmp(old, text, len) == 0;
        free(old);
        if (same) return 0;
    }
    f = fopen(path, "wb");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
        fprintf(stderr, "qshade-spec: cannot write %s: %s\n", path, strerror(errno));
        return -1;
    }
    return 1;
}

/* growable string */
typedef struct {
    char *p;
    size_t len, cap;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = b->cap - b->len;
        int w = vsnprintf(b->p ? b->p + b->len : NULL, b->p ? room : 0, fmt, ap);
        va_end(ap);
        if (w < 0) abort();
        if (b->p && (size_t)w < room) {
            b->len += (size_t)w;
            return;
        }
        size_t nc = (b->cap + (size_t)w + 1) * 2;
        char *np = realloc(b->p, nc);
        if (!np) abort();
        b->p = np;
        b->cap = nc;
    }
}

/* ---- fit ------------------------------------------------------------------------------- */
static int cmd_fit(const char *out)
{
    make_buckets();
    sbuf b = {0};
    sb_printf(&b, "/* spec_fit.h - generated by build/qshade-spec fit (sim/tools/qshade_spec.c); do not\n"
                  " * edit. Regenerate: make spec-table. Fitted on the double-precision models against\n"
                  " * t^n (max abs error over t, 1500 t in [1 - 40/n, 1] + 400 in [0, 1]). */\n");
    sb_printf(&b, "#ifndef QSHADE_SPEC_FIT_H\n#define QSHADE_SPEC_FIT_H\n\n");
    sb_printf(&b, "/* ranges of n: range b holds n in (hi[b-1], hi[b]] */\n");
    sb_printf(&b, "#define QS_SPEC_NBUCKET %d\n", g_nb);
    sb_printf(&b, "static const uint16_t k_spec_bucket_hi[QS_SPEC_NBUCKET] = {");
    for (int i = 0; i < g_nb; i++) sb_printf(&b, "%s%s%d", i ? "," : "", i % 16 ? " " : "\n    ", g_bhi[i]);
    sb_printf(&b, "\n};\n\n");
    sb_printf(&b, "/* poly-fit: s = max(0, 1 - a (n/k)(1 - t))^k, a (Q16) per range of n minimizing the\n"
                  " * max over the range of the max abs error; [0]: k = 2, [1]: k = 3 */\n");
    sb_printf(&b, "static const uint32_t k_spec_poly_fit_q16[2][QS_SPEC_NBUCKET] = {\n");
    for (int k = 2; k <= 3; k++) {
        sb_printf(&b, "    {");
        for (int i = 0; i < g_nb; i++) {
            double a = fit_alpha(k == 2 ? poly2_fn : poly3_fn, i);
            sb_printf(&b, "%s%s%ld", i ? "," : "", i % 10 ? " " : "\n     ", lround(a * 65536.0));
        }
        sb_printf(&b, "},\n");
    }
    sb_printf(&b, "};\n\n");
    int jn[NMAX + 2], fn[NMAX + 2];
    for (int n = 1; n <= NMAX; n++) {
        double e;
        jn[n] = fit_smod(n, 1, &e, &fn[n]);
    }
    enum { RMAX = 256 };
    int nr = 0, rhi[RMAX], rj[RMAX], rf[RMAX];
    for (int n = 1; n <= NMAX; n++) {
        if (n == NMAX || jn[n + 1] != jn[n] || fn[n + 1] != fn[n]) {
            if (nr >= RMAX) {
                fprintf(stderr, "qshade-spec fit: too many schlick-mod ranges\n");
                return 1;
            }
            rhi[nr] = n;
            rj[nr] = jn[n];
            rf[nr] = fn[n];
            nr++;
        }
    }
    sb_printf(&b, "/* schlick-mod: u = t^(2^j); form 0: s = u / (u + n (1 - t)), form 1: s = u / (1 + (n - 2^j)(1 - t));\n"
                  " * j = k_spec_smod_j[r], form = k_spec_smod_form[r] for n <= n_hi[r] (per n the (form, j)\n"
                  " * with the least max abs error among 2^j <= n; equal neighbours merged) */\n");
    sb_printf(&b, "#define QS_SPEC_SMOD_NRANGE %d\n", nr);
    sb_printf(&b, "static const uint16_t k_spec_smod_n_hi[QS_SPEC_SMOD_NRANGE] = {");
    for (int i = 0; i < nr; i++) sb_printf(&b, "%s%s%d", i ? "," : "", i % 16 ? " " : "\n    ", rhi[i]);
    sb_printf(&b, "\n};\nstatic const uint8_t k_spec_smod_j[QS_SPEC_SMOD_NRANGE] = {");
    for (int i = 0; i < nr; i++) sb_printf(&b, "%s%s%d", i ? "," : "", i % 16 ? " " : "\n    ", rj[i]);
    sb_printf(&b, "\n};\nstatic const uint8_t k_spec_smod_form[QS_SPEC_SMOD_NRANGE] = {");
    for (int i = 0; i < nr; i++) sb_printf(&b, "%s%s%d", i ? "," : "", i % 16 ? " " : "\n    ", rf[i]);
    sb_printf(&b, "\n};\n\n#endif\n");
    int w = write_if_changed(out, b.p);
    if (w < 0) return 1;
    printf("qshade-spec fit: %s %s (%d ranges of n, %d schlick-mod ranges)\n", out,
           w ? "written" : "unchanged", g_nb, nr);
    free(b.p);
    return 0;
}

/* ---- error measurement ------------------------------------------------------------------- */
typedef struct {
    double abs[NV][NMAX + 1], rel[NV][NMAX + 1];   /* fixed point */
    double mabs[NV][NMAX + 1], mrel[NV][NMAX + 1]; /* double model (NAN: none) */
    int32_t targ[NV][NMAX + 1];                    /* arg max of abs */
    double cost_lit[NCROW][NMAX + 1], cost_all[NCROW][NMAX + 1];
    int cost_ok;
} results;

static double ref_pow(int32_t t, uint32_t n)
{
    if (t <= 0) return 0.0;
    return pow(t / ONE30, (double)n);
}

/* errors at NREF full-precision t in [lo, hi]; the model's too when ma != NULL */
static void scan(const qs_specular *s, uint32_t n, int32_t lo, int32_t hi, double *ea,
                 int32_t *ta, double *er, double *ma, double *mr)
{
    int64_t w = (int64_t)hi - lo;
    for (int i = 0; i < NREF; i++) {
        int32_t t = (int32_t)(lo + w * i / (NREF - 1));
        double r = ref_pow(t, n);
        double d = fabs(qs_specular_eval(s, t) / ONE30 - r);
        if (d > *ea) {
            *ea = d;
            *ta = t;
        }
        if (r >= 0.5 && d / r > *er) *er = d / r;
        if (ma) {
            double dm = fabs(model(s, n, t / ONE30) - r);
            if (dm > *ma) *ma = dm;
            if (r >= 0.5 && dm / r > *mr) *mr = dm / r;
        }
    }
}

static void measure_n(uint32_t n, results *R, int32_t *pts, double *ref, uint16_t *lut)
{
    int64_t wid = (int64_t)(24.0 * ONE30 / n);
    if (wid > (1 << 30)) wid = 1 << 30;
    for (int i = 0; i < G1; i++) pts[i] = i << 14;
    for (int i = 0; i < G2; i++) pts[G1 + i] = (int32_t)((1 << 30) - wid * i / (G2 - 1));
    for (int i = 0; i < NPTS; i++) ref[i] = ref_pow(pts[i], n);
    for (int v = 0; v < NV; v++) {
        qs_specular s;
        if (qs_specular_setup(&s, k_var[v].m, n, lut, k_var[v].lut) != QS_OK) {
            fprintf(stderr, "qshade-spec: setup %s n=%u failed\n", k_var[v].label, n);
            exit(1);
        }
        double ea = 0, er = 0, ma = 0, mr = 0;
        int ia = 0, ir = -1;
        int has_model = k_var[v].m != QS_SPEC_LUT;
        for (int i = 0; i < NPTS; i++) {
            double d = fabs(qs_specular_eval(&s, pts[i]) / ONE30 - ref[i]);
            if (d > ea) {
                ea = d;
                ia = i;
            }
            if (ref[i] >= 0.5 && d / ref[i] > er) {
                er = d / ref[i];
                ir = i;
            }
            if (has_model) {
                double dm = fabs(model(&s, n, pts[i] / ONE30) - ref[i]);
                if (dm > ma) ma = dm;
                if (ref[i] >= 0.5 && dm / ref[i] > mr) mr = dm / ref[i];
            }
        }
        /* refine: every arg max (abs, rel) +- 2 grid steps at full precision */
        int32_t ta = pts[ia];
        int cand[2] = {ia, ir};
        for (int c = 0; c < 2; c++) {
            if (cand[c] < 0) continue;
            int64_t h = cand[c] < G1 ? (1 << 14) : wid / (G2 - 1) + 1;
            int64_t lo = pts[cand[c]] - 2 * h, hi = pts[cand[c]] + 2 * h;
            if (lo < 0) lo = 0;
            if (hi > (1 << 30)) hi = 1 << 30;
            scan(&s, n, (int32_t)lo, (int32_t)hi, &ea, &ta, &er, has_model ? &ma : NULL, &mr);
        }
        R->abs[v][n] = ea;
        R->rel[v][n] = er;
        R->targ[v][n] = ta;
        R->mabs[v][n] = has_model ? ma : NAN;
        R->mrel[v][n] = has_model ? mr : NAN;
    }
}

static void measure_all(results *R, int jobs, const uint32_t *ns, int nn)
{
    pid_t pid[64];
    if (jobs < 1) jobs = 1;
    if (jobs > 64) jobs = 64;
    for (int w = 0; w < jobs; w++) {
        pid[w] = fork();
        if (pid[w] < 0) {
            perror("fork");
            exit(1);
        }
        if (pid[w] == 0) {
            int32_t *pts = malloc(sizeof(int32_t) * NPTS);
            double *ref = malloc(sizeof(double) * NPTS);
            static uint16_t lut[LUT_MAX];
            if (!pts || !ref) _exit(1);
            for (int i = w; i < nn; i += jobs) measure_n(ns[i], R, pts, ref, lut);
            _exit(0);
        }
    }
    int fail = 0;
    for (int w = 0; w < jobs; w++) {
        int st;
        if (waitpid(pid[w], &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) fail = 1;
    }
    if (fail) {
        fprintf(stderr, "qshade-spec: a measurement worker failed\n");
        exit(1);
    }
}

/* ---- cost (callgrind) ------------------------------------------------------------------ */
NOINLINE static uint32_t loop_eval(const qs_specular *s, const int32_t *t, int cnt)
{
    uint32_t acc = 0;
    for (int i = 0; i < cnt; i++) acc += (uint32_t)qs_specular_eval(s, t[i]);
    return acc;
}

NOINLINE static uint32_t loop_base(const qs_specular *s, const int32_t *t, int cnt)
{
    uint32_t acc = 0;
    for (int i = 0; i < cnt; i++) acc += (uint32_t)t[i] ^ s->n;
    return acc;
}

NOINLINE static uint32_t loop_acos(const qs_specular *s, const int32_t *t, int cnt)
{
    uint32_t acc = 0;
    for (int i = 0; i < cnt; i++) acc += qs_acos_q30(t[i]) ^ s->n;
    return acc;
}

static uint32_t g_lcg;
static uint32_t lcg(void)
{
    g_lcg = g_lcg * 1664525u + 1013904223u;
    return g_lcg;
}

/* the t of the cost runs for n: "lit" uniform in [t_lit, 2^30) with t_lit^n = 1/255, "all"
 * uniform in [0, 2^30]; same for every row */
static void cost_inputs(uint32_t n, int32_t *lit, int32_t *all)
{
    double tl = pow(1.0 / 255.0, 1.0 / n);
    int32_t lo = (int32_t)ceil(tl * ONE30);
    g_lcg = 0x5ec0u + n;
    for (int i = 0; i < NCOST; i++) {
        uint32_t r = lcg() >> 2; /* < 2^30 */
        lit[i] = lo + (int32_t)((uint64_t)r * (uint32_t)((1 << 30) - lo) >> 30);
        all[i] = (int32_t)(lcg() % ((1u << 30) + 1u));
    }
}

static int cmd_cost_driver(int row)
{
    static int32_t lit[NCOST], all[NCOST];
    static uint16_t lut[256];
    volatile uint32_t sink = 0;
    qs_specular s;
    if (row < 0 || row >= NCROW) return 2;
    if (qs_specular_setup(&s, QS_SPEC_EXACT, 1, NULL, 0) != QS_OK) return 1;
    cost_inputs(1, lit, all);
    CALLGRIND_TOGGLE_COLLECT;
    sink += loop_base(&s, lit, NCOST);
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_DUMP_STATS_AT("base");
    for (uint32_t n = 1; n <= NMAX; n++) {
        qs_spec_method m = row == C_ACOS ? QS_SPEC_EXACT : k_cost_method[row];
        if (qs_specular_setup(&s, m, n, lut, 256) != QS_OK) return 1;
        cost_inputs(n, lit, all);
        for (int d = 0; d < 2; d++) {
            const int32_t *t = d ? all : lit;
            CALLGRIND_TOGGLE_COLLECT;
            sink += row == C_ACOS ? loop_acos(&s, t, NCOST) : loop_eval(&s, t, NCOST);
            CALLGRIND_TOGGLE_COLLECT;
            CALLGRIND_DUMP_STATS_AT(d ? "all" : "lit");
        }
    }
    (void)sink;
    return 0;
}

static char g_valgrind[128] = "valgrind ?";

static int read_totals(const char *path, double *tot)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[512];
    int ok = -1;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "totals:", 7) == 0 || strncmp(line, "summary:", 8) == 0) {
            *tot = strtod(strchr(line, ':') + 1, NULL);
            ok = 0;
            if (line[0] == 't') break;
        }
    }
    fclose(f);
    return ok;
}

static int measure_costs(results *R, int jobs, const char *dir)
{
    /* run a private copy of this very program (/proc/self/exe reads even if a concurrent
     * make replaced build/qshade-spec meanwhile) */
    char self[4096];
    snprintf(self, sizeof self, "%s/qshade-spec-cost", dir);
    FILE *in = fopen("/proc/self/exe", "rb"), *cp = fopen(self, "wb");
    if (!in || !cp) {
        fprintf(stderr, "qshade-spec: cannot copy /proc/self/exe to %s\n", self);
        if (in) fclose(in);
        if (cp) fclose(cp);
        return -1;
    }
    char buf[65536];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, got, cp) != got) break;
    fclose(in);
    if (fclose(cp) != 0 || chmod(self, 0755) != 0) {
        fprintf(stderr, "qshade-spec: cannot write %s\n", self);
        return -1;
    }
    int running = 0, next = 0, fail = 0;
    pid_t pids[NCROW];
    while (next < NCROW || running > 0) {
        while (next < NCROW && running < jobs) {
            char out[4200], rowarg[16];
            snprintf(out, sizeof out, "--callgrind-out-file=%s/cg.%d", dir, next);
            snprintf(rowarg, sizeof rowarg, "%d", next);
            pid_t p = fork();
            if (p < 0) {
                perror("fork");
                return -1;
            }
            if (p == 0) {
                char log[4200];
                snprintf(log, sizeof log, "%s/valgrind.%d.log", dir, next);
                FILE *lf = freopen(log, "w", stderr);
                (void)lf;
                execlp("valgrind", "valgrind", "--tool=callgrind", "--collect-atstart=no",
                       "--dump-instr=no", "--dump-line=no", out, self, "cost-driver", rowarg,
                       (char *)NULL);
                _exit(127);
            }
            pids[next++] = p;
            running++;
        }
        int st;
        pid_t p = wait(&st);
        if (p < 0) break;
        running--;
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) fail = 1;
    }
    (void)pids;
    if (fail) {
        fprintf(stderr, "qshade-spec: a callgrind run failed (valgrind installed? logs in %s)\n", dir);
        return -1;
    }
    for (int row = 0; row < NCROW; row++) {
        char path[4200];
        double base;
        snprintf(path, sizeof path, "%s/cg.%d.1", dir, row);
        if (read_totals(path, &base) != 0) {
            fprintf(stderr, "qshade-spec: no callgrind dump %s\n", path);
            return -1;
        }
        unlink(path);
        for (int n = 1; n <= NMAX; n++) {
            for (int d = 0; d < 2; d++) {
                double tot;
                snprintf(path, sizeof path, "%s/cg.%d.%d", dir, row, 2 + 2 * (n - 1) + d);
                if (read_totals(path, &tot) != 0) {
                    fprintf(stderr, "qshade-spec: no callgrind dump %s\n", path);
                    return -1;
                }
                unlink(path);
                double c = (tot - base) / NCOST;
                if (d)
                    R->cost_all[row][n] = c;
                else
                    R->cost_lit[row][n] = c;
            }
        }
        snprintf(path, sizeof path, "%s/cg.%d", dir, row);
        unlink(path);
    }
    R->cost_ok = 1;
    FILE *vp = popen("valgrind --version", "r");
    if (vp) {
        if (fgets(g_valgrind, sizeof g_valgrind, vp)) g_valgrind[strcspn(g_valgrind, "\n")] = '\0';
        pclose(vp);
    }
    return 0;
}

/* ---- outputs ---------------------------------------------------------------------------- */
/* max of a[lo..NMAX] (NAN entries skipped; NAN if all are) */
static double vmax_from(const double *a, int lo, int *arg)
{
    double m = NAN;
    for (int n = lo; n <= NMAX; n++)
        if (!isnan(a[n]) && (isnan(m) || a[n] > m)) {
            m = a[n];
            if (arg) *arg = n;
        }
    return m;
}

static double vmax(const double *a, int *arg)
{
    return vmax_from(a, 1, arg);
}

static double cmean(const double *a)
{
    double s = 0;
    for (int n = 1; n <= NMAX; n++) s += a[n];
    return s / NMAX;
}

static double cmaxv(const double *a)
{
    double m = -1e9;
    for (int n = 1; n <= NMAX; n++)
        if (a[n] > m) m = a[n];
    return m;
}

static uint32_t bound_units(double e)
{
    double u = ceil(e * ERR_UNIT * 1.01) + 1.0;
    return u > ERR_UNIT ? (uint32_t)ERR_UNIT : (uint32_t)u;
}

/* per variant and range of n: bound units, instr x 10 lit, instr x 10 all (as in the table) */
static uint32_t g_tb[3][NV][NB_MAX];

static void bucket_tables(const results *R)
{
    for (int tbl = 0; tbl < 3; tbl++)
        for (int v = 0; v < NV; v++)
            for (int bk = 0; bk < g_nb; bk++) {
                double m = 0;
                int row = k_var[v].cost_row;
                for (int n = bucket_lo(bk); n <= g_bhi[bk]; n++) {
                    double x = tbl == 0 ? R->abs[v][n]
                               : tbl == 1 ? (R->cost_ok ? R->cost_lit[row][n] : 0)
                                          : (R->cost_ok ? R->cost_all[row][n] : 0);
                    if (x > m) m = x;
                }
                uint32_t u = tbl == 0 ? bound_units(m) : (uint32_t)ceil(m * 10.0);
                g_tb[tbl][v][bk] = u > 65535u ? 65535u : u;
            }
}

/* qs_specular_choose's rule on the fresh data: -1 if nothing meets max_err */
static int fresh_choose(int n, uint32_t max_err, int model)
{
    int bk = 0, best = -1;
    while (bk + 1 < g_nb && n > g_bhi[bk]) bk++;
    uint32_t bkey[3] = {0, 0, 0};
    for (int v = 0; v < NV; v++) {
        if (g_tb[0][v][bk] > max_err) continue;
        uint32_t mem = 2u * k_var[v].lut;
        uint32_t key[3] = {model == 0 ? g_tb[1][v][bk] : model == 1 ? g_tb[2][v][bk] : mem,
                           model == 2 ? g_tb[1][v][bk] : mem, g_tb[0][v][bk]};
        if (best < 0 || key[0] < bkey[0] || (key[0] == bkey[0] && key[1] < bkey[1]) ||
            (key[0] == bkey[0] && key[1] == bkey[1] && key[2] < bkey[2])) {
            best = v;
            memcpy(bkey, key, sizeof bkey);
        }
    }
    return best;
}

static void gen_choose(sbuf *b)
{
    static const int ns[] = {1, 4, 10, 32, 100, 300, 1000};
    static const double errs[] = {0.01, 0.1, 0.5, 1, 2, 4, 8, 16, 32};
    static const char *const models[] = {"x86 instructions, highlight (QS_SPEC_COST_X86_LIT)",
                                         "x86 instructions, t uniform (QS_SPEC_COST_X86_ALL)",
                                         "memory (QS_SPEC_COST_MEMORY)"};
    for (int model = 0; model < 3; model++) {
        sb_printf(b, "%s%s:\n\n| max_err (1/255) |", model ? "\n" : "", models[model]);
        for (unsigned i = 0; i < sizeof ns / sizeof ns[0]; i++) sb_printf(b, " n=%d |", ns[i]);
        sb_printf(b, "\n|---:|");
        for (unsigned i = 0; i < sizeof ns / sizeof ns[0]; i++) sb_printf(b, "---|");
        sb_printf(b, "\n");
        for (unsigned e = 0; e < sizeof errs / sizeof errs[0]; e++) {
            sb_printf(b, "| %g |", errs[e]);
            for (unsigned i = 0; i < sizeof ns / sizeof ns[0]; i++) {
                int v = fresh_choose(ns[i], (uint32_t)lround(errs[e] * 256.0), model);
                sb_printf(b, " %s |", v < 0 ? "(none)" : k_var[v].label);
            }
            sb_printf(b, "\n");
        }
    }
}

static int write_table(const char *path)
{
    sbuf b = {0};
    sb_printf(&b, "/* spec_table.h - generated by build/qshade-spec report --table (sim/tools/qshade_spec.c);\n"
                  " * do not edit. Regenerate: make spec-table. For each method (and table size of \"lut\")\n"
                  " * and each range of n below: the max over the range of the measured max abs\n"
                  " * error (t = k << 14 and 32769 t in [1 - 24/n, 1], refined at the arg max), + 1 %% + 1,\n"
                  " * in 1/65280 of full scale, capped at 65280; x86 instructions per eval x 10 counted by\n"
                  " * callgrind (max over the range; \"lut\": measured with 256 entries, the same code for\n"
                  " * every size), t in the highlight (lit) and t uniform in [0, 1] (all). */\n");
    sb_printf(&b, "#ifndef QSHADE_SPEC_TABLE_H\n#define QSHADE_SPEC_TABLE_H\n\n");
    sb_printf(&b, "#define QS_SPEC_TABLE_NBUCKET %d\n#define QS_SPEC_NVAR %d\n", g_nb, NV);
    sb_printf(&b, "/* ranges of n: range b holds n in (hi[b-1], hi[b]] */\n");
    sb_printf(&b, "static const uint16_t k_spec_tbl_hi[QS_SPEC_TABLE_NBUCKET] = {");
    for (int i = 0; i < g_nb; i++) sb_printf(&b, "%s%s%d", i ? "," : "", i % 16 ? " " : "\n    ", g_bhi[i]);
    sb_printf(&b, "\n};\n");
    sb_printf(&b, "static const uint8_t k_spec_var_method[QS_SPEC_NVAR] = {");
    for (int v = 0; v < NV; v++) sb_printf(&b, "%s%d", v ? ", " : "", (int)k_var[v].m);
    sb_printf(&b, "};\nstatic const uint16_t k_spec_var_lut[QS_SPEC_NVAR] = {");
    for (int v = 0; v < NV; v++) sb_printf(&b, "%s%u", v ? ", " : "", k_var[v].lut);
    sb_printf(&b, "};\n");
    for (int tbl = 0; tbl < 3; tbl++) {
        static const char *const nm[3] = {"k_spec_bound", "k_spec_cost_lit", "k_spec_cost_all"};
        sb_printf(&b, "static const uint16_t %s[QS_SPEC_NVAR][QS_SPEC_TABLE_NBUCKET] = {\n", nm[tbl]);
        for (int v = 0; v < NV; v++) {
            sb_printf(&b, "    /* %s */ {", k_var[v].label);
            for (int bk = 0; bk < g_nb; bk++)
                sb_printf(&b, "%s%s%u", bk ? "," : "", bk % 16 ? " " : "\n        ", g_tb[tbl][v][bk]);
            sb_printf(&b, "},\n");
        }
        sb_printf(&b, "};\n");
    }
    sb_printf(&b, "\n#endif\n");
    int w = write_if_changed(path, b.p);
    free(b.p);
    if (w < 0) return -1;
    printf("qshade-spec: %s %s\n", path, w ? "written" : "unchanged");
    return 0;
}

/* replace the text between "<!-- gen:NAME -->" and "<!-- /gen:NAME -->" */
static int doc_replace(char **doc, const char *name, const char *text)
{
    char open[96], close[96];
    snprintf(open, sizeof open, "<!-- gen:%s -->\n", name);
    snprintf(close, sizeof close, "<!-- /gen:%s -->", name);
    char *a = strstr(*doc, open);
    char *z = a ? strstr(a, close) : NULL;
    if (!a || !z) {
        fprintf(stderr, "qshade-spec: docs: markers for '%s' not found\n", name);
        return -1;
    }
    a += strlen(open);
    size_t pre = (size_t)(a - *doc), mid = strlen(text), post = strlen(z);
    char *nd = malloc(pre + mid + post + 1);
    if (!nd) abort();
    memcpy(nd, *doc, pre);
    memcpy(nd + pre, text, mid);
    memcpy(nd + pre + mid, z, post + 1);
    free(*doc);
    *doc = nd;
    return 0;
}

static const int k_show_n[] = {1, 2, 3, 5, 10, 20, 32, 50, 100, 200, 500, 1000};
#define NSHOW ((int)(sizeof k_show_n / sizeof k_show_n[0]))

static void gen_summary(const results *R, sbuf *b)
{
    sb_printf(b, "| method | max abs err (1/255), n = 1..1000 | at n | same, n = 5..1000 | max rel err, t^n >= 0.5 | model (double) max abs (1/255) | model max rel | instr/eval lit: mean (min..max) | instr/eval all: mean | bytes per material (32-bit) |\n");
    sb_printf(b, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int v = 0; v < NV; v++) {
        int an = 0, row = k_var[v].cost_row;
        double ea = vmax(R->abs[v], &an);
        double er = vmax(R->rel[v], NULL);
        double ma = vmax(R->mabs[v], NULL), mr = vmax(R->mrel[v], NULL);
        char mas[32] = "-", mrs[32] = "-", cl[64] = "-", ca[32] = "-";
        if (!isnan(ma)) {
            snprintf(mas, sizeof mas, "%.3f", ma * 255);
            snprintf(mrs, sizeof mrs, "%.2f %%", mr * 100);
        }
        if (R->cost_ok) {
            double lo = 1e9;
            for (int n = 1; n <= NMAX; n++)
                if (R->cost_lit[row][n] < lo) lo = R->cost_lit[row][n];
            snprintf(cl, sizeof cl, "%.1f (%.1f..%.1f)", cmean(R->cost_lit[row]), lo,
                     cmaxv(R->cost_lit[row]));
            snprintf(ca, sizeof ca, "%.1f", cmean(R->cost_all[row]));
        }
        char eas[32], e5s[32];
        double e5 = vmax_from(R->abs[v], 5, NULL);
        snprintf(eas, sizeof eas, ea * 255 < 0.001 ? "%.2e" : "%.3f", ea * 255);
        snprintf(e5s, sizeof e5s, e5 * 255 < 0.001 ? "%.2e" : "%.3f", e5 * 255);
        if (!isnan(ma) && ma * 255 < 0.001) snprintf(mas, sizeof mas, "%.2e", ma * 255);
        char ers[32];
        snprintf(ers, sizeof ers, er * 100 < 0.01 ? "%.1e %%" : "%.2f %%", er * 100);
        sb_printf(b, "| %s | %s | %d | %s | %s | %s | %s | %s | %s | %u |\n", k_var[v].label,
                  eas, an, e5s, ers, mas, mrs, cl, ca,
                  (unsigned)(28u + 2u * k_var[v].lut));
    }
    double dmax = 0;
    for (int v = 0; v < NV; v++)
        for (int n = 1; n <= NMAX; n++)
            if (!isnan(R->mabs[v][n]) && fabs(R->abs[v][n] - R->mabs[v][n]) > dmax)
                dmax = fabs(R->abs[v][n] - R->mabs[v][n]);
    sb_printf(b, "\nFixed point against the double model: the max abs errors differ by at most %.2g/255 "
                 "(any method, any n).\n", dmax * 255);
    if (R->cost_ok) {
        double lo = 1e9, hi = 0;
        for (int r = C_COS1L; r <= C_COS4S; r++)
            for (int n = 1; n <= NMAX; n++) {
                double d = R->cost_lit[r][n] - R->cost_lit[C_ACOS][n];
                if (d < lo) lo = d;
                if (d > hi) hi = d;
            }
        sb_printf(b, "cosk from a known angle (cosk minus `acos alone`, per n): %.0f..%.0f instructions.\n",
                  lo, hi);
    }
    sb_printf(b, "\nCompiler: gcc %s, -std=c11 -O2 (the host build); %s.\n", __VERSION__, g_valgrind);
    if (R->cost_ok)
        sb_printf(b, "\n`acos alone` (qs_acos_q30 in the same loop): %.1f instructions per eval, so "
                     "cosk from a known angle costs that much less.\n",
                  cmean(R->cost_lit[C_ACOS]));
}

static void gen_per_n(const results *R, sbuf *b)
{
    sb_printf(b, "| method |");
    for (int i = 0; i < NSHOW; i++) sb_printf(b, " n=%d |", k_show_n[i]);
    sb_printf(b, "\n|---|");
    for (int i = 0; i < NSHOW; i++) sb_printf(b, "---:|");
    sb_printf(b, "\n");
    for (int v = 0; v < NV; v++) {
        sb_printf(b, "| %s |", k_var[v].label);
        for (int i = 0; i < NSHOW; i++) sb_printf(b, " %.3g |", R->abs[v][k_show_n[i]] * 255);
        sb_printf(b, "\n");
    }
    if (R->cost_ok) {
        sb_printf(b, "\nInstructions per eval (x86, callgrind, t in the highlight):\n\n| method |");
        for (int i = 0; i < NSHOW; i++) sb_printf(b, " n=%d |", k_show_n[i]);
        sb_printf(b, "\n|---|");
        for (int i = 0; i < NSHOW; i++) sb_printf(b, "---:|");
        sb_printf(b, "\n");
        for (int r = 0; r < NCROW; r++) {
            sb_printf(b, "| %s |", k_cost_label[r]);
            for (int i = 0; i < NSHOW; i++) sb_printf(b, " %.1f |", R->cost_lit[r][k_show_n[i]]);
            sb_printf(b, "\n");
        }
    }
}

/* the n in 1..1000 where a[n] <= lim, as ranges "1-3, 7" ("none") */
static void where_holds(const double *a, double lim, char *out, size_t len)
{
    size_t o = 0;
    out[0] = '\0';
    for (int n = 1; n <= NMAX; n++) {
        if (!(a[n] <= lim)) continue;
        int z = n;
        while (z + 1 <= NMAX && a[z + 1] <= lim) z++;
        int w = z > n ? snprintf(out + o, len - o, "%s%d-%d", o ? ", " : "", n, z)
                      : snprintf(out + o, len - o, "%s%d", o ? ", " : "", n);
        if (w < 0 || (size_t)w >= len - o) break;
        o += (size_t)w;
        n = z;
    }
    if (o == 0) snprintf(out, len, "none");
}

static void gen_claim(const results *R, sbuf *b)
{
    sb_printf(b, "| method | max rel err (t^n >= 0.5), n = 1..1000 | same, n >= k | n with rel <= 3 %% | max abs err (full scale), n = 1..1000 | same, n >= k | n with abs <= 0.03 |\n");
    sb_printf(b, "|---|---:|---:|---|---:|---:|---|\n");
    for (int v = 0; v < NV; v++) {
        int sq, k = cosk_k(k_var[v].m, &sq);
        if (!k) continue;
        char hr[256], ha[256];
        where_holds(R->rel[v], 0.03, hr, sizeof hr);
        where_holds(R->abs[v], 0.03, ha, sizeof ha);
        sb_printf(b, "| %s | %.2f %% | %.2f %% | %s | %.4f | %.4f | %s |\n", k_var[v].label,
                  vmax(R->rel[v], NULL) * 100, vmax_from(R->rel[v], k, NULL) * 100, hr,
                  vmax(R->abs[v], NULL), vmax_from(R->abs[v], k, NULL), ha);
    }
    /* model sweep over k, c = sqrt(n/k) */
    sb_printf(b, "\nDouble-precision model, c = sqrt(n/k), more k (every n = k..1000; 1000 t in "
                 "[1 - 1/n, 1], 1500 in [1 - 40/n, 1], 400 in [0, 1]):\n\n| k | max rel err (t^n >= 0.5) | max abs err | at n = 1000: rel / abs |\n|---:|---:|---:|---:|\n");
    for (int k = 1; k <= 12; k++) {
        double mr = 0, ma = 0, r1000 = 0, a1000 = 0;
        for (int n = k; n <= NMAX; n++) {
            double c = sqrt((double)n / k), er = 0, ea = 0;
            double lo = n > 40 ? 1.0 - 40.0 / n : 0.0;
            for (int i = 0; i <= 2900; i++) {
                double t = i <= 1500   ? lo + (1.0 - lo) * i / 1500.0
                           : i <= 1900 ? (i - 1501) / 399.0
                                       : 1.0 - (i - 1901) / 999.0 / n;
                if (t < 0) t = 0;
                double r = pow(t, n), d = fabs(cosk_model(t, c, k) - r);
                if (t <= 0) d = 0; /* s(0) = 0 by definition */
                if (d > ea) ea = d;
                if (r >= 0.5 && d / r > er) er = d / r;
            }
            if (er > mr) mr = er;
            if (ea > ma) ma = ea;
            if (n == NMAX) {
                r1000 = er;
                a1000 = ea;
            }
        }
        sb_printf(b, "| %d | %.2f %% | %.4f | %.2f %% / %.4f |\n", k, mr * 100, ma, r1000 * 100, a1000);
    }
}

static void gen_smod(sbuf *b)
{
    sb_printf(b, "| n | m = 2^j | form | model max abs (1/255) |\n|---|---:|---|---:|\n");
    int jn[NMAX + 2], fm[NMAX + 2];
    double en[NMAX + 1];
    for (int n = 1; n <= NMAX; n++) {
        qs_specular s;
        if (qs_specular_setup(&s, QS_SPEC_SCHLICK_MOD, (uint32_t)n, NULL, 0) != QS_OK) return;
        jn[n] = s.k;
        fm[n] = s.sh;
        en[n] = fit_err(s.sh ? smodB_fn : smod_fn, n, ldexp(1.0, s.k));
    }
    int lo = 1;
    for (int n = 1; n <= NMAX; n++) {
        if (n == NMAX || jn[n + 1] != jn[n] || fm[n + 1] != fm[n]) {
            double e = 0;
            for (int i = lo; i <= n; i++)
                if (en[i] > e) e = en[i];
            if (lo == n)
                sb_printf(b, "| %d | %d | %s | %.2f |\n", n, 1 << jn[n], fm[n] ? "B" : "A", e * 255);
            else
                sb_printf(b, "| %d..%d | %d | %s | %.2f |\n", lo, n, 1 << jn[n], fm[n] ? "B" : "A", e * 255);
            lo = n + 1;
        }
    }
    double wa = 0, wb = 0, wh = 0, ma = 0, mb = 0, mh = 0;
    for (int n = 1; n <= NMAX; n++) {
        double ea, eb = 1e9;
        fit_smod_j(n, &ea);
        for (int j = 0; (1 << j) <= n; j++) {
            double x = fit_err(smodB_fn, n, ldexp(1.0, j));
            if (x < eb) eb = x;
        }
        double eh = ea < eb ? ea : eb;
        wa = fmax(wa, ea);
        wb = fmax(wb, eb);
        wh = fmax(wh, eh);
        ma += ea / NMAX;
        mb += eb / NMAX;
        mh += eh / NMAX;
    }
    sb_printf(b, "\nThe two forms on the double models (max abs error in 1/255), each with its own best "
                 "m = 2^j per n, over n = 1..1000: A alone worst %.2f, mean %.2f; B alone worst %.2f, "
                 "mean %.2f; the better of both per n (what is implemented) worst %.2f, mean %.2f. "
                 "Some n, with the best m of all 1..n for A (m need not be a power of two) for comparison:\n\n"
                 "| n | A, best 2^j | B, best 2^j | A, best m of 1..n (m/n) |\n|---:|---:|---:|---:|\n",
              wa * 255, ma * 255, wb * 255, mb * 255, wh * 255, mh * 255);
    static const int ns[] = {2, 4, 10, 32, 100, 320, 1000};
    for (unsigned i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        int n = ns[i];
        double e, eb;
        int j = fit_smod_j(n, &e), fb;
        int jb = fit_smod(n, 1, &eb, &fb);
        if (!fb) { /* B's own best j */
            eb = 1e9;
            for (int q = 0; (1 << q) <= n; q++) {
                double x = fit_err(smodB_fn, n, ldexp(1.0, q));
                if (x < eb) {
                    eb = x;
                    jb = q;
                }
            }
        }
        int bm = 1;
        double be = 1e9;
        for (int m = 1; m <= n; m++) {
            double x = fit_err(smod_fn, n, m);
            if (x < be) {
                be = x;
                bm = m;
            }
        }
        sb_printf(b, "| %d | %.2f (m = %d) | %.2f (m = %d) | %.2f (m = %d, %.2f) |\n", n, e * 255,
                  1 << j, eb * 255, 1 << jb, be * 255, bm, (double)bm / n);
    }
}

static void gen_polyfit(sbuf *b)
{
    sb_printf(b, "| n | a (k = 2) | a (k = 3) |\n|---|---:|---:|\n");
    static const int ns[] = {1, 2, 3, 4, 5, 8, 10, 16, 20, 32, 64, 100, 200, 500, 1000};
    for (unsigned i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        qs_specular s2, s3;
        uint32_t n = (uint32_t)ns[i];
        if (qs_specular_setup(&s2, QS_SPEC_POLY2_FIT, n, NULL, 0) != QS_OK ||
            qs_specular_setup(&s3, QS_SPEC_POLY3_FIT, n, NULL, 0) != QS_OK)
            return;
        sb_printf(b, "| %u | %.4f | %.4f |\n", n, s2.c / 1048576.0 * 2 / n, s3.c / 1048576.0 * 3 / n);
    }
}

/* plots with gnuplot: error vs n (approximations; exact and tables), relative error of cosk
 * vs n, error vs cost. Data and script in build/spec/. */
static const char *const k_colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                       "#8c564b", "#e377c2", "#7f7f7f", "#17becf", "#bcbd22",
                                       "#000000", "#ff00ff"};
#define NCOLORS ((int)(sizeof k_colors / sizeof k_colors[0]))

static int var_index(const char *label)
{
    for (int v = 0; v < NV; v++)
        if (strcmp(k_var[v].label, label) == 0) return v;
    return -1;
}

static void plot_lines(FILE *f, const char *const *show, int nshow, int col_off)
{
    fprintf(f, "plot ");
    for (int i = 0; i < nshow; i++) {
        int v = var_index(show[i]);
        if (v < 0) continue;
        fprintf(f, "%s'build/spec/err_vs_n.dat' using 1:%d with lines lw 2 lc rgb '%s' dt %d title '%s'",
                i ? ", \\\n     " : "", col_off + v + 2, k_colors[i % NCOLORS], 1 + i / NCOLORS,
                k_var[v].label);
    }
    fprintf(f, "\n");
}

static int write_plots(const results *R, const char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    if (system(cmd) != 0) return -1;
    FILE *f = fopen("build/spec/err_vs_n.dat", "w");
    if (!f) {
        fprintf(stderr, "qshade-spec: cannot write build/spec/err_vs_n.dat\n");
        return -1;
    }
    /* column v + 2: abs error of variant v (1/255), NV + v + 2: rel error (%) */
    fprintf(f, "# n, abs error (1/255) of:");
    for (int v = 0; v < NV; v++) fprintf(f, " %s", k_var[v].label);
    fprintf(f, ", then rel error (%%) of the same\n");
    for (int n = 1; n <= NMAX; n++) {
        fprintf(f, "%d", n);
        for (int v = 0; v < NV; v++) fprintf(f, " %.6g", fmax(R->abs[v][n] * 255, 1e-5));
        for (int v = 0; v < NV; v++) fprintf(f, " %.6g", fmax(R->rel[v][n] * 100, 1e-3));
        fprintf(f, "\n");
    }
    fclose(f);
    f = fopen("build/spec/err_vs_cost.dat", "w");
    if (!f) return -1;
    static const char *const on_cost[] = {"exact", "lut16", "lut64", "lut256", "lut1024",
                                          "cosk3-lin", "cosk1-sqrt", "cosk2-sqrt",
                                          "cosk3-sqrt", "cosk4-sqrt", "schlick", "schlick-mod",
                                          "poly2", "poly3", "poly2-fit", "poly3-fit"};
    for (unsigned i = 0; i < sizeof on_cost / sizeof on_cost[0]; i++) {
        int v = var_index(on_cost[i]);
        int row = k_var[v].cost_row;
        fprintf(f, "%.2f %.6g %s\n", R->cost_ok ? cmean(R->cost_lit[row]) : 1.0,
                fmax(vmax_from(R->abs[v], 5, NULL) * 255, 1e-5), k_var[v].label);
    }
    fclose(f);
    f = fopen("build/spec/plots.gp", "w");
    if (!f) return -1;
    fprintf(f, "set terminal pngcairo size 1100,700 font ',10'\nset logscale xy\nset grid\n"
               "set key outside right noenhanced\nset termoption noenhanced\nset xlabel 'shininess n'\nset format y '%%g'\n");
    static const char *const approx[] = {"cosk1-lin", "cosk3-lin", "cosk1-sqrt", "cosk2-sqrt",
                                         "cosk3-sqrt", "cosk4-sqrt", "schlick", "schlick-mod",
                                         "poly2", "poly3", "poly2-fit", "poly3-fit"};
    fprintf(f, "set output '%s/err_vs_n.png'\nset ylabel 'max abs error over t (1/255 of full scale)'\n"
               "set yrange [0.5:300]\n"
               "set title 'Approximations of t^n: max abs error per n (0 where the form is exact, e.g. n = k)'\n",
            dir);
    plot_lines(f, approx, (int)(sizeof approx / sizeof approx[0]), 0);
    static const char *const tables[] = {"exact", "lut16", "lut32", "lut64", "lut128", "lut256",
                                         "lut512", "lut1024"};
    fprintf(f, "set output '%s/err_vs_n_exact_lut.png'\nset yrange [1e-5:20]\n"
               "set title 'exact and lut (entries per material): max abs error per n'\n",
            dir);
    plot_lines(f, tables, (int)(sizeof tables / sizeof tables[0]), 0);
    static const char *const cosk[] = {"cosk1-lin", "cosk2-lin", "cosk3-lin", "cosk4-lin",
                                       "cosk1-sqrt", "cosk2-sqrt", "cosk3-sqrt", "cosk4-sqrt"};
    fprintf(f, "set output '%s/cosk_rel_vs_n.png'\nset yrange [0.01:200]\n"
               "set ylabel 'max relative error where t^n >= 0.5 (%%)'\n"
               "set title 'cos^k(c acos t), c = n/k (lin) and c = sqrt(n/k) (sqrt): relative error; dashed: the claimed 3 %%'\n"
               "set arrow 1 from 1,3 to 1000,3 nohead dt 2 lw 2 lc rgb 'black'\n",
            dir);
    plot_lines(f, cosk, 8, NV);
    fprintf(f, "unset arrow 1\nset yrange [1e-5:500]\nset xrange [15:800]\n"
               "set xlabel 'x86 instructions per eval (callgrind, t in the highlight, mean over n = 1..1000)'\n"
               "set ylabel 'max abs error over n = 5..1000 (1/255)'\n"
               "set title 'Error against cost (exact: error 2e-5/255)'\nunset key\n"
               "set output '%s/err_vs_cost.png'\n"
               "plot 'build/spec/err_vs_cost.dat' using 1:2 with points pt 7 ps 1.5 lc rgb '#1f77b4', "
               "'' using 1:2:3 with labels offset 0,1 font ',9'\n",
            dir);
    fclose(f);
    int rc = system("gnuplot build/spec/plots.gp");
    if (rc != 0) {
        fprintf(stderr, "qshade-spec: gnuplot failed (apt-get install gnuplot-nox); plots skipped\n");
        return -1;
    }
    printf("qshade-spec: plots in %s/ (err_vs_n.png, err_vs_n_exact_lut.png, cosk_rel_vs_n.png, "
           "err_vs_cost.png)\n", dir);
    return 0;
}

static int write_docs(const results *R, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "qshade-spec: cannot read %s\n", path);
        return -1;
    }
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *doc = malloc((size_t)len + 1);
    if (!doc || fread(doc, 1, (size_t)len, f) != (size_t)len) {
        fclose(f);
        return -1;
    }
    doc[len] = '\0';
    fclose(f);
    sbuf s = {0};
    gen_summary(R, &s);
    int rc = doc_replace(&doc, "summary", s.p);
    s.len = 0;
    gen_per_n(R, &s);
    rc |= doc_replace(&doc, "per-n", s.p);
    s.len = 0;
    gen_claim(R, &s);
    rc |= doc_replace(&doc, "claim", s.p);
    s.len = 0;
    gen_smod(&s);
    rc |= doc_replace(&doc, "smod", s.p);
    s.len = 0;
    gen_polyfit(&s);
    rc |= doc_replace(&doc, "polyfit", s.p);
    s.len = 0;
    gen_choose(&s);
    rc |= doc_replace(&doc, "choose", s.p);
    free(s.p);
    if (rc == 0) rc = write_if_changed(path, doc) < 0 ? -1 : 0;
    free(doc);
    if (rc == 0) printf("qshade-spec: %s updated\n", path);
    return rc;
}

static void print_summary(const results *R, int quick, const uint32_t *ns, int nn)
{
    if (quick) {
        printf("%-12s", "method");
        for (int i = 0; i < nn; i++) printf(" n=%-6u", ns[i]);
        printf("  (max abs error, 1/255)\n");
        for (int v = 0; v < NV; v++) {
            printf("%-12s", k_var[v].label);
            for (int i = 0; i < nn; i++) printf(" %-8.4f", R->abs[v][ns[i]] * 255);
            printf("\n");
        }
        return;
    }
    sbuf s = {0};
    gen_summary(R, &s);
    fputs(s.p, stdout);
    s.len = 0;
    gen_claim(R, &s);
    printf("\n");
    fputs(s.p, stdout);
    free(s.p);
}

/* ---- command lines (sim/cli.h) ------------------------------------------------------------- */
#define SPEC_EXIT "a file could not be written, a measurement or callgrind run failed"
static void usage_fit(FILE *f)
{
    fprintf(f, "usage: qshade-spec fit OUT.h\n"
               "  fit the per-n constants of schlick-mod, poly2-fit and poly3-fit on the double models;\n"
               "  write OUT.h (firmware/src/specular/spec_fit.h) if it changed\n");
}
static void usage_report(FILE *f)
{
    fprintf(f, "usage: qshade-spec report [--jobs J] [--table OUT.h] [--docs DOC.md] [--plots DIR] [--quick]\n"
               "  measure every method for every n in 1..1000 (J processes, 1..256, default 2) and print the\n"
               "  tables; --table writes spec_table.h, --docs rewrites DOC.md's generated sections, --plots\n"
               "  writes PNGs with gnuplot; --quick: 8 n only, no cost runs, no outputs\n");
}
static void usage(FILE *f)
{
    usage_fit(f), usage_report(f);
    fprintf(f, "  (qshade-spec cost-driver ROW: internal, run under callgrind by report)\n"
               "  qshade-spec COMMAND --help: that command's usage\n");
    qsim_cli_exit_help(f, SPEC_EXIT);
}
static void usage_fit_all(FILE *f) { usage_fit(f), qsim_cli_exit_help(f, SPEC_EXIT); }
static void usage_report_all(FILE *f) { usage_report(f), qsim_cli_exit_help(f, SPEC_EXIT); }
static void usage_driver_all(FILE *f)
{
    fprintf(f, "usage: qshade-spec cost-driver ROW   (internal: the loops report counts under callgrind)\n");
    qsim_cli_exit_help(f, SPEC_EXIT);
}
enum { O_JOBS = QSIM_OPT_LONG, O_TABLE, O_DOCS, O_PLOTS, O_QUICK };

static int spec_fit(int argc, char **argv)
{
    static const struct option longopts[] = {QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-spec", "fit", usage_fit_all, "", longopts);
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;)
        if (o == QSIM_CLI_STOP) return cl.status;
    if (optind >= argc) return qsim_cli_usage_error(&cl, "missing the output header (OUT.h)");
    if (optind + 1 < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind + 1]);
    return cmd_fit(argv[optind]);
}

static int spec_cost_driver(int argc, char **argv)
{
    static const struct option longopts[] = {QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-spec", "cost-driver", usage_driver_all, "", longopts);
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;)
        if (o == QSIM_CLI_STOP) return cl.status;
    long row;
    if (optind + 1 != argc) return qsim_cli_usage_error(&cl, "want one operand, ROW");
    if (!qsim_parse_long(argv[optind], 10, 0, NCROW - 1, &row))
        return qsim_cli_bad(&cl, "ROW", argv[optind], "want an integer in 0..%d", NCROW - 1);
    return cmd_cost_driver((int)row);
}

static int cmd_report(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"jobs", required_argument, NULL, O_JOBS}, {"table", required_argument, NULL, O_TABLE},
        {"docs", required_argument, NULL, O_DOCS}, {"plots", required_argument, NULL, O_PLOTS},
        {"quick", no_argument, NULL, O_QUICK}, QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    qsim_cli cl;
    qsim_cli_init(&cl, "qshade-spec", "report", usage_report_all, "", longopts);
    int jobs = 2, quick = 0;
    long jobs_l;
    const char *table = NULL, *docs = NULL, *plots = NULL;
    for (int o; (o = qsim_cli_next(&cl, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return cl.status;
        case O_JOBS:
            if (!qsim_cli_long(&cl, 10, 1, 256, &jobs_l)) return cl.status;
            jobs = (int)jobs_l;
            break;
        case O_TABLE: table = cl.arg; break;
        case O_DOCS: docs = cl.arg; break;
        case O_PLOTS: plots = cl.arg; break;
        case O_QUICK: quick = 1; break;
        default: return qsim_cli_usage_error(&cl, "option '%s' not handled", cl.name);
        }
    }
    if (optind < argc) return qsim_cli_usage_error(&cl, "unexpected argument '%s'", argv[optind]);
    make_buckets();
    results *R = mmap(NULL, sizeof(results), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (R == MAP_FAILED) {
        perror("mmap");
        return 1;
    }
    static uint32_t ns[NMAX];
    int nn = 0;
    if (quick) {
        static const uint32_t q[] = {1, 2, 3, 10, 32, 100, 999, 1000};
        for (unsigned i = 0; i < 8; i++) ns[nn++] = q[i];
    } else {
        for (uint32_t n = 1; n <= NMAX; n++) ns[nn++] = n;
    }
    if (system("mkdir -p build/spec") != 0) return 1;
    time_t t0 = time(NULL);
    measure_all(R, jobs, ns, nn);
    printf("qshade-spec: errors measured for %d n x %d methods in %ld s\n", nn, NV,
           (long)(time(NULL) - t0));
    if (!quick) {
        t0 = time(NULL);
        if (measure_costs(R, jobs, "build/spec") != 0) return 1;
        printf("qshade-spec: costs counted (%d callgrind runs) in %ld s\n", NCROW,
               (long)(time(NULL) - t0));
    }
    print_summary(R, quick, ns, nn);
    if (quick) return 0;
    bucket_tables(R);
    int rc = 0;
    if (table && write_table(table) != 0) rc = 1;
    if (docs && write_docs(R, docs) != 0) rc = 1;
    if (plots && write_plots(R, plots) != 0) rc = 1;
    return rc;
}

int main(int argc, char **argv)
{
    static const qsim_cli_cmd cmds[] = {{"fit", spec_fit}, {"report", cmd_report}, {"cost-driver", spec_cost_driver}};
    return qsim_cli_dispatch(argc, argv, "qshade-spec", usage, cmds, sizeof cmds / sizeof cmds[0], NULL);
}
