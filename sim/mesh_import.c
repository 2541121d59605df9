/* SPDX-License-Identifier: MIT */
/* sim/mesh_import.c - model files through assimp (qsim_mesh_load, sim/mesh.h): the import with
 * its validation and repair, the format prechecks, and the child process that runs it under
 * limits. Compiled with assimp when QSIM_WITH_ASSIMP is 1 (the Makefile sets it from
 * pkg-config; left undefined, it is 1 where <assimp/cimport.h> is on the include path); with 0,
 * qsim_mesh_load refuses every file with a message saying that assimp is missing, and the
 * rest of sim/mesh.h (procedural meshes, .qsm blobs) works as before. */
#define _POSIX_C_SOURCE 200809L /* stat, fork, pipe, poll, setrlimit, clock_gettime */
#include "mesh.h"
#include "mesh_priv.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#ifndef QSIM_WITH_ASSIMP
#if defined(__has_include)
#if __has_include(<assimp/cimport.h>)
#define QSIM_WITH_ASSIMP 1
#else
#define QSIM_WITH_ASSIMP 0
#endif
#else
#define QSIM_WITH_ASSIMP 1
#endif
#endif


#if QSIM_WITH_ASSIMP
#include <ctype.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#define MAX_FILE_BYTES (1024L * 1024L * 1024L) /* refuse bigger inputs (1 GiB) */

static void wr32(uint8_t *p, uint32_t v)
{
    for (int k = 0; k < 4; k++)
        p[k] = (uint8_t)(v >> (8 * k));
}

/* ---- import ----------------------------------------------------------------------------- */

static bool finite3(const double *p)
{
    return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

static void cross3(const double *a, const double *b, const double *c, double out[3])
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    out[0] = u[1] * v[2] - u[2] * v[1];
    out[1] = u[2] * v[0] - u[0] * v[2];
    out[2] = u[0] * v[1] - u[1] * v[0];
}

/* Staging data of an import: every vertex of every mesh in double, faces as global indices. */
typedef struct {
    size_t nv, nf;
    double *p;    /* 3 nv positions */
    double *n;    /* 3 nv file normals (NaN where absent) */
    double *c;    /* 3 nv colours 0..1, or NULL */
    size_t *f;    /* 3 nf face vertex indices */
    size_t *map;  /* nv: new index + 1, 0 = unused */
    double *acc;  /* 3 nv accumulated face normals */
    double *fpn;  /* 3 nv a face normal of some face using the vertex */
    int16_t *q;   /* 3 nv quantized positions */
    int16_t *qn;  /* 3 nv quantized normals */
    uint8_t *qc;  /* 3 nv quantized colours, or NULL */
    size_t *ht;   /* hash table (position groups, then join): old vertex + 1, 0 = empty */
    size_t *grp;  /* nv: first vertex at the same quantized position */
} staging;

/* hash and equality of a vertex's quantized position, and with all, its normal and colour */
static size_t vkey_hash(const staging *s, size_t v, bool all)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a over the 16-bit values */
    for (int k = 0; k < 3; k++) {
        h = (h ^ (uint16_t)s->q[3 * v + k]) * 1099511628211ull;
        if (all)
            h = (h ^ (uint16_t)s->qn[3 * v + k]) * 1099511628211ull;
        if (all && s->qc)
            h = (h ^ s->qc[3 * v + k]) * 1099511628211ull;
    }
    return (size_t)(h ^ (h >> 29));
}

static bool vkey_same(const staging *s, size_t a, size_t b, bool all)
{
    for (int k = 0; k < 3; k++)
        if (s->q[3 * a + k] != s->q[3 * b + k] ||
            (all && s->qn[3 * a + k] != s->qn[3 * b + k]) ||
            (all && s->qc && s->qc[3 * a + k] != s->qc[3 * b + k]))
            return false;
    return true;
}

static void staging_free(staging *s)
{
    free(s->p), free(s->n), free(s->c), free(s->f), free(s->map), free(s->acc), free(s->fpn);
    free(s->q), free(s->qn), free(s->qc), free(s->ht), free(s->grp);
}

static int load_scene(const struct aiScene *sc, const char *path, qsim_mesh *out, char *err,
                      size_t errlen)
{
    staging s;
    memset(&s, 0, sizeof s);
    int rc = -1;
    bool any_rgb = false;
    size_t bad_idx = 0, bad_val = 0, non_tri = 0, degen = 0;

    if (!sc->mMeshes || sc->mNumMeshes == 0) {
        qsim_mesh_msg(err, errlen, "%s: no meshes in the file", path);
        return -1;
    }
    for (unsigned mi = 0; mi < sc->mNumMeshes; mi++) {
        const struct aiMesh *am = sc->mMeshes[mi];
        if (!am || !am->mVertices || !am->mFaces)
            continue;
        s.nv += am->mNumVertices;
        s.nf += am->mNumFaces;
        if (am->mColors[0])
            any_rgb = true;
    }
    if (s.nv == 0 || s.nf == 0) {
        qsim_mesh_msg(err, errlen, "%s: no triangles in the file", path);
        return -1;
    }
    s.p = malloc(3 * s.nv * sizeof *s.p);
    s.n = malloc(3 * s.nv * sizeof *s.n);
    s.c = any_rgb ? malloc(3 * s.nv * sizeof *s.c) : NULL;
    s.f = malloc(3 * s.nf * sizeof *s.f);
    s.map = calloc(s.nv, sizeof *s.map);
    s.acc = calloc(3 * s.nv, sizeof *s.acc);
    s.fpn = calloc(3 * s.nv, sizeof *s.fpn);
    s.q = calloc(3 * s.nv, sizeof *s.q);
    s.qn = calloc(3 * s.nv, sizeof *s.qn);
    s.qc = any_rgb ? calloc(3 * s.nv, 1) : NULL;
    if (!s.p || !s.n || (any_rgb && !s.c) || !s.f || !s.map || !s.acc || !s.fpn || !s.q ||
        !s.qn || (any_rgb && !s.qc)) {
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        goto done;
    }

    /* 1. gather vertices and valid triangles */
    size_t base = 0, nf = 0;
    for (unsigned mi = 0; mi < sc->mNumMeshes; mi++) {
        const struct aiMesh *am = sc->mMeshes[mi];
        if (!am || !am->mVertices || !am->mFaces)
            continue;
        double mat_rgb[3] = {1, 1, 1};
        if (any_rgb && !am->mColors[0] && sc->mMaterials && am->mMaterialIndex < sc->mNumMaterials &&
            sc->mMaterials[am->mMaterialIndex]) {
            struct aiColor4D d;
            if (aiGetMaterialColor(sc->mMaterials[am->mMaterialIndex], AI_MATKEY_COLOR_DIFFUSE,
                                   &d) == aiReturn_SUCCESS)
                mat_rgb[0] = d.r, mat_rgb[1] = d.g, mat_rgb[2] = d.b;
        }
        for (unsigned v = 0; v < am->mNumVertices; v++) {
            double *p = s.p + 3 * (base + v), *n = s.n + 3 * (base + v);
            p[0] = am->mVertices[v].x, p[1] = am->mVertices[v].y, p[2] = am->mVertices[v].z;
            if (am->mNormals)
                n[0] = am->mNormals[v].x, n[1] = am->mNormals[v].y, n[2] = am->mNormals[v].z;
            else
                n[0] = n[1] = n[2] = NAN;
            if (s.c) {
                double *c = s.c + 3 * (base + v);
                if (am->mColors[0])
                    c[0] = am->mColors[0][v].r, c[1] = am->mColors[0][v].g,
                    c[2] = am->mColors[0][v].b;
                else
                    c[0] = mat_rgb[0], c[1] = mat_rgb[1], c[2] = mat_rgb[2];
            }
        }
        for (unsigned fi = 0; fi < am->mNumFaces; fi++) {
            const struct aiFace *fc = &am->mFaces[fi];
            if (fc->mNumIndices != 3 || !fc->mIndices) {
                non_tri++;
                continue;
            }
            const unsigned *ix = fc->mIndices;
            if (ix[0] >= am->mNumVertices || ix[1] >= am->mNumVertices ||
                ix[2] >= am->mNumVertices) {
                bad_idx++;
                continue;
            }
            if (ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2]) {
                degen++;
                continue;
            }
            size_t g[3] = {base + ix[0], base + ix[1], base + ix[2]};
            if (!finite3(s.p + 3 * g[0]) || !finite3(s.p + 3 * g[1]) || !finite3(s.p + 3 * g[2])) {
                bad_val++;
                continue;
            }
            double cr[3];
            cross3(s.p + 3 * g[0], s.p + 3 * g[1], s.p + 3 * g[2], cr);
            if (!finite3(cr) || (cr[0] == 0 && cr[1] == 0 && cr[2] == 0)) {
                degen++; /* zero area (or overflow, impossible for float input) */
                continue;
            }
            s.f[3 * nf] = g[0], s.f[3 * nf + 1] = g[1], s.f[3 * nf + 2] = g[2];
            nf++;
        }
        base += am->mNumVertices;
    }
    if (nf == 0) {
        qsim_mesh_msg(err, errlen,
            "%s: no usable triangles (%zu non-triangles, %zu with a bad index, %zu non-finite, "
            "%zu of zero area)", path, non_tri, bad_idx, bad_val, degen);
        goto done;
    }

    /* 2. bounding box of the used vertices -> centre and radius 1 */
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * nf; i++) {
        const double *p = s.p + 3 * s.f[i];
        for (int k = 0; k < 3; k++) {
            if (p[k] < lo[k])
                lo[k] = p[k];
            if (p[k] > hi[k])
                hi[k] = p[k];
        }
    }
    double ctr[3], r2 = 0;
    for (int k = 0; k < 3; k++)
        ctr[k] = lo[k] / 2 + hi[k] / 2;
    for (size_t i = 0; i < 3 * nf; i++) {
        const double *p = s.p + 3 * s.f[i];
        double d0 = p[0] - ctr[0], d1 = p[1] - ctr[1], d2 = p[2] - ctr[2];
        double d = d0 * d0 + d1 * d1 + d2 * d2;
        if (d > r2)
            r2 = d;
    }
    double rad = sqrt(r2);
    if (!(rad > 0) || !isfinite(rad)) {
        qsim_mesh_msg(err, errlen, "%s: degenerate geometry (bounding radius %g)", path, rad);
        goto done;
    }

    /* 3. quantize used vertices, drop triangles of zero area after quantization */
    for (size_t i = 0; i < 3 * nf; i++) {
        size_t v = s.f[i];
        for (int k = 0; k < 3; k++)
            s.q[3 * v + k] = qsim_mesh_quant((s.p[3 * v + k] - ctr[k]) / rad);
    }
    size_t nt = 0;
    for (size_t t = 0; t < nf; t++) {
        const int16_t *a = s.q + 3 * s.f[3 * t], *b = s.q + 3 * s.f[3 * t + 1],
                      *c = s.q + 3 * s.f[3 * t + 2];
        int64_t u[3], w[3];
        for (int k = 0; k < 3; k++)
            u[k] = b[k] - a[k], w[k] = c[k] - a[k];
        int64_t x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
                z = u[0] * w[1] - u[1] * w[0];
        if (x == 0 && y == 0 && z == 0)
            continue;
        double fn[3] = {(double)x, (double)y, (double)z};
        for (int j = 0; j < 3; j++) {
            size_t v = s.f[3 * t + j];
            for (int k = 0; k < 3; k++)
                s.acc[3 * v + k] += fn[k]; /* |cross| = 2 * area: area-weighted */
            if (s.fpn[3 * v] == 0 && s.fpn[3 * v + 1] == 0 && s.fpn[3 * v + 2] == 0)
                s.fpn[3 * v] = fn[0], s.fpn[3 * v + 1] = fn[1], s.fpn[3 * v + 2] = fn[2];
        }
        for (int j = 0; j < 3; j++)
            s.f[3 * nt + j] = s.f[3 * t + j];
        nt++;
    }
    if (nt == 0) {
        qsim_mesh_msg(err, errlen, "%s: every triangle has zero area after quantization", path);
        goto done;
    }
    if (nt > 65535) {
        qsim_mesh_msg(err, errlen, "%s: %zu triangles (at most 65535)", path, nt);
        goto done;
    }

    /* 4. final attributes of every vertex of a kept triangle: quantized position, normal, colour.
     * map[v]: 0 = unused, SIZE_MAX = used, not yet numbered, else new index + 1. */
    for (size_t i = 0; i < 3 * nt; i++)
        s.map[s.f[i]] = SIZE_MAX;
    size_t nused = 0;
    for (size_t v = 0; v < s.nv; v++)
        nused += s.map[v] != 0;
    size_t hs = 16;
    while (hs < 2 * nused)
        hs <<= 1;
    s.ht = calloc(hs, sizeof *s.ht);
    s.grp = malloc(s.nv * sizeof *s.grp);
    if (!s.ht || !s.grp) {
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        goto done;
    }
    /* smooth normals where the file has none: face normals summed over every vertex at the same
     * quantized position (STL and split meshes have no shared vertices), as GenSmoothNormals */
    for (size_t v = 0; v < s.nv; v++) {
        if (!s.map[v])
            continue;
        size_t h = vkey_hash(&s, v, false) & (hs - 1);
        while (s.ht[h] && !vkey_same(&s, s.ht[h] - 1, v, false))
            h = (h + 1) & (hs - 1);
        if (!s.ht[h])
            s.ht[h] = v + 1;
        size_t g = s.ht[h] - 1;
        s.grp[v] = g;
        if (g != v)
            for (int k = 0; k < 3; k++)
                s.acc[3 * g + k] += s.acc[3 * v + k];
    }
    for (size_t v = 0; v < s.nv; v++) {
        if (!s.map[v])
            continue;
        /* normal: the file's if finite and nonzero, else the area-weighted face normal, else
         * the normal of one face using the vertex (always nonzero: zero-area faces are gone) */
        const double *n = s.n + 3 * v;
        double l2 = finite3(n) ? n[0] * n[0] + n[1] * n[1] + n[2] * n[2] : 0;
        if (!(l2 > 1e-20) || !isfinite(l2)) {
            n = s.acc + 3 * s.grp[v];
            l2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
            /* cancelling faces (a two-sided sheet): small against the faces themselves */
            double f2 = s.fpn[3 * v] * s.fpn[3 * v] + s.fpn[3 * v + 1] * s.fpn[3 * v + 1] +
                        s.fpn[3 * v + 2] * s.fpn[3 * v + 2];
            if (!(l2 > 1e-12 * f2))
                n = s.fpn + 3 * v;
        }
        qsim_mesh_put_normal(s.qn + 3 * v, n);
        if (s.c)
            for (int k = 0; k < 3; k++)
                s.qc[3 * v + k] = qsim_mesh_quant8(s.c[3 * v + k]);
    }
    /* 5. join vertices whose quantized position, normal and colour are all equal (exactly, also
     * across meshes; assimp's JoinIdenticalVertices uses an absolute 1e-5 epsilon, wrong for
     * small-unit models), number them in first-use order. Open-addressing hash, load <= 1/2. */
    memset(s.ht, 0, hs * sizeof *s.ht);
    size_t nvo = 0;
    for (size_t i = 0; i < 3 * nt; i++) {
        size_t v = s.f[i];
        if (s.map[v] != SIZE_MAX)
            continue;
        size_t h = vkey_hash(&s, v, true) & (hs - 1);
        while (s.ht[h] && !vkey_same(&s, s.ht[h] - 1, v, true))
            h = (h + 1) & (hs - 1);
        if (s.ht[h]) {
            s.map[v] = s.map[s.ht[h] - 1];
        } else {
            s.ht[h] = v + 1;
            s.map[v] = ++nvo;
        }
    }
    if (nvo > 65535) {
        qsim_mesh_msg(err, errlen, "%s: %zu vertices (at most 65535)", path, nvo);
        goto done;
    }
    if (qsim_mesh_alloc(out, nvo, nt, s.c != NULL) != 0) {
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        goto done;
    }
    for (size_t i = 0; i < 3 * nt; i++)
        out->idx[i] = (uint16_t)(s.map[s.f[i]] - 1);
    for (size_t v = 0; v < s.nv; v++) {
        if (!s.map[v])
            continue;
        size_t o = s.map[v] - 1;
        for (int k = 0; k < 3; k++) {
            out->pos[3 * o + k] = s.q[3 * v + k];
            out->nrm[3 * o + k] = s.qn[3 * v + k];
            if (s.c)
                out->rgb[3 * o + k] = s.qc[3 * v + k];
        }
    }
    qsim_mesh_name_from_path(out, path);
    qsim_mesh_finish_radius(out);
    if (qs_mesh_check(&out->m) != QS_OK) { /* cannot happen; keep the promise anyway */
        qsim_mesh_free(out);
        qsim_mesh_msg(err, errlen, "%s: internal error: mesh check failed", path);
        goto done;
    }
    rc = 0;
done:
    staging_free(&s);
    return rc;
}

/* Formats that declare element counts up front make assimp allocate them before reading
 * (invalid/OutOfMemory.off: 3.5e11 faces, minutes and gigabytes): refuse an OFF or PLY file
 * whose declared counts exceed its size in bytes (every element takes at least one byte).
 * PLY headers are checked as text before assimp sees them (assimp 5.2 loops forever on a
 * header whose end line is not exactly end_header, e.g. "end_headerX" or end_header followed
 * by another byte than a newline): every byte up to the end line's newline is printable, a
 * byte >= 0x80, tab, CR or LF; the end line is [ \t]*end_header[ \t\r]*\n. Only the first
 * 64 KiB are read (a longer PLY header is refused). 0 = plausible or another format, -1 =
 * refused with a message. */
static bool tok_ieq(const char *a, size_t n, const char *b)
{
    if (strlen(b) != n)
        return false;
    for (size_t i = 0; i < n; i++)
        if (tolower((unsigned char)a[i]) != tolower((unsigned char)b[i]))
            return false;
    return true;
}

#define PRECHECK_BYTES 65536

static int precheck_counts_buf(const char *path, long long size, char *buf, size_t n, char *err,
                               size_t errlen);

static int precheck_counts(const char *path, long long size, char *err, size_t errlen)
{
    char *buf = malloc(PRECHECK_BYTES + 1);
    if (!buf) {
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        qsim_mesh_msg(err, errlen, "%s: %s", path, strerror(errno));
        free(buf);
        return -1;
    }
    size_t n = fread(buf, 1, PRECHECK_BYTES, f);
    fclose(f);
    int rc = precheck_counts_buf(path, size, buf, n, err, errlen);
    free(buf);
    return rc;
}

/* s[0..n) shown in a message: at most 24 bytes, non-printable ones as \xNN */
static void show_bytes(const char *s, size_t n, char *dst, size_t dn)
{
    size_t o = 0;
    for (size_t i = 0; i < n && i < 24 && o + 5 < dn; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c >= 0x20 && c < 0x7f && c != '\\')
            dst[o++] = (char)c;
        else
            o += (size_t)snprintf(dst + o, dn - o, "\\x%02x", c);
    }
    if (n > 24 && o + 4 < dn)
        dst[o++] = '.', dst[o++] = '.', dst[o++] = '.';
    dst[o] = 0;
}

static bool ply_blank(char c)
{
    return c == ' ' || c == '\t';
}

/* The PLY header in buf[0..n) (raw bytes, the "ply" line first), see precheck above. */
static int precheck_ply(const char *path, long long size, const char *buf, size_t n, char *err,
                        size_t errlen)
{
    unsigned line = 0;
    for (size_t i = 0; i < n;) {
        size_t eol = i;
        while (eol < n && buf[eol] != '\n')
            eol++;
        line++;
        size_t t = i;
        while (t < eol && ply_blank(buf[t]))
            t++;
        size_t te = t;
        while (te < eol && !ply_blank(buf[te]) && buf[te] != '\r')
            te++;
        char shown[128];
        if (te - t >= 10 && memcmp(buf + t, "end_header", 10) == 0) {
            size_t k = t + 10;
            while (k < eol && (ply_blank(buf[k]) || buf[k] == '\r'))
                k++;
            if (te != t + 10 || k != eol) {
                show_bytes(buf + t, eol - t, shown, sizeof shown);
                qsim_mesh_msg(err, errlen, "%s: PLY header line %u is \"%s\", not exactly end_header",
                    path, line, shown);
                return -1;
            }
            if (eol == n) {
                qsim_mesh_msg(err, errlen, "%s: PLY header: no newline after end_header (truncated?)",
                    path);
                return -1;
            }
            return 0;
        }
        for (size_t k = i; k < eol; k++) {
            unsigned char c = (unsigned char)buf[k];
            if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
                qsim_mesh_msg(err, errlen, "%s: PLY header line %u has the control byte 0x%02x at offset "
                    "%zu (the header is text)", path, line, c, k);
                return -1;
            }
        }
        if (te - t == 7 && memcmp(buf + t, "element", 7) == 0) {
            /* "element NAME COUNT": the count from a bounded copy of the line */
            char l[256];
            size_t ln = eol - te < sizeof l - 1 ? eol - te : sizeof l - 1;
            memcpy(l, buf + te, ln);
            l[ln] = 0;
            const char *q = l;
            while (ply_blank(*q))
                q++;
            while (*q && !ply_blank(*q))
                q++;
            char *end;
            errno = 0;
            unsigned long long c = strtoull(q, &end, 10);
            if (errno || c > (unsigned long long)size) {
                qsim_mesh_msg(err, errlen, "%s: PLY header declares %s elements in a %lld-byte file",
                    path, errno ? "too many" : "more", size);
                return -1;
            }
        }
        i = eol + 1;
    }
    qsim_mesh_msg(err, errlen, "%s: PLY header without end_header (truncated, or longer than %d bytes?)",
        path, PRECHECK_BYTES);
    return -1;
}

static int precheck_counts_buf(const char *path, long long size, char *buf, size_t n, char *err,
                               size_t errlen)
{
    buf[n] = 0;
    /* the first token, NULs counted as blanks as below */
    size_t i = 0;
    while (i < n && (buf[i] == 0 || isspace((unsigned char)buf[i])))
        i++;
    size_t t0 = i;
    while (i < n && buf[i] != 0 && !isspace((unsigned char)buf[i]))
        i++;
    if (tok_ieq(buf + t0, i - t0, "ply"))
        return precheck_ply(path, size, buf, n, err, errlen);
    for (size_t k = 0; k < n; k++)
        if (buf[k] == 0)
            buf[k] = ' '; /* binary bodies: keep strto* inside the text */
    const char *p = buf + i, *t = buf + t0;
    size_t tl = i - t0;
    const char *dot = strrchr(path, '.');
    bool off_ext = dot && tok_ieq(dot, strlen(dot), ".off");
    unsigned long long cnt[2] = {0, 0};
    size_t kl = strlen("OFF");
    if (off_ext || (tl >= kl && tl <= kl + 3 && tok_ieq(t + tl - kl, kl, "OFF"))) {
        if (!(tl >= kl && tok_ieq(t + tl - kl, kl, "OFF")))
            p = t; /* no keyword: counts first */
        for (int k = 0; k < 2; k++) {
            for (;;) { /* skip blanks and # comments */
                while (isspace((unsigned char)*p))
                    p++;
                if (*p != '#')
                    break;
                while (*p && *p != '\n')
                    p++;
            }
            if (!isdigit((unsigned char)*p))
                return 0; /* let assimp report it */
            errno = 0;
            char *end;
            cnt[k] = strtoull(p, &end, 10);
            if (errno)
                cnt[k] = ~0ull;
            p = end;
        }
        if (cnt[0] > (unsigned long long)size || cnt[1] > (unsigned long long)size) {
            qsim_mesh_msg(err, errlen, "%s: OFF header declares %llu vertices and %llu faces in a "
                "%lld-byte file", path, cnt[0], cnt[1], size);
            return -1;
        }
    }
    return 0;
}

/* Loader errors that mean a face of the file was damaged and silently skipped by assimp
 * (invalid/malformed2.obj: an empty "f" line): the import is refused. Other logged errors
 * (a missing material, an unsupported chunk) are harmless for geometry and ignored. */
static const char *const DAMAGE[] = {"empty face", "invalid face", "face index", "vertex index",
                                     "index out of range", "indices out of range"};

typedef struct {
    bool damaged;
    char what[200];
} log_ctx;

static bool contains_ci(const char *h, const char *n)
{
    size_t ln = strlen(n);
    for (; *h; h++) {
        size_t i = 0;
        while (i < ln && h[i] && tolower((unsigned char)h[i]) == tolower((unsigned char)n[i]))
            i++;
        if (i == ln)
            return true;
    }
    return false;
}

static void log_cb(const char *m, char *user)
{
    log_ctx *c = (log_ctx *)(void *)user;
    if (!m || !c || c->damaged || strncmp(m, "Error", 5) != 0)
        return;
    for (size_t i = 0; i < sizeof DAMAGE / sizeof *DAMAGE; i++)
        if (contains_ci(m, DAMAGE[i])) {
            const char *t = strstr(m, ": ");
            snprintf(c->what, sizeof c->what, "%s", t ? t + 2 : m);
            size_t l = strlen(c->what);
            while (l && (c->what[l - 1] == '\n' || c->what[l - 1] == '\r'))
                c->what[--l] = 0;
            c->damaged = true;
            return;
        }
}

/* The checks that need no importer: argument, file type and size, the format prechecks. */
static int check_file(const char *path, char *err, size_t errlen)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        qsim_mesh_msg(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        qsim_mesh_msg(err, errlen, "%s: not a regular file", path);
        return -1;
    }
    if (st.st_size == 0) {
        qsim_mesh_msg(err, errlen, "%s: empty file", path);
        return -1;
    }
    if (st.st_size > MAX_FILE_BYTES) {
        qsim_mesh_msg(err, errlen, "%s: file too large (%lld bytes, at most %ld)", path,
            (long long)st.st_size, MAX_FILE_BYTES);
        return -1;
    }
    return precheck_counts(path, (long long)st.st_size, err, errlen);
}

/* assimp and the repair, in this process. */
static int import_in_process(const char *path, qsim_mesh *out, char *err, size_t errlen)
{
    struct aiPropertyStore *props = aiCreatePropertyStore();
    if (!props) {
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    aiSetImportPropertyInteger(props, AI_CONFIG_PP_SBP_REMOVE,
                               aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    aiSetImportPropertyInteger(props, AI_CONFIG_PP_FD_REMOVE, 1);
    /* the area check uses an absolute 1e-6: it would drop every face of a small-unit model */
    aiSetImportPropertyInteger(props, AI_CONFIG_PP_FD_CHECKAREA, 0);
    /* no aiProcess_JoinIdenticalVertices: load_scene joins exactly after quantization */
    unsigned flags = aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                     aiProcess_GenSmoothNormals |
                     aiProcess_FindDegenerates | aiProcess_SortByPType |
                     aiProcess_PreTransformVertices;
    log_ctx lc;
    memset(&lc, 0, sizeof lc);
    struct aiLogStream ls = {log_cb, (char *)(void *)&lc};
    aiAttachLogStream(&ls);
    const struct aiScene *sc = aiImportFileExWithProperties(path, flags, NULL, props);
    aiDetachLogStream(&ls);
    aiReleasePropertyStore(props);
    if (sc && lc.damaged) {
        qsim_mesh_msg(err, errlen, "%s: malformed: %s", path, lc.what);
        aiReleaseImport(sc);
        return -1;
    }
    if (!sc) {
        const char *e = aiGetErrorString();
        qsim_mesh_msg(err, errlen, "%s: cannot import: %s", path, e && *e ? e : "unknown assimp error");
        return -1;
    }
    int rc = load_scene(sc, path, out, err, errlen);
    aiReleaseImport(sc);
    return rc;
}

/* ---- isolated import ------------------------------------------------------------------------
 * The child writes one reply on a pipe and exits 0: 16-byte header "QSIR", kind, payload
 * length, CRC-32 of the payload (u32 little-endian each), then the payload: a mesh blob
 * (qsim_mesh_encode_blob, exact), or an error message (at most REPLY_MSG_MAX bytes). The
 * parent reads at most one maximal blob plus the header. The child's stdout goes to
 * /dev/null, its stderr (assimp's assert messages, a sanitizer's report) to a second pipe of
 * which the parent keeps the first CHILD_ERR_KEEP bytes, only to tell a sanitizer's report or
 * out-of-memory death from a crash. */
#define REPLY_HEADER 16u
#define REPLY_MSG_MAX 1024u
#define CHILD_ERR_KEEP 2048u
enum { REPLY_MESH = 1, REPLY_ERROR = 2, REPLY_NOMEM = 3 };

static uint64_t now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static bool write_full(int fd, const uint8_t *p, size_t n)
{
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return false;
        p += w;
        n -= (size_t)w;
    }
    return true;
}

/* This process's address-space size (VmSize), 0 if unknown: the child's RLIMIT_AS is set
 * above it, since a sanitizer's shadow mappings alone exceed any absolute limit. */
static uint64_t address_space_bytes(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    unsigned long long pages = 0;
    int n = fscanf(f, "%llu", &pages);
    fclose(f);
    long ps = sysconf(_SC_PAGESIZE);
    if (n != 1 || ps <= 0)
        return 0;
    return (uint64_t)pages * (uint64_t)ps;
}

/* Lower a resource limit to want (never above the current hard limit: raising it needs
 * privileges). */
static int limit_to(int res, uint64_t soft, uint64_t hard)
{
    struct rlimit r;
    if (getrlimit(res, &r) != 0)
        return -1;
    if (r.rlim_max != RLIM_INFINITY && hard > r.rlim_max)
        hard = r.rlim_max;
    if (soft > hard)
        soft = hard;
    r.rlim_cur = (rlim_t)soft;
    r.rlim_max = (rlim_t)hard;
    return setrlimit(res, &r);
}

/* In the child: import under the limits, reply, _exit (no atexit handlers, no stdio flush of
 * the parent's buffers). */
static void child_import(const char *path, const qsim_mesh_import_opts *o, uint64_t base_as,
                         int wfd, int efd)
{
    /* default action for the signals a crash or a limit raises: the parent sees the signal
     * (a test runner's or sanitizer's handler would otherwise carry on inside the child) */
    static const int sigs[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGSYS,
                               SIGTRAP, SIGXCPU, SIGXFSZ, SIGPIPE, SIGALRM};
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof sigs / sizeof *sigs; i++)
        sigaction(sigs[i], &sa, NULL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    int nul = open("/dev/null", O_RDWR);
    if (nul >= 0) {
        dup2(nul, STDIN_FILENO);
        dup2(nul, STDOUT_FILENO);
        if (nul > STDERR_FILENO)
            close(nul);
    }
    if (efd != STDERR_FILENO) {
        dup2(efd, STDERR_FILENO);
        close(efd);
    }
    uint64_t as = base_as + o->as_bytes;
    if (limit_to(RLIMIT_CORE, 0, 0) != 0 || limit_to(RLIMIT_CPU, o->cpu_s, o->cpu_s + 1u) != 0 ||
        limit_to(RLIMIT_AS, as, as) != 0)
        _exit(3);
    qsim_mesh m;
    char e[REPLY_MSG_MAX + 1];
    e[0] = 0;
    const uint8_t *pl;
    uint8_t *blob = NULL;
    size_t len = 0;
    uint32_t kind;
    if (import_in_process(path, &m, e, sizeof e) == 0 &&
        qsim_mesh_encode_blob(&m.m, &blob, &len, e, sizeof e) == 0) {
        kind = REPLY_MESH, pl = blob;
    } else {
        /* assimp turns std::bad_alloc into an error string; the repair says "out of memory" */
        kind = strstr(e, "bad_alloc") || strstr(e, "out of memory") ? REPLY_NOMEM : REPLY_ERROR;
        pl = (const uint8_t *)e, len = strlen(e);
    }
    uint8_t h[REPLY_HEADER];
    memcpy(h, "QSIR", 4);
    wr32(h + 4, kind);
    wr32(h + 8, (uint32_t)len);
    wr32(h + 12, qs_crc32(pl, len));
    _exit(write_full(wfd, h, sizeof h) && write_full(wfd, pl, len) ? 0 : 4);
}

/* Wait for pid until deadline_ms, then SIGKILL it. *st its status; returns false if it could not
 * be reaped (ECHILD: someone else reaped it). *late: killed here at the deadline. */
static bool reap(pid_t pid, uint64_t deadline_ms, int *st, bool *late)
{
    *late = false;
    for (;;) {
        pid_t r = waitpid(pid, st, WNOHANG);
        if (r == pid)
            return true;
        if (r < 0 && errno != EINTR)
            return false;
        if (now_ms() >= deadline_ms) {
            kill(pid, SIGKILL);
            *late = true;
            while ((r = waitpid(pid, st, 0)) < 0 && errno == EINTR)
                ;
            return r == pid;
        }
        struct timespec ts = {0, 2 * 1000 * 1000};
        nanosleep(&ts, NULL);
    }
}

static void close_pair(int *p)
{
    if (p[0] >= 0)
        close(p[0]);
    if (p[1] >= 0)
        close(p[1]);
    p[0] = p[1] = -1;
}

/* one line: control bytes of a message from the child become blanks */
static void one_line(char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 || *s == 0x7f)
            *s = ' ';
}

static int import_isolated(const char *path, const qsim_mesh_import_opts *o, qsim_mesh *out,
                           char *err, size_t errlen)
{
    const size_t cap = REPLY_HEADER + qs_mesh_blob_bytes(65535, 65535, true);
    uint8_t *buf = malloc(cap + 1); /* + 1: a longer reply is noticed */
    int rp[2] = {-1, -1}, ep[2] = {-1, -1};
    if (!buf) {
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    if (pipe(rp) != 0 || pipe(ep) != 0) {
        qsim_mesh_msg(err, errlen, "%s: cannot start the importer: pipe: %s", path, strerror(errno));
        close_pair(rp), close_pair(ep), free(buf);
        return -1;
    }
    for (int i = 0; i < 2; i++) { /* none of them leaks into a program the caller starts */
        fcntl(rp[i], F_SETFD, FD_CLOEXEC);
        fcntl(ep[i], F_SETFD, FD_CLOEXEC);
    }
    uint64_t base_as = address_space_bytes();
    uint64_t deadline = now_ms() + o->wall_ms;
    pid_t pid = fork();
    if (pid < 0) {
        qsim_mesh_msg(err, errlen, "%s: cannot start the importer: fork: %s", path, strerror(errno));
        close_pair(rp), close_pair(ep), free(buf);
        return -1;
    }
    if (pid == 0) {
        close(rp[0]);
        close(ep[0]);
        child_import(path, o, base_as, rp[1], ep[1]);
        _exit(5); /* not reached */
    }
    close(rp[1]), close(ep[1]);
    rp[1] = ep[1] = -1;

    char ebuf[CHILD_ERR_KEEP + 1];
    size_t got = 0, elen = 0;
    bool r_open = true, e_open = true, timed_out = false, too_long = false;
    while ((r_open || e_open) && !too_long) {
        uint64_t t = now_ms();
        if (t >= deadline) {
            timed_out = true;
            break;
        }
        struct pollfd pf[2];
        int np = 0, ri = -1, ei = -1;
        if (r_open)
            ri = np, pf[np].fd = rp[0], pf[np].events = POLLIN, pf[np++].revents = 0;
        if (e_open)
            ei = np, pf[np].fd = ep[0], pf[np].events = POLLIN, pf[np++].revents = 0;
        uint64_t left = deadline - t;
        int pr = poll(pf, (nfds_t)np, left > 60000 ? 60000 : (int)left);
        if (pr < 0 && errno != EINTR)
            break;
        if (pr <= 0)
            continue;
        if (ri >= 0 && pf[ri].revents) {
            ssize_t r = read(rp[0], buf + got, cap + 1 - got);
            if (r > 0) {
                got += (size_t)r;
                too_long = got > cap;
            } else if (r == 0 || (errno != EINTR && errno != EAGAIN)) {
                r_open = false;
            }
        }
        if (ei >= 0 && pf[ei].revents) {
            char tmp[512];
            ssize_t r = read(ep[0], tmp, sizeof tmp);
            if (r > 0) {
                size_t k = (size_t)r < CHILD_ERR_KEEP - elen ? (size_t)r : CHILD_ERR_KEEP - elen;
                memcpy(ebuf + elen, tmp, k);
                elen += k;
            } else if (r == 0 || (errno != EINTR && errno != EAGAIN)) {
                e_open = false;
            }
        }
    }
    ebuf[elen] = 0;
    close_pair(rp), close_pair(ep);
    if (timed_out || too_long)
        kill(pid, SIGKILL);
    int st = 0;
    bool late = false;
    bool reaped = reap(pid, deadline, &st, &late);
    timed_out = timed_out || late;
    int sig = reaped && WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    bool clean = !timed_out && !too_long && (!reaped || (WIFEXITED(st) && WEXITSTATUS(st) == 0));

    /* a complete reply: header, exact length, CRC */
    uint32_t kind = 0, len = 0;
    if (clean && got >= REPLY_HEADER && memcmp(buf, "QSIR", 4) == 0) {
        len = rd32(buf + 8);
        if ((size_t)len == got - REPLY_HEADER &&
            rd32(buf + 12) == qs_crc32(buf + REPLY_HEADER, len))
            kind = rd32(buf + 4);
    }
    int rc = -1;
    const uint8_t *pl = buf + REPLY_HEADER;
    if (kind == REPLY_MESH) {
        qs_mesh m;
        if (qs_mesh_from_blob(&m, pl, len) == QS_OK) {
            if (qsim_mesh_own_copy(&m, out) != 0) {
                qsim_mesh_msg(err, errlen, "%s: out of memory", path);
            } else {
                qsim_mesh_name_from_path(out, path);
                qsim_mesh_finish_radius(out);
                rc = 0;
            }
            free(buf);
            return rc;
        }
        kind = 0; /* garbled */
    }
    if (kind == REPLY_ERROR && len <= REPLY_MSG_MAX) {
        char m[REPLY_MSG_MAX + 1];
        memcpy(m, pl, len);
        m[len] = 0;
        one_line(m);
        qsim_mesh_msg(err, errlen, "%s", m);
    } else if (timed_out) {
        qsim_mesh_msg(err, errlen, "%s: cannot be read (the importer ran out of time: no reply within %u ms)",
            path, o->wall_ms);
    } else if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP || sig == SIGQUIT) {
        /* from outside (Ctrl-C reaches the child too): not the file's fault */
        qsim_mesh_msg(err, errlen, "%s: cannot be read (the importer was stopped by signal %d)", path, sig);
    } else if (sig == SIGXCPU || (sig == SIGKILL && !too_long)) { /* the hard CPU limit */
        qsim_mesh_msg(err, errlen, "%s: cannot be read (the importer ran out of time: more than %u s of CPU)",
            path, o->cpu_s);
    } else if (kind == REPLY_NOMEM || (strstr(ebuf, "Sanitizer") && (strstr(ebuf, "out of memory") ||
                                                                      strstr(ebuf, "failed to allocate")))) {
        qsim_mesh_msg(err, errlen, "%s: cannot be read (the importer ran out of memory: more than %llu MiB)",
            path, (unsigned long long)(o->as_bytes >> 20));
    } else if (!sig && strstr(ebuf, "Sanitizer")) {
        /* only in a sanitized build: a fault in our own code in the child, not a crash of the
         * importer: named, so that a test sees it */
        char *l = strstr(ebuf, "ERROR: ");
        l = l ? l : strstr(ebuf, "Sanitizer");
        char *nl = strchr(l, '\n');
        if (nl)
            *nl = 0;
        one_line(l);
        qsim_mesh_msg(err, errlen, "%s: cannot be read (the import process failed a sanitizer check: %.200s)",
            path, l);
    } else {
        qsim_mesh_msg(err, errlen, "%s: cannot be read (the importer crashed on it: malformed?)", path);
    }
    free(buf);
    return -1;
}

int qsim_mesh_load_opts(const char *path, const qsim_mesh_import_opts *opts, qsim_mesh *out,
                        char *err, size_t errlen)
{
    static const qsim_mesh_import_opts def = {QSIM_MESH_IMPORT_CPU_S, QSIM_MESH_IMPORT_WALL_MS,
                                              QSIM_MESH_IMPORT_AS_BYTES, false};
    if (!out) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        return -1;
    }
    memset(out, 0, sizeof *out);
    if (!path) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        return -1;
    }
    const qsim_mesh_import_opts *o = opts ? opts : &def;
    if (!o->in_process && (o->cpu_s < 1 || o->cpu_s > 3600 || o->wall_ms < 1 ||
                           o->wall_ms > 3600000u || o->as_bytes < (1ull << 20) ||
                           o->as_bytes > (1ull << 40))) {
        qsim_mesh_msg(err, errlen, "mesh: import limits out of range (CPU 1..3600 s, wall 1..3600000 ms, "
            "address space 1 MiB..1 TiB)");
        return -1;
    }
    if (check_file(path, err, errlen) != 0)
        return -1;
    int rc = o->in_process ? import_in_process(path, out, err, errlen)
                           : import_isolated(path, o, out, err, errlen);
    if (rc != 0)
        qsim_mesh_free(out);
    return rc;
}

#else /* no assimp: procedural meshes and blobs only */

int qsim_mesh_load_opts(const char *path, const qsim_mesh_import_opts *opts, qsim_mesh *out,
                        char *err, size_t errlen)
{
    (void)opts;
    if (!out || !path) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        if (out)
            memset(out, 0, sizeof *out);
        return -1;
    }
    memset(out, 0, sizeof *out);
    struct stat st;
    if (stat(path, &st) != 0) {
        qsim_mesh_msg(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    qsim_mesh_msg(err, errlen, "%s: reading model files (OBJ, PLY, STL, ...) needs assimp, which this build "
        "lacks: install libassimp-dev and rebuild, or convert the file where assimp is installed "
        "(qshade-mesh FILE --blob FILE.qsm) and give the .qsm", path);
    return -1;
}

#endif

int qsim_mesh_load(const char *path, qsim_mesh *out, char *err, size_t errlen)
{
    return qsim_mesh_load_opts(path, NULL, out, err, errlen);
}
