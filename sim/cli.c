/* SPDX-License-Identifier: MIT */
/* Helpers shared by the command-line tools (see cli.h). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "image.h"
#include "qshade/panel.h"
#include "qshade/proto.h"
#include "qshade/version.h"

void qsim_cli_print_version(const char *tool)
{
    printf("%s qshade %s (CAN protocol %u)\n", tool, QS_VERSION_STRING, (unsigned)QS_PROTO_VERSION);
}

void qsim_cli_exit_help(FILE *f, const char *fail)
{
    fprintf(f, "exit status:\n"
               "  0  success\n"
               "  1  %s\n"
               "  2  usage error: an unknown option, a bad or missing value or operand (named on stderr)\n",
            fail);
}

void qsim_cli_init(qsim_cli *c, const char *tool, const char *cmd, void (*usage)(FILE *),
                   const char *shortopts, const struct option *longopts)
{
    memset(c, 0, sizeof *c);
    c->tool = tool, c->cmd = cmd, c->usage = usage;
    c->shortopts = shortopts ? shortopts : "";
    c->longopts = longopts;
    snprintf(c->prefix, sizeof c->prefix, "%s%s%s", tool, cmd ? " " : "", cmd ? cmd : "");
}

/* the long option spelled in arg ("--name" or "--name=value"): its name's length */
static size_t long_name_len(const char *arg)
{
    const char *eq = strchr(arg, '=');
    return eq ? (size_t)(eq - arg) - 2 : strlen(arg) - 2;
}

/* An option getopt refused ('?' or ':'), named as the user spelled it. */
static int refused(qsim_cli *c, int o, int argc, char **argv)
{
    const char *raw = optind >= 1 && optind - 1 < argc ? argv[optind - 1] : "";
    bool is_long = raw[0] == '-' && raw[1] == '-' && raw[2];
    char name[48];
    if (is_long) snprintf(name, sizeof name, "--%.*s", (int)(long_name_len(raw) < 40 ? long_name_len(raw) : 40), raw + 2);
    else snprintf(name, sizeof name, "-%c", optopt ? optopt : '?');
    if (o == ':') return qsim_cli_usage_error(c, "option '%s' needs a value", name);
    if (is_long) {
        /* unknown, ambiguous (a prefix of several), or a value for an option that takes none */
        size_t len = long_name_len(raw), n = 0;
        char list[256] = "";
        for (const struct option *p = c->longopts; p && p->name; p++)
            if (!strncmp(p->name, raw + 2, len)) {
                size_t at = strlen(list);
                if (at + strlen(p->name) + 4 < sizeof list) snprintf(list + at, sizeof list - at, " --%s", p->name);
                n++;
            }
        if (n > 1) return qsim_cli_usage_error(c, "option '%s' is ambiguous (could be:%s)", name, list);
        if (n == 1 && strchr(raw, '=')) return qsim_cli_usage_error(c, "option '%s' takes no value", name);
    }
    return qsim_cli_usage_error(c, "unknown option '%s'", name);
}

int qsim_cli_next(qsim_cli *c, int argc, char **argv)
{
    if (!c->started) {
        c->started = true;
        optind = 0; /* glibc: a full restart of getopt (a second parse in one process) */
        snprintf(c->short_buf, sizeof c->short_buf, ":h%s", c->shortopts);
    }
    opterr = 0; /* the messages are ours */
    optopt = 0;
    optarg = NULL;
    int idx = -1;
    int o = getopt_long(argc, argv, c->short_buf, c->longopts, &idx);
    c->arg = optarg;
    if (o == -1) return QSIM_CLI_END;
    if (o == '?' || o == ':') {
        refused(c, o, argc, argv);
        return QSIM_CLI_STOP;
    }
    if (idx >= 0) snprintf(c->name, sizeof c->name, "--%.44s", c->longopts[idx].name);
    else snprintf(c->name, sizeof c->name, "-%c", o);
    if (o == 'h') {
        if (c->usage) c->usage(stdout);
        c->status = QSIM_EXIT_OK;
        return QSIM_CLI_STOP;
    }
    if (o == QSIM_OPT_VERSION) {
        qsim_cli_print_version(c->tool);
        c->status = QSIM_EXIT_OK;
        return QSIM_CLI_STOP;
    }
    return o;
}

int qsim_cli_usage_error(qsim_cli *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s: ", c->prefix);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, " (see %s --help)\n", c->prefix);
    va_end(ap);
    return c->status = QSIM_EXIT_USAGE;
}

static int bad_v(qsim_cli *c, const char *name, const char *value, const char *fmt, va_list ap)
{
    fprintf(stderr, "%s: %s '%s': ", c->prefix, name, value ? value : "");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    return c->status = QSIM_EXIT_USAGE;
}

int qsim_cli_bad(qsim_cli *c, const char *name, const char *value, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = bad_v(c, name, value, fmt, ap);
    va_end(ap);
    return rc;
}

int qsim_cli_bad_value(qsim_cli *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = bad_v(c, c->name, c->arg, fmt, ap);
    va_end(ap);
    return rc;
}

bool qsim_cli_long(qsim_cli *c, int base, long lo, long hi, long *out)
{
    if (c->arg && qsim_parse_long(c->arg, base, lo, hi, out)) return true;
    qsim_cli_bad_value(c, "want an integer in %ld..%ld", lo, hi);
    return false;
}

bool qsim_cli_double(qsim_cli *c, double *out)
{
    char *end;
    errno = 0;
    double v = c->arg ? strtod(c->arg, &end) : 0.0;
    if (!c->arg || end == c->arg || *end || errno || !isfinite(v)) {
        qsim_cli_bad_value(c, "want a number");
        return false;
    }
    *out = v;
    return true;
}

bool qsim_cli_size(qsim_cli *c, int lo, int hi, int *w, int *h)
{
    const char *x = c->arg ? strchr(c->arg, 'x') : NULL;
    long a, b;
    char wbuf[16];
    if (x && (size_t)(x - c->arg) < sizeof wbuf) {
        memcpy(wbuf, c->arg, (size_t)(x - c->arg));
        wbuf[x - c->arg] = '\0';
        if (qsim_parse_long(wbuf, 10, lo, hi, &a) && qsim_parse_long(x + 1, 10, lo, hi, &b)) {
            *w = (int)a, *h = (int)b;
            return true;
        }
    }
    qsim_cli_bad_value(c, "want WxH with W, H in %d..%d", lo, hi);
    return false;
}

/* append name to the space-separated list in buf (*at its length); past cap bytes the list
 * ends with " ..." and *at becomes cap (nothing more is added) */
static void join(char *buf, size_t cap, size_t *at, const char *name)
{
    if (*at >= cap) return;
    size_t need = (*at ? 1u : 0u) + strlen(name);
    if (*at + need + 5u > cap) {
        snprintf(buf + *at, cap - *at, " ...");
        *at = cap;
        return;
    }
    snprintf(buf + *at, cap - *at, "%s%s", *at ? " " : "", name);
    *at += need;
}

const char *qsim_cli_method_names(char *buf, size_t cap)
{
    size_t at = 0;
    if (cap) buf[0] = '\0';
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (qs_method_available((qs_method)m)) join(buf, cap, &at, qs_method_name((qs_method)m));
    return buf;
}

/* a specular term is compiled in when its setup takes an ordinary shininess */
static bool specular_available(qs_spec_method m)
{
    qs_specular s;
    static uint16_t lut[256];
    return qs_specular_setup(&s, m, 32, lut, 256) == QS_OK;
}

const char *qsim_cli_specular_names(char *buf, size_t cap)
{
    size_t at = 0;
    if (cap) buf[0] = '\0';
    for (int m = 0; m < QS_SPEC_METHOD_COUNT; m++)
        if (specular_available((qs_spec_method)m)) join(buf, cap, &at, qs_specular_name((qs_spec_method)m));
    return buf;
}

bool qsim_cli_method(qsim_cli *c, qs_method *out)
{
    char names[512];
    qs_err e = c->arg ? qs_method_parse(c->arg, out) : QS_EINVAL;
    if (e == QS_OK) return true;
    qsim_cli_bad_value(c, "%s; want one of: %s", e == QS_ENOTSUP ? "not compiled in" : "unknown method",
                       qsim_cli_method_names(names, sizeof names));
    return false;
}

bool qsim_cli_specular(qsim_cli *c, qs_spec_method *out)
{
    char names[512];
    qs_spec_method m;
    if (c->arg && qs_specular_parse(c->arg, &m) == QS_OK && specular_available(m)) {
        *out = m;
        return true;
    }
    bool known = c->arg && qs_specular_parse(c->arg, &m) == QS_OK;
    qsim_cli_bad_value(c, "%s; want one of: %s", known ? "not compiled in" : "unknown specular term",
                       qsim_cli_specular_names(names, sizeof names));
    return false;
}

bool qsim_cli_format(qsim_cli *c, unsigned allowed, qs_format *out)
{
    static const struct { const char *name; qs_format f; } tab[] = {
        {"rgb888", QS_FMT_RGB888}, {"rgb565", QS_FMT_RGB565_LE}, {"rgb565le", QS_FMT_RGB565_LE},
        {"rgb565be", QS_FMT_RGB565_BE}, {"gray8", QS_FMT_GRAY8}};
    char names[128];
    size_t at = 0;
    names[0] = '\0';
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        if (!(allowed & (1u << tab[i].f))) continue;
        if (c->arg && !strcmp(c->arg, tab[i].name)) {
            *out = tab[i].f;
            return true;
        }
        join(names, sizeof names, &at, tab[i].name);
    }
    qsim_cli_bad_value(c, "unknown format; want one of: %s", names);
    return false;
}

bool qsim_cli_pick(qsim_cli *c, const char *what, const char *const *names, size_t n, int *index)
{
    char list[256];
    size_t at = 0;
    list[0] = '\0';
    for (size_t i = 0; i < n; i++) {
        if (c->arg && !strcmp(c->arg, names[i])) {
            *index = (int)i;
            return true;
        }
        join(list, sizeof list, &at, names[i]);
    }
    qsim_cli_bad_value(c, "unknown %s; want one of: %s", what, list);
    return false;
}

bool qsim_cli_image_out(qsim_cli *c, const char *name, const char *path, bool gray)
{
    if (qsim_image_path_ok(path, gray)) return true;
    if (qsim_image_have_png())
        qsim_cli_bad(c, name, path, "want an image file name ending in %s", gray ? ".pgm or .png" : ".png or .ppm");
    else
        qsim_cli_bad(c, name, path, "want an image file name ending in %s (.png needs libpng, which this build lacks)",
                     gray ? ".pgm" : ".ppm");
    return false;
}

int qsim_cli_dispatch(int argc, char **argv, const char *tool, void (*usage)(FILE *),
                      const qsim_cli_cmd *cmds, size_t n_cmds, int (*dflt)(int argc, char **argv))
{
    const char *a = argc >= 2 ? argv[1] : NULL;
    if (a && (!strcmp(a, "-h") || !strcmp(a, "--help"))) {
        usage(stdout);
        return QSIM_EXIT_OK;
    }
    if (a && !strcmp(a, "--version")) {
        qsim_cli_print_version(tool);
        return QSIM_EXIT_OK;
    }
    for (size_t i = 0; a && i < n_cmds; i++) {
        const char *name = cmds[i].name;
        size_t len = strlen(name);
        if (!strcmp(a, name)) return cmds[i].run(argc - 1, argv + 1);
        if (name[0] == '-' && !strncmp(a, name, len) && a[len] == '=') {
            /* --name=VALUE: run as --name VALUE */
            char **v = malloc(((size_t)argc + 1) * sizeof *v);
            if (!v) {
                fprintf(stderr, "%s: out of memory\n", tool);
                return QSIM_EXIT_FAIL;
            }
            v[0] = (char *)name, v[1] = (char *)a + len + 1;
            for (int k = 2; k < argc; k++) v[k] = argv[k];
            v[argc] = NULL;
            int rc = cmds[i].run(argc, v);
            free(v);
            return rc;
        }
    }
    if (dflt) return dflt(argc, argv);
    char list[256];
    size_t at = 0;
    list[0] = '\0';
    for (size_t i = 0; i < n_cmds; i++) join(list, sizeof list, &at, cmds[i].name);
    if (!a) fprintf(stderr, "%s: missing command (one of: %s; see %s --help)\n", tool, list, tool);
    else if (a[0] == '-')
        fprintf(stderr, "%s: unknown option '%.*s' before the command (commands: %s; see %s --help)\n", tool,
                (int)strcspn(a, "="), a, list, tool);
    else fprintf(stderr, "%s: unknown command '%s' (one of: %s; see %s --help)\n", tool, a, list, tool);
    return QSIM_EXIT_USAGE;
}

bool qsim_parse_long(const char *s, int base, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, base);
    if (end == s || *end || errno || v < lo || v > hi) return false;
    *out = v;
    return true;
}

uint64_t qsim_mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

bool qsim_cli_panel(qsim_cli *c, const qs_panel_module **pm)
{
    const char *names[QS_PANEL_MODULE_COUNT];
    size_t n = 0;
    for (int i = 0; i < QS_PANEL_MODULE_COUNT; i++)
        if (qs_panel_modules[i].m.drv) names[n++] = qs_panel_modules[i].name;
    *pm = qs_panel_module_find(c->arg);
    int k;
    return *pm || qsim_cli_pick(c, "panel", names, n, &k);
}

void qsim_cli_print_panels(FILE *f)
{
    for (int i = 0; i < QS_PANEL_MODULE_COUNT; i++)
        if (qs_panel_modules[i].m.drv) fprintf(f, " %s", qs_panel_modules[i].name);
}
