/* SPDX-License-Identifier: MIT */
/* A protocol node on a CAN bus (see qshade/proto.h): qs_proto_node behind a qs_isotp link. */
#include "qshade/proto.h"
#include "proto_wire.h"

qs_err qs_proto_isotp_cfg(qs_isotp_cfg *c, uint8_t node_id, bool node)
{
    if (!c) return QS_EINVAL;
    if (node_id == 0u || node_id > QS_PROTO_NODE_MAX) return QS_ERANGE;
    uint32_t req = QS_PROTO_ID_REQ(node_id), resp = QS_PROTO_ID_RESP(node_id);
    qs_isotp_cfg_default(c, node ? resp : req, node ? req : resp);
    return QS_OK;
}

qs_err qs_node_init(qs_node *n, const qs_node_cfg *cfg)
{
    if (!n || !cfg) return QS_EINVAL;
    if (cfg->node_id == 0u || cfg->node_id > QS_PROTO_NODE_MAX) return QS_ERANGE;
    qs_isotp_cfg ic;
    qs_wire_copy(&ic, &cfg->isotp, sizeof ic); /* no struct copy: it may call memcpy */
    ic.tx_id = QS_PROTO_ID_RESP(cfg->node_id);
    ic.rx_id = QS_PROTO_ID_REQ(cfg->node_id);
    ic.ext_id = false;
    qs_err e = qs_proto_node_init(&n->proto, &cfg->proto);
    if (e == QS_OK) e = qs_isotp_init(&n->link, &ic, cfg->can, cfg->rx_buf, cfg->rx_bytes);
    return e;
}

/* Turn link events into protocol work: errors become ERROR replies, a message is applied. */
static void events(qs_node *n, qs_isotp_ev ev)
{
    if (ev.flags & QS_ISOTP_EV_RX_ABORT) qs_proto_node_transport_error(&n->proto, (qs_isotp_reason)ev.rx_abort);
    if (ev.flags & QS_ISOTP_EV_IGNORED) qs_proto_node_transport_error(&n->proto, (qs_isotp_reason)ev.ignored);
    if (ev.flags & QS_ISOTP_EV_TX_ABORT) n->proto.stats.transport_errors++; /* reply lost */
    if (ev.flags & QS_ISOTP_EV_RX_DONE) (void)qs_proto_node_handle(&n->proto, n->link.rx_buf, ev.rx_len);
}

/* Start the pending reply when the link is free and push its first frame out. */
static void send_replies(qs_node *n, uint64_t now_us)
{
    for (int round = 0; round < 2; round++) { /* a reply, then one more if errors came up */
        if (!qs_isotp_tx_idle(&n->link)) return;
        size_t len = qs_proto_node_take_reply(&n->proto, n->tx, sizeof n->tx);
        if (len == 0u || qs_isotp_send(&n->link, n->tx, len) != QS_OK) return;
        events(n, qs_isotp_poll(&n->link, now_us));
    }
}

void qs_node_on_frame(qs_node *n, const qs_can_frame *f, uint64_t now_us)
{
    if (!n || !f) return;
    events(n, qs_isotp_on_frame(&n->link, f, now_us));
    send_replies(n, now_us);
}

void qs_node_poll(qs_node *n, uint64_t now_us)
{
    if (!n) return;
    events(n, qs_isotp_poll(&n->link, now_us));
    send_replies(n, now_us);
}

uint64_t qs_node_deadline(const qs_node *n)
{
    if (!n) return UINT64_MAX;
    if (n->proto.reply_len > n->proto.reply_hdr && qs_isotp_tx_idle(&n->link)) return 0u;
    return qs_isotp_deadline(&n->link);
}
