/* SPDX-License-Identifier: MIT */
/* gouraud-packed565 (G3 variant): the three channels of an RGB565 pixel in one 32-bit
 * accumulator, one add per pixel, three masks and shifts to the pixel:
 *   bit 31      27 26     21 20      15 14     10 9       5 4       0
 *       [ R int  | R frac 6 | G int 6 | G frac 5 | B int 5 | B frac 5 ]
 * Each field is gouraud-incr's quantizer numerator at 6 or 5 fraction bits (field565.h), so
 * its integer part is the rounded channel; the fields never carry into each other because
 * each stays inside its own bits (the integer identity A = sum f_k 2^s_k holds while every
 * f_k is in range; a negative step borrows from the field above exactly as the signed sum).
 *
 * Error. A span piece starts at G1's exact fields (its first pixel is G1's); after k steps a
 * field is off G1's unrounded one by <= k/2 + 1 units (step rounding <= 1/2 per pixel, floor
 * of the numerator to Q8.8 < 1). Headroom in units: R >= 31, G >= 15, B >= 15 (field565.h
 * ranges at 6 and 5 fraction bits), so spans are cut into pieces of P565_MAX_PX = 16 px
 * (k <= 15: <= 8.5 units): at most 0.13 of an R level and 0.27 of a G or B level beyond G1's
 * value before rounding. An output channel is G1's or one 565 level off (8/255 for R and B,
 * 4/255 for G); how often, measured in docs/gouraud-family.md. GRAY8, RGB888 and dithered
 * RGB565 use gouraud-incr. */
#include "qshade/config.h"
#include "../kernel/span.h"
#include "../kernel/fill.h"
#include "../method.h"
#include "../needs.h"
#include "gouraud_incr.h"
#if QS_CFG_METHOD_GOURAUD_PACKED565
#include "../kernel/field565.h"

#define P565_MAX_PX 16
#define P565_SHIFT_R 21 /* field positions */
#define P565_SHIFT_G 10

typedef struct {
    qs_incr_st g;
    uint32_t d; /* packed per-pixel step */
} p565_st;

typedef struct { uint32_t a, d; } p565_run;

QS_INLINE void p565_pixel(void *run, uint32_t c[3])
{
    const p565_run *u = run;
    c[0] = ((u->a >> 16) & 0xF800u) | ((u->a >> 10) & 0x07E0u) | ((u->a >> 5) & 0x001Fu);
}
QS_INLINE void p565_advance(void *run)
{
    p565_run *u = run;
    u->a += u->d;
}

static void p565_piece(void *user, const qs_span *s)
{
    const p565_st *e = user;
    uint32_t r = qs_plane_at(&e->g.pl[0], s->x0, s->y), g = qs_plane_at(&e->g.pl[1], s->x0, s->y);
    uint32_t b = qs_plane_at(&e->g.pl[2], s->x0, s->y);
    p565_run run = {(qs_field565(r, QS_F565_K(0), 6) << P565_SHIFT_R) |
                        (qs_field565(g, QS_F565_K(1), 5) << P565_SHIFT_G) | qs_field565(b, QS_F565_K(2), 5),
                    e->d};
    qs_span_emit_raw(e->g.job, s, &run, p565_pixel, p565_advance, 1, QS_ONLY_565);
}

static void p565_span(void *user, const qs_span *s) { qs_span_pieces(s, P565_MAX_PX, p565_piece, user); }

void qs_shade_gouraud_packed565(const qs_tri_job *job, const qs_tri_in *in)
{
    /* one colour: a zero step keeps every piece at G1's exact start fields, G1's pixels */
    if (qs_fill_if_one_colour(job, in->rgb_q16)) return;
    p565_st e;
    qs_incr_setup(&e.g, job, in->rgb_q16);
    if (qs_span_raw_class(job->fb) != QS_ONLY_565) {
        qs_raster_walk(job->t, qs_incr_span, &e.g);
        return;
    }
    /* per-pixel field steps; |dI| <= 2^24 + 1 wherever a field steps (see gouraud_evenodd.c) */
    int32_t dr = qs_field565_step(qs_u2s(e.g.pl[0].dx), QS_F565_K(0), 6);
    int32_t dg = qs_field565_step(qs_u2s(e.g.pl[1].dx), QS_F565_K(1), 5);
    int32_t db = qs_field565_step(qs_u2s(e.g.pl[2].dx), QS_F565_K(2), 5);
    e.d = (uint32_t)dr * (1u << P565_SHIFT_R) + (uint32_t)dg * (1u << P565_SHIFT_G) + (uint32_t)db;
    qs_raster_walk(job->t, p565_span, &e);
}
#endif
