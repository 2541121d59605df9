/* SPDX-License-Identifier: MIT */
/* phong-bisect (P3, docs/phong/bisect.md): adaptive normalization by bisection.
 *
 * Per span: the exact normal planes (Q2.29, as phong) give the end normals, normalized once
 * each (Na, Nb, unit Q1.30). Only their dots with L and H are carried on (Q1.30): the plan
 * (phong_bisect.h) bisects the arc L times with the z recurrence, so the 2^L + 1 points are
 * unit normals equally spaced in angle, each from two multiplies; N.L and N.H are then linear
 * between neighbouring points (the dot of a linearly interpolated normal IS the linear
 * interpolation of the dots), lit per pixel without any normalization: two adds for the
 * normal, the colour planes, ka + kd N.L, t^n (exact, or mat->spec), the combine of light.h.
 *
 * Error of the interpolated normal: its length is in [1 - E_L, 1] with E_L < tol (the plan's
 * stop test, + 2^-29 of rounding in the z's), so N.L and N.H are the exact unit values times
 * that length; the lighting moves by at most 255 E (kd + ks n tmax^n) 8-bit steps (see
 * QS_BISECT_BUDGET_Q8; the default tolerance makes that <= 1/4 step). Not covered by E: the
 * points are equally spaced in ANGLE (slerp) while the per-pixel reference normalizes the
 * screen-linear normal (nlerp) of ends of unequal lengths; the direction test (phong_bisect.h)
 * bounds that gap, psi (psi^2/36 + 0.3 delta), to 1/2 step of light or normalizes per pixel.
 *
 * Spans of any length: the points sit at fractional positions k d / 2^L px (d = w - 1 px
 * between the end pixel centres, k d exact in units of 2^-L px); each sub-interval's pixels
 * [ceil(k d / 2^L), ceil((k + 1) d / 2^L)) start at the exact fraction of the step, and the
 * step is (dV 2^L / d) from one reciprocal 2^31 / d per span (a division per span, none per
 * pixel). Sub-intervals holding no pixel cost their two multiplies only.
 *
 * Exact per-pixel normalization (phong's formula) instead, per span: a zero end normal, a
 * span failing the direction test (always for psi > 1.41 rad, so nearly opposite normals,
 * z_1 -> 0, never reach a division; the plan alone falls back for 2 (1 + cos psi) < 1/4), or a
 * tolerance that needs sub-intervals shorter than 1 px (2^L > d: more points than pixels).
 * Specular cull (exact t^n only): a sub-interval whose N.H stays <= 1 - 10/n everywhere has
 * ks t^n <= e^-10 < 1/64 of an 8-bit step and takes the diffuse-only kernel. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_CFG_METHOD_PHONG_BISECT
#include "qshade/light.h"
#include "phong_bisect.h"

#define ONE_Q30 ((int64_t)1 << 30)

void qs_bisect_plan_levels(q1_30_t cos_psi, uint32_t tol_q30, int32_t d_px, qs_bisect_plan *plan)
{
    plan->levels = 0;
    plan->invz_q30[0] = 0;
    if (d_px <= 1) return; /* no interior pixel: the ends are exact */
    int64_t c = cos_psi > QS_Q30_ONE ? QS_Q30_ONE : cos_psi < -QS_Q30_ONE ? -QS_Q30_ONE : cos_psi;
    uint64_t tol = tol_q30 > QS_BISECT_TOL_MAX_Q30 ? QS_BISECT_TOL_MAX_Q30 : tol_q30;
    uint64_t e = (uint64_t)(ONE_Q30 - c);     /* E_(l-1), Q2.30 in [0, 2^31] */
    uint64_t w = (uint64_t)(2 * (ONE_Q30 + c)); /* 2 + z_l, Q2.30 in [0, 2^32] */
    for (int l = 0;; l++) {
        /* E_l <= E_(l-1) / (2 + z_l) < tol: e << 30 <= 2^61, tol * w <= 2^31 * 2^32 */
        if ((e << 30) < tol * w) {
            plan->levels = l;
            return;
        }
        if (l == QS_BISECT_LMAX || ((int32_t)2 << l) > d_px || (l == 0 && w < QS_BISECT_Z1SQ_MIN_Q30)) {
            plan->levels = QS_BISECT_FALLBACK;
            return;
        }
        /* z_(l+1) = sqrt(w): 1 / z = rsqrt(w) (w in [1/4, 4], 4 itself rounded to 2^32 - 1),
         * z = w / z; |error| <= 1 ulp each */
        uint32_t wq = w > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)w;
        uint32_t r = qs_rsqrt_q30(wq); /* Q2.30, <= 2^31 */
        uint64_t z = ((uint64_t)wq * r + (1u << 29)) >> 30;
        if (z > ((uint64_t)1 << 31)) z = (uint64_t)1 << 31;
        plan->invz_q30[l + 1] = r;
        e = (((uint64_t)1 << 31) - z + 1u) >> 1; /* E_l = 1 - z / 2, rounded up */
        w = ((uint64_t)1 << 31) + z;
    }
}

/* e^-j in Q1.30 rounded up, j = 0..16: t^n <= e^(-n (1 - t)) <= e^-floor(n (1 - t)) (ln t <= t - 1) */
static const uint32_t bis_exp_neg_q30[17] = {1073741824u, 395007543u, 145315154u, 53458458u, 19666268u, 7234816u,
                                             2661540u,    979126u,    360201u,    132511u,   48748u,    17934u,
                                             6598u,       2428u,      893u,       329u,      121u};

uint32_t qs_bisect_default_tol_q30(const qs_material *m, q1_30_t tmax_q30)
{
    /* tmax^n bounded by the table (no power per span): j = floor(n (1 - tmax)), n < 2^10 */
    int64_t t = tmax_q30 > QS_Q30_ONE ? QS_Q30_ONE : tmax_q30 < 0 ? 0 : tmax_q30;
    uint64_t j = ((uint64_t)m->n * (uint64_t)(ONE_Q30 - t)) >> 30;
    uint64_t pw = bis_exp_neg_q30[j > 16u ? 16u : j]; /* >= tmax^n, Q1.30 */
    /* kd + ks n t^n in Q16: ks (<= 2^16) * n (<= 1000) * pw (<= 2^30) < 2^56 */
    uint64_t den = (uint64_t)(uint32_t)m->kd + (((uint64_t)(uint32_t)m->ks * m->n * pw + ((uint64_t)1 << 30) - 1u) >> 30);
    if (den == 0u) return QS_BISECT_TOL_MAX_Q30;
    /* B / 256 / 255 / (den / 2^16) in Q2.30 = B 2^38 / (255 den); B 2^38 <= 2^46 */
    uint64_t q = ((uint64_t)QS_BISECT_BUDGET_Q8 << 38) / (255u * den);
    return q > QS_BISECT_TOL_MAX_Q30 ? QS_BISECT_TOL_MAX_Q30 : (uint32_t)q;
}

/* The direction test (phong_bisect.h): psi^2 <= 2u + u^2 (u = 1 - cos psi, from
 * cos = 1 - psi^2/2 + psi^4/24 - ...; tested), S = kd + ks min(sqrt n, n P) with
 * P = e^-floor((n - 1)(1 - tmax)) >= tmax^(n-1), the gap dtheta <= psi (psi^2/36 + 0.3 delta),
 * and the test (255 S dtheta)^2 <= (1/2)^2, every rounding towards failing it. */
QS_INLINE bool bis_direction_ok(const qs_material *m, q1_30_t cos_psi, q1_30_t tmax_q30, uint32_t delta_q30,
                                uint32_t sqrtn_q16)
{
    int64_t c = cos_psi > QS_Q30_ONE ? QS_Q30_ONE : cos_psi < -QS_Q30_ONE ? -QS_Q30_ONE : cos_psi;
    uint64_t u = (uint64_t)(ONE_Q30 - c);                 /* <= 2^31 */
    uint64_t psi2 = 2u * u + ((u * u) >> 30) + 1u;       /* Q2.30, <= 2^33 + 1 */
    if (psi2 > ((uint64_t)1 << 31)) return false;        /* psi > 1.41 rad: normalize per pixel */
    int64_t t = tmax_q30 > QS_Q30_ONE ? QS_Q30_ONE : tmax_q30 < 0 ? 0 : tmax_q30;
    uint64_t j = ((uint64_t)(m->n - 1u) * (uint64_t)(ONE_Q30 - t)) >> 30;
    uint64_t np = ((uint64_t)m->n * bis_exp_neg_q30[j > 16u ? 16u : j]) >> 14; /* n P in Q16 */
    uint64_t sl = np < sqrtn_q16 ? np : sqrtn_q16;
    uint64_t s16 = (uint64_t)(uint32_t)m->kd + (((uint64_t)(uint32_t)m->ks * sl + 0xFFFFu) >> 16); /* < 2^22 */
    uint64_t d = delta_q30 > QS_Q30_ONE ? (uint64_t)QS_Q30_ONE : delta_q30;
    uint64_t a30 = psi2 / 36u + 1u + ((d * 77u + 255u) >> 8);        /* psi^2/36 + 0.3 delta < 2^29 */
    uint64_t ga8 = (255u * s16 * a30 + ((uint64_t)1 << 38) - 1u) >> 38; /* 255 S A in Q8: 2^30 * 2^29 */
    uint64_t p14 = (psi2 + 0xFFFFu) >> 16;                           /* psi^2 in Q14, <= 2^15 */
    return p14 * ga8 * ga8 <= ((uint64_t)1 << 28);                   /* (1/2)^2 in Q30; < 2^15 2^42 */
}

int qs_bisect_direction_ok(const qs_material *m, q1_30_t cos_psi, q1_30_t tmax_q30, uint32_t delta_q30)
{
    return bis_direction_ok(m, cos_psi, tmax_q30, delta_q30, qs_isqrt64((uint64_t)m->n << 32));
}

/* ---- the walk over the sub-intervals ------------------------------------------------------ */

/* One sub-interval: pixels [k0, k0 + n) of the span, N.L and N.H (Q1.30, modulo 2^32) at the
 * first one and their steps; nh_max = the larger N.H of its two points (the linear N.H never
 * exceeds it). */
typedef void (*bis_piece_fn)(void *user, int32_t k0, int32_t n, uint32_t nl, uint32_t nh,
                             uint32_t dnl, uint32_t dnh, int32_t nh_max);

/* (a + b) / z for the dots a, b of two unit points: |a + b| <= 2^31, 1/z <= 2^31 (Q2.30) */
QS_INLINE int32_t bis_mid(int32_t a, int32_t b, uint32_t invz_q30)
{
    return (int32_t)((((int64_t)a + b) * (int64_t)invz_q30 + ((int64_t)1 << 29)) >> 30);
}

/* Per-pixel step dv 2^L / d from r = rn(2^31 / d): |dv| <= 2^31 + 2, r <= 2^31, product < 2^63;
 * the step is taken modulo 2^32 (the values it produces stay within [-2^30 - 2, 2^30 + 2]) */
QS_INLINE uint32_t bis_step(int32_t v0, int32_t v1, int64_t r_q31, int levels)
{
    int64_t dv = (int64_t)v1 - v0;
    return (uint32_t)(uint64_t)((dv * r_q31 + ((int64_t)1 << (30 - levels))) >> (31 - levels));
}

/* A span of w = 1 or 2 px (level 0, no interior pixel): one piece from the exact end(s), the
 * step the difference of the ends (what bis_step gives at level 0 for d = 1, exactly). */
QS_INLINE void bis_walk_short(const int32_t nl[2], const int32_t nh[2], int32_t w, bis_piece_fn piece, void *user)
{
    const int i1 = w > 1; /* the last pixel's end */
    piece(user, 0, w, (uint32_t)nl[0], (uint32_t)nh[0], (uint32_t)nl[i1] - (uint32_t)nl[0],
          (uint32_t)nh[i1] - (uint32_t)nh[0], nh[0] > nh[i1] ? nh[0] : nh[i1]);
}

/* Walk the 2^L sub-intervals of a w px span left to right (depth first, a stack of L + 1
 * points: bounded memory, each point computed once) and hand those holding pixels to piece. */
QS_INLINE void bis_walk(const int32_t nl[2], const int32_t nh[2], int32_t w, const qs_bisect_plan *p,
                        bis_piece_fn piece, void *user)
{
    const int32_t d = w - 1;
    if (d <= 1) { /* 1-2 px: the plan's level is 0 */
        bis_walk_short(nl, nh, w, piece, user);
        return;
    }
    const int levels = p->levels;
    const int64_t r_q31 = (((int64_t)1 << 31) + d / 2) / d; /* the span's one division */
    const uint32_t one = 1u << levels, last = one - 1u;
    int32_t snl[QS_BISECT_LMAX + 1], snh[QS_BISECT_LMAX + 1];
    uint8_t slev[QS_BISECT_LMAX + 1];
    int sp = 0;
    snl[0] = nl[1], snh[0] = nh[1], slev[0] = 0;
    int32_t lnl = nl[0], lnh = nh[0]; /* the current sub-interval's left point */
    uint32_t i = 0;
    while (sp >= 0) {
        if (slev[sp] < levels) { /* split the top interval: its left half goes first */
            int l = slev[sp] + 1;
            uint32_t iz = p->invz_q30[l];
            int32_t mnl = bis_mid(lnl, snl[sp], iz), mnh = bis_mid(lnh, snh[sp], iz);
            slev[sp] = (uint8_t)l;
            sp++;
            snl[sp] = mnl, snh[sp] = mnh, slev[sp] = (uint8_t)l;
            continue;
        }
        const int32_t rnl = snl[sp], rnh = snh[sp];
        /* positions in 2^-L px: i d < 2^11 * 2^11 */
        const uint32_t q0 = i * (uint32_t)d;
        const int32_t f = (int32_t)((q0 + last) >> levels);
        const int32_t e = i == last ? w : (int32_t)((q0 + (uint32_t)d + last) >> levels);
        if (e > f) {
            uint32_t dnl = bis_step(lnl, rnl, r_q31, levels), dnh = bis_step(lnh, rnh, r_q31, levels);
            /* the first pixel lies frac / 2^L px after the left point: frac < 2^L <= 2^11,
             * |step| <= 2^31 + 2: product < 2^43 */
            int64_t frac = (int64_t)((uint32_t)f << levels) - q0;
            int64_t half = levels ? (int64_t)1 << (levels - 1) : 0;
            uint32_t nl0 = (uint32_t)lnl + (uint32_t)(uint64_t)(((int64_t)qs_u2s(dnl) * frac + half) >> levels);
            uint32_t nh0 = (uint32_t)lnh + (uint32_t)(uint64_t)(((int64_t)qs_u2s(dnh) * frac + half) >> levels);
            piece(user, f, e - f, nl0, nh0, dnl, dnh, lnh > rnh ? lnh : rnh);
        }
        lnl = rnl, lnh = rnh;
        sp--;
        i++;
    }
}

/* ---- triangle state and the kernels --------------------------------------------------------- */

typedef struct {
    const qs_tri_job *job;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];  /* normal components, Q2.29 */
    qs_plane col[3]; /* base colour per channel, Q16.16 */
    uint32_t tol_q30;  /* opts' tolerance, or 0: the default rule */
    uint32_t tol_lo_q30; /* default rule for spans whose N.H stays <= cut_q30 */
    uint32_t sqrtn_q16; /* sqrt(n), Q16.16 */
    int32_t cut_q30;   /* specular cull: N.H <= cut -> ks t^n < 1/64 step (INT32_MIN: none) */
    int32_t kcut_q30;  /* the kernel's: cut_q30, or INT32_MAX for ks = 0 (the diffuse kernel
                          everywhere: its term is 0, qs_job_spec) */
    bool approx;       /* mat->spec's kernel (never culled), not for ks = 0 */
    bool spec;         /* qs_job_spec: the exact fallback lights N.H too */
} bis_st;

/* Per-pixel state (local: stays in registers). nl, nh: Q1.30 modulo 2^32. */
typedef struct {
    uint32_t nl, nh, dnl, dnh;
    int32_t ka_q24, kd_q16;
    uint32_t ks255_q16, n; /* 255 ks (<= 255 << 16), shininess */
    const qs_specular *spec;
    uint32_t c[3], dc[3]; /* base colour, Q16.16 */
} bis_run;

/* out = C diff + 255 ks t^n per channel as qs_light_combine (there: two roundings of the
 * specular product, here one; <= 1/2^16 of a step apart), clamped to 255, then biased Q8.8
 * (fb/pack.h) with the rounding and the bias in one add */
QS_INLINE void bis_store(const uint32_t cq16[3], int32_t diff_q24, uint32_t spec255_q16, uint32_t c[3])
{
    for (int k = 0; k < 3; k++) {
        /* C (<= 2^24) * diff (<= 2^25) < 2^49; + spec (<= 255 << 16) */
        uint64_t v = (((uint64_t)cq16[k] * (uint32_t)diff_q24 + ((uint64_t)1 << 23)) >> 24) + spec255_q16;
        uint32_t o = v > (255u << 16) ? (255u << 16) : (uint32_t)v;
        c[k] = (o + 128u + (QS_PACK_BIAS_Q8 << 8)) >> 8;
    }
}

/* ka + kd max(0, N.L) in Q8.24 as qs_light_terms (>= 0): kd (<= 2^16) * nl (<= 2^30 + 2) < 2^47 */
QS_INLINE int32_t bis_diffuse(const bis_run *u)
{
    int32_t nl = qs_u2s(u->nl);
    int64_t l = nl > 0 ? nl : 0;
    return u->ka_q24 + (int32_t)(((int64_t)u->kd_q16 * l + (1 << 21)) >> 22);
}

/* 255 ks pw in Q16.16 for pw in Q1.30: < 2^24 * 2^30 */
QS_INLINE uint32_t bis_spec255(const bis_run *u, q1_30_t pw)
{
    return (uint32_t)(((uint64_t)u->ks255_q16 * (uint32_t)pw + ((uint64_t)1 << 29)) >> 30);
}

/* t^n for t in (0, 1), n >= 1: the same products and roundings as qs_powi_q30 (right-to-left
 * binary exponentiation in Q0.32, each product rn), so bit-identical to it (tested); error
 * <= ((n - 1) / 8 + 1/2) ulp as stated there. Out of line: inlined into every span loop it
 * was not faster on x86-64 (sphere-bench span loop 304.3 against 303.3 instructions per pixel)
 * and took a third of the loops' code and, on Cortex-M0+ (its 64-bit products are
 * __aeabi_lmul calls), 48 more bytes of their frame at -O2 (docs/phong/bisect.md, "Stack"). */
static __attribute__((noinline)) q1_30_t bis_pow_open(q1_30_t t, uint32_t n)
{
    uint32_t b = (uint32_t)t << 2, acc = 0xFFFFFFFFu; /* acc: "empty" until the first set bit */
    bool have = false;
    for (;;) {
        if (n & 1u) {
            acc = have ? (uint32_t)(((uint64_t)acc * b + ((uint64_t)1 << 31)) >> 32) : b;
            have = true;
        }
        n >>= 1;
        if (n == 0u) break;
        b = (uint32_t)(((uint64_t)b * b + ((uint64_t)1 << 31)) >> 32);
        if (b == 0u) return 0;
    }
    return (q1_30_t)((acc >> 2) + ((acc >> 1) & 1u));
}

/* t^n for n >= 1: the ends inline (no call where N.H <= 0), the rest out of line */
QS_INLINE q1_30_t bis_pow(q1_30_t t, uint32_t n)
{
    if (t <= 0) return 0;
    if (t >= QS_Q30_ONE) return QS_Q30_ONE;
    return bis_pow_open(t, n);
}

/* Three kernels, chosen per sub-interval: diffuse only where the sub-interval's N.H stays
 * <= cut (ks t^n < 1/64 step, exact power only), the exact power, the material's
 * approximation (never culled). Each is instantiated per format and depth test in its own
 * noinline piece function (bis_piece_*): one function holding all the loops took 1.3-1.5 KB
 * of Cortex-M0+ stack (their spill slots add up) and overflowed the 16 KB micro:bit image.
 * One kernel choosing the power per pixel (spec ? approximation : t^n) saves 3.8 KB of M0+
 * flash (-Os) but costs 8.6 instructions per pixel on x86-64; see docs/phong/bisect.md, "Stack". */
QS_INLINE void bis_colour_diffuse(void *run, uint32_t c[3])
{
    const bis_run *u = run;
    bis_store(u->c, bis_diffuse(u), 0, c);
}

QS_INLINE void bis_colour_exact_pow(void *run, uint32_t c[3])
{
    const bis_run *u = run;
    bis_store(u->c, bis_diffuse(u), bis_spec255(u, bis_pow(qs_u2s(u->nh), u->n)), c);
}

QS_INLINE void bis_colour_approx_pow(void *run, uint32_t c[3])
{
    const bis_run *u = run;
    bis_store(u->c, bis_diffuse(u), bis_spec255(u, qs_specular_eval_call(u->spec, qs_u2s(u->nh))), c);
}

QS_INLINE void bis_advance(void *run)
{
    bis_run *u = run;
    u->nl += u->dnl, u->nh += u->dnh;
    u->c[0] += u->dc[0], u->c[1] += u->dc[1], u->c[2] += u->dc[2];
}

/* The exact fallback: phong's exact kernel (phong_base.h). Its pixel out of line (a call per
 * pixel beside qs_light_normal_terms' own): its terms and the 64-bit combine stay out of the
 * span loops' frame (see "Stack" in docs/phong/bisect.md). */
static __attribute__((noinline)) void bis_exact_colour(const qs_phong_run *u, uint32_t c[3])
{
    qs_phong_colour((void *)u, c);
}

QS_INLINE void bis_colour_exact(void *run, uint32_t c[3])
{
    bis_exact_colour(run, c);
}

static __attribute__((noinline)) void bis_exact_span(const bis_st *p, const qs_span *s)
{
    qs_phong_run run;
    qs_phong_run_at(&run, p->light, p->mat, p->pl, p->col, s, p->spec);
    qs_span_emit(p->job, s, &run, bis_colour_exact, qs_phong_advance);
}

/* The span being emitted piece by piece: the colour run carries over between pieces. */
typedef struct {
    const bis_st *p;
    const qs_span *s;
    uint32_t c[3]; /* base colour at the next piece's first pixel */
} bis_emit_ctx;

/* One sub-interval through one kernel: the run is local to the caller (registers), the colour
 * carried on in x->c. */
QS_INLINE void bis_piece_emit(bis_emit_ctx *x, int32_t k0, int32_t n, uint32_t nl, uint32_t nh, uint32_t dnl,
                              uint32_t dnh, qs_colour_fn colour)
{
    const bis_st *p = x->p;
    qs_span sub = {x->s->y, x->s->x0 + k0, x->s->x0 + k0 + n};
    const qs_material *m = p->mat;
    bis_run run = {nl, nh, dnl, dnh, m->ka << 8, m->kd, 255u * (uint32_t)m->ks, m->n, m->spec,
                   {x->c[0], x->c[1], x->c[2]}, {p->col[0].dx, p->col[1].dx, p->col[2].dx}};
    qs_span_emit(p->job, &sub, &run, colour, bis_advance);
    x->c[0] = run.c[0], x->c[1] = run.c[1], x->c[2] = run.c[2];
}

/* Each kernel's loops in a frame of their own (a call per sub-interval, not per pixel). */
#define BIS_PIECE_FN(name, colour)                                                                  \
    static __attribute__((noinline)) void name(bis_emit_ctx *x, int32_t k0, int32_t n, uint32_t nl, \
                                               uint32_t nh, uint32_t dnl, uint32_t dnh)             \
    {                                                                                               \
        bis_piece_emit(x, k0, n, nl, nh, dnl, dnh, colour);                                         \
    }
BIS_PIECE_FN(bis_piece_diffuse, bis_colour_diffuse)
BIS_PIECE_FN(bis_piece_exact_pow, bis_colour_exact_pow)
BIS_PIECE_FN(bis_piece_approx_pow, bis_colour_approx_pow)
#undef BIS_PIECE_FN

QS_INLINE void bis_emit_piece(void *user, int32_t k0, int32_t n, uint32_t nl, uint32_t nh,
                              uint32_t dnl, uint32_t dnh, int32_t nh_max)
{
    bis_emit_ctx *x = user;
    if (x->p->approx) bis_piece_approx_pow(x, k0, n, nl, nh, dnl, dnh);
    else if (nh_max > x->p->kcut_q30) bis_piece_exact_pow(x, k0, n, nl, nh, dnl, dnh);
    else bis_piece_diffuse(x, k0, n, nl, nh, dnl, dnh);
}

/* The walk of a planned span (its point stack in a frame apart from the planning's). */
static __attribute__((noinline)) void bis_walk_span(const bis_st *p, const qs_span *s, const int32_t nl[2],
                                                    const int32_t nh[2], const qs_bisect_plan *plan)
{
    bis_emit_ctx x = {p, s, {qs_plane_at(&p->col[0], s->x0, s->y), qs_plane_at(&p->col[1], s->x0, s->y),
                             qs_plane_at(&p->col[2], s->x0, s->y)}};
    bis_walk(nl, nh, s->x1 - s->x0, plan, bis_emit_piece, &x);
}

/* An end normal as c (the Q2.29 normal shifted so its largest component has its top bit at
 * 29: |c| < 2^30, |c|^2 in [2^58, 3 2^60)) and r = 1 / |c| (qs_rsqrt_q30, Q2.30 in (0.57, 2]):
 * the unit normal is c r / 2^60. As qs_vec3_normalize_q30, without forming it. */
typedef struct {
    int32_t c[3];
    uint32_t r;
    int sh; /* c = n 2^sh: |n| = 2^-sh / r */
} bis_unit;

QS_INLINE bool bis_unit_of(const int32_t n[3], bis_unit *u)
{
    uint32_t m = 0;
    for (int k = 0; k < 3; k++) m |= n[k] < 0 ? 0u - (uint32_t)n[k] : (uint32_t)n[k];
    if (m == 0u) return false;
    const int sh = __builtin_clz(m) - 2;
    u->sh = sh;
    for (int k = 0; k < 3; k++) u->c[k] = sh >= 0 ? qs_u2s((uint32_t)n[k] << sh) : n[k] >> -sh;
    uint64_t s2 = 0;
    for (int k = 0; k < 3; k++) s2 += (uint64_t)((int64_t)u->c[k] * u->c[k]);
    if (s2 < ((uint64_t)1 << 58)) { /* only after a right shift truncated the max below 2^29 */
        for (int k = 0; k < 3; k++) u->c[k] *= 2;
        s2 *= 4u;
        u->sh++;
    }
    u->r = qs_rsqrt_q30((uint32_t)(s2 >> 30));
    return true;
}

/* (c . v) r / 2^60 in Q1.30 for a Q1.30 vector v: |c . v| < 1.74 2^60; (t >> 30) r < 2^61 */
QS_INLINE int32_t bis_unit_dot(const bis_unit *u, int32_t vx, int32_t vy, int32_t vz)
{
    int64_t t = (int64_t)u->c[0] * vx + (int64_t)u->c[1] * vy + (int64_t)u->c[2] * vz;
    return (int32_t)(((t >> 30) * (int64_t)u->r + ((int64_t)1 << 29)) >> 30);
}

/* cos psi = (ca . cb) ra rb / 2^120, Q1.30: |ca . cb| < 3 2^60 */
QS_INLINE int32_t bis_unit_cos(const bis_unit *a, const bis_unit *b)
{
    int64_t t = (int64_t)a->c[0] * b->c[0] + (int64_t)a->c[1] * b->c[1] + (int64_t)a->c[2] * b->c[2];
    int64_t x = ((t >> 30) * (int64_t)a->r + ((int64_t)1 << 29)) >> 30; /* |x| < 1.74 2^30 */
    return (int32_t)((x * (int64_t)b->r + ((int64_t)1 << 29)) >> 30);
}

static void bis_span(void *user, const qs_span *s)
{
    const bis_st *p = user;
    const int32_t w = s->x1 - s->x0, d = w - 1;
    int32_t a[3], b[3];
    for (int k = 0; k < 3; k++) {
        uint32_t v = qs_plane_at(&p->pl[k], s->x0, s->y);
        a[k] = qs_u2s(v), b[k] = qs_u2s(v + p->pl[k].dx * (uint32_t)d);
    }
    bis_unit na, nb;
    if (!bis_unit_of(a, &na) || !bis_unit_of(b, &nb)) {
        bis_exact_span(p, s);
        return;
    }
    const qs_vec3_q30 *l = &p->light->l, *h = &p->light->h;
    const int32_t nl[2] = {bis_unit_dot(&na, l->x, l->y, l->z), bis_unit_dot(&nb, l->x, l->y, l->z)};
    const int32_t nh[2] = {bis_unit_dot(&na, h->x, h->y, h->z), bis_unit_dot(&nb, h->x, h->y, h->z)};
    qs_bisect_plan plan;
    plan.levels = 0;
    if (d > 1) {
        q1_30_t c = bis_unit_cos(&na, &nb);
        /* the span's largest N.H: <= max(ends) / cos(psi/2) <= max(ends) + (1 - cos psi) / 2
         * for psi <= 90 deg (1/cos(psi/2) - 1 <= 0.42 (1 - cos psi) there); else 1 */
        int64_t u = ONE_Q30 - c, t = (nh[0] > nh[1] ? nh[0] : nh[1]) + u / 2;
        int32_t tmax = u > ONE_Q30 || t > ONE_Q30 || p->mat->spec ? QS_Q30_ONE : (int32_t)t;
        /* delta = |rho - 1| / min(1, rho), rho = |Pa| / |Pb| = (rb 2^shb) / (ra 2^sha): with
         * X, Y the two sides (>= 0.57 2^30 each), delta <= 1.75 |X - Y| / 2^30; shifts more
         * than 2 apart (lengths > 4x apart): taken as 1 */
        int dsh = nb.sh - na.sh;
        uint32_t delta = (uint32_t)QS_Q30_ONE;
        if (dsh >= -2 && dsh <= 2) {
            uint64_t x = (uint64_t)nb.r << (dsh > 0 ? dsh : 0), y = (uint64_t)na.r << (dsh < 0 ? -dsh : 0);
            uint64_t dd = ((x > y ? x - y : y - x) * 7u + 3u) >> 2; /* < 2^34 */
            delta = dd < (uint64_t)QS_Q30_ONE ? (uint32_t)dd : (uint32_t)QS_Q30_ONE;
        }
        if (!bis_direction_ok(p->mat, c, tmax, delta, p->sqrtn_q16)) {
            plan.levels = QS_BISECT_FALLBACK;
        } else {
            uint32_t tol = p->tol_q30;
            if (tol == 0u) /* mat->spec: tol_lo is the rule at tmax = 1 */
                tol = p->mat->spec || tmax <= p->cut_q30 ? p->tol_lo_q30 : qs_bisect_default_tol_q30(p->mat, tmax);
            qs_bisect_plan_levels(c, tol, d, &plan);
        }
    }
    if (plan.levels == QS_BISECT_FALLBACK) {
        bis_exact_span(p, s);
    } else if (d <= 1) {
        /* 1-2 px (26 % of sphere-bench's spans, 64 % of Suzanne's): the walk's one piece
         * without the walk's call (10-15 instructions per pixel on Suzanne) */
        bis_emit_ctx x = {p, s, {qs_plane_at(&p->col[0], s->x0, s->y), qs_plane_at(&p->col[1], s->x0, s->y),
                                 qs_plane_at(&p->col[2], s->x0, s->y)}};
        bis_walk_short(nl, nh, w, bis_emit_piece, &x);
    } else {
        bis_walk_span(p, s, nl, nh, &plan);
    }
}

/* A faceted triangle (three equal normals): every span's two ends are the one vector (its
 * planes are constant), so each span has the same unit end, dots, cos psi and delta = 0. When
 * the direction test passes and the plan stops at level 0 (independent of the span's length
 * then), every span is one piece with zero steps: every pixel is the piece kernel of (nl, nh)
 * (chosen by nh as bis_emit_piece does) with the pixel's base colour, whose sum has
 * qs_phong_lit_const's form (bis_store is that sum in uint64: the same for diff >= 0). A zero
 * normal sends every span to the exact fallback: phong's terms. Otherwise (midpoints, or
 * spans of >= 3 px falling back) the pixels are not one lighting: false, nothing drawn. */
static bool bis_faceted(const bis_st *p, const qs_tri_in *in)
{
    const int32_t *n = in->n_q29[0];
    const qs_material *m = p->mat;
    bis_unit na;
    if (!bis_unit_of(n, &na)) {
        int32_t diff, spec = 0;
        if (p->spec) qs_light_normal_terms(p->light, m, n[0], n[1], n[2], &diff, &spec);
        else diff = qs_light_normal_diffuse(p->light, m, n[0], n[1], n[2]);
        qs_phong_lit_const(p->job, in->rgb_q16, diff, (255 * (int64_t)spec + (1 << 7)) >> 8);
        return true;
    }
    const qs_vec3_q30 *l = &p->light->l, *h = &p->light->h;
    const int32_t nl = bis_unit_dot(&na, l->x, l->y, l->z), nh = bis_unit_dot(&na, h->x, h->y, h->z);
    /* bis_span's decision for a span of >= 3 px with a = b (as there: tmax, delta 0) */
    const q1_30_t c = bis_unit_cos(&na, &na);
    const int64_t u = ONE_Q30 - c, t = nh + u / 2;
    const int32_t tmax = u > ONE_Q30 || t > ONE_Q30 || m->spec ? QS_Q30_ONE : (int32_t)t;
    if (!bis_direction_ok(m, c, tmax, 0u, p->sqrtn_q16)) return false;
    uint32_t tol = p->tol_q30;
    if (tol == 0u) tol = m->spec || tmax <= p->cut_q30 ? p->tol_lo_q30 : qs_bisect_default_tol_q30(m, tmax);
    qs_bisect_plan plan;
    qs_bisect_plan_levels(c, tol, 2, &plan); /* level 0 iff its test passes, for every length */
    if (plan.levels != 0) return false;
    const bis_run run = {(uint32_t)nl, (uint32_t)nh, 0, 0, m->ka << 8, m->kd, 255u * (uint32_t)m->ks, m->n, m->spec,
                         {0, 0, 0}, {0, 0, 0}};
    const int32_t diff = bis_diffuse(&run);
    if (diff < 0) return false; /* bis_store's uint64 sum differs from the int64 one only there */
    uint32_t spec = 0;
    if (p->approx) spec = bis_spec255(&run, qs_specular_eval_call(m->spec, nh));
    else if (nh > p->kcut_q30) spec = bis_spec255(&run, bis_pow(nh, m->n));
    qs_phong_lit_const(p->job, in->rgb_q16, diff, spec);
    return true;
}

q1_30_t qs_bisect_pow_q30(q1_30_t t, uint32_t n)
{
    return n == 0u ? QS_Q30_ONE : bis_pow(t, n);
}

/* ---- the test entry: the same walk into arrays ---------------------------------------------- */

typedef struct {
    q1_30_t *nl, *nh;
} bis_dots_out;

QS_INLINE void bis_dots_piece(void *user, int32_t k0, int32_t n, uint32_t nl, uint32_t nh, uint32_t dnl,
                              uint32_t dnh, int32_t nh_max)
{
    bis_dots_out *o = user;
    (void)nh_max;
    for (int32_t k = 0; k < n; k++, nl += dnl, nh += dnh) o->nl[k0 + k] = qs_u2s(nl), o->nh[k0 + k] = qs_u2s(nh);
}

void qs_bisect_span_dots(const q1_30_t nl[2], const q1_30_t nh[2], int32_t w_px,
                         const qs_bisect_plan *p, q1_30_t *out_nl, q1_30_t *out_nh)
{
    bis_dots_out o = {out_nl, out_nh};
    bis_walk(nl, nh, w_px, p, bis_dots_piece, &o);
}

void qs_shade_phong_bisect(const qs_tri_job *job, const qs_tri_in *in)
{
    bis_st p;
    p.job = job;
    p.light = in->light;
    p.mat = in->mat;
    qs_phong_planes(p.pl, p.col, &job->basis, in->n_q29, in->rgb_q16, 0);
    p.tol_q30 = job->opts->bisect_tol_q30;
    p.sqrtn_q16 = qs_isqrt64((uint64_t)in->mat->n << 32);
    if (in->mat->spec) { /* approximations: never culled, the default rule takes tmax = 1 */
        p.cut_q30 = INT32_MIN;
        p.tol_lo_q30 = qs_bisect_default_tol_q30(in->mat, QS_Q30_ONE);
    } else {
        /* t <= 1 - 10/n: t^n <= e^-10, ks t^n 255 < 1/64 step (n <= 10: cull only t <= 0) */
        uint32_t n = in->mat->n;
        p.cut_q30 = n <= 10u ? 0 : QS_Q30_ONE - (int32_t)((10u * (uint64_t)QS_Q30_ONE + n - 1u) / n);
        p.tol_lo_q30 = qs_bisect_default_tol_q30(in->mat, p.cut_q30);
    }
    /* ks = 0: every piece diffuse (bis_spec255 of any power is (0 + 2^29) >> 30 = 0) */
    p.spec = qs_job_spec(job, in->mat);
    p.approx = p.spec && in->mat->spec;
    p.kcut_q30 = p.spec ? p.cut_q30 : INT32_MAX;
    if (qs_job_shortcuts(job) && qs_n3_equal(in->n_q29) && bis_faceted(&p, in)) return;
    qs_raster_walk(job->t, bis_span, &p);
}
#endif
