/* SPDX-License-Identifier: MIT */
/* phong-pair (P5): two neighbouring pixels per step on the Phong path, sharing
 * one normalization (phong_pair.h: formats, the per-span tiers and the error budget).
 *
 * Instead of interpolating N and normalizing it per pixel (phong: a 3-vector normalize, two
 * dot products), the span carries N.L, N.H and |N|^2 themselves by exact forward
 * differences; a pair needs one rsqrt and a first-order correction, then per pixel two
 * multiplies for the cosines, the specular term (exact t^n or mat->spec) and the three
 * channels. The span loop is span.h's group-2 loop (colour() gives both pixels). */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_CFG_METHOD_PHONG_PAIR
#include "phong_pair.h"

typedef struct {
    const qs_tri_job *job;
    const qs_material *mat;
    qs_vec3_q30 l, h;
    qs_plane pl[3];  /* scaled normal components (|.| < 2^28 inside, modulo 2^32) */
    qs_plane col[3]; /* base colour, Q16.16 */
    uint32_t w_q8;   /* W of phong_pair.h, 8-bit steps Q8 */
    bool spec;       /* qs_job_spec: else (ks = 0) no span keeps the term (0 at every pixel),
                        without qs_pair_has_spec's power */
} pair_st;

typedef struct {
    const qs_material *mat;
    int64_t dl, ddl, dh, ddh; /* N.L, N.H at the even pixel (Q27 x Q30), per px steps */
    int64_t q, d, c;          /* |N|^2 at the even pixel, Q(j + 1) - Q(j), |dN|^2 */
    uint32_t col[3], dcol[3]; /* base colour at the even pixel, per px step, Q16.16 */
    uint32_t tier;
    uint32_t rm;  /* 1/|N| at the previous pair's midpoint, scale 2^-(44 + em/2); 0: none yet */
    int32_t em;   /* its exponent (even), kept while the midpoints' m4 >> em stays in range */
    bool spec; /* false: the span's specular term stays under QS_CFG_SHADE_PAIR_SPEC_CUT_Q8, dropped */
} pair_run;

static uint32_t uabs32(int32_t v) { return v < 0 ? 0u - (uint32_t)v : (uint32_t)v; }

/* 1/sqrt(m4 / 4) = 2 / sqrt(m4) as r * 2^-(44 + e/2) with r (Q30 of qs_rsqrt_q30, in
 * (2^29.5, 2^30.5]) and *e even; false for m4 < 8 (a zero normal: ambient, as phong). m4 <
 * 2^62: x = m4 scaled by 2^-e has 30 or 31 bits, inside qs_rsqrt_q30's domain. */
QS_INLINE bool pair_rsq(uint64_t m4, uint32_t *r, int32_t *e)
{
    if (m4 < 8u) return false;
    int32_t b = 64 - __builtin_clzll(m4);
    int32_t s = b - 31;
    s += s & 1;
    uint32_t x = (uint32_t)(s >= 0 ? m4 >> s : m4 << -s);
    *r = qs_rsqrt_q30(x);
    *e = s;
    return true;
}

/* cos = dot / |N| in Q1.30 from the dot (Q27 x Q30 units, |.| < 2^59) and r (scale
 * 2^-(44 + e/2)): (dot >> 30) * r < 2^29 * 2^31.1; shift 14 + e/2 >= 1 (m4 >= 8: e >= -26). */
QS_INLINE int32_t pair_cos(int64_t dot, uint32_t r, int32_t sh)
{
    /* no clamp: |cos| <= 2^30 (1 + eps + 2^-27) here, and both users clamp to [0, 1] */
    return (int32_t)(((dot >> 30) * (int64_t)r + ((int64_t)1 << (sh - 1))) >> sh);
}

/* One Newton step r (3 - Q r^2) / 2 for Q = |N|^2 in the scale of e (Q >> e < 2^31 for the
 * pixels next to the midpoint; r^2 >> 30 < 2^32.2: product < 2^63). */
QS_INLINE uint32_t pair_newton(uint32_t r, int64_t q, int32_t e)
{
    uint64_t r2 = ((uint64_t)r * r) >> 30;
    uint64_t y = (((uint64_t)q >> e) * r2) >> 28; /* Q |N|^-2 in Q30, ~2^30 */
    int64_t f = 3 * (int64_t)QS_Q30_ONE - (int64_t)y;
    int64_t v = ((int64_t)r * f) >> 31;
    return v <= 0 ? 0u : v >= ((int64_t)1 << 32) ? UINT32_MAX : (uint32_t)v;
}

/* One channel of qs_light_combine: C (<= 2^24, Q16) * diff (<= 2^25, Q24) < 2^49, plus the
 * specular part s8 (Q16), clamped to 255, to biased Q8.8. */
QS_INLINE uint32_t pair_chan(uint32_t c, int32_t diff, int64_t s8)
{
    int64_t v = (((int64_t)c * diff + ((int64_t)1 << 23)) >> 24) + s8;
    uint32_t o = v > (255 << 16) ? (255u << 16) : (uint32_t)v;
    return ((o + 128u) >> 8) + QS_PACK_BIAS_Q8;
}

/* qs_light_terms for cosines nl, nh: the diffuse factor (Q8.24) and the specular part of the
 * sum (Q16); spec false drops the specular term. */
QS_INLINE void pair_terms(const qs_material *m, int32_t nl, int32_t nh, bool spec, int32_t *diff, int64_t *s8)
{
    int64_t l = nl > 0 ? nl : 0;
    /* kd (<= 2^16) * nl (<= 2^30 (1 + 2^-20)) < 2^47; ka + kd <= 2: diffuse <= 2^25 */
    *diff = (int32_t)(((int64_t)m->ka << 8) + ((m->kd * l + (1 << 21)) >> 22));
    *s8 = 0;
    if (spec) {
        q1_30_t t = nh > 0 ? nh : 0;
        q1_30_t p = m->spec ? qs_specular_eval(m->spec, t) : qs_powi_q30(t, m->n); /* <= 2^30 */
        int64_t sp = ((int64_t)m->ks * p + (1 << 21)) >> 22;
        *s8 = (255 * sp + (1 << 7)) >> 8;
    }
}

/* qs_light_terms + qs_light_combine for cosines nl, nh and base colour c0..c2: biased Q8.8
 * channels (phong's values for the same cosines); spec false drops the specular term. */
QS_INLINE void pair_light(const qs_material *m, int32_t nl, int32_t nh, bool spec, uint32_t c0,
                          uint32_t c1, uint32_t c2, uint32_t out[3])
{
    int32_t diff;
    int64_t s8;
    pair_terms(m, nl, nh, spec, &diff, &s8);
    out[0] = pair_chan(c0, diff, s8), out[1] = pair_chan(c1, diff, s8), out[2] = pair_chan(c2, diff, s8);
}

/* Two Newton steps for 1/sqrt of x (Q30, [2^29, 2^31)) from the previous midpoint's r: the
 * midpoints are 2 px apart, so r's relative change e0 <= 2 theta (theta = |dN| / |N| per px)
 * and the error after two steps is 3/2 (3/2 e0^2)^2 <= 54 theta^4 = 216 eps^2 (tier bound).
 * x * (r^2 >> 30) < 2^31 * 2^32.2; r * f < 2^31.1 * 2^31.2. */
QS_INLINE uint32_t pair_newton_x(uint32_t r, uint64_t x)
{
    for (int i = 0; i < 2; i++) {
        uint64_t y = (x * (((uint64_t)r * r) >> 30)) >> 30;
        int64_t f = 3 * (int64_t)QS_Q30_ONE - (int64_t)y;
        int64_t v = ((int64_t)r * f) >> 31;
        r = v <= 0 ? 0u : v >= ((int64_t)1 << 32) ? UINT32_MAX : (uint32_t)v;
    }
    return r;
}

/* The EXACT tier's pair: one rsqrt per pixel. Out of line (a call per pair, beside two
 * qs_rsqrt_q30 calls; the tier is rare: normals near zero, fast turns), so its loops hold
 * only a call and its code is not repeated per format and depth test. */
static __attribute__((noinline)) void pair_exact_pair(const pair_run *u, uint32_t c[6])
{
    const int64_t qo = u->q + u->d;
    int32_t nl0 = 0, nh0 = 0, nl1 = 0, nh1 = 0;
    uint32_t r0, r1;
    int32_t e0, e1;
    if (pair_rsq((uint64_t)u->q * 4u, &r0, &e0)) {
        nl0 = pair_cos(u->dl, r0, 14 + e0 / 2), nh0 = pair_cos(u->dh, r0, 14 + e0 / 2);
    }
    if (pair_rsq((uint64_t)qo * 4u, &r1, &e1)) {
        nl1 = pair_cos(u->dl + u->ddl, r1, 14 + e1 / 2), nh1 = pair_cos(u->dh + u->ddh, r1, 14 + e1 / 2);
    }
    pair_light(u->mat, nl0, nh0, u->spec, u->col[0], u->col[1], u->col[2], c);
    pair_light(u->mat, nl1, nh1, u->spec, u->col[0] + u->dcol[0], u->col[1] + u->dcol[1],
               u->col[2] + u->dcol[2], c + 3);
}

QS_INLINE void pair_colour_exact(void *run, uint32_t c[6])
{
    pair_exact_pair(run, c);
}

/* A pair of the SHARED or NEWTON tier (u->tier tells them apart). */
QS_INLINE void pair_colour(void *run, uint32_t c[6])
{
    pair_run *u = run;
    const int64_t qo = u->q + u->d;
    int32_t nl0 = 0, nh0 = 0, nl1 = 0, nh1 = 0;
    uint32_t r, r0, r1;
    int32_t e;
    /* the midpoint's 4 |N|^2 (exact), its r by two Newton steps from the previous pair's
     * (one rsqrt at the span start or when m4 >> em leaves [2^29, 2^31)); the tier
     * guarantees |N|^2 >= 2^40, so em >= 12 */
    const uint64_t m4 = (uint64_t)(2 * (u->q + qo) - u->c);
    const uint64_t x = m4 >> u->em;
    if (u->rm && x >= ((uint64_t)1 << 29) && x < ((uint64_t)1 << 31)) {
        r = pair_newton_x(u->rm, x);
        e = u->em;
    } else if (!pair_rsq(m4, &r, &e)) {
        r = 0, e = 0; /* cannot happen in these tiers (|N|^2 >= 2^40); ambient */
    }
    u->rm = r, u->em = e;
    if (r) {
        /* d = (Q1 - Q0) / m4 in Q30: (D >> e) * (r^2 >> 30) >> 30; the tier bounds |d| <
         * 2^26 (eps <= 1/16) */
        int64_t r2 = (int64_t)(((uint64_t)r * r) >> 30);
        int64_t dq = ((u->d >> e) * r2) >> 30;
        int64_t rd = ((int64_t)r * dq) >> 30;
        r0 = (uint32_t)((int64_t)r + rd), r1 = (uint32_t)((int64_t)r - rd);
        if (u->tier == QS_PAIR_NEWTON) r0 = pair_newton(r0, u->q, e), r1 = pair_newton(r1, qo, e);
        const int32_t sh = 14 + e / 2;
        nl0 = pair_cos(u->dl, r0, sh), nh0 = pair_cos(u->dh, r0, sh);
        nl1 = pair_cos(u->dl + u->ddl, r1, sh), nh1 = pair_cos(u->dh + u->ddh, r1, sh);
    }
    pair_light(u->mat, nl0, nh0, u->spec, u->col[0], u->col[1], u->col[2], c);
    pair_light(u->mat, nl1, nh1, u->spec, u->col[0] + u->dcol[0], u->col[1] + u->dcol[1],
               u->col[2] + u->dcol[2], c + 3);
}

QS_INLINE void pair_advance(void *run)
{
    pair_run *u = run;
    u->dl += 2 * u->ddl, u->dh += 2 * u->ddh;
    u->q += 2 * (u->d + u->c), u->d += 4 * u->c;
    u->col[0] += 2u * u->dcol[0], u->col[1] += 2u * u->dcol[1], u->col[2] += 2u * u->dcol[2];
}

/* The span loops in frames of their own, called once per span (docs/phong/pair.md, "Stack"):
 * with all 14 loops (formats x dither x depth test) inlined into pair_span gcc gave every
 * loop its own spill slots, 2248 B of Cortex-M0+ stack at -O2. Now the SHARED/NEWTON kernel
 * has one noinline function per format (and, for RGB565, byte order and dither) with its two
 * loops (depth test or not), from span.h's QS_SPAN_FORMATS: each tells gcc which format it serves, so qs_span_run
 * keeps only that format's loops and every loop is still compiled once. The EXACT tier's 14
 * loops (a call per pair each) share one function: that call inside the hot loops cost 14
 * instructions per pixel (x86-64) and 120 B of M0+ frame. The run is copied field by field
 * into a local the loops keep in registers (a struct copy may become a memcpy call). */
QS_INLINE void pair_run_copy(pair_run *d, const pair_run *s)
{
    d->mat = s->mat;
    d->dl = s->dl, d->ddl = s->ddl, d->dh = s->dh, d->ddh = s->ddh;
    d->q = s->q, d->d = s->d, d->c = s->c;
    d->col[0] = s->col[0], d->col[1] = s->col[1], d->col[2] = s->col[2];
    d->dcol[0] = s->dcol[0], d->dcol[1] = s->dcol[1], d->dcol[2] = s->dcol[2];
    d->tier = s->tier, d->rm = s->rm, d->em = s->em, d->spec = s->spec;
}

/* One span of the SHARED/NEWTON kernel (per format: QS_SPAN_FORMATS) and of the EXACT tier
 * (every format's loops in one function: noinline). */
QS_INLINE void pair_loop_body(const qs_tri_job *job, const qs_span *s, const pair_run *init)
{
    pair_run run;
    pair_run_copy(&run, init);
    qs_span_run(job, s, &run, pair_colour, pair_advance, false, 2, QS_ONLY_ANY);
}
QS_SPAN_FORMATS(pair_loop, pair_loop_body, pair_run)

static __attribute__((noinline)) void pair_loop_exact(const qs_tri_job *job, const qs_span *s, const pair_run *init)
{
    pair_run run;
    pair_run_copy(&run, init);
    qs_span_run(job, s, &run, pair_colour_exact, pair_advance, false, 2, QS_ONLY_ANY);
}

/* The span's loop function: EXACT, else the one of the span's format. */
static void pair_emit(const qs_tri_job *job, const qs_span *s, const pair_run *run)
{
    if (run->tier == QS_PAIR_EXACT) pair_loop_exact(job, s, run);
    else pair_loop(job, s, run);
}

/* ---- the tier (phong_pair.h) ------------------------------------------------------------- */

uint32_t qs_pair_tier(const int32_t na[3], const int32_t dn[3], int32_t len_px, uint32_t w_q8,
                      uint64_t *qmin_out)
{
    /* |na| < 2^28, |dn| < 2^29: A, C < 2^58, |B| < 2^57. Cut by 2^28 for the minimum. */
    int64_t A = 0, B = 0, C = 0;
    for (int k = 0; k < 3; k++) {
        A += (int64_t)na[k] * na[k], B += (int64_t)na[k] * dn[k], C += (int64_t)dn[k] * dn[k];
    }
    const int64_t steps = len_px > 1 ? len_px - 1 : 0;
    int64_t a = A >> 28, b = B >> 28, c = C >> 28;            /* a, c < 2^30, |b| < 2^29 */
    /* Q(L - 1) = A + 2 B steps + C steps^2: |B steps| <= |Na| |N(L-1) - Na| < 2^57, C steps
     * <= C steps^2 = |N(L-1) - Na|^2 < 2^58 (both ends inside): no intermediate overflows */
    int64_t qend = (A + 2 * (B * steps) + (C * steps) * steps) >> 28;
    int64_t qmin = a < qend ? a : qend;
    if (c > 0 && b < 0 && -b < c * steps) {                    /* interior vertex of the parabola */
        int64_t v = a - (b * b) / c;                           /* b^2 < 2^58 */
        qmin = v < qmin ? v : qmin;
    }
    qmin -= 1; /* the cuts: a and qend floor, b^2 / c rounds the minimum up by < 1 */
    *qmin_out = qmin > 0 ? (uint64_t)qmin << 28 : 0u;
    if (qmin < ((int64_t)1 << 12)) return QS_PAIR_EXACT;      /* |N| < 2^20 somewhere */
    /* eps = C / (2 Qmin) in Q30; c + 1 bounds C >> 28 from above; (c + 1) << 29 < 2^60 */
    uint64_t eps = ((uint64_t)(c + 1) << 29) / (uint64_t)qmin;
    if (c == 0 && C == 0) eps = 0;
    if (eps >= ((uint64_t)1 << 26)) return QS_PAIR_EXACT;     /* eps > 1/16 */
    /* the midpoints' chained Newton steps: 216 W eps^2 <= tol / 4; eps^2 >> 30 < 2^22 */
    uint64_t e2 = (eps * eps) >> 30;
    if (864u * (uint64_t)w_q8 * e2 > ((uint64_t)QS_CFG_SHADE_PAIR_TOL_Q8 << 30)) return QS_PAIR_EXACT;
    /* shared: W eps <= 3/4 tol, W < 2^27, eps < 2^26 */
    if (4u * (uint64_t)w_q8 * eps <= ((uint64_t)QS_CFG_SHADE_PAIR_TOL_Q8 * 3u << 30)) return QS_PAIR_SHARED;
    /* newton: 3/2 W eps^2 <= 3/4 tol */
    if (2u * (uint64_t)w_q8 * e2 <= ((uint64_t)QS_CFG_SHADE_PAIR_TOL_Q8 << 30)) return QS_PAIR_NEWTON;
    return QS_PAIR_EXACT;
}

bool qs_pair_has_spec(const qs_material *mat, int64_t dh0, int64_t dh1, uint64_t qmin)
{
    int64_t dmax = dh0 > dh1 ? dh0 : dh1; /* N.H is linear along the span: its max is an end */
    if (dmax <= 0) return false;
    uint32_t r;
    int32_t e;
    if (!pair_rsq(qmin * 4u, &r, &e)) return true; /* near a zero normal: keep it */
    /* >= every N.H / |N| of the span; may exceed 1 (qmin is a lower bound): clamp */
    const int32_t sh = 14 + e / 2;
    int64_t tv = ((dmax >> 30) * (int64_t)r + ((int64_t)1 << (sh - 1))) >> sh;
    int32_t t = tv > QS_Q30_ONE ? QS_Q30_ONE : (int32_t)tv;
    q1_30_t pw = mat->spec ? qs_specular_eval(mat->spec, t) : qs_powi_q30(t, mat->n);
    /* 255 ks t^n in 1/256 steps: ks (<= 2^16) * pw (<= 2^30) * 255 < 2^54 */
    uint64_t drop_q8 = ((uint64_t)(uint32_t)mat->ks * (uint32_t)pw * 255u) >> 38;
    return drop_q8 >= QS_CFG_SHADE_PAIR_SPEC_CUT_Q8;
}

/* ---- the method ---------------------------------------------------------------------------- */

static void pair_span(void *user, const qs_span *s)
{
    const pair_st *p = user;
    const int32_t len = s->x1 - s->x0;
    int32_t na[3], dn[3];
    for (int k = 0; k < 3; k++) {
        na[k] = qs_u2s(qs_plane_at(&p->pl[k], s->x0, s->y));
        /* with two pixels inside, N(x0 + 1) - N(x0) < 2^29: the step modulo 2^32 is exact */
        dn[k] = len > 1 ? qs_u2s(p->pl[k].dx) : 0;
    }
    pair_run run;
    run.mat = p->mat;
    const qs_vec3_q30 *l = &p->l, *h = &p->h;
    /* |N| < 2^28, components of l, h <= 2^30: each dot < 2^58.6 */
    run.dl = (int64_t)na[0] * l->x + (int64_t)na[1] * l->y + (int64_t)na[2] * l->z;
    run.ddl = (int64_t)dn[0] * l->x + (int64_t)dn[1] * l->y + (int64_t)dn[2] * l->z;
    run.dh = (int64_t)na[0] * h->x + (int64_t)na[1] * h->y + (int64_t)na[2] * h->z;
    run.ddh = (int64_t)dn[0] * h->x + (int64_t)dn[1] * h->y + (int64_t)dn[2] * h->z;
    int64_t A = 0, B = 0, C = 0;
    for (int k = 0; k < 3; k++) {
        A += (int64_t)na[k] * na[k], B += (int64_t)na[k] * dn[k], C += (int64_t)dn[k] * dn[k];
    }
    run.q = A, run.d = 2 * B + C, run.c = C;
    for (int k = 0; k < 3; k++) {
        run.col[k] = qs_plane_at(&p->col[k], s->x0, s->y);
        run.dcol[k] = p->col[k].dx;
    }
    uint64_t qmin;
    run.tier = qs_pair_tier(na, dn, len, p->w_q8, &qmin);
    run.rm = 0, run.em = 0;
    /* ks = 0 (qs_job_spec): the term is 0 at every pixel, dropped without the span's power */
    run.spec = p->spec && qs_pair_has_spec(p->mat, run.dh, run.dh + (int64_t)(len - 1) * run.ddh, qmin);
    pair_emit(p->job, s, &run);
}

/* A faceted triangle (three equal normals): the scaled normal planes are one vector na, so
 * every span has dN = 0 and the same N.L, N.H, |N|^2 (exact), tier and spec flag (neither
 * depends on the length then). The EXACT tier takes pair_rsq's r at every pixel; the SHARED one
 * starts every span at it and steps the midpoints' r by two Newton steps per pair (rd = 0 as
 * Q(j + 1) = Q(j)): the same chain r0, r1, ... in every span. When it reaches a fixed point
 * within PAIR_CHAIN_MAX steps and every r on it gives the same two cosines (checked here), every
 * pixel has the same terms: one (diff, spec) with pair_chan's sum (qs_phong_lit_const's). false
 * (nothing drawn) otherwise. */
#define PAIR_CHAIN_MAX 4
static bool pair_faceted(const pair_st *p, const qs_tri_in *in)
{
    int32_t na[3];
    const int32_t dn[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) na[k] = qs_u2s(p->pl[k].v_ref); /* dx = dy = 0: the value everywhere */
    const qs_vec3_q30 *l = &p->l, *h = &p->h;
    const int64_t dl = (int64_t)na[0] * l->x + (int64_t)na[1] * l->y + (int64_t)na[2] * l->z;
    const int64_t dh = (int64_t)na[0] * h->x + (int64_t)na[1] * h->y + (int64_t)na[2] * h->z;
    const int64_t q = (int64_t)na[0] * na[0] + (int64_t)na[1] * na[1] + (int64_t)na[2] * na[2];
    uint64_t qmin;
    const uint32_t tier = qs_pair_tier(na, dn, 1, p->w_q8, &qmin);
    if (tier == QS_PAIR_NEWTON) return false; /* eps = 0 gives SHARED or EXACT; not taken */
    const bool spec = p->spec && qs_pair_has_spec(p->mat, dh, dh, qmin);
    int32_t nl = 0, nh = 0;
    uint32_t r;
    int32_t e;
    const uint64_t m4 = (uint64_t)q * 4u; /* 2 (Q(j) + Q(j + 1)) - |dN|^2 */
    if (pair_rsq(m4, &r, &e)) {
        const uint64_t x = m4 >> e; /* in [2^29, 2^31): pair_rsq's scaling */
        const int32_t sh = 14 + e / 2;
        nl = pair_cos(dl, r, sh), nh = pair_cos(dh, r, sh);
        for (int i = 0; tier == QS_PAIR_SHARED; i++) {
            const uint32_t rn = pair_newton_x(r, x);
            if (rn == r) break;
            if (i == PAIR_CHAIN_MAX || pair_cos(dl, rn, sh) != nl || pair_cos(dh, rn, sh) != nh) return false;
            r = rn;
        }
    }
    int32_t diff;
    int64_t s8;
    pair_terms(p->mat, nl, nh, spec, &diff, &s8);
    qs_phong_lit_const(p->job, in->rgb_q16, diff, s8);
    return true;
}

void qs_shade_phong_pair(const qs_tri_job *job, const qs_tri_in *in)
{
    pair_st p;
    p.job = job;
    p.mat = in->mat;
    p.l = in->light->l;
    p.h = in->light->h;
    /* one scale for the three normals: the largest component to [2^26, 2^27) */
    uint32_t m = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) m |= uabs32(in->n_q29[i][k]);
    int32_t sh = m ? __builtin_clz(m) - 5 : 0; /* left shift; negative: right */
    qs_phong_planes(p.pl, p.col, &job->basis, in->n_q29, in->rgb_q16, sh); /* |n| < 2^27: differences < 2^28 */
    uint32_t cmax = 0;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) cmax = in->rgb_q16[i][k] > cmax ? in->rgb_q16[i][k] : cmax;
    /* W = kd Cmax + 255 ks n in 8-bit steps Q8: kd Cmax < 2^40 >> 24; 255 ks n < 2^34 >> 8 */
    p.w_q8 = (uint32_t)(((uint64_t)(uint32_t)in->mat->kd * cmax) >> 24) +
             (uint32_t)(((uint64_t)255u * (uint32_t)in->mat->ks * in->mat->n) >> 8);
    p.spec = qs_job_spec(job, in->mat);
    if (qs_job_shortcuts(job) && qs_n3_equal(in->n_q29) && pair_faceted(&p, in)) return;
    qs_raster_walk(job->t, pair_span, &p);
}
#endif
