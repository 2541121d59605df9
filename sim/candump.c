/* SPDX-License-Identifier: MIT */
/* sim/candump.c - candump log parser/formatter, protocol printer and the simulated CAN node
 * (candump.h). */
#include "candump.h"

#include <stdlib.h>
#include <string.h>

#include "qshade/mesh.h"
#include "qshade/scene.h"

static int fail(char *err, size_t errlen, const char *msg)
{
    if (err && errlen) snprintf(err, errlen, "%s", msg);
    return -1;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* hex pairs with optional '.' separators, at most max bytes; -1 on a bad digit or too many */
static int parse_bytes(const char *p, const char *end, uint8_t *out, size_t max, size_t *n, const char **stop)
{
    *n = 0;
    while (p < end) {
        if (*p == '.') { p++; continue; }
        if (*p == '_') break; /* len8_dlc suffix */
        int h = hexval(*p);
        if (h < 0) return -1;
        if (p + 1 >= end || p[1] == '.' || p[1] == '_') return -2; /* odd number of digits */
        if (hexval(p[1]) < 0) return -1;
        if (*n >= max) return -3;
        out[(*n)++] = (uint8_t)(h << 4 | hexval(p[1]));
        p += 2;
    }
    *stop = p;
    return 0;
}

/* The CAN ID p..end (3 or 8 hex digits) into r->f.id and its flags (EXT, or ERR for an 8-digit
 * ID with bit 0x20000000: candump's way of printing CAN_ERR_FLAG). 0, or -1 with err. */
static int parse_id(const char *p, const char *end, qsim_candump_rec *r, char *err, size_t errlen)
{
    size_t idlen = (size_t)(end - p);
    if (idlen != 3 && idlen != 8) return fail(err, errlen, "CAN ID must have 3 (11-bit) or 8 (29-bit) hex digits");
    uint32_t id = 0;
    for (size_t i = 0; i < idlen; i++) {
        int h = hexval(p[i]);
        if (h < 0) return fail(err, errlen, "bad hex digit in the CAN ID");
        id = id << 4 | (uint32_t)h;
    }
    if (idlen == 3) {
        if (id > 0x7FF) return fail(err, errlen, "11-bit CAN ID beyond 7FF");
    } else {
        if (id > 0x3FFFFFFFu) return fail(err, errlen, "29-bit CAN ID beyond 1FFFFFFF (plus the error flag 20000000)");
        if (id & 0x20000000u) {
            r->f.flags |= QS_CAN_FLAG_ERR;
            id &= 0x1FFFFFFFu;
        } else {
            r->f.flags |= QS_CAN_FLAG_EXT;
        }
    }
    r->f.id = id;
    return 0;
}

static int parse_frame(const char *p, const char *end, qsim_candump_rec *r, char *err, size_t errlen)
{
    const char *hash = memchr(p, '#', (size_t)(end - p));
    if (!hash) return fail(err, errlen, "no '#' in the frame (want ID#DATA or ID##FLAGS DATA)");
    if (parse_id(p, hash, r, err, errlen) != 0) return -1;
    const char *d = hash + 1;
    size_t n = 0;
    const char *stop = end;
    int rc;
    if (d < end && *d == '#') { /* CAN FD */
        if (r->f.flags & QS_CAN_FLAG_ERR) return fail(err, errlen, "an error frame cannot be CAN FD");
        d++;
        int fl = d < end ? hexval(*d) : -1;
        if (fl < 0) return fail(err, errlen, "CAN FD frame without its flags digit (ID##F DATA)");
        d++;
        r->f.flags |= QS_CAN_FLAG_FD;
        if (fl & 1) r->f.flags |= QS_CAN_FLAG_BRS;
        rc = parse_bytes(d, end, r->f.data, 64, &n, &stop);
        if (rc == 0 && stop != end) return fail(err, errlen, "'_' DLC suffix in a CAN FD frame");
        if (rc == -3) return fail(err, errlen, "more than 64 data bytes");
        if (rc == 0 && qs_can_fd_len(n) != n) return fail(err, errlen, "not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)");
    } else if (d < end && (*d == 'R' || *d == 'r')) {
        r->rtr = true;
        if (d + 1 < end) {
            int l = hexval(d[1]);
            if (l < 0 || l > 8 || d + 2 != end) return fail(err, errlen, "bad remote frame (want ID#R or ID#R0..8)");
            r->f.len = (uint8_t)l;
        }
        return 1;
    } else {
        rc = parse_bytes(d, end, r->f.data, 8, &n, &stop);
        if (rc == -3) return fail(err, errlen, "more than 8 data bytes in a classic frame (CAN FD is ID##F DATA)");
        if (rc == 0 && stop != end) { /* _D: DLC 9..F of an 8-byte frame */
            if (n != 8 || stop + 2 != end || hexval(stop[1]) < 9) return fail(err, errlen, "bad '_' DLC suffix (only 8-byte frames, 9..F)");
        }
    }
    if (rc == -1) return fail(err, errlen, "bad hex digit in the data");
    if (rc == -2) return fail(err, errlen, "odd number of hex digits in the data");
    if ((r->f.flags & QS_CAN_FLAG_ERR) && n != 8) return fail(err, errlen, "an error frame has 8 data bytes");
    r->f.len = (uint8_t)n;
    return 1;
}

/* "(SECONDS.FRACTION)" q..e into rec; 0, or -1 with err */
static int parse_ts(const char *q, const char *e, qsim_candump_rec *rec, char *err, size_t errlen)
{
    q++; /* '(' */
    if (e - q < 2 || e[-1] != ')') return fail(err, errlen, "bad timestamp (want (SECONDS.FRACTION))");
    e--;
    uint64_t sec = 0, us = 0;
    int nd = 0, fd = 0;
    for (; q < e && *q != '.'; q++, nd++) {
        if (*q < '0' || *q > '9' || nd >= 12) return fail(err, errlen, "bad timestamp seconds");
        sec = sec * 10 + (uint64_t)(*q - '0');
    }
    if (!nd) return fail(err, errlen, "bad timestamp seconds");
    if (q < e) {
        q++;
        for (; q < e; q++, fd++) {
            if (*q < '0' || *q > '9') return fail(err, errlen, "bad timestamp fraction");
            if (fd < 6) us = us * 10 + (uint64_t)(*q - '0');
        }
        for (int k = fd; k < 6; k++) us *= 10;
    }
    rec->has_ts = true;
    rec->t_us = sec * 1000000u + us;
    return 0;
}

static bool tok_is(const char *t, const char *e, const char *s)
{
    size_t n = strlen(s);
    return (size_t)(e - t) == n && !memcmp(t, s, n);
}

/* next whitespace-separated token of *p..end: true with [*t, *te), *p moved past it */
static bool next_tok(const char **p, const char *end, const char **t, const char **te)
{
    const char *q = *p;
    while (q < end && (*q == ' ' || *q == '\t')) q++;
    if (q >= end) return false;
    *t = q;
    while (q < end && *q != ' ' && *q != '\t') q++;
    *te = q, *p = q;
    return true;
}

/* The rest of a plain candump line from the ID on: `ID [LEN] B0 B1 ..` (LEN one digit 0..8: a
 * classic frame; two digits 00..64: CAN FD), `ID [LEN] remote request`, data optionally
 * followed by candump -a's ASCII column ('...') or an error frame's ERRORFRAME. brs: candump
 * -x showed the bit-rate-switch flag. Bounded by the line: every byte is looked at once. */
static int parse_plain(const char *p, const char *end, bool brs, qsim_candump_rec *r, char *err, size_t errlen)
{
    const char *t, *te;
    if (!next_tok(&p, end, &t, &te) || parse_id(t, te, r, err, errlen) != 0) return -1;
    if (!next_tok(&p, end, &t, &te)) return fail(err, errlen, "no length field after the CAN ID");
    size_t nd = (size_t)(te - t) - 2;
    if (te - t < 3 || t[0] != '[' || te[-1] != ']' || nd > 2 || !(t[1] >= '0' && t[1] <= '9') ||
        (nd == 2 && !(t[2] >= '0' && t[2] <= '9')))
        return fail(err, errlen, "bad length field (want [0]..[8], or [00]..[64] for CAN FD)");
    unsigned n = nd == 1 ? (unsigned)(t[1] - '0') : (unsigned)(t[1] - '0') * 10u + (unsigned)(t[2] - '0');
    bool fd = nd == 2;
    if (!fd && n > 8) return fail(err, errlen, "classic frame longer than 8 bytes (CAN FD prints [NN])");
    if (fd && qs_can_fd_len(n) != n) return fail(err, errlen, "not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)");
    if (fd && (r->f.flags & QS_CAN_FLAG_ERR)) return fail(err, errlen, "an error frame cannot be CAN FD");
    if (brs && !fd) return fail(err, errlen, "bit rate switch (B) on a classic frame");
    const char *save = p;
    if (!fd && next_tok(&p, end, &t, &te) && tok_is(t, te, "remote")) {
        if (r->f.flags & QS_CAN_FLAG_ERR) return fail(err, errlen, "an error frame cannot be a remote frame");
        if (!next_tok(&p, end, &t, &te) || !tok_is(t, te, "request") || next_tok(&p, end, &t, &te))
            return fail(err, errlen, "bad remote frame (want ID [LEN] remote request)");
        r->rtr = true;
        r->f.len = (uint8_t)n;
        return 1;
    }
    p = save;
    unsigned got = 0;
    while (next_tok(&p, end, &t, &te)) {
        if (*t == '\'') break; /* candump -a: the bytes as ASCII, to the end of the line */
        if (tok_is(t, te, "ERRORFRAME") && (r->f.flags & QS_CAN_FLAG_ERR)) {
            if (next_tok(&p, end, &t, &te)) return fail(err, errlen, "text after ERRORFRAME");
            break;
        }
        if (got == n) return fail(err, errlen, "more data bytes than the length field says");
        int h = te - t == 2 ? hexval(t[0]) : -1, l = te - t == 2 ? hexval(t[1]) : -1;
        if (h < 0 || l < 0) return fail(err, errlen, "bad data byte (want two hex digits)");
        r->f.data[got++] = (uint8_t)(h << 4 | l);
    }
    if (got != n) return fail(err, errlen, "fewer data bytes than the length field says");
    if ((r->f.flags & QS_CAN_FLAG_ERR) && n != 8) return fail(err, errlen, "an error frame has 8 data bytes");
    if (fd) r->f.flags |= QS_CAN_FLAG_FD | (brs ? QS_CAN_FLAG_BRS : 0);
    r->f.len = (uint8_t)n;
    return 1;
}

int qsim_candump_parse_line(const char *line, size_t len, qsim_candump_rec *rec, char *err, size_t errlen)
{
    if (!line || !rec) return fail(err, errlen, "bad arguments");
    memset(rec, 0, sizeof *rec);
    while (len && (line[len - 1] == '\n' || line[len - 1] == '\r')) len--;
    if (len > QSIM_CANDUMP_MAX_LINE) return fail(err, errlen, "line too long");
    if (memchr(line, '\0', len)) return fail(err, errlen, "NUL byte in the line");
    /* the first 8 tokens (a plain line has more: its data, read by parse_plain) */
    const char *tok[8], *tend[8];
    int nt = 0;
    const char *p = line, *end = line + len;
    while (nt < 8 && next_tok(&p, end, &tok[nt], &tend[nt])) {
        if (nt == 0 && *tok[0] == '#') return 0; /* comment */
        nt++;
    }
    if (nt == 0) return 0;
    int i = *tok[0] == '(' ? 1 : 0;
    if (i && parse_ts(tok[0], tend[0], rec, err, errlen) != 0) return -1;
    /* plain candump output: [(TIME)] IFACE [RX|TX B|- E|-] ID [LEN] DATA.. (candump without -L;
     * -x adds the direction and the BRS / ESI flags) */
    int k = i + 1;
    bool brs = false;
    if (k + 3 < nt && (tok_is(tok[k], tend[k], "RX") || tok_is(tok[k], tend[k], "TX"))) {
        bool b = tok_is(tok[k + 1], tend[k + 1], "B"), e = tok_is(tok[k + 2], tend[k + 2], "E");
        if ((b || tok_is(tok[k + 1], tend[k + 1], "-")) && (e || tok_is(tok[k + 2], tend[k + 2], "-"))) brs = b, k += 3;
    }
    if (k + 1 < nt && *tok[k + 1] == '[' && !memchr(tok[k], '#', (size_t)(tend[k] - tok[k]))) {
        size_t il = (size_t)(tend[i] - tok[i]);
        if (il > 16 || memchr(tok[i], '#', il)) return fail(err, errlen, "bad interface name");
        memcpy(rec->ifname, tok[i], il);
        rec->ifname[il] = '\0';
        return parse_plain(tok[k], end, brs, rec, err, errlen);
    }
    /* candump -L: [(TIME)] [IFACE] FRAME [R|T] */
    if (nt > 5) return fail(err, errlen, "too many fields (want (TIME) IFACE FRAME)");
    int left = nt - i;
    /* trailing direction marker of candump -x logs: R (received) or T (sent) */
    if (left >= 2 && tend[nt - 1] - tok[nt - 1] == 1 && (*tok[nt - 1] == 'R' || *tok[nt - 1] == 'T')) left--;
    if (left == 2) {
        size_t il = (size_t)(tend[i] - tok[i]);
        if (il > 16 || memchr(tok[i], '#', il)) return fail(err, errlen, "bad interface name");
        memcpy(rec->ifname, tok[i], il);
        rec->ifname[il] = '\0';
        i++;
    } else if (left != 1) {
        return fail(err, errlen, left ? "too many fields (want (TIME) IFACE FRAME)" : "no frame after the timestamp");
    }
    return parse_frame(tok[i], tend[i], rec, err, errlen);
}

int qsim_candump_format(const qsim_candump_rec *r, char *buf, size_t cap)
{
    if (!r || !buf) return -1;
    size_t n = 0;
    int w;
#define PUT(...) do { w = snprintf(buf + n, cap - n, __VA_ARGS__); if (w < 0 || (size_t)w >= cap - n) return -1; n += (size_t)w; } while (0)
    if (!cap) return -1;
    buf[0] = '\0';
    if (r->has_ts) PUT("(%llu.%06llu) ", (unsigned long long)(r->t_us / 1000000u), (unsigned long long)(r->t_us % 1000000u));
    if (r->ifname[0]) PUT("%s ", r->ifname);
    if (r->f.flags & QS_CAN_FLAG_ERR) PUT("%08X#", (unsigned)(r->f.id | 0x20000000u));
    else if (r->f.flags & QS_CAN_FLAG_EXT) PUT("%08X#", (unsigned)r->f.id);
    else PUT("%03X#", (unsigned)r->f.id);
    if (r->rtr) {
        PUT("R");
        if (r->f.len) PUT("%u", r->f.len);
        return (int)n;
    }
    if (r->f.flags & QS_CAN_FLAG_FD) PUT("#%X", 4u | ((r->f.flags & QS_CAN_FLAG_BRS) ? 1u : 0u));
    for (unsigned k = 0; k < r->f.len && k < 64; k++) PUT("%02X", r->f.data[k]);
#undef PUT
    return (int)n;
}

/* ---- protocol printer ------------------------------------------------------------------ */
static double q4(int32_t v) { return v / 16.0; }
static double q16(int32_t v) { return v / 65536.0; }

static void print_req(FILE *out, const qs_proto_req *q)
{
    const qs_cmd *c = &q->u.cmd;
    switch (q->type) {
    case QS_PROTO_VIEWPORT: fprintf(out, " %ux%u", c->u.viewport.w, c->u.viewport.h); break;
    case QS_PROTO_FORMAT: fprintf(out, " %u", (unsigned)c->u.format); break;
    case QS_PROTO_CLEAR: case QS_PROTO_COLOR: fprintf(out, " %u %u %u", c->u.rgb[0], c->u.rgb[1], c->u.rgb[2]); break;
    case QS_PROTO_METHOD: fprintf(out, " %s", qs_method_name(c->u.method)); break;
    case QS_PROTO_LIGHT: case QS_PROTO_VIEW:
        fprintf(out, " %.4f %.4f %.4f", q16(c->u.dir[0]), q16(c->u.dir[1]), q16(c->u.dir[2]));
        break;
    case QS_PROTO_MATERIAL:
        fprintf(out, " ka %.4f kd %.4f ks %.4f n %u", q16(c->u.material.ka), q16(c->u.material.kd),
                q16(c->u.material.ks), (unsigned)c->u.material.n);
        break;
    case QS_PROTO_TRI:
        for (int k = 0; k < 3; k++)
            fprintf(out, " (%.4g,%.4g %u,%u,%u)", q4(c->u.tri[k].p.x_q4), q4(c->u.tri[k].p.y_q4), c->u.tri[k].rgb[0],
                    c->u.tri[k].rgb[1], c->u.tri[k].rgb[2]);
        break;
    case QS_PROTO_PTRI:
        for (int k = 0; k < 3; k++)
            fprintf(out, " (%.4g,%.4g n %d,%d,%d)", q4(c->u.ptri[k].p.x_q4), q4(c->u.ptri[k].p.y_q4), c->u.ptri[k].n[0],
                    c->u.ptri[k].n[1], c->u.ptri[k].n[2]);
        break;
    case QS_PROTO_MESH_BEGIN:
        fprintf(out, " slot %u size %u crc %08x", q->u.begin.slot, (unsigned)q->u.begin.size, (unsigned)q->u.begin.crc);
        break;
    case QS_PROTO_MESH_DATA:
        fprintf(out, " slot %u offset %u bytes %u", q->u.data.slot, (unsigned)q->u.data.offset, q->u.data.n);
        break;
    case QS_PROTO_MESH_COMMIT: fprintf(out, " slot %u", q->u.slot); break;
    case QS_PROTO_MESH_DRAW:
        fprintf(out, " slot %u cull %u flags %u t %.3f %.3f %.3f near %.3f far %.3f", q->u.draw.slot, q->u.draw.cull,
                q->u.draw.flags, q16(q->u.draw.mv.t[0]), q16(q->u.draw.mv.t[1]), q16(q->u.draw.mv.t[2]),
                q16(q->u.draw.near_q16), q16(q->u.draw.far_q16));
        break;
    case QS_PROTO_STATS: case QS_PROTO_RESET: fprintf(out, " flags %u", q->u.flags); break;
    case QS_PROTO_FRAME: fprintf(out, " id %u", q->u.frame.id); break;
    case QS_PROTO_PRESENT: fprintf(out, " frame %u messages %u", q->u.frame.id, q->u.frame.n_msgs); break;
    default: break;
    }
}

static void print_reply(FILE *out, const qs_proto_reply *r)
{
    switch (r->type) {
    case QS_PROTO_ACK: fprintf(out, " first_seq 0x%02x records %u", r->u.ack.first_seq, r->u.ack.n_records); break;
    case QS_PROTO_ERROR:
        fprintf(out, " seq 0x%02x index %u type %s err %s reason %s next_seq 0x%02x", r->u.error.seq, r->u.error.index,
                r->u.error.type ? qs_proto_type_name(r->u.error.type) : "-", qs_err_name((qs_err)r->u.error.err),
                qs_proto_reason_name(r->u.error.reason), r->u.error.next_seq);
        break;
    case QS_PROTO_STATS_REPLY: {
        const qs_proto_stats *s = &r->u.stats;
        fprintf(out, " frames %u tris %u ok %u bad %u transport %u dropped %u render_us last %u max %u total %u",
                (unsigned)s->frames, (unsigned)s->tris, (unsigned)s->msgs_ok, (unsigned)s->msgs_bad,
                (unsigned)s->transport_errors, (unsigned)s->replies_dropped, (unsigned)s->render_us_last,
                (unsigned)s->render_us_max, (unsigned)s->render_us_total);
        break;
    }
    case QS_PROTO_FLOOR: fprintf(out, " freshness floor %llu", (unsigned long long)r->u.floor); break;
    case QS_PROTO_AUTH_STATS: {
        const qs_proto_auth_stats *a = &r->u.auth;
        fprintf(out, " accepted %u malformed %u crc %u forged %u stale %u exhausted %u store_failed %u",
                (unsigned)a->accepted, (unsigned)a->malformed, (unsigned)a->crc, (unsigned)a->forged,
                (unsigned)a->stale, (unsigned)a->exhausted, (unsigned)a->store_failed);
        break;
    }
    default: break;
    }
}

static int print_reader(FILE *out, const char *indent, qs_proto_reader *start, bool reply);

int qsim_proto_print(FILE *out, const char *indent, const uint8_t *msg, size_t len, bool reply)
{
    if (!indent) indent = "";
    qs_proto_reader rd;
    uint8_t reason = 0;
    if (qs_proto_reader_init(&rd, msg, len, &reason) != QS_OK) {
        fprintf(out, "%sbad message (%zu bytes): %s\n", indent, len, qs_proto_reason_name(reason));
        return -1;
    }
    return print_reader(out, indent, &rd, reply);
}

int qsim_proto_print_records(FILE *out, const char *indent, const uint8_t *records, size_t len, bool reply)
{
    qs_proto_reader rd;
    if (qs_proto_reader_records(&rd, records, len) != QS_OK) return -1;
    return print_reader(out, indent ? indent : "", &rd, reply);
}

static int print_reader(FILE *out, const char *indent, qs_proto_reader *start, bool reply)
{
    qs_proto_reader rd = *start;
    for (;;) {
        qs_proto_rec rec;
        bool got = false;
        if (qs_proto_read(&rd, &rec, &got) != QS_OK) {
            fprintf(out, "%srecord cut off by the end of the message\n", indent);
            return -1;
        }
        if (!got) return 0;
        fprintf(out, "%s%s seq 0x%02x len %u", indent, qs_proto_type_name(rec.type), rec.seq, rec.len);
        if (reply) {
            qs_proto_reply r;
            if (qs_proto_decode_reply(&rec, &r) == QS_OK) print_reply(out, &r);
            else fprintf(out, " (not a valid reply record)");
        } else {
            qs_proto_req q;
            uint8_t why = 0;
            if (qs_proto_decode_req(&rec, &q, &why) == QS_OK) print_req(out, &q);
            else fprintf(out, " (refused: %s)", qs_proto_reason_name(why));
        }
        fputc('\n', out);
    }
}

/* ---- simulated node ---------------------------------------------------------------------- */
#define SIM_FRAME_BYTES ((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * 3u)
#define SIM_MAX_VERT 65536u

static qs_err sim_send(void *ctx, const qs_can_frame *f)
{
    qsim_can_node *n = ctx;
    n->tx_frames++;
    /* an SF or FF (PCI 0 or 1) of a data frame starts a reply: the link holds all of it now */
    const qs_isotp *l = &n->node.link;
    if (n->cfg.reply && f->len && (f->data[0] >> 4) <= 1u && l->tx_data && l->tx_len)
        n->cfg.reply(n->cfg.reply_user, l->tx_data, l->tx_len);
    if (n->cfg.tx) n->cfg.tx(n->cfg.tx_user, f);
    return QS_OK;
}
static qs_err sim_recv(void *ctx, qs_can_frame *f, bool *got)
{
    (void)ctx, (void)f;
    *got = false;
    return QS_OK;
}
static uint64_t sim_now(void *ctx) { return ((qsim_can_node *)ctx)->now_us; }
static void sim_delay(void *ctx, uint32_t us) { ((qsim_can_node *)ctx)->now_us += us; }
static qs_err sim_present(void *user, const qs_fb *fb)
{
    qsim_can_node *n = user;
    n->presents++;
    qs_err e = n->cfg.present ? n->cfg.present(n->cfg.present_user, fb) : QS_OK;
    if (e != QS_OK) return e;
    uint32_t bpp = qs_fb_bytes_per_px(fb->format);
    if (!bpp || !fb->pixels || !fb->band_rows) return QS_EINVAL;
    /* the bytes qs_fb_init requires of a band: its last row needs no padding */
    size_t bytes = (size_t)fb->pitch_bytes * (fb->band_rows - 1u) + (size_t)fb->width_px * bpp;
    if (bytes > n->shown_cap) {
        uint8_t *p = realloc(n->shown, bytes);
        if (!p) return QS_ENOSPC;
        n->shown = p, n->shown_cap = bytes;
    }
    memcpy(n->shown, fb->pixels, bytes);
    n->shown_fb = *fb;
    n->shown_fb.pixels = n->shown;
    n->shown_fb.write_count = NULL;
    n->shown_count++;
    return QS_OK;
}

void qsim_can_node_free(qsim_can_node *n)
{
    if (!n) return;
    free(n->frame), free(n->rx), free(n->scratch), free(n->zbuf), free(n->shown);
    for (unsigned i = 0; i < QS_CFG_PROTO_MAX_SLOTS; i++) free(n->slot_mem[i].buf);
    memset(n, 0, sizeof *n);
}

int qsim_can_node_init(qsim_can_node *n, const qsim_can_node_cfg *cfg, char *err, size_t errlen)
{
    if (!n || !cfg) return fail(err, errlen, "bad arguments");
    memset(n, 0, sizeof *n);
    n->cfg = *cfg;
    if (!n->cfg.rx_bytes) n->cfg.rx_bytes = QS_ISOTP_FF_DL_MAX_12BIT;
    if (!n->cfg.n_slots) n->cfg.n_slots = 4;
    if (!n->cfg.slot_bytes) n->cfg.slot_bytes = 1u << 20;
    if (n->cfg.n_slots > QS_CFG_PROTO_MAX_SLOTS || n->cfg.slot_bytes > 0xFFFFFFFFu)
        return fail(err, errlen, "too many mesh slots");
    n->frame = calloc(SIM_FRAME_BYTES, 1);
    n->rx = malloc(n->cfg.rx_bytes);
    n->scratch = malloc((size_t)SIM_MAX_VERT * QS_SCENE_VTX_BYTES);
    n->zbuf = malloc((size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM * sizeof *n->zbuf);
    bool ok = n->frame && n->rx && n->scratch && n->zbuf;
    for (unsigned i = 0; i < n->cfg.n_slots && ok; i++) {
        n->slot_mem[i].buf = malloc(n->cfg.slot_bytes);
        n->slot_mem[i].cap = (uint32_t)n->cfg.slot_bytes;
        ok = n->slot_mem[i].buf != NULL;
    }
    if (!ok) {
        qsim_can_node_free(n);
        return fail(err, errlen, "out of memory");
    }
    if (qs_exec_init(&n->ex, n->frame, SIM_FRAME_BYTES, 0, 0) != QS_OK ||
        qs_exec_set_scene_mem(&n->ex, n->scratch, (size_t)SIM_MAX_VERT * QS_SCENE_VTX_BYTES, n->zbuf,
                              (size_t)QS_FB_MAX_DIM * QS_FB_MAX_DIM) != QS_OK) {
        qsim_can_node_free(n);
        return fail(err, errlen, "executor init failed");
    }
    n->can.ctx = n, n->can.send = sim_send, n->can.recv = sim_recv;
    n->time.ctx = n, n->time.now_us = sim_now, n->time.delay_us = sim_delay;
    qs_node_cfg c;
    memset(&c, 0, sizeof c);
    c.proto.ex = &n->ex;
    c.proto.slots = n->slot_mem;
    c.proto.n_slots = n->cfg.n_slots;
    c.proto.present = sim_present;
    c.proto.present_user = n;
    c.proto.time = &n->time;
    qs_isotp_cfg_default(&c.isotp, 0, 0);
    c.isotp.fd = cfg->fd;
    c.isotp.brs = cfg->fd && cfg->brs;
    c.isotp.tx_dl = cfg->fd ? 64 : 8;
    c.isotp.bs = cfg->bs;
    c.isotp.stmin = cfg->stmin;
    c.can = &n->can;
    c.node_id = cfg->node_id;
    c.rx_buf = n->rx;
    c.rx_bytes = n->cfg.rx_bytes;
    c.proto.auth = cfg->auth;
    c.proto.auth_floor = cfg->auth_floor;
    qs_err e = qs_node_init(&n->node, &c);
    if (e != QS_OK) {
        qsim_can_node_free(n);
        if (err && errlen) snprintf(err, errlen, "node init: %s (node number 1..127, ISO-TP options)", qs_err_name(e));
        return -1;
    }
    return 0;
}

/* ---- replay ------------------------------------------------------------------------------ */
static qs_err sink_send(void *ctx, const qs_can_frame *f) { (void)ctx, (void)f; return QS_OK; }
static qs_err store_ignored(void *user, uint64_t v) { (void)user, (void)v; return QS_OK; }

static const char *const auth_reason_names[QS_AUTH_R_COUNT] = {"NONE", "MALFORMED", "CRC", "AUTH (forged)",
                                                               "EXHAUSTED", "STORE", "STALE (a replay)"};

/* An authenticated message: verified with the listener's key if it has one, then its records. */
static void print_authed(qsim_proto_listener *l, FILE *out, const uint8_t *m, size_t len, bool reply)
{
    const unsigned lo = len >= 5 ? (unsigned)m[1] | (unsigned)m[2] << 8 | (unsigned)m[3] << 16 | (unsigned)m[4] << 24 : 0;
    const uint8_t *rec = NULL;
    size_t rl = 0;
    qs_auth_reason why = QS_AUTH_R_NONE;
    if (!l->authed) {
        /* no key: where the records end depends on the tag length; 8 (the default) assumed */
        fprintf(out, "  authenticated (fresh_lo 0x%08x), NOT verified (no --key-file); records if the tag is 8 bytes:\n", lo);
        if (len >= QS_AUTH_MSG_MIN(QS_AUTH_TAG_DEFAULT))
            (void)qsim_proto_print_records(out, "  ", m + QS_AUTH_HDR_BYTES, len - QS_AUTH_MSG_MIN(QS_AUTH_TAG_DEFAULT), reply);
        return;
    }
    if (!reply) {
        uint64_t f = 0;
        qs_err e = qs_auth_open(&l->rx, QS_AUTH_REQUEST, m, len, &rec, &rl, &f, &why);
        if (len <= sizeof l->last_req) memcpy(l->last_req, m, len), l->last_req_len = len;
        if (e != QS_OK) {
            l->failed++;
            fprintf(out, "  authenticated request REFUSED: %s (fresh_lo 0x%08x; the node applies nothing of it)\n",
                    auth_reason_names[why < QS_AUTH_R_COUNT ? why : 0], lo);
            return;
        }
        l->verified++;
        l->last_fresh = f, l->have_fresh = true;
        fprintf(out, "  authenticated request, verified: freshness %llu\n", (unsigned long long)f);
    } else {
        qs_err e = l->have_fresh ? qs_auth_check_reply(&l->rx.cfg, l->last_fresh, m, len, &rec, &rl, &why) : QS_EAUTH;
        bool refusal = false;
        if (e != QS_OK && l->last_req_len) {
            e = qs_auth_check_refusal(&l->rx.cfg, l->last_req, l->last_req_len, m, len, &rec, &rl, &why);
            refusal = true;
        }
        if (e != QS_OK) {
            l->failed++;
            fprintf(out, "  authenticated reply, does NOT verify (%s) against the last request: forged, or to "
                         "another request\n", auth_reason_names[why < QS_AUTH_R_COUNT ? why : 0]);
            return;
        }
        l->verified++;
        if (refusal) fprintf(out, "  authenticated refusal of the last request, verified\n");
        else fprintf(out, "  authenticated reply to the request of freshness %llu, verified\n", (unsigned long long)l->last_fresh);
    }
    (void)qsim_proto_print_records(out, "  ", rec, rl, reply);
}

void qsim_proto_listener_frame(qsim_proto_listener *l, const qs_can_frame *f, uint64_t t, FILE *out)
{
    for (int k = 0; k < 2; k++) {
        qs_isotp *li = k ? &l->resp : &l->req;
        if (f->id != li->cfg.rx_id || (f->flags & (QS_CAN_FLAG_EXT | QS_CAN_FLAG_ERR))) continue;
        qs_isotp_ev ev = qs_isotp_on_frame(li, f, t);
        if (ev.flags & QS_ISOTP_EV_RX_ABORT)
            fprintf(out, "  %s: reception aborted: %s\n", k ? "reply" : "request", qs_isotp_reason_name((qs_isotp_reason)ev.rx_abort));
        if ((ev.flags & QS_ISOTP_EV_IGNORED) && ev.ignored != QS_ISOTP_R_FC_UNEXP)
            fprintf(out, "  %s: frame ignored: %s\n", k ? "reply" : "request", qs_isotp_reason_name((qs_isotp_reason)ev.ignored));
        if (ev.flags & QS_ISOTP_EV_RX_DONE) {
            fprintf(out, "%s %u bytes at %llu.%06llu\n", k ? "reply" : "request", (unsigned)ev.rx_len,
                    (unsigned long long)(t / 1000000u), (unsigned long long)(t % 1000000u));
            const uint8_t *m = k ? l->resp_buf : l->req_buf;
            if (ev.rx_len >= 1 && m[0] == QS_AUTH_VERSION_BYTE) print_authed(l, out, m, ev.rx_len, k != 0);
            else qsim_proto_print(out, "  ", m, ev.rx_len, k != 0);
        }
    }
}

int qsim_proto_listener_auth(qsim_proto_listener *l, const qs_auth_cfg *cfg)
{
    if (!l || !cfg) return -1;
    qs_auth_cfg c = *cfg;
    c.store = store_ignored, c.user = NULL;
    if (qs_auth_rx_init(&l->rx, &c, 0) != QS_OK) return -1;
    l->authed = true;
    return 0;
}

void qsim_proto_listener_init(qsim_proto_listener *l, uint8_t node)
{
    memset(l, 0, sizeof *l);
    l->sink.send = sink_send, l->sink.recv = sim_recv, l->sink.ctx = l;
    qs_isotp_cfg c;
    qs_isotp_cfg_default(&c, 0x7FF, QS_PROTO_ID_REQ(node));
    (void)qs_isotp_init(&l->req, &c, &l->sink, l->req_buf, sizeof l->req_buf);
    qs_isotp_cfg_default(&c, 0x7FF, QS_PROTO_ID_RESP(node));
    (void)qs_isotp_init(&l->resp, &c, &l->sink, l->resp_buf, sizeof l->resp_buf);
}

/* ---- replay: the log read line by line, what the node refused reported by line ----------- */
enum { LINE_EOF = 0, LINE_FRAME = 1, LINE_EMPTY = 2 };

/* The next line of the log: LINE_FRAME (*r filled), LINE_EMPTY (blank or comment), LINE_EOF,
 * or -1 with err "PATH:LINE: why" (malformed, longer than QSIM_CANDUMP_MAX_LINE, read error).
 * *lineno counts every line read. */
static int next_line(FILE *f, const char *path, uint64_t *lineno, qsim_candump_rec *r, char *err,
                     size_t errlen)
{
    char line[QSIM_CANDUMP_MAX_LINE + 2], why[160];
    /* byte by byte rather than fgets and strlen: a NUL byte stays part of its line (which the
     * parser refuses), and a line's length is known beyond the buffer (a CR LF pair after
     * QSIM_CANDUMP_MAX_LINE characters still fits) */
    size_t len = 0;
    int c = EOF;
    while ((c = getc(f)) != EOF) {
        if (len < sizeof line) line[len] = (char)c;
        len++;
        if (c == '\n') break;
    }
    if (c == EOF && ferror(f)) {
        if (err && errlen) snprintf(err, errlen, "%s:%llu: read error", path, (unsigned long long)*lineno + 1u);
        return -1;
    }
    if (len == 0) return LINE_EOF;
    ++*lineno;
    int p;
    if (len > sizeof line) {
        snprintf(why, sizeof why, "line too long (more than %u characters)", QSIM_CANDUMP_MAX_LINE);
        p = -1;
    } else {
        p = qsim_candump_parse_line(line, len, r, why, sizeof why);
    }
    if (p < 0) {
        if (err && errlen) snprintf(err, errlen, "%s:%llu: %s", path, (unsigned long long)*lineno, why);
        return -1;
    }
    return p ? LINE_FRAME : LINE_EMPTY;
}

/* a classic or FD data frame on a request ID 0x601..0x67F (node 1..127) */
static bool request_frame(const qsim_candump_rec *r)
{
    return !(r->f.flags & (QS_CAN_FLAG_EXT | QS_CAN_FLAG_ERR)) && !r->rtr && r->f.id > 0x600u && r->f.id < 0x680u;
}

typedef struct {
    uint64_t line;
    size_t order;      /* reports of one line keep the order the node made them in */
    uint32_t lost;     /* > 0: this many reply records dropped, else the ERROR e */
    qs_proto_reply e;
} report;

typedef struct {
    qsim_proto_listener *l;
    FILE *verbose;
    qsim_can_node *n;
    uint64_t line;         /* log line the node's current call is attributed to */
    uint8_t seq0;          /* the node's reply_seq before that call */
    uint64_t line_of[256]; /* reply record seq (mod 256) -> line of the call that made it */
    report *rep;
    size_t n_rep, cap_rep;
    bool oom;
    uint64_t present_line;
} replay_ctx;

static void replay_tx(void *user, const qs_can_frame *f)
{
    replay_ctx *c = user;
    if (c->verbose) qsim_proto_listener_frame(c->l, f, c->n->now_us, c->verbose);
}

static void add_report(replay_ctx *c, const report *r)
{
    if (c->n_rep == c->cap_rep) {
        size_t cap = c->cap_rep ? 2 * c->cap_rep : 16;
        report *p = realloc(c->rep, cap * sizeof *p);
        if (!p) {
            c->oom = true;
            return;
        }
        c->rep = p, c->cap_rep = cap;
    }
    c->rep[c->n_rep] = *r;
    c->rep[c->n_rep].order = c->n_rep;
    c->n_rep++;
}

/* The ERROR records among len bytes of reply records. A record is attributed to the current
 * call if its seq is one the node made during it (at most a reply buffer's worth, far below
 * 256), else to the line recorded for its seq when the call that made it returned. */
static void scan_replies(replay_ctx *c, const uint8_t *p, size_t len)
{
    uint8_t made = (uint8_t)(c->n->node.proto.reply_seq - c->seq0);
    size_t pos = 0;
    while (len - pos >= QS_PROTO_REC_HDR) {
        qs_proto_rec rec;
        rec.type = p[pos], rec.seq = p[pos + 1], rec.len = p[pos + 2], rec.p = p + pos + QS_PROTO_REC_HDR;
        if (rec.len > len - pos - QS_PROTO_REC_HDR) return;
        pos += QS_PROTO_REC_HDR + rec.len;
        report r;
        memset(&r, 0, sizeof r);
        if (rec.type != QS_PROTO_ERROR || qs_proto_decode_reply(&rec, &r.e) != QS_OK) continue;
        r.line = (uint8_t)(rec.seq - c->seq0) < made ? c->line : c->line_of[rec.seq];
        add_report(c, &r);
    }
}

static void replay_reply(void *user, const uint8_t *msg, size_t len)
{
    if (len >= QS_PROTO_MSG_MIN) scan_replies(user, msg + 1, len - 1 - QS_PROTO_CRC_BYTES);
}

/* One call into the node (a frame, or f NULL: its timers), attributed to log line `line`. */
static void node_step(replay_ctx *c, uint64_t line, const qs_can_frame *f, uint64_t t)
{
    qsim_can_node *n = c->n;
    const qs_proto_node *pn = &n->node.proto;
    c->line = line;
    c->seq0 = pn->reply_seq;
    uint32_t lost0 = pn->stats.replies_dropped;
    uint64_t shown0 = n->shown_count;
    if (f) qs_node_on_frame(&n->node, f, t);
    else qs_node_poll(&n->node, t);
    for (uint8_t q = c->seq0; q != pn->reply_seq; q++) c->line_of[q] = line;
    if (pn->stats.replies_dropped > lost0) { /* (a STATS clear may have zeroed it: then not) */
        report r;
        memset(&r, 0, sizeof r);
        r.line = line, r.lost = pn->stats.replies_dropped - lost0;
        add_report(c, &r);
    }
    if (n->shown_count != shown0) c->present_line = line;
}

static int report_cmp(const void *a, const void *b)
{
    const report *x = a, *y = b;
    if (x->line != y->line) return x->line < y->line ? -1 : 1;
    return x->order < y->order ? -1 : x->order > y->order;
}

static bool transport(const report *r) { return !r->lost && r->e.u.error.reason >= QS_PROTO_R_TRANSPORT; }

static void print_report(FILE *out, const char *path, unsigned node, const report *r)
{
    fprintf(out, "%s:%llu: ", path, (unsigned long long)r->line);
    if (r->lost) {
        fprintf(out, "node %u's reply buffer was full: %u ERROR or other reply records lost, not itemized", node,
                (unsigned)r->lost);
        return;
    }
    const char *why = qs_proto_reason_name(r->e.u.error.reason), *en = qs_err_name((qs_err)r->e.u.error.err);
    if (transport(r)) {
        unsigned t = r->e.u.error.reason - QS_PROTO_R_TRANSPORT;
        if (t >= QS_ISOTP_R_WRONG_SN && t <= QS_ISOTP_R_TIMEOUT_CR)
            fprintf(out, "node %u dropped the request it was receiving: %s (that message is lost)", node, why);
        else if (t < QS_ISOTP_R_WRONG_SN)
            fprintf(out, "frame ignored by node %u's ISO-TP: %s", node, why);
        else
            fprintf(out, "node %u's ISO-TP: %s", node, why);
        return;
    }
    if (r->e.u.error.reason == QS_PROTO_R_PRESENT_IO) {
        fprintf(out, "PRESENT failed at node %u (%s); the rest of the message was applied", node, en);
        return;
    }
    fprintf(out, "message refused by node %u: %s (%s)", node, why, en);
    if (r->e.u.error.index != QS_PROTO_INDEX_NONE)
        fprintf(out, " at record %u (%s seq 0x%02x)", r->e.u.error.index,
                r->e.u.error.type ? qs_proto_type_name(r->e.u.error.type) : "-", r->e.u.error.seq);
    if (r->e.u.error.reason == QS_PROTO_R_SEQ_GAP || r->e.u.error.reason == QS_PROTO_R_SEQ_DUP)
        fprintf(out, "; the node expects seq 0x%02x", r->e.u.error.next_seq);
}

/* Each report on a line of its own, runs merged: the rest of a message the node stopped
 * receiving is one CF_UNEXP per frame, and a full reply buffer loses a record per frame. */
static void print_reports(FILE *out, const char *path, unsigned node, report *r, size_t n)
{
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        report m = r[i];
        if (transport(&r[i]))
            while (j < n && transport(&r[j]) && r[j].e.u.error.reason == r[i].e.u.error.reason && r[j].line > r[j - 1].line) j++;
        else if (r[i].lost)
            while (j < n && r[j].lost) m.lost += r[j++].lost;
        print_report(out, path, node, &m);
        if (j - i > 1 && !m.lost)
            fprintf(out, " (and %zu more frames, the last on line %llu)", j - i - 1, (unsigned long long)r[j - 1].line);
        else if (j - i > 1)
            fprintf(out, " (lines %llu..%llu)", (unsigned long long)r[i].line, (unsigned long long)r[j - 1].line);
        fputc('\n', out);
        i = j;
    }
}

int qsim_candump_replay(const char *path, const qsim_can_node_cfg *cfg, qsim_can_node *n,
                        qsim_candump_stats *st, FILE *diag, FILE *verbose, char *err, size_t errlen)
{
    qsim_candump_stats s;
    memset(&s, 0, sizeof s);
    if (st) *st = s;
    if (!path || !cfg || !n) return fail(err, errlen, "bad arguments");
    memset(n, 0, sizeof *n);
    FILE *f = fopen(path, "r");
    if (!f) {
        if (err && errlen) snprintf(err, errlen, "%s: cannot open", path);
        return -1;
    }
    uint8_t node = cfg->node_id;
    qsim_candump_rec r;
    bool fd = cfg->fd, brs = cfg->brs, seen[128] = {false};
    int k;
    /* the first request frame (of the node given, or any): its node, and whether the client
     * spoke CAN FD (the replies then go as FD, as the node on the bus sent them); a malformed
     * line before it ends the replay here */
    uint64_t lineno = 0;
    while ((k = next_line(f, path, &lineno, &r, err, errlen)) > 0) {
        if (k != LINE_FRAME || !request_frame(&r)) continue;
        seen[r.f.id - 0x600u] = true;
        if (!node || r.f.id == QS_PROTO_ID_REQ(node)) break;
    }
    if (k < 0) {
        fclose(f);
        return -1;
    }
    if (k == LINE_EOF) {
        fclose(f);
        int w = 0;
        if (err && errlen) {
            if (!node) w = snprintf(err, errlen, "%s: no request frame (ID 601..67F) in the log", path);
            else w = snprintf(err, errlen, "%s: no frame for node %u (request ID %03X) in the log", path, node,
                              (unsigned)QS_PROTO_ID_REQ(node));
        }
        const char *sep = "; requests in it go to node";
        unsigned listed = 0, more = 0;
        for (unsigned id = 1; id < 128 && w >= 0 && (size_t)w < errlen; id++) {
            if (!seen[id]) continue;
            if (listed == 8) { more++; continue; }
            w += snprintf(err + w, errlen - (size_t)w, "%s %u", sep, id);
            sep = ",", listed++;
        }
        if (more && w >= 0 && (size_t)w < errlen) snprintf(err + w, errlen - (size_t)w, " and %u more", more);
        return -1;
    }
    node = (uint8_t)(r.f.id - 0x600u);
    if (r.f.flags & QS_CAN_FLAG_FD) fd = true, brs = (r.f.flags & QS_CAN_FLAG_BRS) != 0;
    rewind(f);

    replay_ctx *c = calloc(1, sizeof *c);
    qsim_proto_listener *l = calloc(1, sizeof *l);
    qsim_can_node_cfg nc = *cfg;
    nc.node_id = node;
    nc.fd = fd, nc.brs = brs;
    nc.tx = replay_tx, nc.tx_user = c;
    nc.reply = replay_reply, nc.reply_user = c;
    if (!c || !l || qsim_can_node_init(n, &nc, err, errlen) != 0) {
        fclose(f);
        bool oom = !c || !l;
        free(c), free(l);
        return oom ? fail(err, errlen, "out of memory") : -1;
    }
    c->l = l, c->verbose = verbose, c->n = n;
    qsim_proto_listener_init(l, node);
    s.node_id = node;
    uint64_t t = 0, last = 0; /* last: line of the node's last frame (a timeout's cause) */
    int rc = 0;
    while ((k = next_line(f, path, &s.lines, &r, err, errlen)) != LINE_EOF) {
        if (k < 0) {
            rc = -1;
            break;
        }
        if (k != LINE_FRAME) continue;
        s.frames++;
        t = r.has_ts && r.t_us > t ? r.t_us : t + 1; /* monotonic: a log's clock never goes back here */
        n->now_us = t;
        if (r.f.flags & QS_CAN_FLAG_ERR) { s.error_frames++; continue; }
        if (!request_frame(&r) || r.f.id != QS_PROTO_ID_REQ(node)) {
            s.other_frames++;
            continue;
        }
        s.node_frames++;
        if (verbose) qsim_proto_listener_frame(l, &r.f, t, verbose);
        node_step(c, last ? last : s.lines, NULL, t);
        node_step(c, s.lines, &r.f, t);
        node_step(c, s.lines, NULL, t);
        last = s.lines;
    }
    /* let pending replies and timers run out (virtual time) */
    for (int i = 0; i < 64 && qs_node_deadline(&n->node) != UINT64_MAX; i++) {
        uint64_t d = qs_node_deadline(&n->node);
        n->now_us = d > n->now_us ? d : n->now_us;
        node_step(c, last, NULL, n->now_us);
    }
    /* reply records never sent (a reply before them still waiting for a client FC) */
    c->seq0 = n->node.proto.reply_seq;
    if (n->node.proto.reply_len > 1) scan_replies(c, n->node.proto.reply + 1, n->node.proto.reply_len - 1);
    fclose(f);
    n->cfg.tx = NULL, n->cfg.reply = NULL; /* c is freed here */
    if (c->n_rep) qsort(c->rep, c->n_rep, sizeof *c->rep, report_cmp);
    for (size_t i = 0; i < c->n_rep; i++) {
        if (c->rep[i].lost) {
            s.lost_replies += c->rep[i].lost;
            continue;
        }
        if (!s.errors) s.first_error_line = c->rep[i].line;
        s.errors++;
    }
    s.present_line = c->present_line;
    if (diag) {
        print_reports(diag, path, node, c->rep, c->n_rep);
        if (c->oom) fprintf(diag, "%s: out of memory: not every refusal is listed above\n", path);
    }
    free(c->rep), free(c), free(l);
    if (st) *st = s;
    if (rc != 0) qsim_can_node_free(n);
    return rc;
}
