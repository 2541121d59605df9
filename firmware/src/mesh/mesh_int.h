/* SPDX-License-Identifier: MIT */
/* mesh_int.h - what mesh.c shares with analyze.c inside the mesh module (internal). */
#ifndef QSHADE_MESH_INT_H
#define QSHADE_MESH_INT_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/mesh.h"

/* qs_mesh_check_max without the flags rule: pointers, alignment, counts, scale, indices and
 * positions only (qs_mesh_analyze neither reads nor trusts m->flags). O(n_vert + n_tri). */
qs_err qs_mesh_check_arrays(const qs_mesh *m, uint32_t *pos_max);

/* Whether flags follow the rules of QS_MESH_F_* (qshade/mesh.h): no bit above QS_MESH_F_ALL,
 * a property only with QS_MESH_F_ANALYSED, CONVEX only with CLOSED. O(1). */
bool qs_mesh_flags_valid(uint16_t flags);

#endif
