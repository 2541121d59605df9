/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_script.c - libFuzzer target for the .qss parser (sim/script.c).
 * Build (from the repo root; qs_method_parse comes from the library):
 *   clang -g -O1 -fsanitize=fuzzer,address,undefined -Ifirmware/include -Ifirmware/config \
 *     -Isim tests/fuzz/fuzz_script.c sim/script.c <shade sources> -lm -o fuzz_script
 *   ./fuzz_script tests/fuzz/corpus_script -max_total_time=60
 * Besides memory safety it checks the output invariants and the error message format. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "script.h"
#include "qshade/raster.h"

#define FNAME "fuzz.qss"

static void check(int ok)
{
    if (!ok)
        abort();
}

static void check_cmd(const qs_cmd *c)
{
    switch (c->type) {
    case QS_CMD_VIEWPORT:
        check(c->u.viewport.w >= 1 && c->u.viewport.w <= QS_FB_MAX_DIM);
        check(c->u.viewport.h >= 1 && c->u.viewport.h <= QS_FB_MAX_DIM);
        break;
    case QS_CMD_FORMAT:
        check((unsigned)c->u.format < QS_FMT_COUNT);
        break;
    case QS_CMD_METHOD:
        check((unsigned)c->u.method < QS_METHOD_COUNT);
        break;
    case QS_CMD_LIGHT:
    case QS_CMD_VIEW:
        check(c->u.dir[0] || c->u.dir[1] || c->u.dir[2]);
        for (int i = 0; i < 3; i++)
            check(c->u.dir[i] >= -65536 && c->u.dir[i] <= 65536);
        break;
    case QS_CMD_MATERIAL:
        check(c->u.material.ka >= 0 && c->u.material.ka <= 65536);
        check(c->u.material.kd >= 0 && c->u.material.kd <= 65536);
        check(c->u.material.ks >= 0 && c->u.material.ks <= 65536);
        check(c->u.material.n >= 1 && c->u.material.n <= 1000);
        break;
    case QS_CMD_CLEAR:
    case QS_CMD_COLOR:
        break;
    case QS_CMD_TRI:
    case QS_CMD_PTRI:
        for (int v = 0; v < 3; v++) {
            const qs_pt_q4 *p = c->type == QS_CMD_TRI ? &c->u.tri[v].p : &c->u.ptri[v].p;
            check(p->x_q4 >= -QS_COORD_MAX_Q4 && p->x_q4 <= QS_COORD_MAX_Q4);
            check(p->y_q4 >= -QS_COORD_MAX_Q4 && p->y_q4 <= QS_COORD_MAX_Q4);
            if (c->type == QS_CMD_PTRI) {
                const q1_14_t *n = c->u.ptri[v].n;
                check(n[0] || n[1] || n[2]);
                for (int i = 0; i < 3; i++)
                    check(n[i] >= -16384 && n[i] <= 16384);
            }
        }
        break;
    default:
        check(0);
    }
    check(strcmp(qsim_cmd_name(c->type), "?") != 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* exact-size copy so ASan sees any read past size */
    char *text = malloc(size ? size : 1);
    if (!text)
        return 0;
    if (size)
        memcpy(text, data, size);
    char err[256];
    memset(err, 'x', sizeof err);
    qsim_script s;
    int rc = qsim_script_parse(text, size, FNAME, &s, err, sizeof err);
    check(memchr(err, '\0', sizeof err) != NULL);
    if (rc == 0) {
        check(err[0] == '\0');
        check(s.n == 0 || (s.cmds && s.lines));
        for (size_t i = 0; i < s.n; i++) {
            check(s.lines[i] >= 1 && (i == 0 || s.lines[i] > s.lines[i - 1]));
            check(s.cmds[i].type != QS_CMD_VIEWPORT || i == 0);
            check_cmd(&s.cmds[i]);
        }
    } else {
        check(rc == -1);
        check(strncmp(err, FNAME ":", sizeof FNAME) == 0);
        check(s.cmds == NULL && s.lines == NULL && s.n == 0 && s.filename == NULL);
    }
    qsim_script_free(&s);
    free(text);
    return 0;
}
