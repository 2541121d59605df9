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
#endif

#endif
