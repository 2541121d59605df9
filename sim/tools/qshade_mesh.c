/* SPDX-License-Identifier: MIT */
/* qshade-mesh - convert a mesh file or procedural spec to a qshade C header and/or blob.
 *
 *   qshade-mesh IN [-o OUT.h] [--blob OUT.qsm] [--symbol NAME]     (at least one output)
 *
 * IN: a file assimp reads (OBJ, PLY, STL, OFF, Collada, glTF, ...), a blob (*.qsm) or a
 * procedural spec (sphere:32:32, torus:48:24[:0.4], cube, each with an optional :rgb); see
 * qsim_mesh_from_spec in sim/mesh.h for the repairs an import applies. NAME must pass
 * qsim_mesh_check_symbol (a C identifier of at most 48 characters, no keyword, no reserved
 * name, none of qshade's prefixes; checked even without -o); it defaults to the base name of
 * OUT.h (else of OUT.qsm) made a C identifier, prefixed "mesh_" where that name would break a
 * rule. Prints one summary line; on any error one message on stderr and exit status 1. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "cli.h"

static int usage(void)
{
    fprintf(stderr, "usage: qshade-mesh IN [-o OUT.h] [--blob OUT.qsm] [--symbol NAME]\n"
                    "  IN: mesh file, blob (.qsm) or sphere[:ST:SL] | torus[:R:S[:MINOR]] | cube"
                    " [:rgb]\n");
    return 1;
}

/* base name of path without extension, non-identifier characters -> '_', "mesh" if empty;
 * "mesh_" + that if the name breaks a rule of qsim_mesh_check_symbol (a leading digit or
 * underscore, a keyword, a reserved or library name): "mesh_" + [A-Za-z0-9_]* breaks none */
static void symbol_from(const char *path, char *dst, size_t n)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    char s[49];
    size_t i = 0;
    for (; *b && *b != '.' && i + 1 < sizeof s; b++)
        s[i++] = (isalnum((unsigned char)*b) && (unsigned char)*b < 0x80) || *b == '_' ? *b : '_';
    s[i] = 0;
    if (i == 0)
        snprintf(s, sizeof s, "mesh");
    if (qsim_mesh_check_symbol(s, NULL, 0) == 0)
        snprintf(dst, n, "%s", s);
    else
        snprintf(dst, n, "mesh_%.43s", s);
}

int main(int argc, char **argv)
{
    if (qsim_cli_version(argc, argv, "qshade-mesh")) return 0;
    const char *in = NULL, *hdr = NULL, *blob = NULL, *sym = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            hdr = argv[++i];
        else if (strcmp(argv[i], "--blob") == 0 && i + 1 < argc)
            blob = argv[++i];
        else if (strcmp(argv[i], "--symbol") == 0 && i + 1 < argc)
            sym = argv[++i];
        else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage();
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] != 0) {
            fprintf(stderr, "qshade-mesh: unknown or incomplete option '%s'\n", argv[i]);
            return usage();
        } else if (!in)
            in = argv[i];
        else {
            fprintf(stderr, "qshade-mesh: more than one input ('%s')\n", argv[i]);
            return usage();
        }
    }
    if (!in || (!hdr && !blob))
        return usage();

    char err[512], symbuf[64];
    if (sym && qsim_mesh_check_symbol(sym, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-mesh: --symbol: %s\n", err);
        return 1;
    }
    if (!sym) {
        symbol_from(hdr ? hdr : blob, symbuf, sizeof symbuf);
        sym = symbuf;
    }
    qsim_mesh m;
    if (qsim_mesh_from_spec(in, &m, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-mesh: %s\n", err);
        return 1;
    }
    int rc = 0;
    if (hdr && qsim_mesh_write_header(&m, hdr, sym, err, sizeof err) != 0)
        rc = 1;
    if (!rc && blob && qsim_mesh_write_blob(&m, blob, err, sizeof err) != 0)
        rc = 1;
    if (rc)
        fprintf(stderr, "qshade-mesh: %s\n", err);
    else
        printf("qshade-mesh: %s: %u vertices, %u triangles, %s, radius %.4f, %zu bytes "
               "(blob)%s%s%s%s\n",
               in, m.m.n_vert, m.m.n_tri, m.m.rgb ? "rgb" : "no rgb", m.radius,
               qs_mesh_blob_bytes(m.m.n_vert, m.m.n_tri, m.m.rgb != NULL), hdr ? " -> " : "",
               hdr ? hdr : "", blob ? " -> " : "", blob ? blob : "");
    qsim_mesh_free(&m);
    return rc;
}
