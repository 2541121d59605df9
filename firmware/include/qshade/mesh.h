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
} qs_mesh;

/* Blob format (docs/mesh-blob.md), little-endian, every array on an even offset:
 *   magic "QSM1" | u16 version (1) | u16 flags (bit0: has rgb; others 0) | u16 n_vert |
 *   u16 n_tri | i32 scale (Q16.16) | i16 pos[3 n_vert] | i16 nrm[3 n_vert] |
 *   u8 rgb[3 n_vert] (if flag) + one zero pad byte if the flag is set and n_vert is odd |
 *   u16 idx[3 n_tri] | u32 CRC-32 (IEEE, reflected, as zlib) of every byte before it.
 * Header 16 bytes, so pos at 16, nrm at 16 + 6 n_vert, rgb at 16 + 12 n_vert, idx at
 * 16 + 12 n_vert (+ 3 n_vert + (n_vert & 1) with rgb). The blob's length must be exact. */
#define QS_MESH_BLOB_VERSION 1u
#define QS_MESH_BLOB_HEADER_BYTES 16u

/* Exact blob size for the given counts (header + arrays + CRC). Cannot fail. */
size_t qs_mesh_blob_bytes(uint16_t n_vert, uint16_t n_tri, bool has_rgb);

/* Point *m into blob (kept by the caller, 2-byte aligned) after checking it whole: magic,
 * version, flags, size, CRC, pad byte, n_vert > 0, scale > 0, |pos * scale| < 2^31, every
 * index < n_vert. QS_EPROTO for a bad magic/version/flags/CRC/pad byte or a len other than
 * qs_mesh_blob_bytes() of its header, QS_ERANGE for a bad index, scale, position or
 * n_vert == 0, QS_EINVAL for NULL or a misaligned blob, QS_ENOTSUP on a big-endian target
 * (the arrays are used in place). Never reads outside blob[0..len-1]. n_tri == 0 gives
 * m->idx = NULL. On error *m is untouched. Time O(len). */
qs_err qs_mesh_from_blob(qs_mesh *m, const uint8_t *blob, size_t len);

/* Check a mesh: QS_EINVAL for NULL m/pos/nrm, NULL idx with n_tri > 0, or a pos/nrm/idx not
 * 2-byte aligned; QS_ERANGE for n_vert == 0, scale <= 0, |pos * scale| >= 2^31 for some
 * component, or an index >= n_vert. rgb may be NULL. O(n_vert + n_tri). */
qs_err qs_mesh_check(const qs_mesh *m);
/* As qs_mesh_check, and on QS_OK the largest |pos| component (<= 2^15: a position may be
 * -32768) into *pos_max if not NULL (what a transform's range bound needs, without a second
 * pass). */
qs_err qs_mesh_check_max(const qs_mesh *m, uint32_t *pos_max);

#ifdef __cplusplus
}
#endif

#endif
