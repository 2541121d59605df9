/* SPDX-License-Identifier: MIT */
/* tests/unit/mesh/mesh_test.h - what the mesh tests share: the assimp-testmodels directory and
 * the models the tests import, file helpers, and the properties every produced mesh has.
 * Include after cmocka.h and sim/mesh.h. */
#ifndef QSHADE_MESH_TEST_H
#define QSHADE_MESH_TEST_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Debian's assimp-testmodels (the package documents itself in /usr/share/doc/assimp-testmodels,
 * the files are here), NULL if absent: the tests that need it say so and skip. */
static inline const char *models_dir(void)
{
    static const char *cand[] = {"/usr/share/assimp/models", "/usr/share/assimp-testmodels"};
    for (size_t i = 0; i < sizeof cand / sizeof *cand; i++) {
        struct stat st;
        if (stat(cand[i], &st) == 0 && S_ISDIR(st.st_mode))
            return cand[i];
    }
    return NULL;
}

/* The valid models the tests import: name, min/max vertices, min/max triangles, expect rgb
 * (plausible ranges around the counts seen with assimp 5.2.5: a newer assimp may split or join
 * a little differently). */
static const struct {
    const char *file;
    unsigned v_lo, v_hi, t_lo, t_hi;
    bool rgb;
} TEST_MODELS[] = {
    {"BLEND/Suzanne_248.blend", 500, 4000, 900, 4000, false},
    {"Collada/teapots.DAE", 1000, 3000, 2500, 3500, false},
    {"OBJ/spider.obj", 700, 1500, 1200, 1400, false},
    {"STL/Spider_binary.stl", 700, 4500, 1200, 1400, false},
    {"STL/Wuson.stl", 1800, 2400, 3600, 3800, false},
    {"OFF/Wuson.off", 1800, 2400, 3600, 3800, false},
    {"OBJ/WusonOBJ.obj", 1800, 12000, 3600, 3800, false},
    {"STL/sphereWithHole.stl", 100, 3000, 100, 5000, false},
    {"Collada/sphere.dae", 40, 3000, 60, 5000, false},
    {"OBJ/cube_with_vertexcolors.obj", 8, 36, 12, 12, true},
    {"PLY/float-color.ply", 3, 3, 1, 1, true},
    {"PLY/cube_binary.ply", 8, 36, 12, 12, false},
};
#define N_TEST_MODELS (sizeof TEST_MODELS / sizeof *TEST_MODELS)

static inline uint8_t *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *len = (size_t)n;
    return b;
}

static inline void write_all(const char *path, const void *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(p, 1, n, f), n);
    fclose(f);
}

static inline void write_text(const char *path, const char *s)
{
    write_all(path, s, strlen(s));
}

/* Properties every mesh we produce has: checks pass, |pos| <= 16384, unit normals, no
 * zero-area triangle after quantization. Returns the radius from the positions. */
static inline double check_mesh_props(const qsim_mesh *q)
{
    const qs_mesh *m = &q->m;
    assert_int_equal(qs_mesh_check(m), QS_OK);
    assert_int_equal(m->scale, 4);
    assert_ptr_equal(m->pos, q->pos);
    double r2 = 0;
    for (size_t i = 0; i < m->n_vert; i++) {
        double p2 = 0, n2 = 0;
        for (int k = 0; k < 3; k++) {
            assert_true(abs(m->pos[3 * i + k]) <= 16384);
            p2 += (double)m->pos[3 * i + k] * m->pos[3 * i + k];
            n2 += (double)m->nrm[3 * i + k] * m->nrm[3 * i + k];
        }
        if (p2 > r2)
            r2 = p2;
        double nl = sqrt(n2) / 16384.0;
        if (fabs(nl - 1.0) > 2e-4) {
            print_error("%s: vertex %zu normal length %.6f\n", q->name, i, nl);
            fail();
        }
    }
    for (size_t t = 0; t < m->n_tri; t++) {
        const int16_t *a = m->pos + 3 * m->idx[3 * t], *b = m->pos + 3 * m->idx[3 * t + 1],
                      *c = m->pos + 3 * m->idx[3 * t + 2];
        int64_t u[3], w[3];
        for (int k = 0; k < 3; k++)
            u[k] = b[k] - a[k], w[k] = c[k] - a[k];
        int64_t x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
                z = u[0] * w[1] - u[1] * w[0];
        assert_false(x == 0 && y == 0 && z == 0);
    }
    double r = sqrt(r2) / 16384.0;
    assert_true(fabs(r - q->radius) < 1e-9);
    return r;
}

/* a and b hold the same mesh, byte for byte */
static inline void expect_same(const qs_mesh *a, const qs_mesh *b)
{
    assert_int_equal(a->n_vert, b->n_vert);
    assert_int_equal(a->n_tri, b->n_tri);
    assert_int_equal(a->scale, b->scale);
    assert_int_equal(a->flags, b->flags);
    assert_memory_equal(a->pos, b->pos, 6u * a->n_vert);
    assert_memory_equal(a->nrm, b->nrm, 6u * a->n_vert);
    assert_int_equal(a->rgb != NULL, b->rgb != NULL);
    if (a->rgb)
        assert_memory_equal(a->rgb, b->rgb, 3u * a->n_vert);
    assert_memory_equal(a->idx, b->idx, 6u * a->n_tri);
}


/* The per-run temp directory of a mesh test: tmp_path(name) inside it; tmp_setup(prefix) and
 * tmp_teardown() make and remove it (cmocka group setup and teardown wrap them). */
static char g_tmp[64];

static const char *tmp_path(const char *name)
{
    static char buf[8][256];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", g_tmp, name);
    return buf[k];
}

static int tmp_setup(const char *prefix)
{
    snprintf(g_tmp, sizeof g_tmp, "/tmp/%s.XXXXXX", prefix);
    return mkdtemp(g_tmp) ? 0 : -1;
}

static int tmp_teardown(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    return system(cmd) == 0 ? 0 : -1;
}

#endif
