/* SPDX-License-Identifier: MIT */
/* Internal: NEON (aarch64, little-endian) SIMD heads of the fused walker (span_simd.h).
 *
 * Four pixels a step, one 32-bit lane each: a plane's lanes start at v + k d (k = 0..3) and
 * step by 4 d, all modulo 2^32 as the portable loop's adds are, so every lane holds exactly
 * the value the portable loop has at that pixel; the quantizers are the portable ones lane by
 * lane (the same shifts, the same 32-bit products of qs_pack_565_round, the same truncating
 * stores), and the depth test is qs_depth_pass's (z = d >> 8, written where z > stored, z
 * stored as 16 bits). A head takes a span's whole 4-px blocks and leaves the rest (0..3 px)
 * to the portable loop, with the run and depth advanced to it. A pixel that fails the depth
 * test is loaded and stored back unchanged (a block is one store). Compiled only where
 * __ARM_NEON and __aarch64__ are defined and QS_CFG_SHADE_SIMD is 1: <arm_neon.h> is the
 * compiler's own header (no library), and no other target sees this code. */
#ifndef QSHADE_SRC_SHADE_NEON_SPAN_NEON_H
#define QSHADE_SRC_SHADE_NEON_SPAN_NEON_H

#include "../span.h"

#if QS_CFG_SHADE_SIMD && defined(__ARM_NEON) && defined(__aarch64__) && !defined(__ARM_BIG_ENDIAN)
#define QS_SPAN_NEON 1
#include <arm_neon.h>

/* The lanes v + k d, k = 0..3 (modulo 2^32). */
QS_INLINE uint32x4_t qs_neon_lanes(uint32_t v, uint32_t d)
{
    static const uint32_t k[4] = {0u, 1u, 2u, 3u};
    return vmlaq_n_u32(vdupq_n_u32(v), vld1q_u32(k), d);
}

/* The depth test of the 4 pixels at zp (qs_depth_pass per lane): stores the passing lanes'
 * z = d >> 8 and returns them as a mask (all ones where written). */
QS_INLINE uint32x4_t qs_neon_depth4(uint32x4_t d, uint16_t *zp)
{
    const uint32x4_t z = vshrq_n_u32(d, 8), stored = vmovl_u16(vld1_u16(zp));
    const uint32x4_t pass = vcgtq_u32(z, stored);
    vst1_u16(zp, vmovn_u32(vbslq_u32(pass, z, stored))); /* the low 16 bits, as (uint16_t)z */
    return pass;
}

/* qs_pack_565_round of biased Q8.8 channels, per lane (the same 32-bit products and shifts). */
QS_INLINE uint16x4_t qs_neon_pack565(uint32x4_t r, uint32x4_t g, uint32x4_t b)
{
    const uint32_t k5 = (1u << 24) - QS_PACK_BIAS_Q8 * QS_K5_Q17, k6 = (1u << 24) - QS_PACK_BIAS_Q8 * QS_K6_Q17;
    const uint32x4_t r5 = vshrq_n_u32(vmlaq_n_u32(vdupq_n_u32(k5), r, QS_K5_Q17), 25);
    const uint32x4_t g6 = vshrq_n_u32(vmlaq_n_u32(vdupq_n_u32(k6), g, QS_K6_Q17), 25);
    const uint32x4_t b5 = vshrq_n_u32(vmlaq_n_u32(vdupq_n_u32(k5), b, QS_K5_Q17), 25);
    return vmovn_u32(vorrq_u32(vorrq_u32(vshlq_n_u32(r5, 11), vshlq_n_u32(g6, 5)), b5));
}

/* Four RGB565 pixels (the low 16 bits of each lane's value) to p in fmt's byte order, only
 * where mask (masked: the others keep their bytes). */
QS_INLINE void qs_neon_put565(qs_format fmt, uint8_t *p, uint16x4_t px, uint32x4_t mask, bool masked)
{
    uint8x8_t v = vreinterpret_u8_u16(px); /* little-endian lanes */
    if (fmt == QS_FMT_RGB565_BE) v = vrev16_u8(v);
    if (masked) v = vbsl_u8(vreinterpret_u8_u16(vmovn_u32(mask)), v, vld1_u8(p));
    vst1_u8(p, v);
}

/* Four RGB888 pixels (each lane's low byte, as the portable byte stores) to p, only where
 * mask (masked: the others keep their bytes); 12 bytes, none beyond the block. */
QS_INLINE void qs_neon_put888(uint8_t *p, uint32x4_t r, uint32x4_t g, uint32x4_t b, uint32x4_t mask, bool masked)
{
    static const uint8_t rgb[16] = {0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11, 12, 12, 12, 12};
    static const uint8_t lane[16] = {0, 0, 0, 4, 4, 4, 8, 8, 8, 12, 12, 12, 12, 12, 12, 12};
    const uint8x8_t rg = vmovn_u16(vcombine_u16(vmovn_u32(r), vmovn_u32(g)));
    const uint8x8_t bz = vmovn_u16(vcombine_u16(vmovn_u32(b), vdup_n_u16(0)));
    uint8x16_t v = vqtbl1q_u8(vcombine_u8(rg, bz), vld1q_u8(rgb)); /* r0 g0 b0 r1 ... b3 */
    uint32_t *tail = (uint32_t *)(void *)(p + 8);                 /* unaligned: allowed on aarch64 */
    if (masked) {
        const uint8x16_t old = vcombine_u8(vld1_u8(p), vreinterpret_u8_u32(vld1_lane_u32(tail, vdup_n_u32(0), 0)));
        v = vbslq_u8(vqtbl1q_u8(vreinterpretq_u8_u32(mask), vld1q_u8(lane)), v, old);
    }
    vst1_u8(p, vget_low_u8(v));
    vst1_lane_u32(tail, vreinterpret_u32_u8(vget_high_u8(v)), 0);
}

/* QS_SPAN_SIMD_RGB3 (span_simd.h): planes v[0..2] of run; RGB888 takes the bytes V >> 16,
 * RGB565 the biased Q8.8 channels V >> 8 through qs_pack_565_round; other formats: none. */
QS_INLINE int32_t qs_neon_span_rgb3(uint8_t *p, int32_t x, int32_t x1, qs_prun *run, qs_depth_run *depth,
                                    qs_format fmt)
{
    const bool f888 = fmt == QS_FMT_RGB888, f565 = fmt == QS_FMT_RGB565_LE || fmt == QS_FMT_RGB565_BE;
    if (!(f888 || f565) || x1 - x < 4) return x;
    const uint32_t bpp = f888 ? 3u : 2u;
    uint32x4_t r = qs_neon_lanes(run->v[0], run->d[0]), g = qs_neon_lanes(run->v[1], run->d[1]),
               b = qs_neon_lanes(run->v[2], run->d[2]);
    const uint32x4_t dr = vdupq_n_u32(run->d[0] << 2), dg = vdupq_n_u32(run->d[1] << 2),
                     db = vdupq_n_u32(run->d[2] << 2);
    uint32x4_t z = vdupq_n_u32(0), dz = z, all = vdupq_n_u32(~0u);
    if (depth) z = qs_neon_lanes(depth->d, depth->dd), dz = vdupq_n_u32(depth->dd << 2);
    for (; x1 - x >= 4; x += 4, p += 4u * bpp) {
        const uint32x4_t pass = depth ? qs_neon_depth4(z, depth->zrow + x) : all;
        if (f888) qs_neon_put888(p, vshrq_n_u32(r, 16), vshrq_n_u32(g, 16), vshrq_n_u32(b, 16), pass, depth != 0);
        else qs_neon_put565(fmt, p, qs_neon_pack565(vshrq_n_u32(r, 8), vshrq_n_u32(g, 8), vshrq_n_u32(b, 8)), pass,
                            depth != 0);
        r = vaddq_u32(r, dr), g = vaddq_u32(g, dg), b = vaddq_u32(b, db);
        if (depth) z = vaddq_u32(z, dz);
    }
    run->v[0] = vgetq_lane_u32(r, 0), run->v[1] = vgetq_lane_u32(g, 0), run->v[2] = vgetq_lane_u32(b, 0);
    if (depth) depth->d = vgetq_lane_u32(z, 0);
    return x;
}
#define QS_SPAN_SIMD_RGB3 qs_neon_span_rgb3

#endif
#endif
