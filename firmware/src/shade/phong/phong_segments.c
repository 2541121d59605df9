/* SPDX-License-Identifier: MIT */
/* phong-segments (P2): exact Phong at the ends of 2^k px segments of each span,
 * linear in between (phong_segments.h: segment layout, interpolation bound, the rule).
 *
 * k: opts->segments_log2 1..5 fixed (above 5: 5), 0 = the rule per span (qs_seg_rule_k,
 * 0..5). Samples go through the same arithmetic as phong (normalize, N.L, N.H,
 * qs_light_terms with mat->spec, qs_light_combine), so a sample pixel is bit-identical to
 * phong's, and k = 0 is phong. The span loop is qs_span_emit's with a run of three biased
 * Q16.16 values and their steps; the next sample is lit when a segment ends (once per 2^k
 * px, out of line, so the hot loop stays three adds and a count). */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "phong_base.h"
#if QS_CFG_METHOD_PHONG_SEGMENTS
#include "phong_segments.h"
#if QS_NEED_PEAK
#include "../kernel/peak.h"
#endif

/* floor(2^24 / m), m = 1..32: the step of a last segment of m < 2^k steps */
static const uint32_t seg_rcp24[33] = {
    0u,        16777216u, 8388608u, 5592405u, 4194304u, 3355443u, 2796202u, 2396745u, 2097152u,
    1864135u,  1677721u,  1525201u, 1398101u, 1290555u, 1198372u, 1118481u, 1048576u, 986895u,
    932067u,   883011u,   838860u,  798915u,  762600u,  729444u,  699050u,  671088u,  645277u,
    621378u,   599186u,   578524u,  559240u,  541200u,  524288u};

struct seg_smp;
/* The lighting of one sample (seg_light, or seg_light_diffuse for ks = 0: qs_job_spec) */
typedef void (*seg_light_fn)(const struct seg_smp *s, int32_t j, uint32_t v[3], qs_seg_end *e);

typedef struct {
    const qs_tri_job *job;
    const qs_light *light;
    const qs_material *mat;
    qs_plane pl[3];  /* normal components, Q2.29 modulo 2^32 */
    qs_plane col[3]; /* base colour per channel, Q16.16 */
    uint32_t k_fixed; /* 1..5, or 0: the rule */
    qs_seg_rule rule;
    seg_light_fn light_at; /* chosen once per triangle */
} seg_st;

/* The sampler of one span: its address escapes into seg_next (out of line), the hot run's
 * does not (a local the pixel stores cannot alias stays in registers). */
typedef struct seg_smp {
    const seg_st *st;
    uint32_t n0[3], dn[3], c0[3], dc[3]; /* normal and base colour at x0, per px steps */
    int32_t pos, last;                   /* current sample (px from x0), last pixel */
    uint32_t k, m;                       /* segment log2; steps of the current segment */
    uint32_t v[3], vend[3], vlast[3];    /* biased Q16.16 at pos, at pos + m, at last */
    uint32_t dv[3];                      /* step of the current segment (modulo 2^32) */
} seg_smp;

typedef struct {
    uint32_t v0, v1, v2, d0, d1, d2;
    uint32_t left; /* px to the next sample; wraps harmlessly after the last one */
    seg_smp *smp;
} seg_run;

/* Exact lighting of pixel j of the span (phong's arithmetic), biased Q16.16 before the clamp
 * into v (min(v, bias + 255 << 16) >> 8 = phong's biased Q8.8 channel); e (if not NULL) gets
 * the rule's end data. spec false (ks = 0): N.H and the power skipped, nh and the term 0 (the
 * term is 0 there; the rule reads nh only with a ks factor). */
QS_INLINE void seg_light_with(const seg_smp *s, int32_t j, uint32_t v[3], qs_seg_end *e, bool spec)
{
    const seg_st *p = s->st;
    const uint32_t uj = (uint32_t)j;
    qs_seg_end tmp;
    qs_seg_end *o = e ? e : &tmp;
    int32_t diff;
    o->ok = qs_vec3_normalize_q30(qs_u2s(s->n0[0] + uj * s->dn[0]), qs_u2s(s->n0[1] + uj * s->dn[1]),
                                  qs_u2s(s->n0[2] + uj * s->dn[2]), &o->u) == QS_OK;
    o->nl = o->ok ? qs_vec3_dot_q30(&o->u, &p->light->l) : 0;
    if (spec) {
        o->nh = o->ok ? qs_vec3_dot_q30(&o->u, &p->light->h) : 0;
        qs_light_terms(p->mat, o->nl, o->nh, &diff, &o->spec_q24);
    } else {
        o->nh = 0, o->spec_q24 = 0;
        diff = qs_light_diffuse(p->mat, o->nl);
    }
    /* qs_light_combine's sum without its clamp (the run clamps per pixel: interpolating the
     * clamped ends would cut the corner where a channel saturates between two samples):
     * C (<= 2^24) * diff (<= 2^25) < 2^49 -> Q16 <= 510 << 16; 255 * spec < 2^33 -> <= 255 << 16 */
    const int64_t sp = (255 * (int64_t)o->spec_q24 + (1 << 7)) >> 8;
    for (int k = 0; k < 3; k++) {
        uint32_t c = s->c0[k] + uj * s->dc[k];
        int64_t val = (((int64_t)c * diff + ((int64_t)1 << 23)) >> 24) + sp; /* [0, 765 << 16] */
        v[k] = (uint32_t)val + QS_PLANE_BIAS_Q16;                              /* < 2^26 */
    }
}
static void seg_light(const seg_smp *s, int32_t j, uint32_t v[3], qs_seg_end *e) { seg_light_with(s, j, v, e, true); }
static void seg_light_diffuse(const seg_smp *s, int32_t j, uint32_t v[3], qs_seg_end *e)
{
    seg_light_with(s, j, v, e, false);
}

/* (b - a) / m truncated toward zero, modulo 2^32; a, b biased unclamped Q16.16 (< 2^26),
 * m = 1..32, k = log2 of the full segment. |b - a| < 2^26: the 64-bit product < 2^50. */
static uint32_t seg_step(uint32_t a, uint32_t b, uint32_t m, uint32_t k)
{
    uint32_t d = b >= a ? b - a : a - b, q;
    if (m == (1u << k)) q = d >> k;
    else if ((m & (m - 1u)) == 0u) q = d >> __builtin_ctz(m);
    else q = (uint32_t)(((uint64_t)d * seg_rcp24[m]) >> 24);
    return b >= a ? q : 0u - q;
}

/* Arrived at sample pos + m: it becomes the current one; light the next segment's end. */
static void seg_next(seg_smp *s)
{
    s->pos += (int32_t)s->m;
    for (int c = 0; c < 3; c++) s->v[c] = s->vend[c];
    int32_t rest = s->last - s->pos;
    if (rest <= 0) {
        s->m = 0; /* the last pixel: the run's count wraps, no further call */
        return;
    }
    s->m = (uint32_t)rest < (1u << s->k) ? (uint32_t)rest : 1u << s->k;
    if (s->pos + (int32_t)s->m == s->last)
        for (int c = 0; c < 3; c++) s->vend[c] = s->vlast[c];
    else
        s->st->light_at(s, s->pos + (int32_t)s->m, s->vend, 0);
    for (int c = 0; c < 3; c++) s->dv[c] = seg_step(s->v[c], s->vend[c], s->m, s->k);
}

QS_INLINE void seg_load(seg_run *u)
{
    const seg_smp *s = u->smp;
    u->v0 = s->v[0], u->v1 = s->v[1], u->v2 = s->v[2];
    u->d0 = s->dv[0], u->d1 = s->dv[1], u->d2 = s->dv[2];
    u->left = s->m;
}
QS_INLINE void seg_colour(void *run, uint32_t c[3])
{
    const seg_run *u = run;
    /* clamp to 255 (phong's clamp, per pixel); the values never go below the bias */
    const uint32_t top = QS_PLANE_BIAS_Q16 + (255u << 16);
    c[0] = (u->v0 < top ? u->v0 : top) >> 8, c[1] = (u->v1 < top ? u->v1 : top) >> 8;
    c[2] = (u->v2 < top ? u->v2 : top) >> 8;
}
QS_INLINE void seg_advance(void *run)
{
    seg_run *u = run;
    u->v0 += u->d0, u->v1 += u->d1, u->v2 += u->d2;
    if (--u->left == 0u) {
        seg_next(u->smp);
        seg_load(u);
    }
}

/* ---- the rule ------------------------------------------------------------------------------ */

/* The estimate's parts for one span: curvature term per 4^k and kink term per 2^k, in 1/256
 * of an 8-bit step scaled by 2^33 resp. 2^32 (see seg_est_at). */
typedef struct { uint64_t curv, kink; bool bad; } seg_est;

static seg_est seg_estimate(const qs_seg_rule *r, const qs_light *light, const qs_material *mat,
                            const qs_seg_end *a, const qs_seg_end *b, uint64_t theta2_q30)
{
    seg_est e = {0, 0, false};
    if (!a->ok || !b->ok || theta2_q30 == UINT64_MAX) {
        e.bad = true; /* a zero normal on the span: every pixel exact */
        return e;
    }
    /* largest specular term over the span: the ends, and the interior peak of N.H */
    int32_t f = a->spec_q24 > b->spec_q24 ? a->spec_q24 : b->spec_q24;
#if QS_NEED_PEAK
    uint32_t tq;
    int32_t cp;
    /* ks = 0: every specular term is 0, f stays 0 without the search */
    if (mat->ks != 0 && qs_peak_edge(&a->u, &b->u, &light->h, &tq, &cp)) {
        int32_t d, sp;
        qs_light_terms(mat, 0, cp, &d, &sp);
        f = sp > f ? sp : f;
    }
#else
    (void)light, (void)mat;
    f = (int32_t)(r->ks_q16 << 8); /* without the peak search: assume the highlight is there */
#endif
    /* Ws = min(5/4 ks, f (1 + 2 ln(1/f))), Q24; ln(1/f) <= ln2 (clz(f) - 7), 2 ln 2 <= 89/64 */
    uint64_t ws = 0;
    if (f > 0) {
        uint32_t lg = (uint32_t)__builtin_clz((uint32_t)f) - 7u; /* f <= 2^24 */
        ws = ((uint64_t)(uint32_t)f * (64u + 89u * lg)) >> 6;    /* < 2^24 * 2823 / 64 */
        uint64_t cap = ((uint64_t)r->ks_q16 << 8) * 5u / 4u;
        ws = ws < cap ? ws : cap;
    }
    /* A in 8-bit steps Q8: kd Cmax + 255 n Ws; n255 * ws < 2^18 * 2^24.4 */
    uint64_t A = r->kdc_q8 + ((r->n255 * ws) >> 16); /* < 2^27 */
    /* curvature: S^2 theta^2 A / 8 = 4^k theta2 A / 2^33; theta2 <= 2^32 (capped), A < 2^27 */
    e.curv = theta2_q30 * A;
    /* kinks: S theta W / 4 = 2^k theta W / 4, theta in Q30 (<= 2^31) */
    uint64_t w = 0;
    if ((a->nl > 0) != (b->nl > 0)) w += r->kdc_q8;
    if (r->n == 1u && (a->nh > 0) != (b->nh > 0)) w += (r->ks_q16 * 255u) >> 8;
    if (w) e.kink = w * qs_isqrt64(theta2_q30 << 30); /* theta2 << 30 <= 2^62; < 2^17 * 2^31 */
    return e;
}

static uint32_t seg_est_at(const seg_est *e, uint32_t k)
{
    if (e->bad) return k == 0u ? 0u : UINT32_MAX;
    /* curv < 2^59: >> (33 - 2k) with k <= 5 stays < 2^36; kink << k < 2^53 */
    uint64_t v = (e->curv >> (33u - 2u * k)) + ((e->kink << k) >> 32);
    return v > UINT32_MAX ? UINT32_MAX : (uint32_t)v;
}

uint32_t qs_seg_estimate_q8(const qs_seg_rule *r, const qs_light *light, const qs_material *mat,
                            const qs_seg_end *a, const qs_seg_end *b, uint64_t theta2_q30, uint32_t k)
{
    seg_est e = seg_estimate(r, light, mat, a, b, theta2_q30);
    return seg_est_at(&e, k > QS_SEG_K_MAX ? QS_SEG_K_MAX : k);
}

uint64_t qs_seg_theta2_q30(const int32_t na[3], const int32_t dn[3], int32_t len_px)
{
    /* in units of 2^16 of the normal's scale: |na|, |dn| < 2^15 * sqrt 3 per component */
    int64_t n16[3], d16[3], A = 0, B = 0, C = 0;
    for (int k = 0; k < 3; k++) {
        /* n16 floored, d16 rounded away from 0 (|dn| never underestimated) */
        n16[k] = na[k] >> 16;
        d16[k] = dn[k] == 0 ? 0 : dn[k] > 0 ? (dn[k] >> 16) + 1 : -((-(int64_t)dn[k] >> 16) + 1);
        A += n16[k] * n16[k], B += n16[k] * d16[k], C += d16[k] * d16[k]; /* each < 3 * 2^30 */
    }
    const int64_t steps = len_px > 1 ? len_px - 1 : 0;
    if (C == 0) return 0; /* the normal does not move */
    /* Q(L - 1) = A + 2 B steps + C steps^2 (both ends inside: |.| of the terms < 2^36) */
    int64_t q = A + 2 * (B * steps) + (C * steps) * steps;
    int64_t qmin = A < q ? A : q;
    if (B < 0 && -B < C * steps) { /* the parabola's vertex inside the span: A - B^2 / C */
        uint64_t b2 = (uint64_t)(-B) * (uint64_t)(-B); /* < 9 * 2^60 */
        int64_t v = A - (int64_t)(b2 / (uint64_t)C);
        qmin = v < qmin ? v : qmin;
    }
    qmin -= 2; /* the cuts to 2^16 units */
    if (qmin <= 0) return UINT64_MAX; /* |N| near 0 on the span: no bound */
    /* |N x dN| / |N|^2 <= |dN| / |N|: theta^2 <= C / Qmin, Q30, capped at 2^32 (4 rad^2) */
    uint64_t t2 = ((uint64_t)C << 30) / (uint64_t)qmin; /* C < 2^32: << 30 < 2^62 */
    return t2 > ((uint64_t)1 << 32) ? ((uint64_t)1 << 32) : t2;
}

uint32_t qs_seg_rule_k(const qs_seg_rule *r, const qs_light *light, const qs_material *mat,
                       const qs_seg_end *a, const qs_seg_end *b, uint64_t theta2_q30)
{
    seg_est e = seg_estimate(r, light, mat, a, b, theta2_q30);
    uint32_t k = QS_SEG_K_MAX;
    while (k > 0u && seg_est_at(&e, k) > QS_CFG_SHADE_SEGMENTS_TOL_Q8) k--;
    return k;
}
/* ---- the method -------------------------------------------------------------------------- */

static void seg_span(void *user, const qs_span *sp)
{
    const seg_st *p = user;
    seg_smp s;
    s.st = p;
    for (int c = 0; c < 3; c++) {
        s.n0[c] = qs_plane_at(&p->pl[c], sp->x0, sp->y), s.dn[c] = p->pl[c].dx;
        s.c0[c] = qs_plane_at(&p->col[c], sp->x0, sp->y), s.dc[c] = p->col[c].dx;
    }
    s.pos = 0;
    s.last = sp->x1 - sp->x0 - 1;
    qs_seg_end ea, eb;
    p->light_at(&s, 0, s.vend, &ea); /* seg_next moves vend to v */
    if (s.last > 0) p->light_at(&s, s.last, s.vlast, &eb);
    s.k = p->k_fixed;
    if (s.k == 0u && s.last >= 2) {
        /* the span's normal and its step: exact int32 with two pixels inside (< 2^31) */
        int32_t na[3] = {qs_u2s(s.n0[0]), qs_u2s(s.n0[1]), qs_u2s(s.n0[2])};
        int32_t dn[3] = {qs_u2s(s.dn[0]), qs_u2s(s.dn[1]), qs_u2s(s.dn[2])};
        s.k = qs_seg_rule_k(&p->rule, p->light, p->mat, &ea, &eb, qs_seg_theta2_q30(na, dn, s.last + 1));
    }
    s.m = 0;
    seg_next(&s);
    seg_run run;
    run.smp = &s;
    seg_load(&run);
    qs_span_emit(p->job, sp, &run, seg_colour, seg_advance);
}

void qs_shade_phong_segments(const qs_tri_job *job, const qs_tri_in *in)
{
    /* faceted and one colour: every sample is phong's one pixel (seg_light is phong's
     * arithmetic), so every segment is constant, and its clamp min(v, bias + 255 << 16) >> 8 is
     * phong's channel for a sum >= 0. With several colours the interpolation between samples
     * is not the per-pixel sum: no shortcut then. */
    int32_t diff;
    int64_t spec;
    if (qs_rgb3_equal(in->rgb_q16) && qs_phong_const_terms(job, in, &diff, &spec) && diff >= 0 && spec >= 0) {
        qs_phong_lit_const(job, in->rgb_q16, diff, spec);
        return;
    }
    seg_st p;
    p.job = job;
    p.light = in->light;
    p.mat = in->mat;
    uint32_t cmax = 0;
    qs_phong_planes(p.pl, p.col, &job->basis, in->n_q29, in->rgb_q16, 0);
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) cmax = in->rgb_q16[i][k] > cmax ? in->rgb_q16[i][k] : cmax;
    uint32_t k = job->opts->segments_log2;
    p.k_fixed = k > QS_SEG_K_MAX ? QS_SEG_K_MAX : k;
    /* kd (<= 2^16) * Cmax (<= 255 << 16) < 2^40 -> 8-bit steps Q8 (<= 2^16) */
    p.rule.kdc_q8 = (uint32_t)(((uint64_t)(uint32_t)in->mat->kd * cmax) >> 24);
    p.rule.n255 = 255u * in->mat->n;
    p.rule.ks_q16 = (uint32_t)in->mat->ks;
    p.rule.n = in->mat->n;
    p.light_at = qs_job_spec(job, in->mat) ? seg_light : seg_light_diffuse;
    qs_raster_walk(job->t, seg_span, &p);
}

#endif
