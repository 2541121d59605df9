/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_candump.c - libFuzzer target for the candump log parser, formatter and
 * replay into the simulated node (sim/candump.c: qsim_candump_parse_line, qsim_candump_format,
 * qsim_candump_replay, and through it the protocol printer, the passive listener and the
 * whole node: ISO-TP, the protocol, the executor).
 * Build: make fuzz (FUZZ_CC, sim/candump.c, build/fuzz/libqshade_fuzz.a).
 * Seeds (tests/fuzz/corpus_candump): `make fuzz-seeds`: logs recorded by `qshade-can send|upload
 * --sim --log` (classic and CAN FD, a script and a mesh upload) and one with the other line
 * forms around a recorded exchange (comments, remote, error and 29-bit frames, direction
 * markers; tests/fuzz/gen_seeds.sh builds it); regress_* are minimized crashes (kept: each
 * must pass).
 *
 * The input is the log text. Every line goes through qsim_candump_parse_line on an exact-size
 * copy (ASan sees a read past the line); an accepted line must hold a frame the format allows
 * (ID range, classic length <= 8, a CAN FD length, flags) and survive qsim_candump_format and a
 * second parse unchanged; a refused one must say why. Then the whole log is replayed (a memfd
 * named by /proc/self/fd, so no disk file) with verbose decoding and the diagnostics on. The
 * replay must agree with the line parser (refused at the first line it refuses, else refused
 * exactly when no line is a request frame), its statistics must be consistent (counts, line
 * numbers within the log) and every diagnostic line must name the log and a line in it. Replay allocates the node's full 2048 x 2048 frame
 * per input (as qshade-sim does), so inputs are capped at MAX_LOG bytes. */
#define _GNU_SOURCE /* memfd_create, open_memstream */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "candump.h"
#include "fuzz_util.h"


#define MAX_LOG 16384u

/* Memory of sim/candump.c, which this target's build compiles with malloc, calloc and free
 * renamed to these (Makefile: FUZZ_DEFS of build/fuzz/obj/sim/candump.o). The simulated node
 * takes a 12 MiB frame, an 8 MiB z-buffer and 2.75 MiB of scratch per replay, and ASan's
 * poisoning and mapping of blocks that size made a replay cost about 20 ms; blocks of 1 MiB
 * and more are therefore kept across inputs, each a real allocation of its exact size (ASan
 * still sees a run past its end; only a use after free of these few blocks goes unseen),
 * zeroed again for calloc. Everything else goes to the allocator as it is. */
#define BIG_BLOCK (1u << 20)
static struct {
    void *p;
    size_t size;
    bool used;
} big[8];

static void *big_take(size_t size)
{
    for (unsigned i = 0; i < 8; i++)
        if (big[i].p && !big[i].used && big[i].size == size) {
            big[i].used = true;
            return big[i].p;
        }
    for (unsigned i = 0; i < 8; i++)
        if (!big[i].p) {
            big[i].p = malloc(size);
            big[i].size = size, big[i].used = big[i].p != NULL;
            return big[i].p;
        }
    return malloc(size); /* more than 8 at once: not kept */
}
void *qsim_fuzz_malloc(size_t size);
void *qsim_fuzz_calloc(size_t n, size_t size);
void qsim_fuzz_free(void *p);
void *qsim_fuzz_malloc(size_t size) { return size >= BIG_BLOCK ? big_take(size) : malloc(size); }
void *qsim_fuzz_calloc(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size) return NULL;
    if (n * size < BIG_BLOCK) return calloc(n, size);
    void *p = big_take(n * size);
    if (p) memset(p, 0, n * size);
    return p;
}
void qsim_fuzz_free(void *p)
{
    for (unsigned i = 0; i < 8; i++)
        if (p && big[i].p == p) {
            check(big[i].used); /* a double free */
            big[i].used = false;
            return;
        }
    free(p);
}

static bool same_rec(const qsim_candump_rec *a, const qsim_candump_rec *b)
{
    if (a->has_ts != b->has_ts || (a->has_ts && a->t_us != b->t_us)) return false;
    if (strcmp(a->ifname, b->ifname) != 0 || a->rtr != b->rtr) return false;
    if (a->f.id != b->f.id || a->f.flags != b->f.flags || a->f.len != b->f.len) return false;
    return a->rtr || memcmp(a->f.data, b->f.data, a->f.len) == 0;
}

/* Parse one line; returns what qsim_candump_parse_line did (1 frame, 0 blank, -1 refused) and
 * *req: the frame is a request to some node (what the replay looks for). */
static int one_line(const char *line, size_t len, bool *req)
{
    char *copy = malloc(len ? len : 1); /* exact size, no NUL */
    check(copy != NULL);
    memcpy(copy, line, len);
    qsim_candump_rec rec;
    char err[160];
    memset(err, 'x', sizeof err);
    int rc = qsim_candump_parse_line(copy, len, &rec, err, sizeof err);
    free(copy);
    check(rc >= -1 && rc <= 1);
    *req = false;
    if (rc < 0) {
        check(memchr(err, '\0', sizeof err) != NULL && err[0] != '\0');
        return rc;
    }
    if (rc == 0) return rc;
    const qs_can_frame *f = &rec.f;
    *req = !(f->flags & (QS_CAN_FLAG_EXT | QS_CAN_FLAG_ERR)) && !rec.rtr && f->id > 0x600u && f->id < 0x680u;
    check(memchr(rec.ifname, '\0', sizeof rec.ifname) != NULL);
    check((f->flags & ~(QS_CAN_FLAG_EXT | QS_CAN_FLAG_FD | QS_CAN_FLAG_BRS | QS_CAN_FLAG_ERR)) == 0);
    check(!((f->flags & QS_CAN_FLAG_EXT) && (f->flags & QS_CAN_FLAG_ERR)));
    check(f->id <= ((f->flags & (QS_CAN_FLAG_EXT | QS_CAN_FLAG_ERR)) ? 0x1FFFFFFFu : 0x7FFu));
    if (rec.rtr) {
        check(f->len <= 8 && !(f->flags & QS_CAN_FLAG_FD));
    } else if (f->flags & QS_CAN_FLAG_FD) {
        check(f->len <= 64 && qs_can_fd_len(f->len) == f->len && !(f->flags & QS_CAN_FLAG_ERR));
    } else {
        check(f->len <= 8 && !(f->flags & QS_CAN_FLAG_BRS));
        if (f->flags & QS_CAN_FLAG_ERR) check(f->len == 8);
    }
    /* what the formatter writes parses back to the same record */
    char buf[QSIM_CANDUMP_MAX_LINE + 1];
    int n = qsim_candump_format(&rec, buf, sizeof buf);
    check(n > 0 && (size_t)n < sizeof buf && buf[n] == '\0' && strlen(buf) == (size_t)n);
    qsim_candump_rec back;
    check(qsim_candump_parse_line(buf, (size_t)n, &back, err, sizeof err) == 1);
    check(same_rec(&rec, &back));
    /* and a buffer one byte short is refused, not overrun */
    char *small = malloc((size_t)n);
    check(small != NULL);
    check(qsim_candump_format(&rec, small, (size_t)n) == -1);
    free(small);
    return rc;
}

/* "PATH:LINE: ..." with 1 <= LINE <= lines, or "PATH: ..." */
static void check_diag(const char *text, size_t len, const char *path, uint64_t lines)
{
    const size_t pl = strlen(path);
    for (const char *p = text, *end = text + len; p < end;) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        check(nl != NULL); /* every report ends its line */
        check((size_t)(nl - p) > pl && memcmp(p, path, pl) == 0 && p[pl] == ':');
        const char *q = p + pl + 1;
        if (*q >= '0' && *q <= '9') {
            uint64_t line = strtoull(q, NULL, 10);
            check(line >= 1 && line <= lines);
        }
        p = nl + 1;
    }
}

static FILE *null_out;

/* bad_line: the first line the parser refuses (0: none); req: a request frame before it */
static void replay(const uint8_t *data, size_t size, uint64_t bad_line, bool req)
{
    int fd = memfd_create("fuzz_candump", 0);
    check(fd >= 0);
    check(write(fd, data, size) == (ssize_t)size);
    char path[64];
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    /* a small node: 2 mesh slots of 4 KiB (the frame itself is always full size) */
    qsim_can_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.n_slots = 2, cfg.slot_bytes = 4096, cfg.rx_bytes = 4095;
    cfg.bs = size & 1 ? 0 : 4, cfg.stmin = 0;
    qsim_can_node n;
    qsim_candump_stats st;
    char *diag_text = NULL;
    size_t diag_len = 0;
    FILE *diag = open_memstream(&diag_text, &diag_len);
    check(diag != NULL);
    char err[256];
    memset(err, 'x', sizeof err);
    int rc = qsim_candump_replay(path, &cfg, &n, &st, diag, null_out, err, sizeof err);
    fclose(diag);
    close(fd);
    /* the replay refuses the log at its first malformed line, wherever it is, and else
     * exactly when it has no request frame */
    if (bad_line) check(rc == -1);
    else check(rc == (req ? 0 : -1));
    if (rc != 0) {
        check(rc == -1);
        check(memchr(err, '\0', sizeof err) != NULL);
        const size_t pl = strlen(path);
        check(strncmp(err, path, pl) == 0 && err[pl] == ':');
        if (bad_line) check(strtoull(err + pl + 1, NULL, 10) == bad_line);
        else check(err[pl + 1] == ' ');
        free(diag_text);
        return;
    }
    check(st.node_id >= 1 && st.node_id <= QS_PROTO_NODE_MAX && st.node_id == n.cfg.node_id);
    check(st.frames <= st.lines && st.node_frames >= 1);
    check(st.node_frames + st.other_frames + st.error_frames == st.frames);
    check(st.first_error_line <= st.lines && (st.errors == 0) == (st.first_error_line == 0));
    check(st.present_line <= st.lines);
    check(n.shown_count <= n.presents);
    if (n.shown_count) {
        check(qs_fb_check(&n.shown_fb) == QS_OK && n.shown_fb.pixels == n.shown);
        check(st.present_line >= 1);
    }
    check_diag(diag_text, diag_len, path, st.lines);
    free(diag_text);
    qsim_can_node_free(&n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_LOG) return 0;
    if (!null_out) null_out = fopen("/dev/null", "w");
    check(null_out != NULL);
    const char *text = (const char *)data;
    uint64_t line = 0, bad_line = 0;
    bool req = false;
    for (size_t pos = 0; pos < size;) {
        const char *nl = memchr(text + pos, '\n', size - pos);
        size_t len = nl ? (size_t)(nl - (text + pos)) + 1 : size - pos;
        bool r;
        line++;
        if (one_line(text + pos, len, &r) < 0 && !bad_line) bad_line = line;
        if (r && !bad_line) req = true;
        pos += len;
    }
    replay(data, size, bad_line, req);
    return 0;
}
