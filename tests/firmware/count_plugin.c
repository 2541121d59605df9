/* SPDX-License-Identifier: MIT */
/* qshade instruction counter: a QEMU TCG plugin (QEMU 7.2, plugin API version 1).
 *
 * Debian's qemu has plugin support compiled in but ships neither plugins nor the header, so
 * the few qemu_plugin_* functions used here are declared below (signatures as in QEMU 7.2's
 * include/qemu/qemu-plugin.h; the symbols are exported by qemu-system-*).
 *
 *   qemu-system-arm ... -plugin build/fw/qshade-count.so,begin=0xADDR,end=0xADDR,\
 *                               out=FILE[,hit=0xADDR]...[,range=0xLO:0xHI]
 *
 * Every executed guest instruction adds 1 to a 64-bit counter (an inline add per instruction:
 * exact, and repeatable since TCG is deterministic for a single core without interrupts).
 * Each execution of the instruction at `begin` snapshots the counters; each execution of the
 * one at `end` writes a line "INSNS HIT0 HIT1 ..." to FILE: the instructions executed since
 * the snapshot and how often each `hit` address was executed in between (e.g. the entry of a
 * span function = spans drawn), and with range= a last column: the instructions executed at
 * addresses in [LO, HI) (one function's body, e.g. a kernel inlined into it). The counted range includes the marker calls themselves: the
 * caller measures an empty region and subtracts it. Addresses: Thumb bit ignored. */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the QEMU 7.2 plugin API subset -------------------------------------------------------- */
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t; /* not read */
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn, enum qemu_plugin_op op,
                                                void *ptr, uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void *userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);

__attribute__((visibility("default"))) extern int qemu_plugin_version;
__attribute__((visibility("default"))) int qemu_plugin_version = 1;
__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const qemu_info_t *info, int argc,
                                                               char **argv);

/* ---- counting ------------------------------------------------------------------------------ */
#define MAX_HITS 16
static uint64_t insns, hits[MAX_HITS], snap_insns, snap_hits[MAX_HITS];
static uint64_t begin_addr = UINT64_MAX, end_addr = UINT64_MAX, hit_addr[MAX_HITS];
static uint64_t range_lo, range_hi, range_insns, snap_range; /* range=: [lo, hi), lo < hi when set */
static int n_hits;
static FILE *out;
static bool armed;

static void on_begin(unsigned int vcpu, void *u)
{
    (void)vcpu, (void)u;
    snap_insns = insns;
    memcpy(snap_hits, hits, sizeof hits);
    snap_range = range_insns;
    armed = true;
}

static void on_end(unsigned int vcpu, void *u)
{
    (void)vcpu, (void)u;
    if (!armed) {
        fprintf(out, "unarmed\n");
        return;
    }
    fprintf(out, "%" PRIu64, insns - snap_insns);
    for (int i = 0; i < n_hits; i++) fprintf(out, " %" PRIu64, hits[i] - snap_hits[i]);
    if (range_lo < range_hi) fprintf(out, " %" PRIu64, range_insns - snap_range);
    fputc('\n', out);
    armed = false;
}

static void on_tb(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t a = qemu_plugin_insn_vaddr(insn) & ~(uint64_t)1;
        /* markers first: the snapshot is taken before this instruction's own count */
        if (a == begin_addr)
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
        if (a == end_addr)
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &insns, 1);
        for (int h = 0; h < n_hits; h++)
            if (a == hit_addr[h])
                qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &hits[h], 1);
        if (a >= range_lo && a < range_hi)
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &range_insns, 1);
    }
}

static void on_exit(qemu_plugin_id_t id, void *u)
{
    (void)id, (void)u;
    fprintf(out, "total %" PRIu64 "\n", insns);
    fflush(out);
    if (out != stderr) fclose(out);
}

int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    (void)info;
    const char *path = NULL;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "begin=", 6) == 0)
            begin_addr = strtoull(a + 6, NULL, 0) & ~(uint64_t)1;
        else if (strncmp(a, "end=", 4) == 0)
            end_addr = strtoull(a + 4, NULL, 0) & ~(uint64_t)1;
        else if (strncmp(a, "hit=", 4) == 0 && n_hits < MAX_HITS)
            hit_addr[n_hits++] = strtoull(a + 4, NULL, 0) & ~(uint64_t)1;
        else if (strncmp(a, "range=", 6) == 0) {
            char *e;
            range_lo = strtoull(a + 6, &e, 0) & ~(uint64_t)1;
            range_hi = *e == ':' ? strtoull(e + 1, NULL, 0) & ~(uint64_t)1 : 0;
        } else if (strncmp(a, "out=", 4) == 0)
            path = a + 4;
        else {
            fprintf(stderr, "qshade-count: unknown argument '%s'\n", a);
            return -1;
        }
    }
    if (begin_addr == UINT64_MAX || end_addr == UINT64_MAX) {
        fprintf(stderr, "qshade-count: begin= and end= are required\n");
        return -1;
    }
    out = path ? fopen(path, "w") : stderr;
    if (!out) {
        fprintf(stderr, "qshade-count: cannot open %s\n", path);
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb);
    qemu_plugin_register_atexit_cb(id, on_exit, NULL);
    return 0;
}
