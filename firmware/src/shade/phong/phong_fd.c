/* SPDX-License-Identifier: MIT */
/* phong-fd: phong's pixels without a per-pixel normalization. Along a span the interpolated
 * normal N is linear, so N.L and N.H are linear (one add each per pixel) and |N|^2 quadratic
 * (two adds: forward differences); all three are exact integers (modulo 2^64), the same values
 * as the dot products of phong's normal planes. Only 1/|N| is approximated: Newton steps
 * r <- r (3 - |N|^2 r^2) / 2 seeded from the previous pixel (a span from the row above's
 * first pixel), repeated until the residual e = 1 - |N|^2 r^2 of the step's seed is within
 * e_max: the relative error of r is then <= (3/8) e_max^2 (1 + e_max) + 2^-27, which the
 * material's kd + n ks turns into <= 1/64 of an 8-bit step (e_max per triangle below). Then
 * phong's formula (light.h) with its roundings: diffuse, the power where it can matter (t^n
 * or mat->spec; skipped where ks t^n < 2^-16, i.e. < 1/256 step), the base colour plane.
 * A triangle whose normals differ too much in length or direction for that bound (the
 * smallest |N|^2 over it < 1/8 of the largest vertex's) is drawn by phong itself. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#include "phong_fd.h"
#if QS_CFG_METHOD_PHONG_FD

/* Newton steps per pixel before the exact rsqrt takes over (each step squares the residual:
 * from a seed off by 25 % three steps reach 2^-20; more means the seed was not a neighbour) */
#define FD_STEPS_MAX 3
#define FD_ONE_Q30 ((int64_t)1 << 30)

typedef struct {
    uint64_t dA, dB, DD;   /* per-pixel steps of N.L, N.H (Q59) and of D = dQ (modulo 2^64) */
    int64_t l[3], h[3];    /* L, H (Q1.30) */
    int64_t dn[3];         /* dN/dx of the normal planes */
    uint64_t dn2;          /* |dN/dx|^2 */
    uint32_t e_max_q30;    /* Newton: largest residual of a last step's seed */
    int32_t cut_q30;       /* spec = 0 where N.H <= cut (Q1.30) */
    const qs_material *mat;
    const qs_specular *lut; /* mat->spec when it is a table (evaluated inline), else NULL */
#if QS_CFG_SHADE_FD_LUT_ENTRIES
    const qs_fd_spec_table *tab; /* the batch's specular table, else NULL */
#endif
} fd_k;

/* The power of any other specular (out of line: the loop stays short). */
static __attribute__((noinline)) q1_30_t fd_power(const qs_material *m, q1_30_t t)
{
    return m->spec ? qs_specular_eval(m->spec, t) : qs_powi_q30(t, m->n);
}

/* uint64 to int64 without implementation-defined conversion (compiles to nothing) */
QS_INLINE int64_t fd_s64(uint64_t v)
{
    return v <= (uint64_t)INT64_MAX ? (int64_t)v : -(int64_t)(~v) - 1;
}

/* 1/sqrt(q) in Q4.28 for q in Q2.30, 2^25 <= q <= 2^30 (1/32..1), from qs_rsqrt_q30 (domain
 * [2^28, 2^32): smaller q take 16 q and double... four times the result). */
static uint32_t fd_rsqrt_exact(uint32_t q)
{
    return q < ((uint32_t)1 << 28) ? qs_rsqrt_q30(q << 4) : qs_rsqrt_q30(q) >> 2;
}

/* One Newton step of r (Q4.28) for q (Q2.30); *e = the seed's residual 1 - q r^2 (Q30).
 * Bounds: q < 2^30 (1 + 2^-20), r < 6 * 2^28 (a neighbour's 1/|N|, |N|^2 >= 1/32): q r < 2^61,
 * p < 2^33, p r < 2^64; |r e| < 2^62. */
QS_INLINE uint32_t fd_step(uint32_t q, uint32_t r, int64_t *e)
{
    const uint64_t p = ((uint64_t)q * r) >> 28; /* q r, Q2.30 */
    *e = FD_ONE_Q30 - (int64_t)((p * r) >> 28);
    return (uint32_t)((int64_t)r + (((int64_t)r * *e) >> 31)); /* r (1 + e/2) */
}

QS_INLINE bool fd_within(int64_t e, uint32_t e_max)
{
    return (uint64_t)(e + e_max) <= 2u * (uint64_t)e_max;
}

/* The rare case of fd_rsqrt: more steps from r1 (the first step's result), or the exact value
 * when a seed is outside Newton's basin (q r^2 > 1.5) or FD_STEPS_MAX steps did not reach e_max. */
static __attribute__((noinline)) uint32_t fd_rsqrt_more(uint32_t q, uint32_t r1, uint32_t e_max)
{
    uint32_t r = r1;
    for (int it = 1; it < FD_STEPS_MAX; it++) {
        int64_t e;
        const uint32_t next = fd_step(q, r, &e);
        if (e < -(FD_ONE_Q30 >> 1)) break;
        if (fd_within(e, e_max)) return next;
        r = next;
    }
    return fd_rsqrt_exact(q);
}

/* r (Q4.28) refined for q (Q2.30): Newton steps until the seed's residual is within e_max;
 * one step inline, the rest (a seed from afar) out of line. */
QS_INLINE uint32_t fd_rsqrt(uint32_t q, uint32_t r, uint32_t e_max)
{
    int64_t e;
    const uint32_t next = fd_step(q, r, &e);
    if (__builtin_expect(fd_within(e, e_max), 1)) return next;
    return e < -(FD_ONE_Q30 >> 1) ? fd_rsqrt_exact(q) : fd_rsqrt_more(q, next, e_max);
}

/* start(): N.L, N.H, |N|^2 and its difference at the span's first pixel from the normal
 * planes (v[0..2]), their steps, and r converged there from the row above's (or exact). */
QS_INLINE void fd_start(void *run)
{
    qs_prun *u = run;
    const fd_k *k = u->k;
    uint64_t A = 0, B = 0, Q = 0, D = k->dn2;
    QS_UNROLL
    for (int i = 0; i < 3; i++) {
        const int64_t n = qs_u2s(u->v[i]); /* |n| < 2^30 inside the triangle */
        A += (uint64_t)(n * k->l[i]), B += (uint64_t)(n * k->h[i]);
        Q += (uint64_t)(n * n);
        D += 2u * ((uint64_t)n * (uint64_t)k->dn[i]); /* modulo 2^64: dn may be a sliver's wrapped step */
    }
    u->w[0] = A, u->w[1] = B, u->w[2] = Q, u->w[3] = D;
    u->w[4] = k->dA, u->w[5] = k->dB, u->w[6] = k->DD;
    const uint32_t q = (uint32_t)(Q >> 30);
    const uint32_t r = fd_rsqrt(q, u->s[1] ? u->s[1] : fd_rsqrt_exact(q), k->e_max_q30);
    u->s[0] = u->s[1] = r;
}

/* N.L or N.H / |N| (Q1.30) of the dot a for r = 1/|N| (Q4.28): a >> 30 is the dot in units of
 * |N| 2^30 (|.| <= 2^30), times r */
QS_INLINE int32_t fd_cos(uint64_t a, uint32_t r)
{
    return (int32_t)((fd_s64(a) >> 30) * (int64_t)r >> 28);
}

/* phong's terms (qs_light_terms) from N.L and N.H of the current pixel: the diffuse factor
 * (Q8.24) and the specular part of the sum (Q16, 255 ks t^n). */
QS_INLINE void fd_terms(qs_prun *u, int32_t *diff_q24, int32_t *spec_q16)
{
    const fd_k *k = u->k;
    const qs_material *m = k->mat;
    const uint32_t q = (uint32_t)(u->w[2] >> 30); /* |N|^2, Q2.30 in [2^25, 2^30] */
    const uint32_t r = fd_rsqrt(q, u->s[0], k->e_max_q30);
    u->s[0] = r;
    const int32_t nl = fd_cos(u->w[0], r), nh = fd_cos(u->w[1], r);
    const int64_t nlp = nl > 0 ? nl : 0;
    const int32_t diff = (int32_t)(((int64_t)m->ka << 8) + ((m->kd * nlp + (1 << 21)) >> 22)); /* <= 2^25 */
    int32_t spec255 = 0;
#if QS_CFG_SHADE_FD_LUT_ENTRIES
    if (k->tab) {
        spec255 = qs_phong_fd_spec_q16(k->tab, nh);
    } else
#endif
    if (__builtin_expect(nh > k->cut_q30, 0)) {
        const q1_30_t t = nh < QS_Q30_ONE ? nh : QS_Q30_ONE;
#if QS_CFG_SPECULAR_LUT
        const q1_30_t p = k->lut ? qs_spec_eval_lut(k->lut, t) : fd_power(m, t); /* <= 2^30 */
#else
        const q1_30_t p = fd_power(m, t); /* k->lut is set only with the table compiled in */
#endif
        const int32_t spec = (int32_t)(((int64_t)m->ks * p + (1 << 21)) >> 22);
        spec255 = (int32_t)((255 * (int64_t)spec + (1 << 7)) >> 8);
    }
    *diff_q24 = diff, *spec_q16 = spec255;
}

/* phong's lighting (qs_light_terms, qs_light_combine) from N.L and N.H of the current pixel;
 * out <= 255 << 16 per channel. */
QS_INLINE void fd_light(qs_prun *u, uint32_t out[3])
{
    int32_t diff, spec255;
    fd_terms(u, &diff, &spec255);
    QS_UNROLL
    for (int c = 0; c < 3; c++) {
        /* C (<= 2^24, Q16) * diff (<= 2^25, Q24) < 2^49 */
        const int64_t v = (((int64_t)u->v[3 + c] * diff + ((int64_t)1 << 23)) >> 24) + spec255;
        out[c] = v > (255 << 16) ? (255u << 16) : (uint32_t)v;
    }
}

/* colour(): biased Q8.8 channels (span.h) */
QS_INLINE void fd_colour(void *run, uint32_t c[3])
{
    uint32_t out[3];
    fd_light(run, out);
    QS_UNROLL
    for (int i = 0; i < 3; i++) c[i] = ((out[i] + 128u) >> 8) + QS_PACK_BIAS_Q8;
}

/* colour(), raw RGB888: the bytes qs_pack_888 makes of fd_colour's channels, by nested floors
 * ((out + 2^7) >> 8 + 2^7) >> 8 = (out + 2^15 + 2^7) >> 16 */
QS_INLINE void fd_bytes(void *run, uint32_t c[3])
{
    uint32_t out[3];
    fd_light(run, out);
    QS_UNROLL
    for (int i = 0; i < 3; i++) c[i] = (out[i] + 32896u) >> 16;
}

QS_INLINE void fd_advance(void *run)
{
    qs_prun *u = run;
    u->w[0] += u->w[4], u->w[1] += u->w[5];
    u->w[2] += u->w[3], u->w[3] += u->w[6];
    u->v[3] += u->d[3], u->v[4] += u->d[4], u->v[5] += u->d[5];
}

/* The spec cut: ks t^n <= 2^-16 for t <= e^-y, y = (16 - f) ln 2 / n with ks <= 2^-f (f the
 * largest such integer); e^-y >= 1 - y + y^2/2 - y^3/6, each term rounded towards a smaller
 * cut. INT32_MAX (never evaluated) for ks = 0; 0 (every t > 0 evaluated) for mat->spec (an
 * approximation need not lie below t^n) or y >= 1. */
int32_t qs_phong_fd_spec_cut(const qs_material *m)
{
    if (m->ks <= 0) return INT32_MAX;
    if (m->spec) return 0;
    uint32_t f = 0; /* ks in (0, 2^16]: ks << 16 <= 2^32 never reached past f = 16 */
    while (f < 16u && ((uint32_t)m->ks << (f + 1u)) <= (1u << 16)) f++;
    /* y in Q24, rounded up: ln 2 < 11629080 / 2^24; (16 - f) * that < 2^28 */
    const uint32_t y = ((16u - f) * 11629080u + m->n - 1u) / m->n;
    if (y >= (1u << 24)) return 0;
    const uint64_t y30 = (uint64_t)y << 6;                        /* Q30, < 2^30 */
    const uint64_t y2 = (y30 * y30) >> 30, y3 = (y2 * y30 + ((1u << 30) - 1u)) >> 30; /* down, up */
    const int64_t cut = FD_ONE_Q30 - (int64_t)y30 + (int64_t)(y2 >> 1) - (int64_t)((y3 + 5u) / 6u);
    return cut > 0 ? (int32_t)cut : 0;
}

/* The Newton tolerance: the pixel error is <= 255 (kd + n ks) |dr/r| 8-bit steps (diffuse
 * and t^n's relative error n dr/r), and |dr/r| <= 0.379 e_max^2 (with the rounding), so
 * e_max^2 = 10 / W, W = kd + n ks in Q16 (< 2^26), keeps it <= 1/64 step. */
static uint32_t fd_e_max(const qs_material *m)
{
    const uint32_t w = (uint32_t)m->kd + (uint32_t)m->n * (uint32_t)m->ks;
    if (w < (1u << 12)) return 1u << 28; /* nothing (much) depends on r: keep it near, e <= 1/4 */
    /* 10 2^40 / w < 2^32 (w >= 2^12); e_max = sqrt(10 2^60 / w) */
    const uint32_t x = qs_udiv64_32(10u << 8, 0, w, 0);
    const uint32_t e = (uint32_t)qs_isqrt32(x) << 10;
    return e < (1u << 28) ? e : 1u << 28;
}

#if QS_CFG_SHADE_FD_LUT_ENTRIES
bool qs_phong_fd_spec_table(qs_fd_spec_table *t, const qs_material *m)
{
    const uint32_t ne = QS_CFG_SHADE_FD_LUT_ENTRIES;
    const int32_t cut = qs_phong_fd_spec_cut(m); /* m->spec is NULL here */
    if (cut == INT32_MAX) return false;
    /* [cut, 1]: width >= 2^30 (1 - e^-y) > 2^19 for ks > 2^-16 (y >= ln 2 / 1000), above ne 2^8
     * (scale < 2^32) for ne <= 2048. No table where it is not: ks = 2^-16 (the term stays
     * <= 2^-16 up to t = 1, the cut is 1: no width at all), and with ne > 2048 ks = 2^-15 at n
     * near 1000. Its relative rounding <= width / (ne 2^40) <= 2^-19 moves a position by
     * < 2^-10 entries */
    const uint32_t width = (uint32_t)QS_Q30_ONE - (uint32_t)cut;
    if (width <= ne << 8) return false;
    t->t_base_q30 = cut;
    t->scale = qs_udiv64_32(ne << 8, 0, width, 0); /* floor(ne 2^40 / width) */
    for (uint32_t i = 0; i <= ne; i++) {
        /* entry i at t_base + i width / ne (the position rounds down: within 1 ulp of t) */
        const uint64_t iw = (uint64_t)i * width; /* < ne 2^30: the quotient's high word < ne */
        const q1_30_t ti = cut + (q1_30_t)qs_udiv64_32((uint32_t)(iw >> 32), (uint32_t)iw, ne, 0);
        const uint64_t p = (uint64_t)qs_powi_q30(ti, m->n); /* <= 2^30 */
        /* 255 ks t^n in Q8.8: 255 * 2^16 * 2^30 < 2^54 */
        t->spec_q8[i] = (uint16_t)((255u * (uint64_t)m->ks * p + ((uint64_t)1 << 37)) >> 38);
    }
    t->spec_q8[ne + 1u] = t->spec_q8[ne];
    return true;
}
#endif

/* A faceted triangle (three equal normals): the normal planes pl are one vector, so N.L, N.H
 * and |N|^2 are the same exact integers at every pixel, and the forward differences add 0. The
 * one thing that moves is r, Newton from the previous pixel: the first span starts at r1 =
 * fd_rsqrt(q, exact), each later one from the start before it, and every pixel steps once more,
 * so the pixels' r are r2, r3, ... of that one chain. When it reaches a fixed point within
 * FD_CHAIN_MAX steps and every r on it from r2 gives the same N.L and N.H (checked here), every
 * pixel has fd_terms of r2: one (diff, spec) with fd_light's sum (qs_phong_lit_const's). false
 * (nothing drawn) otherwise. */
#define FD_CHAIN_MAX 4

static bool fd_faceted(const qs_tri_job *job, const qs_tri_in *in, const qs_plane pl[6], const fd_k *k)
{
    qs_prun u;
    u.k = k;
    uint64_t A = 0, B = 0, Q = 0;
    for (int i = 0; i < 3; i++) {
        const int64_t n = qs_u2s(pl[i].v_ref); /* dx = dy = 0: the value at every pixel */
        A += (uint64_t)(n * k->l[i]), B += (uint64_t)(n * k->h[i]), Q += (uint64_t)(n * n);
    }
    u.w[0] = A, u.w[1] = B, u.w[2] = Q;
    const uint32_t q = (uint32_t)(Q >> 30);
    const uint32_t r1 = fd_rsqrt(q, fd_rsqrt_exact(q), k->e_max_q30);
    uint32_t r = fd_rsqrt(q, r1, k->e_max_q30);
    const int32_t nl = fd_cos(A, r), nh = fd_cos(B, r);
    for (int i = 0;; i++) {
        const uint32_t rn = fd_rsqrt(q, r, k->e_max_q30);
        if (rn == r) break;
        if (i == FD_CHAIN_MAX || fd_cos(A, rn) != nl || fd_cos(B, rn) != nh) return false;
        r = rn;
    }
    u.s[0] = r1;
    int32_t diff, spec255;
    fd_terms(&u, &diff, &spec255); /* its step from r1: r2's terms, every pixel's */
    qs_phong_lit_const(job, in->rgb_q16, diff, spec255);
    return true;
}

void qs_shade_phong_fd(const qs_tri_job *job, const qs_tri_in *in)
{
    const int32_t(*n)[3] = in->n_q29;
    /* the largest |n_i|^2 to [2^58, 2^60) by an even shift of the normals (phong's planes take
     * any length); |n| < 2^31.8: |n|^2 < 2^63.6 in uint64 */
    uint64_t big = 0;
    for (int i = 0; i < 3; i++) {
        uint64_t len2 = 0;
        for (int c = 0; c < 3; c++) len2 += (uint64_t)((int64_t)n[i][c] * n[i][c]);
        if (len2 > big) big = len2;
    }
    if (big == 0) {
        qs_shade_phong(job, in);
        return;
    }
    const int bl = 64 - __builtin_clzll(big); /* 1..64 */
    const int32_t shift = bl >= 59 ? -((bl - 59) >> 1) : (60 - bl) >> 1;
    int32_t ns[3][3];
    for (int i = 0; i < 3; i++)
        for (int c = 0; c < 3; c++)
            ns[i][c] = shift >= 0 ? qs_u2s((uint32_t)n[i][c] << shift) : n[i][c] >> -shift; /* |.| < 2^30 */
    /* the smallest |N|^2 over the triangle >= min_ij n_i.n_j (a convex combination); >= 1/8
     * of the largest keeps |N|^2 >= 2^55 and r < 6 * 2^28 (fd_rsqrt's bounds) */
    int64_t lo = INT64_MAX, hi = 0;
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) {
            const int64_t d = (int64_t)ns[i][0] * ns[j][0] + (int64_t)ns[i][1] * ns[j][1] + (int64_t)ns[i][2] * ns[j][2];
            if (d < lo) lo = d;
            if (i == j && d > hi) hi = d;
        }
    if (hi >= ((int64_t)1 << 60) || lo < (hi >> 3)) {
        qs_shade_phong(job, in);
        return;
    }
    qs_plane pl[6];
    qs_phong_planes(pl, pl + 3, &job->basis, (const int32_t(*)[3])ns, in->rgb_q16, 0);
    fd_k k;
    const qs_light *lt = in->light;
    k.l[0] = lt->l.x, k.l[1] = lt->l.y, k.l[2] = lt->l.z;
    k.h[0] = lt->h.x, k.h[1] = lt->h.y, k.h[2] = lt->h.z;
    k.dA = k.dB = k.dn2 = 0;
    for (int c = 0; c < 3; c++) {
        k.dn[c] = qs_u2s(pl[c].dx);
        k.dA += (uint64_t)(k.dn[c] * k.l[c]), k.dB += (uint64_t)(k.dn[c] * k.h[c]);
        k.dn2 += (uint64_t)(k.dn[c] * k.dn[c]); /* < 2^62 each */
    }
    k.DD = 2u * k.dn2;
    k.mat = in->mat;
    k.e_max_q30 = fd_e_max(in->mat);
    k.cut_q30 = qs_phong_fd_spec_cut(in->mat);
    k.lut = 0;
#if QS_CFG_SHADE_FD_LUT_ENTRIES
    k.tab = in->batch && in->batch->fd_spec_on ? &in->batch->fd_spec : 0;
#endif
#if QS_CFG_SPECULAR_LUT
    if (in->mat->spec && in->mat->spec->kernel == QS_SPEC_K_LUT && in->mat->ks > 0) {
        k.lut = in->mat->spec; /* t <= t_lo gives 0: the table's own cut */
        k.cut_q30 = k.lut->t_lo;
    }
#endif
    if (qs_job_shortcuts(job) && qs_n3_equal(in->n_q29) && fd_faceted(job, in, pl, &k)) return;
    if (QS_CFG_FB_RGB888 && job->fb->format == QS_FMT_RGB888) {
        qs_tri_walk_k(job, pl, 6, &k, fd_start, fd_bytes, fd_advance, QS_WALK_888, QS_WALK_FAST, true);
        return;
    }
    qs_tri_walk_k(job, pl, 6, &k, fd_start, fd_colour, fd_advance,
                  QS_CFG_FB_RGB888 ? QS_WALK_ALL & ~QS_WALK_888 : QS_WALK_ALL, QS_WALK_FAST, false);
}
#endif
