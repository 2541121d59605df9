/* SPDX-License-Identifier: MIT */
/* tests/unit/sim/test_candump.c - sim/candump: the candump log parser (good and malformed lines,
 * candump -L and candump's plain output), the formatter (round trip), and the replay into the
 * simulated node (docs/protocol.md's
 * example frames, a corrupted frame, a dropped frame, what was presented, malformed lines
 * with and without a node given, a log for another node). */
#define _POSIX_C_SOURCE 200809L /* fileno, ftruncate */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "candump.h"
#include "qshade/exec.h"
#include "qshade/proto.h"
#include "proto/doc_example.h"

static int parse(const char *s, qsim_candump_rec *r, char *err)
{
    return qsim_candump_parse_line(s, strlen(s), r, err, 160);
}

static void test_parse_good(void **state)
{
    (void)state;
    qsim_candump_rec r;
    char err[160];
    assert_int_equal(parse("(1700000000.123456) vcan0 605#0211A0ff\n", &r, err), 1);
    assert_true(r.has_ts);
    assert_true(r.t_us == 1700000000123456ull);
    assert_string_equal(r.ifname, "vcan0");
    assert_int_equal(r.f.id, 0x605);
    assert_int_equal(r.f.flags, 0);
    assert_int_equal(r.f.len, 4);
    assert_int_equal(r.f.data[0], 0x02), assert_int_equal(r.f.data[2], 0xA0), assert_int_equal(r.f.data[3], 0xFF);

    /* CAN FD: flags nibble 5 = BRS | FDF as candump prints on 6.x; 12 bytes is an FD length */
    assert_int_equal(parse("(1.000001) can0 7FF##5112233445566778899AABBCC", &r, err), 1);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_FD | QS_CAN_FLAG_BRS);
    assert_int_equal(r.f.len, 12);
    assert_int_equal(r.f.data[11], 0xCC);
    assert_true(r.t_us == 1000001u);
    assert_int_equal(parse("605##0", &r, err), 1); /* FD, no BRS, empty */
    assert_int_equal(r.f.flags, QS_CAN_FLAG_FD);
    assert_int_equal(r.f.len, 0);

    /* bare frame (cansend syntax), '.' separators, 29-bit ID, CRLF */
    assert_int_equal(parse("12345678#11.22.33\r\n", &r, err), 1);
    assert_false(r.has_ts);
    assert_string_equal(r.ifname, "");
    assert_int_equal(r.f.id, 0x12345678);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_EXT);
    assert_int_equal(r.f.len, 3);

    /* remote frames, empty classic frame, _D suffix, fraction shorter than 6 digits */
    assert_int_equal(parse("(5.5) vcan0 123#R", &r, err), 1);
    assert_true(r.rtr);
    assert_int_equal(r.f.len, 0);
    assert_true(r.t_us == 5500000u);
    /* fraction digits beyond 6 dropped, however many (candump.h) */
    assert_int_equal(parse("(7.123456789) vcan0 123#00", &r, err), 1);
    assert_true(r.t_us == 7123456u);
    assert_int_equal(parse("(7.1234567890123) vcan0 123#00", &r, err), 1);
    assert_true(r.t_us == 7123456u);
    assert_int_equal(parse("123#R8", &r, err), 1);
    assert_int_equal(r.f.len, 8);
    assert_int_equal(parse("123#", &r, err), 1);
    assert_int_equal(r.f.len, 0);
    assert_int_equal(parse("123#1122334455667788_E", &r, err), 1);
    assert_int_equal(r.f.len, 8);

    /* error frame: candump prints CAN_ERR_FLAG as bit 0x20000000 of an 8-digit ID */
    assert_int_equal(parse("(2.0) vcan0 20000040#0000000000000000", &r, err), 1);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_ERR);
    assert_int_equal(r.f.id, 0x40); /* CAN_ERR_BUSOFF */

    /* direction marker of candump -x logs */
    assert_int_equal(parse("(3.0) vcan0 605#01 R", &r, err), 1);
    assert_int_equal(r.f.len, 1);
    assert_int_equal(parse("(3.0) vcan0 605#01 T", &r, err), 1);

    /* nothing: blank, spaces, comments */
    assert_int_equal(parse("", &r, err), 0);
    assert_int_equal(parse("   \t\n", &r, err), 0);
    assert_int_equal(parse("# recorded on the bench", &r, err), 0);
}

static void test_parse_malformed(void **state)
{
    (void)state;
    static const struct { const char *line, *why; } bad[] = {
        {"(1.0) vcan0 605", "no '#'"},
        {"(1.0) vcan0 6051#00", "3 (11-bit) or 8"},
        {"(1.0) vcan0 60#00", "3 (11-bit) or 8"},
        {"800#00", "beyond 7FF"},
        {"40000000#00", "beyond 1FFFFFFF"},
        {"6G5#00", "bad hex digit in the CAN ID"},
        {"605#0", "odd number"},
        {"605#zz11", "bad hex digit in the data"},
        {"605#112233445566778899", "more than 8"},
        {"605##511223344556677889900", "not a CAN FD length"}, /* 11 bytes */
        {"605##", "flags digit"},
        {"605##G11", "flags digit"},
        {"605##1112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF0011", "more than 64"},
        {"605#R9", "remote"},
        {"605#RX", "remote"},
        {"605#11223344_9", "'_' DLC"},
        {"605#1122334455667788_3", "'_' DLC"},
        {"20000040#0000", "8 data bytes"},
        {"20000040##000", "cannot be CAN FD"},
        {"(1.0 vcan0 605#00", "timestamp"},
        {"() vcan0 605#00", "timestamp"},
        {"(a.1) vcan0 605#00", "seconds"},
        {"(1.x) vcan0 605#00", "fraction"},
        {"(1.0)", "no frame"},
        {"(1.0) vcan0 605#00 extra more", "too many fields"},
        {"(1.0) a b c d e f", "too many fields"},
        {"(1.0) vcan0#1 605#00", "interface"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        qsim_candump_rec r;
        char err[160] = "";
        int rc = parse(bad[i].line, &r, err);
        if (rc != -1 || !strstr(err, bad[i].why)) fail_msg("'%s': rc %d, err '%s' (want '%s')", bad[i].line, rc, err, bad[i].why);
    }
    /* a NUL inside the line and an over-long line */
    qsim_candump_rec r;
    char err[160];
    assert_int_equal(qsim_candump_parse_line("605#00\0" "11", 9, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "NUL"));
    char lng[QSIM_CANDUMP_MAX_LINE + 10];
    memset(lng, ' ', sizeof lng);
    memcpy(lng, "605#00", 6);
    assert_int_equal(qsim_candump_parse_line(lng, sizeof lng, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "too long"));
    assert_int_equal(qsim_candump_parse_line(NULL, 0, &r, NULL, 0), -1); /* err may be NULL */
}

/* candump's plain output (without -L): the lines as candump prints them (can-utils lib.c's long
 * frame form: "%03X  " then " [%d] " for classic, "[%02d] " for CAN FD, " %02X" per byte) */
static void test_parse_plain(void **state)
{
    (void)state;
    qsim_candump_rec r;
    char err[160];
    assert_int_equal(parse("  vcan0  606   [8]  10 3C 02 23 10 02 01 00\n", &r, err), 1);
    assert_false(r.has_ts);
    assert_string_equal(r.ifname, "vcan0");
    assert_int_equal(r.f.id, 0x606);
    assert_int_equal(r.f.flags, 0);
    assert_int_equal(r.f.len, 8);
    assert_int_equal(r.f.data[0], 0x10), assert_int_equal(r.f.data[1], 0x3C), assert_int_equal(r.f.data[7], 0x00);

    /* CAN FD: two length digits; 12 bytes; no BRS unless -x printed B */
    assert_int_equal(parse("  vcan0  606  [12]  01 02 03 04 05 06 07 08 09 0A 0B 0C", &r, err), 1);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_FD);
    assert_int_equal(r.f.len, 12);
    assert_int_equal(r.f.data[11], 0x0C);
    assert_int_equal(parse("  vcan0  686  [03]  30 00 00", &r, err), 1); /* an FD frame of 3 bytes */
    assert_int_equal(r.f.flags, QS_CAN_FLAG_FD);
    assert_int_equal(r.f.len, 3);
    char fd64[512];
    int n = snprintf(fd64, sizeof fd64, "  can0  606  [64] ");
    for (int i = 0; i < 64; i++) n += snprintf(fd64 + n, sizeof fd64 - (size_t)n, " %02X", i);
    assert_int_equal(parse(fd64, &r, err), 1);
    assert_int_equal(r.f.len, 64);
    assert_int_equal(r.f.data[63], 63);

    /* timestamps: absolute (-t a), relative (-t d) */
    assert_int_equal(parse("(1700000000.123456)  vcan0  605   [2]  02 11", &r, err), 1);
    assert_true(r.has_ts && r.t_us == 1700000000123456ull);
    assert_int_equal(parse(" (000.000250)  vcan0  605   [0] ", &r, err), 1);
    assert_true(r.t_us == 250u);
    assert_int_equal(r.f.len, 0);

    /* -x: direction and the BRS / ESI flags */
    assert_int_equal(parse("(1.0)  vcan0  TX B -  606  [08]  01 02 03 04 05 06 07 08", &r, err), 1);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_FD | QS_CAN_FLAG_BRS);
    assert_int_equal(parse("(1.0)  vcan0  RX - -  605   [1]  55", &r, err), 1);
    assert_int_equal(r.f.flags, 0);
    assert_int_equal(r.f.data[0], 0x55);

    /* 29-bit ID, remote frames, error frames, the ASCII column of -a */
    assert_int_equal(parse("  vcan1  1ABCDEF0   [3]  01 02 03", &r, err), 1);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_EXT);
    assert_int_equal(r.f.id, 0x1ABCDEF0);
    assert_int_equal(parse("  vcan0  123   [4]  remote request", &r, err), 1);
    assert_true(r.rtr);
    assert_int_equal(r.f.len, 4);
    assert_int_equal(parse("  vcan0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME", &r, err), 1);
    assert_int_equal(r.f.flags, QS_CAN_FLAG_ERR);
    assert_int_equal(r.f.id, 0x4);
    assert_int_equal(parse("  vcan0  20000004   [8]  00 04 00 00 00 00 00 00", &r, err), 1);
    assert_int_equal(parse("  vcan0  605   [4]  41 42 20 43   'AB C'", &r, err), 1);
    assert_int_equal(r.f.len, 4);
    assert_int_equal(r.f.data[2], 0x20);

    static const struct { const char *line, *why; } bad[] = {
        {"  vcan0  606   [8]  10 3C 02", "fewer data bytes"},
        {"  vcan0  606   [2]  10 3C 02", "more data bytes"},
        {"  vcan0  606   [9]  10 3C 02 23 10 02 01 00 00", "longer than 8"},
        {"  vcan0  606  [11]  00", "not a CAN FD length"},
        {"  vcan0  606  [65]  00", "not a CAN FD length"},
        {"  vcan0  606   [x]  00", "bad length field"},
        {"  vcan0  606   []", "bad length field"},
        {"  vcan0  606   [123]  00", "bad length field"},
        {"  vcan0  606   [2]  1 22", "bad data byte"},
        {"  vcan0  606   [2]  123 2", "bad data byte"},
        {"  vcan0  606   [1]  G0", "bad data byte"},
        {"  vcan0  6061   [1]  00", "3 (11-bit) or 8"},
        {"  vcan0  806   [1]  00", "beyond 7FF"},
        {"  vcan0  TX B -  606   [1]  00", "classic frame"},
        {"  vcan0  20000004  [08]  00 00 00 00 00 00 00 00", "cannot be CAN FD"},
        {"  vcan0  20000004   [2]  00 00", "8 data bytes"},
        {"  vcan0  20000004   [8]  remote request", "remote frame"},
        {"  vcan0  123   [4]  remote", "remote"},
        {"  vcan0  123   [4]  remote request now", "remote"},
        {"  vcan0  123   [1]  00 ERRORFRAME", "more data bytes"},
        {"  vcan0  20000004   [8]  00 00 00 00 00 00 00 00 ERRORFRAME x", "after ERRORFRAME"},
        {"  vcan0#1  606   [1]  00", "interface"},
        {"  averyveryverylongname0  606   [1]  00", "interface"},
        {"(1.x)  vcan0  606   [1]  00", "fraction"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        char e[160] = "";
        int rc = parse(bad[i].line, &r, e);
        if (rc != -1 || !strstr(e, bad[i].why)) fail_msg("'%s': rc %d, err '%s' (want '%s')", bad[i].line, rc, e, bad[i].why);
    }

    /* what a plain line holds formats as the candump -L line of the same frame */
    static const struct { const char *plain, *l; } same[] = {
        {"(1700000000.123456)  vcan0  605   [4]  02 11 A0 FF", "(1700000000.123456) vcan0 605#0211A0FF"},
        {"(0.000001)  can0  TX B -  7FF  [12]  11 22 33 44 55 66 77 88 99 AA BB CC",
         "(0.000001) can0 7FF##5112233445566778899AABBCC"},
        {"  vcan0  123   [8]  remote request", "vcan0 123#R8"},
        {"(2.000000)  vcan0  20000040   [8]  00 00 00 00 00 00 00 00   ERRORFRAME",
         "(2.000000) vcan0 20000040#0000000000000000"},
    };
    for (size_t i = 0; i < sizeof same / sizeof *same; i++) {
        char buf[QSIM_CANDUMP_MAX_LINE];
        qsim_candump_rec r2;
        assert_int_equal(parse(same[i].plain, &r, err), 1);
        assert_true(qsim_candump_format(&r, buf, sizeof buf) > 0);
        assert_string_equal(buf, same[i].l);
        assert_int_equal(parse(same[i].l, &r2, err), 1);
        assert_memory_equal(&r, &r2, sizeof r);
    }
}

static void test_format_roundtrip(void **state)
{
    (void)state;
    static const char *lines[] = {
        "(1700000000.123456) vcan0 605#0211A0FF",
        "(0.000001) can0 7FF##5112233445566778899AABBCC",
        "(12.500000) vcan0 12345678#112233",
        "vcan0 123#R8",
        "123#",
        "(2.000000) vcan0 20000040#0000000000000000",
        "605##4",
    };
    for (size_t i = 0; i < sizeof lines / sizeof *lines; i++) {
        qsim_candump_rec r, r2;
        char buf[QSIM_CANDUMP_MAX_LINE], err[160];
        assert_int_equal(parse(lines[i], &r, err), 1);
        int n = qsim_candump_format(&r, buf, sizeof buf);
        assert_true(n > 0);
        assert_string_equal(buf, lines[i]);
        assert_int_equal(parse(buf, &r2, err), 1);
        assert_memory_equal(&r, &r2, sizeof r);
    }
    qsim_candump_rec r;
    char small[8], err[160];
    assert_int_equal(parse("(1.0) vcan0 605#0211", &r, err), 1);
    assert_int_equal(qsim_candump_format(&r, small, sizeof small), -1);
}

static char *write_tmp_n(const char *text, size_t n)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/test_candump_%d.log", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, n, f), n);
    fclose(f);
    return path;
}
static char *write_tmp(const char *text) { return write_tmp_n(text, strlen(text)); }

/* the same commands through the executor directly */
static void local_frame(qs_exec *ex, uint8_t *buf, size_t cap)
{
    assert_int_equal(qs_exec_init(ex, buf, cap, 0, 0), QS_OK);
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_VIEWPORT, c.u.viewport.w = 320, c.u.viewport.h = 240;
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
    c.type = QS_CMD_CLEAR, c.u.rgb[0] = c.u.rgb[1] = c.u.rgb[2] = 0;
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
    c.type = QS_CMD_TRI;
    const int32_t xy[3][2] = {{10, 10}, {300, 40}, {150, 230}};
    const uint8_t g[3] = {255, 59, 119};
    for (int k = 0; k < 3; k++) {
        c.u.tri[k].p.x_q4 = xy[k][0] * 16, c.u.tri[k].p.y_q4 = xy[k][1] * 16;
        c.u.tri[k].rgb[0] = 255, c.u.tri[k].rgb[1] = g[k], c.u.tri[k].rgb[2] = 9;
    }
    assert_int_equal(qs_exec_apply(ex, &c), QS_OK);
}

/* the diagnostics a replay printed, read back from the tmpfile it wrote them to */
static char diag_text[8192];
static const char *diag_read(FILE *d)
{
    rewind(d);
    size_t n = fread(diag_text, 1, sizeof diag_text - 1, d);
    diag_text[n] = '\0';
    rewind(d);
    assert_int_equal(ftruncate(fileno(d), 0), 0);
    return diag_text;
}

static int replay(const char *path, const qsim_can_node_cfg *cfg, qsim_can_node *node, qsim_candump_stats *st,
                  FILE *diag, char *err)
{
    return qsim_candump_replay(path, cfg, node, st, diag, NULL, err, 256);
}

/* "PATH:LINE: what" for the log written by write_tmp */
static void assert_diag(const char *d, const char *path, unsigned line, const char *what)
{
    char want[256];
    snprintf(want, sizeof want, "%s:%u: %s", path, line, what);
    if (!strstr(d, want)) fail_msg("diagnostics lack '%s':\n%s", want, d);
}

static void test_replay_doc_example(void **state)
{
    (void)state;
    /* docs/protocol.md section 3: the example message to node 5 on classic CAN, with the
     * node's FC after the FF, written as candump -L prints it */
    char text[2048];
    size_t n = 0;
    for (int i = 0; i < 9; i++) {
        qsim_candump_rec r;
        memset(&r, 0, sizeof r);
        r.has_ts = true, r.t_us = 1700000000000100ull + 200u * (uint64_t)i;
        strcpy(r.ifname, "vcan0");
        r.f.id = 0x605, r.f.len = doc_frame_len[i];
        memcpy(r.f.data, doc_frames[i], r.f.len);
        int w = qsim_candump_format(&r, text + n, sizeof text - n);
        assert_true(w > 0);
        n += (size_t)w;
        text[n++] = '\n';
        if (i == 0) n += (size_t)snprintf(text + n, sizeof text - n, "(1700000000.000200) vcan0 685#300000\n");
    }
    text[n] = '\0';
    char *path = write_tmp(text);
    FILE *diag = tmpfile();
    assert_non_null(diag);
    qsim_can_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    qsim_can_node *node = calloc(1, sizeof *node);
    qsim_candump_stats st;
    char err[256];
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(st.node_id, 5); /* found from the first request ID */
    assert_int_equal(st.frames, 10);
    assert_int_equal(st.node_frames, 9);
    assert_int_equal(st.other_frames, 1);
    assert_int_equal(st.errors, 0);
    assert_string_equal(diag_read(diag), "");
    assert_int_equal(node->node.proto.stats.msgs_ok, 1);
    assert_int_equal(node->node.proto.stats.msgs_bad, 0);
    assert_int_equal(node->ex.tris_drawn, 1);
    assert_true(node->tx_frames >= 1); /* the ACK went out (its FF at least) */
    /* the example ends with PRESENT: presented at its last frame's line */
    assert_int_equal(node->shown_count, 1);
    assert_int_equal(st.present_line, 10);
    /* pixel for pixel the same as the executor run locally */
    size_t cap = 320 * 240 * 3;
    uint8_t *buf = malloc(cap);
    qs_exec ex;
    local_frame(&ex, buf, cap);
    assert_int_equal(node->ex.fb.width_px, 320);
    assert_int_equal(node->ex.fb.height_px, 240);
    assert_memory_equal(node->ex.fb.pixels, buf, cap);
    qsim_can_node_free(node);

    /* the same example as candump prints it without -L: the same frame drawn and presented */
    char plain[4096];
    size_t pn = 0;
    for (const char *line = text; *line;) {
        const char *nl = strchr(line, '\n');
        qsim_candump_rec r;
        assert_int_equal(qsim_candump_parse_line(line, (size_t)(nl - line), &r, err, 160), 1);
        pn += (size_t)snprintf(plain + pn, sizeof plain - pn, "(%llu.%06llu)  %s  %03X   [%u] ",
                               (unsigned long long)(r.t_us / 1000000u), (unsigned long long)(r.t_us % 1000000u),
                               r.ifname, (unsigned)r.f.id, (unsigned)r.f.len);
        for (unsigned k = 0; k < r.f.len; k++) pn += (size_t)snprintf(plain + pn, sizeof plain - pn, " %02X", r.f.data[k]);
        plain[pn++] = '\n';
        line = nl + 1;
    }
    plain[pn] = '\0';
    path = write_tmp(plain);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(st.node_id, 5);
    assert_int_equal(st.frames, 10);
    assert_int_equal(st.errors, 0);
    assert_string_equal(diag_read(diag), "");
    assert_int_equal(node->shown_count, 1);
    assert_int_equal(st.present_line, 10);
    assert_memory_equal(node->ex.fb.pixels, buf, cap);
    qsim_can_node_free(node);

    /* one data byte changed (the second CF): the CRC refuses the message, nothing drawn; the
     * refusal is reported at the line of its last frame */
    char *p = strstr(text, "605#2203120300000009");
    assert_non_null(p);
    p[6] = '1'; /* 03 -> 13: the CLEAR record type byte */
    path = write_tmp(text);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(node->node.proto.stats.msgs_ok, 0);
    assert_int_equal(node->node.proto.stats.msgs_bad, 1);
    assert_int_equal(node->ex.tris_drawn, 0);
    assert_int_equal(st.errors, 1);
    assert_int_equal(st.first_error_line, 10);
    assert_diag(diag_read(diag), path, 10, "message refused by node 5: CRC (QS_EPROTO)\n");
    qs_exec ex0;
    uint8_t *blank = calloc(cap, 1);
    assert_int_equal(qs_exec_init(&ex0, blank, cap, 0, 0), QS_OK);
    assert_memory_equal(node->ex.fb.pixels, blank, cap);
    qsim_can_node_free(node);

    /* a dropped CF: WRONG_SN at the node at the line after the gap, then the rest of the
     * message's frames ignored (one line for the run), a transport error, nothing drawn */
    p = strstr(text, "(1700000000.000500)");
    assert_non_null(p);
    char *eol = strchr(p, '\n');
    memmove(p, eol + 1, strlen(eol + 1) + 1);
    path = write_tmp(text);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(node->node.proto.stats.msgs_ok, 0);
    assert_true(node->node.proto.stats.transport_errors >= 1);
    assert_int_equal(node->ex.tris_drawn, 0);
    assert_int_equal(st.errors, 6);
    assert_int_equal(st.first_error_line, 4);
    const char *d = diag_read(diag);
    assert_diag(d, path, 4, "node 5 dropped the request it was receiving: isotp:WRONG_SN (that message is lost)\n");
    assert_diag(d, path, 5, "frame ignored by node 5's ISO-TP: isotp:CF_UNEXP (and 4 more frames, the last on line 9)\n");
    qsim_can_node_free(node);

    /* a malformed line stops the replay with PATH:LINE */
    path = write_tmp("(1.0) vcan0 605#1030010110044001\n(1.1) vcan0 605#21F00003110300\n(1.2) vcan0 605#2G\n");
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), -1);
    assert_non_null(strstr(err, ":3: "));
    assert_int_equal(replay("/nonexistent/x.log", &cfg, node, &st, diag, err), -1);
    assert_non_null(strstr(err, "cannot open"));
    unlink(path);
    fclose(diag);
    free(node), free(buf), free(blank);
}

/* A message as a client sends it on classic CAN (SF, or FF + CFs), as log lines to node 5
 * without timestamps; returns the number of lines appended. */
static int put_msg(char *text, size_t cap, const uint8_t *msg, size_t len)
{
    qsim_candump_rec r;
    memset(&r, 0, sizeof r);
    r.f.id = 0x605;
    int lines = 0;
    size_t n = strlen(text), pos = 0;
    unsigned sn = 1;
    while (pos < len || !lines) {
        size_t k;
        if (!lines && len <= 7) {
            r.f.data[0] = (uint8_t)len, k = len;
            memcpy(r.f.data + 1, msg, k);
            r.f.len = (uint8_t)(1 + k);
        } else if (!lines) {
            r.f.data[0] = (uint8_t)(0x10 | len >> 8), r.f.data[1] = (uint8_t)len, k = 6;
            memcpy(r.f.data + 2, msg, k);
            r.f.len = 8;
        } else {
            k = len - pos < 7 ? len - pos : 7;
            r.f.data[0] = (uint8_t)(0x20 | (sn++ & 15));
            memcpy(r.f.data + 1, msg + pos, k);
            r.f.len = (uint8_t)(1 + k);
        }
        pos += k;
        int w = qsim_candump_format(&r, text + n, cap - n - 1);
        assert_true(w > 0);
        n += (size_t)w;
        text[n++] = '\n';
        text[n] = '\0';
        lines++;
    }
    return lines;
}

/* A message of PRESENT(id, n_msgs), with FRAME(next) after it when next != 0, or of FRAME(next)
 * + CLEAR white when present is false. */
static size_t msg_frame(uint8_t *buf, size_t cap, uint8_t seq, bool present, uint16_t id, uint16_t n_msgs)
{
    qs_proto_writer w;
    assert_int_equal(qs_proto_writer_init(&w, buf, cap, seq), QS_OK);
    if (present) {
        assert_int_equal(qs_proto_put_present(&w, id, n_msgs), QS_OK);
    } else {
        assert_int_equal(qs_proto_put_frame(&w, id), QS_OK);
        qs_cmd c;
        memset(&c, 0, sizeof c);
        c.type = QS_CMD_CLEAR, c.u.rgb[0] = c.u.rgb[1] = c.u.rgb[2] = 255;
        assert_int_equal(qs_proto_put_cmd(&w, &c), QS_OK);
    }
    return qs_proto_writer_finish(&w);
}

/* The image is the last frame presented: the doc example without its PRESENT, then that
 * PRESENT, then a white frame (FRAME + CLEAR) whose PRESENT is lost (FF dropped, or the log cut
 * after it): the executor holds the white CLEAR, the copy presented the example's frame. */
static void test_replay_presented(void **state)
{
    (void)state;
    /* docs/protocol.md's example up to its TRI (seq 0x10..0x13), as one CAN FD frame */
    static const char doc[] = "00350223100201000111044001f00003120300000009131ba00000a00000ffff09c01200800200ff3b"
                              "09600900600e00ff7709cb7edcb6CCCCCCCCCCCCCCCCCC";
    char text[4096];
    snprintf(text, sizeof text, "# docs/protocol.md's example without PRESENT, one CAN FD frame\n605##1%s\n", doc);
    int line = 2;
    uint8_t m[64];
    line += put_msg(text, sizeof text, m, msg_frame(m, sizeof m, 0x14, true, 1, 2)); /* its PRESENT */
    const int p1 = line;
    line += put_msg(text, sizeof text, m, msg_frame(m, sizeof m, 0x15, false, 2, 0)); /* FRAME 2, white */
    const int c_last = line;
    size_t base = strlen(text);
    line += put_msg(text, sizeof text, m, msg_frame(m, sizeof m, 0x17, true, 2, 2)); /* FF, CF */
    const int p2_ff = c_last + 1, p2 = line;

    size_t cap = 320 * 240 * 3;
    uint8_t *buf = malloc(cap);
    qs_exec ex;
    local_frame(&ex, buf, cap);
    qsim_can_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    qsim_can_node *node = calloc(1, sizeof *node);
    qsim_candump_stats st;
    char err[256];
    FILE *diag = tmpfile();
    assert_non_null(diag);

    /* every message applied: the last PRESENT shows the white frame */
    char *path = write_tmp(text);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(node->node.proto.stats.msgs_ok, 4);
    assert_int_equal(node->shown_count, 2);
    assert_int_equal(st.present_line, p2);
    assert_int_equal(st.errors, 0);
    assert_int_equal(node->shown_fb.width_px, 320), assert_int_equal(node->shown_fb.height_px, 240);
    for (size_t i = 0; i < cap; i++)
        if (node->shown_fb.pixels[i] != 255) fail_msg("presented byte %zu is %u, not white", i, node->shown_fb.pixels[i]);
    qsim_can_node_free(node);

    /* the last PRESENT's FF dropped: its CF is ignored; the image is the example's frame */
    char save[4096];
    strcpy(save, text);
    char *eol = strchr(text + base, '\n');
    memmove(text + base, eol + 1, strlen(eol + 1) + 1);
    path = write_tmp(text);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(node->node.proto.stats.msgs_ok, 3);
    assert_int_equal(node->shown_count, 1);
    assert_int_equal(st.present_line, p1);
    assert_int_equal(st.errors, 1);
    assert_diag(diag_read(diag), path, p2_ff, "frame ignored by node 5's ISO-TP: isotp:CF_UNEXP\n");
    assert_int_equal(node->shown_fb.width_px, 320), assert_int_equal(node->shown_fb.height_px, 240);
    assert_memory_equal(node->shown_fb.pixels, buf, cap);
    assert_int_equal(node->ex.fb.pixels[0], 255); /* the executor's buffer: the CLEAR after it */
    qsim_can_node_free(node);

    /* the log cut after that FF: the node times out waiting for the CF, reported at the FF */
    strcpy(text, save);
    eol = strchr(text + base, '\n');
    eol[1] = '\0';
    path = write_tmp(text);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(node->shown_count, 1);
    assert_int_equal(st.present_line, p1);
    assert_diag(diag_read(diag), path, p2_ff, "node 5 dropped the request it was receiving: isotp:TIMEOUT_CR");
    assert_memory_equal(node->shown_fb.pixels, buf, cap);
    qsim_can_node_free(node);

    /* the first PRESENT's message changed (its seq byte): refused (CRC), and then every later
     * message too, each with its line and reason (the node still wants seq 0x14) */
    strcpy(text, save);
    char *p = strstr(text, "605#100C022014");
    assert_non_null(p);
    memcpy(p, "605#100C022020", 14);
    path = write_tmp(text);
    assert_int_equal(replay(path, &cfg, node, &st, diag, err), 0);
    assert_int_equal(node->shown_count, 0);
    assert_int_equal(st.present_line, 0);
    assert_int_equal(st.errors, 3);
    assert_int_equal(st.first_error_line, p1);
    const char *d = diag_read(diag);
    assert_diag(d, path, p1, "message refused by node 5: CRC (QS_EPROTO)\n");
    assert_diag(d, path, c_last, "message refused by node 5: SEQ_GAP (QS_EPROTO) at record 0 (FRAME seq 0x15); the node expects seq 0x14\n");
    assert_diag(d, path, p2, "message refused by node 5: SEQ_GAP (QS_EPROTO) at record 0 (PRESENT seq 0x17); the node expects seq 0x14\n");
    qsim_can_node_free(node);
    unlink(path);
    fclose(diag);
    free(node), free(buf);
}

/* The node search (no node given) reports a malformed line before the first request as the
 * replay does; a node given without a frame in the log is an error naming the nodes seen. */
static void test_replay_search(void **state)
{
    (void)state;
    qsim_can_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    qsim_can_node *node = calloc(1, sizeof *node);
    qsim_candump_stats st;
    char err[256], want[320];
    static const char good[] = "(1.0) vcan0 605#0401200000\n";
    for (int given = 0; given < 2; given++) {
        cfg.node_id = given ? 5 : 0;
        /* candump's plain output instead of -L: read as well (the request found on line 2) */
        char *dflt = write_tmp("# candump vcan0\n  vcan0  605   [8]  10 30 01 01 10 04 40 01\n"
                               "  vcan0  685   [3]  30 00 00\n");
        assert_int_equal(replay(dflt, &cfg, node, &st, NULL, err), 0);
        assert_int_equal(st.node_id, 5);
        assert_int_equal(st.node_frames, 1);
        assert_int_equal(st.other_frames, 1);
        qsim_can_node_free(node);
        /* a malformed plain line among them is named by its line, the node given or not */
        dflt = write_tmp("  vcan0  123   [1]  00\n  vcan0  605   [8]  10 30 01\n(1.0) vcan0 605#00\n");
        assert_int_equal(replay(dflt, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:2: fewer data bytes than the length field says", dflt);
        assert_string_equal(err, want);
        /* the only request frame malformed */
        dflt = write_tmp("(1.0) vcan0 123#00\n(1.1) vcan0 605#0G\n");
        assert_int_equal(replay(dflt, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:2: bad hex digit in the data", dflt);
        assert_string_equal(err, want);
        /* malformed lines before a good request frame, and after it */
        char *path = write_tmp("# bench log\n(0.5) vcan0 123#11\n(0.6) vcan0 123#1\n(1.0) vcan0 605#0401200000\n");
        assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:3: odd number of hex digits in the data", path);
        assert_string_equal(err, want);
        path = write_tmp("\n\n(0.5) vcan0 12#11\n(1.0) vcan0 605#0401200000\n");
        assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:3: CAN ID must have 3 (11-bit) or 8 (29-bit) hex digits", path);
        assert_string_equal(err, want);
        char lng[QSIM_CANDUMP_MAX_LINE + 40];
        memset(lng, ' ', sizeof lng);
        memcpy(lng, "123#00", 6);
        lng[sizeof lng - 2] = '\n', lng[sizeof lng - 1] = '\0';
        char text[sizeof lng + 64];
        snprintf(text, sizeof text, "%s%s", lng, good);
        path = write_tmp(text);
        assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:1: line too long", path);
        assert_non_null(strstr(err, want));
        /* a NUL byte, also first on its line, is refused as the parser refuses it */
        static const char nul[] = "(0.5) vcan0 123#11\n\0(0.6) vcan0 123#11\n(1.0) vcan0 605#0401200000\n";
        path = write_tmp_n(nul, sizeof nul - 1);
        assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:2: NUL byte in the line", path);
        assert_string_equal(err, want);
        /* the longest line, CR LF after it */
        memset(lng, 'x', QSIM_CANDUMP_MAX_LINE);
        lng[0] = '#';
        memcpy(lng + QSIM_CANDUMP_MAX_LINE, "\r\n", 3);
        snprintf(text, sizeof text, "%s%s", lng, good);
        path = write_tmp(text);
        assert_int_equal(replay(path, &cfg, node, &st, NULL, err), 0);
        assert_int_equal(st.lines, 2);
        qsim_can_node_free(node);
        /* the same lines after the request: stopped there too */
        snprintf(text, sizeof text, "%s(1.1) vcan0 605#2\n", good);
        path = write_tmp(text);
        assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
        snprintf(want, sizeof want, "%s:2: odd number of hex digits in the data", path);
        assert_string_equal(err, want);
    }

    /* another node given: nothing to replay, the nodes the log has requests for */
    char *path = write_tmp("(1.0) vcan0 605#0401200000\n(1.1) vcan0 685#0101\n(1.2) vcan0 607#0101\n(1.3) vcan0 605#00\n");
    cfg.node_id = 9;
    assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
    snprintf(want, sizeof want, "%s: no frame for node 9 (request ID 609) in the log; requests in it go to node 5, 7", path);
    assert_string_equal(err, want);
    cfg.node_id = 7;
    assert_int_equal(replay(path, &cfg, node, &st, NULL, err), 0);
    assert_int_equal(st.node_id, 7);
    assert_int_equal(st.node_frames, 1);
    assert_int_equal(st.other_frames, 3);
    qsim_can_node_free(node);
    cfg.node_id = 0;
    assert_int_equal(replay(path, &cfg, node, &st, NULL, err), 0);
    assert_int_equal(st.node_id, 5);
    qsim_can_node_free(node);

    /* no request at all */
    path = write_tmp("(1.0) vcan0 123#00\n(1.1) vcan0 685#00\n(1.2) vcan0 605#R\n");
    assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
    snprintf(want, sizeof want, "%s: no request frame (ID 601..67F) in the log", path);
    assert_string_equal(err, want);
    cfg.node_id = 5;
    assert_int_equal(replay(path, &cfg, node, &st, NULL, err), -1);
    snprintf(want, sizeof want, "%s: no frame for node 5 (request ID 605) in the log", path);
    assert_string_equal(err, want);
    unlink(path);
    free(node);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_parse_malformed),
        cmocka_unit_test(test_parse_plain),
        cmocka_unit_test(test_format_roundtrip),
        cmocka_unit_test(test_replay_doc_example),
        cmocka_unit_test(test_replay_presented),
        cmocka_unit_test(test_replay_search),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
