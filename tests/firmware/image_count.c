/* SPDX-License-Identifier: MIT */
/* Count image: sphere-bench (frame 0, RGB565 big-endian, z-buffer) with every compiled-in
 * method at six 4:3 sizes, each in 15 bands, and at 320x240 in 1, 5, 15, 30 and 60 bands,
 * between two marker functions whose addresses the instruction-count plugin (count_plugin.c)
 * watches. After every measured region the image prints a note over semihosting, in the
 * order the plugin writes its counts:
 *   R empty                                   (calibration: an empty region)
 *   R cmac OP BYTES                           AES-128 / AES-CMAC (qshade/cmac.h): OP is
 *                                             aes-init, aes-block, key-init, mac, verify
 *                                             or update (BYTES in 8-byte pieces + final);
 *                                             authenticated messages (qshade/auth.h): OP
 *                                             auth-seal, auth-open (valid), auth-forged
 *                                             (tag changed, CRC fixed) or auth-crc (CRC
 *                                             wrong), BYTES the records (8-byte tag);
 *                                             auth-forged2: a forgery at a floor >= 2^32
 *                                             (two tag computations); the protocol node
 *                                             (qshade/proto.h): node-handle, node-reply
 *                                             (a plain COLOR request, its ACK taken),
 *                                             node-handle-auth, node-reply-sealed (the
 *                                             same authenticated), node-forged,
 *                                             node-forged2 (forged requests at a floor
 *                                             < and >= 2^32), node-refusal-sealed (a
 *                                             refusal taken), node-forged2-lo0 (floor
 *                                             0, fresh_lo 0); BYTES the records
 *   R METHOD SIZE PART BAND PX TRIS           PART prepare | clear | draw; SIZE WxH for the
 *                                             size sweep, WxHbROWS for the band sweep
 *   S METHOD SIZE CRC PX TRIS                 (frame summary)
 *   R depth METHOD MODE PART BAND PX TRIS     sphere-bench's sphere on its convex
 *                                             triangulation, 320x240 in 15 bands, frame 0:
 *                                             MODE z (z-buffered, the mesh's flags
 *                                             cleared) or nz (none: qs_scene_depth_free);
 *                                             PX counted in z only
 *   S depth METHOD MODE CRC PX TRIS           (its summary; the image fails unless the two
 *                                             modes' frames are equal)
 * tests/firmware/count.sh pairs them line by line. Exit status 0, or 1 on a render error. */
#include "fwt.h"
#include "qshade/auth.h"
#include "qshade/cmac.h"
#include "qshade/crc.h"
#include "qshade/proto.h"
#include "semihost.h"

#define BANDS 15
#define MAX_BAND_PX (320 * 240) /* the one-band 320x240 frame is the largest band */

static uint8_t band_buf[MAX_BAND_PX * 2];
static uint16_t zbuf[MAX_BAND_PX];
static uint32_t scratch[1089 * QS_SCENE_VTX_BYTES / 4];

/* Markers: never inlined, different bodies (so identical-code folding cannot merge them). */
volatile uint32_t fwt_mark_state;
void fwt_mark_begin(void);
void fwt_mark_end(void);
__attribute__((noinline, noipa)) void fwt_mark_begin(void) { fwt_mark_state = 1; }
__attribute__((noinline, noipa)) void fwt_mark_end(void) { fwt_mark_state = 2; }

static const char *cur_method;
static uint16_t cur_w, cur_h, cur_band; /* cur_band 0: the size sweep */

static void size_label(fwt_line *l)
{
    fwt_line_dec(l, cur_w);
    fwt_line_str(l, "x");
    fwt_line_dec(l, cur_h);
    if (cur_band) {
        fwt_line_str(l, "b");
        fwt_line_dec(l, cur_band);
    }
}

/* A note's fields after its label: " PART BAND PX TRIS", then the line out. */
static void note_emit(fwt_line *l, uint32_t part, uint32_t band, uint32_t px, uint32_t tris)
{
    static const char *const parts[3] = {"prepare", "clear", "draw"};
    fwt_line_str(l, " ");
    fwt_line_str(l, parts[part < 3 ? part : 2]);
    fwt_line_str(l, " ");
    fwt_line_dec(l, band);
    fwt_line_str(l, " ");
    fwt_line_dec(l, px);
    fwt_line_str(l, " ");
    fwt_line_dec(l, tris);
    fwt_line_emit(l);
}

static void note(uint32_t part, uint32_t band, uint32_t px, uint32_t tris)
{
    fwt_line l;
    fwt_line_start(&l, "R ");
    fwt_line_str(&l, cur_method);
    fwt_line_str(&l, " ");
    size_label(&l);
    note_emit(&l, part, band, px, tris);
}

/* A summary's fields after its label: " CRC PX TRIS", then the line out. */
static void summary_emit(fwt_line *l, uint32_t crc, uint32_t px, uint32_t tris)
{
    fwt_line_str(l, " ");
    fwt_line_hex(l, crc);
    fwt_line_str(l, " ");
    fwt_line_dec(l, px);
    fwt_line_str(l, " ");
    fwt_line_dec(l, tris);
    fwt_line_emit(l);
}

static int frame(const qs_mesh *m, qs_method me, uint16_t band_rows)
{
    const fwt_hooks hooks = {fwt_mark_begin, fwt_mark_end, note};
    fwt_scene3d s;
    uint32_t crc = 0, px = 0, tris = 0;
    qs_err e = fwt_sb_setup(&s, cur_w, cur_h, 0, me);
    if (e == QS_OK)
        e = fwt_render_banded(&s, m, QS_FMT_RGB565_BE, false, band_rows, band_buf, sizeof band_buf,
                              zbuf, scratch, sizeof scratch, &hooks, &crc, &px, &tris);
    fwt_line l;
    fwt_line_start(&l, e == QS_OK ? "S " : "E ");
    fwt_line_str(&l, cur_method);
    fwt_line_str(&l, " ");
    size_label(&l);
    summary_emit(&l, crc, px, tris);
    return e == QS_OK ? 0 : 1;
}

/* AES-128 and AES-CMAC under RFC 4493's key; the message is RFC 4493's 64 bytes and then a
 * byte pattern. Each call is measured alone; the tags of 0, 16 and 64 bytes are then checked
 * against the RFC's examples 1, 2 and 4 (a wrong one fails the image). */
static qs_cmac_key cmac_key;
static qs_aes128_key aes_key;
static uint8_t cmac_msg[256];

static void cmac_note(const char *op, uint32_t bytes)
{
    fwt_line l;
    fwt_line_start(&l, "R cmac ");
    fwt_line_str(&l, op);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, bytes);
    fwt_line_emit(&l);
}

static int count_cmac(void)
{
    static const uint8_t key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                    0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    static const uint8_t rfc_msg[64] = {
        0x6b, 0xc1, 0xbe, 0xe2, 0x2e, 0x40, 0x9f, 0x96, 0xe9, 0x3d, 0x7e, 0x11, 0x73, 0x93, 0x17, 0x2a,
        0xae, 0x2d, 0x8a, 0x57, 0x1e, 0x03, 0xac, 0x9c, 0x9e, 0xb7, 0x6f, 0xac, 0x45, 0xaf, 0x8e, 0x51,
        0x30, 0xc8, 0x1c, 0x46, 0xa3, 0x5c, 0xe4, 0x11, 0xe5, 0xfb, 0xc1, 0x19, 0x1a, 0x0a, 0x52, 0xef,
        0xf6, 0x9f, 0x24, 0x45, 0xdf, 0x4f, 0x9b, 0x17, 0xad, 0x2b, 0x41, 0x7b, 0xe6, 0x6c, 0x37, 0x10};
    static const uint8_t rfc_tag[3][4] = {{0xbb, 0x1d, 0x69, 0x29}, /* first bytes, 0 bytes */
                                          {0x07, 0x0a, 0x16, 0xb4}, /* 16 */
                                          {0x51, 0xf0, 0xbe, 0xbf}}; /* 64 */
    static const uint32_t lens[] = {0, 8, 16, 64, 256};
    uint8_t blk[16] = {0}, tag[16];
    int rc = 0;
    for (unsigned i = 0; i < sizeof cmac_msg; i++)
        cmac_msg[i] = i < 64u ? rfc_msg[i] : (uint8_t)(i * 7u + 1u);

    fwt_mark_begin();
    qs_err e = qs_aes128_init(&aes_key, key);
    fwt_mark_end();
    cmac_note("aes-init", 16);
    fwt_mark_begin();
    e |= qs_aes128_encrypt(&aes_key, blk, blk);
    fwt_mark_end();
    cmac_note("aes-block", 16);
    fwt_mark_begin();
    e |= qs_cmac_key_init(&cmac_key, key);
    fwt_mark_end();
    cmac_note("key-init", 16);
    for (unsigned i = 0; i < sizeof lens / sizeof lens[0]; i++) {
        fwt_mark_begin();
        e |= qs_cmac_aes128(&cmac_key, cmac_msg, lens[i], tag);
        fwt_mark_end();
        cmac_note("mac", lens[i]);
        int k = lens[i] == 0u ? 0 : lens[i] == 16u ? 1 : lens[i] == 64u ? 2 : -1;
        for (unsigned j = 0; k >= 0 && j < 4u; j++)
            rc |= tag[j] != rfc_tag[k][j];
    }
    fwt_mark_begin();
    qs_err v = qs_cmac_verify(&cmac_key, cmac_msg, 64, rfc_tag[2], 4);
    fwt_mark_end();
    cmac_note("verify", 64);
    fwt_mark_begin();
    qs_cmac_ctx c;
    e |= qs_cmac_init(&c, &cmac_key);
    for (unsigned at = 0; at < 64u; at += 8u)
        e |= qs_cmac_update(&c, cmac_msg + at, 8);
    e |= qs_cmac_final(&c, tag);
    fwt_mark_end();
    cmac_note("update", 64);
    for (unsigned j = 0; j < 4u; j++)
        rc |= tag[j] != rfc_tag[2][j];
    fwt_out(rc == 0 && e == QS_OK && v == QS_OK ? "S cmac rfc4493 ok" : "E cmac rfc4493 tags wrong");
    return rc != 0 || e != QS_OK || v != QS_OK;
}

/* Authenticated messages under the same key (count_cmac expanded it): the doc's worked
 * example sealed and checked byte for byte (docs/protocol-auth.md; a wrong byte fails the
 * image), then seal and open of 16, 64 and 256 bytes of records, and the refusals of a forged
 * and of a corrupted 64-byte one, each measured alone. */
static uint8_t auth_rec[256], auth_msg[256 + 32];

static qs_err auth_store(void *user, uint64_t value)
{
    (void)user, (void)value;
    return QS_OK;
}

static int count_auth(void)
{
    static const uint8_t ex_rec[6] = {0x03, 0x00, 0x03, 0x10, 0x20, 0x30};
    static const uint8_t ex_msg[23] = {0x82, 0x07, 0x00, 0x00, 0x00, 0x03, 0x00, 0x03,
                                       0x10, 0x20, 0x30, 0x3e, 0x86, 0xab, 0x3e, 0x1e,
                                       0x33, 0x04, 0xa8, 0xbe, 0x01, 0x27, 0x2d};
    static const uint32_t lens[] = {16, 47, 64, 256}; /* 47: a 64-byte message */
    qs_auth_cfg cfg;
    cfg.key = &cmac_key;
    cfg.node_id = 5;
    cfg.tag_len = QS_AUTH_TAG_DEFAULT;
    cfg.reserve = QS_AUTH_RESERVE_DEFAULT;
    cfg.store = auth_store;
    cfg.user = 0;
    qs_auth_rx rx;
    const uint8_t *rp;
    size_t n = 0, rl;
    int rc = 0;
    qs_err e = qs_auth_seal(&cfg, QS_AUTH_REQUEST, UINT64_C(0x0000000200000007), auth_msg, sizeof auth_msg,
                            ex_rec, sizeof ex_rec, &n);
    rc |= e != QS_OK || n != sizeof ex_msg;
    for (unsigned i = 0; i < sizeof ex_msg; i++)
        rc |= auth_msg[i] != ex_msg[i];
    for (unsigned i = 0; i < sizeof auth_rec; i++)
        auth_rec[i] = (uint8_t)(i * 7u + 1u);
    for (unsigned i = 0; i < sizeof lens / sizeof lens[0]; i++) {
        rc |= qs_auth_rx_init(&rx, &cfg, 0) != QS_OK;
        fwt_mark_begin();
        e = qs_auth_seal(&cfg, QS_AUTH_REQUEST, 1, auth_msg, sizeof auth_msg, auth_rec, lens[i], &n);
        fwt_mark_end();
        cmac_note("auth-seal", lens[i]);
        rc |= e != QS_OK;
        fwt_mark_begin();
        e = qs_auth_open(&rx, QS_AUTH_REQUEST, auth_msg, n, &rp, &rl, 0, 0);
        fwt_mark_end();
        cmac_note("auth-open", lens[i]);
        rc |= e != QS_OK || rl != lens[i];
    }
    /* forgeries: the last tag byte changed and a CRC that matches again; 0 bytes of records is
     * the most AES work per byte on the bus (a flood's worst case) */
    rc |= qs_auth_rx_init(&rx, &cfg, 0) != QS_OK;
    for (uint32_t len = 0; len <= 64u; len += 64u) {
        rc |= qs_auth_seal(&cfg, QS_AUTH_REQUEST, 1, auth_msg, sizeof auth_msg, auth_rec, len, &n) != QS_OK;
        auth_msg[n - 5] ^= 1u;
        uint32_t c = qs_crc32(auth_msg, n - 4);
        for (unsigned i = 0; i < 4u; i++)
            auth_msg[n - 4 + i] = (uint8_t)(c >> (8u * i));
        fwt_mark_begin();
        e = qs_auth_open(&rx, QS_AUTH_REQUEST, auth_msg, n, &rp, &rl, 0, 0);
        fwt_mark_end();
        cmac_note("auth-forged", len);
        rc |= e != QS_EAUTH;
    }
    auth_msg[7] ^= 1u; /* a record byte: the CRC refuses it */
    fwt_mark_begin();
    e = qs_auth_open(&rx, QS_AUTH_REQUEST, auth_msg, n, &rp, &rl, 0, 0);
    fwt_mark_end();
    cmac_note("auth-crc", 64);
    rc |= e != QS_EPROTO || rx.accepted != 0u || rx.bad_tag != 2u || rx.crc != 1u;
    fwt_out(rc == 0 ? "S auth example ok" : "E auth example or verdicts wrong");
    return rc;
}

/* The last tag byte changed and the CRC made to match again: the receiver's full MAC work. */
static void forge(uint8_t *msg, size_t n)
{
    msg[n - 5] ^= 1u;
    uint32_t c = qs_crc32(msg, n - 4);
    for (unsigned i = 0; i < 4u; i++)
        msg[n - 4 + i] = (uint8_t)(c >> (8u * i));
}

static qs_auth_cfg auth_cfg_default(void)
{
    qs_auth_cfg cfg;
    cfg.key = &cmac_key;
    cfg.node_id = 5;
    cfg.tag_len = QS_AUTH_TAG_DEFAULT;
    cfg.reserve = QS_AUTH_RESERVE_DEFAULT;
    cfg.store = auth_store;
    cfg.user = 0;
    return cfg;
}

/* Forgeries at a floor of 2^32 + 100: the rebuilt value's tag fails, and so does the retry
 * 2^32 below it (qs_auth_open tells a stale message from a forged one): two tag computations,
 * a forgery's most. Records of 0 and 64 bytes (17- and 81-byte messages), and the lengths that
 * buy the most AES blocks per bus second (sim/bench/auth_bus.c): 2 (19 bytes: 2 blocks in 3
 * classic frames) and 45 (62 bytes: 4 blocks in one 64-byte CAN FD frame), those also at
 * floor 0 (one tag computation). */
static int count_auth_forged2(void)
{
    static const uint32_t lens2[] = {0, 2, 45, 64}, lens1[] = {2, 45};
    const uint64_t floor = (UINT64_C(1) << 32) + 100u;
    qs_auth_cfg cfg = auth_cfg_default();
    qs_auth_rx rx;
    const uint8_t *rp;
    size_t n = 0, rl;
    int rc = 0;
    for (unsigned i = 0; i < sizeof lens1 / sizeof lens1[0]; i++) {
        rc |= qs_auth_rx_init(&rx, &cfg, 0) != QS_OK;
        rc |= qs_auth_seal(&cfg, QS_AUTH_REQUEST, 1, auth_msg, sizeof auth_msg, auth_rec, lens1[i], &n) != QS_OK;
        forge(auth_msg, n);
        fwt_mark_begin();
        qs_err e = qs_auth_open(&rx, QS_AUTH_REQUEST, auth_msg, n, &rp, &rl, 0, 0);
        fwt_mark_end();
        cmac_note("auth-forged", lens1[i]);
        rc |= e != QS_EAUTH || rx.bad_tag != 1u;
    }
    for (unsigned i = 0; i < sizeof lens2 / sizeof lens2[0]; i++) {
        qs_auth_reason why = QS_AUTH_R_NONE;
        rc |= qs_auth_rx_init(&rx, &cfg, floor) != QS_OK;
        rc |= qs_auth_seal(&cfg, QS_AUTH_REQUEST, floor + 1u, auth_msg, sizeof auth_msg, auth_rec, lens2[i], &n) != QS_OK;
        forge(auth_msg, n);
        fwt_mark_begin();
        qs_err e = qs_auth_open(&rx, QS_AUTH_REQUEST, auth_msg, n, &rp, &rl, 0, &why);
        fwt_mark_end();
        cmac_note("auth-forged2", lens2[i]);
        rc |= e != QS_EAUTH || why != QS_AUTH_R_AUTH || rx.bad_tag != 1u || rx.last != floor;
    }
    fwt_out(rc == 0 ? "S auth forged2 ok" : "E auth forged2 verdicts wrong");
    return rc;
}

/* The protocol node's own cost per message: qs_proto_node_handle of one small request (a
 * COLOR record: state only, no pixel; a FRAME message before it, not measured, opens the frame
 * it needs) and qs_proto_node_take_reply of its ACK, plain and authenticated (freshness 2, no
 * store: the floor 1 + 1024 was stored with the FRAME message); then forged requests of 0, 2
 * and 45 bytes of records (17, 19, 62 bytes) at floors 0 and 2^32 + 100, and the take of the
 * smallest one's refusal (FLOOR + ERROR, 38 bytes); last the smallest forgery at floor 0
 * with fresh_lo 0, which is rebuilt as 2^32 and so also costs two tag computations. The node's executor holds a 320x16 band of band_buf (not drawn into). */
static qs_exec node_ex;
static qs_proto_node node;
static uint8_t node_msg[64], node_out[QS_CFG_PROTO_REPLY_MAX];

static int node_start(const qs_auth_cfg *a, uint64_t floor)
{
    qs_proto_node_cfg nc;
    nc.ex = &node_ex;
    nc.slots = 0;
    nc.n_slots = 0;
    nc.present = 0;
    nc.present_user = 0;
    nc.time = 0;
    nc.auth = a;
    nc.auth_floor = floor;
    return qs_exec_init(&node_ex, band_buf, sizeof band_buf, 0, 16) != QS_OK || qs_proto_node_init(&node, &nc) != QS_OK;
}

/* A request of one FRAME (seq 0) or one COLOR (seq 1) record, sealed with freshness f if a. */
static size_t node_request(const qs_auth_cfg *a, uint64_t f, bool color)
{
    uint8_t plain[32];
    qs_proto_writer w;
    qs_err e = qs_proto_writer_init(&w, plain, sizeof plain, color ? 1u : 0u);
    if (color) {
        qs_cmd c;
        c.type = QS_CMD_COLOR;
        c.u.rgb[0] = 0x10, c.u.rgb[1] = 0x20, c.u.rgb[2] = 0x30;
        e |= qs_proto_put_cmd(&w, &c);
    } else {
        e |= qs_proto_put_frame(&w, 1);
    }
    size_t n = qs_proto_writer_finish(&w), out = 0;
    if (e != QS_OK || n < QS_PROTO_MSG_MIN) return 0;
    if (!a) {
        for (size_t i = 0; i < n; i++) node_msg[i] = plain[i];
        return n;
    }
    e = qs_auth_seal(a, QS_AUTH_REQUEST, f, node_msg, sizeof node_msg, plain + 1, n - QS_PROTO_MSG_MIN, &out);
    return e == QS_OK ? out : 0;
}

static int count_node(void)
{
    const qs_auth_cfg cfg = auth_cfg_default();
    const uint8_t *rp;
    size_t rl;
    int rc = 0;
    for (int authed = 0; authed < 2; authed++) {
        const qs_auth_cfg *a = authed ? &cfg : 0;
        rc |= node_start(a, 0);
        size_t n = node_request(a, 1, false);
        rc |= n == 0 || qs_proto_node_handle(&node, node_msg, n) != QS_OK;
        rc |= qs_proto_node_take_reply(&node, node_out, sizeof node_out) == 0u;
        n = node_request(a, 2, true);
        rc |= n == 0;
        fwt_mark_begin();
        qs_err e = qs_proto_node_handle(&node, node_msg, n);
        fwt_mark_end();
        cmac_note(authed ? "node-handle-auth" : "node-handle", (uint32_t)(n - (authed ? 17u : 5u)));
        fwt_mark_begin();
        size_t r = qs_proto_node_take_reply(&node, node_out, sizeof node_out);
        fwt_mark_end();
        cmac_note(authed ? "node-reply-sealed" : "node-reply", (uint32_t)(r - (authed ? 17u : 5u)));
        rc |= e != QS_OK || r != (authed ? 23u : 11u) || node.stats.msgs_ok != 2u;
        if (authed)
            rc |= qs_auth_check_reply(&cfg, 2, node_out, r, &rp, &rl, 0) != QS_OK || rl != 6u;
    }
    for (int hi = 0; hi < 2; hi++) {
        static const uint32_t lens[] = {0, 2, 45}; /* 17, 19, 62 bytes, as count_auth_forged2 */
        const uint64_t floor = hi ? (UINT64_C(1) << 32) + 100u : 0u;
        for (unsigned i = 0; i < sizeof lens / sizeof lens[0]; i++) {
            size_t n = 0;
            rc |= node_start(&cfg, floor);
            rc |= qs_auth_seal(&cfg, QS_AUTH_REQUEST, floor + 1u, node_msg, sizeof node_msg, auth_rec, lens[i], &n) != QS_OK;
            forge(node_msg, n);
            fwt_mark_begin();
            qs_err e = qs_proto_node_handle(&node, node_msg, n);
            fwt_mark_end();
            cmac_note(hi ? "node-forged2" : "node-forged", lens[i]);
            rc |= e != QS_EAUTH || node.auth.bad_tag != 1u || node.stats.msgs_bad != 1u;
            if (hi || i != 0u)
                continue;
            fwt_mark_begin();
            size_t r = qs_proto_node_take_reply(&node, node_out, sizeof node_out);
            fwt_mark_end();
            cmac_note("node-refusal-sealed", (uint32_t)(r - 17u));
            rc |= r != 38u || qs_auth_check_refusal(&cfg, node_msg, n, node_out, r, &rp, &rl, 0) != QS_OK;
        }
    }
    /* the second tag computation needs no high floor: a forger sends a fresh_lo at or below
     * the floor's low half (0 is always one), and the value is rebuilt in the next period */
    size_t n = 0;
    rc |= node_start(&cfg, 0);
    rc |= qs_auth_seal(&cfg, QS_AUTH_REQUEST, UINT64_C(1) << 32, node_msg, sizeof node_msg, 0, 0, &n) != QS_OK;
    forge(node_msg, n);
    fwt_mark_begin();
    qs_err e = qs_proto_node_handle(&node, node_msg, n);
    fwt_mark_end();
    cmac_note("node-forged2-lo0", 0);
    rc |= e != QS_EAUTH || node.auth.bad_tag != 1u;
    fwt_out(rc == 0 ? "S auth node ok" : "E auth node verdicts or replies wrong");
    return rc;
}

/* ---- the depth test's cost: the convex sphere with and without a z-buffer ---------------- */

static const char *cur_depth_mode;

static void depth_note(uint32_t part, uint32_t band, uint32_t px, uint32_t tris)
{
    fwt_line l;
    fwt_line_start(&l, "R depth ");
    fwt_line_str(&l, cur_method);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, cur_depth_mode);
    note_emit(&l, part, band, px, tris);
}

static int depth_frame(const qs_mesh *cv, qs_method me, bool with_z, uint32_t *crc)
{
    const fwt_hooks hooks = {fwt_mark_begin, fwt_mark_end, depth_note};
    fwt_scene3d s;
    uint32_t px = 0, tris = 0;
    cur_depth_mode = with_z ? "z" : "nz";
    /* z-buffered: the mesh as it is drawn today, its flags cleared (no sliver map in prepare) */
    qs_mesh plain = *cv;
    plain.flags = 0;
    qs_err e = fwt_sb_setup(&s, 320, 240, 0, me);
    if (e == QS_OK && !with_z && qs_scene_depth_free(&s.sp, cv) != QS_OK) e = QS_ENOTSUP;
    if (e == QS_OK)
        e = fwt_render_banded(&s, with_z ? &plain : cv, QS_FMT_RGB565_BE, false, 240 / BANDS, band_buf,
                              sizeof band_buf, with_z ? zbuf : 0, scratch, sizeof scratch, &hooks, crc, &px, &tris);
    fwt_line l;
    fwt_line_start(&l, e == QS_OK ? "S depth " : "E depth ");
    fwt_line_str(&l, cur_method);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, cur_depth_mode);
    summary_emit(&l, *crc, px, tris);
    return e == QS_OK ? 0 : 1;
}

static int count_depth(void)
{
    static const qs_method methods[] = {QS_METHOD_FLAT, QS_METHOD_GOURAUD_INCR, QS_METHOD_PHONG,
                                        QS_METHOD_PHONG_BISECT, QS_METHOD_PHONG_FD, QS_METHOD_AUTO};
    qs_mesh cv;
    qs_mesh_info info;
    if (!fwt_sb_mesh_convex(&cv)) return 1;
    /* the analysis in the band buffer (28 KB of its 150 KB), before any frame uses it */
    if (qs_mesh_analyze(&cv, band_buf, QS_MESH_ANALYZE_SCRATCH_BYTES(1089, 1984), &info) != QS_OK) return 1;
    cv.flags = info.flags;
    int rc = 0;
    for (unsigned i = 0; i < sizeof methods / sizeof methods[0]; i++) {
        if (!qs_method_available(methods[i])) continue;
        cur_method = qs_method_name(methods[i]);
        uint32_t crc_z = 0, crc_nz = 0;
        rc |= depth_frame(&cv, methods[i], true, &crc_z);
        rc |= depth_frame(&cv, methods[i], false, &crc_nz);
        if (crc_z != crc_nz) {
            fwt_out("E depth frames differ without the z-buffer");
            rc = 1;
        }
    }
    return rc;
}

int main(void)
{
    static const uint16_t sizes[][2] = {{160, 120}, {240, 180}, {320, 240},
                                        {400, 300}, {480, 360}, {640, 480}};
    static const uint16_t band_rows[] = {240, 48, 16, 8, 4};
    const qs_mesh *m = fwt_sb_mesh();
    if (!m) return 1;
    fwt_mark_begin();
    fwt_mark_end();
    fwt_out("R empty");
    int rc = count_cmac();
    rc |= count_auth();
    rc |= count_auth_forged2();
    rc |= count_node();
    rc |= count_depth();
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        qs_method me = (qs_method)mi;
        if (!qs_method_available(me)) continue;
        cur_method = qs_method_name(me);
        cur_band = 0;
        for (unsigned si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
            cur_w = sizes[si][0], cur_h = sizes[si][1];
            rc |= frame(m, me, (uint16_t)(cur_h / BANDS));
        }
        cur_w = 320, cur_h = 240;
        for (unsigned bi = 0; bi < sizeof band_rows / sizeof band_rows[0]; bi++) {
            cur_band = band_rows[bi];
            rc |= frame(m, me, cur_band);
        }
    }
    return rc;
}
