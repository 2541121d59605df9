/* SPDX-License-Identifier: MIT */
/* Internal: the registry's face towards the methods and the draw calls - every entry's
 * prototype, the method masks and the dispatch, all derived from qshade/methods.def. */
#ifndef QSHADE_SRC_SHADE_METHOD_H
#define QSHADE_SRC_SHADE_METHOD_H

#include <stdbool.h>
#include "qshade/config.h"
#include "qshade/shade.h"
#include "kernel/job.h"

#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) void ENTRY(const qs_tri_job *job, const qs_tri_in *in);
#include "qshade/methods.def"
#undef QS_METHOD_DEF

/* Bit m set for each method m compiled in / with a flag: constants, so a test against a mask
 * of a configuration without such methods folds away (no table, no code). */
enum {
    QS_METHODS_ON = 0
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) | (QS_CFG_METHOD_##ID ? 1 << (WIRE) : 0)
#include "qshade/methods.def"
#undef QS_METHOD_DEF
    ,
    QS_METHODS_NORMALS = 0
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) | (((FLAGS) & QS_MF_NORMALS) ? 1 << (WIRE) : 0)
#include "qshade/methods.def"
#undef QS_METHOD_DEF
    ,
    QS_METHODS_PHONG = 0
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) | (((FLAGS) & QS_MF_FAMILY_PHONG) ? 1 << (WIRE) : 0)
#include "qshade/methods.def"
#undef QS_METHOD_DEF
    ,
    QS_METHODS_TRI_COLOUR = 0
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) | (((FLAGS) & QS_MF_TRI_COLOUR) ? 1 << (WIRE) : 0)
#include "qshade/methods.def"
#undef QS_METHOD_DEF
};

/* m is in mask (false for an invalid m). */
static inline __attribute__((always_inline)) bool qs_method_in(unsigned mask, qs_method m)
{
    return (unsigned)m < QS_METHOD_COUNT && ((mask >> (unsigned)m) & 1u);
}

/* The entry of m, NULL when m is invalid or compiled out. Inline, so that with one method
 * compiled in a caller's dispatch folds to a direct call. */
static inline qs_method_fn qs_method_entry_of(qs_method m)
{
    switch (m) {
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) \
    case QS_METHOD_##ID: return QS_CFG_METHOD_##ID ? ENTRY : (qs_method_fn)0;
#include "qshade/methods.def"
#undef QS_METHOD_DEF
    default: return (qs_method_fn)0;
    }
}

/* Out-of-line qs_method_entry_of (one copy for auto). */
qs_method_fn qs_method_entry(qs_method m);

#endif
