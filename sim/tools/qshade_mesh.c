/* SPDX-License-Identifier: MIT */
/* qshade-mesh - convert a mesh file or procedural spec to a qshade C header and/or blob.
 *
 *   qshade-mesh IN [-o OUT.h] [--blob OUT.qsm] [--symbol NAME] [--analyze]
 *                                                  (at least one output, or --analyze)
 *
 * IN: a file assimp reads (OBJ, PLY, STL, OFF, Collada, glTF, ...), a blob (*.qsm) or a
 * procedural spec (sphere:32:32, torus:48:24[:0.4], cube, each with an optional :rgb); see
 * qsim_mesh_from_spec in sim/mesh.h for the repairs an import applies. NAME must pass
 * qsim_mesh_check_symbol (a C identifier of at most 48 characters, no keyword, no reserved
 * name, none of qshade's prefixes; checked even without -o); it defaults to the base name of
 * OUT.h (else of OUT.qsm) made a C identifier, prefixed "mesh_" where that name would break a
 * rule. The mesh is analysed (qs_mesh_analyze, through qsim_mesh_analyze) and its flags go into
 * the header's .flags and the blob's header. Prints one summary line (ending in the properties
 * found, e.g. [closed convex faceted]), with --analyze the whole analysis after it, one
 * "name: value" line each; on any error one message on stderr: exit status 1 for a mesh that
 * cannot be read, analysed or written, 2 for a usage error (sim/cli.h: an unknown option, a
 * missing input or output, a bad --symbol). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: qshade-mesh IN [-o OUT.h] [--blob OUT.qsm] [--symbol NAME] [--analyze]\n"
               "       (at least one output, or --analyze)\n"
               "  IN: a mesh file assimp reads (OBJ, PLY, STL, OFF, Collada, glTF, ...), a blob (.qsm) or a\n"
               "      generator: sphere[:STACKS:SLICES] | torus[:RINGS:SIDES[:MINOR]] | cube, each [:rgb]\n"
               "  -o OUT.h        a C header defining the mesh (const qs_mesh NAME)\n"
               "  --blob OUT.qsm  the mesh blob (docs/mesh-blob.md) qshade-can upload and draw send\n"
               "  --symbol NAME   the header's C name (default: OUT.h's base name, else OUT.qsm's, made an\n"
               "                  identifier, prefixed mesh_ where that breaks a rule)\n"
               "  --analyze       print the analysis (qs_mesh_analyze): closed, convex, faceted, uniform\n"
               "                  colour, degenerate triangles, edge-length and normal-spread histograms.\n"
               "                  The outputs carry its flags either way (docs/mesh-blob.md)\n");
    qsim_cli_exit_help(f, "the mesh cannot be read, analysed, converted or written");
}

/* base name of path without extension, non-identifier characters -> '_', "mesh" if empty;
 * "mesh_" + that if the name breaks a rule of qsim_mesh_check_symbol (a leading digit or
 * underscore, a keyword, a reserved or library name): "mesh_" + [A-Za-z0-9_]* breaks none */
/* the properties flags claims, as words: "[closed convex faceted uniform-rgb]" */
static const char *flag_words(uint16_t flags, char *buf, size_t n)
{
    snprintf(buf, n, "[%s%s%s%s]", flags & QS_MESH_F_CLOSED ? "closed " : "",
             flags & QS_MESH_F_CONVEX ? "convex " : "", flags & QS_MESH_F_FACETED ? "faceted " : "smooth ",
             flags & QS_MESH_F_UNIFORM_RGB ? "uniform-rgb " : "");
    size_t l = strlen(buf);
    if (l >= 2 && buf[l - 2] == ' ')
        buf[l - 2] = ']', buf[l - 1] = 0;
    return buf;
}

/* --analyze: one "name: value" line per result of qs_mesh_analyze (qshade/mesh.h) */
static void print_analysis(const qs_mesh *m, const qs_mesh_info *a)
{
    static const int lim[] = QS_MESH_SPREAD_LIMITS_DEG;
    printf("closed: %s (%u points, %lu directed edges: %lu open, %lu repeated)\n", a->closed ? "yes" : "no",
           a->n_points, (unsigned long)a->n_edges, (unsigned long)a->n_open_edges,
           (unsigned long)a->n_repeated_edges);
    if (a->convex)
        printf("convex: yes\n");
    else if (!a->closed)
        printf("convex: no (not closed)\n");
    else {
        /* how far, to tell a real dent from the rounding of the positions to steps */
        const int16_t *p = m->pos, *q = p + 3u * a->convex_vert;
        const uint16_t *t = m->idx + 3u * a->convex_tri;
        double u[3], w[3], d[3];
        for (int k = 0; k < 3; k++) {
            u[k] = p[3u * t[1] + k] - p[3u * t[0] + k];
            w[k] = p[3u * t[2] + k] - p[3u * t[0] + k];
            d[k] = q[k] - p[3u * t[0] + k];
        }
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        printf("convex: no (vertex %u is %.2f position steps in front of triangle %u's plane)\n",
               a->convex_vert, (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]),
               a->convex_tri);
    }
    printf("faceted: %s (%u of %u triangles flat)\n", a->faceted ? "yes" : "no", a->n_flat, m->n_tri);
    if (!m->rgb)
        printf("uniform colour: yes (no per-vertex colour)\n");
    else if (a->uniform_rgb)
        printf("uniform colour: yes (%u %u %u)\n", a->rgb[0], a->rgb[1], a->rgb[2]);
    else
        printf("uniform colour: no\n");
    printf("degenerate: %u triangles (%u with a repeated index, %u of zero area)\n", a->n_degenerate,
           a->n_repeated_index, a->n_zero_area);
    char fl[160];
    printf("flags: 0x%04x (%s)\n", a->flags, qsim_mesh_flags_c(a->flags, fl, sizeof fl));
    printf("size: triangles by longest edge in position steps:");
    bool any = false;
    for (unsigned k = 0; k < QS_MESH_SIZE_BINS; k++)
        if (a->size_hist[k]) {
            printf("%s [2^%u,2^%u) %u", any ? "," : "", k, k + 1, a->size_hist[k]);
            any = true;
        }
    printf("%s\n", any ? "" : " none");
    printf("spread: triangles by largest angle between their vertex normals, degrees:");
    for (unsigned k = 0; k < QS_MESH_SPREAD_BINS; k++)
        if (k + 1 < QS_MESH_SPREAD_BINS)
            printf(" <=%d %u,", lim[k], a->spread_hist[k]);
        else
            printf(" >%d or no normal %u\n", lim[k - 1], a->spread_hist[k]);
}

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
    enum { O_BLOB = QSIM_OPT_LONG, O_SYMBOL, O_ANALYZE };
    static const struct option longopts[] = {{"blob", required_argument, NULL, O_BLOB},
                                             {"symbol", required_argument, NULL, O_SYMBOL},
                                             {"analyze", no_argument, NULL, O_ANALYZE}, QSIM_CLI_STD_OPTIONS,
                                             {NULL, 0, NULL, 0}};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-mesh", NULL, usage, "o:", longopts);
    const char *in = NULL, *hdr = NULL, *blob = NULL, *sym = NULL;
    char err[512], symbuf[64];
    bool analyze = false;
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        switch (o) {
        case QSIM_CLI_STOP: return c.status;
        case 'o': hdr = c.arg; break;
        case O_BLOB: blob = c.arg; break;
        case O_ANALYZE: analyze = true; break;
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
    if (!hdr && !blob && !analyze)
        return qsim_cli_usage_error(&c, "no output for %s: give -o OUT.h, --blob OUT.qsm, both or --analyze", in);
    if (!sym && (hdr || blob)) {
        symbol_from(hdr ? hdr : blob, symbuf, sizeof symbuf);
        sym = symbuf;
    }
    qsim_mesh m;
    if (qsim_mesh_from_spec(in, &m, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-mesh: %s\n", err);
        return 1;
    }
    int rc = 0;
    qs_mesh_info info;
    if (qsim_mesh_analyze(&m, &info, err, sizeof err) != 0)
        rc = 1;
    if (!rc && hdr && qsim_mesh_write_header(&m, hdr, sym, err, sizeof err) != 0)
        rc = 1;
    if (!rc && blob && qsim_mesh_write_blob(&m, blob, err, sizeof err) != 0)
        rc = 1;
    char words[64];
    if (rc)
        fprintf(stderr, "qshade-mesh: %s\n", err);
    else
        printf("qshade-mesh: %s: %u vertices, %u triangles, %s, radius %.4f, %zu bytes "
               "(blob), %s%s%s%s%s\n",
               in, m.m.n_vert, m.m.n_tri, m.m.rgb ? "rgb" : "no rgb", m.radius,
               qs_mesh_blob_bytes(m.m.n_vert, m.m.n_tri, m.m.rgb != NULL),
               flag_words(m.m.flags, words, sizeof words), hdr ? " -> " : "",
               hdr ? hdr : "", blob ? " -> " : "", blob ? blob : "");
    if (!rc && analyze)
        print_analysis(&m.m, &info);
    qsim_mesh_free(&m);
    return rc;
}
