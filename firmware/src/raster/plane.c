/* SPDX-License-Identifier: MIT */
/* Exact plane fitting for linear attributes (see qs_plane in qshade/raster.h).
 *
 * With sorted vertices P0, P1, P2, e1 = P1 - P0, e2 = P2 - P0 (sub-pixel units),
 * det = e1 x e2 and D1 = val1 - val0, D2 = val2 - val0:
 *   V(p) = val0 + (gx * d.x + gy * d.y) / det,   d = p - P0,
 *   gx = D1*e2.y - D2*e1.y,   gy = D2*e1.x - D1*e2.x.
 * Bounds: |D| < 2^31, |e| < 2^21 -> |gx|, |gy| < 2^53; |d| < 2^21 -> the numerator can
 * reach 2^75, so it is formed in 128 bits when it does not fit 62 (huge triangles only). */
#include "qshade/raster.h"

#include "qshade/config.h"
#include "../fixed/divlu.h" /* inline: a call per division would cost as much again */
#include "qshade/fb.h"

typedef struct { uint64_t hi, lo; } u128;

static uint64_t abs64(int64_t v) { return v < 0 ? 0u - (uint64_t)v : (uint64_t)v; }

static u128 mul64(uint64_t a, uint64_t b)
{
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    u128 r;
    r.lo = (mid << 32) | (p00 & 0xffffffffu);
    r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    return r;
}

static u128 add128(u128 a, u128 b)
{
    u128 r = {a.hi + b.hi, a.lo + b.lo};
    r.hi += r.lo < a.lo;
    return r;
}

static u128 sub128(u128 a, u128 b) /* a >= b */
{
    u128 r = {a.hi - b.hi, a.lo - b.lo};
    r.hi -= a.lo < b.lo;
    return r;
}

static bool ge128(u128 a, u128 b) { return a.hi > b.hi || (a.hi == b.hi && a.lo >= b.lo); }

/* Low 32 bits of rn(|n| / d) for d < 2^44: long division in 16-bit digits, rem < 2^44 so
 * (rem << 16 | digit) < 2^60 stays in uint64. Ties round away from zero. */
static uint32_t div128_rn_low32(u128 n, uint64_t d)
{
    uint64_t rem = 0, q = 0;
    for (int k = 7; k >= 0; k--) {
        uint64_t word = k >= 4 ? n.hi : n.lo;
        uint64_t digit = (word >> ((k & 3) * 16)) & 0xffffu;
        uint64_t cur = (rem << 16) | digit;
        q = (q << 16) | (cur / d); /* only the low 64 bits of q are kept: enough */
        rem = cur % d;
    }
    if (2 * rem >= d) q++;
    return (uint32_t)q;
}

/* 32-bit targets: the 64/32 divisions of the planes by divlu (two 32-bit divides)
 * when the configuration asks for it, else libgcc's 64-bit division (smaller). */
#if UINTPTR_MAX <= 0xFFFFFFFFu && QS_CFG_RASTER_PLANE_DIVLU
#define QS_PLANE_DIVLU 1
#else
#define QS_PLANE_DIVLU 0
#endif

/* rn(mag / d) modulo 2^32 for d > 0, ties away from zero. */
static uint32_t udiv_rn_low32(uint64_t mag, uint64_t d)
{
#if QS_PLANE_DIVLU
    if (d <= 0xFFFFFFFFu && (mag >> 32) < d) { /* every triangle of a 2048 px viewport */
        uint32_t r, q = qs_divlu((uint32_t)(mag >> 32), (uint32_t)mag, (uint32_t)d, &r);
        return q + (r >= (uint32_t)d - r); /* 2r >= d without overflow */
    }
#endif
    uint64_t q = mag / d, r = mag % d;
    return (uint32_t)(q + (2 * r >= d));
}

/* rn(n / d) modulo 2^32 for |n| < 2^62, 0 < d < 2^62: the common case of every plane. */
static inline uint32_t div_rn_mod32(int64_t n, int64_t d)
{
    uint32_t q = udiv_rn_low32(abs64(n), (uint64_t)d);
    return n < 0 ? 0u - q : q;
}

/* rn((a1*b1 + a2*b2) / d) modulo 2^32, d > 0, |a| < 2^63, |b| < 2^63. */
static uint32_t lin2_div_rn_mod32(int64_t a1, int64_t b1, int64_t a2, int64_t b2, int64_t d)
{
    const int64_t A = (int64_t)1 << 40, B = (int64_t)1 << 21;
    if (a1 > -A && a1 < A && a2 > -A && a2 < A && b1 > -B && b1 < B && b2 > -B && b2 < B) {
        /* common case (any triangle within a 2048 px viewport): products < 2^61, sum < 2^62 */
        return div_rn_mod32(a1 * b1 + a2 * b2, d);
    }
    u128 p1 = mul64(abs64(a1), abs64(b1)), p2 = mul64(abs64(a2), abs64(b2));
    bool neg1 = (a1 < 0) != (b1 < 0), neg2 = (a2 < 0) != (b2 < 0);
    u128 mag;
    bool neg;
    if (neg1 == neg2) {
        mag = add128(p1, p2);
        neg = neg1;
    } else if (ge128(p1, p2)) {
        mag = sub128(p1, p2);
        neg = neg1;
    } else {
        mag = sub128(p2, p1);
        neg = neg2;
    }
    uint32_t q;
    if (mag.hi == 0 && mag.lo < ((uint64_t)1 << 62)) {
        /* fast path: every triangle that fits a 2048 px viewport lands here */
        q = udiv_rn_low32(mag.lo, (uint64_t)d);
    } else {
        q = div128_rn_low32(mag, (uint64_t)d);
    }
    return neg ? 0u - q : q;
}

static int32_t clamp32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : v > hi ? hi : v; }

void qs_plane_basis_init(qs_plane_basis *b, const qs_raster_tri *t)
{
    const qs_pt_q4 *v = t->v;
    /* |coordinates| <= 2^19 (28.4 triangles: planes fit no finer ones): differences < 2^20 */
    int32_t e1x = v[1].x_q4 - v[0].x_q4, e1y = v[1].y_q4 - v[0].y_q4;
    int32_t e2x = v[2].x_q4 - v[0].x_q4, e2y = v[2].y_q4 - v[0].y_q4;
    int64_t det = t->det_q8; /* e1 x e2: the raster's own */
    if (det < 0) det = -det, e1x = -e1x, e1y = -e1y, e2x = -e2x, e2y = -e2y;
    b->e1x = e1x, b->e1y = e1y, b->e2x = e2x, b->e2y = e2y, b->det = det;
    /* reference pixel: the top vertex's pixel clamped into [0, 2048)^2. Not into the clip: the
     * values must not depend on the band, or banded frames would differ from full ones. Every
     * pixel of any viewport is then within 2047 px of it on each axis (the bound in raster.h). */
    b->ref_x = clamp32(v[0].x_q4 >> QS_SUBPIXEL_BITS, 0, QS_FB_MAX_DIM - 1);
    b->ref_y = clamp32(v[0].y_q4 >> QS_SUBPIXEL_BITS, 0, QS_FB_MAX_DIM - 1);
    b->ox = b->ref_x * QS_SUBPIXEL_ONE + QS_SUBPIXEL_ONE / 2 - v[0].x_q4; /* |.| < 2^20 */
    b->oy = b->ref_y * QS_SUBPIXEL_ONE + QS_SUBPIXEL_ONE / 2 - v[0].y_q4;
    for (int k = 0; k < 3; k++) b->order[k] = t->order[k];
}


void qs_plane_fit(qs_plane *p, const qs_plane_basis *b, const int32_t val[3])
{
    int64_t v0 = val[b->order[0]];
    int64_t d1 = (int64_t)val[b->order[1]] - v0, d2 = (int64_t)val[b->order[2]] - v0;
    /* with the basis' signs the gradients of a positive determinant: |g| < 2^53 */
    int64_t gx = d1 * b->e2y - d2 * b->e1y, gy = d2 * b->e1x - d1 * b->e2x;
    p->ref_x = b->ref_x;
    p->ref_y = b->ref_y;
#if !defined(__OPTIMIZE_SIZE__) /* -Os: the general path alone (it has the same fast case) */
    const int64_t A = (int64_t)1 << 40;
    if (gx > -A && gx < A && gy > -A && gy < A) {
        /* every triangle within a 2048 px viewport: |g o| < 2^61, the sum < 2^62, 16 g < 2^44 */
        p->v_ref = (uint32_t)v0 + div_rn_mod32(gx * b->ox + gy * b->oy, b->det);
        p->dx = div_rn_mod32(gx * QS_SUBPIXEL_ONE, b->det);
        p->dy = div_rn_mod32(gy * QS_SUBPIXEL_ONE, b->det);
        return;
    }
#endif
    p->v_ref = (uint32_t)v0 + lin2_div_rn_mod32(gx, b->ox, gy, b->oy, b->det);
    /* per-pixel gradients: 16 * g < 2^57, one rounded division each */
    p->dx = lin2_div_rn_mod32(gx, QS_SUBPIXEL_ONE, 0, 0, b->det);
    p->dy = lin2_div_rn_mod32(gy, QS_SUBPIXEL_ONE, 0, 0, b->det);
}

void qs_plane_setup(qs_plane *p, const qs_raster_tri *t, const int32_t val[3])
{
    qs_plane_basis b;
    qs_plane_basis_init(&b, t);
    qs_plane_fit(p, &b, val);
}
