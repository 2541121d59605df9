/* SPDX-License-Identifier: MIT */
/* tests/unit/mesh/test_mesh_analyze.c - qs_mesh_analyze (qshade/mesh.h): closed, convex,
 * faceted, uniform colour, degenerate counts and the histograms on hand-made meshes
 * (tetrahedron, cube both windings, a cube with a face missing or a dented corner, a
 * duplicated triangle, a T-junction, degenerate triangles, int16 extremes), random convex
 * hulls built by brute force here, and random triangle soups, each against a reference
 * written here the slow, obvious way (O(V^2) welding, O(E^2) edge matching, doubles for the
 * angles). The scratch is an exact-size heap block (ASan sees any write past it). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#define TEST_RNG_SEED 0x6d65736861u
#include "test_rng.h"

enum { MAXV = 300, MAXT = 600 };

typedef struct {
    int16_t pos[3 * MAXV];
    q1_14_t nrm[3 * MAXV];
    uint8_t rgb[3 * MAXV];
    uint16_t idx[3 * MAXT];
    qs_mesh m;
} tmesh;

static tmesh *tm_new(void)
{
    tmesh *t = calloc(1, sizeof *t);
    assert_non_null(t);
    t->m.pos = t->pos, t->m.nrm = t->nrm, t->m.rgb = NULL, t->m.idx = t->idx;
    t->m.n_vert = 0, t->m.n_tri = 0, t->m.scale = 4, t->m.flags = 0;
    return t;
}

static uint16_t tm_vert(tmesh *t, int32_t x, int32_t y, int32_t z)
{
    assert_true(t->m.n_vert < MAXV);
    uint16_t v = t->m.n_vert++;
    t->pos[3 * v] = (int16_t)x, t->pos[3 * v + 1] = (int16_t)y, t->pos[3 * v + 2] = (int16_t)z;
    t->nrm[3 * v + 2] = 16384;
    return v;
}

static void tm_tri(tmesh *t, uint16_t a, uint16_t b, uint16_t c)
{
    assert_true(t->m.n_tri < MAXT);
    uint16_t *p = t->idx + 3 * t->m.n_tri++;
    p[0] = a, p[1] = b, p[2] = c;
}

static void cross(const int16_t *pos, const uint16_t *v, int64_t n[3])
{
    const int16_t *a = pos + 3 * v[0], *b = pos + 3 * v[1], *c = pos + 3 * v[2];
    int64_t u[3], w[3];
    for (int k = 0; k < 3; k++)
        u[k] = b[k] - a[k], w[k] = c[k] - a[k];
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
}

/* a, b, c as a triangle facing away from the origin (the mesh's centre) */
static void tm_tri_out(tmesh *t, uint16_t a, uint16_t b, uint16_t c)
{
    uint16_t v[3] = {a, b, c};
    int64_t n[3], d = 0;
    cross(t->pos, v, n);
    for (int k = 0; k < 3; k++)
        d += n[k] * ((int64_t)t->pos[3 * a + k] + t->pos[3 * b + k] + t->pos[3 * c + k]);
    assert_true(d != 0);
    if (d > 0)
        tm_tri(t, a, b, c);
    else
        tm_tri(t, a, c, b);
}

/* ---- the reference --------------------------------------------------------------------- */

typedef struct {
    bool closed, convex, faceted, uniform;
    unsigned n_points, n_rep, n_zero, n_flat, n_edges, n_open, n_repeated, bad_tri, bad_vert;
    unsigned size_hist[QS_MESH_SIZE_BINS], spread_hist[QS_MESH_SPREAD_BINS];
} ref_info;

/* The spread bin as qshade/mesh.h states it: cos^2 of the angle (d^2 / (A B), exact integers
 * divided in long double) against round(cos^2(limit) * 2^32) / 2^32, computed here. */
static unsigned ref_spread_pair(const q1_14_t *p, const q1_14_t *q)
{
    static const int lim_deg[6] = QS_MESH_SPREAD_LIMITS_DEG;
    int64_t d = 0, a = 0, b = 0;
    for (int k = 0; k < 3; k++)
        d += (int64_t)p[k] * q[k], a += (int64_t)p[k] * p[k], b += (int64_t)q[k] * q[k];
    if (a == 0 || b == 0 || d < 0)
        return 6;
    long double c2 = (long double)d * (long double)d / ((long double)a * (long double)b);
    for (unsigned k = 0; k < 5; k++) {
        long double c = cosl((long double)lim_deg[k] * 3.14159265358979323846264338327950288L / 180);
        if (c2 >= (long double)llroundl(c * c * 4294967296.0L) / 4294967296.0L)
            return k;
    }
    return 5;
}

static void ref_analyze(const qs_mesh *m, ref_info *r)
{
    memset(r, 0, sizeof *r);
    size_t nv = m->n_vert, nt = m->n_tri;
    uint16_t *point = malloc(nv * sizeof *point);
    uint32_t *edge = malloc((3 * nt + 1) * sizeof *edge);
    assert_true(point && edge);
    for (size_t i = 0; i < nv; i++) { /* the lowest index with the same position */
        size_t j = 0;
        while (memcmp(m->pos + 3 * j, m->pos + 3 * i, 6) != 0)
            j++;
        point[i] = (uint16_t)j;
        r->n_points += j == i;
    }
    size_t ne = 0;
    for (size_t t = 0; t < nt; t++) {
        const uint16_t *v = m->idx + 3 * t;
        const q1_14_t *n0 = m->nrm + 3 * v[0], *n1 = m->nrm + 3 * v[1], *n2 = m->nrm + 3 * v[2];
        if (!memcmp(n0, n1, 6) && !memcmp(n0, n2, 6)) {
            r->n_flat++;
            r->spread_hist[0]++;
        } else {
            unsigned b = ref_spread_pair(n0, n1), b1 = ref_spread_pair(n1, n2), b2 = ref_spread_pair(n0, n2);
            b = b1 > b ? b1 : b;
            r->spread_hist[b2 > b ? b2 : b]++;
        }
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            r->n_rep++;
            continue;
        }
        int64_t n[3];
        cross(m->pos, v, n);
        if (!n[0] && !n[1] && !n[2]) {
            r->n_zero++;
            continue;
        }
        uint64_t l2 = 0;
        for (int e = 0; e < 3; e++) {
            uint64_t s = 0;
            for (int k = 0; k < 3; k++) {
                int64_t d = (int64_t)m->pos[3 * v[e] + k] - m->pos[3 * v[(e + 1) % 3] + k];
                s += (uint64_t)(d * d);
            }
            l2 = s > l2 ? s : l2;
        }
        unsigned k = 0;
        while ((uint64_t)1 << (2 * (k + 1)) <= l2) /* 4^(k+1) <= l2 */
            k++;
        r->size_hist[k]++;
        for (int e = 0; e < 3; e++)
            edge[ne++] = (uint32_t)point[v[e]] << 16 | point[v[(e + 1) % 3]];
    }
    r->n_edges = (unsigned)ne;
    for (size_t i = 0; i < ne; i++) {
        bool rev = false, earlier = false;
        for (size_t j = 0; j < ne; j++) {
            rev |= edge[j] == (edge[i] << 16 | edge[i] >> 16);
            earlier |= j < i && edge[j] == edge[i];
        }
        r->n_open += !rev;
        r->n_repeated += earlier;
    }
    r->closed = nt > 0 && r->n_rep + r->n_zero + r->n_open + r->n_repeated == 0;
    r->convex = r->closed;
    for (size_t t = 0; r->convex && t < nt; t++) {
        int64_t n[3];
        cross(m->pos, m->idx + 3 * t, n);
        const int16_t *a = m->pos + 3 * m->idx[3 * t];
        for (size_t p = 0; p < nv; p++) {
            int64_t d = 0;
            for (int k = 0; k < 3; k++)
                d += n[k] * ((int64_t)m->pos[3 * p + k] - a[k]);
            if (d > 0) {
                r->convex = false, r->bad_tri = (unsigned)t, r->bad_vert = (unsigned)p;
                break;
            }
        }
    }
    r->faceted = nt > 0 && r->n_flat == nt;
    r->uniform = true;
    if (m->rgb)
        for (size_t i = 0; i < 3 * nv; i++)
            r->uniform &= m->rgb[i] == m->rgb[i % 3];
    free(point);
    free(edge);
}

/* ---- running it ------------------------------------------------------------------------ */

/* qs_mesh_analyze with an exact-size scratch, filled with garbage first */
static qs_err analyze(const qs_mesh *m, qs_mesh_info *info)
{
    size_t n = QS_MESH_ANALYZE_SCRATCH_BYTES(m->n_vert, m->n_tri);
    void *s = malloc(n ? n : 1);
    assert_non_null(s);
    memset(s, 0xCD, n);
    memset(info, 0x5A, sizeof *info);
    qs_err e = qs_mesh_analyze(m, s, n, info);
    free(s);
    return e;
}

/* analyze, compare every result with the reference, return the info */
static qs_mesh_info checked(const qs_mesh *m)
{
    qs_mesh_info a;
    assert_int_equal(analyze(m, &a), QS_OK);
    ref_info r;
    ref_analyze(m, &r);
    assert_int_equal(a.closed, r.closed);
    assert_int_equal(a.convex, r.convex);
    assert_int_equal(a.faceted, r.faceted);
    assert_int_equal(a.uniform_rgb, r.uniform);
    assert_int_equal(a.n_points, r.n_points);
    assert_int_equal(a.n_repeated_index, r.n_rep);
    assert_int_equal(a.n_zero_area, r.n_zero);
    assert_int_equal(a.n_degenerate, r.n_rep + r.n_zero);
    assert_int_equal(a.n_flat, r.n_flat);
    assert_int_equal(a.n_edges, r.n_edges);
    assert_int_equal(a.n_open_edges, r.n_open);
    assert_int_equal(a.n_repeated_edges, r.n_repeated);
    assert_int_equal(a.convex_tri, r.bad_tri);
    assert_int_equal(a.convex_vert, r.bad_vert);
    unsigned sum_size = 0, sum_spread = 0;
    for (unsigned k = 0; k < QS_MESH_SIZE_BINS; k++) {
        assert_int_equal(a.size_hist[k], r.size_hist[k]);
        sum_size += a.size_hist[k];
    }
    for (unsigned k = 0; k < QS_MESH_SPREAD_BINS; k++) {
        assert_int_equal(a.spread_hist[k], r.spread_hist[k]);
        sum_spread += a.spread_hist[k];
    }
    assert_int_equal(sum_size, m->n_tri - a.n_degenerate);
    assert_int_equal(sum_spread, m->n_tri);
    uint16_t f = (uint16_t)(QS_MESH_F_ANALYSED | (r.closed ? QS_MESH_F_CLOSED : 0) |
                            (r.convex ? QS_MESH_F_CONVEX : 0) | (r.faceted ? QS_MESH_F_FACETED : 0) |
                            (r.uniform ? QS_MESH_F_UNIFORM_RGB : 0));
    assert_int_equal(a.flags, f);
    if (a.uniform_rgb && m->rgb)
        assert_memory_equal(a.rgb, m->rgb, 3);
    else
        assert_true(a.rgb[0] == 0 && a.rgb[1] == 0 && a.rgb[2] == 0);
    /* the flags are what qs_mesh_check takes */
    qs_mesh c = *m;
    c.flags = a.flags;
    assert_int_equal(qs_mesh_check(&c), QS_OK);
    return a;
}

/* ---- hand-made meshes ------------------------------------------------------------------ */

/* corner c of a cube: bit 0 x, bit 1 y, bit 2 z; lo / hi the coordinates */
static void cube_corners(tmesh *t, int32_t lo, int32_t hi)
{
    for (int c = 0; c < 8; c++) {
        uint16_t v = tm_vert(t, c & 1 ? hi : lo, c & 2 ? hi : lo, c & 4 ? hi : lo);
        for (int k = 0; k < 3; k++) /* smooth: the corner's direction */
            t->nrm[3 * v + k] = (q1_14_t)((c >> k) & 1 ? 9459 : -9459);
    }
}

static const uint8_t CUBE_QUADS[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                         {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};

/* 8 shared corners, 12 triangles facing out (inward: every one reversed), faces 0..n_faces-1 */
static tmesh *cube8(int32_t lo, int32_t hi, bool inward, int n_faces)
{
    tmesh *t = tm_new();
    cube_corners(t, lo, hi);
    for (int f = 0; f < n_faces; f++) {
        const uint8_t *q = CUBE_QUADS[f];
        tm_tri_out(t, q[0], q[1], q[2]);
        tm_tri_out(t, q[0], q[2], q[3]);
    }
    if (inward)
        for (int i = 0; i < t->m.n_tri; i++) {
            uint16_t x = t->idx[3 * i + 1];
            t->idx[3 * i + 1] = t->idx[3 * i + 2], t->idx[3 * i + 2] = x;
        }
    return t;
}

/* 24 vertices, per-face normals (as qsim_mesh_cube) */
static tmesh *cube24(int32_t s)
{
    tmesh *t = tm_new();
    for (int f = 0; f < 6; f++) {
        const uint8_t *q = CUBE_QUADS[f];
        uint16_t v[4];
        for (int j = 0; j < 4; j++) {
            int c = q[j];
            v[j] = tm_vert(t, c & 1 ? s : -s, c & 2 ? s : -s, c & 4 ? s : -s);
        }
        int axis = f / 2, sgn = (q[0] >> axis) & 1 ? 1 : -1;
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 3; k++)
                t->nrm[3 * v[j] + k] = (q1_14_t)(k == axis ? 16384 * sgn : 0);
        tm_tri_out(t, v[0], v[1], v[2]);
        tm_tri_out(t, v[0], v[2], v[3]);
    }
    return t;
}

static tmesh *tetra(int32_t s)
{
    tmesh *t = tm_new();
    uint16_t a = tm_vert(t, s, s, s), b = tm_vert(t, -s, -s, s), c = tm_vert(t, -s, s, -s),
             d = tm_vert(t, s, -s, -s);
    for (int v = 0; v < 4; v++)
        for (int k = 0; k < 3; k++)
            t->nrm[3 * v + k] = (q1_14_t)(t->pos[3 * v + k] > 0 ? 9459 : -9459);
    tm_tri_out(t, a, b, c), tm_tri_out(t, a, b, d), tm_tri_out(t, a, c, d), tm_tri_out(t, b, c, d);
    return t;
}

static void test_tetrahedron(void **state)
{
    (void)state;
    tmesh *t = tetra(8000);
    qs_mesh_info a = checked(&t->m);
    assert_true(a.closed && a.convex && !a.faceted && a.uniform_rgb);
    assert_int_equal(a.n_points, 4);
    assert_int_equal(a.n_edges, 12);
    assert_int_equal(a.n_open_edges + a.n_repeated_edges + a.n_degenerate, 0);
    assert_int_equal(a.flags, QS_MESH_F_ANALYSED | QS_MESH_F_CLOSED | QS_MESH_F_CONVEX | QS_MESH_F_UNIFORM_RGB);
    /* corner normals 109.5 degrees apart: every triangle in the last bin */
    assert_int_equal(a.spread_hist[QS_MESH_SPREAD_BINS - 1], 4);
    /* edges 16000 * sqrt(2) = 22627 steps: [2^14, 2^15) */
    assert_int_equal(a.size_hist[14], 4);
    /* 12 vertices, each face its own three with the face's normal: faceted, spread 0 */
    tmesh *s = tm_new();
    for (int f = 0; f < 4; f++) {
        int64_t n[3];
        cross(t->pos, t->idx + 3 * f, n);
        double nd[3] = {(double)n[0], (double)n[1], (double)n[2]};
        double l = sqrt(nd[0] * nd[0] + nd[1] * nd[1] + nd[2] * nd[2]);
        uint16_t v[3];
        for (int j = 0; j < 3; j++) {
            const int16_t *p = t->pos + 3 * t->idx[3 * f + j];
            v[j] = tm_vert(s, p[0], p[1], p[2]);
            for (int k = 0; k < 3; k++)
                s->nrm[3 * v[j] + k] = (q1_14_t)lround(nd[k] / l * 16384);
        }
        tm_tri(s, v[0], v[1], v[2]);
    }
    a = checked(&s->m);
    assert_true(a.closed && a.convex && a.faceted);
    assert_int_equal(a.n_points, 4);
    assert_int_equal(a.n_flat, 4);
    assert_int_equal(a.spread_hist[0], 4);
    free(s);
    free(t);
}

static void test_cube(void **state)
{
    (void)state;
    tmesh *t = cube8(-10000, 10000, false, 6);
    qs_mesh_info a = checked(&t->m);
    assert_true(a.closed && a.convex && !a.faceted);
    assert_int_equal(a.n_points, 8);
    assert_int_equal(a.n_edges, 36);
    /* corner normals (1,1,1)/sqrt 3 etc.: the two ends of a face diagonal, e.g. (1,1,1) and
     * (-1,-1,1), are 109.5 degrees apart (the last bin), and every triangle has a diagonal */
    assert_int_equal(a.spread_hist[QS_MESH_SPREAD_BINS - 1], 12);
    /* longest edge the face diagonal 20000 sqrt 2 = 28284: [2^14, 2^15) */
    assert_int_equal(a.size_hist[14], 12);
    free(t);

    t = cube8(-10000, 10000, true, 6); /* wound inward: closed, every plane has points in front */
    a = checked(&t->m);
    assert_true(a.closed && !a.convex);
    assert_int_equal(a.flags & (QS_MESH_F_CLOSED | QS_MESH_F_CONVEX), QS_MESH_F_CLOSED);
    free(t);

    t = cube24(9459); /* as qsim_mesh_cube: 24 vertices, 8 points */
    a = checked(&t->m);
    assert_true(a.closed && a.convex && a.faceted && a.uniform_rgb);
    assert_int_equal(a.n_points, 8);
    assert_int_equal(a.flags, QS_MESH_F_ALL);
    /* reversed: closed, not convex, still faceted */
    for (int i = 0; i < t->m.n_tri; i++) {
        uint16_t x = t->idx[3 * i + 1];
        t->idx[3 * i + 1] = t->idx[3 * i + 2], t->idx[3 * i + 2] = x;
    }
    a = checked(&t->m);
    assert_true(a.closed && !a.convex && a.faceted);
    free(t);
}

static void test_cube_open(void **state)
{
    (void)state;
    for (int missing = 1; missing <= 2; missing++) {
        tmesh *t = cube8(-10000, 10000, false, 6 - missing);
        qs_mesh_info a = checked(&t->m);
        assert_false(a.closed);
        assert_false(a.convex); /* not closed: not convex, though every point is behind */
        assert_int_equal(a.flags & (QS_MESH_F_CLOSED | QS_MESH_F_CONVEX), 0);
        /* the holes' borders: the z+ face, then the z- face too (opposite: two holes) */
        assert_int_equal(a.n_open_edges, missing == 1 ? 4 : 8);
        assert_int_equal(a.n_repeated_edges, 0);
        free(t);
    }
    /* one triangle flipped: its three edges run as its neighbours' do */
    tmesh *t = cube8(-10000, 10000, false, 6);
    uint16_t x = t->idx[1];
    t->idx[1] = t->idx[2], t->idx[2] = x;
    qs_mesh_info a = checked(&t->m);
    assert_false(a.closed);
    assert_int_equal(a.n_repeated_edges, 3);
    free(t);
}

static void test_cube_dented(void **state)
{
    (void)state;
    /* corner 7 moved in to (2000, 2000, 2000): inside the hull of the other seven (x + y + z
     * < 10000), so some face plane has a point in front, whatever the triangulation */
    tmesh *t = cube8(-10000, 10000, false, 6);
    for (int k = 0; k < 3; k++)
        t->pos[3 * 7 + k] = 2000;
    qs_mesh_info a = checked(&t->m);
    assert_true(a.closed && !a.convex);
    assert_int_equal(a.flags & QS_MESH_F_CONVEX, 0);
    free(t);
    /* moved out a little instead (10 steps along the diagonal): still convex? the three quads
     * at the corner fold outward along their diagonals when the diagonal avoids the corner,
     * inward when it goes through it: the reference decides, both must agree */
    t = cube8(-10000, 10000, false, 6);
    for (int k = 0; k < 3; k++)
        t->pos[3 * 7 + k] = 10010;
    checked(&t->m);
    free(t);
}

/* A closed octahedron-like mesh whose one point in front of a face plane is there by the
 * smallest amount the integers allow: N . (p - a) = 1 (face 0, vertex 5). */
static void test_convex_by_one(void **state)
{
    (void)state;
    static const int16_t P[6][3] = {{3, -1, 0}, {-3, 0, -1}, {0, 1, -1}, {0, -3, 1}, {1, 0, 1}, {1, 1, -3}};
    static const uint16_t F[8][3] = {{0, 2, 4}, {0, 5, 2}, {0, 4, 3}, {0, 3, 5},
                                     {1, 4, 2}, {1, 2, 5}, {1, 3, 4}, {1, 5, 3}};
    tmesh *t = tm_new();
    for (int i = 0; i < 6; i++)
        tm_vert(t, P[i][0], P[i][1], P[i][2]);
    for (int f = 0; f < 8; f++)
        tm_tri(t, F[f][0], F[f][1], F[f][2]);
    int64_t n[3];
    cross(t->pos, t->idx, n);
    assert_int_equal(n[0] * (P[5][0] - P[0][0]) + n[1] * (P[5][1] - P[0][1]) + n[2] * (P[5][2] - P[0][2]), 1);
    qs_mesh_info a = checked(&t->m);
    assert_true(a.closed && !a.convex);
    assert_int_equal(a.convex_tri, 0);
    assert_int_equal(a.convex_vert, 5);
    /* scaled by 1000: the same shape, in front by 10^9 */
    for (int i = 0; i < 18; i++)
        t->pos[i] = (int16_t)(t->pos[i] * 1000);
    a = checked(&t->m);
    assert_true(a.closed && !a.convex);
    free(t);
}

static void test_duplicate_and_t_junction(void **state)
{
    (void)state;
    tmesh *t = tetra(8000);
    tm_tri(t, t->idx[0], t->idx[1], t->idx[2]); /* a second copy of triangle 0 */
    qs_mesh_info a = checked(&t->m);
    assert_false(a.closed);
    assert_int_equal(a.n_repeated_edges, 3);
    assert_int_equal(a.n_open_edges, 0); /* every edge has a reverse: matched twice */
    free(t);

    /* a T-junction: the tetrahedron's face (a, b, c) split at m, the midpoint of a-b, while
     * the other face at a-b still has the edge whole */
    t = tetra(8000);
    uint16_t fa = t->idx[0], fb = t->idx[1], fc = t->idx[2];
    const int16_t *pa = t->pos + 3 * fa, *pb = t->pos + 3 * fb;
    uint16_t mid = tm_vert(t, (pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2, (pa[2] + pb[2]) / 2);
    t->idx[0] = fa, t->idx[1] = mid, t->idx[2] = fc;
    tm_tri(t, mid, fb, fc);
    a = checked(&t->m);
    assert_false(a.closed);
    assert_int_equal(a.n_open_edges, 3); /* a-m, m-b and the other face's b-a */
    assert_int_equal(a.n_degenerate, 0);
    free(t);
}

static void test_degenerate(void **state)
{
    (void)state;
    tmesh *t = tetra(8000);
    qs_mesh_info a = checked(&t->m);
    assert_true(a.closed);
    tmesh *z = tetra(8000); /* a zero-area triangle alone makes the closed tetrahedron not closed */
    uint16_t z0 = tm_vert(z, 1, 2, 3), z1 = tm_vert(z, 2, 4, 6), z2 = tm_vert(z, 3, 6, 9);
    tm_tri(z, z0, z1, z2);
    a = checked(&z->m);
    assert_false(a.closed);
    assert_int_equal(a.n_zero_area, 1);
    assert_int_equal(a.n_open_edges + a.n_repeated_edges, 0);
    free(z);
    tm_tri(t, 0, 0, 1);          /* repeated index */
    tm_tri(t, 1, 2, 2);          /* repeated index */
    uint16_t p = tm_vert(t, 0, 0, 0), q = tm_vert(t, 100, 100, 100), r = tm_vert(t, 300, 300, 300);
    tm_tri(t, p, q, r);          /* collinear */
    uint16_t d = tm_vert(t, t->pos[0], t->pos[1], t->pos[2]); /* a copy of vertex 0 */
    tm_tri(t, 0, d, 1);          /* distinct indices, two equal points: zero area */
    a = checked(&t->m);
    assert_false(a.closed);
    assert_int_equal(a.n_repeated_index, 2);
    assert_int_equal(a.n_zero_area, 2);
    assert_int_equal(a.n_degenerate, 4);
    assert_int_equal(a.n_edges, 12); /* only the tetrahedron's */
    assert_int_equal(a.n_open_edges + a.n_repeated_edges, 0);
    free(t);
    /* only degenerate triangles */
    t = tm_new();
    tm_vert(t, 0, 0, 0), tm_vert(t, 5, 5, 5);
    tm_tri(t, 0, 1, 1);
    tm_tri(t, 0, 0, 0);
    a = checked(&t->m);
    assert_false(a.closed || a.convex);
    assert_int_equal(a.n_degenerate, 2);
    assert_int_equal(a.n_edges, 0);
    assert_true(a.faceted); /* both triangles' normals are identical */
    free(t);
}

static void test_extremes(void **state)
{
    (void)state;
    /* the full int16 range: differences 65535, cross components ~ 2^32, dots ~ 2^48 */
    tmesh *t = cube8(-32768, 32767, false, 6);
    qs_mesh_info a = checked(&t->m);
    assert_true(a.closed && a.convex);
    assert_int_equal(a.size_hist[16], 12); /* face diagonal 65535 sqrt 2 = 92680: [2^16, 2^17) */
    free(t);
    t = cube8(-32768, 32767, true, 6);
    a = checked(&t->m);
    assert_true(a.closed && !a.convex);
    free(t);
    /* the largest cross product: a triangle whose edges run along two body diagonals, the
     * largest point differences: a tetrahedron on alternate corners of the full cube */
    t = tm_new();
    uint16_t v0 = tm_vert(t, -32768, -32768, -32768), v1 = tm_vert(t, 32767, 32767, -32768),
             v2 = tm_vert(t, 32767, -32768, 32767), v3 = tm_vert(t, -32768, 32767, 32767);
    tm_tri_out(t, v0, v1, v2), tm_tri_out(t, v0, v1, v3), tm_tri_out(t, v0, v2, v3), tm_tri_out(t, v1, v2, v3);
    for (int i = 0; i < 4 * 3; i++) /* normals at the int16 extremes */
        t->nrm[i] = (q1_14_t)(t->pos[i] < 0 ? -32768 : 32767);
    t->m.scale = 65535; /* 32768 * 65535 < 2^31: the largest scale the positions allow */
    a = checked(&t->m);
    assert_true(a.closed && a.convex);
    /* the longest possible edge, sqrt(3) * 65535 = 113510 steps: not here (no body diagonal
     * is an edge), face diagonals 92680: bin 16 */
    assert_int_equal(a.size_hist[16], 4);
    free(t);
    /* one step outward at the edge of the range: corner 7 of a cube on -32767..32766 moved
     * to x = 32767: the reference decides (a face through the old x = 32766 plane may now
     * have it in front) */
    t = cube8(-32767, 32766, false, 6);
    t->pos[3 * 7] = 32767;
    checked(&t->m);
    t->pos[3 * 7] = 32766, t->pos[3 * 7 + 1] = 32767;
    checked(&t->m);
    free(t);

    /* normals: (-32768, -32768, -32768) against (-32767, -32767, -32767): parallel, the dot
     * product and the squared lengths at their largest, exactly bin 0; and opposite */
    t = tm_new();
    tm_vert(t, 0, 0, 0), tm_vert(t, 1000, 0, 0), tm_vert(t, 0, 1000, 0);
    tm_tri(t, 0, 1, 2);
    for (int k = 0; k < 3; k++)
        t->nrm[k] = -32768, t->nrm[3 + k] = -32767, t->nrm[6 + k] = -32768;
    a = checked(&t->m);
    assert_int_equal(a.spread_hist[0], 1);
    assert_int_equal(a.n_flat, 0);
    for (int k = 0; k < 3; k++)
        t->nrm[3 + k] = 32767;
    a = checked(&t->m);
    assert_int_equal(a.spread_hist[QS_MESH_SPREAD_BINS - 1], 1);
    /* a zero normal: the last bin; two zero normals and one: identical, bin 0 */
    memset(t->nrm, 0, sizeof t->nrm);
    t->nrm[2] = 16384;
    a = checked(&t->m);
    assert_int_equal(a.spread_hist[QS_MESH_SPREAD_BINS - 1], 1);
    t->nrm[2] = 0;
    a = checked(&t->m);
    assert_int_equal(a.spread_hist[0], 1);
    assert_true(a.faceted);
    free(t);
}

/* The spread limits K_k = round(cos^2(limit) * 2^32) to the last unit: pairs of normals whose
 * cos^2 is within 2^-32 below each K_k / 2^32 (bin k + 1) and within 2^-32 at or above it
 * (bin k), found by an exact search with rational arithmetic. */
static void test_spread_constants(void **state)
{
    (void)state;
    static const struct {
        q1_14_t p[3], q[3];
        unsigned bin;
    } C[] = {
        {{16384, 0, 0}, {32746, 508, 262}, 1},   {{16384, 0, 0}, {32738, 548, 162}, 0},
        {{16384, 0, 0}, {32757, 2575, 1258}, 2}, {{16384, 0, 0}, {32740, 2479, 1435}, 1},
        {{16384, 0, 0}, {32732, 8633, 1547}, 3}, {{16384, 0, 0}, {32710, 8749, 523}, 2},
        {{16384, 16384, 0}, {32477, 32393, 26483}, 4}, {{16384, 0, 0}, {32750, 18657, 3072}, 3},
        {{16384, 0, 0}, {26628, 32633, 32592}, 5}, {{16384, 0, 0}, {26499, 32485, 32424}, 4},
        /* cos^2 = 1/5, d^2 = 1 = floor(K_4 * A * B / 2^32) with a remainder: 63.4 degrees */
        {{1, 0, 0}, {1, 2, 0}, 5},
    };
    tmesh *t = tm_new();
    tm_vert(t, 0, 0, 0), tm_vert(t, 1000, 0, 0), tm_vert(t, 0, 1000, 0);
    tm_tri(t, 0, 1, 2);
    for (size_t i = 0; i < sizeof C / sizeof *C; i++) {
        memcpy(t->nrm, C[i].p, 6), memcpy(t->nrm + 3, C[i].p, 6), memcpy(t->nrm + 6, C[i].q, 6);
        qs_mesh_info a = checked(&t->m);
        if (a.spread_hist[C[i].bin] != 1) {
            print_error("pair %zu: not in bin %u\n", i, C[i].bin);
            fail();
        }
    }
    free(t);
}

/* The spread bins at their limits: normals at angles just inside and just outside each
 * limit (1, 5, 15, 30, 60, 90 degrees), from (16384, 0, 0) and a rotated one of length
 * 16384 * 1.9 (lengths do not matter). */
static void test_spread_limits(void **state)
{
    (void)state;
    static const double lim[6] = QS_MESH_SPREAD_LIMITS_DEG;
    tmesh *t = tm_new();
    tm_vert(t, 0, 0, 0), tm_vert(t, 1000, 0, 0), tm_vert(t, 0, 1000, 0);
    tm_tri(t, 0, 1, 2);
    for (int k = 0; k < 6; k++)
        for (int side = 0; side < 2; side++) {
            double deg = lim[k] + (side ? 0.05 : -0.05), r = deg * 3.14159265358979323846 / 180.0;
            t->nrm[0] = 16384, t->nrm[1] = t->nrm[2] = 0;
            memcpy(t->nrm + 3, t->nrm, 6);
            t->nrm[6] = (q1_14_t)lround(cos(r) * 31130), t->nrm[7] = (q1_14_t)lround(sin(r) * 31130);
            t->nrm[8] = 0;
            qs_mesh_info a = checked(&t->m);
            unsigned want = (unsigned)k + (unsigned)side;
            if (a.spread_hist[want] != 1) {
                print_error("spread %.2f degrees: not in bin %u\n", deg, want);
                fail();
            }
        }
    /* exactly 90 degrees: bin 5; 30 and 60 exactly (cos^2 = 3/4, 1/4: K exact): bins 3, 4 */
    t->nrm[6] = 0, t->nrm[7] = 16384;
    assert_int_equal(checked(&t->m).spread_hist[5], 1);
    t->nrm[6] = 20000, t->nrm[7] = 0; /* parallel, another length: 0 degrees */
    assert_int_equal(checked(&t->m).spread_hist[0], 1);
    t->nrm[6] = 10000, t->nrm[7] = 10000; /* 45 degrees: (30, 60] */
    assert_int_equal(checked(&t->m).spread_hist[4], 1);
    /* exactly 60 degrees: (1, 1, 0) and (0, 1, 1), cos^2 = 1/4 = K_4 / 2^32: bin 4, at its
     * limit; exactly 30 needs sqrt 3, not an integer */
    t->nrm[0] = 16384, t->nrm[1] = 16384, t->nrm[2] = 0;
    memcpy(t->nrm + 3, t->nrm, 6);
    t->nrm[6] = 0, t->nrm[7] = 16384, t->nrm[8] = 16384;
    assert_int_equal(checked(&t->m).spread_hist[4], 1);
    t->nrm[8] = 16385; /* a little more than 60 */
    assert_int_equal(checked(&t->m).spread_hist[5], 1);
    free(t);
}

static void test_colour(void **state)
{
    (void)state;
    tmesh *t = cube24(9459);
    qs_mesh_info a = checked(&t->m);
    assert_true(a.uniform_rgb); /* rgb NULL */
    t->m.rgb = t->rgb;
    for (int i = 0; i < t->m.n_vert; i++)
        t->rgb[3 * i] = 10, t->rgb[3 * i + 1] = 200, t->rgb[3 * i + 2] = 30;
    a = checked(&t->m);
    assert_true(a.uniform_rgb);
    assert_int_equal(a.rgb[0], 10);
    assert_int_equal(a.rgb[1], 200);
    assert_int_equal(a.rgb[2], 30);
    t->rgb[3 * 23 + 2] = 31; /* the last byte differs */
    a = checked(&t->m);
    assert_false(a.uniform_rgb);
    assert_int_equal(a.flags & QS_MESH_F_UNIFORM_RGB, 0);
    t->rgb[3 * 23 + 2] = 30, t->rgb[3 * 5] = 11;
    a = checked(&t->m);
    assert_false(a.uniform_rgb);
    free(t);
}

/* ---- random convex hulls ---------------------------------------------------------------- */

/* n points on a sphere of radius r (steps), the hull's triangles by brute force (a triple
 * is a face when every other point is strictly on one side; no four points coplanar, else
 * false: the caller draws again). */
static bool random_hull(tmesh *t, int n, double r)
{
    t->m.n_vert = t->m.n_tri = 0;
    for (int i = 0; i < n; i++) {
        double v[3], l;
        do {
            for (int k = 0; k < 3; k++)
                v[k] = rd(-1, 1);
            l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        } while (l < 0.1 || l > 1);
        uint16_t p = tm_vert(t, (int32_t)lround(v[0] / l * r), (int32_t)lround(v[1] / l * r),
                             (int32_t)lround(v[2] / l * r));
        for (int k = 0; k < 3; k++)
            t->nrm[3 * p + k] = (q1_14_t)lround(v[k] / l * 16384);
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            for (int k = j + 1; k < n; k++) {
                uint16_t v[3] = {(uint16_t)i, (uint16_t)j, (uint16_t)k};
                int64_t nn[3];
                cross(t->pos, v, nn);
                int pos = 0, neg = 0;
                for (int q = 0; q < n; q++) {
                    if (q == i || q == j || q == k)
                        continue;
                    int64_t d = 0;
                    for (int c = 0; c < 3; c++)
                        d += nn[c] * ((int64_t)t->pos[3 * q + c] - t->pos[3 * i + c]);
                    if (d == 0)
                        return false;
                    pos += d > 0, neg += d < 0;
                }
                if (pos == 0)
                    tm_tri(t, v[0], v[1], v[2]);
                else if (neg == 0)
                    tm_tri(t, v[0], v[2], v[1]);
            }
    return true;
}

static void test_random_hulls(void **state)
{
    (void)state;
    tmesh *t = tm_new();
    int hulls = 0, dents = 0;
    for (int run = 0; run < 60; run++) {
        int n = (int)rr(4, 24);
        double r = run % 3 == 0 ? 32767 : rd(2000, 20000);
        if (!random_hull(t, n, r)) {
            run--;
            continue;
        }
        qs_mesh_info a = checked(&t->m);
        /* every point of a point set on a sphere is on its hull: 2n - 4 triangles */
        assert_int_equal(t->m.n_tri, 2 * n - 4);
        assert_true(a.closed && a.convex);
        hulls++;
        /* mutations, each judged by the reference */
        uint16_t keep[3];
        memcpy(keep, t->idx, sizeof keep);
        uint16_t x = t->idx[1]; /* a flipped triangle */
        t->idx[1] = t->idx[2], t->idx[2] = x;
        a = checked(&t->m);
        assert_false(a.closed);
        memcpy(t->idx, keep, sizeof keep);
        t->m.n_tri--; /* a missing one */
        a = checked(&t->m);
        assert_false(a.closed);
        assert_int_equal(a.n_open_edges, 3);
        t->m.n_tri++;
        int16_t p0[3]; /* a point pulled toward the centre */
        memcpy(p0, t->pos, sizeof p0);
        for (int k = 0; k < 3; k++)
            t->pos[k] = (int16_t)(t->pos[k] / 3);
        a = checked(&t->m);
        dents += a.closed && !a.convex;
        memcpy(t->pos, p0, sizeof p0);
        /* the same hull with per-face vertices and normals (faceted, 3 vertices per triangle) */
        tmesh *f = tm_new();
        for (int i = 0; i < t->m.n_tri; i++) {
            uint16_t v[3];
            for (int j = 0; j < 3; j++) {
                const int16_t *p = t->pos + 3 * t->idx[3 * i + j];
                v[j] = tm_vert(f, p[0], p[1], p[2]);
                memcpy(f->nrm + 3 * v[j], t->nrm + 3 * t->idx[3 * i], 6);
            }
            tm_tri(f, v[0], v[1], v[2]);
        }
        a = checked(&f->m);
        assert_true(a.closed && a.convex && a.faceted);
        assert_int_equal(a.n_points, n);
        free(f);
    }
    assert_int_equal(hulls, 60);
    assert_true(dents > 20); /* most pulled-in points dent the hull */
    free(t);
}

/* ---- random soups: every result against the reference ---------------------------------- */

static void test_random_soups(void **state)
{
    (void)state;
    tmesh *t = tm_new();
    for (int run = 0; run < 400; run++) {
        int nv = (int)rr(1, 60), nt = (int)rr(0, 120), span = (int)rr(1, 6);
        int32_t lim = run % 4 == 0 ? 32767 : (int32_t)rr(1, 2000);
        t->m.n_vert = 0, t->m.n_tri = 0;
        for (int i = 0; i < nv; i++) {
            /* a few distinct values per axis: equal points, collinear triples */
            uint16_t v = tm_vert(t, rr(0, span) * lim / span - lim / 2, rr(0, span) * lim / span,
                                 rr(-span, span) * lim / span);
            for (int k = 0; k < 3; k++)
                t->nrm[3 * v + k] = (q1_14_t)(rr(0, 3) ? rr(-32768, 32767) : rr(0, 1) * 16384);
            for (int k = 0; k < 3; k++)
                t->rgb[3 * v + k] = (uint8_t)(run % 5 ? rr(0, 1) : 7);
        }
        for (int i = 0; i < nt; i++)
            tm_tri(t, (uint16_t)rr(0, nv - 1), (uint16_t)rr(0, nv - 1), (uint16_t)rr(0, nv - 1));
        t->m.rgb = run % 3 ? t->rgb : NULL;
        if (run % 7 == 0 && nt > 0) /* share some normals: flat triangles */
            for (int i = 0; i < nt; i += 2) {
                memcpy(t->nrm + 3 * t->idx[3 * i + 1], t->nrm + 3 * t->idx[3 * i], 6);
                memcpy(t->nrm + 3 * t->idx[3 * i + 2], t->nrm + 3 * t->idx[3 * i], 6);
            }
        checked(&t->m);
    }
    /* closed surfaces with shuffled triangles and rotated indices: the same answers */
    tmesh *c = cube8(-1234, 4321, false, 6);
    qs_mesh_info a0 = checked(&c->m);
    for (int run = 0; run < 50; run++) {
        for (int i = c->m.n_tri - 1; i > 0; i--) {
            int j = (int)rr(0, i);
            uint16_t tmp[3];
            memcpy(tmp, c->idx + 3 * i, 6), memcpy(c->idx + 3 * i, c->idx + 3 * j, 6), memcpy(c->idx + 3 * j, tmp, 6);
            int s = (int)rr(0, 2); /* (a, b, c) -> (b, c, a): the same triangle */
            for (; s > 0; s--) {
                uint16_t x = c->idx[3 * i];
                c->idx[3 * i] = c->idx[3 * i + 1], c->idx[3 * i + 1] = c->idx[3 * i + 2], c->idx[3 * i + 2] = x;
            }
        }
        qs_mesh_info a = checked(&c->m);
        assert_int_equal(a.flags, a0.flags);
    }
    free(c);
    free(t);
}

/* ---- arguments and the scratch ----------------------------------------------------------- */

static void test_args(void **state)
{
    (void)state;
    tmesh *t = cube24(9459);
    size_t need = QS_MESH_ANALYZE_SCRATCH_BYTES(24, 12);
    assert_int_equal(need, 4 * 24 + 12 * 12);
    assert_int_equal(QS_MESH_ANALYZE_SCRATCH_BYTES(65535, 65535), 1048560u);
    assert_int_equal(QS_MESH_ANALYZE_SCRATCH_BYTES(1089, 1984), 28164u);
    uint32_t *s = malloc(need + 8);
    qs_mesh_info a, untouched;
    memset(&a, 0x77, sizeof a);
    memcpy(&untouched, &a, sizeof a);
#define REFUSED(call, err) do { assert_int_equal(call, err); assert_memory_equal(&a, &untouched, sizeof a); } while (0)
    REFUSED(qs_mesh_analyze(NULL, s, need, &a), QS_EINVAL);
    assert_int_equal(qs_mesh_analyze(&t->m, s, need, NULL), QS_EINVAL);
    REFUSED(qs_mesh_analyze(&t->m, NULL, need, &a), QS_EINVAL);
    REFUSED(qs_mesh_analyze(&t->m, (uint8_t *)s + 2, need, &a), QS_EINVAL); /* misaligned */
    REFUSED(qs_mesh_analyze(&t->m, s, need - 1, &a), QS_ENOSPC);
    REFUSED(qs_mesh_analyze(&t->m, s, 0, &a), QS_ENOSPC);
    qs_mesh bad = t->m;
    bad.idx = NULL;
    REFUSED(qs_mesh_analyze(&bad, s, need, &a), QS_EINVAL);
    bad = t->m, bad.pos = NULL;
    REFUSED(qs_mesh_analyze(&bad, s, need, &a), QS_EINVAL);
    bad = t->m, bad.scale = 0;
    REFUSED(qs_mesh_analyze(&bad, s, need, &a), QS_ERANGE);
    uint16_t i5 = t->idx[5];
    t->idx[5] = 24; /* an index == n_vert */
    REFUSED(qs_mesh_analyze(&t->m, s, need, &a), QS_ERANGE);
    t->idx[5] = i5;
    /* m->flags is neither read nor trusted: garbage there changes nothing */
    t->m.flags = 0xFFFF;
    assert_int_equal(qs_mesh_analyze(&t->m, s, need, &a), QS_OK);
    assert_int_equal(a.flags, QS_MESH_F_ALL);
    assert_int_equal(t->m.flags, 0xFFFF);
    t->m.flags = 0;
    /* a bigger scratch is fine; the mesh's arrays are untouched */
    uint8_t before[sizeof t->pos + sizeof t->nrm + sizeof t->idx];
    memcpy(before, t->pos, sizeof t->pos), memcpy(before + sizeof t->pos, t->nrm, sizeof t->nrm);
    memcpy(before + sizeof t->pos + sizeof t->nrm, t->idx, sizeof t->idx);
    assert_int_equal(qs_mesh_analyze(&t->m, s, need + 8, &a), QS_OK);
    assert_memory_equal(before, t->pos, sizeof t->pos);
    assert_memory_equal(before + sizeof t->pos, t->nrm, sizeof t->nrm);
    assert_memory_equal(before + sizeof t->pos + sizeof t->nrm, t->idx, sizeof t->idx);
    free(s);
    /* no triangles: nothing closed, convex or faceted; the colour and the points still */
    t->m.n_tri = 0;
    a = checked(&t->m);
    assert_int_equal(a.flags, QS_MESH_F_ANALYSED | QS_MESH_F_UNIFORM_RGB);
    assert_int_equal(a.n_points, 8);
    assert_int_equal(a.n_edges, 0);
    t->m.idx = NULL; /* allowed with n_tri 0 */
    a = checked(&t->m);
    assert_int_equal(a.n_points, 8);
    /* one vertex */
    t->m.n_vert = 1;
    a = checked(&t->m);
    assert_int_equal(a.n_points, 1);
    assert_int_equal(QS_MESH_ANALYZE_SCRATCH_BYTES(1, 0), 4);
    free(t);
#undef REFUSED
}

/* The largest mesh the counts allow: 65535 vertices (many equal points), 65535 triangles,
 * the scratch at its largest (1 MiB); closed? no: a strip. Checks the counts, not the
 * reference (O(E^2) there). */
static void test_largest(void **state)
{
    (void)state;
    size_t nv = 65535, nt = 65535;
    int16_t *pos = calloc(3 * nv, sizeof *pos);
    q1_14_t *nrm = calloc(3 * nv, sizeof *nrm);
    uint16_t *idx = calloc(3 * nt, sizeof *idx);
    assert_true(pos && nrm && idx);
    for (size_t i = 0; i < nv; i++) { /* a zigzag strip along x: vertex i at (i/2, i%2, 0) */
        pos[3 * i] = (int16_t)(i / 2 - 16384), pos[3 * i + 1] = (int16_t)(i % 2 * 1000);
        nrm[3 * i + 2] = 16384;
    }
    for (size_t t = 0; t < nt; t++) {
        size_t a = t % (nv - 2);
        if (a % 2 == 0)
            idx[3 * t] = (uint16_t)a, idx[3 * t + 1] = (uint16_t)(a + 1), idx[3 * t + 2] = (uint16_t)(a + 2);
        else
            idx[3 * t] = (uint16_t)(a + 1), idx[3 * t + 1] = (uint16_t)a, idx[3 * t + 2] = (uint16_t)(a + 2);
    }
    qs_mesh m = {pos, nrm, NULL, idx, (uint16_t)nv, (uint16_t)nt, 4, 0};
    qs_mesh_info a;
    assert_int_equal(analyze(&m, &a), QS_OK);
    assert_false(a.closed);
    assert_true(a.faceted);
    assert_int_equal(a.n_points, nv);
    assert_int_equal(a.n_degenerate, 0);
    assert_int_equal(a.n_edges, 3 * nt);
    /* 65533 distinct triangles, 2 repeated (t = 65533, 65534 repeat t = 0, 1) */
    assert_int_equal(a.n_repeated_edges, 6);
    assert_int_equal(a.size_hist[9] + a.size_hist[10], nt); /* edges about 1000 steps */
    free(pos);
    free(nrm);
    free(idx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tetrahedron),   cmocka_unit_test(test_cube),
        cmocka_unit_test(test_cube_open),     cmocka_unit_test(test_cube_dented),
        cmocka_unit_test(test_convex_by_one), cmocka_unit_test(test_duplicate_and_t_junction),
        cmocka_unit_test(test_degenerate),    cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_spread_constants), cmocka_unit_test(test_spread_limits),
        cmocka_unit_test(test_colour),
        cmocka_unit_test(test_random_hulls),  cmocka_unit_test(test_random_soups),
        cmocka_unit_test(test_args),          cmocka_unit_test(test_largest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
