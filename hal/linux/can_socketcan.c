/* SPDX-License-Identifier: MIT */
/* hal/linux: CAN through a SocketCAN raw socket (qshade_linux.h). Classic and FD frames,
 * acceptance filters, error frames decoded into a controller state, bus-off reported. */
#define _DEFAULT_SOURCE
#include "qshade_linux.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include "qshade/isotp.h"

static void set_why(char *why, const char *fmt, const char *a, const char *b)
{
    if (why) snprintf(why, QS_LINUX_WHY_LEN, fmt, a, b);
}

const char *qs_linux_can_state_name(qs_linux_can_state s)
{
    switch (s) {
    case QS_LINUX_CAN_ACTIVE: return "error-active";
    case QS_LINUX_CAN_WARNING: return "error-warning";
    case QS_LINUX_CAN_PASSIVE: return "error-passive";
    case QS_LINUX_CAN_BUS_OFF: return "bus-off";
    }
    return "?";
}

/* state change of a CAN_ERR_CRTL error frame (data[1]), or of CAN_ERR_BUSOFF / RESTARTED */
static void track_state(qs_linux_can *c, uint32_t cls, const uint8_t *d)
{
    if (cls & CAN_ERR_BUSOFF) {
        c->state = QS_LINUX_CAN_BUS_OFF;
        c->bus_off_count++;
        return;
    }
    if (cls & CAN_ERR_RESTARTED) c->state = QS_LINUX_CAN_ACTIVE;
    if (cls & CAN_ERR_CRTL) {
        uint8_t s = d[1];
        if (s & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) c->state = QS_LINUX_CAN_PASSIVE;
        else if (s & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) c->state = QS_LINUX_CAN_WARNING;
        else if (s & CAN_ERR_CRTL_ACTIVE) c->state = QS_LINUX_CAN_ACTIVE;
    }
}

static qs_err raw_send(void *ctx, const qs_can_frame *f)
{
    qs_linux_can *c = ctx;
    if (!c || c->fd < 0 || !f) return QS_EINVAL;
    bool fd = (f->flags & QS_CAN_FLAG_FD) != 0;
    if ((fd && (!c->fd_frames || f->len > 64 || qs_can_fd_len(f->len) != f->len)) || (!fd && f->len > 8) ||
        (f->flags & QS_CAN_FLAG_ERR))
        return QS_EINVAL;
    struct canfd_frame fr;
    memset(&fr, 0, sizeof fr);
    fr.can_id = (f->flags & QS_CAN_FLAG_EXT) ? ((f->id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f->id & CAN_SFF_MASK);
    fr.len = f->len;
    if (fd) fr.flags = (uint8_t)(((f->flags & QS_CAN_FLAG_BRS) ? CANFD_BRS : 0) | CANFD_FDF);
    memcpy(fr.data, f->data, f->len);
    size_t n = fd ? CANFD_MTU : CAN_MTU;
    ssize_t w = send(c->fd, &fr, n, MSG_DONTWAIT);
    if (w == (ssize_t)n) {
        c->tx_frames++;
        return QS_OK;
    }
    if (w < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
        c->tx_full++;
        return QS_ENOSPC;
    }
    return QS_EIO;
}

static qs_err raw_recv(void *ctx, qs_can_frame *f, bool *got)
{
    qs_linux_can *c = ctx;
    if (!got) return QS_EINVAL;
    *got = false;
    if (!c || c->fd < 0 || !f) return QS_EINVAL;
    struct canfd_frame fr;
    ssize_t r;
    for (;;) {
        union { char buf[CMSG_SPACE(sizeof(uint32_t))]; struct cmsghdr align; } ctl;
        struct iovec iov = {&fr, sizeof fr};
        struct msghdr mh;
        memset(&mh, 0, sizeof mh);
        mh.msg_iov = &iov, mh.msg_iovlen = 1;
        mh.msg_control = ctl.buf, mh.msg_controllen = sizeof ctl.buf;
        r = recvmsg(c->fd, &mh, MSG_DONTWAIT);
        if (r >= 0)
            for (struct cmsghdr *cm = CMSG_FIRSTHDR(&mh); cm; cm = CMSG_NXTHDR(&mh, cm))
                if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SO_RXQ_OVFL)
                    memcpy(&c->rx_dropped, CMSG_DATA(cm), sizeof c->rx_dropped);
        if (r < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK) return QS_OK;
            if (errno == EINTR) continue;
            return QS_EIO;
        }
        if (r != CAN_MTU && r != CANFD_MTU) return QS_EIO; /* not a CAN frame: cannot happen */
        break;
    }
    memset(f, 0, sizeof *f);
    c->rx_frames++;
    if (fr.can_id & CAN_ERR_FLAG) {
        uint32_t cls = fr.can_id & CAN_ERR_MASK;
        f->id = cls;
        f->len = 8;
        f->flags = QS_CAN_FLAG_ERR;
        memcpy(f->data, fr.data, 8);
        c->err_frames++;
        c->last_err_class = cls;
        memcpy(c->last_err_data, fr.data, 8);
        track_state(c, cls, fr.data);
        *got = true;
        return (cls & CAN_ERR_BUSOFF) ? QS_EIO : QS_OK;
    }
    if (fr.can_id & CAN_RTR_FLAG) { /* no RTR in ISO-TP: give it as a zero-length frame */
        fr.len = 0;
    }
    f->id = (fr.can_id & CAN_EFF_FLAG) ? (fr.can_id & CAN_EFF_MASK) : (fr.can_id & CAN_SFF_MASK);
    if (fr.can_id & CAN_EFF_FLAG) f->flags |= QS_CAN_FLAG_EXT;
    size_t len = fr.len;
    if (len > 64) len = 64;
    if (len > 8 && qs_can_fd_len(len) != len) len = qs_can_fd_len(len); /* the kernel keeps lengths valid */
    f->len = (uint8_t)len;
    memcpy(f->data, fr.data, len);
    /* a CANFD_MTU-sized read is a CAN FD frame (classic frames come as CAN_MTU) */
    if (r == CANFD_MTU) {
        f->flags |= QS_CAN_FLAG_FD;
        if (fr.flags & CANFD_BRS) f->flags |= QS_CAN_FLAG_BRS;
    }
    *got = true;
    return QS_OK;
}

qs_err qs_linux_can_open(qs_linux_can *c, const char *ifname, const qs_linux_can_opts *opts,
                         qs_hal_can *out, char why[QS_LINUX_WHY_LEN])
{
    if (why) why[0] = '\0';
    if (!c || !ifname || !out) {
        set_why(why, "%s%s", "bad arguments", "");
        return QS_EINVAL;
    }
    memset(c, 0, sizeof *c);
    c->fd = -1;
    qs_linux_can_opts o;
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    if (o.n_filters > QS_LINUX_CAN_MAX_FILTERS) {
        set_why(why, "%s%s", "too many CAN filters", "");
        return QS_EINVAL;
    }
    if (strlen(ifname) >= IFNAMSIZ) {
        set_why(why, "%s: %s", ifname, "interface name too long");
        return QS_EINVAL;
    }
    int s = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (s < 0) {
        int e = errno;
        if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
            set_why(why, "%s%s", "this kernel has no SocketCAN raw sockets (AF_CAN): modprobe can can-raw", "");
        else
            set_why(why, "CAN socket: %s%s", strerror(e), "");
        return QS_EIO;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
        int e = errno;
        if (e == ENODEV)
            set_why(why, "%s: no such interface (ip link add dev %s type vcan, or check the driver)", ifname, ifname);
        else
            set_why(why, "%s: %s", ifname, strerror(e));
        close(s);
        return QS_EIO;
    }
    int ifindex = ifr.ifr_ifindex;
    /* a CAN interface has an MTU of 16 (classic) or 72 (FD) */
    if (ioctl(s, SIOCGIFMTU, &ifr) == 0) {
        if (ifr.ifr_mtu != CAN_MTU && ifr.ifr_mtu != CANFD_MTU) {
            set_why(why, "%s: not a CAN interface%s", ifname, "");
            close(s);
            return QS_EIO;
        }
        if (o.fd && ifr.ifr_mtu != CANFD_MTU) {
            set_why(why, "%s: CAN FD needs MTU 72 (ip link set %s mtu 72, or a CAN FD controller)", ifname, ifname);
            close(s);
            return QS_ENOTSUP;
        }
    }
    memset(&ifr, 0, sizeof ifr);
    strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
    if (ioctl(s, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
        set_why(why, "%s: interface is down (ip link set %s up)", ifname, ifname);
        close(s);
        return QS_EIO;
    }
    int one = 1, zero = 0;
    if (o.fd && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) < 0) {
        set_why(why, "%s: CAN_RAW_FD_FRAMES: %s", ifname, strerror(errno));
        close(s);
        return QS_ENOTSUP;
    }
    if (o.recv_own && setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof one) < 0) goto sockopt;
    if (o.no_loopback && setsockopt(s, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &zero, sizeof zero) < 0) goto sockopt;
    int rb = (int)(o.rcvbuf ? o.rcvbuf : 2u << 20);
    if (setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &rb, sizeof rb) < 0) (void)setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rb, sizeof rb);
    (void)setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one); /* drop counter: optional */
    if (o.errors) {
        can_err_mask_t m = CAN_ERR_MASK;
        if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, sizeof m) < 0) goto sockopt;
    }
    if (o.n_filters) {
        struct can_filter flt[QS_LINUX_CAN_MAX_FILTERS];
        for (unsigned i = 0; i < o.n_filters; i++) {
            bool ext = o.filter[i].ext;
            uint32_t idm = ext ? CAN_EFF_MASK : CAN_SFF_MASK;
            flt[i].can_id = (o.filter[i].id & idm) | (ext ? CAN_EFF_FLAG : 0);
            /* the EFF bit always in the mask: an 11-bit filter must not take 29-bit frames */
            flt[i].can_mask = (o.filter[i].mask & idm) | CAN_EFF_FLAG | CAN_RTR_FLAG;
        }
        if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, flt, (socklen_t)(o.n_filters * sizeof flt[0])) < 0)
            goto sockopt;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) {
        int e = errno;
        set_why(why, "%s: bind: %s", ifname, e == EPERM || e == EACCES ? "permission denied" : strerror(e));
        close(s);
        return QS_EIO;
    }
    c->fd = s;
    c->fd_frames = o.fd;
    snprintf(c->ifname, sizeof c->ifname, "%s", ifname);
    memset(out, 0, sizeof *out);
    out->ctx = c;
    out->send = raw_send;
    out->recv = raw_recv;
    return QS_OK;
sockopt:
    set_why(why, "%s: setsockopt: %s", ifname, strerror(errno));
    close(s);
    return QS_EIO;
}

void qs_linux_can_close(qs_linux_can *c)
{
    if (!c) return;
    if (c->fd >= 0) close(c->fd);
    c->fd = -1;
}

const char *qs_linux_can_err_text(const qs_can_frame *f, char *buf, size_t cap)
{
    if (!buf || !cap) return buf;
    buf[0] = '\0';
    if (!f) return buf;
    static const struct { uint32_t bit; const char *name; } cls[] = {
        {CAN_ERR_TX_TIMEOUT, "tx-timeout"}, {CAN_ERR_LOSTARB, "lost-arbitration"},
        {CAN_ERR_CRTL, "controller"},       {CAN_ERR_PROT, "protocol"},
        {CAN_ERR_TRX, "transceiver"},       {CAN_ERR_ACK, "no-ack"},
        {CAN_ERR_BUSOFF, "bus-off"},        {CAN_ERR_BUSERROR, "bus-error"},
        {CAN_ERR_RESTARTED, "restarted"}};
    size_t n = 0;
    for (size_t i = 0; i < sizeof cls / sizeof *cls; i++)
        if (f->id & cls[i].bit) {
            int w = snprintf(buf + n, cap - n, "%s%s", n ? "," : "", cls[i].name);
            if (w < 0 || (size_t)w >= cap - n) return buf;
            n += (size_t)w;
        }
    if (f->id & CAN_ERR_CRTL) {
        uint8_t s = f->data[1];
        const char *st = (s & CAN_ERR_CRTL_TX_PASSIVE) ? "tx-passive" : (s & CAN_ERR_CRTL_RX_PASSIVE) ? "rx-passive"
                       : (s & CAN_ERR_CRTL_TX_WARNING) ? "tx-warning" : (s & CAN_ERR_CRTL_RX_WARNING) ? "rx-warning"
                       : (s & CAN_ERR_CRTL_ACTIVE) ? "active" : (s & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) ? "overflow" : "unspecified";
        snprintf(buf + n, cap - n, ": %s", st);
    }
    if (!n) snprintf(buf, cap, "error frame 0x%08x", (unsigned)f->id);
    return buf;
}
