/* SPDX-License-Identifier: MIT */
/* tests/unit/mesh/test_mesh_import.c - the isolated import of sim/mesh.h (qsim_mesh_load):
 * damaged files on which assimp 5.2.5 crashes or loops in process (a NUL in a PLY line:
 * SIGBUS; a PLY cut inside its vertex lines: ai_assert SIGABRT; end_header not followed by a
 * newline: an endless loop) give a one-line error and no signal; the PLY header check; the
 * limits; the isolated and the in-process import give the same mesh; and a bounded mutation
 * run (bit flips, truncations, NULs, duplicated lines) over the models the tests import
 * (mesh/mesh_test.h), every mutant a mesh or a one-line error within its limit.
 *
 * A signal in this process fails the run (cmocka reports it). The parts that need
 * assimp-testmodels skip with a message if it is absent. Run from the repository root. */
#define _XOPEN_SOURCE 700 /* mkdtemp */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <malloc.h>
#include <unistd.h>

#include "qshade/mesh.h"
#include "mesh.h"
#include "mesh/mesh_test.h"
#define TEST_RNG_SEED 0x6d6573685f696d70u
#include "test_rng.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* A valid ASCII PLY cube (8 vertices, 6 quads); with assimp 5.2.5 in process a NUL at column
 * 1 of its first face line raises SIGBUS, a cut inside its vertex lines SIGABRT. */
static const char CUBE_PLY[] =
    "ply\n"
    "format ascii 1.0\n"
    "element vertex 8\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "element face 6\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0\n0 0 1\n0 1 1\n0 1 0\n1 0 0\n1 0 1\n1 1 1\n1 1 0\n"
    "4 0 1 2 3\n4 7 6 5 4\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n";

/* limits of the mutation run: far above a valid import (< 0.1 s here), small enough that a
 * few hangs do not make the run long */
static const qsim_mesh_import_opts MUT_OPTS = {2, 10000, QSIM_MESH_IMPORT_AS_BYTES, false};

typedef struct {
    unsigned runs, meshes, errors, crashed, out_of_time, out_of_memory;
    double total_s, max_s;
} tally;

/* Import path with opts: a valid mesh, or -1 with a one-line message; never a sanitizer
 * report from the child, never longer than the wall limit (+ 1 s for fork and reading). Counts
 * into t, keeps the mesh in keep, copies the message to why[512] (each optional). */
static int import_checked(const char *path, const qsim_mesh_import_opts *o, tally *t,
                          qsim_mesh *keep, char *why)
{
    qsim_mesh q;
    char err[512];
    memset(&q, 0x5A, sizeof q);
    err[0] = 0;
    double t0 = now_s();
    int rc = qsim_mesh_load_opts(path, o, &q, err, sizeof err);
    double dt = now_s() - t0;
    if (t) {
        t->runs++;
        t->total_s += dt;
        if (dt > t->max_s)
            t->max_s = dt;
    }
    if (dt > o->wall_ms / 1000.0 + 1.0) {
        print_error("%s: %.2f s (limit %u ms)\n", path, dt, o->wall_ms);
        fail();
    }
    if (rc == 0) {
        check_mesh_props(&q);
        if (t)
            t->meshes++;
    } else {
        if (rc != -1 || err[0] == 0 || strchr(err, '\n') || strstr(err, "sanitizer") ||
            q.pos || q.idx) {
            print_error("%s: rc %d, message '%s' (expected -1, one line, *out zeroed)\n", path,
                        rc, err);
            fail();
        }
        if (t) {
            t->errors++;
            t->crashed += strstr(err, "(the importer crashed on it: malformed?)") != NULL;
            t->out_of_time += strstr(err, "(the importer ran out of time") != NULL;
            t->out_of_memory += strstr(err, "(the importer ran out of memory") != NULL;
        }
    }
    if (keep)
        *keep = q;
    else
        qsim_mesh_free(&q);
    if (why)
        snprintf(why, 512, "%s", rc == 0 ? "" : err);
    return rc;
}

static void print_tally(const char *what, const tally *t)
{
    printf("  %s: %u mutants: %u meshes, %u errors (%u importer crashes, %u out of time, %u out "
           "of memory), %.1f s, slowest %.2f s\n",
           what, t->runs, t->meshes, t->errors, t->crashed, t->out_of_time, t->out_of_memory,
           t->total_s, t->max_s);
}

/* -1 with a message containing want */
static void expect_error(const char *path, const char *want)
{
    qsim_mesh q;
    char err[512] = "";
    int rc = qsim_mesh_load(path, &q, err, sizeof err);
    if (rc != -1 || !strstr(err, want) || strchr(err, '\n')) {
        print_error("%s: rc %d, message '%s' (expected -1 with '%s')\n", path, rc, err, want);
        fail();
    }
    assert_null(q.pos);
    printf("  %-22s %s\n", strrchr(path, '/') + 1, err);
}

static void write_mut(const char *name, const char *src, size_t n)
{
    write_all(tmp_path(name), src, n);
}

/* ---- the damaged PLY files ---------------------------------------------------------------- */

static void test_damaged_ply(void **state)
{
    (void)state;
    const size_t n = sizeof CUBE_PLY - 1;
    char *b = malloc(n + 16);
    assert_non_null(b);
    qsim_mesh ref;
    write_mut("cube.ply", CUBE_PLY, n);
    assert_int_equal(import_checked(tmp_path("cube.ply"), &MUT_OPTS, NULL, &ref, NULL), 0);
    assert_int_equal(ref.m.n_vert, 8);
    assert_int_equal(ref.m.n_tri, 12);

    /* a NUL after the count of the first face line (SIGBUS in process) */
    const char *face = strstr(CUBE_PLY, "4 0 1 2 3");
    memcpy(b, CUBE_PLY, n);
    b[face - CUBE_PLY + 1] = 0;
    write_mut("nul_face.ply", b, n);
    expect_error(tmp_path("nul_face.ply"), "cannot be read (the importer");
    /* cut after the third vertex line (ai_assert in TriangulateProcess.cpp, SIGABRT) */
    const char *v = strstr(CUBE_PLY, "end_header\n") + 11;
    write_mut("truncated.ply", CUBE_PLY, (size_t)(v - CUBE_PLY) + 3 * 6 + 2);
    expect_error(tmp_path("truncated.ply"), "cannot be read (the importer");
    /* end_headerX, end_header followed by anything else than blanks, CR, newline (loops) */
    const size_t eh = (size_t)(strstr(CUBE_PLY, "end_header") - CUBE_PLY);
    memcpy(b, CUBE_PLY, eh + 10);
    b[eh + 10] = 'X';
    memcpy(b + eh + 11, CUBE_PLY + eh + 10, n - eh - 10);
    write_mut("end_headerX.ply", b, n + 1);
    expect_error(tmp_path("end_headerX.ply"), "is \"end_headerX\", not exactly end_header");
    memcpy(b, CUBE_PLY, n);
    memcpy(b + eh + 10, " x\n", 3);
    write_mut("end_header_x.ply", b, eh + 13);
    expect_error(tmp_path("end_header_x.ply"), "not exactly end_header");
    for (int bit = 0; bit < 8; bit++) { /* every flip of the newline after end_header */
        memcpy(b, CUBE_PLY, n);
        b[eh + 10] ^= (char)(1u << bit);
        char name[32];
        snprintf(name, sizeof name, "nl_flip%d.ply", bit);
        write_mut(name, b, n);
        expect_error(tmp_path(name), "not exactly end_header");
    }
    write_mut("no_newline.ply", CUBE_PLY, eh + 10);
    expect_error(tmp_path("no_newline.ply"), "no newline after end_header");
    write_mut("no_end.ply", CUBE_PLY, eh);
    expect_error(tmp_path("no_end.ply"), "without end_header");
    memcpy(b, CUBE_PLY, n);
    b[5] = 0; /* "format" -> "f\0rmat": the header is text */
    write_mut("nul_header.ply", b, n);
    expect_error(tmp_path("nul_header.ply"), "control byte 0x00");
    memcpy(b, CUBE_PLY, n);
    memcpy(b + eh - 3, "\x0b\n", 2); /* a control byte on the last line before end_header */
    write_mut("vt_header.ply", b, n);
    expect_error(tmp_path("vt_header.ply"), "control byte 0x0b");

    /* allowed spellings of the end line: the same mesh */
    static const char *const ends[] = {"end_header\r\n", "end_header \t \r\n", "  end_header\n",
                                       "\tend_header\t\n"};
    for (size_t i = 0; i < sizeof ends / sizeof *ends; i++) {
        size_t el = strlen(ends[i]);
        memcpy(b, CUBE_PLY, eh);
        memcpy(b + eh, ends[i], el);
        memcpy(b + eh + el, CUBE_PLY + eh + 11, n - eh - 11);
        write_mut("end_ok.ply", b, n - 11 + el);
        qsim_mesh q;
        assert_int_equal(import_checked(tmp_path("end_ok.ply"), &MUT_OPTS, NULL, &q, NULL), 0);
        expect_same(&ref.m, &q.m);
        qsim_mesh_free(&q);
    }

    /* every NUL and every truncation of the file */
    tally t;
    memset(&t, 0, sizeof t);
    for (size_t i = 0; i < n; i++) {
        memcpy(b, CUBE_PLY, n);
        b[i] = 0;
        write_mut("mut.ply", b, n);
        import_checked(tmp_path("mut.ply"), &MUT_OPTS, &t, NULL, NULL);
        write_mut("mut.ply", CUBE_PLY, i);
        import_checked(tmp_path("mut.ply"), &MUT_OPTS, &t, NULL, NULL);
    }
    print_tally("cube.ply, every NUL and truncation", &t);
    assert_int_equal(t.runs, 2 * n);
    qsim_mesh_free(&ref);
    free(b);
}

/* ---- limits -------------------------------------------------------------------------------- */

/* a 180 x 180 grid: 32761 vertices, 64800 triangles (1.6 MB), the size of the largest import */
static void write_grid(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    for (int y = 0; y <= 180; y++)
        for (int x = 0; x <= 180; x++)
            fprintf(f, "v %d %d %d\n", x, y, (x * y) % 7);
    for (int y = 0; y < 180; y++)
        for (int x = 0; x < 180; x++) {
            int a = y * 181 + x + 1;
            fprintf(f, "f %d %d %d\nf %d %d %d\n", a, a + 1, a + 182, a, a + 182, a + 181);
        }
    fclose(f);
}

static void test_limits(void **state)
{
    (void)state;
    const char *grid = tmp_path("grid.obj");
    write_grid(grid);
    char err[512];
    qsim_mesh q, p;
    double t0 = now_s();
    assert_int_equal(qsim_mesh_load(grid, &q, err, sizeof err), 0);
    printf("  grid.obj: %u vertices, %u triangles in %.2f s (default limits)\n", q.m.n_vert,
           q.m.n_tri, now_s() - t0);
    assert_int_equal(q.m.n_tri, 64800);
    qsim_mesh_import_opts o = {0, 0, 0, true};
    assert_int_equal(qsim_mesh_load_opts(grid, &o, &p, err, sizeof err), 0);
    expect_same(&q.m, &p.m);
    qsim_mesh_free(&p);
    qsim_mesh_free(&q);

    /* out-of-range limits */
    static const qsim_mesh_import_opts bad[] = {
        {0, 1000, 1u << 30, false},      {3601, 1000, 1u << 30, false},
        {1, 0, 1u << 30, false},         {1, 3600001, 1u << 30, false},
        {1, 1000, (1u << 20) - 1, false}, {1, 1000, (1ull << 40) + 1, false}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        memset(&q, 0x5A, sizeof q);
        err[0] = 0;
        assert_int_equal(qsim_mesh_load_opts(grid, &bad[i], &q, err, sizeof err), -1);
        assert_non_null(strstr(err, "limits out of range"));
        assert_null(q.pos);
    }
    /* no reply within 1 ms: killed, "ran out of time" */
    o = (qsim_mesh_import_opts){5, 1, QSIM_MESH_IMPORT_AS_BYTES, false};
    err[0] = 0;
    t0 = now_s();
    assert_int_equal(qsim_mesh_load_opts(grid, &o, &q, err, sizeof err), -1);
    printf("  wall 1 ms: %s (%.3f s)\n", err, now_s() - t0);
    assert_non_null(strstr(err, "cannot be read (the importer ran out of time"));
    assert_null(strchr(err, '\n'));
    assert_true(now_s() - t0 < 1.0);
    /* a loop: Collada/sphere.dae with the '9' at 38037 flipped to ')' in an index list makes
     * assimp 5.2.5 allocate and spin until it runs out of memory (2 GiB after about 2.5 s of
     * CPU, minutes in process without a limit); 1 s of CPU stops it first */
    const char *dir = models_dir();
    char src[512];
    snprintf(src, sizeof src, "%s/Collada/sphere.dae", dir ? dir : ".");
    size_t n = 0;
    uint8_t *dae = dir ? read_all(src, &n) : NULL;
    if (n == 42437 && dae[38037] == '9') {
        dae[38037] ^= 0x10;
        write_all(tmp_path("loop.dae"), dae, n);
        o = (qsim_mesh_import_opts){1, 10000, QSIM_MESH_IMPORT_AS_BYTES, false};
        err[0] = 0;
        t0 = now_s();
        assert_int_equal(qsim_mesh_load_opts(tmp_path("loop.dae"), &o, &q, err, sizeof err), -1);
        printf("  loop.dae, 1 s CPU: %s (%.3f s)\n", err, now_s() - t0);
        assert_non_null(strstr(err, "cannot be read (the importer ran out of time: more than 1 s "
                                    "of CPU)"));
    } else {
        printf("  loop.dae: skipped (assimp-testmodels absent or another Collada/sphere.dae)\n");
    }
    free(dae);
    /* 1 MiB of address space: assimp's copy of the 1.6 MB file does not fit, std::bad_alloc.
     * With AddressSanitizer in the child it cannot say so: ASan's out-of-memory report maps
     * memory for its symbolizer, fails and deadlocks (GCC 12); the wall limit ends it. */
#if defined(__SANITIZE_ADDRESS__)
    o = (qsim_mesh_import_opts){5, 2000, 1u << 20, false};
#else
    o = (qsim_mesh_import_opts){5, 20000, 1u << 20, false};
#endif
    err[0] = 0;
    t0 = now_s();
    assert_int_equal(qsim_mesh_load_opts(grid, &o, &q, err, sizeof err), -1);
    printf("  1 MiB: %s (%.3f s)\n", err, now_s() - t0);
    bool oom = strstr(err, "cannot be read (the importer ran out of memory: more than 1 MiB)");
#if defined(__SANITIZE_ADDRESS__)
    oom = oom || strstr(err, "cannot be read (the importer ran out of time: no reply within 2000");
#endif
    assert_true(oom);
    assert_null(strchr(err, '\n'));
    assert_null(q.pos);
}

/* ---- isolated == in process --------------------------------------------------------------- */

static void test_same_as_in_process(void **state)
{
    (void)state;
    const qsim_mesh_import_opts inproc = {0, 0, 0, true};
    char err[512];
    write_all(tmp_path("cube.ply"), CUBE_PLY, sizeof CUBE_PLY - 1);
    const char *dir = models_dir();
    if (!dir)
        printf("test_same_as_in_process: package part skipped (assimp-testmodels not "
               "installed)\n");
    size_t n = dir ? N_TEST_MODELS : 0;
    for (size_t i = 0; i <= n; i++) {
        char path[512];
        if (i == n)
            snprintf(path, sizeof path, "%s", tmp_path("cube.ply"));
        else
            snprintf(path, sizeof path, "%s/%s", dir, TEST_MODELS[i].file);
        qsim_mesh a, b;
        if (qsim_mesh_load(path, &a, err, sizeof err) != 0) {
            print_error("%s: %s\n", path, err);
            fail();
        }
        assert_int_equal(qsim_mesh_load_opts(path, &inproc, &b, err, sizeof err), 0);
        expect_same(&a.m, &b.m);
        assert_string_equal(a.name, b.name);
        assert_true(a.radius == b.radius);
        qsim_mesh_free(&a);
        qsim_mesh_free(&b);
    }
    printf("  %zu models: isolated import == in-process import\n", n + 1);
}

/* ---- mutation run -------------------------------------------------------------------------- */

#define MUTANTS_PER_KIND 6 /* x 4 kinds x 12 models = 288 mutants */

/* an offset: half of them in the first KiB (headers), half anywhere */
static size_t pick(size_t n, int k)
{
    size_t lim = (k & 1) && n > 1024 ? 1024 : n;
    return (size_t)(rnd() % lim);
}

static void test_mutation_run(void **state)
{
    (void)state;
    const char *dir = models_dir();
    if (!dir) {
        printf("test_mutation_run: skipped (assimp-testmodels not installed)\n");
        return;
    }
    tally all;
    memset(&all, 0, sizeof all);
    for (size_t m = 0; m < N_TEST_MODELS; m++) {
        char src[512];
        snprintf(src, sizeof src, "%s/%s", dir, TEST_MODELS[m].file);
        size_t n;
        uint8_t *orig = read_all(src, &n);
        assert_true(n > 0);
        uint8_t *b = malloc(2 * n + 1);
        assert_non_null(b);
        const char *ext = strrchr(TEST_MODELS[m].file, '.');
        char name[64];
        snprintf(name, sizeof name, "mutant%s", ext); /* assimp picks the loader by extension */
        tally t;
        memset(&t, 0, sizeof t);
        for (int kind = 0; kind < 4; kind++)
            for (int k = 0; k < MUTANTS_PER_KIND; k++) {
                size_t len = n, at = pick(n, k);
                unsigned bit = 0;
                memcpy(b, orig, n);
                if (kind == 0) { /* bit flip */
                    bit = (unsigned)(rnd() % 8);
                    b[at] ^= (uint8_t)(1u << bit);
                } else if (kind == 1) { /* truncation */
                    len = at;
                } else if (kind == 2) { /* NUL */
                    b[at] = 0;
                } else { /* duplicated line: [s, e) including its newline, inserted again at e */
                    size_t s = at, e = at;
                    while (s > 0 && orig[s - 1] != '\n')
                        s--;
                    while (e < n && orig[e] != '\n')
                        e++;
                    e += e < n;
                    memcpy(b + e, orig + s, e - s);
                    memcpy(b + e + (e - s), orig + e, n - e);
                    len = n + (e - s);
                }
                write_all(tmp_path(name), b, len);
                unsigned before = t.crashed + t.out_of_time + t.out_of_memory;
                char why[512];
                import_checked(tmp_path(name), &MUT_OPTS, &t, NULL, why);
                if (t.crashed + t.out_of_time + t.out_of_memory != before) {
                    static const char *const what[] = {"bit flip", "cut", "NUL", "duplicated line"};
                    printf("    %s: %s at %zu (bit %u): %s\n", TEST_MODELS[m].file, what[kind], at,
                           bit, strstr(why, "(the importer"));
                }
            }
        printf("  %-32s", TEST_MODELS[m].file);
        print_tally("", &t);
        all.runs += t.runs, all.meshes += t.meshes, all.errors += t.errors;
        all.crashed += t.crashed, all.out_of_time += t.out_of_time;
        all.out_of_memory += t.out_of_memory, all.total_s += t.total_s;
        all.max_s = t.max_s > all.max_s ? t.max_s : all.max_s;
        free(b);
        free(orig);
    }
    print_tally("all models", &all);
    assert_int_equal(all.runs, N_TEST_MODELS * 4 * MUTANTS_PER_KIND);
    assert_int_equal(all.runs, all.meshes + all.errors);
}

static int setup(void **state)
{
    (void)state;
    return tmp_setup("test_mesh_import");
}

static int teardown(void **state)
{
    (void)state;
    return tmp_teardown();
}

int main(void)
{
    /* The importer's memory limit is counted from the child's address space at the fork; heap
     * this process freed but glibc kept would be a silent bonus of any size. Fixed thresholds
     * return large blocks to the kernel at free (no dynamic mmap threshold), so every run
     * starts the child alike. (ASan's allocator ignores these and maps its own.) */
    mallopt(M_MMAP_THRESHOLD, 64 * 1024);
    mallopt(M_TRIM_THRESHOLD, 64 * 1024);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_damaged_ply),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_same_as_in_process),
        cmocka_unit_test(test_mutation_run),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
