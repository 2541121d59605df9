/* SPDX-License-Identifier: MIT */
/* Internal: RGB565 channels as fixed-point fields, for the kernels that skip the quantizer's
 * multiplies (G3 even/odd, packed 565). A field is the quantizer's own numerator
 * (fb/pack.h, qs_pack_565_round) kept to `frac` fraction bits instead of rounded:
 *   N(c) = c * K + (2^24 - 16 K),  K = QS_K5_Q17 (R, B) or QS_K6_Q17 (G),  c = V >> 8,
 *   field = N >> (25 - frac),      channel = field >> frac = N >> 25  (G1's value exactly),
 * c the biased Q8.8 channel of a plane value V. For the quantizer's whole input range
 * (c <= 255.4 * 256 + 16, pack.h) N < 2^31 and N >= 2^24 - 9 K: at covered pixels
 * (c >= 16 - 9, plane bound) a 5.11 field (R, B) lies in [1015, 64535], a 6.10 field (G) in
 * [503, 65118]: at least 503 units of headroom on both sides before it would leave its 16
 * bits, the room the kernels' increment rounding may use. */
#ifndef QSHADE_SRC_SHADE_FIELD565_H
#define QSHADE_SRC_SHADE_FIELD565_H

#include <stdint.h>
#include "span.h"

/* K and the shift to `frac` fraction bits per channel: R 5.11, G 6.10, B 5.11 */
#define QS_F565_K(ch) ((ch) == 1 ? QS_K6_Q17 : QS_K5_Q17)

/* The field of plane value v (biased Q16) at `frac` fraction bits (frac <= 11); uint32: the
 * numerator is < 2^31 (see above). */
QS_INLINE uint32_t qs_field565(uint32_t v, uint32_t k, int frac)
{
    return ((v >> 8) * k + ((1u << 24) - QS_PACK_BIAS_Q8 * k)) >> (25 - frac);
}

/* A plane step dv (Q16, signed) as a field step, rounded to nearest: dv / 256 * K / 2^(25 -
 * frac). |dv| < 2^31: |dv * K| < 2^46 in int64. */
QS_INLINE int32_t qs_field565_step(int32_t dv, uint32_t k, int frac)
{
    const int sh = 33 - frac;
    int64_t p = (int64_t)dv * (int64_t)k + ((int64_t)1 << (sh - 1));
    return (int32_t)(p >> sh); /* arithmetic shift (gcc, clang): floor */
}

#endif
