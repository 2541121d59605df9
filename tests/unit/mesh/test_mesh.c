/* SPDX-License-Identifier: MIT */
/* tests/unit/mesh/test_mesh.c - qshade/mesh.h (blob decoder, checks, CRC) and sim/mesh.h (procedural
 * meshes, assimp import and repair, header and blob output).
 *
 * The blob decoder gets every truncation and every single-bit flip of a small blob, each in a
 * malloc'ed buffer of exactly that length (ASan catches any over-read). Real meshes come from
 * Debian's assimp-testmodels (/usr/share/assimp/models); that part is skipped with a message
 * if the directory is absent. Run from the repository root (the Makefile does). */
#define _XOPEN_SOURCE 700 /* mkdtemp */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "qshade/mesh.h"
#include "mesh.h"
#include "mesh/mesh_test.h"

/* Every triangle faces outward: cross product against a direction out of the surface. For
 * the sphere and cube the centroid; for the torus the mean vertex normal. */
static void check_outward(const qsim_mesh *q, bool use_normal)
{
    const qs_mesh *m = &q->m;
    for (size_t t = 0; t < m->n_tri; t++) {
        double v[3][3], d[3] = {0, 0, 0};
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) {
                size_t vi = m->idx[3 * t + j];
                v[j][k] = m->pos[3 * vi + k];
                d[k] += use_normal ? m->nrm[3 * vi + k] : m->pos[3 * vi + k];
            }
        double u[3], w[3];
        for (int k = 0; k < 3; k++)
            u[k] = v[1][k] - v[0][k], w[k] = v[2][k] - v[0][k];
        double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
        assert_true(c[0] * d[0] + c[1] * d[1] + c[2] * d[2] > 0);
    }
}

/* ---- CRC and sizes ---------------------------------------------------------------------- */

static void test_crc_vectors(void **state)
{
    (void)state;
    assert_int_equal(qs_crc32((const uint8_t *)"123456789", 9), 0xCBF43926u);
    assert_int_equal(qs_crc32((const uint8_t *)"", 0), 0u);
    assert_int_equal(qs_crc32(NULL, 0), 0u);
    assert_int_equal(qs_crc32((const uint8_t *)"a", 1), 0xE8B7BE43u);
    const char *fox = "The quick brown fox jumps over the lazy dog";
    assert_int_equal(qs_crc32((const uint8_t *)fox, strlen(fox)), 0x414FA339u);
    uint8_t z[32] = {0}, ff[32];
    memset(ff, 0xFF, sizeof ff);
    assert_int_equal(qs_crc32(z, 32), 0x190A55ADu);
    assert_int_equal(qs_crc32(ff, 32), 0xFF6CAB0Bu);
}

static void test_blob_bytes(void **state)
{
    (void)state;
    assert_int_equal(qs_mesh_blob_bytes(1, 1, false), 16 + 12 + 6 + 4);
    assert_int_equal(qs_mesh_blob_bytes(1, 1, true), 16 + 12 + 3 + 1 + 6 + 4);
    assert_int_equal(qs_mesh_blob_bytes(2, 1, true), 16 + 24 + 6 + 6 + 4);
    assert_int_equal(qs_mesh_blob_bytes(0, 0, false), 20);
    assert_int_equal(qs_mesh_blob_bytes(65535, 65535, true),
                     16 + 12 * 65535 + 3 * 65535 + 1 + 6 * 65535 + 4);
    for (unsigned n = 1; n < 40; n++) /* every blob size is even: the CRC is 2-aligned too */
        assert_int_equal(qs_mesh_blob_bytes((uint16_t)n, 7, true) % 2, 0);
}

/* ---- procedural ------------------------------------------------------------------------- */

static void test_procedural(void **state)
{
    (void)state;
    qsim_mesh q;
    assert_int_equal(qsim_mesh_sphere(32, 32, false, &q), 0);
    assert_int_equal(q.m.n_vert, 1089);
    assert_int_equal(q.m.n_tri, 1984);
    assert_null(q.m.rgb);
    assert_true(fabs(check_mesh_props(&q) - 1.0) < 1e-4);
    check_outward(&q, false);
    qsim_mesh_free(&q);

    for (int st = 3; st <= 40; st += 37)
        for (int sl = 3; sl <= 41; sl += 19) {
            assert_int_equal(qsim_mesh_sphere(st, sl, true, &q), 0);
            assert_int_equal(q.m.n_vert, (st + 1) * (sl + 1));
            assert_int_equal(q.m.n_tri, 2 * sl * (st - 1));
            assert_non_null(q.m.rgb);
            check_mesh_props(&q);
            check_outward(&q, false);
            qsim_mesh_free(&q);
        }
    assert_int_equal(qsim_mesh_sphere(180, 180, false, &q), 0); /* 32761 v, 64440 t */
    assert_int_equal(q.m.n_tri, 2 * 180 * 179);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_sphere(2, 32, false, &q), -1);
    assert_int_equal(qsim_mesh_sphere(32, 256, false, &q), -1);
    assert_int_equal(qsim_mesh_sphere(255, 255, false, &q), -1); /* 65536 vertices */
    assert_null(q.pos);
    qsim_mesh_free(&q);

    assert_int_equal(qsim_mesh_torus(48, 24, 0.4, false, &q), 0);
    assert_int_equal(q.m.n_vert, 49 * 25);
    assert_int_equal(q.m.n_tri, 2 * 48 * 24);
    assert_true(fabs(check_mesh_props(&q) - 1.0) < 1e-4);
    check_outward(&q, true);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_torus(3, 3, 0.9, true, &q), 0);
    assert_int_equal(q.m.n_vert, 16);
    assert_int_equal(q.m.n_tri, 18);
    check_outward(&q, true);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_torus(48, 24, 0.0, false, &q), -1);
    assert_int_equal(qsim_mesh_torus(48, 24, 1.0, false, &q), -1);
    assert_int_equal(qsim_mesh_torus(48, 24, NAN, false, &q), -1);
    assert_int_equal(qsim_mesh_torus(2, 24, 0.3, false, &q), -1);

    assert_int_equal(qsim_mesh_cube(true, &q), 0);
    assert_int_equal(q.m.n_vert, 24);
    assert_int_equal(q.m.n_tri, 12);
    assert_true(fabs(check_mesh_props(&q) - 1.0) < 1e-4);
    check_outward(&q, false);
    /* flat normals: the three vertices of a triangle share the normal */
    for (int t = 0; t < 12; t++)
        for (int k = 0; k < 3; k++) {
            assert_int_equal(q.nrm[3 * q.idx[3 * t] + k], q.nrm[3 * q.idx[3 * t + 1] + k]);
            assert_int_equal(q.nrm[3 * q.idx[3 * t] + k], q.nrm[3 * q.idx[3 * t + 2] + k]);
        }
    /* colour (0.6 + 0.4 p) * 255 */
    for (int v = 0; v < 24; v++)
        for (int k = 0; k < 3; k++)
            assert_int_equal(q.rgb[3 * v + k], lround((0.6 + 0.4 * q.pos[3 * v + k] / 16384.0) * 255));
    qsim_mesh_free(&q);

    char err[256];
    assert_int_equal(qsim_mesh_from_spec("sphere:32:32", &q, err, sizeof err), 0);
    assert_int_equal(q.m.n_vert, 1089);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_from_spec("sphere", &q, err, sizeof err), 0);
    assert_int_equal(q.m.n_tri, 1984);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_from_spec("torus:10:8:0.25:rgb", &q, err, sizeof err), 0);
    assert_int_equal(q.m.n_tri, 160);
    assert_non_null(q.m.rgb);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_from_spec("torus", &q, err, sizeof err), 0);
    assert_int_equal(q.m.n_tri, 2304);
    qsim_mesh_free(&q);
    assert_int_equal(qsim_mesh_from_spec("cube", &q, err, sizeof err), 0);
    qsim_mesh_free(&q);
    const char *bad[] = {"sphere:32", "sphere:x:y", "sphere:1:32", "sphere:32:32:7", "torus:3",
                         "torus:8:8:1.5", "cube:3", "sphere:32:32junk", "no/such/file.obj"};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        err[0] = 0;
        assert_int_equal(qsim_mesh_from_spec(bad[i], &q, err, sizeof err), -1);
        assert_true(err[0] != 0);
        assert_null(q.pos);
    }
}

/* ---- blob ------------------------------------------------------------------------------- */

/* qsim_mesh_facet: three vertices of its own per triangle, the positions and colours of the
 * source, one outward unit normal (Q1.14) per triangle; refused past 65535 vertices */
static void test_facet(void **state)
{
    (void)state;
    qsim_mesh s, f;
    assert_int_equal(qsim_mesh_sphere(12, 16, true, &s), 0);
    assert_int_equal(qsim_mesh_facet(&s.m, &f), 0);
    assert_int_equal(qs_mesh_check(&f.m), QS_OK);
    assert_int_equal(f.m.n_tri, s.m.n_tri);
    assert_int_equal(f.m.n_vert, 3 * s.m.n_tri);
    assert_int_equal(f.m.scale, s.m.scale);
    assert_non_null(f.m.rgb);
    for (uint32_t t = 0; t < f.m.n_tri; t++) {
        double c[3] = {0, 0, 0}, len2 = 0, out = 0;
        for (int i = 0; i < 3; i++) {
            const uint32_t v = f.m.idx[3 * t + i], o = s.m.idx[3 * t + i];
            assert_int_equal(v, 3 * t + (uint32_t)i);
            assert_memory_equal(&f.m.pos[3 * v], &s.m.pos[3 * o], 6);
            assert_memory_equal(&f.m.rgb[3 * v], &s.m.rgb[3 * o], 3);
            assert_memory_equal(&f.m.nrm[3 * v], &f.m.nrm[3 * (3 * t)], 6); /* one normal */
            for (int k = 0; k < 3; k++) c[k] += f.m.pos[3 * v + k];
        }
        for (int k = 0; k < 3; k++) {
            len2 += (double)f.m.nrm[9 * t + k] * f.m.nrm[9 * t + k];
            out += (double)f.m.nrm[9 * t + k] * c[k]; /* the sphere's centre is the origin */
        }
        assert_true(fabs(sqrt(len2) - 16384.0) < 2.0);
        assert_true(out > 0);
    }
    qsim_mesh_free(&f);
    qsim_mesh_free(&s);
    assert_int_equal(qsim_mesh_sphere(140, 200, false, &s), 0); /* 55,600 triangles: 166,800 vertices */
    assert_int_equal(qsim_mesh_facet(&s.m, &f), -1);
    assert_null(f.m.pos);
    qsim_mesh_free(&s);
}

static void test_blob_round_trip(void **state)
{
    (void)state;
    char err[256];
    for (int c = 0; c < 6; c++) {
        qsim_mesh q;
        switch (c) {
        case 0: assert_int_equal(qsim_mesh_sphere(32, 32, false, &q), 0); break;
        case 1: assert_int_equal(qsim_mesh_sphere(32, 32, true, &q), 0); break; /* 1089: odd */
        case 2: assert_int_equal(qsim_mesh_sphere(4, 4, true, &q), 0); break;   /* 25: odd */
        case 3: assert_int_equal(qsim_mesh_torus(3, 4, 0.5, true, &q), 0); break; /* 20 */
        case 4: assert_int_equal(qsim_mesh_cube(false, &q), 0); break;
        default: assert_int_equal(qsim_mesh_cube(true, &q), 0); break;
        }
        const char *path = tmp_path("rt.qsm");
        assert_int_equal(qsim_mesh_write_blob(&q, path, err, sizeof err), 0);
        size_t len;
        uint8_t *b = read_all(path, &len);
        assert_int_equal(len, qs_mesh_blob_bytes(q.m.n_vert, q.m.n_tri, q.m.rgb != NULL));
        assert_memory_equal(b, "QSM1", 4);
        qs_mesh m;
        assert_int_equal(qs_mesh_from_blob(&m, b, len), QS_OK);
        expect_same(&q.m, &m);
        /* pointers into the blob at the documented offsets */
        size_t nv = q.m.n_vert;
        assert_ptr_equal((const void *)m.pos, b + 16);
        assert_ptr_equal((const void *)m.nrm, b + 16 + 6 * nv);
        if (m.rgb)
            assert_ptr_equal(m.rgb, b + 16 + 12 * nv);
        assert_ptr_equal((const void *)m.idx,
                         b + 16 + 12 * nv + (m.rgb ? 3 * nv + (nv & 1) : 0));
        assert_int_equal((uintptr_t)m.idx % 2, 0);
        assert_int_equal(qs_mesh_check(&m), QS_OK);
        /* in-memory encoder gives the same bytes */
        uint8_t *e;
        size_t elen;
        assert_int_equal(qsim_mesh_encode_blob(&q.m, &e, &elen, err, sizeof err), 0);
        assert_int_equal(elen, len);
        assert_memory_equal(e, b, len);
        free(e);
        /* read back as an owned mesh, also through the spec */
        qsim_mesh r;
        assert_int_equal(qsim_mesh_read_blob(path, &r, err, sizeof err), 0);
        expect_same(&q.m, &r.m);
        assert_true(fabs(r.radius - q.radius) < 1e-12);
        qsim_mesh_free(&r);
        assert_int_equal(qsim_mesh_from_spec(path, &r, err, sizeof err), 0);
        expect_same(&q.m, &r.m);
        qsim_mesh_free(&r);
        free(b);
        qsim_mesh_free(&q);
    }
}

/* A tiny blob: 3 vertices (odd: a pad byte after rgb), 1 triangle, rgb. */
static uint8_t *small_blob(size_t *len, bool rgb)
{
    static const int16_t pos[9] = {0, 0, 0, 16384, 0, 0, 0, 16384, 0};
    static const int16_t nrm[9] = {0, 0, 16384, 0, 0, 16384, 0, 0, 16384};
    static const uint8_t col[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    static const uint16_t idx[3] = {0, 1, 2};
    qs_mesh m = {pos, nrm, rgb ? col : NULL, idx, 3, 1, 4, 0};
    uint8_t *b;
    char err[128];
    assert_int_equal(qsim_mesh_encode_blob(&m, &b, len, err, sizeof err), 0);
    return b;
}

static void recrc(uint8_t *b, size_t len)
{
    uint32_t c = qs_crc32(b, len - 4);
    for (int k = 0; k < 4; k++)
        b[len - 4 + k] = (uint8_t)(c >> (8 * k));
}

static void wr16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8);
}

/* decode a copy in an exact-size heap buffer; *m must stay untouched on error */
static qs_err decode_copy(const uint8_t *src, size_t len)
{
    uint8_t *c = malloc(len ? len : 1);
    assert_non_null(c);
    memcpy(c, src, len);
    qs_mesh m, sentinel;
    memset(&m, 0xA5, sizeof m);
    memcpy(&sentinel, &m, sizeof m);
    qs_err e = qs_mesh_from_blob(&m, c, len);
    if (e != QS_OK)
        assert_memory_equal(&m, &sentinel, sizeof m);
    free(c);
    return e;
}

static void test_blob_corruption(void **state)
{
    (void)state;
    for (int rgb = 0; rgb < 2; rgb++) {
        size_t len;
        uint8_t *b = small_blob(&len, rgb);
        assert_int_equal(len, rgb ? 72u : 62u);
        assert_int_equal(decode_copy(b, len), QS_OK);
        /* truncated at every length, and one byte too long */
        for (size_t n = 0; n < len; n++)
            assert_int_equal(decode_copy(b, n), QS_EPROTO);
        uint8_t *longer = calloc(len + 2, 1);
        memcpy(longer, b, len);
        assert_int_equal(qs_mesh_from_blob(&(qs_mesh){0}, longer, len + 1), QS_EPROTO);
        assert_int_equal(qs_mesh_from_blob(&(qs_mesh){0}, longer, len + 2), QS_EPROTO);
        free(longer);
        /* every single-bit flip */
        for (size_t i = 0; i < len; i++)
            for (int bit = 0; bit < 8; bit++) {
                b[i] ^= (uint8_t)(1u << bit);
                qs_err e = decode_copy(b, len);
                if (e == QS_OK) {
                    print_error("flip byte %zu bit %d accepted\n", i, bit);
                    fail();
                }
                b[i] ^= (uint8_t)(1u << bit);
            }
        /* random garbage of every length up to 3x: never OK, never a crash (ASan) */
        uint32_t s = 12345;
        for (size_t n = 0; n < 3 * len; n++) {
            uint8_t *g = malloc(n + 1);
            for (size_t i = 0; i < n; i++)
                g[i] = (uint8_t)((s = s * 1664525u + 1013904223u) >> 24);
            if (n >= 4)
                memcpy(g, "QSM1\1\0", n >= 6 ? 6 : 4);
            qs_mesh m;
            assert_int_not_equal(qs_mesh_from_blob(&m, g, n), QS_OK);
            free(g);
        }
        free(b);
    }

    size_t len;
    uint8_t *b = small_blob(&len, true), *c = malloc(len + 2);
    qs_mesh m;
#define FRESH() memcpy(c, b, len)
    FRESH(); c[0] = 'X'; recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_EPROTO); /* magic */
    FRESH(); wr16(c + 4, 3); recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_EPROTO); /* version */
    FRESH(); wr16(c + 4, 0); recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_EPROTO);
    FRESH(); wr16(c + 6, 0x41); recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_EPROTO); /* unknown flag */
    FRESH(); c[16 + 36 + 9] = 1; recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_EPROTO); /* pad byte */
    FRESH(); c[len - 1] ^= 0x80;
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_EPROTO); /* CRC */
    FRESH(); wr16(c + 16 + 36 + 10 + 4, 3); recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_ERANGE); /* index == n_vert */
    FRESH(); wr16(c + 16 + 36 + 10, 0xFFFF); recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_ERANGE);
    FRESH(); memset(c + 12, 0, 4); recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_ERANGE); /* zero scale */
    FRESH(); c[15] = 0x80; recrc(c, len);
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_ERANGE); /* negative scale */
    FRESH(); wr16(c + 12, 0), wr16(c + 14, 2); recrc(c, len);   /* 2^17: 16384 * 2^17 = 2^31 */
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_ERANGE);
    FRESH(); wr16(c + 12, 0xFFFF), wr16(c + 14, 1); recrc(c, len); /* 2^17 - 1: fits */
    assert_int_equal(qs_mesh_from_blob(&m, c, len), QS_OK);
    assert_int_equal(m.scale, 131071);
    /* misaligned (odd address) blob, NULLs */
    uint8_t *odd = malloc(len + 1);
    memcpy(odd + 1, b, len);
    assert_int_equal(qs_mesh_from_blob(&m, odd + 1, len), QS_EINVAL);
    free(odd);
    assert_int_equal(qs_mesh_from_blob(NULL, b, len), QS_EINVAL);
    assert_int_equal(qs_mesh_from_blob(&m, NULL, len), QS_EINVAL);
    /* no triangles: fine, idx NULL; no vertices: ERANGE */
    uint8_t e0[16 + 12 + 4] = {'Q', 'S', 'M', '1', 1, 0, 0, 0, 1, 0, 0, 0, 4, 0, 0, 0};
    recrc(e0, sizeof e0);
    assert_int_equal(qs_mesh_from_blob(&m, e0, sizeof e0), QS_OK);
    assert_null(m.idx);
    assert_int_equal(m.n_tri, 0);
    uint8_t e1[20] = {'Q', 'S', 'M', '1', 1, 0, 0, 0, 0, 0, 0, 0, 4, 0, 0, 0};
    recrc(e1, sizeof e1);
    assert_int_equal(qs_mesh_from_blob(&m, e1, sizeof e1), QS_ERANGE);
    free(c);
    free(b);
}

/* The rules of QS_MESH_F_* (qshade/mesh.h), written out again */
static bool flags_ok(unsigned f)
{
    if (f & ~QS_MESH_F_ALL)
        return false;
    if (f && !(f & QS_MESH_F_ANALYSED))
        return false;
    return !(f & QS_MESH_F_CONVEX) || (f & QS_MESH_F_CLOSED);
}

/* Version 2 carries the analysis flags in header bits 1..5; version 1 still loads (flags 0)
 * and refuses those bits; every flags value of either version against the rules. */
static void test_blob_versions(void **state)
{
    (void)state;
    char err[256];
    for (int c = 0; c < 4; c++) {
        qsim_mesh q;
        switch (c) {
        case 0: assert_int_equal(qsim_mesh_cube(false, &q), 0); break;
        case 1: assert_int_equal(qsim_mesh_cube(true, &q), 0); break;
        case 2: assert_int_equal(qsim_mesh_sphere(4, 4, true, &q), 0); break; /* 25: a pad byte */
        default: assert_int_equal(qsim_mesh_torus(3, 4, 0.5, false, &q), 0); break;
        }
        qs_mesh_info info;
        assert_int_equal(qsim_mesh_analyze(&q, &info, err, sizeof err), 0);
        assert_int_equal(q.m.flags, info.flags);
        static const uint16_t want[4] = {QS_MESH_F_ALL, QS_MESH_F_ALL & ~QS_MESH_F_UNIFORM_RGB,
                                         /* 4 x 4: convex even as rounded to steps */
                                         QS_MESH_F_ANALYSED | QS_MESH_F_CLOSED | QS_MESH_F_CONVEX,
                                         QS_MESH_F_ANALYSED | QS_MESH_F_CLOSED | QS_MESH_F_UNIFORM_RGB};
        assert_int_equal(q.m.flags, want[c]);
        uint8_t *b;
        size_t len;
        assert_int_equal(qsim_mesh_encode_blob(&q.m, &b, &len, err, sizeof err), 0);
        assert_int_equal(b[4] | b[5] << 8, 2);
        assert_int_equal(QS_MESH_BLOB_VERSION, 2);
        unsigned hf = (unsigned)(b[6] | b[7] << 8);
        assert_int_equal(hf, (q.m.rgb ? 1u : 0u) | (unsigned)q.m.flags << 1);
        assert_int_equal(hf & ~(QS_MESH_BLOB_F_RGB | QS_MESH_BLOB_F_ANALYSIS), 0);
        qs_mesh m;
        assert_int_equal(qs_mesh_from_blob(&m, b, len), QS_OK);
        expect_same(&q.m, &m); /* flags included */
        /* through a file: the owned copy keeps the claim */
        const char *path = tmp_path("v2.qsm");
        assert_int_equal(qsim_mesh_write_blob(&q, path, err, sizeof err), 0);
        qsim_mesh r;
        assert_int_equal(qsim_mesh_read_blob(path, &r, err, sizeof err), 0);
        assert_int_equal(r.m.flags, q.m.flags);
        qsim_mesh_free(&r);
        /* as version 1: the same arrays, flags 0 */
        uint8_t *v1 = malloc(len);
        memcpy(v1, b, len);
        wr16(v1 + 4, 1), wr16(v1 + 6, (uint16_t)(hf & QS_MESH_BLOB_F_RGB));
        recrc(v1, len);
        memset(&m, 0x33, sizeof m);
        assert_int_equal(qs_mesh_from_blob(&m, v1, len), QS_OK);
        assert_int_equal(m.flags, 0);
        qs_mesh q0 = q.m;
        q0.flags = 0;
        expect_same(&q0, &m);
        /* every flags word: version 1 takes bit 0 only; version 2 bit 0 and bits 1..5 as
         * the rules allow; what it loads is exactly those bits */
        for (unsigned f = 0; f < 0x10000u; f++) {
            if (((f & 1u) != 0) != (q.m.rgb != NULL))
                continue; /* bit 0 changes the layout: the length check refuses it */
            for (unsigned ver = 1; ver <= 2; ver++) {
                wr16(v1 + 4, (uint16_t)ver), wr16(v1 + 6, (uint16_t)f);
                recrc(v1, len);
                bool ok = ver == 1 ? f <= 1u : (f & ~0x3Fu) == 0 && flags_ok(f >> 1);
                qs_err e = qs_mesh_from_blob(&m, v1, len);
                if (e != (ok ? QS_OK : QS_EPROTO)) {
                    print_error("version %u flags 0x%04x: %s\n", ver, f, qs_err_name(e));
                    fail();
                }
                if (ok)
                    assert_int_equal(m.flags, ver == 1 ? 0u : f >> 1);
            }
        }
        free(v1);
        free(b);
        qsim_mesh_free(&q);
    }
}

static void test_mesh_check(void **state)
{
    (void)state;
    static const int16_t pos[9] = {0, 0, 0, 16384, 0, 0, 0, -16384, 0};
    static const int16_t nrm[9] = {0, 0, 16384, 0, 0, 16384, 0, 0, 16384};
    static const uint16_t idx[3] = {0, 1, 2}, bad_idx[3] = {0, 3, 2};
    qs_mesh m = {pos, nrm, NULL, idx, 3, 1, 4, 0};
    assert_int_equal(qs_mesh_check(&m), QS_OK);
    assert_int_equal(qs_mesh_check(NULL), QS_EINVAL);
    qs_mesh t = m;
    t.pos = NULL;
    assert_int_equal(qs_mesh_check(&t), QS_EINVAL);
    t = m, t.nrm = NULL;
    assert_int_equal(qs_mesh_check(&t), QS_EINVAL);
    t = m, t.idx = NULL;
    assert_int_equal(qs_mesh_check(&t), QS_EINVAL);
    t.n_tri = 0;
    assert_int_equal(qs_mesh_check(&t), QS_OK);
    t = m, t.pos = (const int16_t *)(uintptr_t)((uintptr_t)pos + 1);
    assert_int_equal(qs_mesh_check(&t), QS_EINVAL);
    t = m, t.idx = bad_idx;
    assert_int_equal(qs_mesh_check(&t), QS_ERANGE);
    t = m, t.n_vert = 0;
    assert_int_equal(qs_mesh_check(&t), QS_ERANGE);
    t = m, t.scale = 0;
    assert_int_equal(qs_mesh_check(&t), QS_ERANGE);
    t = m, t.scale = -4;
    assert_int_equal(qs_mesh_check(&t), QS_ERANGE);
    t = m, t.scale = 131071; /* 16384 * 131071 < 2^31 */
    assert_int_equal(qs_mesh_check(&t), QS_OK);
    t.scale = 131072;
    assert_int_equal(qs_mesh_check(&t), QS_ERANGE);
    char err[128];
    uint8_t *b;
    size_t n;
    assert_int_equal(qsim_mesh_encode_blob(&t, &b, &n, err, sizeof err), -1);
    assert_true(strstr(err, "QS_ERANGE") != NULL);
    /* flags: every 16-bit value against the rules; a refused one is not encoded either */
    for (unsigned f = 0; f < 0x10000u; f++) {
        t = m, t.flags = (uint16_t)f;
        assert_int_equal(qs_mesh_check(&t), flags_ok(f) ? QS_OK : QS_ERANGE);
    }
    t = m, t.flags = QS_MESH_F_CLOSED; /* a result without ANALYSED */
    assert_int_equal(qsim_mesh_encode_blob(&t, &b, &n, err, sizeof err), -1);
    t.flags = QS_MESH_F_ANALYSED | QS_MESH_F_CONVEX; /* convex, not closed */
    assert_int_equal(qs_mesh_check_max(&t, NULL), QS_ERANGE);
    t.flags = QS_MESH_F_ANALYSED | QS_MESH_F_CONVEX | QS_MESH_F_CLOSED;
    uint32_t pm = 0;
    assert_int_equal(qs_mesh_check_max(&t, &pm), QS_OK);
    assert_int_equal(pm, 16384);
}

/* ---- C header ----------------------------------------------------------------------------- */

static void test_header_compiles(void **state)
{
    (void)state;
    if (access("firmware/include/qshade/mesh.h", R_OK) != 0) {
        printf("test_header_compiles: skipped (not run from the repository root)\n");
        return;
    }
    char err[256];
    qsim_mesh a, c;
    assert_int_equal(qsim_mesh_sphere(5, 7, true, &a), 0);
    assert_int_equal(qsim_mesh_cube(false, &c), 0);
    qs_mesh_info info; /* the cube analysed (every flag), the ball not (flags 0) */
    assert_int_equal(qsim_mesh_analyze(&c, &info, err, sizeof err), 0);
    assert_int_equal(c.m.flags, QS_MESH_F_ALL);
    assert_int_equal(qsim_mesh_write_header(&a, tmp_path("ball.h"), "ball", err, sizeof err), 0);
    assert_int_equal(qsim_mesh_write_header(&c, tmp_path("box.h"), "box_mesh", err, sizeof err),
                     0);
    assert_int_equal(qsim_mesh_write_header(&c, tmp_path("x.h"), "1bad", err, sizeof err), -1);
    assert_int_equal(qsim_mesh_write_header(&c, tmp_path("x.h"), "a-b", err, sizeof err), -1);
    assert_int_equal(qsim_mesh_write_header(&c, "/nonexistent/dir/x.h", "ok", err, sizeof err),
                     -1);
    /* a program that includes both, checks them and prints their CRCs */
    write_text(tmp_path("main.c"),
               "#include <stdio.h>\n#include \"ball.h\"\n#include \"box.h\"\n"
               "extern int other(void);\n"
               "static unsigned long crc(const void *p, size_t n) {\n"
               "    return (unsigned long)qs_crc32((const uint8_t *)p, n); }\n"
               "static void show(const qs_mesh *m) {\n"
               "    printf(\"%d %u %u %ld %x %lx %lx %lx %lx\\n\", (int)qs_mesh_check(m), m->n_vert,\n"
               "           m->n_tri, (long)m->scale, (unsigned)m->flags, crc(m->pos, 6u * m->n_vert),\n"
               "           crc(m->nrm, 6u * m->n_vert), m->rgb ? crc(m->rgb, 3u * m->n_vert) : 0ul,\n"
               "           crc(m->idx, 6u * m->n_tri)); }\n"
               "int main(void) { show(&ball); show(&box_mesh); return other() != 1089; }\n");
    write_text(tmp_path("other.c"),
               "#define QSM_DECLARE_ONLY\n#include \"ball.h\"\n"
               "int other(void);\nint other(void) { return ball.n_vert == 48 ? 1089 : 0; }\n");
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "cc -std=c11 -pedantic -Wall -Wextra -Wconversion -Wshadow -Wstrict-prototypes "
             "-Wmissing-prototypes -Wundef -Werror -Ifirmware/include -Ifirmware/config -I%s "
             "-c %s -o %s && "
             "cc -std=c11 -Wall -Werror -Ifirmware/include -Ifirmware/config -I%s %s %s "
             "firmware/src/mesh/mesh.c firmware/src/crc/crc32.c -o %s && %s > %s",
             g_tmp, tmp_path("main.c"), tmp_path("main.o"), g_tmp, tmp_path("main.c"),
             tmp_path("other.c"), tmp_path("prog"), tmp_path("prog"), tmp_path("out.txt"));
    int rc = system(cmd);
    assert_int_equal(rc, 0);
    FILE *f = fopen(tmp_path("out.txt"), "r");
    assert_non_null(f);
    const qsim_mesh *ms[2] = {&a, &c};
    for (int i = 0; i < 2; i++) {
        const qs_mesh *m = &ms[i]->m;
        char want[256], got[256];
        snprintf(want, sizeof want, "%d %u %u %ld %x %lx %lx %lx %lx\n", 0, m->n_vert, m->n_tri,
                 (long)m->scale, (unsigned)m->flags,
                 (unsigned long)qs_crc32((const uint8_t *)m->pos, 6u * m->n_vert),
                 (unsigned long)qs_crc32((const uint8_t *)m->nrm, 6u * m->n_vert),
                 m->rgb ? (unsigned long)qs_crc32(m->rgb, 3u * m->n_vert) : 0ul,
                 (unsigned long)qs_crc32((const uint8_t *)m->idx, 6u * m->n_tri));
        assert_non_null(fgets(got, sizeof got, f));
        assert_string_equal(got, want);
    }
    fclose(f);
    /* the flags as the header spells them */
    size_t n;
    char *h = (char *)read_all(tmp_path("box.h"), &n);
    h[n] = 0;
    assert_non_null(strstr(h, "    .flags = QS_MESH_F_ANALYSED | QS_MESH_F_CLOSED | QS_MESH_F_CONVEX | "
                              "QS_MESH_F_FACETED | QS_MESH_F_UNIFORM_RGB,\n};"));
    free(h);
    h = (char *)read_all(tmp_path("ball.h"), &n);
    h[n] = 0;
    assert_non_null(strstr(h, "    .flags = 0,\n};"));
    free(h);
    qsim_mesh_free(&a);
    qsim_mesh_free(&c);
}

/* Symbols: every rule of qsim_mesh_check_symbol on a table, through qsim_mesh_write_header
 * (a refused name writes no file, and the message names the rule), and every accepted name
 * of the table in one program that compiles with -pedantic -Werror (distinct upper-case
 * forms: the include guard is QSM_<SYMBOL in upper case>_H). */
static void test_header_symbols(void **state)
{
    (void)state;
    static const char *const ok[] = {
        "ball", "Box9", "a", "Z", "mesh_int", "intx", "x__y", "int8", "uint8_", "q1_14",
        "qx_t", "Main", "size", "INTMAX", "truex", "qsm_ball", "QSMx", "qs", "Qs_ball", "mesh__a",
        "AbcdefghijAbcdefghijAbcdefghijAbcdefghijAbcdefgh" /* 48 */};
    static const struct {
        const char *sym, *rule;
    } bad[] = {
        {"", "empty"},
        {"1bad", "not a C identifier"},
        {"a-b", "not a C identifier"},
        {"a b", "not a C identifier"},
        {"caf\xc3\xa9", "not a C identifier"},
        {"ab\x7f", "not a C identifier"},
        {"x$", "not a C identifier"},
        {"AbcdefghijAbcdefghijAbcdefghijAbcdefghijAbcdefghi", "longer than 48"},
        {"_Foo", "reserved (C11 7.1.3"},
        {"__x", "reserved (C11 7.1.3"},
        {"__", "reserved (C11 7.1.3"},
        {"_x", "reserved at file scope"},
        {"_", "reserved at file scope"},
        {"_1", "reserved at file scope"},
        {"qs_ball", "prefix 'qs_'"},
        {"QS_X", "prefix 'QS_'"},
        {"qsim_m", "prefix 'qsim_'"},
        {"QSIM_M", "prefix 'QSIM_'"},
        {"QSM_DECLARE_ONLY", "prefix 'QSM_'"},
        {"QSHADE_MESH_H", "prefix 'QSHADE_'"},
        {"size_t", "standard header"},
        {"NULL", "standard header"},
        {"offsetof", "standard header"},
        {"bool", "standard header"},
        {"true", "standard header"},
        {"false", "standard header"},
        {"wchar_t", "standard header"},
        {"max_align_t", "standard header"},
        {"ptrdiff_t", "standard header"},
        {"SIZE_MAX", "standard header"},
        {"WINT_MIN", "standard header"},
        {"int16_t", "<stdint.h>"},
        {"uint8_t", "<stdint.h>"},
        {"int_t", "<stdint.h>"},
        {"intmax_t", "<stdint.h>"},
        {"uintptr_t", "<stdint.h>"},
        {"INT8_MAX", "<stdint.h>"},
        {"UINT64_C", "<stdint.h>"},
        {"INTMAX_MIN", "<stdint.h>"},
        {"q1_14_t", "fixed-point"},
        {"q16_16_t", "fixed-point"},
        {"q1_30_t", "fixed-point"},
        {"q99_1_t", "fixed-point"},
        {"main", "entry point"},
    };
    static const char *const keywords[] = {
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double",
        "else", "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long",
        "register", "restrict", "return", "short", "signed", "sizeof", "static", "struct",
        "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Alignas",
        "_Alignof", "_Atomic", "_Bool", "_Complex", "_Generic", "_Imaginary", "_Noreturn",
        "_Static_assert", "_Thread_local"};
    char err[256];
    qsim_mesh c;
    assert_int_equal(qsim_mesh_cube(false, &c), 0);
    for (size_t i = 0; i < sizeof bad / sizeof *bad + sizeof keywords / sizeof *keywords; i++) {
        size_t nb = sizeof bad / sizeof *bad;
        const char *sym = i < nb ? bad[i].sym : keywords[i - nb];
        const char *rule = i < nb ? bad[i].rule : "C11 keyword";
        const char *path = tmp_path("refused.h");
        remove(path);
        err[0] = 0;
        assert_int_equal(qsim_mesh_check_symbol(sym, NULL, 0), -1);
        int rc = qsim_mesh_write_header(&c, path, sym, err, sizeof err);
        if (rc != -1 || !strstr(err, rule) || access(path, F_OK) == 0) {
            print_error("symbol '%s': rc %d, message '%s' (expected -1 naming '%s', no file)\n",
                        sym, rc, err, rule);
            fail();
        }
    }
    assert_int_equal(qsim_mesh_check_symbol(NULL, err, sizeof err), -1);
    assert_int_equal(qsim_mesh_write_header(&c, tmp_path("x.h"), NULL, err, sizeof err), -1);

    if (access("firmware/include/qshade/mesh.h", R_OK) != 0) {
        printf("test_header_symbols: compile part skipped (not run from the repository root)\n");
        qsim_mesh_free(&c);
        return;
    }
    FILE *f = fopen(tmp_path("syms.c"), "w");
    assert_non_null(f);
    for (size_t i = 0; i < sizeof ok / sizeof *ok; i++) {
        char name[64];
        snprintf(name, sizeof name, "sym%zu.h", i);
        err[0] = 0;
        assert_int_equal(qsim_mesh_check_symbol(ok[i], err, sizeof err), 0);
        if (qsim_mesh_write_header(&c, tmp_path(name), ok[i], err, sizeof err) != 0) {
            print_error("symbol '%s' refused: %s\n", ok[i], err);
            fail();
        }
        fprintf(f, "#include \"%s\"\n", name);
    }
    fprintf(f, "int syms(void);\nint syms(void)\n{\n    return 0");
    for (size_t i = 0; i < sizeof ok / sizeof *ok; i++)
        fprintf(f, "\n        + (qs_mesh_check(&%s) == QS_OK)", ok[i]);
    fprintf(f, ";\n}\n");
    fclose(f);
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "cc -std=c11 -pedantic -Wall -Wextra -Wconversion -Wshadow -Wstrict-prototypes "
             "-Wmissing-prototypes -Wundef -Werror -Ifirmware/include -Ifirmware/config -I%s "
             "-fsyntax-only %s", g_tmp, tmp_path("syms.c"));
    assert_int_equal(system(cmd), 0);
    qsim_mesh_free(&c);
}

/* ---- import ------------------------------------------------------------------------------- */

static void test_import_real(void **state)
{
    (void)state;
    const char *dir = models_dir();
    if (!dir) {
        printf("test_import_real: skipped (assimp-testmodels not installed)\n");
        return;
    }
    char err[512];
    for (size_t i = 0; i < N_TEST_MODELS; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", dir, TEST_MODELS[i].file);
        qsim_mesh q;
        err[0] = 0;
        int rc = qsim_mesh_load(path, &q, err, sizeof err);
        if (rc != 0) {
            print_error("%s: %s\n", TEST_MODELS[i].file, err);
            fail();
        }
        double r = check_mesh_props(&q);
        printf("  import %-32s %5u vertices %5u triangles %s radius %.5f\n", TEST_MODELS[i].file,
               q.m.n_vert, q.m.n_tri, q.m.rgb ? "rgb" : "   ", r);
        assert_true(fabs(r - 1.0) < 1e-3);
        assert_in_range(q.m.n_vert, TEST_MODELS[i].v_lo, TEST_MODELS[i].v_hi);
        assert_in_range(q.m.n_tri, TEST_MODELS[i].t_lo, TEST_MODELS[i].t_hi);
        assert_int_equal(q.m.rgb != NULL, TEST_MODELS[i].rgb);
        assert_true(q.name[0] != 0);
        uint8_t *b; /* and through a blob */
        size_t n;
        assert_int_equal(qsim_mesh_encode_blob(&q.m, &b, &n, err, sizeof err), 0);
        qs_mesh m;
        assert_int_equal(qs_mesh_from_blob(&m, b, n), QS_OK);
        expect_same(&q.m, &m);
        free(b);
        qsim_mesh_free(&q);
    }
}

static void expect_refused(const char *path)
{
    qsim_mesh q;
    memset(&q, 0x5A, sizeof q);
    char err[512];
    err[0] = 0;
    int rc = qsim_mesh_load(path, &q, err, sizeof err);
    if (rc != -1 || err[0] == 0) {
        print_error("%s: rc %d, message '%s' (expected -1 with a message)\n", path, rc, err);
        fail();
    }
    assert_null(q.pos);
    assert_null(q.idx);
    qsim_mesh_free(&q);
}

static void copy_truncated(const char *src, const char *dst, double frac)
{
    size_t n;
    uint8_t *b = read_all(src, &n);
    write_all(dst, b, (size_t)((double)n * frac));
    free(b);
}

static void test_import_invalid(void **state)
{
    (void)state;
    /* synthetic: always available */
    expect_refused(tmp_path("does-not-exist.obj"));
    expect_refused(g_tmp); /* a directory */
    write_text(tmp_path("empty.obj"), "");
    expect_refused(tmp_path("empty.obj"));
    write_text(tmp_path("nan.obj"), "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    expect_refused(tmp_path("nan.obj"));
    write_text(tmp_path("flat.obj"), "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    expect_refused(tmp_path("flat.obj"));
    write_text(tmp_path("lines.obj"), "v 0 0 0\nv 1 0 0\nv 2 1 0\nl 1 2\nl 2 3\n");
    expect_refused(tmp_path("lines.obj"));
    write_text(tmp_path("badidx.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    expect_refused(tmp_path("badidx.obj"));
    write_text(tmp_path("junk.obj"), "\x01\x02\x03 this is not a mesh \xff\xfe\n");
    expect_refused(tmp_path("junk.obj"));
    write_text(tmp_path("huge.off"), "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    expect_refused(tmp_path("huge.off"));
    write_text(tmp_path("huge.ply"),
               "ply\nformat binary_little_endian 1.0\nelement vertex 400000000\n"
               "property float x\nproperty float y\nproperty float z\nend_header\n0000");
    expect_refused(tmp_path("huge.ply"));
    write_text(tmp_path("nohdr.ply"), "ply\nformat binary_little_endian 1.0\ncomment ");
    expect_refused(tmp_path("nohdr.ply"));
    /* more than 65535 vertices/triangles: a 200 x 200 grid (40401 v, 80000 t) */
    FILE *f = fopen(tmp_path("grid.obj"), "w");
    assert_non_null(f);
    for (int y = 0; y <= 200; y++)
        for (int x = 0; x <= 200; x++)
            fprintf(f, "v %d %d %d\n", x, y, (x * y) % 7);
    for (int y = 0; y < 200; y++)
        for (int x = 0; x < 200; x++) {
            int a = y * 201 + x + 1;
            fprintf(f, "f %d %d %d\nf %d %d %d\n", a, a + 1, a + 202, a, a + 202, a + 201);
        }
    fclose(f);
    expect_refused(tmp_path("grid.obj"));

    const char *dir = models_dir();
    if (!dir) {
        printf("test_import_invalid: package part skipped (assimp-testmodels not installed)\n");
        return;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/invalid", dir);
    DIR *d = opendir(path);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, "readme.txt") == 0)
            continue;
        char p[1400];
        snprintf(p, sizeof p, "%s/%s", path, e->d_name);
        expect_refused(p);
        n++;
    }
    closedir(d);
    printf("  %d files of %s refused\n", n, path);
    assert_true(n >= 10);

    static const char *trunc_src[] = {"STL/Wuson.stl", "STL/Spider_binary.stl",
                                      "BLEND/Suzanne_248.blend", "Collada/teapots.DAE",
                                      "PLY/cube_binary.ply", "OFF/Wuson.off"};
    static const double fr[] = {0.0, 0.01, 0.1, 0.5, 0.9};
    for (size_t i = 0; i < sizeof trunc_src / sizeof *trunc_src; i++)
        for (size_t k = 0; k < sizeof fr / sizeof *fr; k++) {
            char src[1024], dst[64];
            snprintf(src, sizeof src, "%s/%s", dir, trunc_src[i]);
            const char *ext = strrchr(trunc_src[i], '.');
            snprintf(dst, sizeof dst, "trunc%zu_%zu%s", i, k, ext);
            copy_truncated(src, tmp_path(dst), fr[k]);
            expect_refused(tmp_path(dst));
        }
}

/* Repairs on an otherwise valid file: huge coordinates, a NaN vertex, zero-area faces, a
 * zero normal, a bad index: each offending face dropped, the rest normalized to radius 1. */
static void test_import_repairs(void **state)
{
    (void)state;
    char err[512];
    qsim_mesh q;
    /* a tetrahedron at 1e30 scale, off-centre */
    write_text(tmp_path("big.obj"), "v 1e30 1e30 1e30\nv 3e30 1e30 1e30\nv 1e30 3e30 1e30\n"
                                    "v 1e30 1e30 3e30\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    assert_int_equal(qsim_mesh_load(tmp_path("big.obj"), &q, err, sizeof err), 0);
    assert_int_equal(q.m.n_vert, 4);
    assert_int_equal(q.m.n_tri, 4);
    assert_true(fabs(check_mesh_props(&q) - 1.0) < 1e-3);
    qsim_mesh_free(&q);
    /* tiny coordinates */
    write_text(tmp_path("tiny.obj"), "v 0 0 0\nv 1e-30 0 0\nv 0 1e-30 0\nf 1 2 3\n");
    assert_int_equal(qsim_mesh_load(tmp_path("tiny.obj"), &q, err, sizeof err), 0);
    assert_true(fabs(check_mesh_props(&q) - 1.0) < 1e-3);
    qsim_mesh_free(&q);
    /* a square (2 faces) plus a face through a NaN vertex, a zero-area face and a zero normal */
    write_text(tmp_path("mixed.obj"),
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv nan 5 5\nv 2 0 0\nv 5 5 inf\n"
               "vn 0 0 0\nvn 0 0 1\n"
               "f 1//1 2//2 3//2\nf 1//2 3//2 4//2\nf 1//2 2//2 5//2\nf 1//2 2//2 6//2\n"
               "f 3//2 4//2 7//2\n");
    assert_int_equal(qsim_mesh_load(tmp_path("mixed.obj"), &q, err, sizeof err), 0);
    assert_int_equal(q.m.n_tri, 2);
    assert_in_range(q.m.n_vert, 4, 5);
    check_mesh_props(&q);
    for (size_t v = 0; v < q.m.n_vert; v++) /* every normal is +z (the zero one replaced) */
        assert_int_equal(q.nrm[3 * v + 2], 16384);
    qsim_mesh_free(&q);
}

static int setup(void **state)
{
    (void)state;
    return tmp_setup("test_mesh");
}

static int teardown(void **state)
{
    (void)state;
    return tmp_teardown();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_vectors),     cmocka_unit_test(test_blob_bytes),
        cmocka_unit_test(test_procedural),      cmocka_unit_test(test_facet),
        cmocka_unit_test(test_blob_round_trip), cmocka_unit_test(test_blob_corruption),
        cmocka_unit_test(test_blob_versions),   cmocka_unit_test(test_mesh_check),
        cmocka_unit_test(test_header_compiles), cmocka_unit_test(test_header_symbols),
        cmocka_unit_test(test_import_real),
        cmocka_unit_test(test_import_invalid),  cmocka_unit_test(test_import_repairs),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
