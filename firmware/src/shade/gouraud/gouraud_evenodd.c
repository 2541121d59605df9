/* SPDX-License-Identifier: MIT */
/* gouraud-evenodd (method G3): on a span, the even pixels x0, x0 + 2, ... and the odd ones
 * x0 + 1, x0 + 3, ... are two independent chains stepping by 2 dI/dx. Per channel one 32-bit
 * register holds both as 16-bit fields (odd << 16 | even): one add advances two pixels.
 * The fields are output-ready, so no per-pixel quantizer work remains:
 *   RGB888  f = (V + 112 * 2^8) >> 8, the byte is f >> 8   (G1's quantizer, exactly)
 *   RGB565  R, B in 5.11, G in 6.10: the quantizer's numerator unrounded (field565.h), so
 *           the channel is the field's integer part; three masks of the three registers give
 *           both pixels as one word, stored with one 32-bit write when aligned
 * V is the exact gouraud-incr plane value; both chains start from it at every span.
 *
 * Precision. A field keeps 8 (RGB888) or 10-11 (RGB565) fraction bits of V's 16, so it cannot
 * follow gouraud-incr bit for bit beyond a span's first two pixels: with dI = 2^7 (half a
 * field unit) and a start whose low byte is 2^7, G1's value carries at the first step and
 * the field's does not. Both chains start at G1's exact field (its value at x0, x0 + 1); at
 * chain step j (pixels x0 + 2j, x0 + 2j + 1) a field is off G1's unrounded one by at most
 * j/2 + 1 units (RGB888: increment rounding <= 1/2 per step, G1's floor to Q8.8 < 1) or
 * j/2 + 2 units (RGB565: the same plus < K / 2^(25 - frac) < 1 for the floor to Q8.8 in N):
 *   - spans of 1 or 2 px are bit-identical to gouraud-incr (each chain's only value is G1's),
 *     and spans under EO_MIN_PX = 6 px take gouraud-incr's own span (there two field starts
 *     per channel cost more than the adds they save: measured, docs/gouraud-family.md);
 *   - longer spans are cut into pieces of EO_MAX_888_PX = 32 (RGB888, j <= 15) or
 *     EO_MAX_565_PX = 64 px (RGB565, j <= 31), each restarted from G1's exact value: extra
 *     error <= 8.5 units of 2^-8 = 1/30 of an 8-bit step (RGB888), <= 17.5 units of 2^-11
 *     (R, B) or 2^-10 (G) = 0.07 of an 8-bit step (RGB565), far inside the fields' headroom
 *     (RGB888: >= 119 units each way, RGB565: >= 503, field565.h), so a field never wraps
 *     and never carries into its neighbour;
 *   - GRAY8 and dithered RGB565 use gouraud-incr (their quantizers need the full value).
 * An output pixel differs from gouraud-incr's only where that extra error crosses a rounding
 * threshold: by one step (1/255, or one 565 level), on a small fraction of the pixels
 * (measured in docs/gouraud-family.md). */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../kernel/fill.h"
#include "../method.h"
#include "../needs.h"
#include "gouraud_incr.h"
#if QS_CFG_METHOD_GOURAUD_EVENODD
#include "../kernel/field565.h"

#define EO_MAX_888_PX 32 /* pieces: chain steps j <= 15, <= 8.5 units of 2^-8 */
#define EO_MAX_565_PX 64 /* j <= 31: <= 17.5 units of 2^-11 (R, B) or 2^-10 (G) */
#define EO_ROUND_888 (112u << 8)
#define EO_MIN_PX 6 /* measured 4, 6, 8, 10 px: docs/gouraud-family.md */ /* G1's quantizer: (V >> 8) + 128 - 16, then >> 8 */

static const int frac565[3] = {11, 10, 11}; /* R 5.11, G 6.10, B 5.11 */

typedef struct {
    qs_incr_st g;   /* planes (and gouraud-incr's span for GRAY8 and dither) */
    uint32_t d2[3]; /* packed two-pixel field step per channel (eo_lane_step) */
} eo_st;

/* both chains of the three channels, (odd << 16) | even */
typedef struct { uint32_t r, g, b, dr, dg, db; } eo_run;

QS_INLINE void eo_colour888(void *run, uint32_t c[6])
{
    const eo_run *u = run;
    /* the stores keep the low byte: bits 8..15 (even field's byte), 24..31 (odd field's) */
    c[0] = u->r >> 8, c[1] = u->g >> 8, c[2] = u->b >> 8;
    c[3] = u->r >> 24, c[4] = u->g >> 24, c[5] = u->b >> 24;
}
QS_INLINE void eo_colour565(void *run, uint32_t c[6])
{
    const eo_run *u = run;
    /* integer parts: R at field bits 11..15, G 10..15 (to 5..10), B 11..15 (to 0..4) */
    c[0] = (u->r & 0xF800F800u) | ((u->g >> 5) & 0x07E007E0u) | ((u->b >> 11) & 0x001F001Fu);
}
/* Two fields a step. Portable: one 32-bit add per channel, exact because no field wraps (the
 * bounds above), so no carry or borrow crosses from the even field into the odd one and the
 * packed step f * 0x10001 adds f to both. Cortex-M4/M7 (ARMv7E-M, __ARM_FEATURE_SIMD32): UADD16
 * adds the two 16-bit lanes separately (modulo 2^16 each, nothing crosses), with the lane step
 * (f mod 2^16) in both halves (eo_lane_step); where no field wraps, lane sums and the 32-bit
 * sum are the same bits, so both variants give identical pixels (the firmware checksum test
 * compares the M4/M7 images with the host's). Measured on M4 (docs/firmware-targets.md): no
 * faster, 0.25 % more instructions a frame; -DQS_EO_PORTABLE selects the 32-bit add. */
#if defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32 && !defined(QS_EO_PORTABLE)
#define EO_SIMD 1
QS_INLINE uint32_t eo_add2(uint32_t a, uint32_t b) { return __builtin_arm_uadd16(a, b); }
QS_INLINE uint32_t eo_lane_step(int32_t f) { return ((uint32_t)f & 0xFFFFu) * 0x10001u; }
#else
#define EO_SIMD 0
QS_INLINE uint32_t eo_add2(uint32_t a, uint32_t b) { return a + b; }
/* the borrow of a negative step lands in the odd field exactly as -f (mod 2^32) */
QS_INLINE uint32_t eo_lane_step(int32_t f) { return (uint32_t)f * 0x10001u; }
#endif

QS_INLINE void eo_advance(void *run)
{
    eo_run *u = run;
    u->r = eo_add2(u->r, u->dr), u->g = eo_add2(u->g, u->dg), u->b = eo_add2(u->b, u->db);
}

QS_INLINE uint32_t eo_field(uint32_t v, int k, bool rgb565)
{
    return rgb565 ? qs_field565(v, QS_F565_K(k), frac565[k]) : (v + EO_ROUND_888) >> 8;
}

/* Start both chains of every channel at the span's first two pixels. */
QS_INLINE void eo_start(const eo_st *e, const qs_span *s, bool rgb565, eo_run *run)
{
    uint32_t a[3];
    for (int k = 0; k < 3; k++) {
        const qs_plane *pl = &e->g.pl[k];
        uint32_t v = qs_plane_at(pl, s->x0, s->y);
        a[k] = (eo_field(v + pl->dx, k, rgb565) << 16) | eo_field(v, k, rgb565);
    }
    run->r = a[0], run->g = a[1], run->b = a[2];
    run->dr = e->d2[0], run->dg = e->d2[1], run->db = e->d2[2];
}

/* One piece of the class `only` (888 or 565) from its start values. */
QS_INLINE void eo_piece(void *user, const qs_span *s, qs_fmt_only only)
{
    const eo_st *e = user;
    eo_run run;
    eo_start(e, s, only == QS_ONLY_565, &run);
    if (only == QS_ONLY_888) qs_span_emit_raw(e->g.job, s, &run, eo_colour888, eo_advance, 2, QS_ONLY_888);
    else qs_span_emit_raw(e->g.job, s, &run, eo_colour565, eo_advance, 2, QS_ONLY_565);
}
/* Spans shorter than EO_MIN_PX, and every span of a format without a raw class, take
 * gouraud-incr's span (bit-identical): there the fields' start (two values per channel) costs
 * more than their one add per two pixels saves. Longer ones in pieces of at most
 * EO_MAX_888_PX / EO_MAX_565_PX. */
QS_INLINE void eo_span_body(void *user, const qs_span *s, qs_fmt_only only)
{
    eo_st *e = user;
    if (only == QS_ONLY_ANY || s->x1 - s->x0 < EO_MIN_PX) {
        qs_incr_span(&e->g, s);
        return;
    }
    qs_span_pieces_cls(s, only == QS_ONLY_888 ? EO_MAX_888_PX : EO_MAX_565_PX, eo_piece, user, only);
}
QS_SPAN_CLASSES(eo_span, eo_span_body)

void qs_shade_gouraud_evenodd(const qs_tri_job *job, const qs_tri_in *in)
{
    /* one colour: a zero step leaves both chains at G1's exact start fields, G1's pixels */
    if (qs_fill_if_one_colour(job, in->rgb_q16)) return;
    eo_st e;
    qs_incr_setup(&e.g, job, in->rgb_q16);
    const qs_fmt_only cls = qs_span_raw_class(job->fb);
    for (int k = 0; cls != QS_ONLY_ANY && k < 3; k++) {
        /* two pixels of the plane, modulo 2^32: |2 dI| <= 2^25 wherever a chain steps (on a
         * span of >= 3 px the true values, within 2^24, differ by dI), else unused */
        uint32_t d = 2u * e.g.pl[k].dx;
        int32_t f = cls == QS_ONLY_888 ? qs_u2s(d + 128u) >> 8
                                       : qs_field565_step(qs_u2s(d), QS_F565_K(k), frac565[k]);
        e.d2[k] = eo_lane_step(f); /* both fields */
    }
    qs_raster_walk(job->t, eo_span_for(cls), &e);
}
#endif
