/* SPDX-License-Identifier: MIT */
/* qshade/specular.h - the specular factor s(t) ~ t^n, t = N.H, exact and approximated.
 *
 * One material sets up a qs_specular once (qs_specular_setup: every
 * per-n constant and table), then the span loops call qs_specular_eval(&spec, t) per pixel.
 *
 * Formats: t is Q1.30 (any int32; t <= 0 gives 0, t >= 2^30 gives 2^30), s is Q1.30 in
 * [0, 2^30]. Every method returns exactly 2^30 (full scale) for t >= 2^30 and 0 for t <= 0.
 * Shininess n: 1..QS_SPEC_N_MAX.
 *
 * Methods (qs_spec_method, name for --specular in quotes; what is per material / per eval):
 *   "exact"        t^n by binary exponentiation (qs_powi_q30). Per eval: <= 2 log2(n)
 *                  32x32->64 multiplies. Error <= 125 ulp of 2^-30 (n <= 1000).
 *   "lut"          table of t^n (uint16, Q1.15) over [t_lo, 1] in caller storage, linear
 *                  interpolation; t_lo = largest t with t^n <= 2^-14 (below it s = 0).
 *                  Per material: entries * qs_powi_q30. Per eval: 1 64-bit multiply, 1 32-bit
 *                  multiply, 2 table reads. Memory: 2 * entries bytes.
 *   "coskK-lin"    cos^K(c gamma), gamma = acos(t), c = n/K (the paper's text as extracted),
 *   "coskK-sqrt"   c = sqrt(n/K) (matches t^n to 2nd order at gamma = 0); K = 1..4; c
 *                  gamma >= pi/2 gives 0. Per material: c (Q12.20). Per eval: qs_acos_q30,
 *                  1 multiply, qs_cos_q30, K - 1 multiplies.
 *   "schlick"      t / (t + n (1 - t)) (Schlick 1994). Per eval: one quotient, done without a
 *                  division instruction (normalize, 65-entry reciprocal seed with linear
 *                  interpolation, one Newton step, 4 64-bit multiplies; relative error of the
 *                  quotient <= 2^-25).
 *   "schlick-mod"  u = t^m, m = 2^j; form A: u / (u + n (1 - t)), form B: u / (1 + (n - m)(1 - t)):
 *                  s(1) = 1 and s'(1) = n for every m; (form, j) per range of n fitted by
 *                  measurement (sim/tools/qshade_spec.c, table in docs/specular.md).
 *                  Per eval: j squarings + the quotient as "schlick".
 *   "poly2" "poly3"  max(0, 1 - (n/k)(1 - t))^k, k = 2, 3 (s'(1) = n). Per eval: <= 3
 *                  multiplies.
 *   "poly2-fit" "poly3-fit"  max(0, 1 - a (n/k)(1 - t))^k with a per n range fitted for the
 *                  least max abs error (a ~ 0.71 for k = 2, ~ 0.80 for k = 3 at large n).
 * Measured max errors and costs for every n in 1..1000: docs/specular.md; the bounds the
 * tests assert and qs_specular_choose uses come from that measurement (generated table).
 *
 * Every function is integer-only, freestanding and bounded in time (stated per function). */
#ifndef QSHADE_SPEC_H
#define QSHADE_SPEC_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/config.h"
#include "qshade/err.h"
#include "qshade/fixed.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QS_SPEC_N_MAX 1000u
#define QS_SPEC_LUT_MIN 2u      /* table entries */
#define QS_SPEC_LUT_MAX 65536u
#define QS_SPEC_LUT_CUT_Q30 65536 /* lut: t^n <= 2^-14 below t_lo, where s = 0 */

typedef enum {
    QS_SPEC_EXACT = 0,
    QS_SPEC_LUT,
    QS_SPEC_COSK1_LIN,
    QS_SPEC_COSK2_LIN,
    QS_SPEC_COSK3_LIN,
    QS_SPEC_COSK4_LIN,
    QS_SPEC_COSK1_SQRT,
    QS_SPEC_COSK2_SQRT,
    QS_SPEC_COSK3_SQRT,
    QS_SPEC_COSK4_SQRT,
    QS_SPEC_SCHLICK,
    QS_SPEC_SCHLICK_MOD,
    QS_SPEC_POLY2,
    QS_SPEC_POLY3,
    QS_SPEC_POLY2_FIT,
    QS_SPEC_POLY3_FIT,
    QS_SPEC_METHOD_COUNT
} qs_spec_method;

/* Evaluation kernels (several methods share one). */
enum { QS_SPEC_K_EXACT, QS_SPEC_K_LUT, QS_SPEC_K_COSK, QS_SPEC_K_SCHLICK, QS_SPEC_K_POLY };

/* Per-material state (filled by qs_specular_setup; read-only afterwards, may be shared).
 * 28 bytes on a 32-bit target (+ the caller's table for "lut"). */
typedef struct {
    uint8_t method;  /* qs_spec_method */
    uint8_t kernel;  /* QS_SPEC_K_* */
    uint8_t k;       /* cosk, poly: the power k; schlick(-mod): j, numerator u = t^(2^j) */
    uint8_t sh;      /* lut: position shift; schlick-mod: the form (0: A, 1: B) */
    uint16_t n;      /* shininess */
    uint16_t unused;
    uint32_t c;      /* cosk: angle factor, poly: slope, both Q12.20 (< 2^30); schlick: the
                      * denominator's factor of (1 - t), an integer <= n */
    q1_30_t t_lo;    /* lut: table start */
    uint32_t scale;  /* lut: position = ((t - t_lo) * scale) >> sh, Q16 table index */
    uint32_t last;   /* lut: entries - 1 */
    const uint16_t *lut; /* lut: entries, Q1.15, non-decreasing, lut[last] = 2^15 */
} qs_specular;

/* Set up spec for method and shininess n (1..1000). For QS_SPEC_LUT, lut points to
 * lut_entries (2..65536) uint16 in caller storage that spec keeps using (keep it alive);
 * other methods ignore lut and lut_entries. Errors (spec and lut unchanged): QS_EINVAL (NULL
 * spec, bad method, NULL lut for "lut"), QS_ERANGE (n or lut_entries out of range),
 * QS_ENOTSUP (method switched off in qshade_config.h). Time: "lut" O(lut_entries * log n +
 * 31 log n), the others O(1) (a search in a 64-entry table at most). */
qs_err qs_specular_setup(qs_specular *spec, qs_spec_method method, uint32_t n, uint16_t *lut,
                         uint32_t lut_entries);

/* qs_specular_eval out of line (for a function pointer; it also puts every kernel into the
 * freestanding link check). Cannot fail. */
q1_30_t qs_specular_eval_call(const qs_specular *spec, q1_30_t t);

/* Name of a method ("exact", "lut", "cosk3-sqrt", ...; "?" for a bad value). Cannot fail. */
const char *qs_specular_name(qs_spec_method m);
/* Method by name (as qs_specular_name). QS_EINVAL for NULL or an unknown name. */
qs_err qs_specular_parse(const char *name, qs_spec_method *out);

/* ---- choosing by measured error and cost (QS_CFG_SPECULAR_CHOOSE) ---------------------------
 * Error bounds and costs come from sim/tools/qshade_spec.c (make spec-table), generated into
 * firmware/src/specular/spec_table.h: for each method (and table size for "lut"), per range of n,
 * the max over the range of the measured max abs error, + 1 % + 1 unit, in units of
 * 1/256 of an 8-bit step (1/65280 of full scale), and x86 instructions per eval (callgrind).
 * "lut" is measured with 16, 32, ..., 1024 entries; a larger table gets the bound of the
 * largest measured size below it. */
#define QS_SPEC_ERR_UNIT 65280u /* bounds are in 1/65280 of full scale (256 = 1/255) */

typedef enum {
    QS_SPEC_COST_X86_LIT = 0, /* instructions per eval, t in the highlight (t^n >= 1/255) */
    QS_SPEC_COST_X86_ALL,     /* instructions per eval, t uniform in [0, 1] */
    QS_SPEC_COST_MEMORY,      /* bytes per material beyond the struct; ties: X86_LIT */
    QS_SPEC_COST_COUNT
} qs_spec_cost;

typedef struct {
    qs_spec_method method;
    uint32_t lut_entries;  /* table size to set up with ("lut"), else 0 */
    uint32_t bound;        /* measured max abs error bound, 1/65280 of full scale */
    uint32_t cost_lit_x10; /* x86 instructions per eval x 10, highlight */
    uint32_t cost_all_x10; /* same, t uniform in [0, 1] */
    uint32_t lut_bytes;    /* caller storage: 2 * lut_entries */
} qs_spec_choice;

/* The cheapest compiled-in method (by cost_model; ties: memory, then lower bound) whose
 * bound for n is <= max_err (1/65280 of full scale; 256 = 1/255). QS_EINVAL for NULL out or
 * a bad cost_model, QS_ERANGE for n outside 1..1000 or when no method meets max_err
 * (out unchanged then). Time: O(methods), about 22 table reads. */
qs_err qs_specular_choose(uint32_t n, uint32_t max_err, qs_spec_cost cost_model,
                          qs_spec_choice *out);

/* The measured data of method (with lut_entries for "lut") at n, as qs_specular_choose sees
 * it: out->bound, costs, bytes ("lut": lut_entries of the measured size used). QS_EINVAL
 * (NULL, bad method), QS_ERANGE (n; "lut" with fewer entries than the smallest measured
 * table), QS_ENOTSUP (switched off). Time: O(methods). */
qs_err qs_specular_info(qs_spec_method method, uint32_t n, uint32_t lut_entries,
                        qs_spec_choice *out);
/* Just the bound of qs_specular_info (1/65280 of full scale). Errors as there. */
qs_err qs_specular_bound(qs_spec_method method, uint32_t n, uint32_t lut_entries,
                         uint32_t *bound);

/* ---- per-pixel evaluation ---------------------------------------------------------------- */

/* Reciprocal seed for qs_spec_quot_: round(2^37 / (64 + i)), i = 0..64 (2^31 .. 2^30). */
extern const uint32_t qs_spec_recip_seed[65];

/* round(a * b / 2^30) for a, b in [0, 2^30]: product <= 2^60, result <= 2^30. */
static inline uint32_t qs_spec_mul_(uint32_t a, uint32_t b)
{
    return (uint32_t)(((uint64_t)a * b + ((uint64_t)1 << 29)) >> 30);
}

/* u / d in Q1.30 for 0 <= u <= d, 1 <= d < 2^42, without a division: relative error
 * <= 2^-25 (seed chord error <= 1.3e-4 relative, squared by the Newton step, + 2 ulp of
 * rounding), result in [0, 2^30]. */
static inline uint32_t qs_spec_quot_(uint32_t u, uint64_t d)
{
    unsigned len = 64u - (unsigned)__builtin_clzll(d); /* bit length, 1..42 */
    uint32_t dn, un;
    if (len > 31u) {
        unsigned sh = len - 31u;
        dn = (uint32_t)(d >> sh); /* [2^30, 2^31) */
        un = u >> sh;             /* <= dn: floor is monotone */
    } else {
        unsigned sh = 31u - len;
        dn = (uint32_t)d << sh; /* d < 2^31: [2^30, 2^31) */
        un = u << sh;           /* u <= d: un <= dn < 2^31 */
    }
    /* seed: chord of 2^61/x over [2^30 + i 2^24, 2^30 + (i+1) 2^24]; r0 in [2^30, 2^31] */
    uint32_t i = (dn >> 24) - 64u;         /* 0..63 */
    uint32_t f = (dn >> 8) & 0xFFFFu;      /* position in the interval, Q16 */
    uint32_t s0 = qs_spec_recip_seed[i];
    uint32_t s1 = qs_spec_recip_seed[i + 1u];
    uint64_t r = s0 - (uint32_t)(((uint64_t)(s0 - s1) * f) >> 16); /* (s0-s1) < 2^25 */
    /* Newton: r1 = r (2 - dn r / 2^61). dn * r < 2^62; |e| <= 2^61 * 1.3e-4 < 2^49. */
    uint64_t p = (uint64_t)dn * r;
    uint64_t half = (uint64_t)1 << 61;
    if (p >= half) {
        uint64_t me = (p - half) >> 20;  /* < 2^29 */
        r -= (r * me) >> 41;             /* r * me < 2^60 */
    } else {
        uint64_t me = (half - p) >> 20;
        r += (r * me) >> 41;
    }
    /* u/d = un / dn = un * r / 2^61 -> Q30: (un * r) >> 31; un * r < 2^31 * (2^31 + 1) */
    uint64_t q = ((uint64_t)un * r + ((uint64_t)1 << 30)) >> 31;
    return q > (1u << 30) ? (1u << 30) : (uint32_t)q;
}

#if QS_CFG_SPECULAR_EXACT
static inline q1_30_t qs_spec_eval_exact(const qs_specular *spec, q1_30_t t)
{
    return qs_powi_q30(t, spec->n);
}
#endif

#if QS_CFG_SPECULAR_LUT
/* Error: <= 2^-14 (cut) + chord error of t^n on the grid + 2^-16 (Q1.15 entries). */
static inline q1_30_t qs_spec_eval_lut(const qs_specular *spec, q1_30_t t)
{
    if (t >= QS_Q30_ONE) return QS_Q30_ONE;
    if (t <= spec->t_lo) return 0;
    /* u < span = 2^30 - t_lo; scale < 2^32: product < 2^62. pos < last * 2^16 (scale is
     * rounded down), so i <= last - 1. */
    uint32_t pos = (uint32_t)(((uint64_t)(uint32_t)(t - spec->t_lo) * spec->scale) >> spec->sh);
    uint32_t i = pos >> 16;
    uint32_t f = pos & 0xFFFFu;
    uint32_t a = spec->lut[i];
    uint32_t b = spec->lut[i + 1u];
    /* b >= a, b - a <= 2^15, * f < 2^31: the interpolation is monotone in t */
    return (q1_30_t)((a << 15) + (((b - a) * f + 1u) >> 1));
}
#endif

#if QS_CFG_SPECULAR_COSK
/* cos^k(c gamma) for gamma (binary angle, 2^32 = one turn) in [0, 2^30]. c < 2^30 (Q12.20):
 * gamma * c < 2^60. */
static inline q1_30_t qs_spec_eval_cosk_angle(const qs_specular *spec, qs_bangle_t gamma)
{
    uint64_t a = ((uint64_t)gamma * spec->c + ((uint64_t)1 << 19)) >> 20;
    if (a >= ((uint64_t)1 << 30)) return 0; /* c gamma >= pi/2: first lobe only */
    uint32_t v = (uint32_t)qs_cos_q30((qs_bangle_t)a); /* [0, 2^30] on [0, pi/2) */
    uint32_t s = v;
    for (unsigned j = 1u; j < spec->k; j++) s = qs_spec_mul_(s, v); /* k <= 4 */
    return (q1_30_t)s;
}

static inline q1_30_t qs_spec_eval_cosk(const qs_specular *spec, q1_30_t t)
{
    if (t <= 0) return 0;
    if (t >= QS_Q30_ONE) return QS_Q30_ONE;
    return qs_spec_eval_cosk_angle(spec, qs_acos_q30(t));
}
#endif

#if QS_CFG_SPECULAR_SCHLICK || QS_CFG_SPECULAR_SCHLICK_MOD
/* u / d, u = t^(2^j) by j <= 9 squarings (each rn, 0.5 ulp), x = 1 - t,
 * d = u + c x (sh = 0, "form A", c = n) or d = 1 + c x (sh = 1, "form B", c = n - 2^j):
 * both give s(1) = 1, s'(1) = n. u <= d; c <= 1000, x <= 2^30: d < 2^41. */
static inline q1_30_t qs_spec_eval_schlick(const qs_specular *spec, q1_30_t t)
{
    if (t <= 0) return 0;
    if (t >= QS_Q30_ONE) return QS_Q30_ONE;
    uint32_t u = (uint32_t)t;
    for (unsigned j = 0; j < spec->k; j++) u = qs_spec_mul_(u, u);
    if (u == 0u) return 0;
    uint64_t d = (spec->sh ? (uint64_t)QS_Q30_ONE : (uint64_t)u) +
                 (uint64_t)spec->c * (uint32_t)(QS_Q30_ONE - t);
    return (q1_30_t)qs_spec_quot_(u, d);
}
#endif

#if QS_CFG_SPECULAR_POLY
/* max(0, 1 - c (1 - t))^k; c < 2^30 (Q12.20), (1 - t) <= 2^30: product < 2^60. */
static inline q1_30_t qs_spec_eval_poly(const qs_specular *spec, q1_30_t t)
{
    if (t <= 0) return 0; /* the form itself gives max(0, 1 - c)^k > 0 at t = 0 for n < k */
    if (t >= QS_Q30_ONE) return QS_Q30_ONE;
    uint64_t cx = ((uint64_t)spec->c * (uint32_t)(QS_Q30_ONE - t) + ((uint64_t)1 << 19)) >> 20;
    if (cx >= (uint64_t)QS_Q30_ONE) return 0;
    uint32_t w = (uint32_t)QS_Q30_ONE - (uint32_t)cx;
    uint32_t s = w;
    for (unsigned j = 1u; j < spec->k; j++) s = qs_spec_mul_(s, w); /* k <= 3 */
    return (q1_30_t)s;
}
#endif

/* s(t) in Q1.30 for a spec set up by qs_specular_setup. Cannot fail; time as the method's
 * kernel above (constant, "exact" O(log n)). */
static inline q1_30_t qs_specular_eval(const qs_specular *spec, q1_30_t t)
{
    switch (spec->kernel) {
#if QS_CFG_SPECULAR_EXACT
    case QS_SPEC_K_EXACT:
        return qs_spec_eval_exact(spec, t);
#endif
#if QS_CFG_SPECULAR_LUT
    case QS_SPEC_K_LUT:
        return qs_spec_eval_lut(spec, t);
#endif
#if QS_CFG_SPECULAR_COSK
    case QS_SPEC_K_COSK:
        return qs_spec_eval_cosk(spec, t);
#endif
#if QS_CFG_SPECULAR_SCHLICK || QS_CFG_SPECULAR_SCHLICK_MOD
    case QS_SPEC_K_SCHLICK:
        return qs_spec_eval_schlick(spec, t);
#endif
#if QS_CFG_SPECULAR_POLY
    case QS_SPEC_K_POLY:
        return qs_spec_eval_poly(spec, t);
#endif
    default:
        (void)t;
        return 0;
    }
}

#ifdef __cplusplus
}
#endif

#endif
