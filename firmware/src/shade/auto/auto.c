/* SPDX-License-Identifier: MIT */
/* auto: per triangle the cheapest compiled-in method whose error bound for this
 * triangle stays under the budget qs_shade_opts.max_error_q8 (docs/tradeoffs.md).
 *
 * Features (auto.h): the spread of the unit vertex normals s = 1 - min u_i.u_j, the largest
 * specular factor over the triangle p = peak^n (peak.h: 1 when H lies in the normals' cone,
 * else the largest of the vertices and the edge maxima t*), n s, and the triangle's extent.
 * The bound of a method is the sum of three parts, each an upper bound of its own error
 * source, in Q8 of an 8-bit step (lighting is linear in kd C and ks, and the final clamp is
 * 1-Lipschitz, so the parts add):
 *   diffuse   D[method][size][sig] * kd * max(C) / 255   (measured with kd = 1, C = 255)
 *   specular  S[method][size][z][p] * ks                (measured with ks = 1)
 *             + the bound of mat->spec's approximation when it is not the exact power
 *   product   max|dC| max|dF| / 3 for the methods that interpolate lit colours (per-vertex
 *             base colours C times the diffuse factor F: sum_{i<j} b_i b_j (C_i - C_j)(F_i -
 *             F_j) with sum_{i<j} b_i b_j <= 1/3); 0 for the Phong family (C per pixel)
 *   clamp     the same methods: the largest overshoot above 255 of an unclamped vertex
 *             colour (interpolated clamped values against clamped interpolated ones)
 * D and S are generated into auto_table.h by `make auto-table` (qshade-trade autotable):
 * measured maxima over random triangles per bin of |method - double reference| - 1/2 (the
 * output rounding, which the combined render adds once), made monotone over the bins; a bin
 * never measured is QS_AUTO_UNKNOWN and never chosen. The costs (instructions per triangle
 * and per pixel, callgrind) come from the same generator. A method is accepted when bound +
 * QS_AUTO_MARGIN_Q8 <= budget; then the integer error of every pixel is <= the budget
 * (bound + 1/2 rounding < budget + 1/2).
 * Two derived candidates: gouraud-incr of the diffuse-only vertex colours (bound: D + product
 * + the whole dropped specular term p ks 255: what `ks = 0` and dark regions need) and flat
 * (the mean of the lit vertex colours; bound: the largest distance of a vertex colour from
 * the mean + gouraud-incr's bound). Not analysable (a zero normal, normals not in a
 * hemisphere): the safe method. RGB565 targets skip gouraud-evenodd and gouraud-packed565, whose RGB565
 * kernels round differently from the measured RGB888 ones (docs/gouraud-family.md).
 * The safe method (unanalysable triangles, and small ones in a batch): phong-fd when compiled
 * in, else phong. The gate: in a batch, a triangle whose area is at most qs_auto_gate_px (no
 * candidate can save the decision's measured cost against the safe method) is drawn by the
 * safe method without features or choice. qs_shade_opts.auto_methods narrows the compiled-in
 * methods for all three (candidates, safe method, gate): the decisions of a smaller build, made
 * in this one (qshade-sim profile checks a product's build so).
 * Formats: the bound sums are uint64 (each part < 2^40). Cost per triangle: the features
 * (about 3 normalizations, 3 vertex lightings, the peak search) and a pass over the table. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#if QS_CFG_METHOD_AUTO
#include "qshade/introspect.h"
#include "auto.h"
#include "auto_table.h"
#if QS_NEED_PEAK
#include "../kernel/peak.h"
#endif

#define AUTO_COS_MARGIN_Q30 (1 << 10) /* as adaptive.c: covers the peak search's rounding */

static uint8_t ilog2_u64(uint64_t v) /* floor(log2 v), v > 0: six halving steps */
{
    uint8_t r = 0;
    for (unsigned sh = 32; sh; sh >>= 1)
        if (v >> sh) v >>= sh, r = (uint8_t)(r + sh);
    return r;
}

static uint8_t clamp_bin(int v, int hi)
{
    return (uint8_t)(v < 0 ? 0 : v > hi ? hi : v);
}

uint8_t qs_auto_sig_bin(uint32_t spread_q30)
{
    return spread_q30 ? clamp_bin((int)ilog2_u64(spread_q30) - 15, QS_AUTO_SIG_BINS - 1) : 0;
}

uint8_t qs_auto_z_bin(uint32_t spread_q30, uint32_t n)
{
    uint64_t z = (uint64_t)spread_q30 * n; /* < 2^31 * 1001 < 2^41 */
    return z ? clamp_bin((int)ilog2_u64(z) - 24, QS_AUTO_Z_BINS - 1) : 0;
}

uint8_t qs_auto_p_bin(uint32_t peak_q30)
{
    /* floor(log2) of the Q1.30 value: < 18 | 18..20 | 21..23 | 24..26 | 27..28 | >= 29 */
    if (peak_q30 < (1u << 18)) return 0;
    int e = (int)ilog2_u64(peak_q30);
    return e >= 29 ? QS_AUTO_P_BINS - 1 : clamp_bin((e - 18) / 3 + 1, QS_AUTO_P_BINS - 2);
}

uint8_t qs_auto_size_bin(uint32_t extent_px)
{
    return extent_px <= QS_AUTO_SIZE_EDGE0_PX ? 0 : extent_px <= QS_AUTO_SIZE_EDGE1_PX ? 1 : 2;
}

/* An upper bound of N.H / |N| over the triangle without the peak search (Q1.30). The
 * normalized interpolated normals lie in the spherical triangle of the unit normals u, so in
 * the cap of radius rho_i around any vertex u_i (convex for rho_i < 90 deg, which the caller
 * ensures: every u_i . u_j > 0); there N.H <= cos(max(0, theta_i - rho_i)) =
 * c_h c_r + sqrt((1 - c_h^2)(1 - c_r^2)) for theta_i > rho_i, with c_h = u_i . h = cos theta_i
 * and c_r = cos rho_i = min(u_i . u_j). Taken at the vertex nearest h; the inputs moved by
 * 2^-24 toward a larger bound (more than the dot products' rounding), each rounding upward.
 * 2^30 when h may lie in the cap. nh[i] = u_i . h, uu[i] = u_i . u_(i+1). */
static int32_t cap_bound_q30(const int32_t nh[3], const int32_t uu[3])
{
    int i = 0;
    if (nh[1] > nh[i]) i = 1;
    if (nh[2] > nh[i]) i = 2;
    const int64_t one = QS_Q30_ONE, d = 1 << 6;
    const int64_t ch = (int64_t)nh[i] + d, cr = (uu[i] < uu[(i + 2) % 3] ? uu[i] : uu[(i + 2) % 3]) - d;
    if (ch >= cr) return QS_Q30_ONE; /* theta <= rho */
    /* here -1 - d <= ch < cr <= 1: 1 - c^2 in Q30 rounded up, each in [0, 2^30] (clamped) */
    const int64_t a = (one * one - ch * ch + one - 1) >> 30, b = (one * one - cr * cr + one - 1) >> 30;
    const uint64_t sq = qs_isqrt64((uint64_t)(a > 0 ? a : 0) * (uint64_t)(b > 0 ? b : 0)) + 1u; /* <= 2^30 + 1 */
    const int64_t v = ((ch * cr) >> 30) + 1 + (int64_t)sq;
    return v > one ? QS_Q30_ONE : (int32_t)v;
}

void qs_auto_features(const qs_light *light, const qs_material *mat, const qs_pt_q4 p[3],
                      const int32_t n_q29[3][3], qs_auto_feat *f)
{
    f->ok = false;
    f->sig = f->z = f->p = f->size = 0;
    f->spread_q30 = 0, f->peak_q30 = 0, f->area_px = 0;
    for (int i = 0; i < 3; i++) f->diff_q24[i] = f->spec_q24[i] = 0;
    if (!light || !mat || !p || !n_q29) return;
    /* |2 area| in 1/256 px^2 < 2^50 for |coordinates| <= 2^19 (28.4): area in px below 2^41,
     * capped at QS_AUTO_AREA_CAP_PX - a constant, not the clip, so that the choice is the same
     * in every band */
    int64_t det = qs_edge_q8(&p[0], &p[1], &p[2]);
    uint64_t area = (uint64_t)(det < 0 ? -det : det) >> 9;
    f->area_px = (uint32_t)(area < QS_AUTO_AREA_CAP_PX ? area : QS_AUTO_AREA_CAP_PX);
    int32_t ext = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int32_t dx = p[i].x_q4 - p[j].x_q4, dy = p[i].y_q4 - p[j].y_q4; /* |.| < 2^20 */
            if (dx > ext) ext = dx;
            if (dy > ext) ext = dy;
        }
    f->size = qs_auto_size_bin((uint32_t)(ext + 15) >> 4);
    qs_vec3_q30 u[3];
    for (int i = 0; i < 3; i++)
        if (qs_vec3_normalize_q30(n_q29[i][0], n_q29[i][1], n_q29[i][2], &u[i]) != QS_OK) return;
    int32_t cmin = QS_Q30_ONE, uu[3], nh[3]; /* uu[i] = u_i . u_(i+1), nh[i] = u_i . h */
    for (int i = 0; i < 3; i++) {
        uu[i] = qs_vec3_dot_q30(&u[i], &u[(i + 1) % 3]);
        if (uu[i] < cmin) cmin = uu[i];
        nh[i] = qs_vec3_dot_q30(&u[i], &light->h);
        const q1_30_t nl = qs_vec3_dot_q30(&u[i], &light->l);
        if (mat->ks == 0) f->diff_q24[i] = qs_light_diffuse(mat, nl); /* the term stays 0 (light.h) */
        else qs_light_terms(mat, nl, nh[i], &f->diff_q24[i], &f->spec_q24[i]);
    }
    int64_t s = (int64_t)QS_Q30_ONE - cmin; /* in [0, 2^31] */
    if (s < 0) s = 0;
    f->spread_q30 = (uint32_t)s;
    if (mat->ks != 0) {
        /* the cap bound first: when even it puts the power in the lowest bin, that is the bin */
        int64_t cb = (cmin > 0 ? (int64_t)cap_bound_q30(nh, uu) : (int64_t)QS_Q30_ONE) + AUTO_COS_MARGIN_Q30;
        if (cb > QS_Q30_ONE) cb = QS_Q30_ONE;
        f->peak_q30 = cb > 0 ? (uint32_t)qs_powi_q30((q1_30_t)cb, mat->n) : 0u;
#if QS_NEED_PEAK
        if (qs_auto_p_bin(f->peak_q30) != 0) {
            bool pointed;
            int64_t c = (int64_t)qs_peak_triangle(u, &light->h, &pointed) + AUTO_COS_MARGIN_Q30;
            if (!pointed) return; /* the interpolated normal may pass through zero: phong */
            if (c > QS_Q30_ONE) c = QS_Q30_ONE;
            f->peak_q30 = c > 0 ? (uint32_t)qs_powi_q30((q1_30_t)c, mat->n) : 0u;
        }
#else
        if (cmin <= 0) f->peak_q30 = (uint32_t)QS_Q30_ONE; /* no peak search compiled in: the worst */
#endif
    }
    f->sig = qs_auto_sig_bin(f->spread_q30);
    f->z = qs_auto_z_bin(f->spread_q30, mat->n);
    f->p = qs_auto_p_bin(f->peak_q30);
    f->ok = true;
}

/* x * q16 / 65536 for x < 2^40, q16 <= 65536 */
static uint64_t scale_q16(uint64_t x, uint32_t q16)
{
    return (x * q16 + 32768u) >> 16;
}

/* The measured part of candidate row k (diffuse + specular, Q8) or UINT64_MAX if unknown. */
static uint64_t table_bound(unsigned k, const qs_auto_feat *f, uint32_t kdc_q16, uint32_t ks_q16,
                            bool with_spec)
{
    uint8_t d = qs_auto_diff[k][f->size][f->sig];
    uint8_t s = qs_auto_spec[k][f->size][f->z][f->p];
    if (d == QS_AUTO_UNKNOWN || (with_spec && s == QS_AUTO_UNKNOWN)) return UINT64_MAX;
    uint64_t b = scale_q16((uint64_t)d * 16u, kdc_q16);
    if (with_spec) b += scale_q16((uint64_t)s * 16u, ks_q16);
    return b;
}

/* The methods auto decides with: the compiled-in ones, narrowed by opts->auto_methods (a
 * smaller build's set, so that its decisions can be made, and checked, in this one). */
static unsigned methods_on(const qs_shade_opts *opts)
{
    return QS_METHODS_ON & (opts && opts->auto_methods ? (unsigned)opts->auto_methods : ~0u);
}

/* The candidates auto may draw with on a format class: in on, not auto itself, and on RGB565
 * targets not the two whose RGB565 kernels round differently from the measured ones. */
static unsigned cand_mask(unsigned on, bool rgb565)
{
    unsigned m = on & ~(1u << QS_METHOD_AUTO);
    if (rgb565) m &= ~((1u << QS_METHOD_GOURAUD_EVENODD) | (1u << QS_METHOD_GOURAUD_PACKED565));
    return m;
}

static uint64_t cand_cost(const qs_auto_cand *c, int fc, uint32_t area_px)
{
    return c->t[fc] + (((uint64_t)c->a_x16[fc] * area_px) >> 4); /* < 2^32 + 2^16 2^22 */
}

/* The safe method among on: phong-fd when there (phong's pixels within 1/32 step, and phong
 * itself for the triangles it cannot bound), else phong, else the first Phong-family method
 * there, else phong (its kernel is always compiled in with auto). */
static int fallback(unsigned on)
{
    if (qs_method_in(on, QS_METHOD_PHONG_FD)) return QS_METHOD_PHONG_FD;
    if (qs_method_in(on, QS_METHOD_PHONG)) return QS_METHOD_PHONG;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (m != QS_METHOD_AUTO && qs_method_in(on & QS_METHODS_PHONG, (qs_method)m)) return m;
    return QS_METHOD_PHONG;
}

uint32_t qs_auto_gate_px(const qs_shade_opts *opts, bool rgb565)
{
    const unsigned on = methods_on(opts);
    const int fc = rgb565 ? 1 : 0, safe = fallback(on);
    const unsigned mask = cand_mask(on, rgb565);
    int64_t t_safe = -1, a_safe = 0, t_min = INT64_MAX, a_min = INT64_MAX;
    for (unsigned k = 0; k < QS_AUTO_N_CAND; k++) {
        const qs_auto_cand *c = &qs_auto_cands[k];
        if (!qs_method_in(mask, (qs_method)c->method)) continue;
        if (c->method == safe) t_safe = c->t[fc], a_safe = c->a_x16[fc];
        if (c->t[fc] < t_min) t_min = c->t[fc];
        if (c->a_x16[fc] < a_min) a_min = c->a_x16[fc];
    }
    if (t_safe < 0) return 0; /* no cost for the safe method: always decide */
    /* saving <= (t_safe - t_min) + (a_safe - a_min) area / 16 <= decide: all < 2^33 */
    const int64_t slack = (int64_t)qs_auto_decide[fc] - (t_safe - t_min);
    if (slack <= 0) return 0;
    if (a_safe <= a_min) return UINT32_MAX; /* the safe method is the cheapest per pixel too */
    const int64_t gate = slack * 16 / (a_safe - a_min);
    return gate < (int64_t)UINT32_MAX ? (uint32_t)gate : UINT32_MAX;
}

/* qs_auto_choose among the methods on */
static int choose(unsigned on, const qs_material *mat, const uint32_t rgb_q16[3][3], const qs_auto_feat *f,
                  uint32_t max_error_q8, bool rgb565, bool fd_table, uint32_t *bound_q8)
{
    uint64_t budget = max_error_q8 ? max_error_q8 : QS_AUTO_DEFAULT_Q8;
    uint32_t dummy;
    if (!bound_q8) bound_q8 = &dummy;
    *bound_q8 = UINT32_MAX;
    if (!f->ok || !mat || !rgb_q16) return fallback(on);
    const int fc = rgb565 ? 1 : 0;
    /* scales: kd max(C) / 255 and ks, both Q16 (<= 65536) */
    uint32_t cmax = 0, dc = 0;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) {
            uint32_t a = rgb_q16[i][k], b = rgb_q16[(i + 1) % 3][k];
            if (a > cmax) cmax = a;
            if ((a > b ? a - b : b - a) > dc) dc = a > b ? a - b : b - a;
        }
    uint32_t kdc_q16 = (uint32_t)(((uint64_t)(uint32_t)mat->kd * (cmax >> 8) + 127u) / 255u) >> 8;
    uint32_t ks_q16 = (uint32_t)mat->ks;
    /* product term: max|dC| (Q16.16 steps) * max|dF| (Q8.24) / 3, in Q8 steps: < 2^24 * 2^25
     * >> 32 */
    int32_t dfmax = 0;
    for (int i = 0; i < 3; i++) {
        int32_t d = f->diff_q24[i] - f->diff_q24[(i + 1) % 3];
        if (d < 0) d = -d;
        if (d > dfmax) dfmax = d;
    }
    uint64_t prod = (((uint64_t)dc * (uint32_t)dfmax) >> 32) / 3u + 1u;
    /* clamp term: interpolating clamped vertex colours instead of clamping the interpolated
     * ones differs by at most the largest overshoot (x_i - 255)^+ of an unclamped vertex value
     * (min is concave: 0 <= min(255, sum b x) - sum b min(255, x) <= sum b (x - 255)^+); Q8 */
    uint64_t over = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            /* C (Q16, <= 2^24) diff (Q24, <= 2^25) >> 24 + 255 spec >> 8: Q16, < 2^26 */
            uint64_t x = (((uint64_t)rgb_q16[i][k] * (uint32_t)f->diff_q24[i]) >> 24) +
                         (((uint64_t)255u * (uint32_t)f->spec_q24[i]) >> 8);
            if (x > (255u << 16) && ((x - (255u << 16)) >> 8) + 1u > over) over = ((x - (255u << 16)) >> 8) + 1u;
        }
    prod += over;
    /* the specular implementation's own bound (Q8 at ks = 1) */
    uint64_t spec_extra = 0;
    if (mat->spec && mat->ks) {
#if QS_CFG_SPECULAR_CHOOSE
        uint32_t sb;
        if (qs_specular_bound((qs_spec_method)mat->spec->method, mat->n, mat->spec->last + 1u, &sb) != QS_OK)
            return fallback(on);
        spec_extra = scale_q16(sb, ks_q16);
#else
        return fallback(on);
#endif
    }
    /* the dropped specular term of the diffuse-only path, Q8: peak (Q30) ks 255 */
    uint64_t dropped = (((uint64_t)f->peak_q30 * 255u * 256u) >> 30) * ks_q16 / 65536u + 1u;
    int best = -1;
    uint64_t best_cost = UINT64_MAX, best_bound = UINT64_MAX;
    /* phong-fd's measured cost is with its table (a batch); without it the exact power per pixel
     * costs more than the model says */
    const unsigned mask = cand_mask(on, rgb565) & (fd_table ? ~0u : ~(1u << QS_METHOD_PHONG_FD));
    /* gouraud-incr first: its bound also makes the diffuse-only variant's and flat's */
    uint64_t incr_bound = UINT64_MAX;
    int flat_row = -1;
    for (unsigned k = 0; k < QS_AUTO_N_CAND; k++) {
        const qs_auto_cand *c = &qs_auto_cands[k];
        if (c->method == QS_METHOD_FLAT) flat_row = (int)k;
        if (c->method != QS_METHOD_GOURAUD_INCR || !qs_method_in(mask, QS_METHOD_GOURAUD_INCR)) continue;
        const uint64_t cost = cand_cost(c, fc, f->area_px);
        uint64_t tb = table_bound(k, f, kdc_q16, ks_q16, ks_q16 != 0);
        if (tb != UINT64_MAX) {
            incr_bound = tb + prod + spec_extra;
            if (incr_bound + QS_AUTO_MARGIN_Q8 <= budget) best = QS_METHOD_GOURAUD_INCR, best_cost = cost, best_bound = incr_bound;
        }
        /* the diffuse-only variant (one instruction cheaper: preferred at equal cost): no
         * specular table part, the dropped term instead */
        uint64_t db = table_bound(k, f, kdc_q16, 0, false);
        if (db != UINT64_MAX) {
            db += prod + (ks_q16 ? dropped : 0);
            if (db + QS_AUTO_MARGIN_Q8 <= budget && cost - 1 < best_cost)
                best = QS_AUTO_DIFFUSE_ONLY, best_cost = cost - 1, best_bound = db;
        }
    }
    if (flat_row >= 0 && incr_bound != UINT64_MAX && qs_method_in(mask, QS_METHOD_FLAT)) {
        const uint64_t cost = cand_cost(&qs_auto_cands[flat_row], fc, f->area_px);
        if (cost < best_cost) {
            /* largest distance of a lit vertex colour from their mean, Q16 -> Q8 */
            uint32_t lit[3][3], dev = 0;
            for (int i = 0; i < 3; i++) qs_light_combine(rgb_q16[i], f->diff_q24[i], f->spec_q24[i], lit[i]);
            for (int k = 0; k < 3; k++) {
                uint32_t mean = (lit[0][k] + lit[1][k] + lit[2][k] + 1u) / 3u; /* < 2^26 */
                for (int i = 0; i < 3; i++) {
                    uint32_t d = lit[i][k] > mean ? lit[i][k] - mean : mean - lit[i][k];
                    if (d > dev) dev = d;
                }
            }
            uint64_t b = incr_bound + (dev >> 8) + 1u;
            if (b + QS_AUTO_MARGIN_Q8 <= budget) best = QS_METHOD_FLAT, best_cost = cost, best_bound = b;
        }
    }
    /* the others: the cost first (cheap), the bound only for a cheaper one */
    for (unsigned k = 0; k < QS_AUTO_N_CAND; k++) {
        const qs_auto_cand *c = &qs_auto_cands[k];
        const qs_method m = (qs_method)c->method;
        if (m == QS_METHOD_FLAT || m == QS_METHOD_GOURAUD_INCR || !qs_method_in(mask, m)) continue;
        const uint64_t cost = cand_cost(c, fc, f->area_px);
        if (cost >= best_cost) continue;
        const uint64_t tb = table_bound(k, f, kdc_q16, ks_q16, ks_q16 != 0);
        if (tb == UINT64_MAX) continue;
        const uint64_t b = tb + spec_extra + (qs_method_in(QS_METHODS_PHONG, m) ? 0 : prod);
        if (b + QS_AUTO_MARGIN_Q8 <= budget) best = (int)m, best_cost = cost, best_bound = b;
    }
    if (best < 0) return fallback(on);
    *bound_q8 = best_bound < UINT32_MAX ? (uint32_t)best_bound : UINT32_MAX;
    return best;
}

int qs_auto_choose(const qs_material *mat, const uint32_t rgb_q16[3][3], const qs_auto_feat *f,
                   uint32_t max_error_q8, bool rgb565, bool fd_table, uint32_t *bound_q8)
{
    return choose(QS_METHODS_ON, mat, rgb_q16, f, max_error_q8, rgb565, fd_table, bound_q8);
}

/* qs_shade_opts.auto_picks: one more triangle drawn with m (a qs_method or QS_AUTO_DIFFUSE_ONLY) */
static inline void note_pick(const qs_tri_job *job, int m)
{
    if (job->opts->auto_picks) job->opts->auto_picks[m]++;
}

void qs_shade_auto(const qs_tri_job *job, const qs_tri_in *in)
{
    const qs_raster_tri *t = job->t;
    const unsigned on = methods_on(job->opts);
    /* a small triangle in a batch: the decision would cost more than it can save */
    if (in->batch) {
        const uint64_t area_px = (uint64_t)(t->det_q8 < 0 ? -t->det_q8 : t->det_q8) >> 9; /* |det| < 2^50 */
        if (area_px <= in->batch->auto_gate_px) {
            const int m = fallback(on);
            qs_method_fn safe = qs_method_entry((qs_method)m);
            note_pick(job, safe ? m : QS_METHOD_PHONG);
            (safe ? safe : qs_shade_phong)(job, in);
            return;
        }
    }
    qs_pt_q4 p[3]; /* the input order of in->n_q29 and in->rgb_q16 */
    for (int k = 0; k < 3; k++) p[t->order[k]].x_q4 = t->v[k].x_q4, p[t->order[k]].y_q4 = t->v[k].y_q4;
    qs_auto_feat f;
    qs_auto_features(in->light, in->mat, p, in->n_q29, &f);
    qs_format fmt = job->fb->format;
#if QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES
    const bool fd_table = in->batch && in->batch->fd_spec_on;
#else
    const bool fd_table = false;
#endif
    int m = choose(on, in->mat, in->rgb_q16, &f, job->opts->max_error_q8, fmt != QS_FMT_RGB888, fd_table, 0);
    uint32_t lit[3][3];
    const qs_tri_in lit_in = {0, 0, 0, (const uint32_t(*)[3])lit, 0}; /* lit colours, no normals */
    if (m == QS_AUTO_DIFFUSE_ONLY) {
        note_pick(job, m);
        for (int i = 0; i < 3; i++) qs_light_combine(in->rgb_q16[i], f.diff_q24[i], 0, lit[i]);
        qs_shade_gouraud_incr(job, &lit_in);
        return;
    }
    qs_method_fn entry = qs_method_entry((qs_method)m);
    /* phong where nothing else is safe (an unanalysed triangle always chose a normals method) */
    if (!entry || m == QS_METHOD_AUTO || (!f.ok && !qs_method_needs_normals((qs_method)m)))
        m = QS_METHOD_PHONG, entry = qs_shade_phong;
    note_pick(job, m);
    if (qs_method_needs_normals((qs_method)m)) {
        entry(job, in);
        return;
    }
    for (int i = 0; i < 3; i++) qs_light_combine(in->rgb_q16[i], f.diff_q24[i], f.spec_q24[i], lit[i]);
    entry(job, &lit_in);
}
#endif
