/* SPDX-License-Identifier: MIT */
/* tests/kernel/progs/kt_can.c - CAN checks on the real kernel (vcan), run by cases/6x-*.sh:
 *
 *   kt_can backend IF          hal/linux raw-socket backend: filters, classic/FD, error frames
 *                              and bus-off (injected error frames), missing/down/classic-MTU
 *                              interfaces, the CAN_ISOTP opener's errors
 *   kt_can isotp-kernel IF     the library's ISO-TP (qs_isotp on the raw backend) against the
 *                              kernel's CAN_ISOTP socket, both directions, classic and FD,
 *                              sizes 1..4095 (every size to 130, then a spread, the edges),
 *                              BS/STmin variants, the 32-bit FF escape if the kernel takes it
 *   kt_can lib-send IF TX RX SIZE [fd] [bs stmin]   one message from the library (the pattern)
 *   kt_can lib-recv IF TX RX [fd] [bs stmin]        receive one message, print it as hex
 *   kt_can pattern SIZE                             the pattern as hex (isotpsend's input)
 *   kt_can gen-script N OUT.qss [SEED]              a script of N triangles (mixed methods)
 *   kt_can render SCRIPT OUT.ppm                    the script through the executor, locally;
 *                                                   prints "crc32 X" of its pixels (qsim_fb_crc32)
 * Results: "kt: PASS/FAIL name" lines (kt.h), figures as "kt: INFO". */
#define _GNU_SOURCE
#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/isotp.h>
#include <linux/can/raw.h>

#include "image.h"
#include "kt.h"
#include "qshade/exec.h"
#include "qshade/isotp.h"
#include "qshade_linux.h"
#include "script.h"

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static uint8_t pat(size_t i, size_t size) { return (uint8_t)(i * 7u + size * 13u + (i >> 8)); }

/* ---- a library link on the raw backend ----------------------------------------------------- */
typedef struct {
    qs_linux_can can;
    qs_hal_can h;
    qs_isotp link;
    uint8_t *rx;
    size_t rx_cap;
} lib_link;

static int lib_open(lib_link *l, const char *ifn, uint32_t tx, uint32_t rx, bool fd, uint8_t bs, uint8_t stmin,
                    size_t rx_cap)
{
    qs_linux_can_opts o;
    memset(&o, 0, sizeof o);
    o.fd = fd, o.n_filters = 1;
    o.filter[0].id = rx, o.filter[0].mask = 0x7FF;
    char why[QS_LINUX_WHY_LEN];
    if (qs_linux_can_open(&l->can, ifn, &o, &l->h, why) != QS_OK) {
        printf("kt: FAIL lib-open: %s\n", why);
        return -1;
    }
    qs_isotp_cfg c;
    qs_isotp_cfg_default(&c, tx, rx);
    c.fd = fd, c.tx_dl = fd ? 64 : 8, c.bs = bs, c.stmin = stmin;
    l->rx_cap = rx_cap;
    l->rx = malloc(rx_cap);
    if (!l->rx || qs_isotp_init(&l->link, &c, &l->h, l->rx, rx_cap) != QS_OK) return -1;
    return 0;
}
static void lib_close(lib_link *l)
{
    qs_linux_can_close(&l->can);
    free(l->rx);
}

/* run the link until one of want_flags happens or timeout; returns the accumulated events */
static qs_isotp_ev lib_run(lib_link *l, uint8_t want, uint64_t timeout_us)
{
    qs_isotp_ev acc;
    memset(&acc, 0, sizeof acc);
    uint64_t end = mono_us() + timeout_us;
    while (!(acc.flags & want) && !(acc.flags & (QS_ISOTP_EV_TX_ABORT | QS_ISOTP_EV_RX_ABORT))) {
        uint64_t t = mono_us();
        if (t >= end) break;
        qs_isotp_ev e = qs_isotp_poll(&l->link, t);
        acc.flags |= e.flags;
        if (e.flags & QS_ISOTP_EV_TX_ABORT) acc.tx_abort = e.tx_abort;
        if (e.flags & QS_ISOTP_EV_RX_ABORT) acc.rx_abort = e.rx_abort;
        uint64_t dl = qs_isotp_deadline(&l->link), now = mono_us();
        uint64_t w = dl <= now ? 0 : dl - now;
        if (w > 20000) w = 20000;
        struct timespec to = {0, (long)w * 1000L};
        struct pollfd p = {l->can.fd, POLLIN, 0};
        if (w) ppoll(&p, 1, &to, NULL);
        for (;;) {
            qs_can_frame f;
            bool got = false;
            if (l->h.recv(l->h.ctx, &f, &got) != QS_OK || !got) break;
            e = qs_isotp_on_frame(&l->link, &f, mono_us());
            acc.flags |= e.flags;
            if (e.flags & QS_ISOTP_EV_RX_DONE) acc.rx_len = e.rx_len;
            if (e.flags & QS_ISOTP_EV_RX_ABORT) acc.rx_abort = e.rx_abort;
            if (e.flags & QS_ISOTP_EV_TX_ABORT) acc.tx_abort = e.tx_abort;
            if (e.flags & QS_ISOTP_EV_IGNORED) acc.ignored = e.ignored;
            if (acc.flags & want) break;
        }
    }
    return acc;
}

/* ---- backend ------------------------------------------------------------------------------- */
static int raw_sock(const char *ifn, bool fd)
{
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) return -1;
    int one = 1;
    if (fd) setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one);
    struct sockaddr_can a;
    memset(&a, 0, sizeof a);
    a.can_family = AF_CAN;
    a.can_ifindex = (int)if_nametoindex(ifn);
    if (bind(s, (struct sockaddr *)&a, sizeof a) < 0) { close(s); return -1; }
    return s;
}
static void raw_put(int s, uint32_t id, const uint8_t *d, uint8_t len, bool fd)
{
    struct canfd_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = id, f.len = len;
    if (fd) f.flags = CANFD_BRS | CANFD_FDF;
    memcpy(f.data, d, len);
    if (write(s, &f, fd ? CANFD_MTU : CAN_MTU) < 0) printf("kt: INFO raw write failed: %s\n", strerror(errno));
}
/* take frames for up to ms milliseconds */
static int take(qs_hal_can *h, int fd, qs_can_frame *out, int max, int ms)
{
    int n = 0;
    uint64_t end = mono_us() + (uint64_t)ms * 1000u;
    while (n < max && mono_us() < end) {
        struct pollfd p = {fd, POLLIN, 0};
        poll(&p, 1, 10);
        bool got = false;
        qs_can_frame f;
        while (n < max) {
            qs_err e = h->recv(h->ctx, &f, &got);
            if (!got) break;
            out[n++] = f;
            (void)e;
        }
    }
    return n;
}

static void test_backend(const char *ifn)
{
    char why[QS_LINUX_WHY_LEN];
    qs_linux_can c;
    qs_hal_can h;
    qs_linux_can_opts o;
    memset(&o, 0, sizeof o);
    o.fd = true, o.errors = true, o.n_filters = 2;
    o.filter[0].id = 0x605, o.filter[0].mask = 0x7FF;
    o.filter[1].id = 0x123456, o.filter[1].mask = 0x1FFFFFFF, o.filter[1].ext = true;
    qs_err e = qs_linux_can_open(&c, ifn, &o, &h, why);
    if (!KT_CHECK(e == QS_OK, "can-open: %s", why)) return;
    int s = raw_sock(ifn, true);
    KT_CHECK(s >= 0, "can-raw-injector");
    uint8_t d[64];
    for (int i = 0; i < 64; i++) d[i] = (uint8_t)i;
    raw_put(s, 0x606, d, 8, false);                  /* filtered out */
    raw_put(s, 0x605 | CAN_EFF_FLAG, d, 8, false);   /* 29-bit 0x605: filtered out */
    raw_put(s, 0x605, d, 5, false);                  /* classic */
    raw_put(s, 0x605, d, 64, true);                  /* FD + BRS */
    raw_put(s, 0x123456 | CAN_EFF_FLAG, d, 2, false); /* 29-bit match */
    qs_can_frame f[8];
    int n = take(&h, c.fd, f, 8, 300);
    KT_CHECK(n == 3, "can-filters: %d frames through (want 3: 11-bit 605 x2, 29-bit 123456)", n);
    if (n == 3) {
        KT_CHECK(f[0].id == 0x605 && f[0].len == 5 && f[0].flags == 0 && !memcmp(f[0].data, d, 5), "can-rx-classic");
        KT_CHECK(f[1].id == 0x605 && f[1].len == 64 && f[1].flags == (QS_CAN_FLAG_FD | QS_CAN_FLAG_BRS) &&
                     !memcmp(f[1].data, d, 64), "can-rx-fd-brs: flags %u len %u", f[1].flags, f[1].len);
        KT_CHECK(f[2].id == 0x123456 && f[2].flags == QS_CAN_FLAG_EXT && f[2].len == 2, "can-rx-ext");
    }
    /* sending: classic, FD, ext; a bad FD length refused */
    qs_can_frame t;
    memset(&t, 0, sizeof t);
    t.id = 0x7AB, t.len = 8;
    KT_CHECK(h.send(h.ctx, &t) == QS_OK, "can-tx-classic");
    t.flags = QS_CAN_FLAG_FD | QS_CAN_FLAG_BRS, t.len = 48;
    KT_CHECK(h.send(h.ctx, &t) == QS_OK, "can-tx-fd");
    t.len = 50;
    KT_CHECK(h.send(h.ctx, &t) == QS_EINVAL, "can-tx-fd-bad-length-refused");
    /* error frames: a controller going error-passive, then bus-off, then restarted */
    uint8_t ed[8] = {0, CAN_ERR_CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0};
    raw_put(s, CAN_ERR_FLAG | CAN_ERR_CRTL, ed, 8, false);
    n = take(&h, c.fd, f, 1, 300);
    KT_CHECK(n == 1 && (f[0].flags & QS_CAN_FLAG_ERR) && c.state == QS_LINUX_CAN_PASSIVE,
             "can-error-frame-passive: %d frames, state %s", n, qs_linux_can_state_name(c.state));
    uint8_t z[8] = {0};
    raw_put(s, CAN_ERR_FLAG | CAN_ERR_BUSOFF, z, 8, false);
    {
        struct pollfd p = {c.fd, POLLIN, 0};
        poll(&p, 1, 300);
        bool got = false;
        qs_can_frame g;
        e = h.recv(h.ctx, &g, &got);
        KT_CHECK(got && e == QS_EIO && c.state == QS_LINUX_CAN_BUS_OFF && c.bus_off_count == 1 && (g.id & CAN_ERR_BUSOFF),
                 "can-bus-off-reported: got %d err %s state %s", got, qs_err_name(e), qs_linux_can_state_name(c.state));
        char txt[128];
        KT_CHECK(strstr(qs_linux_can_err_text(&g, txt, sizeof txt), "bus-off") != NULL, "can-err-text: '%s'", txt);
    }
    raw_put(s, CAN_ERR_FLAG | CAN_ERR_RESTARTED, z, 8, false);
    n = take(&h, c.fd, f, 1, 300);
    KT_CHECK(n == 1 && c.state == QS_LINUX_CAN_ACTIVE, "can-restarted-active: state %s", qs_linux_can_state_name(c.state));
    KT_CHECK(c.err_frames == 3, "can-error-count: %llu", (unsigned long long)c.err_frames);
    qs_linux_can_close(&c);
    /* no error frames asked for: none delivered */
    memset(&o, 0, sizeof o);
    if (qs_linux_can_open(&c, ifn, &o, &h, why) == QS_OK) {
        raw_put(s, CAN_ERR_FLAG | CAN_ERR_BUSOFF, z, 8, false);
        raw_put(s, 0x100, d, 1, false);
        n = take(&h, c.fd, f, 4, 200);
        KT_CHECK(n == 1 && f[0].id == 0x100, "can-no-error-frames-unless-asked: %d", n);
        qs_linux_can_close(&c);
    }
    close(s);
    /* error paths */
    e = qs_linux_can_open(&c, "nosuch0", NULL, &h, why);
    KT_CHECK(e == QS_EIO && strstr(why, "no such interface"), "can-missing-interface: %s", why);
    e = qs_linux_can_open(&c, "lo", NULL, &h, why);
    KT_CHECK(e == QS_EIO && strstr(why, "not a CAN interface"), "can-not-can: %s", why);
    if (system("ip link add dev vcan9 type vcan && ip link set vcan9 mtu 16") == 0) {
        e = qs_linux_can_open(&c, "vcan9", NULL, &h, why);
        KT_CHECK(e == QS_EIO && strstr(why, "down"), "can-interface-down: %s", why);
        system("ip link set vcan9 up");
        memset(&o, 0, sizeof o);
        o.fd = true;
        e = qs_linux_can_open(&c, "vcan9", &o, &h, why);
        KT_CHECK(e == QS_ENOTSUP && strstr(why, "mtu 72"), "can-fd-needs-mtu-72: %s", why);
        e = qs_linux_can_open(&c, "vcan9", NULL, &h, why);
        KT_CHECK(e == QS_OK, "can-classic-on-mtu-16: %s", why);
        qs_linux_can_close(&c);
        system("ip link del vcan9");
    } else {
        KT_CHECK(0, "can-vcan9: ip link failed");
    }
    qs_linux_isotp ks;
    e = qs_linux_isotp_open(&ks, "nosuch0", 0x700, 0x701, NULL, why);
    KT_CHECK(e == QS_EIO && strstr(why, "no such interface"), "isotp-open-missing: %s", why);
    e = qs_linux_isotp_open(&ks, ifn, 0x700, 0x700, NULL, why);
    KT_CHECK(e == QS_EINVAL, "isotp-open-same-ids");
}

/* ---- library ISO-TP <-> kernel CAN_ISOTP ---------------------------------------------------- */
typedef struct { unsigned ok, bad; uint64_t bytes, us; } tally;

/* one message lib -> kernel (dir 0) or kernel -> lib (dir 1) */
static bool xfer_one(lib_link *l, qs_linux_isotp *k, int dir, size_t size, uint8_t *buf, uint8_t *got, char *why,
                     size_t wl)
{
    for (size_t i = 0; i < size; i++) buf[i] = pat(i, size);
    if (dir == 0) {
        if (qs_isotp_send(&l->link, buf, size) != QS_OK) { snprintf(why, wl, "qs_isotp_send"); return false; }
        qs_isotp_ev ev = lib_run(l, QS_ISOTP_EV_TX_DONE, 5000000);
        if (!(ev.flags & QS_ISOTP_EV_TX_DONE)) {
            snprintf(why, wl, "lib tx not done (abort %s)", qs_isotp_reason_name((qs_isotp_reason)ev.tx_abort));
            qs_isotp_reset(&l->link);
            return false;
        }
        size_t n = 0;
        uint8_t reason = 0;
        qs_err e = qs_linux_isotp_recv(k, got, 9000, &n, 3000, &reason);
        if (e != QS_OK || n != size || memcmp(got, buf, size)) {
            snprintf(why, wl, "kernel got %zu bytes (%s, %s)", n, qs_err_name(e), qs_isotp_reason_name((qs_isotp_reason)reason));
            return false;
        }
        return true;
    }
    uint8_t reason = 0;
    qs_err e = qs_linux_isotp_send(k, buf, size, &reason);
    if (e != QS_OK) { snprintf(why, wl, "kernel send %s (%s)", qs_err_name(e), qs_isotp_reason_name((qs_isotp_reason)reason)); return false; }
    qs_isotp_ev ev = lib_run(l, QS_ISOTP_EV_RX_DONE, 5000000);
    if (!(ev.flags & QS_ISOTP_EV_RX_DONE) || ev.rx_len != size || memcmp(l->rx, buf, size)) {
        snprintf(why, wl, "lib got flags 0x%x len %u (abort %s, ignored %s, socket drops %u)", ev.flags, (unsigned)ev.rx_len,
                 qs_isotp_reason_name((qs_isotp_reason)ev.rx_abort), qs_isotp_reason_name((qs_isotp_reason)ev.ignored),
                 (unsigned)l->can.rx_dropped);
        return false;
    }
    return true;
}

static void isotp_matrix(const char *ifn)
{
    size_t sizes[400];
    size_t ns = 0;
    for (size_t s = 1; s <= 130; s++) sizes[ns++] = s;
    for (size_t s = 131; s < 4095; s = s * 9 / 8 + 17) sizes[ns++] = s;
    static const size_t edge[] = {255, 256, 1000, 2047, 2048, 4093, 4094, 4095};
    for (size_t i = 0; i < sizeof edge / sizeof *edge; i++) sizes[ns++] = edge[i];
    static const struct { uint8_t bs, stmin; } var[] = {{0, 0}, {1, 0}, {4, 0xF1}, {15, 1}, {8, 0xF5}};
    static const size_t var_sizes[] = {7, 8, 62, 63, 64, 100, 700, 4095};
    uint8_t *buf = malloc(9000), *got = malloc(9000);
    for (int fd = 0; fd <= 1; fd++) {
        for (size_t v = 0; v < sizeof var / sizeof *var; v++) {
            lib_link l;
            qs_linux_isotp k;
            char why[QS_LINUX_WHY_LEN];
            /* the receiver's FC sets BS/STmin: the kernel's for lib -> kernel, ours the other way */
            if (lib_open(&l, ifn, 0x700, 0x701, fd, var[v].bs, var[v].stmin, 9000) != 0) continue;
            qs_linux_isotp_opts ko;
            memset(&ko, 0, sizeof ko);
            ko.fd = fd, ko.brs = fd, ko.bs = var[v].bs, ko.stmin = var[v].stmin;
            if (qs_linux_isotp_open(&k, ifn, 0x701, 0x700, &ko, why) != QS_OK) {
                KT_CHECK(0, "isotp-kernel-open: %s", why);
                lib_close(&l);
                continue;
            }
            for (int dir = 0; dir <= 1; dir++) {
                tally t = {0, 0, 0, 0};
                char first[300] = "";
                uint64_t t0 = mono_us();
                size_t cnt = v == 0 ? ns : sizeof var_sizes / sizeof *var_sizes;
                for (size_t i = 0; i < cnt; i++) {
                    size_t size = v == 0 ? sizes[i] : var_sizes[i];
                    char w[200];
                    if (xfer_one(&l, &k, dir, size, buf, got, w, sizeof w)) t.ok++, t.bytes += size;
                    else if (!t.bad++) snprintf(first, sizeof first, "size %zu: %s", size, w);
                }
                t.us = mono_us() - t0;
                KT_CHECK(t.bad == 0, "isotp-%s-%s-bs%u-st%02x: %u of %u messages (%s)", dir ? "kernel-to-lib" : "lib-to-kernel",
                         fd ? "fd" : "classic", var[v].bs, var[v].stmin, t.ok, t.ok + t.bad, first);
                printf("kt: INFO isotp %s %s BS %u STmin 0x%02x: %u messages, %llu bytes in %.2f s\n",
                       dir ? "kernel->lib" : "lib->kernel", fd ? "FD" : "classic", var[v].bs, var[v].stmin, t.ok,
                       (unsigned long long)t.bytes, (double)t.us * 1e-6);
            }
            /* the 32-bit FF_DL escape (> 4095 bytes), where the kernel takes such messages */
            if (v == 0) {
                for (int dir = 0; dir <= 1; dir++) {
                    char w[200];
                    if (dir == 1) {
                        uint8_t reason;
                        for (size_t i = 0; i < 5000; i++) buf[i] = pat(i, 5000);
                        qs_err e = qs_linux_isotp_send(&k, buf, 5000, &reason);
                        if (e == QS_ERANGE) { printf("kt: INFO kernel CAN_ISOTP refuses 5000-byte messages\n"); continue; }
                        qs_isotp_ev ev = lib_run(&l, QS_ISOTP_EV_RX_DONE, 5000000);
                        KT_CHECK((ev.flags & QS_ISOTP_EV_RX_DONE) && ev.rx_len == 5000 && !memcmp(l.rx, buf, 5000),
                                 "isotp-escape-kernel-to-lib-%s: len %u", fd ? "fd" : "classic", (unsigned)ev.rx_len);
                    } else {
                        KT_CHECK(xfer_one(&l, &k, 0, 5000, buf, got, w, sizeof w), "isotp-escape-lib-to-kernel-%s: %s",
                                 fd ? "fd" : "classic", w);
                    }
                }
            }
            qs_linux_isotp_close(&k);
            lib_close(&l);
        }
    }
    free(buf), free(got);
}

/* ---- helpers for the shell cases ------------------------------------------------------------- */
static int lib_send_main(int argc, char **argv)
{
    if (argc < 6) return 2;
    size_t size = strtoul(argv[5], NULL, 0);
    bool fd = argc > 6 && !strcmp(argv[6], "fd");
    uint8_t bs = argc > 7 ? (uint8_t)strtoul(argv[7], NULL, 0) : 0, st = argc > 8 ? (uint8_t)strtoul(argv[8], NULL, 0) : 0;
    lib_link l;
    if (lib_open(&l, argv[2], (uint32_t)strtoul(argv[3], NULL, 16), (uint32_t)strtoul(argv[4], NULL, 16), fd, bs, st, 64) != 0)
        return 1;
    uint8_t *buf = malloc(size + 1);
    for (size_t i = 0; i < size; i++) buf[i] = pat(i, size);
    int rc = 1;
    if (qs_isotp_send(&l.link, buf, size) == QS_OK) {
        qs_isotp_ev ev = lib_run(&l, QS_ISOTP_EV_TX_DONE, 5000000);
        rc = (ev.flags & QS_ISOTP_EV_TX_DONE) ? 0 : 1;
        if (rc) fprintf(stderr, "lib-send: %s\n", qs_isotp_reason_name((qs_isotp_reason)ev.tx_abort));
    }
    free(buf);
    lib_close(&l);
    return rc;
}

static int lib_recv_main(int argc, char **argv)
{
    if (argc < 5) return 2;
    bool fd = argc > 5 && !strcmp(argv[5], "fd");
    uint8_t bs = argc > 6 ? (uint8_t)strtoul(argv[6], NULL, 0) : 0, st = argc > 7 ? (uint8_t)strtoul(argv[7], NULL, 0) : 0;
    lib_link l;
    if (lib_open(&l, argv[2], (uint32_t)strtoul(argv[3], NULL, 16), (uint32_t)strtoul(argv[4], NULL, 16), fd, bs, st, 9000) != 0)
        return 1;
    qs_isotp_ev ev = lib_run(&l, QS_ISOTP_EV_RX_DONE, 10000000);
    int rc = 1;
    if (ev.flags & QS_ISOTP_EV_RX_DONE) {
        for (uint32_t i = 0; i < ev.rx_len; i++) printf("%02X%s", l.rx[i], i + 1 < ev.rx_len ? " " : "\n");
        rc = 0;
    } else {
        fprintf(stderr, "lib-recv: nothing (flags 0x%x, abort %s)\n", ev.flags, qs_isotp_reason_name((qs_isotp_reason)ev.rx_abort));
    }
    lib_close(&l);
    return rc;
}

static int gen_script(int argc, char **argv)
{
    if (argc < 4) return 2;
    long n = strtol(argv[2], NULL, 0);
    unsigned seed = argc > 4 ? (unsigned)strtoul(argv[4], NULL, 0) : 1;
    FILE *f = fopen(argv[3], "w");
    if (!f) return 1;
    fprintf(f, "viewport 160 120\nformat rgb565\nclear 10 20 30\nmethod gouraud-incr\n");
    uint32_t x = seed * 2654435761u + 1;
    for (long i = 0; i < n; i++) {
        if (i % 500 == 250) fprintf(f, "method %s\n", (i / 500) % 2 ? "gouraud-incr" : "flat");
        fprintf(f, "tri");
        for (int k = 0; k < 3; k++) {
            int v[5];
            static const int m[5] = {160, 120, 256, 256, 256};
            for (int j = 0; j < 5; j++) x = x * 1103515245u + 12345u, v[j] = (int)((x >> 8) % (unsigned)m[j]);
            fprintf(f, " %d %d %d %d %d", v[0], v[1], v[2], v[3], v[4]);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "method phong\nlight -1 -1 2\nptri 20 20 0 0 1  140 30 0.5 0 1  80 110 0 0.5 1\n");
    return fclose(f) == 0 ? 0 : 1;
}

static int render_main(int argc, char **argv)
{
    if (argc < 4) return 2;
    qsim_script s;
    memset(&s, 0, sizeof s);
    char err[512];
    if (qsim_script_load(argv[2], &s, err, sizeof err) != 0) { fprintf(stderr, "%s\n", err); return 1; }
    size_t cap = (size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * 3u;
    uint8_t *buf = calloc(cap, 1);
    qs_exec ex;
    if (!buf || qs_exec_init(&ex, buf, cap, 0, 0) != QS_OK) return 1;
    for (size_t i = 0; i < s.n; i++)
        if (qs_exec_apply(&ex, &s.cmds[i]) != QS_OK) { fprintf(stderr, "render: line %zu refused\n", s.lines[i]); return 1; }
    int rc = qsim_image_write_fb(argv[3], &ex.fb, err, sizeof err) == 0 ? 0 : 1;
    uint32_t crc = 0;
    if (rc == 0 && qsim_fb_crc32(&ex.fb, &crc) == 0) printf("crc32 %08x\n", (unsigned)crc);
    free(buf);
    qsim_script_free(&s);
    return rc;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc < 2) return 2;
    const char *ifn = argc > 2 ? argv[2] : kt_env("KT_CAN", "vcan0");
    if (!strcmp(argv[1], "backend")) { test_backend(ifn); return kt_failures ? 1 : 0; }
    if (!strcmp(argv[1], "isotp-kernel")) { isotp_matrix(ifn); return kt_failures ? 1 : 0; }
    if (!strcmp(argv[1], "lib-send")) return lib_send_main(argc, argv);
    if (!strcmp(argv[1], "lib-recv")) return lib_recv_main(argc, argv);
    if (!strcmp(argv[1], "pattern") && argc > 2) {
        size_t size = strtoul(argv[2], NULL, 0);
        for (size_t i = 0; i < size; i++) printf("%02X%s", pat(i, size), i + 1 < size ? " " : "\n");
        return 0;
    }
    if (!strcmp(argv[1], "gen-script")) return gen_script(argc, argv);
    if (!strcmp(argv[1], "render")) return render_main(argc, argv);
    return 2;
}
