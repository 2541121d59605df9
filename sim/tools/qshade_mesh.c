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
 * rule. Prints one summary line; on any error one message on stderr: exit status 1 for a mesh
 * that cannot be read or written, 2 for a usage error (sim/cli.h: an unknown option, a missing
 * input or output, a bad --symbol). */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: qshade-mesh IN [-o OUT.h] [--blob OUT.qsm] [--symbol NAME]   (at least one output)\n"
               "  IN: a mesh file assimp reads (OBJ, PLY, STL, OFF, Collada, glTF, ...), a blob (.qsm) or a\n"
               "      generator: sphere[:STACKS:SLICES] | torus[:RINGS:SIDES[:MINOR]] | cube, each [:rgb]\n"
               "  -o OUT.h        a C header defining the mesh (const qs_mesh NAME)\n"
               "  --blob OUT.qsm  the mesh blob (docs/mesh-blob.md) qshade-can upload and draw send\n"
               "  --symbol NAME   the header's C name (default: OUT.h's base name, else OUT.qsm's, made an\n"
               "                  identifier, prefixed mesh_ where that breaks a rule)\n");
    qsim_cli_exit_help(f, "the mesh cannot be read, converted or written");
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
    enum { O_BLOB = QSIM_OPT_LONG, O_SYMBOL };
    static const struct option longopts[] = {{"blob", required_argument, NULL, O_BLOB},
                                             {"symbol", required_argument, NULL, O_SYMBOL}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-mesh", NULL, usage, "o:", longopts);
    const char *in = NULL, *hdr = NULL, *blob = NULL, *sym = NULL;
    char err[512], symbuf[64];
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return c.status;
        case 'o': hdr = c.arg; break;
        case O_BLOB: blob = c.arg; break;
        case O_SYMBOL:
            if (qsim_mesh_check_symbol(c.arg, err, sizeof err) != 0)
                return qsim_cli_bad_value(&c, "want a C name the header can use: %s",
                                          strncmp(err, "mesh: ", 6) ? err : err + 6);
            sym = c.arg;
            break;
        default: return qsim_cli_usage_error(&c, "option '%s' not handled", c.name);
        }
    }
    if (optind < argc) in = argv[optind++];
    if (optind < argc) return qsim_cli_usage_error(&c, "more than one input ('%s')", argv[optind]);
    if (!in) return qsim_cli_usage_error(&c, "missing the input mesh (IN)");
    if (!hdr && !blob) return qsim_cli_usage_error(&c, "no output for %s: give -o OUT.h, --blob OUT.qsm or both", in);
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
