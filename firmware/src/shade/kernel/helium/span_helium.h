/* SPDX-License-Identifier: MIT */
/* Internal: Helium (Armv8.1-M MVE, integer) SIMD heads of the fused walker (span_simd.h).
 *
 * The NEON head's design (neon/span_neon.h) on Cortex-M55: four pixels a step, one 32-bit lane
 * each; a plane's lanes start at v + k d (k = 0..3) and step by 4 d, modulo 2^32 as the portable
 * loop's adds are, so every lane holds exactly the value the portable loop has at that pixel; the
 * quantizers are the portable ones lane by lane (the same shifts, the same 32-bit products of
 * qs_pack_565_round, the same truncating stores), and the depth test is qs_depth_pass's (z = d >>
 * 8, written where z > stored, z stored as 16 bits). Unlike the NEON head it takes the whole
 * span: the last block is tail-predicated (VCTP: only its first x1 - x lanes load z or store),
 * and the run and depth are advanced by len d (modulo 2^32), so the portable loop draws nothing.
 * The depth test is a lane predicate too: the z and pixel stores are predicated (VSTRH/VSTRB
 * under VPT), so a pixel that fails it, or lies past x1, is not touched. RGB565 at a 2-byte
 * aligned pixel: one narrowing halfword store (MVE needs element alignment); at an odd address
 * and for RGB888: byte scatter stores (VSTRB with offsets, no alignment). Compiled only where __ARM_FEATURE_MVE (integer MVE
 * suffices) is defined, little-endian, and QS_CFG_SHADE_SIMD is 1: <arm_mve.h> is the
 * compiler's own header (no library), and no other target sees this code. */
#ifndef QSHADE_SRC_SHADE_HELIUM_SPAN_HELIUM_H
#define QSHADE_SRC_SHADE_HELIUM_SPAN_HELIUM_H

#include "../span.h"

#if QS_CFG_SHADE_SIMD && defined(__ARM_FEATURE_MVE) && (__ARM_FEATURE_MVE & 1) && !defined(__ARM_BIG_ENDIAN)
#define QS_SPAN_HELIUM 1
#include <arm_mve.h>

/* The lanes v + k d, k = 0..3 (modulo 2^32). */
QS_INLINE uint32x4_t qs_mve_lanes(uint32_t v, uint32_t d)
{
    return vaddq_n_u32(vmulq_n_u32(vidupq_n_u32(0u, 1), d), v);
}

/* The depth test of the lanes in of the 4 pixels at zp (qs_depth_pass per lane): stores the
 * passing lanes' z = d >> 8 (the low 16 bits, as (uint16_t)z) and returns them as a predicate. */
QS_INLINE mve_pred16_t qs_mve_depth4(uint32x4_t d, uint16_t *zp, mve_pred16_t in)
{
    const uint32x4_t z = vshrq_n_u32(d, 8), stored = vldrhq_z_u32(zp, in); /* lanes past x1: not read */
    const mve_pred16_t pass = vcmphiq_m_u32(z, stored, in);
    vstrhq_p_u32(zp, z, pass);
    return pass;
}

/* qs_pack_565_round of biased Q8.8 channels, per lane (the same 32-bit products and shifts). */
QS_INLINE uint32x4_t qs_mve_pack565(uint32x4_t r, uint32x4_t g, uint32x4_t b)
{
    const uint32_t k5 = (1u << 24) - QS_PACK_BIAS_Q8 * QS_K5_Q17, k6 = (1u << 24) - QS_PACK_BIAS_Q8 * QS_K6_Q17;
    const uint32x4_t r5 = vshrq_n_u32(vaddq_n_u32(vmulq_n_u32(r, QS_K5_Q17), k5), 25);
    const uint32x4_t g6 = vshrq_n_u32(vaddq_n_u32(vmulq_n_u32(g, QS_K6_Q17), k6), 25);
    const uint32x4_t b5 = vshrq_n_u32(vaddq_n_u32(vmulq_n_u32(b, QS_K5_Q17), k5), 25);
    return vorrq_u32(vorrq_u32(vshlq_n_u32(r5, 11), vshlq_n_u32(g6, 5)), b5);
}

/* Four RGB565 pixels (each lane's low 16 bits) to p in fmt's byte order, only in the lanes of
 * pass: one halfword store at a 2-byte aligned p, two byte scatters at an odd one. */
QS_INLINE void qs_mve_put565(qs_format fmt, uint8_t *p, uint32x4_t px, mve_pred16_t pass)
{
    const bool be = fmt == QS_FMT_RGB565_BE;
    if (((uintptr_t)p & 1u) == 0) {
        if (be) px = vreinterpretq_u32_u8(vrev16q_u8(vreinterpretq_u8_u32(px))); /* low half swapped */
        vstrhq_p_u32((uint16_t *)(void *)p, px, pass);
        return;
    }
    const uint32x4_t even = vidupq_n_u32(0u, 2), odd = vaddq_n_u32(even, 1u);
    vstrbq_scatter_offset_p_u32(p, be ? odd : even, px, pass);                  /* low byte */
    vstrbq_scatter_offset_p_u32(p, be ? even : odd, vshrq_n_u32(px, 8), pass); /* high byte */
}

/* Four RGB888 pixels (each lane's low byte, as the portable byte stores) to p, only in the
 * lanes of pass; 12 bytes, none beyond the block. */
QS_INLINE void qs_mve_put888(uint8_t *p, uint32x4_t r, uint32x4_t g, uint32x4_t b, mve_pred16_t pass)
{
    const uint32x4_t o = vmulq_n_u32(vidupq_n_u32(0u, 1), 3u); /* 0 3 6 9 */
    vstrbq_scatter_offset_p_u32(p, o, r, pass);
    vstrbq_scatter_offset_p_u32(p + 1, o, g, pass);
    vstrbq_scatter_offset_p_u32(p + 2, o, b, pass);
}

/* QS_SPAN_SIMD_RGB3 (span_simd.h): planes v[0..2] of run; RGB888 takes the bytes V >> 16,
 * RGB565 the biased Q8.8 channels V >> 8 through qs_pack_565_round; other formats: none. */
QS_INLINE int32_t qs_mve_span_rgb3(uint8_t *p, int32_t x, int32_t x1, qs_prun *run, qs_depth_run *depth,
                                   qs_format fmt)
{
    const bool f888 = fmt == QS_FMT_RGB888, f565 = fmt == QS_FMT_RGB565_LE || fmt == QS_FMT_RGB565_BE;
    if (!(f888 || f565) || x1 <= x) return x;
    const uint32_t len = (uint32_t)(x1 - x);
    const uint32_t bpp = f888 ? 3u : 2u;
    uint32x4_t r = qs_mve_lanes(run->v[0], run->d[0]), g = qs_mve_lanes(run->v[1], run->d[1]),
               b = qs_mve_lanes(run->v[2], run->d[2]);
    const uint32_t dr = run->d[0] << 2, dg = run->d[1] << 2, db = run->d[2] << 2;
    uint32x4_t z = vdupq_n_u32(0u);
    uint32_t dz = 0;
    if (depth) z = qs_mve_lanes(depth->d, depth->dd), dz = depth->dd << 2;
    for (; x < x1; x += 4, p += 4u * bpp) {
        const mve_pred16_t in = vctp32q((uint32_t)(x1 - x)); /* the last block: its first x1 - x lanes */
        const mve_pred16_t pass = depth ? qs_mve_depth4(z, depth->zrow + x, in) : in;
        if (f888) qs_mve_put888(p, vshrq_n_u32(r, 16), vshrq_n_u32(g, 16), vshrq_n_u32(b, 16), pass);
        else qs_mve_put565(fmt, p, qs_mve_pack565(vshrq_n_u32(r, 8), vshrq_n_u32(g, 8), vshrq_n_u32(b, 8)), pass);
        r = vaddq_n_u32(r, dr), g = vaddq_n_u32(g, dg), b = vaddq_n_u32(b, db);
        if (depth) z = vaddq_n_u32(z, dz);
    }
    run->v[0] += run->d[0] * len, run->v[1] += run->d[1] * len, run->v[2] += run->d[2] * len; /* mod 2^32 */
    if (depth) depth->d += depth->dd * len;
    return x1;
}
#define QS_SPAN_SIMD_RGB3 qs_mve_span_rgb3

#endif
#endif
