/* SPDX-License-Identifier: MIT */
/* One colour over a triangle (fill.h): the fused walker with no plane, the channels its
 * constants. */
#include "qshade/config.h"
#include "../needs.h"
#include "span.h"
#include "fill.h"
#if QS_NEED_FILL

QS_INLINE void fill_colour(void *run, uint32_t c[3])
{
    const uint32_t *f = ((const qs_prun *)run)->k;
    c[0] = f[0], c[1] = f[1], c[2] = f[2];
}
QS_INLINE void fill_advance(void *run) { (void)run; }

void qs_fill_q8(const qs_tri_job *job, const uint32_t c_q8[3])
{
    /* a local copy: the caller's array may alias the pixel stores (reloaded per pixel), a
     * local whose address only the inline walker sees stays in registers */
    const uint32_t f[3] = {c_q8[0], c_q8[1], c_q8[2]};
    qs_tri_walk(job, 0, 0, f, fill_colour, fill_advance);
}
#endif
