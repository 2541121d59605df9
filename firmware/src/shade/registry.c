/* SPDX-License-Identifier: MIT */
/* The method registry: every table of the methods derives from qshade/methods.def. A method
 * switched off has no entry, so nothing references its code and it drops out of the link;
 * the names are linked only where a name is printed or parsed. */
#include "qshade/config.h"
#include "qshade/shade.h"
#include "method.h"
#include "flat/flat.h"

_Static_assert(QS_METHOD_COUNT <= 31, "methods.def: at most 31 methods (the masks of method.h)");
/* every WIRE value distinct and 0..COUNT-1 (dense): the OR of their bits is the full mask */
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) | (1ul << (WIRE))
_Static_assert((0ul
#include "qshade/methods.def"
                ) == (1ul << QS_METHOD_COUNT) - 1u,
               "methods.def: the WIRE values must be distinct and dense from 0");
#undef QS_METHOD_DEF

/* Designated by value: the list's order is free. */
static const char *const method_names[QS_METHOD_COUNT] = {
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) [QS_METHOD_##ID] = NAME,
#include "qshade/methods.def"
#undef QS_METHOD_DEF
};

static const uint16_t method_flags[QS_METHOD_COUNT] = {
#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) [QS_METHOD_##ID] = (FLAGS),
#include "qshade/methods.def"
#undef QS_METHOD_DEF
};

const char *qs_method_name(qs_method m) { return (unsigned)m < QS_METHOD_COUNT ? method_names[m] : "?"; }

bool qs_method_available(qs_method m) { return qs_method_in(QS_METHODS_ON, m); }

uint32_t qs_method_flags(qs_method m) { return (unsigned)m < QS_METHOD_COUNT ? method_flags[m] : 0u; }

bool qs_method_is_phong_family(qs_method m) { return qs_method_in(QS_METHODS_PHONG, m); }

bool qs_method_needs_normals(qs_method m) { return qs_method_in(QS_METHODS_NORMALS, m); }

bool qs_method_takes_base(qs_method m) { return qs_method_in(QS_METHODS_NORMALS | QS_METHODS_TRI_COLOUR, m); }

qs_method_fn qs_method_entry(qs_method m) { return qs_method_entry_of(m); }

void qs_method_tri_colour(qs_method m, const qs_light *light, const qs_material *mat, qs_vtx v[3])
{
#if QS_CFG_METHOD_FLAT
    if (light && mat && v && qs_method_in(QS_METHODS_TRI_COLOUR & QS_METHODS_ON, m))
        qs_flat_light_tri(light, mat, v);
#else
    (void)m, (void)light, (void)mat, (void)v;
#endif
}

static bool str_eq(const char *a, const char *b)
{
    while (*a && *a == *b) a++, b++;
    return *a == *b;
}

qs_err qs_method_parse(const char *name, qs_method *out)
{
    if (!name || !out) return QS_EINVAL;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (str_eq(name, method_names[m])) {
            if (!qs_method_available((qs_method)m)) return QS_ENOTSUP;
            *out = (qs_method)m;
            return QS_OK;
        }
    }
    return QS_EINVAL;
}
