/* SPDX-License-Identifier: MIT */
/* tests/kernel/progs/kt_canattack.c - a second sender on the bus, without the key, against a
 * qshade-node in authenticated mode (cases/64-can-auth.sh). It speaks ISO-TP through the
 * kernel's CAN_ISOTP socket on the node's request ID, waits for each reply, and reads the
 * refusal's ERROR reason from its records (an attacker can read them: only their integrity is
 * protected; it assumes 8-byte tags to find them):
 *
 *   kt_canattack replay  IF NODE LOG [FROM]   every request message of a candump -L log (sent
 *                                             to node FROM, default NODE) sent again to NODE
 *   kt_canattack mangle  IF NODE LOG          each request of the log changed: a tag bit
 *                                             flipped, the tag cut by 1..8 bytes, the records
 *                                             sent as a plain message (CRCs made valid)
 *   kt_canattack forge   IF NODE COUNT        COUNT random messages with a valid CRC and the
 *                                             authenticated version byte
 *   kt_canattack flood   IF NODE SECONDS RATE  forgeries at RATE messages per second
 * Prints "kt: INFO attack MODE: N sent, A applied (ACK), R refused [reasons], S silent" and
 * exits 1 if the node applied any of them (an ACK without ERROR). */
#define _GNU_SOURCE
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "candump.h"
#include "kt.h"
#include "qshade/auth.h"
#include "qshade/crc.h"
#include "qshade/isotp.h"
#include "qshade/proto.h"
#include "qshade_linux.h"

#define MAX_MSGS 4096
#define TAG 8u

static uint32_t rng = 0x5eed1234u;
static uint32_t rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return rng;
}

static uint64_t mono_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000u + (uint64_t)t.tv_nsec / 1000u;
}

static void fix_crc(uint8_t *m, size_t n)
{
    uint32_t c = qs_crc32(m, n - 4);
    for (int i = 0; i < 4; i++) m[n - 4 + i] = (uint8_t)(c >> (8 * i));
}

/* ---- the recorded requests ------------------------------------------------------------------ */
typedef struct {
    uint8_t *b[MAX_MSGS];
    size_t n[MAX_MSGS];
    int count;
} msgs;

static qs_err sink_send(void *ctx, const qs_can_frame *f) { (void)ctx, (void)f; return QS_OK; }
static qs_err sink_recv(void *ctx, qs_can_frame *f, bool *got) { (void)ctx, (void)f, *got = false; return QS_OK; }

/* Reassemble every request message to node `from` in a candump -L log. */
static int load_requests(const char *path, unsigned from, msgs *out)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    static uint8_t buf[8192];
    qs_hal_can sink = {NULL, sink_send, sink_recv};
    qs_isotp rx;
    qs_isotp_cfg c;
    qs_isotp_cfg_default(&c, 0x7FF, QS_PROTO_ID_REQ(from));
    if (qs_isotp_init(&rx, &c, &sink, buf, sizeof buf) != QS_OK) return fclose(f), -1;
    char line[QSIM_CANDUMP_MAX_LINE + 2], err[160];
    uint64_t t = 0;
    while (fgets(line, sizeof line, f) && out->count < MAX_MSGS) {
        qsim_candump_rec r;
        if (qsim_candump_parse_line(line, strlen(line), &r, err, sizeof err) <= 0) continue;
        t = r.has_ts ? r.t_us : t + 1;
        if (r.f.id != QS_PROTO_ID_REQ(from)) continue;
        qs_isotp_ev ev = qs_isotp_on_frame(&rx, &r.f, t);
        if (ev.flags & QS_ISOTP_EV_RX_DONE) {
            out->b[out->count] = malloc(ev.rx_len);
            memcpy(out->b[out->count], buf, ev.rx_len);
            out->n[out->count++] = ev.rx_len;
        }
    }
    fclose(f);
    return 0;
}

/* ---- sending and classifying ---------------------------------------------------------------- */
typedef struct {
    int sent, applied, refused, silent;
    int reason[QS_PROTO_R_COUNT];
} tally;

/* The reply's records read without verifying (8-byte tags assumed); plain replies too. */
static void classify(const uint8_t *r, size_t n, tally *t)
{
    qs_proto_reader rd;
    if (n >= 1 && r[0] == QS_AUTH_VERSION_BYTE && n >= QS_AUTH_MSG_MIN(TAG))
        (void)qs_proto_reader_records(&rd, r + QS_AUTH_HDR_BYTES, n - QS_AUTH_MSG_MIN(TAG));
    else if (qs_proto_reader_init(&rd, r, n, NULL) != QS_OK) {
        t->silent++;
        return;
    }
    bool ack = false, error = false;
    qs_proto_rec rec;
    bool got;
    while (qs_proto_read(&rd, &rec, &got) == QS_OK && got) {
        qs_proto_reply y;
        if (qs_proto_decode_reply(&rec, &y) != QS_OK) continue;
        if (y.type == QS_PROTO_ACK) ack = true;
        if (y.type == QS_PROTO_ERROR) {
            error = true;
            if (y.u.error.reason < QS_PROTO_R_COUNT) t->reason[y.u.error.reason]++;
        }
    }
    if (error) t->refused++;
    else if (ack) t->applied++;
    else t->silent++;
}

static void send_one(qs_linux_isotp *k, const uint8_t *m, size_t n, int wait_ms, tally *t)
{
    uint8_t reason = 0, reply[QS_CFG_PROTO_REPLY_MAX + 64];
    t->sent++;
    if (qs_linux_isotp_send(k, m, n, &reason) != QS_OK) {
        t->silent++;
        return;
    }
    if (wait_ms <= 0) return;
    size_t rl = 0;
    if (qs_linux_isotp_recv(k, reply, sizeof reply, &rl, wait_ms, &reason) != QS_OK || rl == 0) {
        t->silent++;
        return;
    }
    classify(reply, rl, t);
}

static void report(const char *mode, const tally *t)
{
    char rs[512] = "";
    size_t o = 0;
    for (int i = 0; i < QS_PROTO_R_COUNT; i++)
        if (t->reason[i] && o < sizeof rs - 40)
            o += (size_t)snprintf(rs + o, sizeof rs - o, "%s%s %d", o ? ", " : "", qs_proto_reason_name((uint8_t)i), t->reason[i]);
    printf("kt: INFO attack %s: %d sent, %d applied, %d refused [%s], %d without a reply\n", mode, t->sent, t->applied,
           t->refused, rs, t->silent);
    fflush(stdout);
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: kt_canattack replay|mangle|forge|flood IF NODE ARG [ARG]\n");
        return 2;
    }
    const char *mode = argv[1], *ifn = argv[2];
    unsigned node = (unsigned)atoi(argv[3]);
    qs_linux_isotp k;
    memset(&k, 0, sizeof k), k.fd = -1;
    qs_linux_isotp_opts io;
    memset(&io, 0, sizeof io);
    char why[QS_LINUX_WHY_LEN];
    if (qs_linux_isotp_open(&k, ifn, QS_PROTO_ID_REQ(node), QS_PROTO_ID_RESP(node), &io, why) != QS_OK) {
        fprintf(stderr, "kt_canattack: %s\n", why);
        return 2;
    }
    tally t;
    memset(&t, 0, sizeof t);
    static msgs ms;
    if (!strcmp(mode, "replay") || !strcmp(mode, "mangle")) {
        unsigned from = argc > 5 ? (unsigned)atoi(argv[5]) : node;
        if (load_requests(argv[4], from, &ms) != 0 || ms.count == 0) {
            fprintf(stderr, "kt_canattack: %s: no request messages to node %u\n", argv[4], from);
            return 2;
        }
        for (int i = 0; i < ms.count; i++) {
            if (!strcmp(mode, "replay")) {
                send_one(&k, ms.b[i], ms.n[i], 300, &t);
                continue;
            }
            static uint8_t m[8192];
            const size_t n = ms.n[i];
            if (n < QS_AUTH_MSG_MIN(TAG) || ms.b[i][0] != QS_AUTH_VERSION_BYTE) continue;
            memcpy(m, ms.b[i], n); /* a tag bit flipped */
            m[n - 5 - rnd() % TAG] ^= (uint8_t)(1u << (rnd() % 8));
            fix_crc(m, n);
            send_one(&k, m, n, 300, &t);
            size_t cut = 1 + rnd() % TAG; /* the tag cut short */
            memcpy(m, ms.b[i], n - 4 - cut);
            fix_crc(m, n - cut);
            send_one(&k, m, n - cut, 300, &t);
            m[0] = QS_PROTO_VERSION; /* the records as a plain message */
            memcpy(m + 1, ms.b[i] + QS_AUTH_HDR_BYTES, n - QS_AUTH_MSG_MIN(TAG));
            fix_crc(m, n - QS_AUTH_MSG_MIN(TAG) + 5);
            send_one(&k, m, n - QS_AUTH_MSG_MIN(TAG) + 5, 300, &t);
        }
    } else if (!strcmp(mode, "forge") || !strcmp(mode, "flood")) {
        const bool flood = !strcmp(mode, "flood");
        const long count = flood ? 0 : atol(argv[4]);
        const double secs = flood ? atof(argv[4]) : 0;
        const long rate = flood && argc > 5 ? atol(argv[5]) : 0;
        const uint64_t t0 = mono_us();
        for (long i = 0; flood ? (double)(mono_us() - t0) < secs * 1e6 : i < count; i++) {
            uint8_t m[200];
            size_t n = QS_AUTH_MSG_MIN(TAG) + 3 + rnd() % 120;
            for (size_t j = 0; j < n; j++) m[j] = (uint8_t)rnd();
            m[0] = QS_AUTH_VERSION_BYTE;
            fix_crc(m, n);
            send_one(&k, m, n, flood ? 0 : 300, &t);
            if (rate > 0) { /* pace: message i at t0 + i / rate */
                uint64_t due = t0 + (uint64_t)((double)(i + 1) * 1e6 / (double)rate), now = mono_us();
                if (due > now) usleep((useconds_t)(due - now));
            }
        }
        if (flood) {
            double el = (double)(mono_us() - t0) * 1e-6;
            printf("kt: INFO attack flood: %d forgeries in %.1f s (%.0f/s)\n", t.sent, el, t.sent / el);
        }
    } else {
        fprintf(stderr, "kt_canattack: unknown mode %s\n", mode);
        return 2;
    }
    qs_linux_isotp_close(&k);
    if (strcmp(mode, "flood")) report(mode, &t);
    return t.applied ? 1 : 0;
}
