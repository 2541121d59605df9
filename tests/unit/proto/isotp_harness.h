/* SPDX-License-Identifier: MIT */
/* tests/unit/proto/isotp_harness.h - a simulated CAN bus between two ISO-TP endpoints, with fault
 * injection (drop, duplicate, hold = reorder, delay, corrupt), for test_isotp.c and
 * test_proto.c. Header-only (static functions): include it in one test file. Time is simulated
 * in microseconds and jumps to the next deadline when nothing is on the bus. */
#ifndef QS_TEST_ISOTP_HARNESS_H
#define QS_TEST_ISOTP_HARNESS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/isotp.h"

#define BUS_RING 4096u
#define BUS_LOG 4096u

typedef struct {
    qs_can_frame f[BUS_RING];
    size_t head, tail;     /* frames [head, tail) are waiting for delivery */
    size_t cap;            /* frames waiting at most (ENOSPC beyond), 0 = ring size */
    qs_err fail;           /* forced send() error (QS_OK = none) */
    const uint64_t *now;
    qs_can_frame log[BUS_LOG]; /* the first BUS_LOG frames sent, with their times */
    uint64_t log_t[BUS_LOG];
    size_t sent;           /* frames sent in total */
} bus;

static qs_err bus_send(void *ctx, const qs_can_frame *f)
{
    bus *b = (bus *)ctx;
    if (b->fail != QS_OK) return b->fail;
    size_t cap = b->cap ? b->cap : BUS_RING - 1u;
    if (b->tail - b->head >= cap) return QS_ENOSPC;
    b->f[b->tail % BUS_RING] = *f;
    b->tail++;
    if (b->sent < BUS_LOG) b->log[b->sent] = *f, b->log_t[b->sent] = *b->now;
    b->sent++;
    return QS_OK;
}

static bool bus_pop(bus *b, qs_can_frame *f)
{
    if (b->head == b->tail) return false;
    *f = b->f[b->head % BUS_RING];
    b->head++;
    return true;
}

typedef enum { ACT_DELIVER, ACT_DROP, ACT_DUP, ACT_HOLD, ACT_DELAY } fault_act;

struct pair;
/* Called for frame k (0-based, per direction dir: 0 = sent by end 0) before delivery; may
 * change *f (corrupt) and set *delay_us for ACT_DELAY. */
typedef fault_act (*fault_fn)(struct pair *p, int dir, size_t k, qs_can_frame *f, uint64_t *delay_us);

typedef struct {
    int rx_done, rx_abort, ignored, tx_done, tx_abort;
    uint8_t last_rx_abort, last_ignored, last_tx_abort;
    uint8_t *got;     /* last message received (malloc'ed copy) */
    size_t got_len;
    int wrong;        /* messages received that differ from p->expect[] */
} end_stats;

/* An end that is not a bare qs_isotp link (e.g. a qs_node): the harness calls these instead. */
typedef struct {
    void (*on_frame)(void *u, const qs_can_frame *f, uint64_t now_us);
    void (*poll)(void *u, uint64_t now_us);
    uint64_t (*deadline)(void *u);
    void *u;
} ext_end;

typedef struct pair {
    qs_isotp l[2];
    const ext_end *ext[2]; /* optional replacement of l[i] */
    bus b[2];         /* b[i]: frames sent by l[i] */
    qs_hal_can can[2];
    uint64_t now;
    end_stats st[2];
    fault_fn fault;
    void *fault_user;
    size_t count[2];  /* frames delivered or faulted per direction */
    bool held_valid[2], delayed_valid[2];
    qs_can_frame held[2], delayed[2];
    uint64_t delayed_t[2];
    const uint8_t *expect[2]; /* message end i should receive (optional) */
    size_t expect_len[2];
    /* optional hook per event (test_proto uses it to drive a node) */
    void (*on_event)(struct pair *p, int end, qs_isotp_ev ev);
} pair;

static void note(pair *p, int end, qs_isotp_ev ev)
{
    end_stats *s = &p->st[end];
    if (ev.flags & QS_ISOTP_EV_RX_ABORT) s->rx_abort++, s->last_rx_abort = ev.rx_abort;
    if (ev.flags & QS_ISOTP_EV_IGNORED) s->ignored++, s->last_ignored = ev.ignored;
    if (ev.flags & QS_ISOTP_EV_TX_DONE) s->tx_done++;
    if (ev.flags & QS_ISOTP_EV_TX_ABORT) s->tx_abort++, s->last_tx_abort = ev.tx_abort;
    if (ev.flags & QS_ISOTP_EV_RX_DONE) {
        s->rx_done++;
        free(s->got);
        s->got_len = ev.rx_len;
        s->got = (uint8_t *)malloc(ev.rx_len ? ev.rx_len : 1u);
        memcpy(s->got, p->l[end].rx_buf, ev.rx_len);
        if (p->expect[end] &&
            (ev.rx_len != p->expect_len[end] || memcmp(s->got, p->expect[end], ev.rx_len) != 0))
            s->wrong++;
    }
    if (p->on_event) p->on_event(p, end, ev);
}

/* Set up two ends: end 0 sends on id0 and receives on id1, end 1 the reverse. rx buffers are
 * the caller's. Returns 0 or the first init error. */
static int pair_init(pair *p, const qs_isotp_cfg *c0, const qs_isotp_cfg *c1, uint8_t *rx0,
                     size_t rx0_len, uint8_t *rx1, size_t rx1_len)
{
    /* field by field: the frame rings are large and need no clearing */
    p->now = 0;
    p->fault = 0;
    p->fault_user = 0;
    p->on_event = 0;
    for (int i = 0; i < 2; i++) {
        p->ext[i] = 0;
        free(p->st[i].got); /* p is static or zeroed: NULL the first time */
        memset(&p->st[i], 0, sizeof p->st[i]);
        p->count[i] = 0;
        p->held_valid[i] = p->delayed_valid[i] = false;
        p->expect[i] = 0;
        p->expect_len[i] = 0;
        p->b[i].head = p->b[i].tail = p->b[i].cap = p->b[i].sent = 0;
        p->b[i].fail = QS_OK;
        p->b[i].now = &p->now;
        p->can[i].ctx = &p->b[i];
        p->can[i].send = bus_send;
        p->can[i].recv = 0;
    }
    qs_err e = qs_isotp_init(&p->l[0], c0, &p->can[0], rx0, rx0_len);
    if (e == QS_OK) e = qs_isotp_init(&p->l[1], c1, &p->can[1], rx1, rx1_len);
    return (int)e;
}

static void pair_free(pair *p)
{
    for (int i = 0; i < 2; i++) free(p->st[i].got), p->st[i].got = 0;
}

static void deliver(pair *p, int dir, const qs_can_frame *f)
{
    const ext_end *x = p->ext[1 - dir];
    if (x) x->on_frame(x->u, f, p->now);
    else note(p, 1 - dir, qs_isotp_on_frame(&p->l[1 - dir], f, p->now));
}

static void poll_end(pair *p, int i)
{
    if (p->ext[i]) p->ext[i]->poll(p->ext[i]->u, p->now);
    else note(p, i, qs_isotp_poll(&p->l[i], p->now));
}

static uint64_t deadline_end(const pair *p, int i)
{
    return p->ext[i] ? p->ext[i]->deadline(p->ext[i]->u) : qs_isotp_deadline(&p->l[i]);
}

/* One step: deliver every frame on the bus (through the fault hook), then poll both ends. */
static void pair_step(pair *p)
{
    for (int dir = 0; dir < 2; dir++) {
        qs_can_frame f;
        if (p->delayed_valid[dir] && p->now >= p->delayed_t[dir]) {
            p->delayed_valid[dir] = false;
            deliver(p, dir, &p->delayed[dir]);
        }
        /* a delayed frame holds back the frames behind it (a CAN bus is FIFO per sender) */
        while (!p->delayed_valid[dir] && bus_pop(&p->b[dir], &f)) {
            uint64_t delay = 0;
            fault_act a = p->fault ? p->fault(p, dir, p->count[dir], &f, &delay) : ACT_DELIVER;
            p->count[dir]++;
            switch (a) {
            case ACT_DROP: continue;
            case ACT_DUP: deliver(p, dir, &f); deliver(p, dir, &f); break;
            case ACT_HOLD: p->held[dir] = f, p->held_valid[dir] = true; continue;
            case ACT_DELAY:
                p->delayed[dir] = f, p->delayed_valid[dir] = true;
                p->delayed_t[dir] = p->now + delay;
                continue;
            default: deliver(p, dir, &f); break;
            }
            if (p->held_valid[dir]) { /* the held frame goes after the one that passed it */
                p->held_valid[dir] = false;
                deliver(p, dir, &p->held[dir]);
            }
        }
    }
    for (int i = 0; i < 2; i++) poll_end(p, i);
}

static bool pair_quiet(const pair *p)
{
    for (int i = 0; i < 2; i++)
        if (p->b[i].head != p->b[i].tail && !p->delayed_valid[i]) return false;
    return true;
}

/* Step until both ends are idle and the bus is empty (or max_steps); time advances to the
 * next deadline (at least 1 us) when the bus is empty. Returns the steps taken. */
static inline long pair_run(pair *p, long max_steps)
{
    long n = 0;
    for (; n < max_steps; n++) {
        pair_step(p);
        if (!pair_quiet(p)) continue;
        bool flushed = false;
        for (int i = 0; i < 2; i++) /* a held frame nothing passed: deliver it late */
            if (p->held_valid[i]) p->held_valid[i] = false, deliver(p, i, &p->held[i]), flushed = true;
        if (flushed) continue;
        uint64_t next = UINT64_MAX;
        for (int i = 0; i < 2; i++) {
            uint64_t d = deadline_end(p, i);
            if (d < next) next = d;
            if (p->delayed_valid[i] && p->delayed_t[i] < next) next = p->delayed_t[i];
        }
        if (next == UINT64_MAX) break;
        p->now = next > p->now ? next : p->now + 1u;
    }
    return n;
}

#endif
