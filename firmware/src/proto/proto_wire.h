/* SPDX-License-Identifier: MIT */
/* proto_wire.h - little-endian field access for the protocol codecs (internal). Bytewise, so
 * no alignment is needed and the code is the same on any byte order. */
#ifndef QSHADE_PROTO_WIRE_H
#define QSHADE_PROTO_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/config.h"

#define QS_WIRE_I24_MAX 8388607       /* 2^23 - 1 */
#define QS_WIRE_I24_NAN (-8388608)    /* -2^23: reserved */
#define QS_WIRE_DRAW_BYTES 63u        /* MESH_DRAW payload: 3 + 36 + 12 + 12 */

static inline uint16_t qs_wire_u16(const uint8_t *p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static inline int16_t qs_wire_i16(const uint8_t *p)
{
    uint16_t u = qs_wire_u16(p);
    return (int16_t)(u >= 0x8000u ? (int32_t)u - 65536 : (int32_t)u);
}
static inline uint32_t qs_wire_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline int32_t qs_wire_i32(const uint8_t *p)
{
    uint32_t u = qs_wire_u32(p);
    return u >= 0x80000000u ? (int32_t)(u - 0x80000000u) + INT32_MIN : (int32_t)u;
}
static inline int32_t qs_wire_i24(const uint8_t *p)
{
    int32_t u = (int32_t)((uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16));
    return u >= 0x800000 ? u - 0x1000000 : u;
}
static inline void qs_wire_put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static inline void qs_wire_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}
/* v in [-2^23, 2^23 - 1] */
static inline void qs_wire_put_i24(uint8_t *p, int32_t v)
{
    uint32_t u = (uint32_t)v;
    p[0] = (uint8_t)u;
    p[1] = (uint8_t)(u >> 8);
    p[2] = (uint8_t)(u >> 16);
}
/* Copy n bytes (a byte loop gcc may not turn into memcpy: freestanding). O(n). In codec.c;
 * not inline, since inlining would drop QS_NO_LIBC_IDIOMS. */
void qs_wire_copy(void *d, const void *s, size_t n);

#endif
