/* SPDX-License-Identifier: MIT */
/* hal/linux/qshade_linux.h - Linux backends for the qshade HAL (qshade/hal.h).
 *
 *   SPI  : spidev (/dev/spidevB.C) through SPI_IOC_MESSAGE, chunked to spidev's bufsiz
 *          (read from /sys/module/spidev/parameters/bufsiz, 4096 if unreadable).
 *   GPIO : libgpiod 1.6 (the v1 API Debian 12 ships). libgpiod 2.x is NOT supported
 *          (different, request-based API); building against 2.x fails with an #error.
 *   time : clock_gettime(CLOCK_MONOTONIC) / nanosleep.
 *   CAN  : SocketCAN raw sockets (classic and FD, filters, error frames, bus-off), and the
 *          kernel's CAN_ISOTP socket as an alternative to the library's ISO-TP.
 *
 * No heap: the caller owns the state structs. Open functions either succeed completely or
 * leave nothing open (no partial state). On failure they return a qs_err and, if `why` is
 * given, write a one-line human-readable reason (errno text, path, line) into it. Close is
 * safe on a zeroed or already-closed struct. The qs_hal_* tables filled by open point into
 * the state struct: it must outlive them and must not be moved. */
#ifndef QSHADE_HAL_LINUX_H
#define QSHADE_HAL_LINUX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "qshade/err.h"
#include "qshade/hal.h"

#define QS_LINUX_WHY_LEN 160

/* ---- SPI (spidev) ---------------------------------------------------------------------- */
typedef struct {
    int fd;            /* -1 when closed */
    uint32_t hz;       /* speed_hz per transfer */
    uint8_t mode;      /* SPI mode 0..3 */
    size_t bufsiz;     /* max bytes per spi_ioc_transfer */
    uint64_t bytes;    /* bytes written since open (counters, for tests and --fps) */
    uint64_t transfers;/* SPI_IOC_MESSAGE ioctls issued since open */
} qs_linux_spi;

/* Open dev (e.g. "/dev/spidev0.0"), set mode 0, 8 bits per word, max speed hz.
 * QS_EIO (missing device, permission, ioctl failure: see why), QS_EINVAL (NULL args). */
qs_err qs_linux_spi_open(qs_linux_spi *s, const char *dev, uint32_t hz, qs_hal_spi *out,
                         char why[QS_LINUX_WHY_LEN]);
void qs_linux_spi_close(qs_linux_spi *s);
/* spidev's bufsiz as the backend reads it (sysfs, else 4096). */
size_t qs_linux_spidev_bufsiz(void);

/* ---- GPIO (libgpiod 1.6) ----------------------------------------------------------------- */
typedef struct {
    void *chip;                     /* struct gpiod_chip *, NULL when closed */
    void *line[QS_GPIO_COUNT];      /* struct gpiod_line *, NULL if absent */
    bool level[QS_GPIO_COUNT];      /* last driven level of outputs */
} qs_linux_gpio;

/* Open chip (a name "gpiochip0", or a path "/dev/gpiochip0"), and request the lines given by
 * offset in lines[] (-1 = absent; index by qs_gpio_line) with consumer "qshade":
 * DC, RESET (initial 1 = not in reset), BACKLIGHT (initial 0), CS (initial 1) as outputs,
 * TE as input. On any failure (missing chip, line busy, permission, offset out of range)
 * every line already requested is released and the chip closed. set() on an absent line
 * returns QS_ENOTSUP. */
qs_err qs_linux_gpio_open(qs_linux_gpio *g, const char *chip, const int lines[QS_GPIO_COUNT],
                          qs_hal_gpio *out, char why[QS_LINUX_WHY_LEN]);
void qs_linux_gpio_close(qs_linux_gpio *g); /* releases the lines (they return to their pull) */

/* ---- time ------------------------------------------------------------------------------- */
/* Fill a qs_hal_time using CLOCK_MONOTONIC and nanosleep (restarted on EINTR). No state. */
void qs_linux_time_init(qs_hal_time *out);

/* ---- CAN (SocketCAN raw socket, classic and FD) -------------------------------------------- */
#define QS_LINUX_CAN_MAX_FILTERS 8

/* Controller state as the error frames report it (CAN_ERR_CRTL / CAN_ERR_BUSOFF). */
typedef enum {
    QS_LINUX_CAN_ACTIVE = 0,   /* no error frame seen, or CAN_ERR_CRTL_ACTIVE / restarted */
    QS_LINUX_CAN_WARNING = 1,  /* an error counter reached 96 */
    QS_LINUX_CAN_PASSIVE = 2,  /* an error counter reached 128 */
    QS_LINUX_CAN_BUS_OFF = 3   /* CAN_ERR_BUSOFF: the controller left the bus */
} qs_linux_can_state;

typedef struct {
    bool fd;             /* CAN_RAW_FD_FRAMES: send and receive CAN FD frames (needs mtu 72) */
    bool recv_own;       /* CAN_RAW_RECV_OWN_MSGS: also receive the frames this socket sent */
    bool no_loopback;    /* CAN_RAW_LOOPBACK off: other sockets of this host do not see ours */
    bool errors;         /* receive error frames (CAN_ERR_MASK): ERR frames, state, bus-off */
    uint32_t rcvbuf;     /* socket receive buffer in bytes, 0 = 2 MiB (SO_RCVBUFFORCE as root,
                            else SO_RCVBUF up to net.core.rmem_max): an ISO-TP burst with BS 0
                            on vcan arrives all at once (4095 bytes = 586 frames) */
    uint8_t n_filters;   /* 0 = every frame; else only frames matching one filter */
    struct { uint32_t id, mask; bool ext; } filter[QS_LINUX_CAN_MAX_FILTERS];
                         /* match: (frame id & mask) == (id & mask) and the same ID type */
} qs_linux_can_opts;

typedef struct {
    int fd;                      /* -1 when closed */
    bool fd_frames;              /* FD enabled on the socket */
    char ifname[16];
    qs_linux_can_state state;    /* from the last error frames */
    uint32_t last_err_class;     /* CAN_ERR_* class bits of the last error frame */
    uint8_t last_err_data[8];
    uint64_t tx_frames, rx_frames, err_frames, tx_full, bus_off_count;
    uint32_t rx_dropped;         /* frames the kernel dropped on a full receive queue (SO_RXQ_OVFL) */
} qs_linux_can;

/* Open a raw CAN socket on ifname ("can0", "vcan0") and fill out (send, recv). Errors
 * QS_EIO with why: no AF_CAN in this kernel ("modprobe can-raw"), no such interface, not a
 * CAN interface, interface down, permission; QS_ENOTSUP: fd asked but the interface's MTU is
 * not 72 ("ip link set IF mtu 72"); QS_EINVAL: NULLs, more than QS_LINUX_CAN_MAX_FILTERS.
 * opts NULL = classic, no filters, no error frames. Never blocks afterwards:
 *   send: QS_ENOSPC when the socket's queue is full (ENOBUFS/EAGAIN), QS_EIO when the
 *         controller is bus-off or the device is down (ENETDOWN), QS_EINVAL for an FD frame
 *         on a classic socket or a bad length;
 *   recv: an error frame comes out as a frame with QS_CAN_FLAG_ERR (id = the CAN_ERR_* class
 *         bits, data = the 8 error bytes) after updating state; QS_EIO for a socket failure
 *         and once for every bus-off error frame (the frame is still returned, *got = true). */
qs_err qs_linux_can_open(qs_linux_can *c, const char *ifname, const qs_linux_can_opts *opts,
                         qs_hal_can *out, char why[QS_LINUX_WHY_LEN]);
void qs_linux_can_close(qs_linux_can *c);
/* One line describing an error frame (class bits and state, e.g. "bus-off", "controller:
 * rx-passive", "ack"), into buf. Returns buf. */
const char *qs_linux_can_err_text(const qs_can_frame *f, char *buf, size_t cap);
const char *qs_linux_can_state_name(qs_linux_can_state s);

/* ---- ISO-TP through the kernel's CAN_ISOTP socket ------------------------------------------- */
typedef struct {
    bool fd;             /* send CAN FD frames (ll: mtu 72, tx_dl below) */
    bool brs;            /* bit-rate switch on FD frames */
    uint8_t tx_dl;       /* 8, or with fd 12..64 (0 = 8, or 64 with fd) */
    bool pad;            /* pad sent frames (CAN_ISOTP_TX_PADDING) with 0xCC */
    bool ext_id;         /* 29-bit IDs */
    uint8_t bs;          /* block size the receiver asks for in its FC */
    uint8_t stmin;       /* STmin code the receiver asks for (0x00-0x7F ms, 0xF1-0xF9 100-900 us) */
    bool wait_tx_done;   /* write() returns after the last frame left (CAN_ISOTP_WAIT_TX_DONE) */
} qs_linux_isotp_opts;

typedef struct {
    int fd;              /* -1 when closed */
    uint32_t tx_id, rx_id;
    uint64_t tx_msgs, rx_msgs, rx_errors;
} qs_linux_isotp;

/* Open a CAN_ISOTP socket sending on tx_id and receiving on rx_id over ifname. QS_EIO with why
 * (no can-isotp module: "modprobe can-isotp", no interface, ...), QS_EINVAL for NULL or bad
 * options. opts NULL = classic, BS 0, STmin 0. */
qs_err qs_linux_isotp_open(qs_linux_isotp *s, const char *ifname, uint32_t tx_id, uint32_t rx_id,
                           const qs_linux_isotp_opts *opts, char why[QS_LINUX_WHY_LEN]);
/* Send one message of len 1..(the kernel's limit, 4095 or more) bytes; blocks until the kernel
 * took it (or sent it, wait_tx_done). QS_EIO (with the kernel's reason in *reason:
 * qs_isotp_reason, e.g. TIMEOUT_BS for ECOMM), QS_ERANGE for a length the kernel refuses. */
qs_err qs_linux_isotp_send(qs_linux_isotp *s, const uint8_t *buf, size_t len, uint8_t *reason);
/* Wait up to timeout_ms (-1 forever) for one message: *len = its length (0 on a timeout,
 * QS_OK). A transport error the kernel reports (wrong SN, N_Cr timeout, too long for buf) is
 * QS_EPROTO with *reason a qs_isotp_reason. EINTR: QS_OK with *len = 0. */
qs_err qs_linux_isotp_recv(qs_linux_isotp *s, uint8_t *buf, size_t cap, size_t *len,
                           int timeout_ms, uint8_t *reason);
void qs_linux_isotp_close(qs_linux_isotp *s);
/* A kernel ISO-TP errno (EILSEQ, ETIMEDOUT, ECOMM, EMSGSIZE, EBADMSG, ...) as qs_isotp_reason. */
uint8_t qs_linux_isotp_errno_reason(int err);

#endif
