/* SPDX-License-Identifier: MIT */
/* sim/ref_gouraud.c - see ref_gouraud.h. */
#include "ref_gouraud.h"

#include <math.h>
#include <string.h>
#include "qshade/config.h"

#define T_ONE 4096.0
#define T_MIN 128.0
#define EXTENT_Q4 (4095.0 * 16.0)

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static bool unit(const double a[3], double o[3])
{
    double l = sqrt(dot(a, a));
    if (!(l > 1e-300)) return false;
    for (int k = 0; k < 3; k++) o[k] = a[k] / l;
    return true;
}

static bool before(const qs_pt_q4 *a, const qs_pt_q4 *b)
{
    return a->y_q4 < b->y_q4 || (a->y_q4 == b->y_q4 && a->x_q4 < b->x_q4);
}

/* t* of gouraud-highlight (G4) for unit a, b; false where the firmware finds no interior peak. */
static bool peak_t(const double a[3], const double b[3], const double h[3], double *t)
{
    double ca = dot(a, h), cb = dot(b, h), f = dot(a, b);
    if (1.0 - f < 1.0 / 1048576.0) return false; /* QS_PEAK_FLAT_Q30 */
    double den = (ca + cb) * (1.0 - f), num = cb - f * ca;
    if (den < 0) num = -num, den = -den;
    if (!(num > 0 && num < den)) return false;
    double tt = num / den, n[3], u[3];
    for (int k = 0; k < 3; k++) n[k] = (1 - tt) * a[k] + tt * b[k];
    if (!unit(n, u)) return false;
    double cp = dot(u, h);
    if (!(cp > ca && cp > cb)) return false;
    *t = tt;
    return true;
}

/* F > 0 side test of the line through points a, b (as highlight.c's hl_node) */
static double line_at(const qsim_hl_model *hm, int node, double x, double y)
{
    int a = hm->node_a[node], b = hm->node_b[node];
    return (hm->px[b] - hm->px[a]) * (y - hm->py[a]) - (hm->py[b] - hm->py[a]) * (x - hm->px[a]);
}

static void node_set(qsim_hl_model *hm, int node, int a, int b, int pos_side, int pos, int neg)
{
    hm->node_a[node] = a, hm->node_b[node] = b;
    bool flip = line_at(hm, node, hm->px[pos_side], hm->py[pos_side]) <= 0;
    hm->node_pos[node] = flip ? neg : pos;
    hm->node_neg[node] = flip ? pos : neg;
}

static void leaf_set(qsim_hl_model *hm, int k, int a, int b, int c)
{
    hm->leaf[k][0] = a, hm->leaf[k][1] = b, hm->leaf[k][2] = c;
}

void qsim_hl_model_make(qsim_hl_model *hm, const qsim_ref_material *m, const double l[3],
                        const double h[3], const qs_pt_q4 p[3], const double n[3][3],
                        const double base[3][3])
{
    memset(hm, 0, sizeof *hm);
    double u[3][3];
    bool ok[3];
    int top = 0;
    for (int k = 0; k < 3; k++) {
        hm->px[k] = p[k].x_q4, hm->py[k] = p[k].y_q4;
        qsim_ref_shade_rgb(m, base[k], l, h, n[k], hm->val[k]);
        ok[k] = unit(n[k], u[k]);
        if (before(&p[k], &p[top])) top = k;
    }
    bool small = true;
    for (int k = 0; k < 3; k++)
        small = small && fabs(hm->px[k] - hm->px[top]) <= EXTENT_Q4 && hm->py[k] - hm->py[top] <= EXTENT_Q4;
    bool split[3] = {false, false, false};
    double excess[3] = {0, 0, 0};
    int n_split = 0;
    for (int k = 0; k < 3 && small; k++) {
        int i = k, j = (k + 1) % 3;
        if (!ok[i] || !ok[j] || (p[i].x_q4 == p[j].x_q4 && p[i].y_q4 == p[j].y_q4)) continue;
        int a = before(&p[i], &p[j]) ? i : j, b = a == i ? j : i;
        double ts;
        if (!peak_t(u[a], u[b], h, &ts)) continue;
        double t12 = floor(ts * T_ONE + 0.5);
        if (t12 < T_MIN || t12 > T_ONE - T_MIN) continue;
        double t = t12 / T_ONE, nn[3], bb[3], pk[3], ex = -1e300;
        for (int c = 0; c < 3; c++) nn[c] = (1 - t) * n[a][c] + t * n[b][c], bb[c] = (1 - t) * base[a][c] + t * base[b][c];
        qsim_ref_shade_rgb(m, bb, l, h, nn, pk);
        for (int c = 0; c < 3; c++) {
            double g = (1 - t) * hm->val[a][c] + t * hm->val[b][c];
            if (pk[c] - g > ex) ex = pk[c] - g;
        }
        if (ex > QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16 / 65536.0) {
            split[k] = true, excess[k] = ex, n_split++;
            hm->px[3 + k] = (1 - t) * p[a].x_q4 + t * p[b].x_q4;
            hm->py[3 + k] = (1 - t) * p[a].y_q4 + t * p[b].y_q4;
            memcpy(hm->val[3 + k], pk, sizeof pk);
        }
    }
    (void)excess;
    if (n_split == 1) {
        int k = split[0] ? 0 : split[1] ? 1 : 2, i = k, j = (k + 1) % 3, o = (k + 2) % 3;
        node_set(hm, 0, o, 3 + k, i, -1, -2);
        leaf_set(hm, 0, i, 3 + k, o), leaf_set(hm, 1, 3 + k, j, o);
    } else if (n_split == 2) {
        int un = !split[0] ? 0 : !split[1] ? 1 : 2, j = un, o = (un + 1) % 3, s = (un + 2) % 3;
        int P = 3 + s, Q = 3 + o;
        node_set(hm, 0, P, Q, s, -1, 1);
        leaf_set(hm, 0, s, P, Q);
        /* the firmware's diagonal rule (squared lengths of the shorter diagonal, in its units) */
        double dpo = hypot(hm->px[P] - hm->px[o], hm->py[P] - hm->py[o]);
        double dqj = hypot(hm->px[Q] - hm->px[j], hm->py[Q] - hm->py[j]);
        if (dpo <= dqj) {
            node_set(hm, 1, P, o, j, -2, -3);
            leaf_set(hm, 1, P, j, o), leaf_set(hm, 2, P, o, Q);
        } else {
            node_set(hm, 1, Q, j, o, -2, -3);
            leaf_set(hm, 1, Q, j, o), leaf_set(hm, 2, P, j, Q);
        }
    } else if (n_split == 3) {
        for (int k = 0; k < 3; k++) {
            node_set(hm, k, 3 + k, 3 + (k + 2) % 3, k, -1 - k, k < 2 ? k + 1 : -4);
            leaf_set(hm, k, k, 3 + k, 3 + (k + 2) % 3);
        }
        leaf_set(hm, 3, 3, 4, 5);
    }
    hm->n_leaf = n_split ? n_split + 1 : 0;
}

void qsim_hl_model_at(const qsim_hl_model *hm, double x, double y, double out[3])
{
    int tri[3] = {0, 1, 2};
    if (hm->n_leaf) {
        int c = 0;
        while (c >= 0) c = line_at(hm, c, x, y) > 0 ? hm->node_pos[c] : hm->node_neg[c];
        memcpy(tri, hm->leaf[-1 - c], sizeof tri);
    }
    /* barycentric interpolation in the leaf */
    double x0 = hm->px[tri[0]], y0 = hm->py[tri[0]];
    double e1x = hm->px[tri[1]] - x0, e1y = hm->py[tri[1]] - y0, e2x = hm->px[tri[2]] - x0, e2y = hm->py[tri[2]] - y0;
    double det = e1x * e2y - e1y * e2x, dx = x - x0, dy = y - y0;
    double b1 = (dx * e2y - dy * e2x) / det, b2 = (e1x * dy - e1y * dx) / det, b0 = 1 - b1 - b2;
    for (int c = 0; c < 3; c++)
        out[c] = b0 * hm->val[tri[0]][c] + b1 * hm->val[tri[1]][c] + b2 * hm->val[tri[2]][c];
}

/* max of the cosine to h over the great-circle arc a..b (unit) */
static double arc_max(const double a[3], const double b[3], const double h[3])
{
    double best = fmax(dot(a, h), dot(b, h)), t;
    if (peak_t(a, b, h, &t)) {
        double nn[3], uu[3];
        for (int k = 0; k < 3; k++) nn[k] = (1 - t) * a[k] + t * b[k];
        if (unit(nn, uu)) best = fmax(best, dot(uu, h));
    }
    return best;
}

static double det3(const double a[3], const double b[3], const double c[3])
{
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

bool qsim_ref_adaptive_specular(const qsim_ref_material *m, const double h[3], const double n[3][3])
{
    if (m->ks <= 0) return false;
    double u[3][3], s[3] = {0, 0, 0}, ms[3];
    for (int k = 0; k < 3; k++) {
        if (!unit(n[k], u[k])) return true;
        for (int c = 0; c < 3; c++) s[c] += u[k][c];
    }
    if (!unit(s, ms)) return true;
    for (int k = 0; k < 3; k++)
        if (dot(u[k], ms) <= 1.0 / 1024.0) return true; /* not in an open hemisphere */
    double d = det3(u[0], u[1], u[2]), best;
    double w0 = det3(h, u[1], u[2]), w1 = det3(u[0], h, u[2]), w2 = det3(u[0], u[1], h);
    if (d != 0 && w0 / d >= 0 && w1 / d >= 0 && w2 / d >= 0) best = 1.0;
    else best = fmax(arc_max(u[0], u[1], h), fmax(arc_max(u[1], u[2], h), arc_max(u[2], u[0], h)));
    return m->ks * pow(fmax(best, 0.0), (double)m->n) * 255.0 >= QS_CFG_SHADE_ADAPTIVE_SPEC_Q16 / 65536.0;
}

int qsim_ref_ptri_truth(qsim_ref_image *img, const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3],
                        int n)
{
    qsim_ref_material rm = {mat->ka / 65536.0, mat->kd / 65536.0, mat->ks / 65536.0, mat->n,
                            {mat->rgb[0], mat->rgb[1], mat->rgb[2]}};
    double L[3] = {l->l.x / 1073741824.0, l->l.y / 1073741824.0, l->l.z / 1073741824.0};
    double H[3] = {l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0};
    qsim_ref_shader sh;
    memset(&sh, 0, sizeof sh);
    sh.kind = QSIM_REF_SHADE_NORMAL, sh.mat = &rm, sh.l = L, sh.h = H;
    for (int i = 0; i < n; i++) {
        qsim_ref_vtx v[3];
        memset(v, 0, sizeof v);
        for (int k = 0; k < 3; k++) {
            v[k].p = t[i][k].p;
            for (int c = 0; c < 3; c++) v[k].n[c] = t[i][k].n[c] / 16384.0;
        }
        if (qsim_ref_draw_vtx(img, v, &sh) < 0) return -1;
    }
    return 0;
}
