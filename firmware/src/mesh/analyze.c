/* SPDX-License-Identifier: MIT */
/* analyze.c - qs_mesh_analyze (qshade/mesh.h): closed, convex, faceted, uniform colour, the
 * degenerate triangles and two histograms, exact in the mesh's int16 positions.
 *
 * Scratch (QS_MESH_ANALYZE_SCRATCH_BYTES, 4-byte aligned), at byte offsets 0, 2V and 4V:
 *   point[V]  uint16: each vertex's point, the lowest vertex index with the same position
 *   order[V]  uint16: the vertex indices sorted by position (x, then y, then z)
 *   key[3T]   uint32: the directed edges point(a) << 16 | point(b) of the non-degenerate
 *             triangles, sorted; (a, b) is matched by (b, a) when the reversed key is there.
 * Both sorts are heap sorts: in place, no recursion, O(n log n) comparisons for any input.
 *
 * Integer bounds (positions int16): a position difference is at most 65535 in magnitude, a
 * product of two < 2^32 (int64), a component of N = (b - a) x (c - a) < 2^33, N . (p - a) <
 * 3 * 2^33 * 2^16 < 2^51, a squared edge < 3 * 2^32. Normals Q1.14 (any int16): a product of
 * two components <= 2^30, a dot product |d| <= 3 * 2^30 < 2^32 (int64), a squared length
 * <= 3 * 2^30 < 2^32 (uint32), the product of two squared lengths < 9 * 2^60 < 2^64 and
 * d^2 <= that (Cauchy-Schwarz); the spread test compares d^2 * 2^32 with K * A * B as 96-bit
 * numbers built from 32 x 32 -> 64 bit products. */
#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qshade/err.h"
#include "qshade/mesh.h"
#include "mesh_int.h"

/* round(cos^2(a) * 2^32) for a = 1, 5, 15, 30, 60 degrees: the limits of spread bins 0..4 */
static const uint32_t SPREAD_K[5] = {4293659107u, 4262342194u, 4007259041u, 3221225472u,
                                     1073741824u};

/* Lexicographic order of the positions of vertices i and j: <0, 0, >0. */
static int pos_cmp(const int16_t *pos, uint16_t i, uint16_t j)
{
    const int16_t *a = pos + 3u * (size_t)i, *b = pos + 3u * (size_t)j;
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* Heap sort of vertex indices by position. Bound: n <= 65535, about 2 n log2 n comparisons. */
static void sift_points(const int16_t *pos, uint16_t *a, size_t root, size_t n)
{
    for (;;) {
        size_t child = 2u * root + 1u;
        if (child >= n)
            return;
        if (child + 1u < n && pos_cmp(pos, a[child], a[child + 1u]) < 0)
            child++;
        if (pos_cmp(pos, a[root], a[child]) >= 0)
            return;
        uint16_t t = a[root];
        a[root] = a[child];
        a[child] = t;
        root = child;
    }
}

static void sort_points(const int16_t *pos, uint16_t *a, size_t n)
{
    for (size_t i = n / 2u; i-- > 0u;)
        sift_points(pos, a, i, n);
    for (size_t end = n; end-- > 1u;) {
        uint16_t t = a[0];
        a[0] = a[end];
        a[end] = t;
        sift_points(pos, a, 0, end);
    }
}

/* Heap sort of edge keys. Bound: n <= 3 * 65535. */
static void sift_keys(uint32_t *a, size_t root, size_t n)
{
    for (;;) {
        size_t child = 2u * root + 1u;
        if (child >= n)
            return;
        if (child + 1u < n && a[child] < a[child + 1u])
            child++;
        if (a[root] >= a[child])
            return;
        uint32_t t = a[root];
        a[root] = a[child];
        a[child] = t;
        root = child;
    }
}

static void sort_keys(uint32_t *a, size_t n)
{
    for (size_t i = n / 2u; i-- > 0u;)
        sift_keys(a, i, n);
    for (size_t end = n; end-- > 1u;) {
        uint32_t t = a[0];
        a[0] = a[end];
        a[end] = t;
        sift_keys(a, 0, end);
    }
}

/* Whether key is in the sorted a[0..n-1]. O(log n). */
static bool has_key(const uint32_t *a, size_t n, uint32_t key)
{
    size_t lo = 0, hi = n; /* the answer is in [lo, hi) */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2u;
        if (a[mid] < key)
            lo = mid + 1u;
        else if (a[mid] > key)
            hi = mid;
        else
            return true;
    }
    return false;
}

/* Face normal N = (b - a) x (c - a) of vertices ia, ib, ic; each component < 2^33 (see the
 * top). */
static void face_normal(const int16_t *pos, uint16_t ia, uint16_t ib, uint16_t ic, int64_t n[3])
{
    const int16_t *a = pos + 3u * (size_t)ia, *b = pos + 3u * (size_t)ib, *c = pos + 3u * (size_t)ic;
    int32_t u[3], w[3];
    for (int k = 0; k < 3; k++) {
        u[k] = (int32_t)b[k] - (int32_t)a[k];
        w[k] = (int32_t)c[k] - (int32_t)a[k];
    }
    n[0] = (int64_t)u[1] * w[2] - (int64_t)u[2] * w[1];
    n[1] = (int64_t)u[2] * w[0] - (int64_t)u[0] * w[2];
    n[2] = (int64_t)u[0] * w[1] - (int64_t)u[1] * w[0];
}

/* Squared distance of vertices i and j, position steps^2, < 3 * 2^32. */
static uint64_t dist2(const int16_t *pos, uint16_t i, uint16_t j)
{
    uint64_t s = 0;
    for (int k = 0; k < 3; k++) {
        int32_t d = (int32_t)pos[3u * (size_t)i + (size_t)k] - (int32_t)pos[3u * (size_t)j + (size_t)k];
        s += (uint64_t)((int64_t)d * d);
    }
    return s;
}

/* Size bin of a squared longest edge l2 >= 1: floor(log2 sqrt(l2)) = floor(log2 l2) / 2,
 * 0..16 (l2 < 3 * 2^32 < 2^34). */
static unsigned size_bin(uint64_t l2)
{
    unsigned lg = 0;
    while (l2 >> 1) {
        l2 >>= 1;
        lg++;
    }
    return lg / 2u;
}

/* d2 * 2^32 >= k * ab, exactly (96-bit values as hi * 2^32 + lo). k * ab_hi <= (2^32 - 1)^2
 * and the carry < 2^32, so hi fits in 64 bits. */
static bool ge_scaled(uint64_t d2, uint32_t k, uint64_t ab)
{
    uint64_t lo = (uint64_t)k * (ab & 0xFFFFFFFFu);
    uint64_t hi = (uint64_t)k * (ab >> 32) + (lo >> 32);
    return d2 > hi || (d2 == hi && (lo & 0xFFFFFFFFu) == 0u);
}

/* Spread bin (qshade/mesh.h, QS_MESH_SPREAD_BINS) of the angle between normals p and q. */
static unsigned pair_spread_bin(const q1_14_t *p, const q1_14_t *q)
{
    int64_t d = 0;
    uint32_t a = 0, b = 0;
    for (int k = 0; k < 3; k++) {
        d += (int32_t)p[k] * (int32_t)q[k]; /* each product |.| <= 2^30 */
        a += (uint32_t)((int32_t)p[k] * (int32_t)p[k]);
        b += (uint32_t)((int32_t)q[k] * (int32_t)q[k]);
    }
    if (a == 0u || b == 0u || d < 0)
        return QS_MESH_SPREAD_BINS - 1u; /* no direction, or more than 90 degrees */
    uint64_t d2 = (uint64_t)d * (uint64_t)d, ab = (uint64_t)a * b;
    for (unsigned k = 0; k < 5u; k++)
        if (ge_scaled(d2, SPREAD_K[k], ab))
            return k;
    return 5u; /* d >= 0: at most 90 degrees */
}

static bool same_normal(const q1_14_t *p, const q1_14_t *q)
{
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
}

qs_err qs_mesh_analyze(const qs_mesh *m, void *scratch, size_t scratch_bytes, qs_mesh_info *out)
{
    if (!m || !out)
        return QS_EINVAL;
    qs_err e = qs_mesh_check_arrays(m, 0);
    if (e != QS_OK)
        return e;
    if (!scratch || ((uintptr_t)scratch & 3u))
        return QS_EINVAL;
    if (scratch_bytes < QS_MESH_ANALYZE_SCRATCH_BYTES(m->n_vert, m->n_tri))
        return QS_ENOSPC;
    /* From here on nothing fails: *out is written as the results come. */
    const size_t nv = m->n_vert, nt = m->n_tri;
    const int16_t *pos = m->pos;
    const q1_14_t *nrm = m->nrm;
    uint16_t *point = (uint16_t *)scratch, *order = point + nv;
    uint32_t *key = (uint32_t *)(void *)(order + nv); /* byte offset 4 nv: 4-byte aligned */

    /* Weld: sort the vertices by position, give each run of equal positions its lowest index. */
    for (size_t i = 0; i < nv; i++)
        order[i] = (uint16_t)i;
    sort_points(pos, order, nv);
    size_t n_points = 0;
    for (size_t s = 0; s < nv;) {
        size_t end = s + 1u;
        uint16_t low = order[s];
        while (end < nv && pos_cmp(pos, order[s], order[end]) == 0) {
            if (order[end] < low)
                low = order[end];
            end++;
        }
        for (size_t k = s; k < end; k++)
            point[order[k]] = low;
        n_points++;
        s = end;
    }

    /* One pass over the triangles: normals, degeneracy, size, edge keys. */
    for (unsigned k = 0; k < QS_MESH_SIZE_BINS; k++)
        out->size_hist[k] = 0;
    for (unsigned k = 0; k < QS_MESH_SPREAD_BINS; k++)
        out->spread_hist[k] = 0;
    size_t n_rep = 0, n_zero = 0, n_flat = 0, n_keys = 0;
    for (size_t t = 0; t < nt; t++) {
        const uint16_t *v = m->idx + 3u * t;
        const q1_14_t *na = nrm + 3u * (size_t)v[0], *nb = nrm + 3u * (size_t)v[1],
                      *nc = nrm + 3u * (size_t)v[2];
        if (same_normal(na, nb) && same_normal(na, nc)) {
            n_flat++;
            out->spread_hist[0]++;
        } else {
            unsigned bin = pair_spread_bin(na, nb), b2 = pair_spread_bin(nb, nc),
                     b3 = pair_spread_bin(na, nc);
            bin = b2 > bin ? b2 : bin;
            bin = b3 > bin ? b3 : bin;
            out->spread_hist[bin]++;
        }
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            n_rep++;
            continue;
        }
        int64_t n[3];
        face_normal(pos, v[0], v[1], v[2], n);
        if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
            n_zero++; /* two points equal, or three collinear */
            continue;
        }
        uint64_t l2 = dist2(pos, v[0], v[1]), l;
        if ((l = dist2(pos, v[1], v[2])) > l2)
            l2 = l;
        if ((l = dist2(pos, v[2], v[0])) > l2)
            l2 = l;
        out->size_hist[size_bin(l2)]++;
        uint32_t pa = point[v[0]], pb = point[v[1]], pc = point[v[2]];
        key[n_keys++] = pa << 16 | pb;
        key[n_keys++] = pb << 16 | pc;
        key[n_keys++] = pc << 16 | pa;
    }

    /* Edges: a repeated key is a second (a, b); a key whose reverse is absent is open. */
    sort_keys(key, n_keys);
    size_t n_open = 0, n_repeated = 0;
    for (size_t i = 0; i < n_keys; i++) {
        if (i > 0u && key[i] == key[i - 1u])
            n_repeated++;
        uint32_t rev = key[i] << 16 | key[i] >> 16;
        if (!has_key(key, n_keys, rev))
            n_open++;
    }
    bool closed = nt > 0u && n_rep == 0u && n_zero == 0u && n_open == 0u && n_repeated == 0u;

    /* Convex: only for a closed mesh (so every triangle has N != 0); every point against every
     * face plane, stopping at the first point in front. */
    bool convex = closed;
    uint16_t bad_tri = 0, bad_vert = 0;
    for (size_t t = 0; convex && t < nt; t++) {
        const uint16_t *v = m->idx + 3u * t;
        int64_t n[3];
        face_normal(pos, v[0], v[1], v[2], n);
        const int16_t *a = pos + 3u * (size_t)v[0];
        for (size_t p = 0; p < nv; p++) {
            if (point[p] != p)
                continue; /* a copy of a lower vertex's position */
            const int16_t *q = pos + 3u * p;
            int64_t dot = n[0] * ((int32_t)q[0] - a[0]) + n[1] * ((int32_t)q[1] - a[1]) +
                          n[2] * ((int32_t)q[2] - a[2]);
            if (dot > 0) {
                convex = false;
                bad_tri = (uint16_t)t;
                bad_vert = (uint16_t)p;
                break;
            }
        }
    }

    /* Colour: rgb NULL (the material's) or every vertex as vertex 0. */
    bool uniform = true;
    if (m->rgb)
        for (size_t i = 3; i < 3u * nv && uniform; i++)
            uniform = m->rgb[i] == m->rgb[i % 3u];

    bool faceted = nt > 0u && n_flat == nt;
    out->closed = closed;
    out->convex = convex;
    out->faceted = faceted;
    out->uniform_rgb = uniform;
    for (int k = 0; k < 3; k++)
        out->rgb[k] = uniform && m->rgb ? m->rgb[k] : 0u;
    out->n_points = (uint16_t)n_points;
    out->n_degenerate = (uint16_t)(n_rep + n_zero);
    out->n_repeated_index = (uint16_t)n_rep;
    out->n_zero_area = (uint16_t)n_zero;
    out->n_flat = (uint16_t)n_flat;
    out->n_edges = (uint32_t)n_keys;
    out->n_open_edges = (uint32_t)n_open;
    out->n_repeated_edges = (uint32_t)n_repeated;
    out->convex_tri = bad_tri;
    out->convex_vert = bad_vert;
    out->flags = (uint16_t)(QS_MESH_F_ANALYSED | (closed ? QS_MESH_F_CLOSED : 0u) |
                            (convex ? QS_MESH_F_CONVEX : 0u) | (faceted ? QS_MESH_F_FACETED : 0u) |
                            (uniform ? QS_MESH_F_UNIFORM_RGB : 0u));
    return QS_OK;
}
