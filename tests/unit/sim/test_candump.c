/* tests/unit/sim/test_candump.c - sim/candump: the candump log parser (good and malformed lines),
 * the formatter (round trip), and the replay into the simulated node (docs/protocol.md's
 * example frames, a corrupted frame, a malformed line). */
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

static char *write_tmp(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/test_candump_%d.log", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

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

static void test_replay_doc_example(void **state)
{
    (void)state;
    /* docs/protocol.md section 3: the example message to node 5 on classic CAN, with the
     * node's FC after the FF, written as candump -L prints it */
    static const uint8_t frames[7][8] = {
        {0x10, 0x30, 0x01, 0x01, 0x10, 0x04, 0x40, 0x01}, {0x21, 0xF0, 0x00, 0x03, 0x11, 0x03, 0x00, 0x00},
        {0x22, 0x00, 0x09, 0x12, 0x1B, 0xA0, 0x00, 0x00}, {0x23, 0xA0, 0x00, 0x00, 0xFF, 0xFF, 0x09, 0xC0},
        {0x24, 0x12, 0x00, 0x80, 0x02, 0x00, 0xFF, 0x3B}, {0x25, 0x09, 0x60, 0x09, 0x00, 0x60, 0x0E, 0x00},
        {0x26, 0xFF, 0x77, 0x09, 0x6B, 0x1A, 0x62, 0x21}};
    char text[2048];
    size_t n = 0;
    for (int i = 0; i < 7; i++) {
        qsim_candump_rec r;
        memset(&r, 0, sizeof r);
        r.has_ts = true, r.t_us = 1700000000000100ull + 200u * (uint64_t)i;
        strcpy(r.ifname, "vcan0");
        r.f.id = 0x605, r.f.len = 8;
        memcpy(r.f.data, frames[i], 8);
        int w = qsim_candump_format(&r, text + n, sizeof text - n);
        assert_true(w > 0);
        n += (size_t)w;
        text[n++] = '\n';
        if (i == 0) n += (size_t)snprintf(text + n, sizeof text - n, "(1700000000.000200) vcan0 685#300000\n");
    }
    text[n] = '\0';
    char *path = write_tmp(text);
    qsim_can_node_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    qsim_can_node *node = calloc(1, sizeof *node);
    qsim_candump_stats st;
    char err[256];
    assert_int_equal(qsim_candump_replay(path, &cfg, node, &st, NULL, err, sizeof err), 0);
    assert_int_equal(st.node_id, 5); /* found from the first request ID */
    assert_int_equal(st.frames, 8);
    assert_int_equal(st.node_frames, 7);
    assert_int_equal(st.other_frames, 1);
    assert_int_equal(node->node.proto.stats.msgs_ok, 1);
    assert_int_equal(node->node.proto.stats.msgs_bad, 0);
    assert_int_equal(node->ex.tris_drawn, 1);
    assert_true(node->tx_frames >= 1); /* the ACK went out (its FF at least) */
    /* pixel for pixel the same as the executor run locally */
    size_t cap = 320 * 240 * 3;
    uint8_t *buf = malloc(cap);
    qs_exec ex;
    local_frame(&ex, buf, cap);
    assert_int_equal(node->ex.fb.width_px, 320);
    assert_int_equal(node->ex.fb.height_px, 240);
    assert_memory_equal(node->ex.fb.pixels, buf, cap);
    qsim_can_node_free(node);

    /* one data byte changed (the second CF): the CRC refuses the message, nothing drawn */
    char *p = strstr(text, "605#21F0000311030000");
    assert_non_null(p);
    p[10] = '1'; /* 03 -> 13: the CLEAR record type byte */
    path = write_tmp(text);
    assert_int_equal(qsim_candump_replay(path, &cfg, node, &st, NULL, err, sizeof err), 0);
    assert_int_equal(node->node.proto.stats.msgs_ok, 0);
    assert_int_equal(node->node.proto.stats.msgs_bad, 1);
    assert_int_equal(node->ex.tris_drawn, 0);
    qs_exec ex0;
    uint8_t *blank = calloc(cap, 1);
    assert_int_equal(qs_exec_init(&ex0, blank, cap, 0, 0), QS_OK);
    assert_memory_equal(node->ex.fb.pixels, blank, cap);
    qsim_can_node_free(node);

    /* a dropped CF: WRONG_SN at the node, a transport error, nothing drawn */
    p = strstr(text, "(1700000000.000500)");
    assert_non_null(p);
    char *eol = strchr(p, '\n');
    memmove(p, eol + 1, strlen(eol + 1) + 1);
    path = write_tmp(text);
    assert_int_equal(qsim_candump_replay(path, &cfg, node, &st, NULL, err, sizeof err), 0);
    assert_int_equal(node->node.proto.stats.msgs_ok, 0);
    assert_true(node->node.proto.stats.transport_errors >= 1);
    assert_int_equal(node->ex.tris_drawn, 0);
    qsim_can_node_free(node);

    /* a malformed line stops the replay with PATH:LINE */
    path = write_tmp("(1.0) vcan0 605#1030010110044001\n(1.1) vcan0 605#21F00003110300\n(1.2) vcan0 605#2G\n");
    assert_int_equal(qsim_candump_replay(path, &cfg, node, &st, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, ":3: "));
    /* no request in the log, no node given */
    path = write_tmp("(1.0) vcan0 123#00\n");
    assert_int_equal(qsim_candump_replay(path, &cfg, node, &st, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "no request frame"));
    /* the node given: other IDs are skipped */
    cfg.node_id = 9;
    assert_int_equal(qsim_candump_replay(path, &cfg, node, &st, NULL, err, sizeof err), 0);
    assert_int_equal(st.node_frames, 0);
    assert_int_equal(st.other_frames, 1);
    qsim_can_node_free(node);
    assert_int_equal(qsim_candump_replay("/nonexistent/x.log", &cfg, node, &st, NULL, err, sizeof err), -1);
    unlink(path);
    free(node), free(buf), free(blank);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_parse_malformed),
        cmocka_unit_test(test_format_roundtrip),
        cmocka_unit_test(test_replay_doc_example),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
