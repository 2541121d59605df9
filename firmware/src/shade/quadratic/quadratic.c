/* SPDX-License-Identifier: MIT */
/* quadratic (Q1): per channel a quadratic through six exact lighting samples (the
 * vertices and edge midpoints, normals and base colours interpolated as phong does there),
 * fitted on the unit right triangle and rasterized by forward differences: two 32-bit adds per
 * pixel per channel (docs/phong/quadratic.md: derivation, bounds, measurements).
 *
 * Screen space is reached through the affine map's inverse, u and v, kept as exact planes
 * (raster.h, Q2.30: 0..2^30 on the triangle). Along a span of n >= 2 px inside the triangle u
 * and v change by at most 1, so |du|, |dv| <= 1/(n - 1) <= 1 per pixel; a triangle whose
 * gradient is larger has only 1 px spans and never uses its increments. The span's start value
 * and first difference come from u, v at its first pixel; the second difference is constant
 * over the triangle:
 *   F(x0) = I(u0, v0),   d(x0) = I(u0 + du, v0 + dv) - I(u0, v0) = al + be u0 + ga v0,
 *   al = c1 du + c2 dv + Q,   be = 2 c3 du + c4 dv,   ga = c4 du + 2 c5 dv,   dd = 2 Q,
 *   Q = c3 du^2 + c4 du dv + c5 dv^2.
 * Error against the exact quadratic (8-bit steps), samples in [0, 255], pieces <= 256 px:
 *   position: u, v are off by <= 2049 * 2^-30 (plane) + 2^-22 (truncation to Q22) < 2^-18.8;
 *     F0, d0 (and dd, which does not depend on u0) are evaluated at that same point, so the
 *     span follows I at a shifted point: <= (|dI/du| + |dI/dv|) 2^-18.8, with |dI/du| <=
 *     |c1| + 2|c3| + |c4| <= 5100 (quadratic.h bounds), likewise dI/dv: < 0.022;
 *   drift: du, dv rounded to Q30 (2^-31) move the point by <= 256 * 2^-31 over a piece: < 0.0013;
 *   dd rounded to Q22 (2^-23) grows as n (n - 1) / 2: < 2^-8 = 0.0039;
 *   al rounded, the floors of d0 and F0 (<= 2 units of 2^-22 per pixel), Q's own error
 *     (< 2^-28 per step^2): < 0.0003;
 *   total < 0.028 < 1/32 step, then one rounding to the RGB888 byte or RGB565 field, or (GRAY8,
 *   dither) the Q8.8 rounding (2^-9) and the packer. The pack bias (1/16 step, pack.h) and the
 *   raw roundings' half step absorb the undershoot where no clamp runs. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../kernel/fill.h"
#include "../method.h"
#include "../needs.h"
#if QS_CFG_METHOD_QUADRATIC
#include "qshade/light.h"
#include "quadratic.h"

#define QUAD_ONE_Q30 (1 << 30)
#define QUAD_MAX_Q22 ((int32_t)255 << QS_QUAD_FRAC)
/* Q10.22 -> biased Q8.8, rounded: + 2^13 rounds, + bias << 14 the pack bias (pack.h) */
#define QUAD_TO_Q8_K (((uint32_t)QS_PACK_BIAS_Q8 << 14) + (1u << 13))

/* floor(a / 2^k) for 1 <= k <= 40 and |a| < 2^62 */
QS_INLINE int64_t quad_sar(int64_t a, unsigned k)
{
#if defined(__GNUC__)
    return a >> k; /* gcc and clang document >> of a negative value as arithmetic: floor */
#else
    return (int64_t)(((uint64_t)a + ((uint64_t)1 << 62)) >> k) - ((int64_t)1 << (62u - k));
#endif
}

/* round(a / 2^k), ties up, same ranges */
QS_INLINE int64_t quad_rn(int64_t a, unsigned k)
{
    return quad_sar(a + ((int64_t)1 << (k - 1u)), k);
}

/* about a * b / 2^30 (floor, error < 2 units) for |a| < 2^46, |b| <= 2^30: b split into 15-bit
 * halves, so both products stay below 2^61. Setup only. */
static int64_t quad_mul_q30(int64_t a, int32_t b)
{
    int32_t lo = (int32_t)((uint32_t)b & 0x7FFFu);
    int32_t hi = (b - lo) / (1 << 15); /* exact: |hi| <= 2^15 */
    return quad_sar(a * hi, 15) + quad_sar(a * lo, 30);
}

void qs_quad_fit(const int32_t s[6], int32_t c[6])
{
    /* On v = 0: I0 + c1 u + c3 u^2 through I1 at u = 1 and I3 at u = 1/2; the same on u = 0
     * with I2, I5; then c4 from the sample I4 at (1/2, 1/2). |s| < 2^25: each sum < 2^29. */
    c[0] = s[0];
    c[1] = 4 * s[3] - 3 * s[0] - s[1];
    c[2] = 4 * s[5] - 3 * s[0] - s[2];
    c[3] = 2 * (s[0] + s[1] - 2 * s[3]);
    c[4] = 4 * (s[0] + s[4] - s[3] - s[5]);
    c[5] = 2 * (s[0] + s[2] - 2 * s[5]);
}

bool qs_quad_in_range(const int32_t s[6])
{
    /* Bernstein-Bezier form of a quadratic on a triangle: vertex control points are the vertex
     * values, the edge one is 2 s_mid - (s_a + s_b) / 2 (here times 2: exact integers); the
     * polynomial lies in their convex hull. */
    static const uint8_t ea[3] = {0, 1, 2}, eb[3] = {1, 2, 0};
    const int32_t hi = 255 * 65536;
    for (int i = 0; i < 3; i++) {
        if (s[i] < 0 || s[i] > hi) return false;
        int32_t b2 = 4 * s[3 + i] - s[ea[i]] - s[eb[i]]; /* |.| < 2^28 */
        if (b2 < 0 || b2 > 2 * hi) return false;
    }
    return true;
}

typedef struct {
    const qs_tri_job *job;
    qs_plane pu, pv;             /* u, v: Q2.30 */
    int32_t c[3][6];             /* per channel, Q16.16 steps */
    int64_t al[3], be[3], ga[3]; /* first difference d0 = al + be u + ga v, Q22 */
    uint32_t dd[3];              /* second difference, Q10.22 modulo 2^32 */
} quad_st;

/* per channel value F, first and second differences, Q10.22 modulo 2^32; scalar fields (no
 * arrays, no loops over channels) so that gcc keeps the run in registers */
typedef struct { uint32_t f0, f1, f2, d0, d1, d2, dd0, dd1, dd2; } quad_run;

QS_INLINE void quad_colour(void *run, uint32_t c[3])
{
    const quad_run *r = run; /* F >= -1/32 step: + the bias stays >= 0 */
    c[0] = (r->f0 + QUAD_TO_Q8_K) >> 14, c[1] = (r->f1 + QUAD_TO_Q8_K) >> 14, c[2] = (r->f2 + QUAD_TO_Q8_K) >> 14;
}
QS_INLINE uint32_t quad_clamp(uint32_t v)
{
    int32_t f = qs_u2s(v);
    f = f < 0 ? 0 : f > QUAD_MAX_Q22 ? QUAD_MAX_Q22 : f;
    return ((uint32_t)f + QUAD_TO_Q8_K) >> 14;
}
QS_INLINE void quad_colour_clamp(void *run, uint32_t c[3])
{
    const quad_run *r = run;
    c[0] = quad_clamp(r->f0), c[1] = quad_clamp(r->f1), c[2] = quad_clamp(r->f2);
}
QS_INLINE void quad_advance(void *run)
{
    quad_run *r = run;
    r->f0 += r->d0, r->f1 += r->d1, r->f2 += r->d2;
    r->d0 += r->dd0, r->d1 += r->dd1, r->d2 += r->dd2;
}
/* RGB888 bytes directly (qs_span_emit_raw): one rounding, (F + 2^21) >> 22; F in [-1/32,
 * 255 + 1/32] steps (in range) or clamped to [0, 255] gives 0..255 */
QS_INLINE void quad_bytes(void *run, uint32_t c[3])
{
    const quad_run *r = run;
    const uint32_t h = 1u << (QS_QUAD_FRAC - 1);
    c[0] = (r->f0 + h) >> QS_QUAD_FRAC, c[1] = (r->f1 + h) >> QS_QUAD_FRAC, c[2] = (r->f2 + h) >> QS_QUAD_FRAC;
}
QS_INLINE uint32_t quad_clamp_byte(uint32_t v)
{
    int32_t f = qs_u2s(v);
    f = f < 0 ? 0 : f > QUAD_MAX_Q22 ? QUAD_MAX_Q22 : f;
    return ((uint32_t)f + (1u << (QS_QUAD_FRAC - 1))) >> QS_QUAD_FRAC;
}
QS_INLINE void quad_bytes_clamp(void *run, uint32_t c[3])
{
    const quad_run *r = run;
    c[0] = quad_clamp_byte(r->f0), c[1] = quad_clamp_byte(r->f1), c[2] = quad_clamp_byte(r->f2);
}
/* RGB565 pixels directly: the samples were scaled to 5/6/5-bit levels (qs_quad_draw), so
 * each field is one rounding (F + 2^21) >> 22, in 0..31 / 0..63 as for the bytes above */
QS_INLINE void quad_565(void *run, uint32_t c[3])
{
    const quad_run *r = run;
    const uint32_t h = 1u << (QS_QUAD_FRAC - 1);
    c[0] = ((r->f0 + h) >> QS_QUAD_FRAC) << 11 | ((r->f1 + h) >> QS_QUAD_FRAC) << 5 | (r->f2 + h) >> QS_QUAD_FRAC;
}
QS_INLINE uint32_t quad_clamp_level(uint32_t v, int32_t max_q22)
{
    int32_t f = qs_u2s(v);
    f = f < 0 ? 0 : f > max_q22 ? max_q22 : f;
    return ((uint32_t)f + (1u << (QS_QUAD_FRAC - 1))) >> QS_QUAD_FRAC;
}
QS_INLINE void quad_565_clamp(void *run, uint32_t c[3])
{
    const quad_run *r = run;
    c[0] = quad_clamp_level(r->f0, 31 << QS_QUAD_FRAC) << 11 | quad_clamp_level(r->f1, 63 << QS_QUAD_FRAC) << 5 |
           quad_clamp_level(r->f2, 31 << QS_QUAD_FRAC);
}


/* Exact start of the span s. u, v at a covered pixel lie in [-2^11, 2^30 + 2^11] (plane error
 * above); the products are bounded for any int32 u, v: |c| < 2^28 times |u8| < 2^23, then
 * |s1|, |s2| < 2^31 times 2^23; |be|, |ga| < 2^35 times 2^23. Here: F and d of channel k at
 * (u8, v8), Q22. */
QS_INLINE void quad_start_ch(const quad_st *q, int k, int64_t u8, int64_t v8, uint32_t *f, uint32_t *d)
{
    const int32_t *c = q->c[k];
    /* Horner: c0 + u (c1 + c3 u + c4 v) + v (c2 + c5 v); Q16 * Q22 = Q38 */
    int64_t s1 = c[1] + quad_sar(c[3] * u8 + c[4] * v8, 22);
    int64_t s2 = c[2] + quad_sar(c[5] * v8, 22);
    int64_t fv = (int64_t)c[0] * 64 + quad_sar(s1 * u8 + s2 * v8, 16);
    int64_t dv = q->al[k] + quad_sar(q->be[k] * u8 + q->ga[k] * v8, 22);
    *f = (uint32_t)(uint64_t)fv; /* modulo 2^32: the value itself is < 2^31 */
    *d = (uint32_t)(uint64_t)dv;
}
QS_INLINE void quad_start(const quad_st *q, const qs_span *s, quad_run *r)
{
    const int64_t u8 = quad_sar(qs_u2s(qs_plane_at(&q->pu, s->x0, s->y)), 8); /* Q22 */
    const int64_t v8 = quad_sar(qs_u2s(qs_plane_at(&q->pv, s->x0, s->y)), 8);
    quad_start_ch(q, 0, u8, v8, &r->f0, &r->d0);
    quad_start_ch(q, 1, u8, v8, &r->f1, &r->d1);
    quad_start_ch(q, 2, u8, v8, &r->f2, &r->d2);
    r->dd0 = q->dd[0], r->dd1 = q->dd[1], r->dd2 = q->dd[2];
}

/* One piece (<= QS_QUAD_PIECE_PX) from exact start values; clamp and raw (QS_ONLY_ANY: biased
 * Q8.8 through the packer, QS_ONLY_888 bytes, QS_ONLY_565 pixels) are constants at each call
 * site below, so each is its own loop. */
QS_INLINE void quad_piece_any(void *user, const qs_span *s, bool clamp, qs_fmt_only raw)
{
    const quad_st *q = user;
    quad_run r;
    quad_start(q, s, &r);
    if (raw == QS_ONLY_888)
        qs_span_emit_raw(q->job, s, &r, clamp ? quad_bytes_clamp : quad_bytes, quad_advance, 1, QS_ONLY_888);
    else if (raw == QS_ONLY_565)
        qs_span_emit_raw(q->job, s, &r, clamp ? quad_565_clamp : quad_565, quad_advance, 1, QS_ONLY_565);
    else qs_span_emit(q->job, s, &r, clamp ? quad_colour_clamp : quad_colour, quad_advance);
}
/* Spans longer than QS_QUAD_PIECE_PX restart (pieces). */
QS_INLINE void quad_piece_plain(void *user, const qs_span *s, qs_fmt_only raw) { quad_piece_any(user, s, false, raw); }
QS_INLINE void quad_piece_clamp(void *user, const qs_span *s, qs_fmt_only raw) { quad_piece_any(user, s, true, raw); }
QS_INLINE void quad_pieces(void *user, const qs_span *s, qs_fmt_only raw)
{
    qs_span_pieces_cls(s, QS_QUAD_PIECE_PX, quad_piece_plain, user, raw);
}
QS_INLINE void quad_pieces_clamp(void *user, const qs_span *s, qs_fmt_only raw)
{
    qs_span_pieces_cls(s, QS_QUAD_PIECE_PX, quad_piece_clamp, user, raw);
}
QS_SPAN_CLASSES(quad_span, quad_pieces)
QS_SPAN_CLASSES(quad_span_clamp, quad_pieces_clamp)

void qs_quad_draw(const qs_tri_job *job, const int32_t s_q16[6][3])
{
    quad_st q;
    q.job = job;
    int32_t val[3];
    val[0] = 0, val[1] = QUAD_ONE_Q30, val[2] = 0;
    qs_plane_fit(&q.pu, &job->basis, val);
    val[1] = 0, val[2] = QUAD_ONE_Q30;
    qs_plane_fit(&q.pv, &job->basis, val);
    int32_t du = qs_u2s(q.pu.dx), dv = qs_u2s(q.pv.dx);
    if (du > QUAD_ONE_Q30 || du < -QUAD_ONE_Q30 || dv > QUAD_ONE_Q30 || dv < -QUAD_ONE_Q30)
        du = 0, dv = 0; /* a gradient above 1 per px: only 1 px spans, increments unused */
    const qs_fmt_only raw = qs_span_raw_class(job->fb);
    bool in_range = true;
    for (int k = 0; k < 3; k++) {
        int32_t s[6];
        for (int i = 0; i < 6; i++) s[i] = s_q16[i][k];
        in_range = in_range && qs_quad_in_range(s);
        if (raw == QS_ONLY_565) /* in 5/6-bit levels: truncation < 2^-16 level, |s * 63| < 2^31 */
            for (int i = 0; i < 6; i++) s[i] = (int32_t)((int64_t)s[i] * (k == 1 ? 63 : 31) / 255);
        int32_t *c = q.c[k];
        qs_quad_fit(s, c);
        /* Q46 products: |c| < 2^28, |du|, |dv| <= 2^30, sums < 2^60 */
        int64_t a30 = quad_sar((int64_t)c[3] * du + (int64_t)c[4] * dv, 16); /* Q30, < 2^44 */
        int64_t b30 = quad_sar((int64_t)c[5] * dv, 16);
        int64_t qq = quad_mul_q30(a30, du) + quad_mul_q30(b30, dv);        /* Q30, < 2^45 */
        int64_t l30 = quad_sar((int64_t)c[1] * du + (int64_t)c[2] * dv, 16);
        q.al[k] = quad_rn(l30 + qq, 8);
        q.dd[k] = (uint32_t)(uint64_t)quad_rn(2 * qq, 8); /* modulo 2^32, as the sums */
        q.be[k] = quad_rn(2 * (int64_t)c[3] * du + (int64_t)c[4] * dv, 24);
        q.ga[k] = quad_rn((int64_t)c[4] * du + 2 * (int64_t)c[5] * dv, 24);
    }
    qs_raster_walk(job->t, in_range ? quad_span_for(raw) : quad_span_clamp_for(raw), &q);
}

/* ---- one value: the six samples equal ------------------------------------------------------
 * Then the fit is c0 = s, c1..c5 = 0 (qs_quad_fit), every span starts at F = 64 s (Q22) with
 * zero differences (al, be, ga, dd are 0), the samples are in range: every pixel is the one
 * value of quad_bytes / quad_565 / quad_colour at F = 64 s, filled (kernel/fill.h) with the
 * channels the stores turn into those bytes, levels or Q8.8 values. A faceted triangle usually
 * gets here; not always: its edge midpoints' normals are na / 2 + nb / 2, one less than na in
 * each odd component, which can move a sample by a unit. */
static bool quad_one_value(const int32_t s[6][3])
{
    for (int i = 1; i < 6; i++)
        for (int k = 0; k < 3; k++)
            if (s[i][k] != s[0][k]) return false;
    return true;
}

static void quad_fill(const qs_tri_job *job, const int32_t s[3])
{
    const qs_fmt_only raw = qs_span_raw_class(job->fb);
    const uint32_t h = 1u << (QS_QUAD_FRAC - 1);
    uint32_t c[3];
    for (int k = 0; k < 3; k++) {
        const uint32_t f = (uint32_t)s[k] * 64u; /* F, Q22: s <= 255 << 16 */
        if (raw == QS_ONLY_888) { /* quad_bytes */
            c[k] = qs_fill_c8_of_byte((f + h) >> QS_QUAD_FRAC);
        } else if (raw == QS_ONLY_565) { /* qs_quad_draw's levels, then quad_565 */
            const uint32_t max = k == 1 ? 63u : 31u;
            const uint32_t fl = (uint32_t)((int64_t)s[k] * max / 255) * 64u;
            c[k] = qs_fill_c8_of_level((fl + h) >> QS_QUAD_FRAC, max);
        } else { /* quad_colour */
            c[k] = (f + QUAD_TO_Q8_K) >> 14;
        }
    }
    qs_fill_q8(job, c);
}

/* Exact lighting of one sample: normal (any scale) and base colour (Q16.16) -> Q16.16. */
static void quad_light(const qs_light *light, const qs_material *mat, int32_t nx, int32_t ny,
                       int32_t nz, const uint32_t base_q16[3], int32_t out[3])
{
    int32_t diff, spec = 0; /* ks = 0: the term is 0 without N.H and the power (light.h) */
    uint32_t o[3];
    if (mat->ks == 0) diff = qs_light_normal_diffuse(light, mat, nx, ny, nz);
    else qs_light_normal_terms(light, mat, nx, ny, nz, &diff, &spec);
    qs_light_combine(base_q16, diff, spec, o);
    for (int k = 0; k < 3; k++) out[k] = (int32_t)o[k]; /* <= 255 << 16 */
}

void qs_shade_quadratic(const qs_tri_job *job, const qs_tri_in *in)
{
#if QS_NEED_PHONG
    /* det_q8: twice the area in 1/256 px^2, |det_q8| < 2^41 */
    const int64_t twice_area_q8 = job->t->det_q8 < 0 ? -job->t->det_q8 : job->t->det_q8;
    if (twice_area_q8 < (int64_t)QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2 * 512) {
        qs_shade_phong(job, in);
        return;
    }
#endif
    static const uint8_t ea[3] = {0, 1, 2}, eb[3] = {1, 2, 0};
    int32_t s[6][3];
    for (int i = 0; i < 3; i++)
        quad_light(in->light, in->mat, in->n_q29[i][0], in->n_q29[i][1], in->n_q29[i][2], in->rgb_q16[i], s[i]);
    for (int e = 0; e < 3; e++) {
        /* the edge midpoint: phong's interpolated normal and base colour there (halves of
         * int32 do not overflow; the normal's scale does not matter) */
        const int32_t *na = in->n_q29[ea[e]], *nb = in->n_q29[eb[e]];
        uint32_t base[3];
        for (int k = 0; k < 3; k++) base[k] = (in->rgb_q16[ea[e]][k] + in->rgb_q16[eb[e]][k] + 1u) >> 1;
        quad_light(in->light, in->mat, na[0] / 2 + nb[0] / 2, na[1] / 2 + nb[1] / 2, na[2] / 2 + nb[2] / 2,
                   base, s[3 + e]);
    }
    if (qs_job_shortcuts(job) && quad_one_value((const int32_t(*)[3])s)) {
        quad_fill(job, s[0]);
        return;
    }
    qs_quad_draw(job, (const int32_t(*)[3])s);
}
#endif
