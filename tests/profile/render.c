/* SPDX-License-Identifier: MIT */
/* The frames of `qshade-sim profile` (sim/profile.h) rendered by the build this program is
 * linked with: the same options, auto deciding among the methods compiled in (no
 * qs_shade_opts.auto_methods), one checksum line per frame on stdout, as `qshade-sim profile
 * --checksums` writes them for the full build (tests/profile/check.sh compares the two).
 *   profile-render PROFILE-OPTIONS... */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "profile.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: profile-render --mesh SPEC ... (the options of qshade-sim profile)\n");
    qsim_profile_usage(f);
    qsim_cli_exit_help(f, "a mesh not loaded, a firmware error (a method or format compiled out)");
}

int main(int argc, char **argv)
{
    static const struct option longopts[] = {QSIM_PROFILE_OPTIONS, QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}};
    static qsim_profile p;
    qsim_cli c;
    qsim_cli_init(&c, "profile-render", NULL, usage, "", longopts);
    qsim_profile_init(&p);
    for (int o; (o = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;) {
        if (o == QSIM_CLI_STOP) return c.status;
        if (o < QSIM_PROFILE_OPT0 || o >= QSIM_PO_END) return qsim_cli_usage_error(&c, "option '%s' not handled", c.name);
        if (!qsim_profile_option(&p, &c, o)) return c.status;
    }
    if (optind < argc) return qsim_cli_usage_error(&c, "unexpected argument '%s'", argv[optind]);
    if (!qsim_profile_finish(&p, &c)) {
        qsim_profile_free(&p);
        return c.status;
    }
    char err[512] = "";
    uint32_t picks[QSIM_PROFILE_PICKS] = {0};
    int rc = qsim_profile_render(&p, 0, picks, NULL, stdout, err, sizeof err);
    if (rc != 0) fprintf(stderr, "profile-render: %s\n", err);
    /* auto's last resort is phong's kernel, compiled in with auto (a note: the checksums say
     * whether that matters); any other method compiled out cannot have drawn */
    for (int m = 0; rc == 0 && m < QS_METHOD_COUNT; m++)
        if (picks[m] && !qs_method_available((qs_method)m)) {
            fprintf(stderr, "profile-render: auto drew %u triangles with %s, compiled out%s\n", (unsigned)picks[m],
                    qs_method_name((qs_method)m), m == QS_METHOD_PHONG ? " (its kernel: auto's last resort)" : "");
            if (m != QS_METHOD_PHONG) rc = -1;
        }
    qsim_profile_free(&p);
    return rc == 0 ? 0 : 1;
}
