/* SPDX-License-Identifier: MIT */
/* sim/profile.h - a product's scenes (meshes, materials, lights, views, formats) rendered with
 * auto through the firmware's 3-D pipeline, for `qshade-sim profile` (which methods auto picks
 * there, so a build can leave the others out) and for the test that renders the same frames
 * with that build (tests/profile/).
 *
 * The frames are the product of every mesh, material, specular term, light, view, format and
 * dither setting, in that nesting order (the last fastest), each a full w x h frame with a
 * z-buffer, back faces culled. Frame of mesh M, view (tilt, yaw): qsim_scene_for_mesh's camera
 * for M's radius times fit, mv = T(0, 0, -d) Rx(tilt) Ry(yaw); the light and the material
 * replace the scene's (viewer (0, 0, 1) in eye space). Every sample is made deterministically
 * from the options, so two processes given the same options render the same frames. */
#ifndef QSHADE_SIM_PROFILE_H
#define QSHADE_SIM_PROFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "cli.h"
#include "mesh.h"
#include "qshade/shade.h"
#include "qshade/specular.h"

#define QSIM_PROFILE_MAX_MESHES 8
#define QSIM_PROFILE_MAX_MATS 16
#define QSIM_PROFILE_MAX_SPECS 8
#define QSIM_PROFILE_MAX_LIGHTS 256
#define QSIM_PROFILE_MAX_VIEWS 1024
#define QSIM_PROFILE_MAX_FORMATS 4
/* auto_picks entries: one per method and one for auto's diffuse-only gouraud-incr */
#define QSIM_PROFILE_PICKS (QS_METHOD_COUNT + 1)

typedef struct {
    q16_16_t ka, kd, ks; /* Q16.16, 0..1 */
    uint32_t n;          /* shininess 1..QS_SHININESS_MAX */
    uint8_t rgb[3];      /* for meshes without colours */
} qsim_profile_mat;

typedef struct {
    double tilt_deg, yaw_deg; /* Rx(tilt) Ry(yaw) */
} qsim_profile_view;

typedef enum { QSIM_DITHER_OFF = 0, QSIM_DITHER_ON = 1, QSIM_DITHER_BOTH = 2 } qsim_dither_mode;

typedef struct {
    int n_mesh, n_mat, n_spec, n_light, n_view, n_fmt;
    const char *mesh_spec[QSIM_PROFILE_MAX_MESHES];
    qsim_mesh mesh[QSIM_PROFILE_MAX_MESHES]; /* loaded by qsim_profile_load */
    qsim_profile_mat mat[QSIM_PROFILE_MAX_MATS];
    qs_spec_method spec[QSIM_PROFILE_MAX_SPECS]; /* none: the exact power (mat->spec NULL) */
    int32_t light[QSIM_PROFILE_MAX_LIGHTS][3];  /* eye-space directions, Q16.16 */
    qsim_profile_view view[QSIM_PROFILE_MAX_VIEWS];
    qs_format fmt[QSIM_PROFILE_MAX_FORMATS];
    qsim_dither_mode dither;
    int w, h;
    bool have_size;        /* --size given (else --panel's size) */
    double fit;            /* the camera frames fit * the mesh radius (1: all of it) */
    uint32_t max_error_q8; /* auto's budget (qs_shade_opts.max_error_q8), 0 = its default */
    const qs_panel_module *panel; /* --panel, or NULL */
} qsim_profile;

/* The options qsim_profile_option takes (long-only, values from QSIM_OPT_LONG + 0x40 on), for a
 * command's option table; then QSIM_CLI_STD_OPTIONS and the zero row. */
#define QSIM_PROFILE_OPT0 (QSIM_OPT_LONG + 0x40)
enum {
    QSIM_PO_MESH = QSIM_PROFILE_OPT0, QSIM_PO_MATERIAL, QSIM_PO_SPECULAR, QSIM_PO_LIGHT, QSIM_PO_VIEW,
    QSIM_PO_SPIN, QSIM_PO_FORMAT, QSIM_PO_DITHER, QSIM_PO_SIZE, QSIM_PO_FIT, QSIM_PO_MAX_ERROR, QSIM_PO_PANEL,
    QSIM_PO_END
};
#define QSIM_PROFILE_OPTIONS                                                                                \
    {"mesh", required_argument, NULL, QSIM_PO_MESH}, {"material", required_argument, NULL, QSIM_PO_MATERIAL}, \
        {"specular", required_argument, NULL, QSIM_PO_SPECULAR}, {"light", required_argument, NULL, QSIM_PO_LIGHT}, \
        {"view", required_argument, NULL, QSIM_PO_VIEW}, {"spin", required_argument, NULL, QSIM_PO_SPIN},      \
        {"format", required_argument, NULL, QSIM_PO_FORMAT}, {"dither", required_argument, NULL, QSIM_PO_DITHER}, \
        {"size", required_argument, NULL, QSIM_PO_SIZE}, {"fit", required_argument, NULL, QSIM_PO_FIT},        \
        {"max-error", required_argument, NULL, QSIM_PO_MAX_ERROR}, {"panel", required_argument, NULL, QSIM_PO_PANEL}

/* The options' usage lines. */
void qsim_profile_usage(FILE *f);

/* Defaults: no mesh, no material, light, view or format yet (qsim_profile_finish supplies
 * them), 320x240, fit 1, dither off, auto's default budget. */
void qsim_profile_init(qsim_profile *p);

/* Take option o (a QSIM_PO_* that qsim_cli_next returned, value c->arg). false with the value
 * reported (c->status = QSIM_EXIT_USAGE) when it is bad or a list is full. */
bool qsim_profile_option(qsim_profile *p, qsim_cli *c, int o);

/* After the options: the defaults of what was not given (material ka .2 kd .8 ks .5 n 32
 * colour (230, 190, 140); light (-0.4, 0.5, 1); view tilt 20 yaw 0; rgb565be; the panel's
 * size for --panel without --size), then every mesh loaded. false with a usage error (no
 * mesh, dither with no RGB565 format) in c->status = 2, or a mesh not loaded: 1. */
bool qsim_profile_finish(qsim_profile *p, qsim_cli *c);

/* Number of frames (the product of the lists). */
size_t qsim_profile_frames(const qsim_profile *p);

/* Render every frame with auto (qs_shade_opts: max_error_q8, auto_methods, auto_picks = picks
 * when not NULL: QSIM_PROFILE_PICKS counters, added to). sums (qsim_profile_frames entries, or
 * NULL) gets each frame's FNV-1a 64 of its pixels and its z-buffer; lines (or NULL) one line
 * per frame "FRAME SUM mesh=I mat=J spec=K light=L view=V fmt=F dither=D". 0, or -1 with err. */
int qsim_profile_render(const qsim_profile *p, uint32_t auto_methods, uint32_t *picks, uint64_t *sums,
                        FILE *lines, char *err, size_t errlen);

/* The meshes' memory. */
void qsim_profile_free(qsim_profile *p);

#endif
