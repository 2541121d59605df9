/* SPDX-License-Identifier: MIT */
/* sim/scene_defs.h - named 3-D scenes (camera, per-frame model-view, light, material) shared by
 * `qshade-sim render`, the benchmark, the demo and the tests.
 *
 * Every value is built with the firmware helpers (qs_xform_identity / qs_xform_rotate /
 * qs_xform_translate, qs_camera_perspective, qs_light_set, qs_material_set) from integer or
 * binary-angle inputs, so the firmware and the double reference (sim/ref_scene.h, which
 * converts these same fixed-point values to double) get identical inputs.
 *
 * Frame k: mv = T(0, 0, -eye_dist) * Rx(tilt) * Ry(k * spin), i.e. the mesh spins about its
 * own Y axis, then is tilted about X, then pushed in front of the camera. */
#ifndef QSIM_SCENE_DEFS_H
#define QSIM_SCENE_DEFS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "mesh.h"
#include "qshade/scene.h"

typedef struct {
    char name[32];
    qs_camera cam;
    qs_bangle_t fovy;     /* the camera's vertical field of view (qs_camera_perspective's input) */
    qs_light light;       /* eye space */
    int32_t light_dir[3], view_dir[3]; /* qs_light_set's inputs for light (Q16.16 directions) */
    qs_material mat;      /* colour used where the mesh has no rgb */
    qs_cull cull;
    bool zbuf;
    unsigned frames;      /* default frame count */
    qs_bangle_t tilt;     /* fixed rotation about X */
    qs_bangle_t spin;     /* rotation about Y per frame */
    q16_16_t eye_dist_q16; /* translation (0, 0, -eye_dist), eye units */
} qsim_scene;

/* Degrees to a binary angle: lround(deg / 360 * 2^32) modulo 2^32 (negative angles wrap). */
qs_bangle_t qsim_deg_to_bangle(double deg);

/* The standard benchmark `sphere-bench`: 320x240, UV sphere 32x32 radius 1 with
 * per-vertex colour (0.6 + 0.4 p), eye distance 2.1, fovy 60 deg, near 0.5, far 10, tilt 20
 * deg about X, spin 2 pi / 512 per frame about Y, light (-0.4, 0.5, 1.0) and viewer (0, 0, 1)
 * in eye space, ka .2 kd .8 ks .5 n 32, back faces culled, z-buffer on, 200 frames.
 * Returns 0 (cannot fail with the firmware's documented ranges; -1 with err otherwise). */
int qsim_scene_sphere_bench(qsim_scene *s, char *err, size_t errlen);
#define QSIM_SPHERE_BENCH_W 320
#define QSIM_SPHERE_BENCH_H 240
#define QSIM_SPHERE_BENCH_FRAMES 200u

/* The mesh of sphere-bench: qsim_mesh_sphere(32, 32, colour by position). 0 or -1. */
int qsim_scene_sphere_bench_mesh(qsim_mesh *out);

/* A generic scene for any mesh of bounding radius `radius` (model units) in a w x h viewport:
 * the sphere-bench camera and light, eye distance 1.05 * radius / sin(half the smaller field
 * of view) (2.1 * radius at 4:3), near and far scaled likewise (0.5 and 10 at radius 1 and
 * 4:3), tilt and spin per frame in degrees, shininess 1..1000, material colour (230, 190,
 * 140) for meshes without rgb, back faces culled, z-buffer on, 1 frame. Returns 0, or -1 with
 * err for a bad size (1..2048), radius (> 0, camera far < 32768 units) or shininess. */
int qsim_scene_for_mesh(qsim_scene *s, int w, int h, double radius, double spin_deg,
                        double tilt_deg, unsigned shininess, char *err, size_t errlen);

/* Model-view of frame k (see the top). 0, or -1 if the firmware refused (translation). */
int qsim_scene_xform(const qsim_scene *s, uint32_t frame, qs_xform *mv);

/* Parameters of one draw of s with mv and method (pointers into s and mv). */
void qsim_scene_params(const qsim_scene *s, const qs_xform *mv, qs_method method,
                       qs_scene_params *out);

/* ---- 2-D scenes: triangles as qs_draw_ptri takes them, 320x240 ----------------- */
#define QSIM_SCENE2D_W 320
#define QSIM_SCENE2D_H 240
#define QSIM_SCENE2D_MAX_TRIS 256

typedef struct {
    char name[32];
    qs_light light;   /* (-0.4, 0.5, 1), viewer (0, 0, 1) */
    qs_material mat;  /* ka .2 kd .8 ks .5, shininess as given, colour (230, 190, 140) */
    int ntri;
    qs_nvtx tri[QSIM_SCENE2D_MAX_TRIS][3]; /* 28.4 positions, Q1.14 unit normals */
} qsim_scene2d;

/* Build the 2-D scene `name`: "tri-inside" (one large triangle whose vertex normals surround
 * H at 0.3 rad: the highlight inside it), "tri-edge" (two large triangles sharing an edge,
 * normals on either side of H along it: the highlight crosses the edge off the vertices),
 * "slivers" (a strip of 106 triangles 3 px wide and 220 px tall, normals of a cylinder
 * turning across the strip: the highlight runs along the slivers). Shininess 1..1000.
 * Returns 0, or -1 with err for an unknown name or a bad shininess. */
int qsim_scene2d_make(const char *name, unsigned shininess, qsim_scene2d *s, char *err,
                      size_t errlen);

#endif
