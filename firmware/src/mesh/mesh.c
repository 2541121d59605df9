/* SPDX-License-Identifier: MIT */
/* mesh.c - mesh checks and the mesh blob decoder (qshade/mesh.h, docs/mesh-blob.md).
 *
 * The decoder reads the blob bytewise (header, indices, CRC) and never reads outside
 * blob[0 .. len-1]: every offset is computed from the 16-bit counts in size_t (at most
 * qs_mesh_blob_bytes(65535, 65535, true) = 1376256 bytes, no overflow even for a 32-bit
 * size_t) and compared with len before the first access past the header. The arrays are not
 * copied: m->pos etc. point into the blob, which is why the blob must be 2-byte aligned (each
 * array offset is even by construction of the format, see the padding byte after rgb) and why
 * a big-endian target gets QS_ENOTSUP (the in-blob int16 are little-endian). */
#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qshade/err.h"
#include "qshade/crc.h"
#include "qshade/mesh.h"
#include "mesh_int.h"

#if defined(__BYTE_ORDER__) && defined(__ORDER_BIG_ENDIAN__)
#if __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
#define QS_MESH_BIG_ENDIAN 1
#endif
#endif

#define MAGIC0 0x51u /* 'Q' */
#define MAGIC1 0x53u /* 'S' */
#define MAGIC2 0x4Du /* 'M' */
#define MAGIC3 0x31u /* '1' */
#define FLAG_RGB QS_MESH_BLOB_F_RGB
#define CRC_BYTES 4u

/* Byte offsets of the arrays inside a blob (docs/mesh-blob.md). All even. */
typedef struct {
    size_t pos, nrm, rgb, idx, crc, total;
} blob_layout;

/* Bound: n_vert, n_tri <= 65535, so every offset is <= 1376256 (fits any size_t >= 32 bit). */
static void layout(uint16_t n_vert, uint16_t n_tri, bool has_rgb, blob_layout *l)
{
    size_t nv = n_vert, nt = n_tri;
    l->pos = QS_MESH_BLOB_HEADER_BYTES;
    l->nrm = l->pos + 6u * nv;
    l->rgb = l->nrm + 6u * nv;
    /* rgb: 3 bytes per vertex, then one zero padding byte if 3*n_vert is odd (n_vert odd), so
     * idx starts on an even offset. */
    l->idx = has_rgb ? l->rgb + 3u * nv + (nv & 1u) : l->rgb;
    l->crc = l->idx + 6u * nt;
    l->total = l->crc + CRC_BYTES;
}

size_t qs_mesh_blob_bytes(uint16_t n_vert, uint16_t n_tri, bool has_rgb)
{
    blob_layout l;
    layout(n_vert, n_tri, has_rgb, &l);
    return l.total;
}

static uint16_t rd16(const uint8_t *p)
{
    return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
}

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

/* |pos * scale| < 2^31 for every component: max |pos| (<= 32768) times scale (< 2^31) in
 * 64 bits (< 2^47, no overflow). O(n_vert). */
static uint32_t pos_max_abs(const int16_t *pos, uint16_t n_vert)
{
    uint32_t maxabs = 0;
    for (size_t i = 0; i < 3u * (size_t)n_vert; i++) {
        int32_t v = pos[i];
        uint32_t a = (uint32_t)(v < 0 ? -v : v);
        if (a > maxabs)
            maxabs = a;
    }
    return maxabs;
}

bool qs_mesh_flags_valid(uint16_t flags)
{
    if (flags & (uint16_t)~QS_MESH_F_ALL)
        return false;
    if (flags != 0u && !(flags & QS_MESH_F_ANALYSED))
        return false; /* a result without an analysis */
    if ((flags & QS_MESH_F_CONVEX) && !(flags & QS_MESH_F_CLOSED))
        return false; /* convex is defined for closed meshes only */
    return true;
}

qs_err qs_mesh_check_arrays(const qs_mesh *m, uint32_t *pos_max)
{
    if (!m || !m->pos || !m->nrm || (!m->idx && m->n_tri != 0u))
        return QS_EINVAL;
    /* A pointer that is not 2-byte aligned cannot be dereferenced as int16 on a Cortex-M0+. */
    if (((uintptr_t)m->pos & 1u) || ((uintptr_t)m->nrm & 1u) || ((uintptr_t)m->idx & 1u))
        return QS_EINVAL;
    if (m->n_vert == 0u || m->scale <= 0)
        return QS_ERANGE;
    /* Bound: 3 * 65535 indices. */
    for (size_t i = 0; i < 3u * (size_t)m->n_tri; i++)
        if (m->idx[i] >= m->n_vert)
            return QS_ERANGE;
    uint32_t maxabs = pos_max_abs(m->pos, m->n_vert);
    if ((uint64_t)maxabs * (uint64_t)(uint32_t)m->scale >= ((uint64_t)1 << 31))
        return QS_ERANGE;
    if (pos_max)
        *pos_max = maxabs;
    return QS_OK;
}

qs_err qs_mesh_check_max(const qs_mesh *m, uint32_t *pos_max)
{
    uint32_t maxabs;
    qs_err e = qs_mesh_check_arrays(m, &maxabs);
    if (e != QS_OK)
        return e;
    if (!qs_mesh_flags_valid(m->flags))
        return QS_ERANGE;
    if (pos_max)
        *pos_max = maxabs;
    return QS_OK;
}

qs_err qs_mesh_check(const qs_mesh *m)
{
    return qs_mesh_check_max(m, 0);
}

qs_err qs_mesh_from_blob(qs_mesh *m, const uint8_t *blob, size_t len)
{
    if (!m || !blob)
        return QS_EINVAL;
    if ((uintptr_t)blob & 1u)
        return QS_EINVAL;
#ifdef QS_MESH_BIG_ENDIAN
    (void)len;
    return QS_ENOTSUP; /* the arrays are little-endian and used in place */
#else
    if (len < QS_MESH_BLOB_HEADER_BYTES + CRC_BYTES)
        return QS_EPROTO;
    /* Header: 16 bytes, all inside blob (len >= 20 checked above). */
    if (blob[0] != MAGIC0 || blob[1] != MAGIC1 || blob[2] != MAGIC2 || blob[3] != MAGIC3)
        return QS_EPROTO;
    uint16_t version = rd16(blob + 4);
    if (version != 1u && version != 2u)
        return QS_EPROTO;
    uint16_t flags = rd16(blob + 6);
    uint16_t known = version == 1u ? FLAG_RGB : (uint16_t)(FLAG_RGB | QS_MESH_BLOB_F_ANALYSIS);
    if (flags & (uint16_t)~known)
        return QS_EPROTO; /* unknown flag bits: a newer writer */
    bool has_rgb = (flags & FLAG_RGB) != 0u;
    uint16_t mesh_flags = (uint16_t)((flags & QS_MESH_BLOB_F_ANALYSIS) >> QS_MESH_BLOB_F_SHIFT);
    if (!qs_mesh_flags_valid(mesh_flags))
        return QS_EPROTO; /* analysis bits no analysis can give */
    uint16_t n_vert = rd16(blob + 8);
    uint16_t n_tri = rd16(blob + 10);
    int32_t scale = (int32_t)rd32(blob + 12);

    blob_layout l;
    layout(n_vert, n_tri, has_rgb, &l);
    if (len != l.total)
        return QS_EPROTO; /* truncated, or trailing bytes */
    /* From here on every access is below l.total == len. */
    if (qs_crc32(blob, l.crc) != rd32(blob + l.crc))
        return QS_EPROTO;
    if (has_rgb && (n_vert & 1u) && blob[l.idx - 1u] != 0u)
        return QS_EPROTO; /* the padding byte must be zero */
    if (n_vert == 0u || scale <= 0)
        return QS_ERANGE;
    /* Indices read bytewise (little-endian), 3 * n_tri <= 196605 of them. */
    for (size_t i = 0; i < 3u * (size_t)n_tri; i++)
        if (rd16(blob + l.idx + 2u * i) >= n_vert)
            return QS_ERANGE;

    /* Every offset is even and blob is 2-byte aligned, so these pointers are aligned. The
     * void * step keeps -Wcast-align quiet on strict-alignment targets; alignment was checked. */
    const int16_t *pos = (const int16_t *)(const void *)(blob + l.pos);
    if ((uint64_t)pos_max_abs(pos, n_vert) * (uint64_t)(uint32_t)scale >= ((uint64_t)1 << 31))
        return QS_ERANGE;

    /* Field by field: a struct assignment may become a memcpy call. */
    m->pos = pos;
    m->nrm = (const q1_14_t *)(const void *)(blob + l.nrm);
    m->rgb = has_rgb ? blob + l.rgb : NULL;
    m->idx = n_tri ? (const uint16_t *)(const void *)(blob + l.idx) : NULL;
    m->n_vert = n_vert;
    m->n_tri = n_tri;
    m->scale = scale;
    m->flags = mesh_flags;
    return QS_OK;
#endif
}
