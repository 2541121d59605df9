/* SPDX-License-Identifier: MIT */
/* gouraud-highlight (method G4): Gouraud shading that keeps the highlights on edges.
 *
 * Plan (qs_hl_plan_make): light the vertices exactly; on each edge find t*, the peak of the
 * specular cosine (peak.h), rounded to 1/4096 of the edge from its canonical end; where the
 * exact lighting there beats Gouraud's interpolated value by more than the threshold
 * (QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16, default 1/255), that point becomes a vertex with its
 * exact lighting. 1, 2 or 3 split edges cut the triangle into 2, 3 or 4 leaves:
 *   1: (i, P, o), (P, j, o)              P on edge i-j, o the opposite vertex
 *   2: (s, P, Q) and the quad (P, j, o, Q) cut along its shorter diagonal (s shared vertex)
 *   3: three corners (k, P_k, P_k-1) and the middle (P0, P1, P2)
 *
 * Coverage is never taken from the leaves. The triangle is walked once by the rasterizer
 * (exactly the plain pixel set, watertight with every neighbour: a split point cannot open a
 * T-junction crack because no edge is ever rasterized through it), and each span is cut at
 * the inner lines (a decision tree of at most three lines, one division per line and span)
 * into pieces shaded by their leaf's planes. A pixel centre exactly on an inner line goes to
 * one side by the sign rule (F > 0), so every pixel is written once.
 *
 * Leaf planes are the triangle's own planes (qs_plane_setup on the same 28.4 triangle, so
 * banding, clipping and the plane error bound are those of gouraud-incr) with virtual vertex
 * values v_k + lambda_k: the leaf's plane is the linear function through its three points,
 * i.e. the Gouraud plane plus sum_k lambda_k b_k (b the barycentrics), and lambda solves
 * sum_k lambda_k b_k(w) = delta(w) at the leaf's points w (delta = exact - interpolated at a
 * split point, 0 at a vertex): a 3x3 system with Q12 weights, by Cramer's rule in int64.
 * Neighbouring leaves agree on their common line (both planes pass through its two points),
 * and both triangles of a shared edge split it at the same point with the same value, so the
 * shading stays continuous (C0) across inner lines and across triangles.
 *
 * Bounds. Split points at t in [1/32, 31/32]: a single split gives |lambda| = |delta| / t or
 * / (1 - t) <= 2^24 * 32 = 2^29; every leaf is checked for |lambda| < 2^29 (then the virtual
 * values differ by < 2^30 + 2^25 < 2^31, qs_plane_setup's bound) and a non-degenerate system,
 * and otherwise the weakest split is dropped and the plan rebuilt. Positions are taken
 * relative to the top vertex in 2^-16 px (28.4 * 4096): within QS_HL_EXTENT_Q4 they stay
 * below 2^28, line values below 2^59 (int64). Larger triangles are not split. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../method.h"
#include "../needs.h"
#include "gouraud_incr.h"
#if QS_NEED_PEAK
#include "highlight.h"
#include "../kernel/peak.h"

/* ---- the plan ----------------------------------------------------------------------------- */

static bool pt_before(const qs_pt_q4 *a, const qs_pt_q4 *b)
{
    return a->y_q4 < b->y_q4 || (a->y_q4 == b->y_q4 && a->x_q4 < b->x_q4);
}

static void light_at(const qs_light *light, const qs_material *mat, int32_t nx, int32_t ny, int32_t nz,
                     const uint32_t base_q16[3], uint32_t out_q16[3])
{
    int32_t diff, spec = 0; /* ks = 0: the term is 0 without N.H and the power (light.h) */
    if (mat->ks == 0) diff = qs_light_normal_diffuse(light, mat, nx, ny, nz);
    else qs_light_normal_terms(light, mat, nx, ny, nz, &diff, &spec);
    qs_light_combine(base_q16, diff, spec, out_q16);
}

/* rn((1 - t) a + t b), t in Q12; |a|, |b| < 2^31 */
static int32_t lerp12(int32_t a, int32_t b, uint32_t t)
{
    int64_t v = ((int64_t)(QS_HL_T_ONE - (int32_t)t) * a + (int64_t)t * b + (QS_HL_T_ONE / 2)) >> QS_HL_T_BITS;
    return (int32_t)v;
}

static bool near_top(const qs_pt_q4 p[3])
{
    const qs_pt_q4 *top = &p[0];
    for (int k = 1; k < 3; k++)
        if (pt_before(&p[k], top)) top = &p[k];
    for (int k = 0; k < 3; k++) {
        int64_t dx = (int64_t)p[k].x_q4 - top->x_q4, dy = (int64_t)p[k].y_q4 - top->y_q4;
        if (dx > QS_HL_EXTENT_Q4 || dx < -QS_HL_EXTENT_Q4 || dy > QS_HL_EXTENT_Q4) return false;
    }
    return true;
}

void qs_hl_plan_make(const qs_light *light, const qs_material *mat, const qs_pt_q4 p[3],
                     const int32_t n_q29[3][3], const uint32_t base_q16[3][3], int32_t thr_q16,
                     qs_hl_plan *plan)
{
    qs_vec3_q30 u[3];
    bool ok[3];
    for (int i = 0; i < 3; i++) {
        light_at(light, mat, n_q29[i][0], n_q29[i][1], n_q29[i][2], base_q16[i], plan->lit_q16[i]);
        ok[i] = qs_vec3_normalize_q30(n_q29[i][0], n_q29[i][1], n_q29[i][2], &u[i]) == QS_OK;
    }
    plan->n_split = 0;
    bool small = near_top(p);
    for (int k = 0; k < 3; k++) {
        int i = k, j = (k + 1) % 3;
        plan->split[k] = false;
        plan->excess_q16[k] = 0;
        if (!small || !ok[i] || !ok[j] || (p[i].x_q4 == p[j].x_q4 && p[i].y_q4 == p[j].y_q4)) continue;
        int a = pt_before(&p[i], &p[j]) ? i : j, b = a == i ? j : i; /* canonical order */
        uint32_t t30;
        int32_t cos_peak;
        if (!qs_peak_edge(&u[a], &u[b], &light->h, &t30, &cos_peak)) continue;
        uint32_t t = (t30 + (1u << 17)) >> 18; /* Q30 -> Q12, rn */
        if (t < QS_HL_T_MIN || t > QS_HL_T_ONE - QS_HL_T_MIN) continue;
        /* exact lighting of the interpolated normal there (what Phong shows at that pixel) */
        int32_t n[3];
        uint32_t base[3];
        for (int c = 0; c < 3; c++) {
            n[c] = lerp12(n_q29[a][c], n_q29[b][c], t);
            base[c] = (uint32_t)lerp12((int32_t)base_q16[a][c], (int32_t)base_q16[b][c], t);
        }
        light_at(light, mat, n[0], n[1], n[2], base, plan->peak_q16[k]);
        int32_t ex = INT32_MIN;
        for (int c = 0; c < 3; c++) {
            int32_t g = lerp12((int32_t)plan->lit_q16[a][c], (int32_t)plan->lit_q16[b][c], t);
            int32_t d = (int32_t)plan->peak_q16[k][c] - g;
            if (d > ex) ex = d;
        }
        plan->from[k] = (uint8_t)a;
        plan->t[k] = t;
        plan->excess_q16[k] = ex;
        if (ex > thr_q16) {
            plan->split[k] = true;
            plan->n_split++;
        }
    }
}

#if QS_NEED_HIGHLIGHT

/* ---- leaves and the span cut -------------------------------------------------------------- */

/* A point of the leaves: vertex k (0..2) or the split point of edge k (3 + k). */
typedef struct {
    int32_t w[3];      /* barycentric weights, Q12 */
    int64_t x, y;      /* position relative to the top vertex, 2^-16 px (< 2^28) */
    int32_t delta[3];  /* exact - interpolated value, Q16 (0 at a vertex) */
} hl_point;

/* Inner line through points a, b; F(X) = (b - a) x (X - a); F > 0: child pos, else neg.
 * Children: >= 0 a node, < 0 leaf -1 - child. */
typedef struct {
    int64_t ax, ay, ex, ey;
    int8_t pos, neg;
} hl_node;

typedef struct {
    const qs_tri_job *job;
    int32_t x0_q4, y0_q4; /* the top vertex */
    hl_node node[3];
    qs_incr_st leaf[4];
} hl_st;

#define LEAF(k) ((int8_t)(-1 - (k)))

static int64_t line_at(const hl_node *nd, int64_t x, int64_t y)
{
    return nd->ex * (y - nd->ay) - nd->ey * (x - nd->ax); /* < 2^29 * 2^29 * 2: int64 */
}

static hl_node line_of(const hl_point *a, const hl_point *b, const hl_point *pos_side, int8_t pos, int8_t neg)
{
    hl_node nd;
    nd.ax = a->x, nd.ay = a->y, nd.ex = b->x - a->x, nd.ey = b->y - a->y;
    bool flip = line_at(&nd, pos_side->x, pos_side->y) <= 0;
    nd.pos = flip ? neg : pos;
    nd.neg = flip ? pos : neg;
    return nd;
}

static int64_t det3(int64_t a, int64_t b, int64_t c, int64_t d, int64_t e, int64_t f, int64_t g, int64_t h,
                    int64_t i)
{
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/* rn(n / d), d > 0, |n| < 2^62 */
static int64_t div_rn(int64_t n, int64_t d)
{
    return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
}

/* rn(n * 4096 / d) for d in (0, 2^39), |n| < 2^53: quotient and remainder apart, so that no
 * product leaves int64 (|q| * 4096 < 2^41 for d >= 2^24, |r| * 4096 < 2^51) */
static int64_t ratio12(int64_t n, int64_t d)
{
    int64_t q = n / d, r = n % d;
    return q * QS_HL_T_ONE + div_rn(r * QS_HL_T_ONE, d);
}

/* The leaf (a, b, c) of points: planes through the exact values at its points. false when the
 * system is degenerate or a lambda reaches 2^29. With the Q12 weights W (rows: the points),
 * W lambda = 4096 delta, so lambda_v = 4096 det_v / det (Cramer: det_v is det with column v
 * replaced by delta). det < 6 * 2^36, |det_v| < 6 * 2^49 for |delta| <= 2^25. */
static bool leaf_make(hl_st *h, int k, const hl_point *a, const hl_point *b, const hl_point *c,
                      const uint32_t lit_q16[3][3])
{
    int64_t det = det3(a->w[0], a->w[1], a->w[2], b->w[0], b->w[1], b->w[2], c->w[0], c->w[1], c->w[2]);
    bool neg = det < 0;
    if (neg) det = -det;
    if (det < ((int64_t)1 << 24)) return false; /* area < 2^-12 of the triangle's */
    h->leaf[k].job = h->job;
    for (int ch = 0; ch < 3; ch++) {
        int64_t lam[3];
        lam[0] = det3(a->delta[ch], a->w[1], a->w[2], b->delta[ch], b->w[1], b->w[2], c->delta[ch], c->w[1], c->w[2]);
        lam[1] = det3(a->w[0], a->delta[ch], a->w[2], b->w[0], b->delta[ch], b->w[2], c->w[0], c->delta[ch], c->w[2]);
        lam[2] = det3(a->w[0], a->w[1], a->delta[ch], b->w[0], b->w[1], b->delta[ch], c->w[0], c->w[1], c->delta[ch]);
        int32_t val[3];
        for (int v = 0; v < 3; v++) {
            int64_t l = ratio12(neg ? -lam[v] : lam[v], det);
            if (l >= ((int64_t)1 << 29) || l <= -((int64_t)1 << 29)) return false;
            val[v] = (int32_t)((int64_t)lit_q16[v][ch] + QS_PLANE_BIAS_Q16 + l);
        }
        qs_plane_fit(&h->leaf[k].pl[ch], &h->job->basis, val);
    }
    return true;
}

static void point_vertex(hl_point *q, int k, const qs_pt_q4 p[3], const hl_st *h)
{
    for (int c = 0; c < 3; c++) q->w[c] = c == k ? QS_HL_T_ONE : 0, q->delta[c] = 0;
    q->x = ((int64_t)p[k].x_q4 - h->x0_q4) * QS_HL_T_ONE;
    q->y = ((int64_t)p[k].y_q4 - h->y0_q4) * QS_HL_T_ONE;
}

static void point_split(hl_point *q, int k, const qs_pt_q4 p[3], const qs_hl_plan *pl, const hl_st *h)
{
    int a = pl->from[k], b = a == k ? (k + 1) % 3 : k;
    int32_t t = (int32_t)pl->t[k];
    for (int c = 0; c < 3; c++) q->w[c] = 0;
    q->w[a] = QS_HL_T_ONE - t, q->w[b] = t;
    /* (1 - t) pa + t pb exactly, in 2^-16 px */
    q->x = ((int64_t)p[a].x_q4 - h->x0_q4) * (QS_HL_T_ONE - t) + ((int64_t)p[b].x_q4 - h->x0_q4) * t;
    q->y = ((int64_t)p[a].y_q4 - h->y0_q4) * (QS_HL_T_ONE - t) + ((int64_t)p[b].y_q4 - h->y0_q4) * t;
    for (int c = 0; c < 3; c++) {
        int32_t g = lerp12((int32_t)pl->lit_q16[a][c], (int32_t)pl->lit_q16[b][c], (uint32_t)t);
        q->delta[c] = (int32_t)pl->peak_q16[k][c] - g;
    }
}

static int64_t dist2(const hl_point *a, const hl_point *b)
{
    int64_t dx = (a->x - b->x) >> 8, dy = (a->y - b->y) >> 8; /* < 2^21: squares < 2^42 */
    return dx * dx + dy * dy;
}

/* Leaves and decision tree for the plan's split edges; false if a leaf is degenerate. */
static bool leaves_make(hl_st *h, const qs_pt_q4 p[3], const qs_hl_plan *pl)
{
    hl_point q[6];
    for (int k = 0; k < 3; k++) {
        point_vertex(&q[k], k, p, h);
        if (pl->split[k]) point_split(&q[3 + k], k, p, pl, h);
    }
    const uint32_t (*lit)[3] = pl->lit_q16;
    if (pl->n_split == 1) {
        int k = pl->split[0] ? 0 : pl->split[1] ? 1 : 2, i = k, j = (k + 1) % 3, o = (k + 2) % 3;
        h->node[0] = line_of(&q[o], &q[3 + k], &q[i], LEAF(0), LEAF(1));
        return leaf_make(h, 0, &q[i], &q[3 + k], &q[o], lit) && leaf_make(h, 1, &q[3 + k], &q[j], &q[o], lit);
    }
    if (pl->n_split == 2) {
        /* the unsplit edge u joins j and o; s, the shared vertex, is opposite it */
        int u = !pl->split[0] ? 0 : !pl->split[1] ? 1 : 2;
        int j = u, o = (u + 1) % 3, s = (u + 2) % 3;
        const hl_point *P = &q[3 + s], *Q = &q[3 + o]; /* edge s-j is edge s, edge o-s is edge o */
        h->node[0] = line_of(P, Q, &q[s], LEAF(0), 1);
        if (!leaf_make(h, 0, &q[s], P, Q, lit)) return false;
        if (dist2(P, &q[o]) <= dist2(Q, &q[j])) { /* diagonal P-o */
            h->node[1] = line_of(P, &q[o], &q[j], LEAF(1), LEAF(2));
            return leaf_make(h, 1, P, &q[j], &q[o], lit) && leaf_make(h, 2, P, &q[o], Q, lit);
        }
        h->node[1] = line_of(Q, &q[j], &q[o], LEAF(1), LEAF(2)); /* diagonal Q-j */
        return leaf_make(h, 1, Q, &q[j], &q[o], lit) && leaf_make(h, 2, P, &q[j], Q, lit);
    }
    /* three: corner k between edges k - 1 and k */
    for (int k = 0; k < 3; k++) {
        const hl_point *a = &q[3 + k], *b = &q[3 + (k + 2) % 3];
        h->node[k] = line_of(a, b, &q[k], LEAF(k), k < 2 ? (int8_t)(k + 1) : LEAF(3));
        if (!leaf_make(h, k, &q[k], a, b, lit)) return false;
    }
    return leaf_make(h, 3, &q[3], &q[4], &q[5], lit);
}

static int64_t floor_div(int64_t n, int64_t d) /* d > 0 */
{
    int64_t q = n / d;
    return (n % d < 0) ? q - 1 : q;
}

static void hl_cut(const hl_st *h, int8_t child, const qs_span *s);

/* Cut s at node's line: pixels with F > 0 to pos, the others to neg. F along the row is
 * F(x0) + a m (m pixels right of x0), a = -ey * 2^16 (< 2^45): one division. */
static void hl_node_cut(const hl_st *h, const hl_node *nd, const qs_span *s)
{
    int64_t X = ((int64_t)s->x0 * QS_SUBPIXEL_ONE + QS_SUBPIXEL_ONE / 2 - h->x0_q4) * QS_HL_T_ONE;
    int64_t Y = ((int64_t)s->y * QS_SUBPIXEL_ONE + QS_SUBPIXEL_ONE / 2 - h->y0_q4) * QS_HL_T_ONE;
    int64_t f0 = line_at(nd, X, Y), a = -nd->ey * (QS_SUBPIXEL_ONE * QS_HL_T_ONE);
    int64_t len = s->x1 - s->x0, m; /* the first m pixels are on f0's side */
    bool first_pos = f0 > 0;
    if (a == 0) m = len;
    else if (a > 0) m = first_pos ? len : floor_div(-f0, a) + 1;  /* F > 0 from m on */
    else m = first_pos ? floor_div(f0 - 1, -a) + 1 : len;         /* F > 0 while m < f0/-a */
    if (m > len) m = len;
    qs_span part = *s;
    part.x1 = s->x0 + (int32_t)m;
    if (part.x0 < part.x1) hl_cut(h, first_pos ? nd->pos : nd->neg, &part);
    part.x0 = part.x1, part.x1 = s->x1;
    if (part.x0 < part.x1) hl_cut(h, first_pos ? nd->neg : nd->pos, &part);
}

static void hl_cut(const hl_st *h, int8_t child, const qs_span *s)
{
    if (child < 0) qs_incr_span((void *)&h->leaf[-1 - child], s);
    else hl_node_cut(h, &h->node[child], s);
}

static void hl_span(void *user, const qs_span *s) { hl_cut(user, 0, s); }

void qs_shade_gouraud_highlight(const qs_tri_job *job, const qs_tri_in *in)
{
    const qs_raster_tri *t = job->t;
    qs_pt_q4 p[3];
    for (int k = 0; k < 3; k++) p[t->order[k]] = t->v[k];
    qs_hl_plan pl;
    qs_hl_plan_make(in->light, in->mat, p, in->n_q29, in->rgb_q16, QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16, &pl);
    hl_st h;
    h.job = job;
    h.x0_q4 = t->v[0].x_q4, h.y0_q4 = t->v[0].y_q4;
    while (pl.n_split > 0 && !leaves_make(&h, p, &pl)) {
        int weakest = -1; /* drop the split with the smallest excess and try again */
        for (int k = 0; k < 3; k++)
            if (pl.split[k] && (weakest < 0 || pl.excess_q16[k] < pl.excess_q16[weakest])) weakest = k;
        pl.split[weakest] = false;
        pl.n_split--;
    }
    if (pl.n_split == 0) {
        qs_incr_draw(job, (const uint32_t(*)[3])pl.lit_q16);
        return;
    }
    qs_raster_walk(t, hl_span, &h);
}
#endif
#endif
