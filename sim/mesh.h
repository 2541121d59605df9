/* SPDX-License-Identifier: MIT */
/* sim/mesh.h - host-side meshes: import (assimp), procedural meshes, C header and blob output.
 * A qsim_mesh owns its arrays (malloc) and exposes them as a firmware qs_mesh. In a build
 * without assimp (QSIM_WITH_ASSIMP 0, sim/mesh_import.c) qsim_mesh_load refuses every file with
 * a message that names the missing library; everything else here works the same. */
#ifndef QSIM_MESH_H
#define QSIM_MESH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/mesh.h"

typedef struct {
    qs_mesh m;        /* points into the arrays below */
    int16_t *pos;     /* 3 * n_vert */
    q1_14_t *nrm;     /* 3 * n_vert */
    uint8_t *rgb;     /* 3 * n_vert or NULL */
    uint16_t *idx;    /* 3 * n_tri */
    double radius;    /* max distance of a vertex from the origin, model units, from the quantized
                         positions (about 1 for imports and procedural meshes) */
    char name[64];
} qsim_mesh;

/* Import a file with assimp (OBJ, PLY, STL, OFF, Collada, ...): all meshes of the scene
 * merged (node transforms applied), triangulated, centred on the bounding-box centre of the
 * used vertices and scaled so the farthest vertex is at distance 1 (documented repair), then
 * positions quantized pos = lround(p * 16384) (|pos| <= 16384, scale 4 in Q16.16). Repairs,
 * silently: points, lines and faces with a bad index, a repeated index, a NaN/inf vertex or
 * zero area (before or after quantization) are dropped, unused vertices removed; a normal that
 * is missing, NaN/inf or zero is replaced by the area-weighted normal of the vertex's faces
 * (or, if those cancel, by one face's normal); normals stored lround(n/|n| * 16384). Colours:
 * the first colour set if any mesh has one (meshes without use their material's diffuse
 * colour, or white), else rgb = NULL. Refuses (-1 with a message) missing, non-regular,
 * empty or > 1 GiB files, files assimp cannot read, no usable triangle, more than 65535
 * vertices or triangles after repair, a PLY header that is not text (a control byte other
 * than tab, CR, LF) or whose end line is not exactly `end_header` (leading blanks, trailing
 * blanks/CR allowed) within the first 64 KiB. On error *out is zeroed (qsim_mesh_free is
 * harmless).
 *
 * assimp crashes or loops on some damaged files, so it runs in a child process (fork) with
 * the limits below; the child sends the mesh back as a blob over a pipe, and the parent reads
 * at most one maximal blob and waits at most wall_ms, then kills the child. Whatever goes wrong
 * in the child becomes one line, the tools exit 1: a signal, an early exit or a short or
 * garbled reply -> "FILE: cannot be read (the importer crashed on it: malformed?)"; the CPU
 * limit, the wall-clock limit or an allocation failure -> "FILE: cannot be read (the importer
 * ran out of time: ...)" / "(... ran out of memory: ...)"; SIGINT, SIGTERM, SIGHUP, SIGQUIT
 * (sent from outside) -> "(the importer was stopped by signal N)". The mesh is the one the
 * import gives in process (the blob is exact). The child's stdin and stdout are /dev/null, its
 * stderr (assimp's messages) is read and dropped. Uses fork and waitpid: the caller must not
 * reap children behind its back (SIGCHLD ignored) while it runs, and should have no other
 * threads (the child inherits their locks as they are); it installs no signal handler. */
/* Default limits of the child. CPU: the largest import the tools accept (65535 triangles, a
 * 1.6 MB OBJ) takes about 0.2 s, the test models at most 0.05 s. Wall clock: 4x the CPU limit,
 * for a loaded machine. Address space: 2 GiB above the child's mapping at fork; the largest
 * import peaks near 50 MB resident. */
#define QSIM_MESH_IMPORT_CPU_S 5u
#define QSIM_MESH_IMPORT_WALL_MS 20000u
#define QSIM_MESH_IMPORT_AS_BYTES (2048ull << 20)
typedef struct {
    unsigned cpu_s;    /* RLIMIT_CPU of the child, 1..3600 s (SIGXCPU, SIGKILL one second later) */
    unsigned wall_ms;  /* the parent kills the child after this, 1..3600000 ms */
    uint64_t as_bytes; /* RLIMIT_AS of the child above its address-space size at fork (read from
                          /proc/self/statm; absolute if that is unreadable), 1 MiB..1 TiB */
    bool in_process;   /* run assimp in this process without limits (debugging; unsafe on
                          untrusted files); the other fields are then ignored */
} qsim_mesh_import_opts;

int qsim_mesh_load(const char *path, qsim_mesh *out, char *err, size_t errlen);
/* qsim_mesh_load with other limits (opts NULL = the defaults above); -1 with a message for
 * limits out of range. */
int qsim_mesh_load_opts(const char *path, const qsim_mesh_import_opts *opts, qsim_mesh *out,
                        char *err, size_t errlen);

/* Procedural meshes, radius 1 (unit model units, scale 1/16384 per step, m.scale = 4), y up,
 * counter-clockwise seen from outside, analytic unit normals:
 * UV sphere with stacks x slices quads (poles collapse: 2*slices*(stacks-1) triangles,
 * (stacks+1)*(slices+1) vertices incl. seam duplicates; 32 x 32: 1089 / 1984); torus around
 * y with rings x sides quads, 2*rings*sides triangles, (rings+1)*(sides+1) vertices, minor
 * radius minor_r in (0, 1) relative to major radius 1, the whole scaled by 1/(1 + minor_r)
 * so its outer radius is 1; cube (24 vertices, 12 triangles, flat normals, corners at
 * radius 1). Optional per-vertex colour rgb = lround((0.6 + 0.4 p) * 255) per axis.
 * Return 0, or -1 (and *out zeroed) for bad parameters: counts outside 3..255, or more than
 * 65535 vertices or triangles (e.g. sphere 255 x 255). */
int qsim_mesh_sphere(int stacks, int slices, bool colour_by_pos, qsim_mesh *out);
/* The same sphere with each quad split along the diagonal that keeps it convex (the other one
 * where a-c folds outwards in the integer positions): exactly convex (qs_mesh_analyze), the
 * mesh a z-buffer-free draw needs (qshade/scene.h). Spec "csphere[:STACKS:SLICES][:rgb]". */
int qsim_mesh_sphere_convex(int stacks, int slices, bool colour_by_pos, qsim_mesh *out);
int qsim_mesh_torus(int rings, int sides, double minor_r, bool colour_by_pos, qsim_mesh *out);
int qsim_mesh_cube(bool colour_by_pos, qsim_mesh *out);

/* Faceted copy of m (flat shading): every triangle gets three vertices of its own, with m's
 * positions and colours and the triangle's unit face normal (counter-clockwise: outward; a
 * zero-area triangle keeps its first vertex's normal), so each triangle's vertex normals are
 * equal. 0, or -1 (*out zeroed) for more than 65535 vertices (3 n_tri) or no memory. */
int qsim_mesh_facet(const qs_mesh *m, qsim_mesh *out);

/* "sphere" (= sphere:32:32), "sphere:STACKS:SLICES", "torus" (= torus:48:24:0.4),
 * "torus:RINGS:SIDES[:MINOR]", "cube", each optionally followed by ":rgb" (colour_by_pos),
 * a blob file "*.qsm" (qsim_mesh_read_blob), or any other file path (qsim_mesh_load). An
 * existing file wins over a procedural name. */
int qsim_mesh_from_spec(const char *spec, qsim_mesh *out, char *err, size_t errlen);

/* Write m as a C header (static const arrays SYMBOL_pos/_nrm/_rgb/_idx + a `const qs_mesh
 * SYMBOL` with external linkage, its .flags as m->m.flags; with QSM_DECLARE_ONLY defined
 * before the include only the extern declaration, for other .c files), or as a blob
 * (qshade/mesh.h format, version 2, with m->m.flags); 0 or -1 with a message. symbol:
 * checked by qsim_mesh_check_symbol (nothing is written if it fails). */
int qsim_mesh_write_header(const qsim_mesh *m, const char *path, const char *symbol, char *err,
                           size_t errlen);
/* Whether symbol can name the mesh of a generated header: 0, or -1 with a message naming the
 * rule it breaks: a C identifier [A-Za-z_][A-Za-z0-9_]* of 1..48 characters (the header adds
 * "_pos" etc. and a QSM_..._H guard); not a C11 keyword; not reserved (C11 7.1.3: a leading
 * underscore, reserved at file scope where the header defines it; "_X..." and "__..."
 * everywhere); not in the library's name spaces (prefixes qs_, QS_, qsim_, QSIM_, QSM_,
 * QSHADE_); not a name the header's own includes declare or reserve (stddef.h, stdint.h
 * incl. C11 7.31.10 int..._t / INT..._MAX|_MIN|_C, stdbool.h, the q..._t fixed-point
 * types); not main. */
int qsim_mesh_check_symbol(const char *symbol, char *err, size_t errlen);
int qsim_mesh_write_blob(const qsim_mesh *m, const char *path, char *err, size_t errlen);

/* Encode any valid qs_mesh (qs_mesh_check) as a blob in memory, version 2 with m->flags in
 * the header: *blob malloc'ed (free() it, 2-byte aligned), *len = qs_mesh_blob_bytes(). 0 or
 * -1 with a message. */
int qsim_mesh_encode_blob(const qs_mesh *m, uint8_t **blob, size_t *len, char *err,
                          size_t errlen);

/* Read a blob file (qs_mesh_from_blob checks it) into an owned mesh (flags as the blob
 * claims them; version 1: 0); radius computed from the positions, name from the file name.
 * 0 or -1 with a message (*out zeroed). */
int qsim_mesh_read_blob(const char *path, qsim_mesh *out, char *err, size_t errlen);

/* Analyse m with qs_mesh_analyze (scratch malloc'ed and freed) into *info and store the
 * result in m->m.flags (so the header and blob writers carry it). 0, or -1 with a message
 * (m unchanged). */
int qsim_mesh_analyze(qsim_mesh *m, qs_mesh_info *info, char *err, size_t errlen);

/* flags (qs_mesh.flags) as the C expression a generated header uses: the QS_MESH_F_* names
 * joined by " | ", "0" for 0, unknown bits in hex. Into buf (cap bytes); returns buf. */
const char *qsim_mesh_flags_c(uint16_t flags, char *buf, size_t cap);

void qsim_mesh_free(qsim_mesh *m);

#endif
