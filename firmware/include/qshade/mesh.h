/* SPDX-License-Identifier: MIT */
/* qshade/mesh.h - meshes as const data (flash) and the versioned binary mesh blob.
 *
 * Vertex positions are int16 steps times a per-mesh scale (model units, Q16.16 per step),
 * normals Q1.14 (unit), optional per-vertex colours, uint16 indices (3 per triangle, counter-
 * clockwise = front, as OpenGL). A mesh never owns memory: it points at const arrays, e.g.
 * a header made by `qshade-mesh IN -o OUT.h`, or into a blob held in caller storage. */
#ifndef QSHADE_MESH_H
#define QSHADE_MESH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/crc.h" /* the blob's check */
#include "qshade/err.h"
#include "qshade/fixed.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const int16_t *pos;   /* 3 per vertex: model position = pos * scale */
    const q1_14_t *nrm;   /* 3 per vertex: unit normal, Q1.14 */
    const uint8_t *rgb;   /* 3 per vertex, or NULL: the material colour is used */
    const uint16_t *idx;  /* 3 per triangle, each < n_vert */
    uint16_t n_vert;      /* 1..65535 */
    uint16_t n_tri;       /* 0..65535 */
    q16_16_t scale;       /* model units per position step, > 0; |pos * scale| < 2^31 */
    uint16_t flags;       /* QS_MESH_F_*: what an analysis found; 0 = not analysed */
} qs_mesh;

/* qs_mesh.flags: results of qs_mesh_analyze (exact meanings there). 0 means "not analysed":
 * nothing is assumed. Flags a mesh carries from a blob or a generated header are the
 * producer's claim, not checked against the arrays (only for consistency: below);
 * qs_mesh_analyze verifies them. A property bit is set only with QS_MESH_F_ANALYSED, CONVEX
 * only with CLOSED; qs_mesh_check refuses other combinations and bits above QS_MESH_F_ALL. */
#define QS_MESH_F_ANALYSED 0x0001u    /* the other bits are results, not unknowns */
#define QS_MESH_F_CLOSED 0x0002u      /* closed, consistently oriented, edge-manifold */
#define QS_MESH_F_CONVEX 0x0004u      /* closed and every vertex on or behind every face plane */
#define QS_MESH_F_FACETED 0x0008u     /* every triangle's three vertex normals are identical */
#define QS_MESH_F_UNIFORM_RGB 0x0010u /* rgb == NULL or every vertex colour the same */
#define QS_MESH_F_ALL 0x001Fu

/* Blob format (docs/mesh-blob.md), little-endian, every array on an even offset:
 *   magic "QSM1" | u16 version (1 or 2) | u16 flags | u16 n_vert | u16 n_tri |
 *   i32 scale (Q16.16) | i16 pos[3 n_vert] | i16 nrm[3 n_vert] |
 *   u8 rgb[3 n_vert] (if flag) + one zero pad byte if the flag is set and n_vert is odd |
 *   u16 idx[3 n_tri] | u32 CRC-32 (IEEE, reflected, as zlib) of every byte before it.
 * flags bit 0: has rgb; version 2 only: bits 1..5 = qs_mesh.flags bits 0..4 (analysed, closed,
 * convex, faceted, uniform rgb: QS_MESH_BLOB_F_ANALYSIS); every other bit 0. Version 1 has
 * bit 0 only and loads with m->flags = 0. Both versions have the same layout and sizes.
 * Header 16 bytes, so pos at 16, nrm at 16 + 6 n_vert, rgb at 16 + 12 n_vert, idx at
 * 16 + 12 n_vert (+ 3 n_vert + (n_vert & 1) with rgb). The blob's length must be exact. */
#define QS_MESH_BLOB_VERSION 2u    /* what writers write; qs_mesh_from_blob reads 1 and 2 */
#define QS_MESH_BLOB_HEADER_BYTES 16u
#define QS_MESH_BLOB_F_RGB 0x0001u      /* header flags: per-vertex rgb present */
#define QS_MESH_BLOB_F_ANALYSIS 0x003Eu /* header flags (version 2): qs_mesh.flags << 1 */
#define QS_MESH_BLOB_F_SHIFT 1u         /* qs_mesh.flags = (header flags & ANALYSIS) >> SHIFT */

/* Exact blob size for the given counts (header + arrays + CRC). Cannot fail. */
size_t qs_mesh_blob_bytes(uint16_t n_vert, uint16_t n_tri, bool has_rgb);

/* Point *m into blob (kept by the caller, 2-byte aligned) after checking it whole: magic,
 * version (1 or 2), flags, size, CRC, pad byte, n_vert > 0, scale > 0, |pos * scale| < 2^31,
 * every index < n_vert; m->flags = the header's analysis bits (version 1: 0), as claimed by
 * the writer (not verified: qs_mesh_analyze does). QS_EPROTO for a bad magic/version/CRC/pad
 * byte, an unknown flag bit (version 1: any but bit 0) or analysis bits that break the rules
 * of QS_MESH_F_* (a property without ANALYSED, CONVEX without CLOSED), a len other than
 * qs_mesh_blob_bytes() of its header, QS_ERANGE for a bad index, scale, position or
 * n_vert == 0, QS_EINVAL for NULL or a misaligned blob, QS_ENOTSUP on a big-endian target
 * (the arrays are used in place). Never reads outside blob[0..len-1]. n_tri == 0 gives
 * m->idx = NULL. On error *m is untouched. Time O(len). */
qs_err qs_mesh_from_blob(qs_mesh *m, const uint8_t *blob, size_t len);

/* Check a mesh: QS_EINVAL for NULL m/pos/nrm, NULL idx with n_tri > 0, or a pos/nrm/idx not
 * 2-byte aligned; QS_ERANGE for n_vert == 0, scale <= 0, |pos * scale| >= 2^31 for some
 * component, an index >= n_vert, or flags outside the rules of QS_MESH_F_* (a bit above
 * QS_MESH_F_ALL, a property without ANALYSED, CONVEX without CLOSED). rgb may be NULL.
 * O(n_vert + n_tri). */
qs_err qs_mesh_check(const qs_mesh *m);
/* As qs_mesh_check, and on QS_OK the largest |pos| component (<= 2^15: a position may be
 * -32768) into *pos_max if not NULL (what a transform's range bound needs, without a second
 * pass). */
qs_err qs_mesh_check_max(const qs_mesh *m, uint32_t *pos_max);

/* ---- analysis (firmware/src/mesh/analyze.c, docs/mesh-blob.md "Analysis") ----------------
 * What a scene may leave out for a mesh, found exactly in the mesh's integer positions (the
 * int16 steps; scale > 0 changes none of it). Vertices are welded by position: two indices
 * with equal pos[3] are the same point of the surface (a cube with per-face normals has 24
 * vertices and 8 points), so the results speak of the surface, not of the index layout. */

/* Size histogram: bin k counts the non-degenerate triangles whose longest edge, in position
 * steps (Euclidean), is in [2^k, 2^(k+1)); k = 0..16 (an edge is at most sqrt(3) * 65535 <
 * 2^17 steps, a non-degenerate triangle's at least 1). */
#define QS_MESH_SIZE_BINS 17u
/* Normal-spread histogram: a triangle's spread is the largest angle between two of its three
 * vertex normals (any length; the angle from the Q1.14 dot product d and the squared lengths
 * A, B). Bin k < 5 holds spreads <= 1, 5, 15, 30, 60 degrees: d >= 0 and d^2 * 2^32 >=
 * K_k * A * B with K_k = round(cos^2(angle) * 2^32) (4293659107, 4262342194, 4007259041,
 * 3221225472, 1073741824); bin 5: <= 90 degrees (d >= 0); bin 6: more than 90 degrees, or a
 * zero normal. A triangle whose three normals are identical is in bin 0. */
#define QS_MESH_SPREAD_BINS 7u
#define QS_MESH_SPREAD_LIMITS_DEG {1, 5, 15, 30, 60, 90} /* upper limits of bins 0..5 */

/* Caller scratch of qs_mesh_analyze, bytes: 2 per vertex (its point), 2 per vertex (the sort
 * of the positions) and 12 per triangle (its 3 directed edges as uint32 keys); at most
 * 1048560 bytes (65535 vertices and triangles). A 32 x 32 sphere (1089, 1984): 28164 bytes. */
#define QS_MESH_ANALYZE_SCRATCH_BYTES(n_vert, n_tri) \
    ((size_t)4u * (size_t)(n_vert) + (size_t)12u * (size_t)(n_tri))

typedef struct {
    uint16_t flags;         /* QS_MESH_F_ANALYSED | the QS_MESH_F_* of the properties below
                               that hold: what to store in qs_mesh.flags */
    bool closed;            /* n_tri > 0, no degenerate triangle, and every directed edge (a, b)
                               (points, welded) is matched by exactly one (b, a) and by no
                               other (a, b): n_open_edges == n_repeated_edges == 0 */
    bool convex;            /* closed, and every point p is on or behind every face plane:
                               N . (p - a) <= 0 with N = (b - a) x (c - a) of each triangle
                               (a, b, c) (front = counter-clockwise, N points out), in int64 */
    bool faceted;           /* n_tri > 0 and n_flat == n_tri: per-pixel normal interpolation
                               gains nothing (smooth: false) */
    bool uniform_rgb;       /* m->rgb == NULL, or every vertex's colour equals vertex 0's */
    uint8_t rgb[3];         /* that colour when uniform_rgb and m->rgb != NULL, else 0, 0, 0 */
    uint16_t n_points;      /* distinct vertex positions, 1..n_vert */
    uint16_t n_degenerate;  /* triangles with a repeated index or zero area (N == 0: two
                               points equal, or all three collinear): n_repeated_index +
                               n_zero_area. They draw nothing and make a mesh not closed */
    uint16_t n_repeated_index; /* triangles with two equal indices */
    uint16_t n_zero_area;      /* triangles with three distinct indices and N == 0 */
    uint16_t n_flat;        /* triangles whose three vertex normals are identical (every one
                               counted, degenerate or not) */
    uint32_t n_edges;       /* directed edges of the non-degenerate triangles: 3 per triangle */
    uint32_t n_open_edges;  /* of those, edges (a, b) with no (b, a): a hole's border, a
                               T-junction, or a neighbour wound the other way */
    uint32_t n_repeated_edges; /* edges equal to another one (beyond the first): a duplicated
                               triangle, or more than two triangles at an edge */
    uint16_t convex_tri;    /* closed but not convex: the first triangle (in index order) with
                               a point in front of its plane; else 0 */
    uint16_t convex_vert;   /* and the lowest vertex index of the first such point; else 0 */
    uint16_t size_hist[QS_MESH_SIZE_BINS];     /* longest edge, log2 position steps (above) */
    uint16_t spread_hist[QS_MESH_SPREAD_BINS]; /* normal spread, degrees (above); every
                                                  triangle, sum n_tri */
} qs_mesh_info;

/* Analyse mesh m (qs_mesh_check, but m->flags is neither read nor written) into *out: the
 * results and out->flags, for the caller to store in m->flags (e.g. for a mesh built at run
 * time, at prepare time). scratch: QS_MESH_ANALYZE_SCRATCH_BYTES(m->n_vert, m->n_tri) bytes,
 * 4-byte aligned, overwritten. QS_EINVAL for NULL m/out/scratch or a misaligned scratch, and
 * qs_mesh_check's QS_EINVAL / QS_ERANGE; QS_ENOSPC for a smaller scratch_bytes; on error *out
 * is untouched. Time: O(V log V + T log T) (heap sorts of the points and of the 3T edges, no
 * recursion) plus, only for a closed mesh, the convexity test: at most n_tri * n_points
 * int64 dot products, stopping at the first point in front (a 32 x 32 sphere: 1984 x 994).
 * Bounds: |position difference| <= 65535, |N| components < 2^33, |N . (p - a)| < 2^51. */
qs_err qs_mesh_analyze(const qs_mesh *m, void *scratch, size_t scratch_bytes, qs_mesh_info *out);

#ifdef __cplusplus
}
#endif

#endif
