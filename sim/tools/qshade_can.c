/* SPDX-License-Identifier: MIT */
/* qshade-can: the client side of the CAN draw-command protocol (docs/protocol.md).
 *
 *   qshade-can send   (--can IF | --sim) --node N SCRIPT.qss   text script -> messages, one
 *                                          ACK awaited per message; errors with the script line
 *   qshade-can upload (--can IF | --sim) --node N MESH.qsm [--slot S]   a mesh blob in
 *                                          MESH_DATA chunks
 *   qshade-can draw   (--can IF | --sim) --node N MESH.qsm [--slot S]   the blob uploaded, then
 *                                          one frame drawing it with MESH_DRAW (the camera,
 *                                          light and transform of qshade-sim render --mesh)
 *   qshade-can dump   --can IF [--node N] [--count N] | --log FILE.log   protocol-aware dump
 *                                          (--key-file KEY --node N: authenticated messages verified)
 *   qshade-can keygen KEY                  a new random AES-128 key file (mode 0600)
 * --key-file KEY [--tag-len N]: authenticated mode (docs/protocol-auth.md): every request sealed
 * with a fresh freshness value, every reply verified before it is believed.
 * Transports: the library's ISO-TP on a raw socket (default), the kernel's CAN_ISOTP socket
 * (--isotp-kernel), or --sim: an in-process simulated node on a virtual bus (no kernel CAN;
 * the frames can be recorded with --log FILE.log, a candump -L log qshade-sim --candump
 * replays). Common options: --fd [--brs], --bs N --stmin CODE (the client's FC for replies),
 * --msg-bytes N (largest message, 44..4095), --timeout MS, --retries N, --log FILE.log.
 * Exit 0: every message acknowledged; 1: a refusal, timeout or transport failure (one line
 * each, "FILE:LINE: ..." for a script record); 2: a usage error (sim/cli.h). */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>

#include "cli.h"
#include "candump.h"
#include "image.h"
#include "keyfile.h"
#include "mesh.h"
#include "qshade/mesh.h"
#include "qshade/proto.h"
#include "qshade_linux.h"
#include "scene_defs.h"
#include "script.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig, stop = 1; }

static void usage_link(FILE *f)
{
    fprintf(f, "  link: (--can IF | --sim) --node N (1..127; requests on 0x600+N, replies on 0x680+N)\n"
               "        [--fd [--brs]] [--isotp-kernel] [--bs N] [--stmin CODE] [--msg-bytes 44..4095]\n"
               "        [--timeout MS] [--retries N] [--log FILE.log] [--verbose] [--key-file KEY [--tag-len N]]\n"
               "  --sim: a simulated node in this process on a virtual 500 kbit/s bus; --log records every\n"
               "  frame (candump -L, which qshade-sim --candump replays); --isotp-kernel: the kernel's\n"
               "  CAN_ISOTP socket; --stmin 0..0x7F ms or 0xF1..0xF9 (100..900 us); defaults: --msg-bytes\n"
               "  4095, --timeout 1000, --retries 2\n"
               "  --key-file: the node is in authenticated mode (qshade-node --key-file): requests sealed with\n"
               "  this AES-128 key (32 hex digits; refused if others may read it or the group write it),\n"
               "  replies verified; the freshness starts at 1 and jumps above the node's floor when the node\n"
               "  says it is behind; --tag-len bytes of CMAC, 4..16 (default 8), as the node's\n");
}
static void usage_send(FILE *f)
{
    fprintf(f, "usage: qshade-can send   (--can IF | --sim) --node N SCRIPT.qss [--keep] [--no-present]\n"
               "                         [--stats] [--sim-out OUT.png|OUT.ppm] [link options]\n"
               "  the script (sim/script.h) as messages of at most --msg-bytes, opened with RESET\n"
               "  (executor defaults, as a local run; --keep: RESET 0, only the sequence) and FRAME, ended\n"
               "  with PRESENT (--no-present: not); prints ack latency (median, p99); --sim-out writes\n"
               "  the simulated node's frame; --stats asks the node for its counters at the end (frames\n"
               "  presented, triangles, messages applied including the last one, refused, transport\n"
               "  errors, replies dropped, render us: the last message before it, max, total)\n");
}
static void usage_upload(FILE *f)
{
    fprintf(f, "usage: qshade-can upload (--can IF | --sim) --node N MESH.qsm [--slot S] [link options]\n"
               "  a mesh blob (qshade-mesh --blob) into slot S (default 0): MESH_BEGIN, MESH_DATA chunks,\n"
               "  MESH_COMMIT; draws nothing (qshade-can draw uploads and draws)\n");
}
static void usage_draw(FILE *f)
{
    fprintf(f, "usage: qshade-can draw   (--can IF | --sim) --node N MESH.qsm [--slot S] [--no-upload]\n"
               "                         [--size WxH] [--format rgb888|rgb565|rgb565be|gray8] [--method M]\n"
               "                         [--frame K] [--spin DEG] [--tilt DEG] [--shininess N] [--stats]\n"
               "                         [--sim-out OUT.png|OUT.ppm] [link options]\n"
               "  uploads the blob to slot S (default 0) then draws one frame: VIEWPORT, FORMAT, CLEAR,\n"
               "  METHOD, LIGHT, VIEW, MATERIAL, COLOR, MESH_DRAW, PRESENT, with the camera, light,\n"
               "  material and transform of qshade-sim render --mesh MESH.qsm at its frame K:\n"
               "  mv = T(0, 0, -d) Rx(tilt) Ry(K spin); defaults 320x240 rgb888 gouraud-incr, frame 0,\n"
               "  spin 0.703125, tilt 20, shininess 32. The upload is always sent (the protocol cannot\n"
               "  ask a node what a slot holds, and a slot holding another blob would draw the wrong\n"
               "  mesh); --no-upload skips it when you know the slot holds this blob\n");
}
static void usage_dump(FILE *f)
{
    fprintf(f, "usage: qshade-can dump   --can IF [--node N] [--count N] [--fd] | --log FILE.log [--node N]\n"
               "                         [--key-file KEY --node N [--tag-len N]]\n"
               "  prints every frame (candump -L) and decodes the protocol: requests, records, replies;\n"
               "  --log reads a recorded log (candump -L or candump's plain output) instead of a bus;\n"
               "  --key-file verifies authenticated messages as node N would (a replay shows as STALE) and\n"
               "  replies against the last request; without it their records are shown unverified\n");
}
static void usage_keygen(FILE *f)
{
    fprintf(f, "usage: qshade-can keygen KEY\n"
               "  writes a new random AES-128 key (getrandom) to KEY, mode 0600; never replaces a file\n");
}
static void usage_send_all(FILE *f)
{
    usage_send(f), usage_link(f);
    qsim_cli_exit_help(f, "a refusal, timeout or transport failure (SCRIPT.qss:LINE: for a script record)");
}
static void usage_upload_all(FILE *f)
{
    usage_upload(f), usage_link(f);
    qsim_cli_exit_help(f, "bad blob, a refusal, timeout or transport failure");
}
static void usage_draw_all(FILE *f)
{
    usage_draw(f), usage_link(f);
    qsim_cli_exit_help(f, "bad blob, a refusal, timeout or transport failure");
}
static void usage_dump_all(FILE *f)
{
    usage_dump(f);
    qsim_cli_exit_help(f, "unreadable or malformed log (FILE.log:LINE: why), a CAN socket failure");
}
static void usage_keygen_all(FILE *f)
{
    usage_keygen(f);
    qsim_cli_exit_help(f, "KEY exists or cannot be written, no randomness");
}
static void usage(FILE *f)
{
    usage_send(f), usage_upload(f), usage_draw(f), usage_dump(f), usage_keygen(f), usage_link(f);
    fprintf(f, "  qshade-can COMMAND --help: that command's usage\n");
    qsim_cli_exit_help(f, "a refusal, timeout or transport failure, bad file");
}

static uint64_t mono_us(void) { return qsim_mono_us(); }
static uint64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

/* ---- options ------------------------------------------------------------------------------- */
typedef struct {
    const char *ifname, *log, *sim_out, *file, *key_file;
    long node, bs, stmin, msg_bytes, timeout_ms, retries, slot, count, tag_len;
    bool fd, brs, kernel, sim, keep, no_present, stats, verbose;
    /* draw */
    bool no_upload;
    int w, h;
    qs_format fmt;
    qs_method method;
    long frame, shininess;
    double spin_deg, tilt_deg;
} opts;

/* ---- transport ----------------------------------------------------------------------------- */
#define QCAP 4096u
#define SENT_COPIES 8u /* sealed copies whose replies are still recognised */
typedef struct {
    qs_can_frame q[QCAP];
    unsigned head, n;
} fqueue;

static bool fq_push(fqueue *q, const qs_can_frame *f)
{
    if (q->n == QCAP) return false;
    q->q[(q->head + q->n++) % QCAP] = *f;
    return true;
}
static bool fq_pop(fqueue *q, qs_can_frame *f)
{
    if (!q->n) return false;
    *f = q->q[q->head];
    q->head = (q->head + 1) % QCAP, q->n--;
    return true;
}

typedef struct {
    const opts *o;
    /* raw socket + library ISO-TP, or the simulated bus */
    qs_linux_can can;
    qs_hal_can hcan;      /* what the link sends through (logs, then the socket or the queue) */
    qs_hal_can under;     /* the socket's table */
    qs_isotp link;
    uint8_t rx[256];
    /* kernel CAN_ISOTP */
    qs_linux_isotp kis;
    /* --sim */
    qsim_can_node *node;
    fqueue to_node, to_client;
    uint64_t vnow;        /* the virtual clock of --sim, us */
    FILE *log;
    uint64_t frames_tx, frames_rx;
    uint64_t t_tx_start;  /* clock just before the latest frame went to the socket / bus */
    /* authenticated mode: the key, the last freshness used, the copies sent lately (a reply
     * may answer an earlier copy: it is checked against each) */
    bool authed;
    qs_cmac_key key;
    qs_auth_cfg acfg;
    uint64_t fresh, fresh_first;
    struct { uint64_t fresh; uint8_t *msg; size_t len; } sent[SENT_COPIES];
    unsigned sent_next;
    unsigned resyncs, unverified;
    qs_auth_cfg node_acfg; /* --sim: the simulated node's (same key and node) */
} client;

static uint64_t cl_now(client *c) { return c->o->sim ? c->vnow : mono_us(); }

static void log_frame(client *c, const qs_can_frame *f)
{
    if (!c->log) return;
    qsim_candump_rec r;
    memset(&r, 0, sizeof r);
    r.has_ts = true;
    r.t_us = c->o->sim ? 1700000000000000ull + c->vnow : wall_us();
    snprintf(r.ifname, sizeof r.ifname, "%s", c->o->sim ? "vcan0" : c->o->ifname);
    r.f = *f;
    char line[QSIM_CANDUMP_MAX_LINE];
    if (qsim_candump_format(&r, line, sizeof line) > 0) fprintf(c->log, "%s\n", line);
}

/* worst-case bit time of a frame at 500 kbit/s (docs/protocol.md section 4): the virtual bus */
static uint64_t frame_us(const qs_can_frame *f)
{
    unsigned n = f->len;
    return (8u * n + 47u + (34u + 8u * n - 1u) / 4u) * 2u;
}

static qs_err cl_send(void *ctx, const qs_can_frame *f)
{
    client *c = ctx;
    qs_err e;
    c->t_tx_start = cl_now(c);
    if (c->o->sim) {
        e = fq_push(&c->to_node, f) ? QS_OK : QS_ENOSPC;
        if (e == QS_OK) c->vnow += frame_us(f);
    } else {
        e = c->under.send(c->under.ctx, f);
    }
    if (e == QS_OK) {
        c->frames_tx++;
        log_frame(c, f);
    }
    return e;
}

static void node_tx(void *user, const qs_can_frame *f)
{
    client *c = user;
    if (fq_push(&c->to_client, f)) c->vnow += frame_us(f);
    log_frame(c, f);
}

static qs_err sim_store(void *user, uint64_t v) { (void)user, (void)v; return QS_OK; } /* --sim: RAM only */

/* authenticated mode: the key file, the sealed-copy buffers (cap bytes each) */
static int cl_auth(client *c, const opts *o, size_t cap, char *err, size_t errlen)
{
    uint8_t raw[QS_AES128_KEY_BYTES];
    if (qsim_key_load(o->key_file, raw, err, errlen) != 0) return -1;
    qs_err e = qs_cmac_key_init(&c->key, raw);
    qsim_wipe(raw, sizeof raw);
    if (e != QS_OK) { snprintf(err, errlen, "key: %s", qs_err_name(e)); return -1; }
    memset(&c->acfg, 0, sizeof c->acfg);
    c->acfg.key = &c->key, c->acfg.node_id = (uint8_t)o->node;
    c->acfg.tag_len = (uint8_t)(o->tag_len ? o->tag_len : QS_AUTH_TAG_DEFAULT);
    for (unsigned i = 0; i < SENT_COPIES; i++)
        if (!(c->sent[i].msg = malloc(cap))) { snprintf(err, errlen, "out of memory"); return -1; }
    c->node_acfg = c->acfg;
    c->node_acfg.reserve = QS_AUTH_RESERVE_DEFAULT, c->node_acfg.store = sim_store;
    c->authed = true;
    return 0;
}

static int cl_open(client *c, const opts *o, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    c->o = o;
    c->can.fd = -1, c->kis.fd = -1;
    char why[QS_LINUX_WHY_LEN];
    uint8_t node = (uint8_t)o->node;
    if (o->key_file && cl_auth(c, o, (size_t)o->msg_bytes + 64u, err, errlen) != 0) return -1;
    if (o->log && !(c->log = fopen(o->log, "w"))) {
        snprintf(err, errlen, "%s: cannot write", o->log);
        return -1;
    }
    if (o->kernel) {
        qs_linux_isotp_opts io;
        memset(&io, 0, sizeof io);
        io.fd = o->fd, io.brs = o->brs, io.bs = (uint8_t)o->bs, io.stmin = (uint8_t)o->stmin, io.wait_tx_done = true;
        if (qs_linux_isotp_open(&c->kis, o->ifname, QS_PROTO_ID_REQ(node), QS_PROTO_ID_RESP(node), &io, why) != QS_OK) {
            snprintf(err, errlen, "%s", why);
            return -1;
        }
        return 0;
    }
    if (o->sim) {
        c->node = calloc(1, sizeof *c->node);
        qsim_can_node_cfg nc;
        memset(&nc, 0, sizeof nc);
        nc.node_id = node, nc.fd = o->fd, nc.brs = o->brs;
        nc.tx = node_tx, nc.tx_user = c;
        if (c->authed) nc.auth = &c->node_acfg;
        if (!c->node || qsim_can_node_init(c->node, &nc, err, errlen) != 0) {
            if (!c->node) snprintf(err, errlen, "out of memory");
            free(c->node), c->node = NULL;
            return -1;
        }
        c->vnow = 1000000;
    } else {
        qs_linux_can_opts co;
        memset(&co, 0, sizeof co);
        co.fd = o->fd, co.errors = true, co.n_filters = 1;
        co.filter[0].id = QS_PROTO_ID_RESP(node), co.filter[0].mask = 0x7FF;
        if (qs_linux_can_open(&c->can, o->ifname, &co, &c->under, why) != QS_OK) {
            snprintf(err, errlen, "%s", why);
            return -1;
        }
    }
    c->hcan.ctx = c, c->hcan.send = cl_send, c->hcan.recv = NULL;
    qs_isotp_cfg ic;
    qs_proto_isotp_cfg(&ic, node, false);
    ic.fd = o->fd, ic.brs = o->fd && o->brs, ic.tx_dl = o->fd ? 64 : 8;
    ic.bs = (uint8_t)o->bs, ic.stmin = (uint8_t)o->stmin;
    qs_err e = qs_isotp_init(&c->link, &ic, &c->hcan, c->rx, sizeof c->rx);
    if (e != QS_OK) {
        snprintf(err, errlen, "ISO-TP link: %s", qs_err_name(e));
        return -1;
    }
    return 0;
}

static void cl_close(client *c)
{
    for (unsigned i = 0; i < SENT_COPIES; i++) free(c->sent[i].msg), c->sent[i].msg = NULL;
    qsim_wipe(&c->key, sizeof c->key);
    qs_linux_can_close(&c->can);
    qs_linux_isotp_close(&c->kis);
    if (c->node) qsim_can_node_free(c->node), free(c->node);
    if (c->log) fclose(c->log);
    c->node = NULL, c->log = NULL;
}

/* Send one message (msg NULL: send nothing, wait for a further reply) and wait for a reply
 * message. 0 with the reply in reply (*rlen bytes) and the latency (last request frame queued ->
 * reply complete) in *lat_us; -1 with err on a timeout or transport failure (retryable); -2 on
 * a fatal one (socket gone). */
static int cl_exchange(client *c, const uint8_t *msg, size_t len, uint8_t *reply, size_t *rlen, uint64_t *lat_us,
                       char *err, size_t errlen)
{
    const opts *o = c->o;
    *rlen = 0;
    if (o->kernel) {
        uint8_t reason = 0;
        uint64_t t_w = mono_us();
        if (msg && qs_linux_isotp_send(&c->kis, msg, len, &reason) != QS_OK) {
            snprintf(err, errlen, "CAN_ISOTP send failed: %s", qs_isotp_reason_name((qs_isotp_reason)reason));
            return -1;
        }
        uint64_t t_sent = t_w; /* the kernel hides its last frame: from the write on */
        uint64_t end = mono_us() + (uint64_t)o->timeout_ms * 1000u;
        for (;;) {
            uint64_t t = mono_us();
            if (t >= end || stop) { snprintf(err, errlen, "no reply within %ld ms", o->timeout_ms); return -1; }
            size_t n = 0;
            qs_err e = qs_linux_isotp_recv(&c->kis, reply, QS_CFG_PROTO_REPLY_MAX, &n, (int)((end - t + 999) / 1000), &reason);
            if (e == QS_EPROTO) { snprintf(err, errlen, "reply: %s", qs_isotp_reason_name((qs_isotp_reason)reason)); return -1; }
            if (e != QS_OK) { snprintf(err, errlen, "CAN_ISOTP read failed"); return -2; }
            if (n) {
                *lat_us = mono_us() - t_sent;
                *rlen = n;
                return 0;
            }
        }
    }
    if (msg) {
        qs_isotp_reset(&c->link);
        qs_err e = qs_isotp_send(&c->link, msg, len);
        if (e != QS_OK) { snprintf(err, errlen, "ISO-TP send: %s", qs_err_name(e)); return -2; }
    }
    uint64_t start = cl_now(c), t_sent = start, end = start + (uint64_t)o->timeout_ms * 1000u;
    bool sent = !msg;
    for (;;) {
        uint64_t t = cl_now(c);
        qs_isotp_ev ev = qs_isotp_poll(&c->link, t);
        /* frames in */
        if (o->sim) {
            qs_can_frame f;
            bool any = false;
            while (fq_pop(&c->to_node, &f)) {
                any = true;
                c->node->now_us = c->vnow;
                qs_node_on_frame(&c->node->node, &f, c->vnow);
            }
            c->node->now_us = c->vnow;
            qs_node_poll(&c->node->node, c->vnow);
            while (!(ev.flags & (QS_ISOTP_EV_RX_DONE)) && fq_pop(&c->to_client, &f)) {
                any = true;
                c->frames_rx++;
                qs_isotp_ev e2 = qs_isotp_on_frame(&c->link, &f, c->vnow);
                ev.flags |= e2.flags;
                if (e2.flags & QS_ISOTP_EV_RX_DONE) ev.rx_len = e2.rx_len;
                if (e2.flags & QS_ISOTP_EV_TX_ABORT) ev.tx_abort = e2.tx_abort;
                if (e2.flags & QS_ISOTP_EV_RX_ABORT) ev.rx_abort = e2.rx_abort;
            }
            if (!any && !(ev.flags & (QS_ISOTP_EV_RX_DONE | QS_ISOTP_EV_TX_DONE))) {
                /* idle bus: jump the virtual clock to the next timer of either side */
                uint64_t d1 = qs_isotp_deadline(&c->link), d2 = qs_node_deadline(&c->node->node);
                uint64_t d = d1 < d2 ? d1 : d2;
                if (d == UINT64_MAX || d > end) d = end;
                c->vnow = d > c->vnow ? d : c->vnow + 1;
            }
        } else {
            uint64_t dl = qs_isotp_deadline(&c->link);
            uint64_t wait = dl <= t ? 0 : dl == UINT64_MAX ? 100000u : dl - t;
            if (wait > 100000u) wait = 100000u;
            struct timespec to = {(time_t)(wait / 1000000u), (long)(wait % 1000000u) * 1000L};
            struct pollfd p = {c->can.fd, POLLIN, 0};
            if (wait) (void)ppoll(&p, 1, &to, NULL);
            for (int k = 0; k < 256; k++) {
                qs_can_frame f;
                bool got = false;
                qs_err re = c->under.recv(c->under.ctx, &f, &got);
                if (got && (f.flags & QS_CAN_FLAG_ERR)) {
                    char txt[128];
                    fprintf(stderr, "qshade-can: %s: %s\n", o->ifname, qs_linux_can_err_text(&f, txt, sizeof txt));
                    continue;
                }
                if (re != QS_OK) { snprintf(err, errlen, "%s: CAN read failed", o->ifname); return -2; }
                if (!got) break;
                c->frames_rx++;
                log_frame(c, &f);
                qs_isotp_ev e2 = qs_isotp_on_frame(&c->link, &f, mono_us());
                ev.flags |= e2.flags;
                if (e2.flags & QS_ISOTP_EV_RX_DONE) ev.rx_len = e2.rx_len;
                if (e2.flags & QS_ISOTP_EV_TX_ABORT) ev.tx_abort = e2.tx_abort;
                if (e2.flags & QS_ISOTP_EV_RX_ABORT) ev.rx_abort = e2.rx_abort;
                if (e2.flags & QS_ISOTP_EV_RX_DONE) break;
            }
        }
        if ((ev.flags & QS_ISOTP_EV_TX_DONE) && !sent) sent = true, t_sent = c->t_tx_start; /* the last frame's send */
        if (ev.flags & QS_ISOTP_EV_TX_ABORT) {
            snprintf(err, errlen, "request not sent: %s", qs_isotp_reason_name((qs_isotp_reason)ev.tx_abort));
            return -1;
        }
        if (ev.flags & QS_ISOTP_EV_RX_DONE) {
            if (!sent) sent = true, t_sent = cl_now(c); /* a reply before our last frame: an error reply */
            *lat_us = cl_now(c) - t_sent;
            *rlen = ev.rx_len;
            memcpy(reply, c->rx, ev.rx_len);
            return 0;
        }
        if (cl_now(c) >= end || stop) {
            snprintf(err, errlen, stop ? "interrupted" : "no reply within %ld ms%s", o->timeout_ms,
                     sent ? "" : " (request not sent completely: no FC?)");
            return -1;
        }
    }
}

/* ---- messages ------------------------------------------------------------------------------ */
typedef struct {
    uint8_t *buf;
    size_t len;
    uint8_t first_seq;
    unsigned n_records;
    long *rec_src;        /* per record: script command index, -1 RESET, -2 PRESENT, -3 STATS, -4 mesh, -5 FRAME */
} message;

typedef struct {
    message *m;
    size_t n, cap;
} msg_list;

static message *ml_new(msg_list *l, size_t bytes)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 16;
        message *p = realloc(l->m, nc * sizeof *p);
        if (!p) return NULL;
        l->m = p, l->cap = nc;
    }
    message *m = &l->m[l->n++];
    memset(m, 0, sizeof *m);
    m->buf = malloc(bytes);
    m->rec_src = malloc(bytes / 3 * sizeof *m->rec_src + sizeof *m->rec_src);
    return m->buf && m->rec_src ? m : NULL;
}
static void ml_free(msg_list *l)
{
    for (size_t i = 0; i < l->n; i++) free(l->m[i].buf), free(l->m[i].rec_src);
    free(l->m);
    memset(l, 0, sizeof *l);
}

typedef struct {
    msg_list *l;
    qs_proto_writer w;
    message *cur;
    size_t cap;
    uint8_t seq;
    size_t frame_msg; /* the message (1-based) holding the frame's FRAME record, 0: none yet */
} packer;

static int pk_finish(packer *p)
{
    if (!p->cur) return 0;
    p->cur->len = qs_proto_writer_finish(&p->w);
    p->cur->n_records = p->w.n_records;
    p->seq = (uint8_t)(p->cur->first_seq + p->cur->n_records);
    p->cur = NULL;
    return 0;
}
static int pk_begin(packer *p)
{
    p->cur = ml_new(p->l, p->cap);
    if (!p->cur) return -1;
    p->cur->first_seq = p->seq;
    (void)qs_proto_writer_init(&p->w, p->cur->buf, p->cap, p->seq);
    return 0;
}

typedef enum { REC_CMD, REC_RESET, REC_PRESENT, REC_STATS, REC_BEGIN, REC_DATA, REC_COMMIT, REC_FRAME, REC_DRAW } rec_kind;
typedef struct {
    rec_kind k;
    const qs_cmd *cmd;
    const qs_proto_draw *draw;
    uint8_t u8;
    uint32_t a, b;
    const uint8_t *data;
    size_t n;
} rec_arg;

static qs_err put_one(qs_proto_writer *w, const rec_arg *r)
{
    switch (r->k) {
    case REC_CMD: return qs_proto_put_cmd(w, r->cmd);
    case REC_RESET: return qs_proto_put_reset(w, r->u8);
    case REC_PRESENT: return qs_proto_put_present(w, (uint16_t)r->b, (uint16_t)r->a);
    case REC_FRAME: return qs_proto_put_frame(w, (uint16_t)r->b);
    case REC_STATS: return qs_proto_put_stats(w, r->u8);
    case REC_BEGIN: return qs_proto_put_mesh_begin(w, r->u8, r->a, r->b);
    case REC_DATA: return qs_proto_put_mesh_data(w, r->u8, r->a, r->data, r->n);
    case REC_DRAW: return qs_proto_put_mesh_draw(w, r->draw);
    default: return qs_proto_put_mesh_commit(w, r->u8);
    }
}

/* append a record; a full message is closed and a new one opened. src: what it came from. */
static int pk_put(packer *p, const rec_arg *r, long src, char *err, size_t errlen)
{
    if (!p->cur && pk_begin(p) != 0) { snprintf(err, errlen, "out of memory"); return -1; }
    rec_arg q = *r;
    /* PRESENT counts the frame's messages: FRAME's to this one */
    if (q.k == REC_PRESENT) q.a = (uint32_t)(p->l->n - (p->frame_msg ? p->frame_msg - 1u : 0u));
    qs_err e = put_one(&p->w, &q);
    if (e == QS_ENOSPC && p->w.n_records) {
        pk_finish(p);
        if (pk_begin(p) != 0) { snprintf(err, errlen, "out of memory"); return -1; }
        if (q.k == REC_PRESENT) q.a = (uint32_t)(p->l->n - (p->frame_msg ? p->frame_msg - 1u : 0u));
        e = put_one(&p->w, &q);
    }
    if (e == QS_OK && q.k == REC_FRAME) p->frame_msg = p->l->n;
    if (e != QS_OK) {
        snprintf(err, errlen, "%s", e == QS_ENOSPC ? "record larger than --msg-bytes" : qs_err_name(e));
        return -1;
    }
    p->cur->rec_src[p->w.n_records - 1] = src;
    return 0;
}

/* ---- the exchange loop --------------------------------------------------------------------- */
typedef struct {
    uint64_t *lat;
    size_t n_lat;
    uint64_t bytes;
    qs_proto_stats node_stats;
    bool have_stats;
    qs_proto_auth_stats auth_stats;
    bool have_auth_stats;
    unsigned msg_resends, frame_resends; /* messages sent again (no or a bad reply), frames sent again */
} run_result;

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

typedef const char *(*src_name_fn)(void *user, long src, char *buf, size_t cap);

/* authenticated: seal the plain message m (its records) with the next freshness into the next
 * copy buffer; *wire, *wlen: what goes on the bus */
static int seal_copy(client *c, const message *m, const uint8_t **wire, size_t *wlen)
{
    if (!c->authed) {
        *wire = m->buf, *wlen = m->len;
        return 0;
    }
    if (c->fresh + 1u >= QS_AUTH_FRESH_LIMIT) return -1;
    c->fresh++;
    if (!c->fresh_first) c->fresh_first = c->fresh;
    unsigned k = c->sent_next++ % SENT_COPIES;
    size_t n;
    if (qs_auth_seal(&c->acfg, QS_AUTH_REQUEST, c->fresh, c->sent[k].msg, (size_t)c->o->msg_bytes + 64u, m->buf + 1,
                     m->len - 1u - QS_PROTO_CRC_BYTES, &n) != QS_OK)
        return -1;
    c->sent[k].fresh = c->fresh, c->sent[k].len = n;
    *wire = c->sent[k].msg, *wlen = n;
    return 0;
}

typedef enum { RP_OURS, RP_REFUSAL, RP_UNVERIFIED } reply_kind;

/* authenticated: find the copy reply answers (newest first); a reply is rewritten in place as
 * the plain message of its records, so what follows is the same in both modes. A refusal of the
 * newest copy: *reason and *floor (RP_REFUSAL); of an older copy: RP_UNVERIFIED (stale news). */
static reply_kind open_reply(client *c, uint8_t *reply, size_t *rl, uint8_t *reason, uint64_t *floor)
{
    for (unsigned i = 0; i < SENT_COPIES && i < c->sent_next; i++) {
        unsigned k = (c->sent_next - 1u - i) % SENT_COPIES;
        const uint8_t *rec;
        size_t n;
        bool refusal = false;
        if (qs_auth_check_reply(&c->acfg, c->sent[k].fresh, reply, *rl, &rec, &n, NULL) != QS_OK) {
            if (qs_auth_check_refusal(&c->acfg, c->sent[k].msg, c->sent[k].len, reply, *rl, &rec, &n, NULL) != QS_OK)
                continue;
            refusal = true;
        }
        if (refusal) {
            if (i != 0) return RP_UNVERIFIED;
            qs_proto_reader rd;
            (void)qs_proto_reader_records(&rd, rec, n);
            qs_proto_rec pr;
            bool got;
            *reason = QS_PROTO_R_NONE, *floor = 0;
            while (qs_proto_read(&rd, &pr, &got) == QS_OK && got) {
                qs_proto_reply y;
                if (qs_proto_decode_reply(&pr, &y) != QS_OK) continue;
                if (y.type == QS_PROTO_FLOOR) *floor = y.u.floor;
                if (y.type == QS_PROTO_ERROR) *reason = y.u.error.reason;
            }
            return RP_REFUSAL;
        }
        memmove(reply + 1, rec, n);
        reply[0] = QS_PROTO_VERSION;
        uint32_t crc = qs_crc32(reply, n + 1u);
        for (int b = 0; b < 4; b++) reply[n + 1u + (size_t)b] = (uint8_t)(crc >> (8 * b));
        *rl = n + 5u;
        return RP_OURS;
    }
    return RP_UNVERIFIED;
}

/* Send every message in order; each must be acknowledged. A lost ack shows as SEQ_DUP with
 * next_seq = the end of this message on the resend: taken as acknowledged. */
static int run_messages(client *c, const msg_list *l, src_name_fn name, void *user, run_result *res, bool frame)
{
    const opts *o = c->o;
    int frame_tries = 0;
    res->lat = calloc(l->n + 1, sizeof *res->lat);
    if (!res->lat) { fprintf(stderr, "qshade-can: out of memory\n"); return 1; }
    for (size_t i = 0; i < l->n && !stop; i++) {
        const message *m = &l->m[i];
        bool again = false; /* the frame was refused: all of it again, from its first message */
        uint8_t end_seq = (uint8_t)(m->first_seq + m->n_records);
        int tries = 0;
        bool listen = false; /* the last reply was about an earlier message: wait for ours */
        int stale = 0;       /* such replies to this message (bounded: one per earlier copy) */
        int unverified = 0;  /* authenticated: replies to this message that did not verify */
        for (;;) {
            uint8_t reply[QS_CFG_PROTO_REPLY_MAX];
            size_t rl = 0;
            uint64_t lat = 0;
            char err[256] = "";
            const uint8_t *wire = NULL;
            size_t wlen = 0;
            if (!listen && seal_copy(c, m, &wire, &wlen) != 0) {
                fprintf(stderr, "qshade-can: message %zu: the freshness is exhausted: the node needs a new key\n", i + 1);
                return 1;
            }
            int x = cl_exchange(c, wire, wlen, reply, &rl, &lat, err, sizeof err);
            listen = false;
            if (x == -2 || (x == -1 && tries >= o->retries)) {
                if (unverified)
                    fprintf(stderr, "qshade-can: message %zu of %zu: %d replies came, none verifies (another key, node "
                                    "or --tag-len than the node's?); then %s\n", i + 1, l->n, unverified, err);
                else
                    fprintf(stderr, "qshade-can: message %zu of %zu: %s\n", i + 1, l->n, err);
                return 1;
            }
            if (x == -1) {
                if (o->verbose) fprintf(stderr, "qshade-can: message %zu: %s, sending it again\n", i + 1, err);
                tries++, res->msg_resends++;
                continue;
            }
            res->bytes += c->authed ? c->sent[(c->sent_next - 1u) % SENT_COPIES].len : m->len;
            if (!c->authed && rl >= 1 && reply[0] == QS_AUTH_VERSION_BYTE) {
                fprintf(stderr, "qshade-can: message %zu: the node is in authenticated mode: give --key-file\n", i + 1);
                return 1;
            }
            if (c->authed && rl >= 1 && reply[0] == QS_PROTO_VERSION) {
                qs_proto_reader prd;
                qs_proto_rec pr;
                bool got = false;
                qs_proto_reply y;
                if (qs_proto_reader_init(&prd, reply, rl, NULL) == QS_OK && qs_proto_read(&prd, &pr, &got) == QS_OK &&
                    got && qs_proto_decode_reply(&pr, &y) == QS_OK && y.type == QS_PROTO_ERROR &&
                    y.u.error.reason == QS_PROTO_R_VERSION) {
                    fprintf(stderr, "qshade-can: message %zu: the node is not in authenticated mode (it refused the "
                                    "version byte 0x82): drop --key-file, or start the node with one\n", i + 1);
                    return 1;
                }
            }
            if (c->authed) {
                uint8_t why_r = 0;
                uint64_t floor = 0;
                reply_kind rk = open_reply(c, reply, &rl, &why_r, &floor);
                if (rk == RP_UNVERIFIED) { /* not for us, forged, or about an older copy */
                    c->unverified++, unverified++;
                    if (stale++ < 8) {
                        if (o->verbose) fprintf(stderr, "qshade-can: message %zu: a reply that is not for this copy, ignored\n", i + 1);
                        listen = true;
                        continue;
                    }
                    if (tries++ >= o->retries) {
                        fprintf(stderr, "qshade-can: message %zu: %d replies came, none verifies (another key, node or "
                                        "--tag-len than the node's?)\n", i + 1, unverified);
                        return 1;
                    }
                    res->msg_resends++;
                    continue;
                }
                if (rk == RP_REFUSAL) {
                    if ((why_r == QS_PROTO_R_STALE || why_r == QS_PROTO_R_AUTH) && c->resyncs < 3u * l->n + 3u) {
                        /* behind the node's floor (it restarted, or another sender used the key),
                         * or more than 2^32 ahead of it: continue just above it, the same message
                         * again with a fresh value (the refusal verified: it is the node's word) */
                        if (o->verbose)
                            fprintf(stderr, "qshade-can: message %zu: refused as %s; the node's floor is %llu: "
                                            "continuing above it\n", i + 1, qs_proto_reason_name(why_r), (unsigned long long)floor);
                        c->fresh = floor;
                        c->resyncs++;
                        continue;
                    }
                    if (why_r == QS_PROTO_R_CRC || why_r == QS_PROTO_R_VERSION) { /* noise on the way */
                        if (tries++ >= o->retries) {
                            fprintf(stderr, "qshade-can: message %zu: refused by the node: %s\n", i + 1, qs_proto_reason_name(why_r));
                            return 1;
                        }
                        res->msg_resends++;
                        continue;
                    }
                    fprintf(stderr, "qshade-can: message %zu: the node refused it: %s%s\n", i + 1, qs_proto_reason_name(why_r),
                            why_r == QS_PROTO_R_AUTH ? " (another key, node or --tag-len than the node's?)"
                            : why_r == QS_PROTO_R_FRESH_EXHAUSTED ? " (the node needs a new key)"
                            : why_r == QS_PROTO_R_FRESH_STORE ? " (the node could not store its freshness floor)" : "");
                    return 1;
                }
            }
            if (o->verbose) {
                printf("message %zu: %zu bytes, %u records, reply after %llu us\n", i + 1, m->len, m->n_records,
                       (unsigned long long)lat);
                qsim_proto_print(stdout, "  ", reply, rl, true);
            }
            qs_proto_reader rd;
            uint8_t why = 0;
            if (qs_proto_reader_init(&rd, reply, rl, &why) != QS_OK) {
                if (tries++ < o->retries) {
                    res->msg_resends++;
                    continue;
                }
                fprintf(stderr, "qshade-can: message %zu: malformed reply (%s)\n", i + 1, qs_proto_reason_name(why));
                return 1;
            }
            bool acked = false, transport = false, ours = false;
            int fatal = 0;
            for (;;) {
                qs_proto_rec rec;
                bool got = false;
                if (qs_proto_read(&rd, &rec, &got) != QS_OK || !got) break;
                qs_proto_reply r;
                if (qs_proto_decode_reply(&rec, &r) != QS_OK) continue;
                /* A duplicated or delayed request brings a reply about an earlier message: an ACK
                 * of other records, or an ERROR naming a record outside this message. */
                if (r.type == QS_PROTO_ERROR && r.u.error.index != QS_PROTO_INDEX_NONE &&
                    (uint8_t)(r.u.error.seq - m->first_seq) >= m->n_records)
                    continue;
                if (r.type == QS_PROTO_ACK) {
                    if (r.u.ack.first_seq == m->first_seq && r.u.ack.n_records == m->n_records) acked = true;
                    continue;
                }
                ours = true;
                if (r.type == QS_PROTO_STATS_REPLY) {
                    res->node_stats = r.u.stats, res->have_stats = true;
                } else if (r.type == QS_PROTO_AUTH_STATS) {
                    res->auth_stats = r.u.auth, res->have_auth_stats = true;
                } else if (r.type == QS_PROTO_ERROR) {
                    if (r.u.error.reason == QS_PROTO_R_SEQ_DUP && r.u.error.next_seq == end_seq) {
                        acked = true; /* applied before; the first ack was lost */
                    } else if (r.u.error.reason >= QS_PROTO_R_TRANSPORT || r.u.error.index == QS_PROTO_INDEX_NONE) {
                        transport = true;
                        if (o->verbose) fprintf(stderr, "qshade-can: node reports %s\n", qs_proto_reason_name(r.u.error.reason));
                    } else if (frame && (r.u.error.reason == QS_PROTO_R_NO_FRAME || r.u.error.reason == QS_PROTO_R_FRAME_ID ||
                                         r.u.error.reason == QS_PROTO_R_FRAME_COUNT || r.u.error.reason == QS_PROTO_R_SEQ_GAP)) {
                        if (frame_tries >= o->retries) {
                            fprintf(stderr, "qshade-can: message %zu: the node refused the frame (%s), %d times\n", i + 1,
                                    qs_proto_reason_name(r.u.error.reason), frame_tries + 1);
                            return 1;
                        }
                        fprintf(stderr, "qshade-can: message %zu: the node refused the frame (%s): sending it again\n", i + 1,
                                qs_proto_reason_name(r.u.error.reason));
                        again = true;
                    } else if (r.u.error.reason == QS_PROTO_R_PRESENT_IO) {
                        fprintf(stderr, "qshade-can: the node's panel failed at PRESENT (%s); the message was applied\n",
                                qs_err_name((qs_err)r.u.error.err));
                        fatal = 1;
                    } else {
                        char nb[600];
                        long src = r.u.error.index < m->n_records ? m->rec_src[r.u.error.index] : -99;
                        fprintf(stderr, "%s: %s refused by the node: %s (%s)\n", name(user, src, nb, sizeof nb),
                                r.u.error.type ? qs_proto_type_name(r.u.error.type) : "message",
                                qs_proto_reason_name(r.u.error.reason), qs_err_name((qs_err)r.u.error.err));
                        return 1;
                    }
                }
            }
            if (again) break;
            if (!acked && !ours && stale++ < 8) { /* nothing about this message: its reply may still come */
                if (o->verbose) fprintf(stderr, "qshade-can: message %zu: a reply to an earlier message, waiting\n", i + 1);
                listen = true;
                continue;
            }
            if (acked) {
                res->lat[res->n_lat++] = lat;
                if (fatal) return 1;
                break;
            }
            if (tries++ >= o->retries) {
                fprintf(stderr, "qshade-can: message %zu: no ACK in the reply%s\n", i + 1, transport ? " (transport error at the node)" : "");
                return 1;
            }
            res->msg_resends++;
        }
        if (again) {
            frame_tries++, res->frame_resends++;
            res->n_lat = 0;
            i = (size_t)-1; /* ++: the first message, whose RESET resynchronises the sequence */
        }
    }
    return stop ? 1 : 0;
}

static void print_summary(const client *c, const msg_list *l, run_result *res, uint64_t t0, uint32_t tris)
{
    double secs = (double)((c->o->sim ? c->vnow : mono_us()) - t0) * 1e-6;
    printf("qshade-can: %zu messages, %llu bytes, %llu frames out, %llu in, all acknowledged in %.3f s%s",
           l->n, (unsigned long long)res->bytes, (unsigned long long)c->frames_tx, (unsigned long long)c->frames_rx,
           secs, c->o->sim ? " (virtual bus, 500 kbit/s worst case)" : "");
    if (tris && secs > 0) printf(", %.0f tri/s", tris / secs);
    if (res->msg_resends || res->frame_resends)
        printf("; sent again: %u messages (no or a bad reply), %u frames (refused)", res->msg_resends, res->frame_resends);
    printf("\n");
    if (res->n_lat) {
        qsort(res->lat, res->n_lat, sizeof *res->lat, cmp_u64);
        size_t p99 = (res->n_lat * 99 + 99) / 100;
        if (p99 >= res->n_lat) p99 = res->n_lat - 1;
        printf("qshade-can: ack latency%s median %llu us, p99 %llu us, max %llu us over %zu\n",
               c->o->sim ? " (virtual bus, last request frame -> reply)"
               : c->o->kernel ? " (kernel ISO-TP: write of the message -> reply)" : " (last request frame sent -> reply read)",
               (unsigned long long)res->lat[res->n_lat / 2], (unsigned long long)res->lat[p99],
               (unsigned long long)res->lat[res->n_lat - 1], res->n_lat);
    }
    if (res->have_stats) {
        /* The node reads its counters for STATS while it applies the message carrying it and
         * counts that message as applied only after it: here, after the message's ACK, it is
         * applied, so it is counted (frames and triangles already include its records). */
        const qs_proto_stats *s = &res->node_stats;
        printf("qshade-can: node stats: frames %u, triangles %u, applied %u, refused %u, transport errors %u, "
               "replies dropped %u, render us last %u max %u total %u\n",
               (unsigned)s->frames, (unsigned)s->tris, (unsigned)s->msgs_ok + 1u, (unsigned)s->msgs_bad,
               (unsigned)s->transport_errors, (unsigned)s->replies_dropped, (unsigned)s->render_us_last,
               (unsigned)s->render_us_max, (unsigned)s->render_us_total);
    }
    if (res->have_auth_stats) { /* counted before the STATS message itself was accepted: + 1 */
        const qs_proto_auth_stats *a = &res->auth_stats;
        printf("qshade-can: node auth stats: accepted %u, forged %u, stale %u, malformed or plain %u, noise %u, "
               "exhausted %u, store failures %u\n",
               (unsigned)a->accepted + 1u, (unsigned)a->forged, (unsigned)a->stale, (unsigned)a->malformed,
               (unsigned)a->crc, (unsigned)a->exhausted, (unsigned)a->store_failed);
    }
    if (c->authed)
        printf("qshade-can: authenticated: %u-byte tags, freshness %llu..%llu, %u resynchronisations, %u replies "
               "that did not verify (ignored)\n",
               (unsigned)c->acfg.tag_len, (unsigned long long)c->fresh_first, (unsigned long long)c->fresh,
               c->resyncs, c->unverified);
}

static int sim_out(client *c)
{
    if (!c->o->sim || !c->o->sim_out) return 0;
    char err[256];
    if (qsim_image_write_fb(c->o->sim_out, &c->node->ex.fb, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-can: %s\n", err);
        return 1;
    }
    return 0;
}

/* ---- send ---------------------------------------------------------------------------------- */
/* The plain message size that stays within --msg-bytes once sealed (fresh_lo and tag added). */
static size_t plain_cap(const opts *o)
{
    size_t tag = o->key_file ? (size_t)(o->tag_len ? o->tag_len : QS_AUTH_TAG_DEFAULT) : 0u;
    return (size_t)o->msg_bytes - (o->key_file ? QS_AUTH_OVERHEAD(tag) : 0u);
}

static const char *script_src(void *user, long src, char *buf, size_t cap)
{
    const qsim_script *s = user;
    if (src >= 0 && (size_t)src < s->n) snprintf(buf, cap, "%s:%zu", s->filename, s->lines[src]);
    else snprintf(buf, cap, "%s: (%s record)", s->filename, src == -1 ? "RESET" : src == -2 ? "PRESENT" : src == -3 ? "STATS" : src == -5 ? "FRAME" : "added");
    return buf;
}

/* Open the client, send the messages of l in order (run_messages; frame: a refused frame is sent
 * again from its first message), print the summary and then what (when not NULL) and write the
 * simulated node's frame (--sim-out). 0 when every message was acknowledged. */
static int send_list(const opts *o, const msg_list *l, src_name_fn name, void *user, bool frame, uint32_t tris,
                     const char *what)
{
    char err[600];
    client c;
    if (cl_open(&c, o, err, sizeof err) != 0) {
        fprintf(stderr, "qshade-can: %s\n", err);
        cl_close(&c);
        return 1;
    }
    uint64_t t0 = cl_now(&c);
    run_result res;
    memset(&res, 0, sizeof res);
    int rc = run_messages(&c, l, name, user, &res, frame);
    if (rc == 0) {
        print_summary(&c, l, &res, t0, tris);
        if (what) printf("qshade-can: %s\n", what);
        rc = sim_out(&c);
    }
    free(res.lat);
    cl_close(&c);
    return rc;
}

static int cmd_send(const opts *o)
{
    char err[600];
    qsim_script s;
    memset(&s, 0, sizeof s);
    if (qsim_script_load(o->file, &s, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    msg_list l;
    memset(&l, 0, sizeof l);
    packer p;
    memset(&p, 0, sizeof p);
    p.l = &l, p.cap = plain_cap(o);
    int rc = 1;
    uint32_t tris = 0;
    rec_arg r;
    memset(&r, 0, sizeof r);
    r.k = REC_RESET, r.u8 = (uint8_t)(o->keep ? 0u : QS_PROTO_RESET_EXEC);
    if (pk_put(&p, &r, -1, err, sizeof err) != 0) goto bad;
    /* the frame: opened in the first message, after the RESET that also resynchronises the
     * sequence, so a refused frame can be sent again from its first message */
    const uint16_t frame_id = (uint16_t)(qs_crc32((const uint8_t *)o->file, strlen(o->file)) ^ (uint32_t)s.n); /* deterministic */
    r.k = REC_FRAME, r.b = frame_id;
    if (pk_put(&p, &r, -5, err, sizeof err) != 0) goto bad;
    for (size_t i = 0; i < s.n; i++) {
        r.k = REC_CMD, r.cmd = &s.cmds[i];
        if (s.cmds[i].type == QS_CMD_TRI || s.cmds[i].type == QS_CMD_PTRI) tris++;
        if (pk_put(&p, &r, (long)i, err, sizeof err) != 0) {
            fprintf(stderr, "%s:%zu: %s: cannot be sent: %s\n", s.filename, s.lines[i], qsim_cmd_name(s.cmds[i].type), err);
            goto out;
        }
    }
    if (!o->no_present) {
        r.k = REC_PRESENT, r.b = frame_id;
        if (pk_put(&p, &r, -2, err, sizeof err) != 0) goto bad;
    }
    if (o->stats) {
        r.k = REC_STATS, r.u8 = 0;
        if (pk_put(&p, &r, -3, err, sizeof err) != 0) goto bad;
    }
    pk_finish(&p);
    rc = send_list(o, &l, script_src, &s, true, tris, NULL);
    goto out;
bad:
    fprintf(stderr, "qshade-can: %s\n", err);
out:
    ml_free(&l);
    qsim_script_free(&s);
    return rc;
}

/* ---- upload ------------------------------------------------------------------------------- */
static const char *blob_src(void *user, long src, char *buf, size_t cap)
{
    snprintf(buf, cap, "%s", (const char *)user);
    (void)src;
    return buf;
}

/* The blob file whole (at most 64 MiB) into *blob (malloc'ed), checked by qs_mesh_from_blob
 * into *m (pointing into *blob). 0, or 1 after a message. */
static int read_blob(const char *path, uint8_t **blob_out, size_t *n_out, qs_mesh *m)
{
    FILE *f = fopen(path, "rb");
    if (!f) { fprintf(stderr, "qshade-can: %s: cannot open\n", path); return 1; }
    size_t cap = 1u << 20, n = 0;
    uint8_t *blob = malloc(cap);
    while (blob) {
        size_t k = fread(blob + n, 1, cap - n, f);
        n += k;
        if (n < cap) break;
        uint8_t *nb = cap < (64u << 20) ? realloc(blob, cap * 2) : NULL;
        if (!nb) { free(blob); blob = NULL; break; }
        blob = nb, cap *= 2;
    }
    fclose(f);
    if (!blob) { fprintf(stderr, "qshade-can: %s: too large or out of memory\n", path); return 1; }
    qs_err me = qs_mesh_from_blob(m, blob, n);
    if (me != QS_OK) {
        fprintf(stderr, "qshade-can: %s: not a mesh blob (%s)\n", path, qs_err_name(me));
        free(blob);
        return 1;
    }
    *blob_out = blob, *n_out = n;
    return 0;
}

/* MESH_BEGIN, the MESH_DATA chunks, and MESH_COMMIT in a later message than the data. A chunk
 * is QS_PROTO_DATA_MAX bytes, or less where a message of --msg-bytes cannot hold that many
 * (44 bytes: 31 per chunk). */
static int pack_upload(packer *p, uint8_t slot, const uint8_t *blob, size_t n, char *err, size_t errlen)
{
    /* a message holding one chunk: version byte, record header, slot and offset, CRC */
    const size_t around = 1u + QS_PROTO_REC_HDR + 5u + QS_PROTO_CRC_BYTES;
    const size_t chunk = p->cap - around < QS_PROTO_DATA_MAX ? p->cap - around : QS_PROTO_DATA_MAX;
    rec_arg r;
    memset(&r, 0, sizeof r);
    r.k = REC_BEGIN, r.u8 = slot, r.a = (uint32_t)n, r.b = qs_crc32(blob, n);
    if (pk_put(p, &r, -4, err, errlen) != 0) return -1;
    for (size_t off = 0; off < n; off += chunk) {
        r.k = REC_DATA, r.a = (uint32_t)off, r.data = blob + off, r.n = n - off < chunk ? n - off : chunk;
        if (pk_put(p, &r, -4, err, errlen) != 0) return -1;
    }
    pk_finish(p); /* COMMIT must come in a later message than the data */
    r.k = REC_COMMIT;
    return pk_put(p, &r, -4, err, errlen);
}

static int cmd_upload(const opts *o)
{
    char err[600];
    uint8_t *blob;
    size_t n;
    qs_mesh m;
    if (read_blob(o->file, &blob, &n, &m) != 0) return 1;
    msg_list l;
    memset(&l, 0, sizeof l);
    packer p;
    memset(&p, 0, sizeof p);
    p.l = &l, p.cap = plain_cap(o);
    int rc = 1;
    rec_arg r;
    memset(&r, 0, sizeof r);
    r.k = REC_RESET, r.u8 = 0; /* sequence only: the node's state stays */
    if (pk_put(&p, &r, -1, err, sizeof err) != 0 || pack_upload(&p, (uint8_t)o->slot, blob, n, err, sizeof err) != 0)
        goto done;
    pk_finish(&p);
    char what[1400];
    snprintf(what, sizeof what, "%s: %zu bytes (%u vertices, %u triangles) in slot %ld, committed", o->file, n,
             (unsigned)m.n_vert, (unsigned)m.n_tri, o->slot);
    rc = send_list(o, &l, blob_src, (void *)o->file, false, 0, what);
    goto out;
done:
    fprintf(stderr, "qshade-can: %s\n", err);
out:
    ml_free(&l);
    free(blob);
    return rc;
}

/* ---- draw ---------------------------------------------------------------------------------- */
static const char *draw_src(void *user, long src, char *buf, size_t cap)
{
    const char *what = src == -1 ? "RESET" : src == -2 ? "PRESENT" : src == -3 ? "STATS" : src == -4 ? "upload"
                     : src == -5 ? "FRAME" : src == -7 ? "MESH_DRAW" : "draw state";
    snprintf(buf, cap, "%s: (%s record)", (const char *)user, what);
    return buf;
}

/* The blob uploaded (unless --no-upload), then one frame drawing it: the scene qshade-sim
 * render --mesh builds for the same mesh (qsim_scene_for_mesh: camera, light, material, back
 * faces culled, depth test) at frame K, sent as the executor's state records and MESH_DRAW,
 * so the node's frame equals render's last frame for --frames K+1. */
static int cmd_draw(const opts *o)
{
    char err[600];
    uint8_t *blob;
    size_t n;
    qs_mesh m;
    if (read_blob(o->file, &blob, &n, &m) != 0) return 1;
    qsim_mesh qm; /* the radius render's camera takes, from the same file */
    qsim_scene sc;
    qs_xform mv;
    memset(&qm, 0, sizeof qm);
    if (qsim_mesh_from_spec(o->file, &qm, err, sizeof err) != 0 ||
        qsim_scene_for_mesh(&sc, o->w, o->h, qm.radius, o->spin_deg, o->tilt_deg, (unsigned)o->shininess, err,
                            sizeof err) != 0 ||
        qsim_scene_xform(&sc, (uint32_t)o->frame, &mv) != 0) {
        fprintf(stderr, "qshade-can: %s: %s\n", o->file, err[0] ? err : "transform refused");
        qsim_mesh_free(&qm);
        free(blob);
        return 1;
    }
    qsim_mesh_free(&qm);
    msg_list l;
    memset(&l, 0, sizeof l);
    packer p;
    memset(&p, 0, sizeof p);
    p.l = &l, p.cap = plain_cap(o);
    int rc = 1;
    rec_arg r;
    memset(&r, 0, sizeof r);
    /* RESET: the executor's defaults (a frame as a local render starts it), the sequence */
    r.k = REC_RESET, r.u8 = QS_PROTO_RESET_EXEC;
    if (pk_put(&p, &r, -1, err, sizeof err) != 0) goto done;
    if (!o->no_upload && pack_upload(&p, (uint8_t)o->slot, blob, n, err, sizeof err) != 0) goto done;
    const uint16_t frame_id = (uint16_t)(qs_crc32(blob, n) ^ (uint32_t)o->frame); /* deterministic */
    r.k = REC_FRAME, r.b = frame_id;
    if (pk_put(&p, &r, -5, err, sizeof err) != 0) goto done;
    qs_cmd st[8];
    memset(st, 0, sizeof st);
    st[0].type = QS_CMD_VIEWPORT, st[0].u.viewport.w = (uint16_t)o->w, st[0].u.viewport.h = (uint16_t)o->h;
    st[1].type = QS_CMD_FORMAT, st[1].u.format = o->fmt;
    st[2].type = QS_CMD_CLEAR; /* black */
    st[3].type = QS_CMD_METHOD, st[3].u.method = o->method;
    st[4].type = QS_CMD_LIGHT, memcpy(st[4].u.dir, sc.light_dir, sizeof st[4].u.dir);
    st[5].type = QS_CMD_VIEW, memcpy(st[5].u.dir, sc.view_dir, sizeof st[5].u.dir);
    st[6].type = QS_CMD_MATERIAL, st[6].u.material.ka = sc.mat.ka, st[6].u.material.kd = sc.mat.kd;
    st[6].u.material.ks = sc.mat.ks, st[6].u.material.n = sc.mat.n;
    st[7].type = QS_CMD_COLOR, memcpy(st[7].u.rgb, sc.mat.rgb, 3);
    for (int i = 0; i < 8; i++) {
        r.k = REC_CMD, r.cmd = &st[i];
        if (pk_put(&p, &r, -6, err, sizeof err) != 0) goto done;
    }
    qs_proto_draw d;
    memset(&d, 0, sizeof d);
    d.slot = (uint8_t)o->slot, d.cull = (uint8_t)sc.cull;
    d.flags = sc.zbuf ? (uint8_t)(QS_EXEC_MESH_ZTEST | QS_EXEC_MESH_ZCLEAR) : 0u;
    d.mv = mv, d.fovy = sc.fovy, d.near_q16 = sc.cam.near_q16, d.far_q16 = sc.cam.far_q16;
    r.k = REC_DRAW, r.draw = &d;
    if (pk_put(&p, &r, -7, err, sizeof err) != 0) goto done;
    r.k = REC_PRESENT, r.b = frame_id;
    if (pk_put(&p, &r, -2, err, sizeof err) != 0) goto done;
    if (o->stats) {
        r.k = REC_STATS, r.u8 = 0;
        if (pk_put(&p, &r, -3, err, sizeof err) != 0) goto done;
    }
    pk_finish(&p);
    char what[1400];
    snprintf(what, sizeof what, "%s: a mesh of %u triangles in slot %ld%s, drawn %dx%d with %s at frame %ld, presented",
             o->file, (unsigned)m.n_tri, o->slot, o->no_upload ? "" : " (uploaded)", o->w, o->h, qs_method_name(o->method),
             o->frame);
    rc = send_list(o, &l, draw_src, (void *)o->file, true, 0, what);
    goto out;
done:
    fprintf(stderr, "qshade-can: %s: %s\n", o->file, err);
out:
    ml_free(&l);
    free(blob);
    return rc;
}

/* ---- dump ---------------------------------------------------------------------------------- */
typedef struct {
    qsim_proto_listener *node[128];
    long only;
    const qs_auth_cfg *auth; /* --key-file: node `only`'s */
} dumper;

static void dump_frame(dumper *d, const qsim_candump_rec *r, FILE *out)
{
    char line[QSIM_CANDUMP_MAX_LINE];
    if (qsim_candump_format(r, line, sizeof line) > 0) fprintf(out, "%s\n", line);
    const qs_can_frame *f = &r->f;
    if (f->flags & QS_CAN_FLAG_ERR) {
        char txt[128];
        fprintf(out, "  error frame: %s\n", qs_linux_can_err_text(f, txt, sizeof txt));
        return;
    }
    if ((f->flags & QS_CAN_FLAG_EXT) || r->rtr || f->id <= 0x600 || f->id >= 0x700 || f->id == 0x680) return;
    unsigned node = f->id & 0x7F;
    if (d->only && node != (unsigned)d->only) return;
    if (!d->node[node]) {
        d->node[node] = calloc(1, sizeof *d->node[node]);
        if (!d->node[node]) return;
        qsim_proto_listener_init(d->node[node], (uint8_t)node);
        if (d->auth) (void)qsim_proto_listener_auth(d->node[node], d->auth);
    }
    qsim_proto_listener_frame(d->node[node], f, r->t_us, out);
}

static int cmd_dump(const opts *o)
{
    dumper d;
    memset(&d, 0, sizeof d);
    d.only = o->node;
    static qs_cmac_key key;
    static qs_auth_cfg acfg;
    if (o->key_file) {
        uint8_t raw[QS_AES128_KEY_BYTES];
        char kerr[512];
        if (qsim_key_load(o->key_file, raw, kerr, sizeof kerr) != 0) { fprintf(stderr, "qshade-can: %s\n", kerr); return 1; }
        qs_err ke = qs_cmac_key_init(&key, raw);
        qsim_wipe(raw, sizeof raw);
        if (ke != QS_OK) { fprintf(stderr, "qshade-can: key: %s\n", qs_err_name(ke)); return 1; }
        memset(&acfg, 0, sizeof acfg);
        acfg.key = &key, acfg.node_id = (uint8_t)o->node;
        acfg.tag_len = (uint8_t)(o->tag_len ? o->tag_len : QS_AUTH_TAG_DEFAULT);
        d.auth = &acfg;
    }
    int rc = 0;
    long seen = 0;
    char err[256];
    if (o->log) { /* a recorded log, decoded the same way */
        FILE *f = fopen(o->log, "r");
        if (!f) { fprintf(stderr, "qshade-can: %s: cannot open\n", o->log); return 1; }
        char line[QSIM_CANDUMP_MAX_LINE + 2];
        unsigned long ln = 0;
        uint64_t t = 0;
        while (fgets(line, sizeof line, f) && (!o->count || seen < o->count)) {
            ln++;
            qsim_candump_rec r;
            int p = qsim_candump_parse_line(line, strlen(line), &r, err, sizeof err);
            if (p < 0) { fprintf(stderr, "%s:%lu: %s\n", o->log, ln, err); rc = 1; break; }
            if (!p) continue;
            t = r.has_ts ? r.t_us : t + 1;
            r.t_us = t, r.has_ts = true;
            dump_frame(&d, &r, stdout);
            seen++;
        }
        fclose(f);
    } else {
        qs_linux_can can;
        qs_hal_can h;
        qs_linux_can_opts co;
        memset(&co, 0, sizeof co);
        co.fd = o->fd, co.errors = true;
        char why[QS_LINUX_WHY_LEN];
        if (qs_linux_can_open(&can, o->ifname, &co, &h, why) != QS_OK) { fprintf(stderr, "qshade-can: %s\n", why); return 1; }
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigaction(SIGINT, &sa, NULL), sigaction(SIGTERM, &sa, NULL);
        setvbuf(stdout, NULL, _IOLBF, 0);
        while (!stop && (!o->count || seen < o->count)) {
            struct pollfd p = {can.fd, POLLIN, 0};
            if (poll(&p, 1, 500) < 0 && errno != EINTR) { rc = 1; break; }
            for (;;) {
                qsim_candump_rec r;
                memset(&r, 0, sizeof r);
                bool got = false;
                qs_err e = h.recv(h.ctx, &r.f, &got);
                if (!got) { if (e != QS_OK) rc = 1, stop = 1; break; }
                r.has_ts = true, r.t_us = wall_us();
                snprintf(r.ifname, sizeof r.ifname, "%s", o->ifname);
                dump_frame(&d, &r, stdout);
                if (o->count && ++seen >= o->count) break;
            }
        }
        qs_linux_can_close(&can);
    }
    if (d.auth && d.node[o->node])
        printf("qshade-can: authenticated messages: %u verified, %u did not verify\n", (unsigned)d.node[o->node]->verified,
               (unsigned)d.node[o->node]->failed);
    for (int i = 0; i < 128; i++) free(d.node[i]);
    qsim_wipe(&key, sizeof key);
    return rc;
}

/* ---- command lines ------------------------------------------------------------------------ */
enum {
    O_CAN = QSIM_OPT_LONG, O_SIM, O_NODE, O_FD, O_BRS, O_KERNEL, O_BS, O_STMIN, O_MSG_BYTES, O_TIMEOUT, O_RETRIES,
    O_LOG, O_SIM_OUT, O_VERBOSE, O_KEEP, O_NO_PRESENT, O_STATS, O_SLOT, O_COUNT, O_NO_UPLOAD, O_SIZE, O_FORMAT,
    O_METHOD, O_FRAME, O_SPIN, O_TILT, O_SHININESS, O_KEY_FILE, O_TAG_LEN
};
#define LINK_OPTIONS                                                                                         \
    {"can", required_argument, NULL, O_CAN}, {"sim", no_argument, NULL, O_SIM},                               \
        {"node", required_argument, NULL, O_NODE}, {"fd", no_argument, NULL, O_FD},                           \
        {"brs", no_argument, NULL, O_BRS}, {"isotp-kernel", no_argument, NULL, O_KERNEL},                     \
        {"bs", required_argument, NULL, O_BS}, {"stmin", required_argument, NULL, O_STMIN},                   \
        {"msg-bytes", required_argument, NULL, O_MSG_BYTES}, {"timeout", required_argument, NULL, O_TIMEOUT}, \
        {"retries", required_argument, NULL, O_RETRIES}, {"log", required_argument, NULL, O_LOG},             \
        {"verbose", no_argument, NULL, O_VERBOSE}, {"key-file", required_argument, NULL, O_KEY_FILE}, \
        {"tag-len", required_argument, NULL, O_TAG_LEN}
#define OPT_END QSIM_CLI_STD_OPTIONS, {NULL, 0, NULL, 0}

/* Every option of every command (each command's table says which it takes) into *o; the one
 * operand into o->file. true, or false to exit with c->status (--help, --version, an error). */
static bool parse_opts(qsim_cli *c, int argc, char **argv, opts *o)
{
    memset(o, 0, sizeof *o);
    o->msg_bytes = QS_ISOTP_FF_DL_MAX_12BIT, o->timeout_ms = 1000, o->retries = 2;
    o->w = 320, o->h = 240, o->fmt = QS_FMT_RGB888, o->method = QS_METHOD_GOURAUD_INCR;
    o->spin_deg = 360.0 / 512.0, o->tilt_deg = 20.0, o->shininess = 32;
    for (int k; (k = qsim_cli_next(c, argc, argv)) != QSIM_CLI_END;) {
        bool ok = true;
        switch (k) {
        case QSIM_CLI_STOP: return false;
        case O_CAN: o->ifname = c->arg; break;
        case O_SIM: o->sim = true; break;
        case O_NODE: ok = qsim_cli_long(c, 0, 1, 127, &o->node); break;
        case O_FD: o->fd = true; break;
        case O_BRS: o->brs = true; break;
        case O_KERNEL: o->kernel = true; break;
        case O_BS: ok = qsim_cli_long(c, 0, 0, 255, &o->bs); break;
        case O_STMIN:
            ok = qsim_cli_long(c, 0, 0, 255, &o->stmin);
            if (ok && o->stmin > 0x7F && (o->stmin < 0xF1 || o->stmin > 0xF9))
                return qsim_cli_bad_value(c, "a reserved code; want 0..0x7F (ms) or 0xF1..0xF9 (100..900 us)"), false;
            break;
        case O_MSG_BYTES: ok = qsim_cli_long(c, 0, 44, QS_ISOTP_FF_DL_MAX_12BIT, &o->msg_bytes); break;
        case O_TIMEOUT: ok = qsim_cli_long(c, 0, 1, 600000, &o->timeout_ms); break;
        case O_RETRIES: ok = qsim_cli_long(c, 0, 0, 100, &o->retries); break;
        case O_LOG: o->log = c->arg; break;
        case O_SIM_OUT: ok = qsim_cli_image_out(c, c->name, c->arg, false), o->sim_out = c->arg; break;
        case O_VERBOSE: o->verbose = true; break;
        case O_KEEP: o->keep = true; break;
        case O_NO_PRESENT: o->no_present = true; break;
        case O_STATS: o->stats = true; break;
        case O_SLOT: ok = qsim_cli_long(c, 0, 0, QS_CFG_PROTO_MAX_SLOTS - 1, &o->slot); break;
        case O_COUNT: ok = qsim_cli_long(c, 0, 1, 1000000000, &o->count); break;
        case O_NO_UPLOAD: o->no_upload = true; break;
        case O_SIZE: ok = qsim_cli_size(c, 1, QS_FB_MAX_DIM, &o->w, &o->h); break;
        case O_FORMAT: ok = qsim_cli_format(c, 0xFu, &o->fmt); break;
        case O_METHOD: ok = qsim_cli_method(c, &o->method); break;
        case O_FRAME: ok = qsim_cli_long(c, 10, 0, 0x7FFFFFFF, &o->frame); break;
        case O_SPIN: ok = qsim_cli_double(c, &o->spin_deg); break;
        case O_TILT: ok = qsim_cli_double(c, &o->tilt_deg); break;
        case O_SHININESS: ok = qsim_cli_long(c, 10, 1, QS_SHININESS_MAX, &o->shininess); break;
        case O_KEY_FILE: o->key_file = c->arg; break;
        case O_TAG_LEN: ok = qsim_cli_long(c, 0, QS_AUTH_TAG_MIN, QS_AUTH_TAG_MAX, &o->tag_len); break;
        default: return qsim_cli_usage_error(c, "option '%s' not handled", c->name), false;
        }
        if (!ok) return false;
    }
    if (optind < argc) o->file = argv[optind++];
    if (optind < argc) return qsim_cli_usage_error(c, "unexpected argument '%s' (one file)", argv[optind]), false;
    if (o->brs && !o->fd) return qsim_cli_usage_error(c, "--brs needs --fd"), false;
    if (o->tag_len && !o->key_file) return qsim_cli_usage_error(c, "--tag-len needs --key-file"), false;
    return true;
}

/* send, upload, draw: the link's checks, then the command; frames: the command draws a frame
 * (--sim-out has something to write) */
static int link_cmd(qsim_cli *c, int argc, char **argv, const char *file_kind, bool frames, int (*run)(const opts *))
{
    opts o;
    if (!parse_opts(c, argc, argv, &o)) return c->status;
    if (o.sim_out && !frames)
        /* the simulated node's frame after an upload is the blank one its RESET left: an image
         * of it would be black whatever the mesh, so none is written */
        return qsim_cli_usage_error(c, "--sim-out: an upload draws nothing, so there is no frame to write "
                                       "(qshade-can draw --sim ... --sim-out OUT.png uploads and draws the mesh)");
    if (!o.ifname == !o.sim) return qsim_cli_usage_error(c, "give one of --can IF and --sim");
    if (!o.node) return qsim_cli_usage_error(c, "missing --node N (1..127)");
    if (!o.file) return qsim_cli_usage_error(c, "missing the %s", file_kind);
    if (o.sim && o.kernel) return qsim_cli_usage_error(c, "--sim and --isotp-kernel exclude each other");
    if (o.sim_out && !o.sim) return qsim_cli_usage_error(c, "--sim-out needs --sim");
    if (o.log && o.kernel)
        return qsim_cli_usage_error(c, "--log records raw frames: not with --isotp-kernel (use candump -L)");
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL), sigaction(SIGTERM, &sa, NULL);
    return run(&o);
}

static int can_send(int argc, char **argv)
{
    static const struct option longopts[] = {
        LINK_OPTIONS, {"sim-out", required_argument, NULL, O_SIM_OUT}, {"keep", no_argument, NULL, O_KEEP},
        {"no-present", no_argument, NULL, O_NO_PRESENT}, {"stats", no_argument, NULL, O_STATS}, OPT_END};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-can", "send", usage_send_all, "", longopts);
    return link_cmd(&c, argc, argv, "script (SCRIPT.qss)", true, cmd_send);
}

static int can_upload(int argc, char **argv)
{
    static const struct option longopts[] = {
        LINK_OPTIONS, {"slot", required_argument, NULL, O_SLOT}, {"sim-out", required_argument, NULL, O_SIM_OUT},
        OPT_END};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-can", "upload", usage_upload_all, "", longopts);
    return link_cmd(&c, argc, argv, "mesh blob (MESH.qsm)", false, cmd_upload);
}

static int can_draw(int argc, char **argv)
{
    static const struct option longopts[] = {
        LINK_OPTIONS, {"slot", required_argument, NULL, O_SLOT}, {"sim-out", required_argument, NULL, O_SIM_OUT},
        {"stats", no_argument, NULL, O_STATS}, {"no-upload", no_argument, NULL, O_NO_UPLOAD},
        {"size", required_argument, NULL, O_SIZE}, {"format", required_argument, NULL, O_FORMAT},
        {"method", required_argument, NULL, O_METHOD}, {"frame", required_argument, NULL, O_FRAME},
        {"spin", required_argument, NULL, O_SPIN}, {"tilt", required_argument, NULL, O_TILT},
        {"shininess", required_argument, NULL, O_SHININESS}, OPT_END};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-can", "draw", usage_draw_all, "", longopts);
    return link_cmd(&c, argc, argv, "mesh blob (MESH.qsm)", true, cmd_draw);
}

static int can_dump(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"can", required_argument, NULL, O_CAN}, {"log", required_argument, NULL, O_LOG},
        {"node", required_argument, NULL, O_NODE}, {"count", required_argument, NULL, O_COUNT},
        {"fd", no_argument, NULL, O_FD}, {"key-file", required_argument, NULL, O_KEY_FILE},
        {"tag-len", required_argument, NULL, O_TAG_LEN}, OPT_END};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-can", "dump", usage_dump_all, "", longopts);
    opts o;
    if (!parse_opts(&c, argc, argv, &o)) return c.status;
    if (o.file) return qsim_cli_usage_error(&c, "unexpected argument '%s'", o.file);
    if (!o.ifname == !o.log) return qsim_cli_usage_error(&c, "give one of --can IF and --log FILE.log");
    if (o.key_file && !o.node) return qsim_cli_usage_error(&c, "--key-file needs --node N (the key is the node's)");
    return cmd_dump(&o);
}

static int can_keygen(int argc, char **argv)
{
    static const struct option longopts[] = {OPT_END};
    qsim_cli c;
    qsim_cli_init(&c, "qshade-can", "keygen", usage_keygen_all, "", longopts);
    for (int k; (k = qsim_cli_next(&c, argc, argv)) != QSIM_CLI_END;)
        if (k == QSIM_CLI_STOP) return c.status;
    if (optind + 1 != argc) return qsim_cli_usage_error(&c, "give one KEY file to create");
    uint8_t key[QS_AES128_KEY_BYTES];
    size_t got = 0;
    while (got < sizeof key) {
        ssize_t n = getrandom(key + got, sizeof key - got, 0);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            fprintf(stderr, "qshade-can: getrandom: %s\n", strerror(errno));
            return 1;
        }
        got += (size_t)n;
    }
    char err[512];
    int rc = qsim_key_write(argv[optind], key, err, sizeof err);
    qsim_wipe(key, sizeof key);
    if (rc != 0) {
        fprintf(stderr, "qshade-can: %s\n", err);
        return 1;
    }
    printf("qshade-can: wrote a new AES-128 key to %s (mode 0600)\n", argv[optind]);
    return 0;
}

int main(int argc, char **argv)
{
    static const qsim_cli_cmd cmds[] = {
        {"send", can_send}, {"upload", can_upload}, {"draw", can_draw}, {"dump", can_dump}, {"keygen", can_keygen}};
    return qsim_cli_dispatch(argc, argv, "qshade-can", usage, cmds, sizeof cmds / sizeof cmds[0], NULL);
}
