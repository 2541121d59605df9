/* SPDX-License-Identifier: MIT */
/* sim/bench/auth_node_image.c - the smallest Cortex-M application of a display node on CAN,
 * for sim/bench/auth_size.sh: a qs_node on its two CAN IDs (stub CAN driver: frames come from
 * and go to a volatile register stand-in), one 320x16 executor band, no mesh slots, no panel.
 * With QS_CFG_PROTO_AUTH 1 the node is authenticated: the key expanded at start
 * (qs_cmac_key_init), a store callback, the floor the store would have kept. The script links
 * it against the library built with QS_CFG_PROTO_AUTH 0 and 1; the difference of the two
 * images in flash and static RAM is what the authenticated mode costs such a node (only what
 * the node reaches: the client-side qs_auth_check_reply / _refusal are not linked). Linked,
 * not run. */
#include "qshade/proto.h"

#define BAND_ROWS 16

static uint8_t band[320 * BAND_ROWS * 3]; /* the default viewport's band in RGB888 */
static uint8_t rx_buf[4095];              /* the usual largest request (docs/protocol.md) */
static qs_exec ex;
static qs_node node;
static volatile uint32_t bus_reg; /* stands in for the CAN controller's registers */

static qs_err can_send(void *ctx, const qs_can_frame *f)
{
    (void)ctx;
    for (unsigned i = 0; i < f->len && i < sizeof f->data; i++) bus_reg = f->data[i];
    bus_reg = f->id;
    return QS_OK;
}

static qs_err can_recv(void *ctx, qs_can_frame *f, bool *got)
{
    (void)ctx;
    *got = (bus_reg & 1u) != 0u;
    if (!*got) return QS_OK;
    f->id = bus_reg & 0x7FFu;
    f->flags = 0u;
    f->len = (uint8_t)(bus_reg & 7u);
    for (unsigned i = 0; i < f->len; i++) f->data[i] = (uint8_t)bus_reg;
    return QS_OK;
}

#if QS_CFG_PROTO_AUTH
static qs_cmac_key key;
static qs_auth_cfg acfg;

static qs_err store(void *user, uint64_t value)
{
    (void)user;
    bus_reg = (uint32_t)value; /* stands in for a flash write */
    bus_reg = (uint32_t)(value >> 32);
    return QS_OK;
}
#endif

int main(void)
{
    static const qs_hal_can can = {0, can_send, can_recv};
    qs_node_cfg c;
    if (qs_exec_init(&ex, band, sizeof band, 0, BAND_ROWS) != QS_OK) return 1;
    c.proto.ex = &ex;
    c.proto.slots = 0;
    c.proto.n_slots = 0;
    c.proto.present = 0;
    c.proto.present_user = 0;
    c.proto.time = 0;
    c.proto.auth = 0;
    c.proto.auth_floor = 0u;
#if QS_CFG_PROTO_AUTH
    uint8_t k[16];
    for (unsigned i = 0; i < sizeof k; i++) k[i] = (uint8_t)bus_reg; /* from key storage */
    if (qs_cmac_key_init(&key, k) != QS_OK) return 1;
    acfg.key = &key;
    acfg.node_id = 5;
    acfg.tag_len = QS_AUTH_TAG_DEFAULT;
    acfg.reserve = QS_AUTH_RESERVE_DEFAULT;
    acfg.store = store;
    acfg.user = 0;
    c.proto.auth = &acfg;
    c.proto.auth_floor = bus_reg; /* the stored floor */
#endif
    if (qs_proto_isotp_cfg(&c.isotp, 5, true) != QS_OK) return 1;
    c.can = &can;
    c.node_id = 5;
    c.rx_buf = rx_buf;
    c.rx_bytes = sizeof rx_buf;
    if (qs_node_init(&node, &c) != QS_OK) return 1;
    for (uint64_t now = 0;; now += 100u) {
        qs_can_frame f;
        bool got = false;
        if (can_recv(0, &f, &got) == QS_OK && got) qs_node_on_frame(&node, &f, now);
        qs_node_poll(&node, now);
    }
}
