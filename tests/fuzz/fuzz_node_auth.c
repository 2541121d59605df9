/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_node_auth.c - libFuzzer target for the protocol node in authenticated mode
 * (qs_proto_node with cfg.auth: firmware/src/proto/proto.c over firmware/src/auth/auth.c,
 * docs/protocol-auth.md). Transport-free: fuzz_node covers the ISO-TP side, which is the same
 * in both modes. The harness holds the node's key, so besides raw bytes it hands the node
 * messages sealed for it, and the fuzzer gets past the tag to the records and the freshness rule.
 * Build: make fuzz (FUZZ_CC, linked with build/fuzz/libqshade_fuzz.a and
 * -Wl,--wrap=qs_aes128_encrypt_slices, which counts AES blocks). Seeds: tests/fuzz/corpus_node_auth
 * (`make fuzz-seeds`, tests/fuzz/gen_seeds.c).
 *
 * Input: an 8-byte configuration, then operations (at most 128):
 *   cfg[0]   tag_len = 4 + cfg[0] % 13
 *   cfg[1]   bits 0-1 reserve (0, 1, 16, 1024); bits 2-4 the stored floor the node starts from
 *            (0; u32 P; 2^32 - 256 + P % 256, to cross the wrap; QS_AUTH_FRESH_LIMIT - 256 +
 *            P % 256, to reach exhaustion; P << 32; else 0); bit 5 the store fails from the start
 *   cfg[2]   node id 1 + cfg[2] % 127; cfg[3..6] P (u32); cfg[7] the 4-row band (row 4 (cfg[7] % 60))
 *   op & 7 == 0  SEALED: u16 length (% 1024), records, then the operands below; sealed with the
 *                node's key and id as a request; freshness by op bits 3-5: 0-3 floor + 1 + u8,
 *                4 floor - u8 (stale, 0 at most), 5 floor + 2^32 (the far end of the window), 6
 *                floor + 2^32 + 1 + u8 (beyond it), 7 u64 (any); op bit 6 rewrites the records'
 *                seqs to the expected ones; op bit 7 then changes a byte (u16 position, u8 xor;
 *                bit 0 of the u8 recomputes the CRC)
 *   op & 7 == 1  RAW: u16 length (% 1024), the bytes as they are
 *   op & 7 == 2  REPLAY: one of the last 8 messages SEALED, UPLOAD or OTHER sent (op bits 3-5)
 *   op & 7 == 3  TAKE: the pending reply; with op bit 3 first into a buffer too short for it
 *   op & 7 == 4  CTRL: bit 3 the store starts/stops failing; bit 4 restart the node from what
 *                the store holds; bit 5 a transport error (reason u8)
 *   op & 7 == 5  UPLOAD: the harness's tetrahedron blob into slot (op >> 3) & 1 in chunks of
 *                (op >> 4) + 1 bytes, then COMMIT: two sealed messages, fresh, seqs expected
 *   op & 7 == 6  PLAIN: u16 length (% 1024), records as a plain version-2 message (CRC right)
 *   op & 7 == 7  OTHER: u16 length, records sealed at floor + 1 but wrongly by op bits 3-5:
 *                another node id, as a reply, as a refusal, another tag length, another key
 * Every fourth operation and the end take the pending reply too.
 *
 * Checked besides memory safety (every message is an exact-size heap copy):
 *   - the node refuses exactly the messages qs_auth_open refuses (run first on a copy of its
 *     receiver, whose store only says what the real one would), with the same error and the
 *     same reason counted; a refused message changes nothing: executor, pixels, mesh slots and
 *     their storage, frame state, next_seq, sync, presents, floor, persisted value, store;
 *   - an accepted one moves the floor to its freshness (above the old floor), the persisted
 *     value and the store to what qs_auth_open says; the floor never decreases, also across
 *     restarts (a restart starts from the store, which holds at least the floor);
 *   - OTHER messages are always refused (AUTH, or MALFORMED for a shorter tag);
 *   - AES work: an accepted message one tag computation (ceil((len + 6 - T) / 16) blocks), a
 *     refused one at most two, none for MALFORMED, CRC and EXHAUSTED, exactly two for STALE;
 *     a reply taken exactly one seal;
 *   - a reply is pending exactly when the model says one is (a message was handled since the
 *     last take and no restart came between); a transport error adds none; the reply is at
 *     most QS_CFG_PROTO_REPLY_MAX bytes, and the cap it needs never more; it verifies with
 *     qs_auth_check_reply for the freshness of the last accepted message (when one was
 *     accepted since the last take: it has priority over later refusals), else with
 *     qs_auth_check_refusal for the last refused one; its records decode with consecutive
 *     seqs; a reply ends with the ACK (first seq, record count) of an applied message or the
 *     ERROR of a refused one; a refusal is FLOOR (the floor) and ERROR (index NONE, the
 *     reason qs_auth_open gave, as a protocol reason) per refused message bound to the same
 *     tag bytes, in order (records dropped only when replies_dropped counts them). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/auth.h"
#include "qshade/crc.h"
#include "qshade/mesh.h"
#include "qshade/proto.h"
#include "fuzz_util.h"

#include "../unit/test_aes_count.h" /* g_aes_blocks: AES blocks spent (link-time wrap) */

#define CFG_BYTES 8u
#define OPS_MAX 128
#define REC_MAX 1024u
#define MSG_CAP (REC_MAX + QS_AUTH_MSG_MIN(QS_AUTH_TAG_MAX))
#define BAND_ROWS 4
#define FB_BYTES (320 * BAND_ROWS * 3)
#define SLOT_BYTES 512
#define HIST 8
#define PEND_MAX 64

/* ---- the node and its memory --------------------------------------------------------------- */

static qs_proto_node node;
static qs_proto_node_cfg ncfg;
static qs_auth_cfg acfg;
static qs_cmac_key key, other_key;
static bool keys_ready;
static qs_exec ex, ex_snap;
static uint8_t fb[FB_BYTES], fb_snap[FB_BYTES];
static uint16_t zbuf[320 * BAND_ROWS];
static uint32_t scratch[64 * 11]; /* 64 vertices of 44 bytes */
static uint16_t slot_buf[2][SLOT_BYTES / 2], slot_buf_snap[2][SLOT_BYTES / 2];
static qs_proto_slot slot_snap[QS_CFG_PROTO_MAX_SLOTS];
static qs_proto_slot_mem mem[2];
static unsigned presents;

static qs_err present(void *u, const qs_fb *f)
{
    (void)u;
    check(f == &ex.fb);
    return (presents++ % 3 == 2) ? QS_EIO : QS_OK;
}

/* non-volatile memory: the value written last, and whether writes fail */
static uint64_t nv;
static unsigned nv_writes;
static bool nv_fails;
static qs_err nv_store(void *u, uint64_t v)
{
    (void)u;
    nv_writes++;
    if (nv_fails) return QS_EIO;
    nv = v;
    return QS_OK;
}
/* the oracle's store: says what the real one will, writes nothing */
static uint64_t would_store;
static qs_err shadow_store(void *u, uint64_t v)
{
    (void)u;
    if (nv_fails) return QS_EIO;
    would_store = v;
    return QS_OK;
}

static uint8_t tetra[256];
static size_t tetra_len;

static void put16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8); }

/* A 4-vertex, 4-triangle blob (docs/mesh-blob.md), no colours; fits a 512-byte slot. */
static void make_tetra(void)
{
    static const int16_t pos[12] = {8000, 8000, 8000, -8000, -8000, 8000, -8000, 8000, -8000, 8000, -8000, -8000};
    static const uint16_t idx[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    uint8_t *b = tetra;
    memcpy(b, "QSM1", 4);
    put16(b + 4, 1), put16(b + 6, 0), put16(b + 8, 4), put16(b + 10, 4);
    b[12] = 4, b[13] = 0, b[14] = 0, b[15] = 0; /* scale 4 (Q16.16) */
    size_t o = 16;
    for (int i = 0; i < 12; i++, o += 2) put16(b + o, (uint16_t)pos[i]);
    for (int i = 0; i < 12; i++, o += 2) put16(b + o, (uint16_t)(pos[i] * 2)); /* normals ~ pos */
    for (int i = 0; i < 12; i++, o += 2) put16(b + o, idx[i]);
    uint32_t crc = qs_crc32(b, o);
    for (int i = 0; i < 4; i++) b[o + (size_t)i] = (uint8_t)(crc >> (8 * i));
    tetra_len = o + 4;
    qs_mesh m;
    check(qs_mesh_from_blob(&m, tetra, tetra_len) == QS_OK);
}

static size_t mac_blocks(size_t len, unsigned tag) /* one tag computation over a len-byte message */
{
    return len >= QS_AUTH_MSG_MIN(tag) ? (len + 6u - tag + 15u) / 16u : 0u;
}

static uint32_t counters(const qs_auth_rx *a)
{
    return a->accepted + a->malformed + a->crc + a->bad_tag + a->stale + a->exhausted + a->store_failed;
}

/* the counter of a refusal reason */
static uint32_t reason_count(const qs_auth_rx *a, qs_auth_reason r)
{
    switch (r) {
    case QS_AUTH_R_MALFORMED: return a->malformed;
    case QS_AUTH_R_CRC: return a->crc;
    case QS_AUTH_R_AUTH: return a->bad_tag;
    case QS_AUTH_R_EXHAUSTED: return a->exhausted;
    case QS_AUTH_R_STORE: return a->store_failed;
    case QS_AUTH_R_STALE: return a->stale;
    default: return a->accepted;
    }
}

static uint8_t proto_reason(qs_auth_reason r, const uint8_t *msg, size_t len)
{
    switch (r) {
    case QS_AUTH_R_MALFORMED: return len >= 1 && msg[0] == QS_PROTO_VERSION ? QS_PROTO_R_AUTH_REQUIRED : QS_PROTO_R_VERSION;
    case QS_AUTH_R_CRC: return QS_PROTO_R_CRC;
    case QS_AUTH_R_STALE: return QS_PROTO_R_STALE;
    case QS_AUTH_R_EXHAUSTED: return QS_PROTO_R_FRESH_EXHAUSTED;
    case QS_AUTH_R_STORE: return QS_PROTO_R_FRESH_STORE;
    default: return QS_PROTO_R_AUTH;
    }
}

/* ---- the model of the pending reply ------------------------------------------------------------ */

enum { PEND_NONE, PEND_REPLY, PEND_REFUSAL };
static struct {
    int kind;
    uint64_t fresh;                        /* REPLY: the accepted message's freshness */
    bool applied;                          /* REPLY: the records were applied (ACK) */
    uint8_t ack_first;
    uint32_t ack_n;
    qs_err err;                            /* REPLY refused by the protocol: the ERROR's err */
    uint8_t standin[QS_AUTH_MSG_MIN(QS_AUTH_TAG_MAX)]; /* REFUSAL: the tag field that binds it */
    uint64_t bind;
    int n;                                 /* REFUSAL: the refused messages, in order */
    uint8_t reason[PEND_MAX];
    qs_err rerr[PEND_MAX];
    uint64_t floor[PEND_MAX];
    uint32_t dropped0;                     /* replies_dropped when the binding started */
} pend;

static uint64_t max_floor;
static unsigned tag_len;

/* ---- messages ---------------------------------------------------------------------------------- */

static uint8_t hist[HIST][MSG_CAP];
static size_t hist_len[HIST];
static unsigned hist_n;

static void remember(const uint8_t *m, size_t n)
{
    memcpy(hist[hist_n % HIST], m, n);
    hist_len[hist_n % HIST] = n;
    hist_n++;
}

/* Rewrite the seqs of the records in r[0..n-1] to the ones the node expects. */
static void fix_seqs(uint8_t *r, size_t n)
{
    uint8_t s = node.next_seq;
    if (!node.synced && n >= 2) s = r[1];
    for (size_t p = 0; p + 3 <= n; p += 3u + r[p + 2]) r[p + 1] = s++;
}

static void fix_crc(uint8_t *m, size_t n)
{
    uint32_t c = qs_crc32(m, n - 4);
    for (int i = 0; i < 4; i++) m[n - 4 + (size_t)i] = (uint8_t)(c >> (8 * i));
}

/* The state a refused message must not change. */
static void snap(void)
{
    memcpy(&ex_snap, &ex, sizeof ex);
    memcpy(fb_snap, fb, sizeof fb);
    memcpy(slot_buf_snap, slot_buf, sizeof slot_buf);
    memcpy(slot_snap, node.slot, sizeof slot_snap);
}

/* Hand the node msg[0..len-1] (copied into an exact-size block) and check it against
 * qs_auth_open's verdict; returns the verdict's reason. */
static qs_auth_reason handle(const uint8_t *src, size_t len)
{
    uint8_t *msg = malloc(len ? len : 1);
    check(msg != NULL);
    if (len) memcpy(msg, src, len);
    /* the oracle: the receiver's copy, a store that writes nothing */
    qs_auth_rx sh = node.auth;
    sh.cfg.store = shadow_store;
    const uint8_t *rec;
    size_t rl = 0;
    uint64_t fr = 0;
    qs_auth_reason why = QS_AUTH_R_COUNT;
    would_store = 0;
    const qs_err pe = qs_auth_open(&sh, QS_AUTH_REQUEST, msg, len, &rec, &rl, &fr, &why);
    const bool would_write = pe == QS_OK && sh.persisted != node.auth.persisted;

    snap();
    const qs_auth_rx a0 = node.auth;
    const qs_proto_frame fr0 = node.frame;
    const uint8_t seq0 = node.next_seq;
    const bool synced0 = node.synced;
    const unsigned presents0 = presents, writes0 = nv_writes;
    const uint64_t nv0 = nv;
    const uint32_t ok0 = node.stats.msgs_ok, bad0 = node.stats.msgs_bad;
    const unsigned long b0 = g_aes_blocks;
    const qs_err e = qs_proto_node_handle(&node, msg, len);
    const unsigned long used = g_aes_blocks - b0;
    const size_t mb = mac_blocks(len, tag_len);
    const qs_auth_rx *a = &node.auth;

    if (pe != QS_OK) {
        /* refused whole: its reason counted, nothing else changed */
        check(e == pe);
        check(why > QS_AUTH_R_NONE && why < QS_AUTH_R_COUNT);
        check(reason_count(a, why) == reason_count(&a0, why) + 1u && counters(a) == counters(&a0) + 1u);
        check(memcmp(&ex_snap, &ex, sizeof ex) == 0);
        check(memcmp(fb_snap, fb, sizeof fb) == 0);
        check(memcmp(slot_buf_snap, slot_buf, sizeof slot_buf) == 0);
        check(memcmp(slot_snap, node.slot, sizeof slot_snap) == 0);
        check(memcmp(&fr0, &node.frame, sizeof fr0) == 0);
        check(node.next_seq == seq0 && node.synced == synced0 && presents == presents0);
        check(a->last == a0.last && a->persisted == a0.persisted);
        check(node.stats.msgs_ok == ok0 && node.stats.msgs_bad == bad0 + 1u);
        /* the store is called only for an accepted value (a failing store refuses it) */
        check(nv == nv0 && (why == QS_AUTH_R_STORE ? nv_writes == writes0 + 1u : nv_writes == writes0));
        /* bounded work: two tag computations at most, none before the CRC and version pass */
        check(used <= 2u * mb);
        if (why == QS_AUTH_R_MALFORMED || why == QS_AUTH_R_CRC || why == QS_AUTH_R_EXHAUSTED) check(used == 0);
        if (why == QS_AUTH_R_STALE) check(used == 2u * mb);
        if (why == QS_AUTH_R_AUTH || why == QS_AUTH_R_STORE) check(used >= mb);
        /* the model: a pending accepted reply keeps its place; else this refusal is pending,
         * added to one bound to the same tag bytes */
        if (pend.kind != PEND_REPLY) {
            const uint64_t bind = qs_auth_refusal_fresh(msg, len, (uint8_t)tag_len);
            if (pend.kind != PEND_REFUSAL || pend.bind != bind) {
                pend.kind = PEND_REFUSAL;
                pend.bind = bind;
                pend.n = 0;
                pend.dropped0 = node.stats.replies_dropped;
                memset(pend.standin, 0, sizeof pend.standin);
                if (len >= QS_AUTH_MSG_MIN(tag_len))
                    memcpy(pend.standin + QS_AUTH_HDR_BYTES, msg + len - 4 - tag_len, tag_len);
            }
            if (pend.n < PEND_MAX) {
                pend.reason[pend.n] = proto_reason(why, msg, len);
                pend.rerr[pend.n] = pe;
                pend.floor[pend.n] = a->last;
            }
            pend.n++;
        }
    } else {
        /* accepted: the floor moves to its freshness, the store as the oracle said */
        check(fr > a0.last && fr < QS_AUTH_FRESH_LIMIT);
        check(used == mb);
        /* a STATS or RESET record may have zeroed the counters after the acceptance */
        check((a->accepted == a0.accepted + 1u && counters(a) == counters(&a0) + 1u) || counters(a) == 0u);
        check(a->last == fr && a->persisted == sh.persisted);
        check(would_write ? (nv == would_store && nv_writes == writes0 + 1u) : (nv == nv0 && nv_writes == writes0));
        pend.kind = PEND_REPLY;
        pend.fresh = fr;
        pend.applied = e == QS_OK;
        pend.err = e;
        if (e == QS_OK) {
            qs_proto_reader r;
            check(qs_proto_reader_records(&r, rec, rl) == QS_OK);
            qs_proto_rec pr;
            bool got;
            uint32_t n = 0;
            while (qs_proto_read(&r, &pr, &got) == QS_OK && got) n++;
            pend.ack_n = n;
            pend.ack_first = (uint8_t)(node.next_seq - n);
            check(node.synced && ex.fb.pixels == fb);
        } else {
            /* refused by the protocol (records): nothing but the floor changed */
            check(memcmp(&ex_snap, &ex, sizeof ex) == 0);
            check(memcmp(fb_snap, fb, sizeof fb) == 0);
            check(memcmp(slot_buf_snap, slot_buf, sizeof slot_buf) == 0);
            check(memcmp(slot_snap, node.slot, sizeof slot_snap) == 0);
            check(memcmp(&fr0, &node.frame, sizeof fr0) == 0);
            check(node.next_seq == seq0 && node.synced == synced0 && presents == presents0);
        }
    }
    check(qs_auth_floor(a) >= max_floor);
    max_floor = qs_auth_floor(a);
    check(a->persisted >= a->last && nv == a->persisted); /* the store holds what persisted says */
    check(node.reply_len <= QS_CFG_PROTO_REPLY_MAX);
    free(msg);
    return pe == QS_OK ? QS_AUTH_R_NONE : why;
}

/* Take the pending reply (cap: the buffer offered) and check it against the model. */
static void take_reply(size_t cap)
{
    static uint8_t out[QS_CFG_PROTO_REPLY_MAX + 64];
    const size_t need = node.reply_len + QS_PROTO_CRC_BYTES + tag_len;
    const uint32_t dropped = node.stats.replies_dropped;
    const unsigned long b0 = g_aes_blocks;
    const size_t len = qs_proto_node_take_reply(&node, out, cap);
    const unsigned long used = g_aes_blocks - b0;
    if (pend.kind == PEND_NONE) {
        check(len == 0 && used == 0);
        return;
    }
    check(need <= QS_CFG_PROTO_REPLY_MAX);
    if (cap < need) { /* too short: nothing taken, nothing spent, the reply stays */
        check(len == 0 && used == 0 && node.reply_len + QS_PROTO_CRC_BYTES + tag_len == need);
        return;
    }
    check(len == need && len <= QS_CFG_PROTO_REPLY_MAX);
    check(used == mac_blocks(len, tag_len)); /* one seal */
    const uint8_t *rec;
    size_t rl;
    if (pend.kind == PEND_REPLY) {
        check(qs_auth_check_reply(&acfg, pend.fresh, out, len, &rec, &rl, NULL) == QS_OK);
    } else {
        check(qs_auth_check_refusal(&acfg, pend.standin, QS_AUTH_MSG_MIN(tag_len), out, len, &rec, &rl, NULL) == QS_OK);
        /* not a reply to a request of that freshness (dir); a failed check leaves rec, rl */
        check(qs_auth_check_reply(&acfg, pend.bind, out, len, &rec, &rl, NULL) != QS_OK);
    }
    qs_proto_reader r;
    check(qs_proto_reader_records(&r, rec, rl) == QS_OK);
    qs_proto_rec pr;
    bool got;
    int n = 0, k = 0; /* k: the next expected refusal record, FLOOR = 2i, ERROR = 2i + 1 */
    uint8_t seq = 0;
    qs_proto_reply last;
    memset(&last, 0, sizeof last);
    bool skipped = false;
    while (qs_proto_read(&r, &pr, &got) == QS_OK && got) {
        qs_proto_reply y;
        check(qs_proto_decode_reply(&pr, &y) == QS_OK);
        if (n) check(pr.seq == seq);
        seq = (uint8_t)(pr.seq + 1u);
        if (y.type == QS_PROTO_ERROR) check(y.u.error.err != 0 && y.u.error.reason != QS_PROTO_R_INTERNAL);
        if (pend.kind == PEND_REFUSAL) {
            const int lim = pend.n < PEND_MAX ? pend.n : PEND_MAX;
            check(y.type == QS_PROTO_FLOOR || y.type == QS_PROTO_ERROR);
            /* in order; a record may be missing only if dropped (counted) */
            while (k < 2 * lim && (k % 2 == 0) != (y.type == QS_PROTO_FLOOR)) k++, skipped = true;
            check(k < 2 * lim || pend.n > PEND_MAX);
            if (k < 2 * lim) {
                const int i = k / 2;
                if (y.type == QS_PROTO_FLOOR) check(y.u.floor == pend.floor[i]);
                else
                    check(y.u.error.index == QS_PROTO_INDEX_NONE && y.u.error.reason == pend.reason[i] &&
                          y.u.error.err == (uint8_t)pend.rerr[i]);
                k++;
            }
        }
        last = y;
        n++;
    }
    check(n > 0 && !got);
    if (pend.kind == PEND_REFUSAL) {
        if (k < 2 * pend.n) skipped = true;
        if (skipped) check(dropped > pend.dropped0);
        check(last.type == QS_PROTO_ERROR || skipped);
    } else if (pend.applied) {
        check(last.type == QS_PROTO_ACK && last.u.ack.first_seq == pend.ack_first && last.u.ack.n_records == pend.ack_n);
    } else {
        check(last.type == QS_PROTO_ERROR && last.u.error.err == (uint8_t)pend.err);
    }
    check(node.reply_len <= node.reply_hdr); /* nothing left */
    pend.kind = PEND_NONE;
}

/* Seal records r[0..n-1] with cfg, dir and freshness f into m; 0 if seal refuses f. */
static size_t seal(const qs_auth_cfg *cfg, qs_auth_dir dir, uint64_t f, const uint8_t *r, size_t n, uint8_t *m)
{
    size_t len = 0;
    if (f >= QS_AUTH_FRESH_LIMIT) return 0;
    check(qs_auth_seal(cfg, dir, f, m, MSG_CAP, r, n, &len) == QS_OK);
    return len;
}

/* Seal the tetrahedron's upload and commit into slot, at fresh values, and hand them over. */
static void upload(uint8_t slot, size_t chunk)
{
    static uint8_t buf[1024], m[MSG_CAP];
    qs_proto_writer w;
    check(qs_proto_writer_init(&w, buf, sizeof buf, node.synced ? node.next_seq : 0) == QS_OK);
    check(qs_proto_put_mesh_begin(&w, slot, (uint32_t)tetra_len, qs_crc32(tetra, tetra_len)) == QS_OK);
    for (size_t off = 0; off < tetra_len; off += chunk) {
        size_t n = tetra_len - off < chunk ? tetra_len - off : chunk;
        check(qs_proto_put_mesh_data(&w, slot, (uint32_t)off, tetra + off, n) == QS_OK);
    }
    size_t n = qs_proto_writer_finish(&w) - QS_PROTO_MSG_MIN;
    size_t len = seal(&acfg, QS_AUTH_REQUEST, qs_auth_floor(&node.auth) + 1u, buf + 1, n, m);
    if (!len) return;
    remember(m, len);
    (void)handle(m, len);
    take_reply(sizeof m);
    check(qs_proto_writer_init(&w, buf, sizeof buf, node.next_seq) == QS_OK);
    check(qs_proto_put_mesh_commit(&w, slot) == QS_OK);
    n = qs_proto_writer_finish(&w) - QS_PROTO_MSG_MIN;
    len = seal(&acfg, QS_AUTH_REQUEST, qs_auth_floor(&node.auth) + 1u, buf + 1, n, m);
    if (!len) return;
    remember(m, len);
    (void)handle(m, len);
}

static void node_start(uint64_t floor)
{
    ncfg.auth_floor = floor;
    check(qs_proto_node_init(&node, &ncfg) == QS_OK);
    check(qs_auth_floor(&node.auth) == floor && node.auth.persisted == floor);
    pend.kind = PEND_NONE; /* a restart loses the pending reply */
}

static void setup(rd *r)
{
    static const uint32_t reserves[4] = {0, 1, 16, QS_AUTH_RESERVE_DEFAULT};
    const uint32_t c0 = take(r, 1), c1 = take(r, 1), c2 = take(r, 1), p = take(r, 4), y0 = take(r, 1);
    if (!keys_ready) {
        uint8_t k[16];
        for (int i = 0; i < 16; i++) k[i] = (uint8_t)(i * 29 + 7);
        check(qs_cmac_key_init(&key, k) == QS_OK);
        k[15] ^= 1;
        check(qs_cmac_key_init(&other_key, k) == QS_OK);
        make_tetra();
        keys_ready = true;
    }
    tag_len = 4u + c0 % 13u;
    uint64_t floor;
    switch ((c1 >> 2) & 7) {
    case 1: floor = p; break;
    case 2: floor = UINT64_C(0x100000000) - 256u + p % 256u; break;
    case 3: floor = QS_AUTH_FRESH_LIMIT - 256u + p % 256u; break;
    case 4: floor = (uint64_t)p << 32; break;
    default: floor = 0; break;
    }
    nv = floor, nv_writes = 0, nv_fails = (c1 & 32) != 0;
    presents = 0;
    memset(&acfg, 0, sizeof acfg);
    acfg.key = &key, acfg.node_id = (uint8_t)(1u + c2 % 127u), acfg.tag_len = (uint8_t)tag_len;
    acfg.reserve = reserves[c1 & 3], acfg.store = nv_store, acfg.user = NULL;

    check(qs_exec_init(&ex, fb, sizeof fb, (uint16_t)(y0 % 60 * BAND_ROWS), BAND_ROWS) == QS_OK);
    check(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, zbuf, 320 * BAND_ROWS) == QS_OK);
    memset(slot_buf, 0, sizeof slot_buf);
    for (int i = 0; i < 2; i++) mem[i].buf = (uint8_t *)slot_buf[i], mem[i].cap = SLOT_BYTES;
    memset(&ncfg, 0, sizeof ncfg);
    ncfg.ex = &ex, ncfg.slots = mem, ncfg.n_slots = 2, ncfg.present = present;
    ncfg.auth = &acfg;
    memset(&pend, 0, sizeof pend);
    node_start(floor);
    max_floor = floor;
    /* a frame open, as after FRAME 0, so that drawing records reach the executor (a restart
     * closes it, as on a real node; FRAME records open frames again) */
    node.frame.open = true;
    hist_n = 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < CFG_BYTES) return 0;
    rd r = {data, size};
    setup(&r);
    static uint8_t recs[REC_MAX], m[MSG_CAP];
    for (int ops = 1; r.n && ops <= OPS_MAX; ops++) {
        const uint32_t op = take(&r, 1);
        switch (op & 7) {
        case 0:   /* SEALED */
        case 6:   /* PLAIN */
        case 7: { /* OTHER */
            size_t n = take(&r, 2) % REC_MAX;
            if (n > r.n) n = r.n;
            memcpy(recs, r.p, n);
            r.p += n, r.n -= n;
            const uint64_t fl = qs_auth_floor(&node.auth);
            if ((op & 7) == 6) {
                m[0] = QS_PROTO_VERSION;
                memcpy(m + 1, recs, n);
                fix_crc(m, n + QS_PROTO_MSG_MIN);
                check(handle(m, n + QS_PROTO_MSG_MIN) == QS_AUTH_R_MALFORMED);
                break;
            }
            if ((op & 7) == 7) {
                qs_auth_cfg o = acfg;
                qs_auth_dir dir = QS_AUTH_REQUEST;
                switch ((op >> 3) & 7) {
                case 0: o.node_id = (uint8_t)(1u + acfg.node_id % 127u); break; /* another node */
                case 1: dir = QS_AUTH_REPLY; break;
                case 2: dir = QS_AUTH_REFUSAL; break;
                case 3: o.tag_len = (uint8_t)(4u + (tag_len - 4u + 1u + (op >> 6)) % 13u); break;
                default: o.key = &other_key; break;
                }
                const size_t len = seal(&o, dir, fl + 1u, recs, n, m);
                if (!len) break;
                remember(m, len);
                const qs_auth_reason why = handle(m, len);
                /* never accepted: AUTH, or MALFORMED for a tag longer than the message allows
                 * (EXHAUSTED at the end of the range) */
                check(why == QS_AUTH_R_AUTH || why == QS_AUTH_R_MALFORMED || why == QS_AUTH_R_EXHAUSTED);
                break;
            }
            uint64_t f;
            switch ((op >> 3) & 7) {
            case 4: {
                const uint32_t d = take(&r, 1);
                f = fl >= d ? fl - d : 0u;
                break;
            }
            case 5: f = fl + UINT64_C(0x100000000); break;
            case 6: f = fl + UINT64_C(0x100000001) + take(&r, 1); break;
            case 7: f = (uint64_t)take(&r, 4) | (uint64_t)take(&r, 4) << 32; break;
            default: f = fl + 1u + take(&r, 1); break;
            }
            if (op & 64) fix_seqs(recs, n);
            size_t len = seal(&acfg, QS_AUTH_REQUEST, f, recs, n, m);
            if (!len) break;
            if (op & 128) { /* tampered on the way */
                const size_t pos = take(&r, 2) % len;
                const uint32_t t = take(&r, 1);
                m[pos] ^= (uint8_t)(t | 2u); /* nonzero */
                if (t & 1) fix_crc(m, len);
            }
            remember(m, len);
            (void)handle(m, len);
            break;
        }
        case 1: { /* RAW */
            size_t n = take(&r, 2) % MSG_CAP;
            if (n > r.n) n = r.n;
            (void)handle(r.p, n);
            r.p += n, r.n -= n;
            break;
        }
        case 2: /* REPLAY */
            if (hist_n) {
                const unsigned back = ((op >> 3) & 7) % (hist_n < HIST ? hist_n : HIST);
                const unsigned i = (hist_n - 1u - back) % HIST;
                memcpy(m, hist[i], hist_len[i]);
                (void)handle(m, hist_len[i]);
            }
            break;
        case 3: /* TAKE */
            if (op & 8) take_reply(take(&r, 1) % (QS_CFG_PROTO_REPLY_MAX + 1u));
            take_reply(QS_CFG_PROTO_REPLY_MAX);
            break;
        case 4: /* CTRL */
            if (op & 8) nv_fails = !nv_fails;
            if (op & 16) { /* power cut: the node comes back from its store */
                check(nv >= qs_auth_floor(&node.auth));
                node_start(nv);
                check(qs_auth_floor(&node.auth) >= max_floor);
                max_floor = qs_auth_floor(&node.auth);
            }
            if (op & 32) { /* counted, never answered: no message to bind a reply to */
                const size_t pending = node.reply_len;
                const uint32_t te = node.stats.transport_errors;
                qs_proto_node_transport_error(&node, (qs_isotp_reason)take(&r, 1));
                check(node.reply_len == pending && node.stats.transport_errors == te + 1u);
            }
            break;
        default: /* UPLOAD */
            upload((uint8_t)((op >> 3) & 1), (size_t)(op >> 4) + 1u);
            break;
        }
        if (ops % 4 == 0) take_reply(QS_CFG_PROTO_REPLY_MAX);
    }
    take_reply(QS_CFG_PROTO_REPLY_MAX);
    return 0;
}
