/* SPDX-License-Identifier: MIT */
/* sim/ref_gouraud.h - the exact models (QSIM_REF_METHOD) of gouraud-highlight (G4) and
 * adaptive (G5), in double (host only), used by ref.c and ref_scene.c.
 *
 * gouraud-highlight: the vertices lit exactly; on each edge t* of the unit vertex normals
 * (from the end with the smaller (y, x)), rounded to 1/4096 as the firmware does, inside
 * [1/32, 31/32], an interior maximum, the triangle within 4095 px of its top vertex; split
 * where the exact lighting of the interpolated normal beats the interpolated colour by more
 * than QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16 / 65536 (0..255 scale); leaves and inner lines as in
 * firmware/src/shade/gouraud/highlight.c; each pixel interpolates its leaf's exact point values
 * (barycentric, double). adaptive: the largest N.H / |N| over the triangle (1 with H in the
 * cone of the unit normals; else vertices and great-circle edge maxima) decides, with
 * QS_CFG_SHADE_ADAPTIVE_SPEC_Q16, between diffuse-only vertex lighting interpolated and the
 * specular method's model (per-pixel Phong, or gouraud-highlight's). */
#ifndef QSIM_REF_GOURAUD_H
#define QSIM_REF_GOURAUD_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/config.h"
#include "qshade/shade.h"
#include "ref.h"

typedef struct {
    int n_leaf;            /* 0: no split (interpolate the vertex colours) */
    double px[6], py[6];   /* points: vertices 0..2, split points 3 + edge (q4 units) */
    double val[6][3];      /* exact lighting there */
    int leaf[4][3];        /* point indices */
    int node_a[3], node_b[3], node_pos[3], node_neg[3]; /* inner lines; child < 0: leaf -1 - c */
} qsim_hl_model;

/* Build the model of triangle p with normals n (any length) and base colours base (0..255). */
void qsim_hl_model_make(qsim_hl_model *hm, const qsim_ref_material *m, const double l[3],
                        const double h[3], const qs_pt_q4 p[3], const double n[3][3],
                        const double base[3][3]);

/* The model's colour at the point (x, y) (q4 units, a pixel centre of the triangle). */
void qsim_hl_model_at(const qsim_hl_model *hm, double x, double y, double out[3]);

/* Per-pixel Blinn-Phong (QSIM_REF_SHADE_NORMAL) of n lit triangles t (as qs_draw_ptri gets
 * them: Q1.14 normals, base colour mat->rgb) under the firmware light l, drawn into img (the
 * caller allocates and clears it). Returns 0, or -1 for a triangle out of range. */
int qsim_ref_ptri_truth(qsim_ref_image *img, const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3],
                        int n);

/* adaptive's rule: true for the specular path. */
bool qsim_ref_adaptive_specular(const qsim_ref_material *m, const double h[3], const double n[3][3]);

#endif
