/* SPDX-License-Identifier: MIT */
/* Span-level exactness image of the fused walker's SIMD head (QS_SPAN_SIMD_RGB3,
 * kernel/span_simd.h; Helium on the M55 with MVE, target m55mve) against the portable span loop,
 * span by span, as tests/arm64/simd_exact.c does for NEON: RGB888 (bytes V >> 16), RGB565
 * little- and big-endian (V >> 8 through qs_pack_565_round), with and without the depth test,
 * spans of 1..64 px starting at x = 0..7 in rows at byte offsets 0..3 (odd and even pixel
 * addresses), each with FWT_SIMD_CASES random cases (tests/firmware/simd_exact.h, shared with
 * the NEON program).
 * The head takes what it takes (Helium: the whole span, its last block tail-predicated) and the
 * portable loop the rest, as qs_walk_rows does; the portable loop alone is the reference. Every byte of the row (and 16 guard bytes
 * each side), every z value and the run's final plane and depth values must be equal. One
 * check line per (format, depth): "ok   simd-exact FORMAT depth D SPANS FAILED" (run.sh's
 * self set); a build without a SIMD head fails (nothing would be tested). */
#include "fwt.h"
#include "simd_exact.h"

#ifndef FWT_SIMD_CASES
#define FWT_SIMD_CASES 40
#endif

int main(void)
{
#if !(defined(QS_SPAN_HELIUM) || defined(QS_SPAN_NEON))
    fwt_check(false, "simd-exact: this build has no SIMD head (QS_SPAN_SIMD_RGB3 is NULL)", 0, 0);
#else
    static const qs_format fmts[3] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE};
    static const char *const names[6] = {"simd-exact RGB888 depth 0",    "simd-exact RGB888 depth 1",
                                         "simd-exact RGB565-LE depth 0", "simd-exact RGB565-LE depth 1",
                                         "simd-exact RGB565-BE depth 0", "simd-exact RGB565-BE depth 1"};
    static simd_case a, b;
    for (int f = 0; f < 3; f++)
        for (int depth = 0; depth < 2; depth++) {
            uint32_t spans = 0, bad = 0;
            for (int32_t len = 1; len <= SIMD_MAX_PX; len++)
                for (int32_t x = 0; x < 8; x++)
                    for (size_t off = 0; off < 4; off++)
                        for (int t = 0; t < FWT_SIMD_CASES; t++) {
                            simd_case_fill(&a, t);
                            spans++;
                            if (!simd_span_equal(&a, &b, off, x, x + len, depth, fmts[f])) {
                                if (!bad) {
                                    fwt_line l;
                                    fwt_line_start(&l, "info first difference: ");
                                    fwt_line_str(&l, names[2 * f + depth]);
                                    fwt_line_str(&l, " x0 "), fwt_line_dec(&l, (uint32_t)x);
                                    fwt_line_str(&l, " len "), fwt_line_dec(&l, (uint32_t)len);
                                    fwt_line_str(&l, " off "), fwt_line_dec(&l, (uint32_t)off);
                                    fwt_line_emit(&l);
                                }
                                bad++;
                            }
                        }
            fwt_check(bad == 0, names[2 * f + depth], spans, bad);
        }
#endif
    return fwt_check_end();
}
