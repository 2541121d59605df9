/* SPDX-License-Identifier: MIT */
/* Internal: phong-fd's per-batch preparation (draw.c). */
#ifndef QSHADE_SRC_SHADE_PHONG_FD_H
#define QSHADE_SRC_SHADE_PHONG_FD_H

#include <stdbool.h>
#include "qshade/config.h"
#include "qshade/light.h"
#include "qshade/shade.h"

#if QS_CFG_METHOD_PHONG_FD
/* The N.H (Q1.30) at or below which ks t^n <= 2^-16 (the specular term < 1/256 step, dropped):
 * INT32_MAX for ks = 0, 0 for an approximated power (m->spec) or n <= 11. Cannot fail. */
int32_t qs_phong_fd_spec_cut(const qs_material *m);
#endif

#if QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES
/* Fill t for material m (exact power: m->spec NULL): false (t unused) when ks = 0, as the
 * term is then never computed. Time: QS_CFG_SHADE_FD_LUT_ENTRIES + 1 qs_powi_q30. */
bool qs_phong_fd_spec_table(qs_fd_spec_table *t, const qs_material *m);

/* The specular term 255 ks t^n of table t at N.H = nh (Q1.30, any value; above 1 read as 1)
 * in Q16.16 of the 8-bit output: 0 at or below t->t_base_q30, else the entries interpolated.
 * Error against the exact term <= 255 ks 15.4 / entries^2 (interpolation) + 1/512 (the entries'
 * rounding) + 1/256 (the interpolated value truncated to Q8.8) steps (config.h). */
static inline int32_t qs_phong_fd_spec_q16(const qs_fd_spec_table *t, int32_t nh)
{
    if (nh <= t->t_base_q30) return 0;
    /* position (Q16 entries) <= entries << 16: i + 1 <= entries + 1 */
    const uint32_t du = (uint32_t)(nh < QS_Q30_ONE ? nh : QS_Q30_ONE) - (uint32_t)t->t_base_q30;
    const uint32_t pos = (uint32_t)(((uint64_t)du * t->scale) >> 24), i = pos >> 16; /* du scale <= ne 2^40 */
    const uint32_t a = t->spec_q8[i], b = t->spec_q8[i + 1u]; /* non-decreasing: b - a < 2^16 */
    return (int32_t)((a + (((b - a) * (pos & 0xFFFFu)) >> 16)) << 8);
}
#endif

#endif
