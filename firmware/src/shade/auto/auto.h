/* SPDX-License-Identifier: MIT */
/* Internal: auto's per-batch preparation (draw.c). */
#ifndef QSHADE_SRC_SHADE_AUTO_AUTO_H
#define QSHADE_SRC_SHADE_AUTO_AUTO_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/config.h"
#include "qshade/shade.h"

#if QS_CFG_METHOD_AUTO
/* The area (px) up to which auto's decision cannot pay for itself on the fb format class
 * rgb565 (as qs_auto_choose's): its cost (auto_table.h) is at least what the cheapest compiled-in
 * candidate could save against the safe method, (t_safe - t_min) + (a_safe - a_min) area, with
 * t and a the smallest per-triangle and per-pixel costs over the candidates. Triangles of that
 * area or less are drawn by the safe method (phong-fd when compiled in, else phong) without
 * the decision. 0 when every triangle is worth a decision. opts (NULL: the defaults) may narrow
 * the compiled-in methods (qs_shade_opts.auto_methods). Cannot fail. */
uint32_t qs_auto_gate_px(const struct qs_shade_opts *opts, bool rgb565);
#endif

#endif
