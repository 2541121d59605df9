/* SPDX-License-Identifier: MIT */
/* sim/mesh_priv.h - what sim/mesh.c shares with the importer (sim/mesh_import.c); not for the
 * tools, which use sim/mesh.h. */
#ifndef QSIM_MESH_PRIV_H
#define QSIM_MESH_PRIV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mesh.h"

/* snprintf into err (when err is not NULL and errlen > 0): the one-line messages of sim/mesh*.c. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void qsim_mesh_msg(char *err, size_t errlen, const char *fmt, ...);

/* Position or normal component in model units to its step (lround(v * 16384), clamped to
 * +-32767). */
int16_t qsim_mesh_quant(double v);
/* Colour component 0..1 to 0..255 (rounded; NaN and below 0 give 0, 1 and above 255). */
uint8_t qsim_mesh_quant8(double c);
/* Store n (any nonzero length) normalized as Q1.14. */
void qsim_mesh_put_normal(q1_14_t *dst, const double n[3]);
/* Allocate out's arrays for nv vertices and nt triangles (zeroed, rgb optional) and point out->m
 * at them, scale 4 (Q16.16). 0, or -1 with out zeroed (out of memory). */
int qsim_mesh_alloc(qsim_mesh *out, size_t nv, size_t nt, bool rgb);
/* An owned copy of m's arrays and scale (name and radius are the caller's). 0 or -1. */
int qsim_mesh_own_copy(const qs_mesh *m, qsim_mesh *out);
/* out->radius from the positions at 1/16384 model units per step. */
void qsim_mesh_finish_radius(qsim_mesh *out);
/* out->name = the file name of path without directory and extension (63 bytes at most). */
void qsim_mesh_name_from_path(qsim_mesh *out, const char *path);

#endif
