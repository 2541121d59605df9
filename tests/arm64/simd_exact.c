/* SPDX-License-Identifier: MIT */
/* The fused walker's SIMD head (QS_SPAN_SIMD_RGB3, kernel/span_simd.h; NEON on aarch64) against
 * the portable span loop, span by span: for RGB888 (bytes V >> 16), RGB565 little- and
 * big-endian (V >> 8 through qs_pack_565_round), with and without the depth test, spans of
 * 1..64 px starting at x = 0..7 in rows at byte offsets 0..3, each with 40 random cases
 * (tests/firmware/simd_exact.h, shared with the Helium image). The head takes the span's whole 4-px blocks and the portable loop
 * the rest, as qs_walk_rows does; the portable loop alone is the reference. Every byte of the
 * row (and 16 guard bytes each side), every z value and the run's final plane and depth values
 * must be equal. Prints the count of spans compared; exit status 1 on the first difference,
 * or when the build has no SIMD head (nothing would be tested). */
#include <stdio.h>
#include "simd_exact.h"

int main(void)
{
#if !defined(QS_SPAN_NEON)
    puts("simd-exact: FAIL this build has no SIMD head (QS_SPAN_SIMD_RGB3 is NULL): nothing to test");
    return 1;
#else
    static const qs_format fmts[3] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE};
    static const char *const names[3] = {"RGB888", "RGB565-LE", "RGB565-BE"};
    unsigned long spans = 0, px = 0;
    for (int f = 0; f < 3; f++)
        for (int depth = 0; depth < 2; depth++)
            for (int32_t len = 1; len <= SIMD_MAX_PX; len++)
                for (int32_t x = 0; x < 8; x++)
                    for (size_t off = 0; off < 4; off++)
                        for (int t = 0; t < 40; t++) {
                            static simd_case a, b;
                            simd_case_fill(&a, t);
                            spans++, px += (unsigned long)len;
                            if (!simd_span_equal(&a, &b, off, x, x + len, depth, fmts[f])) {
                                printf("simd-exact: FAIL %s depth %d span [%d, %d) row offset %zu case %d: "
                                       "head + loop differ from the portable loop\n",
                                       names[f], depth, (int)x, (int)(x + len), off, t);
                                return 1;
                            }
                        }
    printf("simd-exact: ok   NEON head + portable loop = portable loop: %lu spans, %lu px (RGB888, RGB565-LE, "
           "RGB565-BE; depth on/off; 1..64 px; x0 0..7; row offsets 0..3): pixels, guards, z, run\n",
           spans, px);
    return 0;
#endif
}
