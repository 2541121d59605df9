/* SPDX-License-Identifier: MIT */
/* hal/linux: ISO-TP through the kernel's CAN_ISOTP socket (qshade_linux.h): the kernel does
 * the segmentation, flow control and timers; the caller exchanges whole messages. */
#define _DEFAULT_SOURCE
#include "qshade_linux.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>
#include <linux/can.h>
#include <linux/can/isotp.h>

#include "qshade/isotp.h"

#ifndef SOL_CAN_ISOTP
#define SOL_CAN_ISOTP (SOL_CAN_BASE + CAN_ISOTP)
#endif

uint8_t qs_linux_isotp_errno_reason(int err)
{
    switch (err) {
    case EILSEQ: return QS_ISOTP_R_WRONG_SN;     /* CF with the wrong sequence number */
    case ETIMEDOUT: return QS_ISOTP_R_TIMEOUT_CR; /* rx: no CF within N_Cr */
    case ECOMM: return QS_ISOTP_R_TIMEOUT_BS;     /* tx: no FC within N_Bs */
    case EMSGSIZE: return QS_ISOTP_R_OVERFLOW;    /* too long for the buffer / FC OVFLW */
    case EOVERFLOW: return QS_ISOTP_R_WFT_OVRN;   /* too many FC WAIT */
    case EBADMSG: return QS_ISOTP_R_FC_FS;        /* bad FC flow status, or padding check */
    default: return QS_ISOTP_R_SEND;
    }
}

static void why2(char *why, const char *a, const char *b)
{
    if (why) snprintf(why, QS_LINUX_WHY_LEN, "%s: %s", a, b);
}

qs_err qs_linux_isotp_open(qs_linux_isotp *s, const char *ifname, uint32_t tx_id, uint32_t rx_id,
                           const qs_linux_isotp_opts *opts, char why[QS_LINUX_WHY_LEN])
{
    if (why) why[0] = '\0';
    if (!s || !ifname) {
        why2(why, "isotp", "bad arguments");
        return QS_EINVAL;
    }
    memset(s, 0, sizeof *s);
    s->fd = -1;
    qs_linux_isotp_opts o;
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    uint8_t tx_dl = o.tx_dl ? o.tx_dl : (o.fd ? 64 : 8);
    if ((!o.fd && tx_dl != 8) || tx_dl < 8 || tx_dl > 64 || qs_can_fd_len(tx_dl) != tx_dl ||
        (o.stmin > 0x7F && (o.stmin < 0xF1 || o.stmin > 0xF9)) || strlen(ifname) >= IFNAMSIZ || tx_id == rx_id) {
        why2(why, ifname, "bad ISO-TP options (tx_dl, stmin, IDs)");
        return QS_EINVAL;
    }
    int fd = socket(PF_CAN, SOCK_DGRAM | SOCK_CLOEXEC, CAN_ISOTP);
    if (fd < 0) {
        int e = errno;
        why2(why, "CAN_ISOTP socket",
             e == EPROTONOSUPPORT || e == EAFNOSUPPORT ? "this kernel has no ISO-TP sockets (modprobe can-isotp)"
                                                       : strerror(e));
        return QS_EIO;
    }
    struct can_isotp_options io;
    memset(&io, 0, sizeof io);
    io.flags = o.pad ? CAN_ISOTP_TX_PADDING : 0;
    if (o.wait_tx_done) io.flags |= CAN_ISOTP_WAIT_TX_DONE;
    io.txpad_content = 0xCC;
    io.rxpad_content = 0xCC;
    io.frame_txtime = CAN_ISOTP_FRAME_TXTIME_ZERO; /* no artificial gap between CFs */
    struct can_isotp_fc_options fc = {o.bs, o.stmin, 0};
    struct can_isotp_ll_options ll;
    memset(&ll, 0, sizeof ll);
    ll.mtu = o.fd ? CANFD_MTU : CAN_MTU;
    ll.tx_dl = tx_dl;
    ll.tx_flags = o.fd && o.brs ? CANFD_BRS : 0;
    if (setsockopt(fd, SOL_CAN_ISOTP, CAN_ISOTP_OPTS, &io, sizeof io) < 0 ||
        setsockopt(fd, SOL_CAN_ISOTP, CAN_ISOTP_RECV_FC, &fc, sizeof fc) < 0 ||
        setsockopt(fd, SOL_CAN_ISOTP, CAN_ISOTP_LL_OPTS, &ll, sizeof ll) < 0) {
        why2(why, "CAN_ISOTP setsockopt", strerror(errno));
        close(fd);
        return QS_EIO;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        int e = errno;
        if (why)
            snprintf(why, QS_LINUX_WHY_LEN, "%s: %s", ifname,
                     e == ENODEV ? "no such interface (ip link add dev IF type vcan, or check the driver)" : strerror(e));
        close(fd);
        return QS_EIO;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    uint32_t m = o.ext_id ? CAN_EFF_MASK : CAN_SFF_MASK, f = o.ext_id ? CAN_EFF_FLAG : 0;
    addr.can_addr.tp.tx_id = (tx_id & m) | f;
    addr.can_addr.tp.rx_id = (rx_id & m) | f;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        int e = errno;
        why2(why, ifname, e == EINVAL && o.fd ? "bind refused (CAN FD on an interface with MTU 16?)" : strerror(e));
        close(fd);
        return QS_EIO;
    }
    s->fd = fd;
    s->tx_id = tx_id, s->rx_id = rx_id;
    return QS_OK;
}

qs_err qs_linux_isotp_send(qs_linux_isotp *s, const uint8_t *buf, size_t len, uint8_t *reason)
{
    if (reason) *reason = 0;
    if (!s || s->fd < 0 || !buf) return QS_EINVAL;
    if (!len) return QS_ERANGE;
    for (;;) {
        ssize_t w = write(s->fd, buf, len);
        if (w == (ssize_t)len) {
            s->tx_msgs++;
            return QS_OK;
        }
        if (w < 0 && errno == EINTR) continue;
        int e = w < 0 ? errno : EIO;
        if (e == EINVAL || (e == EMSGSIZE && len > QS_ISOTP_FF_DL_MAX_12BIT)) return QS_ERANGE; /* beyond the kernel's max_pdu */
        if (reason) *reason = e == EMSGSIZE ? QS_ISOTP_R_FC_OVFLW : qs_linux_isotp_errno_reason(e);
        return QS_EIO;
    }
}

qs_err qs_linux_isotp_recv(qs_linux_isotp *s, uint8_t *buf, size_t cap, size_t *len,
                           int timeout_ms, uint8_t *reason)
{
    if (reason) *reason = 0;
    if (len) *len = 0;
    if (!s || s->fd < 0 || !buf || !len) return QS_EINVAL;
    struct pollfd p = {s->fd, POLLIN, 0};
    int r = poll(&p, 1, timeout_ms);
    if (r < 0) return errno == EINTR ? QS_OK : QS_EIO;
    if (r == 0) return QS_OK;
    ssize_t n = recv(s->fd, buf, cap, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
        int e = errno;
        if (e == EAGAIN || e == EINTR) return QS_OK;
        s->rx_errors++;
        if (reason) *reason = qs_linux_isotp_errno_reason(e);
        return QS_EPROTO;
    }
    if ((size_t)n > cap) { /* MSG_TRUNC: the true length; the message did not fit */
        s->rx_errors++;
        if (reason) *reason = QS_ISOTP_R_OVERFLOW;
        return QS_EPROTO;
    }
    s->rx_msgs++;
    *len = (size_t)n;
    return QS_OK;
}

void qs_linux_isotp_close(qs_linux_isotp *s)
{
    if (!s) return;
    if (s->fd >= 0) close(s->fd);
    s->fd = -1;
}
