/* qshade-sim: host front end. `run` renders a text script (.qss) through the firmware
 * executor, optionally with the double reference, and reports error metrics. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"
#include "metrics.h"
#include "qshade/exec.h"
#include "ref.h"
#include "script.h"

#define MAX_FRAME_BYTES ((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * 3u)

static void usage(FILE *f)
{
    fprintf(f, "usage: qshade-sim run SCRIPT [-o OUT.png|OUT.ppm] [--method M] [--ref]\n"
               "                  [--writes W.pgm] [--metrics]\n"
               "  --method M   override the script's methods (");
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        if (qs_method_available((qs_method)m)) fprintf(f, "%s%s", m ? " " : "", qs_method_name((qs_method)m));
    fprintf(f, ")\n  --ref        render with the double-precision reference instead\n"
               "  --writes F   PGM of how many times the firmware wrote each pixel\n"
               "  --metrics    error against the reference: per-pixel truth and same-model\n");
}

static const char *why(qs_err e, const qs_cmd *c, qs_method m)
{
    if (e == QS_EINVAL && c->type == QS_CMD_TRI && qs_method_is_phong_family(m))
        return "tri needs a Gouraud-family or flat method: this method lights per pixel, use ptri";
    switch (e) {
    case QS_ERANGE: return "value out of range";
    case QS_ENOSPC: return "viewport too large for the frame buffer";
    case QS_ENOTSUP: return "not compiled in";
    case QS_EDEGEN: return "degenerate direction (zero vector, or light opposite to view)";
    default: return "invalid command";
    }
}

/* Render through the firmware executor into fb (the executor's own descriptor). */
static int run_firmware(const qsim_script *s, qs_exec *ex, uint8_t *buf, uint8_t *writes,
                        char *err, size_t errlen)
{
    if (qs_exec_init(ex, buf, MAX_FRAME_BYTES, 0, 0) != QS_OK)
        return qsim_script_errorf(s, s->n, err, errlen, "executor init failed");
    ex->fb.write_count = writes;
    for (size_t i = 0; i < s->n; i++) {
        qs_err e = qs_exec_apply(ex, &s->cmds[i]);
        if (e != QS_OK)
            return qsim_script_errorf(s, i, err, errlen, "%s: %s (%s)", qsim_cmd_name(s->cmds[i].type),
                                      why(e, &s->cmds[i], ex->method), qs_err_name(e));
    }
    return 0;
}

static int metrics_line(const char *label, const qs_fb *fw, const qs_cmd *cmds, size_t n,
                        qsim_ref_model model, bool dither)
{
    qsim_ref_image ref = {0};
    char err[256] = "";
    if (qsim_ref_render(cmds, n, model, &ref, err, sizeof err) != 0) {
        fprintf(stderr, "reference: %s\n", err);
        qsim_ref_free(&ref);
        return -1;
    }
    size_t px = (size_t)ref.w * (size_t)ref.h;
    uint8_t *rbuf = malloc(px * 3u), *a = malloc(px * 3u), *b = malloc(px * 3u);
    qs_fb rfb;
    int rc = -1;
    if (rbuf && a && b &&
        qs_fb_init(&rfb, rbuf, px * 3u, ref.fmt, (uint16_t)ref.w, (uint16_t)ref.h, 0,
                   (uint16_t)ref.h, 0) == QS_OK &&
        qsim_ref_to_fb(&ref, dither, &rfb) == 0 && qsim_fb_to_rgb8(fw, a) == 0 &&
        qsim_fb_to_rgb8(&rfb, b) == 0) {
        qsim_metrics m;
        qsim_metrics_rgb8(a, b, ref.w, ref.h, ref.cover, &m);
        qsim_metrics_print(stdout, label, &m);
        rc = 0;
    }
    free(rbuf), free(a), free(b);
    qsim_ref_free(&ref);
    return rc;
}

static int cmd_run(int argc, char **argv)
{
    const char *script = NULL, *out = NULL, *writes_path = NULL, *method = NULL;
    bool use_ref = false, metrics = false;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(a, "--method") && i + 1 < argc) method = argv[++i];
        else if (!strcmp(a, "--writes") && i + 1 < argc) writes_path = argv[++i];
        else if (!strcmp(a, "--ref")) use_ref = true;
        else if (!strcmp(a, "--metrics")) metrics = true;
        else if (a[0] != '-' && !script) script = a;
        else {
            fprintf(stderr, "qshade-sim run: unexpected argument '%s'\n", a);
            usage(stderr);
            return 2;
        }
    }
    if (!script) {
        usage(stderr);
        return 2;
    }
    char err[512];
    qsim_script s = {0};
    if (qsim_script_load(script, &s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    if (method) {
        qs_method m;
        qs_err e = qs_method_parse(method, &m);
        if (e != QS_OK) {
            fprintf(stderr, "qshade-sim: --method '%s' is %s\n", method,
                    e == QS_ENOTSUP ? "not compiled in" : "unknown");
            qsim_script_free(&s);
            return 2;
        }
        /* override: every method command, plus one before the first triangle */
        qs_cmd *c = realloc(s.cmds, (s.n + 1) * sizeof *c);
        size_t *l = realloc(s.lines, (s.n + 1) * sizeof *l);
        if (!c || !l) { free(c ? c : s.cmds); s.cmds = NULL; qsim_script_free(&s); return 1; }
        s.cmds = c, s.lines = l;
        size_t at = (s.n && s.cmds[0].type == QS_CMD_VIEWPORT) ? 1 : 0;
        memmove(&s.cmds[at + 1], &s.cmds[at], (s.n - at) * sizeof *c);
        memmove(&s.lines[at + 1], &s.lines[at], (s.n - at) * sizeof *l);
        s.n++;
        s.cmds[at].type = QS_CMD_METHOD;
        s.lines[at] = at ? s.lines[0] : 1;
        for (size_t i = 0; i < s.n; i++)
            if (s.cmds[i].type == QS_CMD_METHOD) s.cmds[i].u.method = m;
    }

    int rc = 0;
    uint8_t *buf = calloc(MAX_FRAME_BYTES, 1);
    uint8_t *wr = calloc((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM, 1);
    qs_exec *ex = calloc(1, sizeof *ex);
    if (!buf || !wr || !ex) { fprintf(stderr, "qshade-sim: out of memory\n"); rc = 1; goto done; }
    if (run_firmware(&s, ex, buf, wr, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        rc = 1;
        goto done;
    }
    if (writes_path &&
        qsim_image_write_gray8(writes_path, wr, ex->fb.width_px, ex->fb.height_px, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-sim: %s\n", err);
        rc = 1;
        goto done;
    }
    if (out) {
        int w;
        if (use_ref) {
            qsim_ref_image ref = {0};
            w = qsim_ref_render(s.cmds, s.n, QSIM_REF_TRUTH, &ref, err, sizeof err) == 0 ? 0 : -1;
            if (w == 0) {
                /* quantize the reference exactly as the panel format would hold it */
                qs_fb rfb;
                size_t bytes = (size_t)ref.w * (size_t)ref.h * 3u;
                uint8_t *rb = malloc(bytes);
                w = rb && qs_fb_init(&rfb, rb, bytes, ref.fmt, (uint16_t)ref.w, (uint16_t)ref.h, 0,
                                     (uint16_t)ref.h, 0) == QS_OK &&
                            qsim_ref_to_fb(&ref, false, &rfb) == 0
                        ? qsim_image_write_fb(out, &rfb, err, sizeof err)
                        : -1;
                free(rb);
            }
            qsim_ref_free(&ref);
        } else {
            w = qsim_image_write_fb(out, &ex->fb, err, sizeof err);
        }
        if (w != 0) {
            fprintf(stderr, "qshade-sim: %s\n", err);
            rc = 1;
            goto done;
        }
    }
    if (metrics) {
        printf("qshade-sim: %u triangles, %ux%u %s\n", (unsigned)ex->tris_drawn, ex->fb.width_px,
               ex->fb.height_px, script);
        if (metrics_line("vs truth (per-pixel Blinn-Phong)", &ex->fb, s.cmds, s.n, QSIM_REF_TRUTH,
                         ex->fb.dither) != 0 ||
            metrics_line("vs exact same model", &ex->fb, s.cmds, s.n, QSIM_REF_METHOD, ex->fb.dither) != 0)
            rc = 1;
    }
done:
    free(buf), free(wr), free(ex);
    qsim_script_free(&s);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "run")) return cmd_run(argc - 2, argv + 2);
    if (argc >= 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        usage(stdout);
        return 0;
    }
    usage(stderr);
    return 2;
}
