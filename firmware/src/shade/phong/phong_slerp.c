/* SPDX-License-Identifier: MIT */
/* phong-slerp (P4): N.L and N.H along each piece of a span by the slerp recurrence
 * x(t+1) = 2 cos(theta) x(t) - x(t-1) (difference form and formats: phong_slerp.h), instead of
 * phong's per-pixel normalization and two dot products: two multiplies per pixel for the
 * normal, then the same lighting (qs_light_terms: exact t^n or mat->spec) and the base colour
 * interpolated as phong.
 *
 * Pieces: a span is cut every qs_shade_opts.slerp_restart_px px (default
 * QS_SLERP_RESTART_DEFAULT); a piece's ends are exact Phong normals (the first pixel of the
 * piece and the first of the next, or the span's last pixel), shared by neighbouring pieces.
 * A piece is halved (at most log2(restart) times, each one normalization more) while
 * qs_slerp_piece_ok refuses it: angle caps and the model bound (the slerp's deviation from
 * Phong's normalized linear interpolation, worth <= QS_SLERP_MODEL_TOL_Q8 of an 8-bit step).
 * Spans and tails of <= QS_SLERP_SHORT_PX px, and a piece halved down to that, are shaded by
 * phong's exact per-pixel kernel. Work per span: <= 1 + pieces * log2(restart) end
 * normalizations plus <= 1 per exact pixel, each pixel O(1). docs/phong/slerp.md has the
 * measurements. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#include "qshade/introspect.h"

#if QS_CFG_METHOD_PHONG_SLERP

void qs_slerp_end_set(qs_slerp_end *e, const qs_light *light, int32_t nx, int32_t ny, int32_t nz)
{
    /* |component| < 2^31: each square < 2^62, the sum < 3 * 2^62 < 2^64 */
    e->sq = (uint64_t)((int64_t)nx * nx) + (uint64_t)((int64_t)ny * ny) + (uint64_t)((int64_t)nz * nz);
    if (qs_vec3_normalize_q30(nx, ny, nz, &e->n) != QS_OK) { /* zero: ambient only, as phong */
        e->n.x = e->n.y = e->n.z = 0;
        e->dl = e->dh = 0;
        e->sq = 0;
        return;
    }
    /* the dots exactly as phong's (qs_light_normal_terms): |.| <= 2^30 (1 + 2^-27) for unit
     * vectors within 2^-28 of length 1, so differences of two stay <= 2^31 + 16 */
    e->dl = qs_vec3_dot_q30(&e->n, &light->l);
    e->dh = qs_vec3_dot_q30(&e->n, &light->h);
}

void qs_slerp_end_unit(qs_slerp_end *e, const qs_light *light, const qs_vec3_q30 *n)
{
    e->n.x = n->x, e->n.y = n->y, e->n.z = n->z;
    e->sq = (uint64_t)1 << 58;
    e->dl = qs_vec3_dot_q30(&e->n, &light->l);
    e->dh = qs_vec3_dot_q30(&e->n, &light->h);
}

/* sqrt(y) for y > 0 (integer units, y < 2^63), rn within 2 units of the result, without a
 * division: y scaled by an even power of two into [2^58, 2^60) (Q60: [0.25, 1)), r =
 * qs_rsqrt_q30 of its top 32 bits (truncation <= 2^-28 relative), s = y r, then one Newton
 * step s += (y - s^2) r / 2 (error squared: < 2^-50, plus the roundings). */
static uint32_t sqrt_u64(uint64_t y)
{
    int top = 63 - __builtin_clzll(y);
    uint64_t ys;
    int half;
    if (top >= 58) {
        int e = (top - 58) & ~1;
        ys = y >> e, half = e / 2; /* the dropped bits: < 2^-58 relative */
    } else {
        int e = (58 - top + 1) & ~1;
        ys = y << e, half = -(e / 2);
    }
    uint32_t y30 = (uint32_t)(ys >> 30);                         /* [2^28, 2^30) */
    uint32_t r = qs_rsqrt_q30(y30);                              /* (1, 2] in Q30 */
    int64_t s30 = (int64_t)(((uint64_t)y30 * r + ((uint64_t)1 << 29)) >> 30); /* [2^29, 2^30] */
    /* residual in Q60: |ys - s^2| <= 2^60 * 2^-27 = 2^33; (res / 16) * r < 2^30 * 2^31 */
    int64_t res = (int64_t)ys - s30 * s30;
    s30 += ((res / 16) * (int64_t)r + ((int64_t)1 << 56)) >> 57; /* res r / 2^61: Q30 */
    uint64_t s = (uint64_t)s30;
    /* top < 63: s30 <= 2^30 and half <= 2, so the result < 2^32 */
    return (uint32_t)(half >= 0 ? s << half : (s + ((uint64_t)1 << (-half - 1))) >> -half);
}

uint32_t qs_slerp_angle(const qs_slerp_end *a, const qs_slerp_end *b)
{
    if (a->sq == 0 || b->sq == 0) return 0;
    /* |Nb - Na|^2 in Q60, exact: each difference < 2^31 (unit components), sum < 3 * 2^62 */
    int64_t dx = (int64_t)b->n.x - a->n.x, dy = (int64_t)b->n.y - a->n.y, dz = (int64_t)b->n.z - a->n.z;
    uint64_t c2 = (uint64_t)(dx * dx) + (uint64_t)(dy * dy) + (uint64_t)(dz * dz);
    if (c2 == 0) return 0;
    uint32_t h = (sqrt_u64(c2) + 1u) >> 1; /* sin(phi / 2) = |Nb - Na| / 2, Q30 */
    if (h <= (1u << 28)) {
        /* asin h = h (1 + h^2/6 + 3h^4/40 + 5h^6/112 + 35h^8/1152 + 63h^10/2816 + 231h^12/13312),
         * dropped terms < 2^-34 rad at h = 1/4; Horner in Q30, every product < 2^60 */
        uint64_t h2 = ((uint64_t)h * h + ((uint64_t)1 << 29)) >> 30; /* <= 2^26 */
        uint64_t p = 18632389u;                                       /* 231/13312 */
        p = 24021923u + ((p * h2) >> 30);                             /* 63/2816 */
        p = 32622364u + ((p * h2) >> 30);                             /* 35/1152 */
        p = 47934903u + ((p * h2) >> 30);                             /* 5/112 */
        p = 80530637u + ((p * h2) >> 30);                             /* 3/40 */
        p = 178956971u + ((p * h2) >> 30);                            /* 1/6 */
        p = ((uint64_t)1 << 30) + ((p * h2) >> 30);                   /* <= 1.011 * 2^30 */
        uint64_t as = (p * h + ((uint64_t)1 << 29)) >> 30;            /* asin h, Q30 rad, < 2^29 */
        /* phi = 2 asin h as a binary angle: as * (4/pi) (Q30 constant), < 2^30 */
        return (uint32_t)((as * 1367130551u + ((uint64_t)1 << 29)) >> 30);
    }
    if (h <= 759250125u) /* h <= 1/sqrt(2), phi <= pi/2: asin h = pi/2 - acos h, well conditioned */
        return 2u * ((1u << 30) - qs_acos_q30((q1_30_t)h));
    /* phi > pi/2: cos(phi/2) = |Na + Nb| / 2 <= 1/sqrt(2), acos well conditioned there (acos of
     * h -> 1 would lose half the digits); each sum < 2^31, squares as above */
    int64_t sx = (int64_t)b->n.x + a->n.x, sy = (int64_t)b->n.y + a->n.y, sz = (int64_t)b->n.z + a->n.z;
    uint64_t s2 = (uint64_t)(sx * sx) + (uint64_t)(sy * sy) + (uint64_t)(sz * sz);
    if (s2 == 0) return 1u << 31; /* opposite: pi */
    uint32_t k = (sqrt_u64(s2) + 1u) >> 1;
    return 2u * qs_acos_q30(k > (uint32_t)QS_Q30_ONE ? QS_Q30_ONE : (q1_30_t)k);
}

uint32_t qs_slerp_emax_q20(const qs_material *mat)
{
    /* K = 255 (kd + ks sqrt(n)) in Q24 (8-bit steps per radian of normal error): the slope of
     * the diffuse term is <= kd, of cos^n(g) <= sqrt(n) (n sin g cos^(n-1) g); < 2^38 */
    uint64_t sqrt_n_q8 = (uint64_t)qs_isqrt32((uint32_t)mat->n << 16) + 1u; /* rounded up */
    uint64_t k = 255u * (((uint64_t)(uint32_t)mat->kd << 8) + (uint64_t)(uint32_t)mat->ks * sqrt_n_q8);
    /* E = tol / K: tol in Q8 steps, E in Q20 rad: tol 2^36 / K (tol 2^36 <= 2^44) */
    uint64_t e = k ? ((uint64_t)QS_SLERP_MODEL_TOL_Q8 << 36) / k : (uint64_t)1 << 24;
    return e > ((uint64_t)1 << 24) ? 1u << 24 : (uint32_t)e;
}

bool qs_slerp_piece_ok(const qs_slerp_end *a, const qs_slerp_end *b, uint32_t phi, uint32_t steps,
                       uint32_t emax_q20)
{
    if (steps <= 1u) return true;
    if (a->sq == 0 || b->sq == 0) return a->sq == b->sq; /* a zero end: only pixel by pixel */
    if (phi > QS_SLERP_PHI_CAP || (uint64_t)phi > (uint64_t)QS_SLERP_THETA_CAP * steps) return false;
    /* E = phi (|rho - 1| / 4 + phi^2 / 48) <= emax with |rho - 1| <= |sb - sa| / (2 min(sa, sb))
     * (rho = sqrt(sb / sa)), times 48 * 8 min: 48 phi delta + 8 min phi^3 <= 384 min emax.
     * Squared lengths scaled together to < 2^30; phi in Q20 rad <= 1.65e6 < 2^21. */
    uint64_t big = a->sq > b->sq ? a->sq : b->sq;
    int len = 64 - __builtin_clzll(big);
    int sh = len > 30 ? len - 30 : 0;
    uint64_t sa = a->sq >> sh, sb = b->sq >> sh; /* < 2^30 */
    uint64_t delta = sa > sb ? sa - sb : sb - sa, smin = sa < sb ? sa : sb;
    uint64_t p20 = ((uint64_t)phi * 6588397u) >> 32;     /* 2 pi 2^20 / 2^32 per unit */
    uint64_t p3 = (((p20 * p20) >> 20) * p20) >> 20;     /* phi^3, Q20, < 2^22 */
    uint64_t lhs = 48u * p20 * delta + 8u * p3 * smin;   /* < 2^57 + 2^55 */
    uint64_t rhs = 384u * (uint64_t)emax_q20 * smin;     /* < 2^9 2^24 2^30 = 2^63 */
    return lhs <= rhs;
}

/* Start of one dot product: x(0) = A, D(0) = x(0) - x(-1) = A d/2 + W r with W = Bend - A cos(phi)
 * = B sin(phi) (B: the dot with the circle's unit tangent at Na) and r = sin(theta)/sin(phi)
 * (x(t) = A cos(t theta) + B sin(t theta)). |W| <= sin(phi) <= 1: clamped to 2^30; r <= 0.51
 * (theta <= phi / 2) in Q33. Q61 state: A d/2 = (A m) >> (s + 1); W r Q63 >> 2. */
static void start_one(q1_30_t a, q1_30_t bend, q1_30_t cos_phi, uint64_t r_q33, const qs_slerp_coef *k,
                      qs_slerp_acc *acc)
{
    int64_t w = (int64_t)bend - (((int64_t)a * cos_phi + ((int64_t)1 << 29)) >> 30);
    w = w > QS_Q30_ONE ? QS_Q30_ONE : w < -QS_Q30_ONE ? -QS_Q30_ONE : w;
    acc->x = (int64_t)a * ((int64_t)1 << 31);
    acc->d = ((w * (int64_t)r_q33) >> 2) + (((int64_t)a * (int64_t)k->m) >> (k->s + 1u));
}

/* sin x for x in Q32 radians, 0 <= x < 2^31 (0.5 rad): Taylor to x^11 (the dropped x^13/13!
 * < 2^-52), Horner on 1 - x^2/k (...) in Q32, every product < 2^62; result Q32, error <= 4 ulp
 * (truncations). */
static uint64_t sin_small_q32(uint64_t x)
{
    const uint64_t one = (uint64_t)1 << 32;
    uint64_t x2 = (x * x) >> 32; /* < 2^30 */
    uint64_t u = one - ((x2 * 39045157u) >> 32);            /* 1 - x^2/110 */
    u = one - ((((x2 * 59652324u) >> 32) * u) >> 32);       /* 1 - x^2/72 (...) */
    u = one - ((((x2 * 102261126u) >> 32) * u) >> 32);      /* 1 - x^2/42 (...) */
    u = one - ((((x2 * 214748365u) >> 32) * u) >> 32);      /* 1 - x^2/20 (...) */
    u = one - ((((x2 * 715827883u) >> 32) * u) >> 32);      /* 1 - x^2/6 (...) */
    return (x * u) >> 32;
}

void qs_slerp_start(const qs_slerp_end *a, const qs_slerp_end *b, uint32_t phi, uint32_t steps,
                    qs_slerp_coef *k, qs_slerp_acc *l, qs_slerp_acc *h)
{
    if (steps <= 1u || phi < QS_SLERP_PHI_LINEAR) {
        /* linear in the dots (d = 0, so D(1) = D(0): x(1) = b exactly for one step); differences
         * <= 2^31 + 16 -> Q61 < 2^62 + 2^36 */
        k->m = 0, k->s = 0;
        int64_t dl = ((int64_t)b->dl - a->dl) * ((int64_t)1 << 31);
        int64_t dh = ((int64_t)b->dh - a->dh) * ((int64_t)1 << 31);
        l->x = (int64_t)a->dl * ((int64_t)1 << 31), h->x = (int64_t)a->dh * ((int64_t)1 << 31);
        l->d = steps > 1u && dl ? dl / (int64_t)steps : dl;
        h->d = steps > 1u && dh ? dh / (int64_t)steps : dh;
        return;
    }
    /* theta = phi / steps in 2^-40 turn (8 bits below the binary angle: its rounding, 2^-9 unit
     * = 2.9e-12 rad per px, stays far below the rest), <= THETA_CAP 2^8 = 2^36 */
    uint64_t th8 = ((uint64_t)phi << 8) / steps;
    uint64_t xh = (th8 * 210828714u) >> 34;       /* theta/2 in Q32 rad (pi 2^26), < 0.2 * 2^32 */
    uint64_t s2 = sin_small_q32(xh);              /* sin(theta/2), Q32, < 2^29.7 */
    uint64_t d64 = (s2 * s2) << 2;                /* d = 4 sin^2(theta/2) in Q64, < 2^61.4 */
    if (d64 == 0) {
        k->m = 0, k->s = 0;
    } else {
        /* d = m 2^-(s + 31) with m in [2^30, 2^31]: s = clz(d64) in [2, 52] (theta >= 2^15 /
         * 2048 units: d64 >= 2^11) */
        int lz = __builtin_clzll(d64);
        k->m = (uint32_t)(lz >= 33 ? d64 << (lz - 33) : (d64 + ((uint64_t)1 << (32 - lz))) >> (33 - lz));
        k->s = (uint32_t)lz;
    }
    uint64_t st = sin_small_q32(2u * xh);         /* sin(theta), Q32, < 0.39 * 2^32 */
    uint64_t sp = (uint64_t)qs_sin_q30(phi);      /* >= sin(4.8e-5) * 2^30 > 0 */
    uint64_t r = (st << 31) / sp;                 /* sin(theta)/sin(phi) in Q33, < 2^32.1 */
    q1_30_t cp = qs_vec3_dot_q30(&a->n, &b->n);   /* cos(phi), absolute error ~2^-30 */
    start_one(a->dl, b->dl, cp, r, k, l);
    start_one(a->dh, b->dh, cp, r, k, h);
}

typedef struct {
    const qs_tri_job *job;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];  /* normal components, Q2.29 */
    qs_plane col[3]; /* base colour, Q16.16 */
    int32_t restart; /* px, 1..2048 */
    uint32_t emax_q20;
    bool spec; /* qs_job_spec: the kernels with N.H and the power */
} slerp_st;

/* qs_light_terms, or for ks = 0 (qs_job_spec) its diffuse twin (the same terms there) */
typedef void (*slerp_terms_fn)(const qs_material *m, q1_30_t n_dot_l, q1_30_t n_dot_h, int32_t *diff_q24,
                               int32_t *spec_q24);
static void slerp_terms_diffuse(const qs_material *m, q1_30_t n_dot_l, q1_30_t n_dot_h, int32_t *diff_q24,
                                int32_t *spec_q24)
{
    (void)n_dot_h;
    *diff_q24 = qs_light_diffuse(m, n_dot_l), *spec_q24 = 0;
}

typedef struct {
    const qs_material *mat;
    slerp_terms_fn terms; /* chosen once per triangle: the pixel calls it either way */
    qs_slerp_acc l, h;
    qs_slerp_coef k;
    uint32_t c[3], dc[3]; /* base colour, Q16.16 */
} slerp_run;

QS_INLINE void slerp_colour(void *run, uint32_t c[3])
{
    const slerp_run *u = run;
    uint32_t out[3];
    int32_t diff, spec;
    u->terms(u->mat, qs_slerp_hi(&u->l), qs_slerp_hi(&u->h), &diff, &spec);
    qs_light_combine(u->c, diff, spec, out);
    for (int k = 0; k < 3; k++) c[k] = ((out[k] + 128u) >> 8) + QS_PACK_BIAS_Q8; /* out <= 255 << 16 */
}

QS_INLINE void slerp_advance(void *run)
{
    slerp_run *u = run;
    qs_slerp_step(&u->l, &u->k);
    qs_slerp_step(&u->h, &u->k);
    u->c[0] += u->dc[0], u->c[1] += u->dc[1], u->c[2] += u->dc[2];
}

/* Short spans (<= QS_SLERP_SHORT_PX): phong's exact per-pixel kernel (phong_base.h), cheaper
 * than two ends and a start there, and it skips pixels failing the depth test. */
static void exact_span(const slerp_st *p, const qs_span *s)
{
    qs_phong_run run;
    qs_phong_run_at(&run, p->light, p->mat, p->pl, p->col, s, p->spec);
    qs_span_emit(p->job, s, &run, qs_phong_colour, qs_phong_advance);
}

static void end_at(const slerp_st *p, int32_t x, int32_t y, qs_slerp_end *e)
{
    qs_slerp_end_set(e, p->light, qs_u2s(qs_plane_at(&p->pl[0], x, y)), qs_u2s(qs_plane_at(&p->pl[1], x, y)),
                     qs_u2s(qs_plane_at(&p->pl[2], x, y)));
}

/* Pixels [x0, x1) of row y exactly (a short tail, or a piece the rule kept refusing). */
static void exact_piece(const slerp_st *p, int32_t y, int32_t x0, int32_t x1)
{
    qs_span piece;
    piece.y = y, piece.x0 = x0, piece.x1 = x1;
    exact_span(p, &piece);
}

static void exact_walk(void *user, const qs_span *s)
{
    exact_span(user, s);
}

static void slerp_span(void *user, const qs_span *s)
{
    const slerp_st *p = user;
    qs_slerp_end ends[2]; /* the piece's start and end; swapped by index (no struct copies) */
    unsigned ia = 0;
    int32_t x = s->x0;
    bool have_a = false; /* ends[ia] holds pixel x */
    while (x < s->x1) {
        const int32_t left = s->x1 - x;
        if (left <= QS_SLERP_SHORT_PX) { /* short span or tail: exact per pixel */
            exact_piece(p, s->y, x, s->x1);
            return;
        }
        if (!have_a) end_at(p, x, s->y, &ends[ia]);
        int32_t n = left < p->restart ? left : p->restart;
        const qs_slerp_end *a = &ends[ia];
        qs_slerp_end *b = &ends[ia ^ 1u];
        uint32_t steps, phi = 0;
        bool exact = false;
        for (;;) { /* halve until accepted; at most log2(restart) times, then exact pixels */
            int32_t e = n < left ? x + n : s->x1 - 1; /* the next piece's first pixel, or the last */
            steps = (uint32_t)(e - x);                /* >= 1: left > QS_SLERP_SHORT_PX */
            end_at(p, e, s->y, b);
            if (steps == 1) break; /* no interior pixel: linear start, no angle needed */
            phi = qs_slerp_angle(a, b);
            if (qs_slerp_piece_ok(a, b, phi, steps, p->emax_q20)) break;
            n = (n + 1) / 2;
            if (n <= QS_SLERP_SHORT_PX) { /* as cheap per pixel as one more try: exact */
                exact = true;
                break;
            }
        }
        if (exact) {
            exact_piece(p, s->y, x, x + n);
            x += n;
            have_a = false;
            continue;
        }
        slerp_run run;
        run.mat = p->mat;
        run.terms = p->spec ? qs_light_terms : slerp_terms_diffuse;
        qs_slerp_start(a, b, phi, steps, &run.k, &run.l, &run.h);
        for (int k = 0; k < 3; k++) run.c[k] = qs_plane_at(&p->col[k], x, s->y), run.dc[k] = p->col[k].dx;
        qs_span piece;
        piece.y = s->y, piece.x0 = x, piece.x1 = x + n;
        qs_span_emit(p->job, &piece, &run, slerp_colour, slerp_advance);
        x += n;
        ia ^= 1u;
        have_a = true; /* b was at x + n, unless this was the last piece (the loop ends then) */
    }
}

void qs_shade_phong_slerp(const qs_tri_job *job, const qs_tri_in *in)
{
    /* faceted: both ends of every piece are the one normal (phi = 0: the linear start with a
     * zero step, the dots phong's exactly), the exact pixels phong's: phong's terms everywhere */
    int32_t diff;
    int64_t spec;
    if (qs_phong_const_terms(job, in, &diff, &spec)) {
        qs_phong_lit_const(job, in->rgb_q16, diff, spec);
        return;
    }
    slerp_st p;
    p.job = job;
    p.light = in->light;
    p.mat = in->mat;
    uint32_t r = job->opts->slerp_restart_px ? job->opts->slerp_restart_px : QS_SLERP_RESTART_DEFAULT;
    p.restart = (int32_t)(r > QS_SLERP_RESTART_MAX ? QS_SLERP_RESTART_MAX : r);
    p.emax_q20 = qs_slerp_emax_q20(in->mat);
    p.spec = qs_job_spec(job, in->mat);
    qs_phong_planes(p.pl, p.col, &job->basis, in->n_q29, in->rgb_q16, 0);
    /* Cost rule (not accuracy: the piece rule keeps the bound): where the normal turns so fast
     * per px (w ~ |dN/dx| / |N|, from the planes and the vertex normals) that w^2 > E_max, short
     * pieces already fail the model bound (E ~ phi |rho - 1| / 4 with phi, rho - 1 ~ n w) and
     * would be refused and halved down to exact pixels; shade the triangle with the exact
     * kernel at once. Threshold measured (docs/phong/slerp.md: the Wuson mesh 1152 -> 1056
     * instr/px, spheres unchanged). One division per triangle. */
    uint64_t g = 0, nmax = 0;
    for (int k = 0; k < 3; k++) {
        int32_t dx = qs_u2s(p.pl[k].dx);
        uint64_t ad = dx < 0 ? 0u - (uint64_t)(int64_t)dx : (uint64_t)dx;
        g = ad > g ? ad : g;
        for (int v = 0; v < 3; v++) {
            uint64_t an = in->n_q29[v][k] < 0 ? 0u - (uint64_t)(int64_t)in->n_q29[v][k] : (uint64_t)in->n_q29[v][k];
            nmax = an > nmax ? an : nmax;
        }
    }
    /* w in Q20 rad/px ~ g / nmax (g < 2^32: g 2^20 < 2^52); exact when 4 w^2 > emax */
    uint64_t w20 = nmax ? (g << 20) / nmax : 0;
    if (w20 > ((uint64_t)1 << 22) || ((w20 * w20) >> 20) > p.emax_q20) {
        qs_raster_walk(job->t, exact_walk, &p);
        return;
    }
    qs_raster_walk(job->t, slerp_span, &p);
}
#endif
