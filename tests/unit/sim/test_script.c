/* SPDX-License-Identifier: MIT */
/* tests/unit/sim/test_script.c - the .qss text-script parser (sim/script.c). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "script.h"

#define F "t.qss"

static char g_err[512];

/* Parse text (strlen) as F; the test fails with the parser's message on error. */
static qsim_script parse_ok(const char *text)
{
    qsim_script s;
    int rc = qsim_script_parse(text, strlen(text), F, &s, g_err, sizeof g_err);
    if (rc != 0)
        print_error("unexpected parse error: %s\n", g_err);
    assert_int_equal(rc, 0);
    assert_string_equal(s.filename, F);
    return s;
}

/* Parse len bytes as F and expect exactly the message msg; out must be left empty. */
static void expect_err_n(const char *text, size_t len, const char *msg)
{
    qsim_script s;
    memset(&s, 0x5a, sizeof s);
    int rc = qsim_script_parse(text, len, F, &s, g_err, sizeof g_err);
    if (rc == 0)
        print_error("parse of '%s' unexpectedly succeeded\n", text);
    assert_int_equal(rc, -1);
    assert_string_equal(g_err, msg);
    assert_null(s.cmds);
    assert_null(s.lines);
    assert_null(s.filename);
    assert_int_equal(s.n, 0);
}
static void expect_err(const char *text, const char *msg) { expect_err_n(text, strlen(text), msg); }

/* One-command script: parse and return the command. */
static qs_cmd one(const char *text)
{
    qsim_script s = parse_ok(text);
    assert_int_equal(s.n, 1);
    qs_cmd c = s.cmds[0];
    qsim_script_free(&s);
    return c;
}

/* ---- every command, exact values ---------------------------------------------------------- */

static void test_empty_and_comments(void **st)
{
    (void)st;
    const char *texts[] = {"", "\n", "# only a comment", "   \t \n\n# x\n\t# y\r\n", "#\n#\n"};
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        qsim_script s = parse_ok(texts[i]);
        assert_int_equal(s.n, 0);
        qsim_script_free(&s);
    }
    /* NULL text with length 0 is an empty script */
    qsim_script s;
    assert_int_equal(qsim_script_parse(NULL, 0, F, &s, g_err, sizeof g_err), 0);
    assert_int_equal(s.n, 0);
    qsim_script_free(&s);
    qsim_script_free(&s); /* twice is fine (zeroed) */
    qsim_script_free(NULL);
}

static void test_viewport(void **st)
{
    (void)st;
    qs_cmd c = one("viewport 640 480");
    assert_int_equal(c.type, QS_CMD_VIEWPORT);
    assert_int_equal(c.u.viewport.w, 640);
    assert_int_equal(c.u.viewport.h, 480);
    c = one("viewport 1 2048");
    assert_int_equal(c.u.viewport.w, 1);
    assert_int_equal(c.u.viewport.h, 2048);
    c = one("viewport +2048 0001");
    assert_int_equal(c.u.viewport.w, 2048);
    assert_int_equal(c.u.viewport.h, 1);
    /* comments and blank lines before it are fine */
    qsim_script s = parse_ok("# scene\n\n   \nviewport 8 9 # small\nclear 1 2 3\n");
    assert_int_equal(s.n, 2);
    assert_int_equal(s.lines[0], 4);
    assert_int_equal(s.lines[1], 5);
    qsim_script_free(&s);

    expect_err("viewport 0 10", F ":1: viewport: width 0 is out of range 1..2048");
    expect_err("viewport 10 2049", F ":1: viewport: height 2049 is out of range 1..2048");
    expect_err("viewport -1 10", F ":1: viewport: width -1 is out of range 1..2048");
    expect_err("viewport 99999999999999999999 10",
               F ":1: viewport: width 99999999999999999999 is out of range 1..2048");
    expect_err("viewport 320.5 240", F ":1: viewport: width '320.5' is not an integer");
    expect_err("viewport 320", F ":1: viewport: expected 2 numbers, got 1");
    expect_err("viewport 1 2 3", F ":1: viewport: expected 2 numbers, got 3");
    expect_err("clear 0 0 0\nviewport 10 10",
               F ":2: viewport must be the first command (line 1 has 'clear')");
    expect_err("viewport 10 10\n# again\nviewport 20 20",
               F ":3: viewport must be the first command (line 1 has 'viewport')");
}

static void test_format(void **st)
{
    (void)st;
    static const struct { const char *t; qs_format f; } cases[] = {
        {"format rgb888", QS_FMT_RGB888},
        {"format rgb565", QS_FMT_RGB565_LE},
        {"format rgb565be", QS_FMT_RGB565_BE},
        {"format gray8", QS_FMT_GRAY8},
    };
    for (size_t i = 0; i < 4; i++) {
        qs_cmd c = one(cases[i].t);
        assert_int_equal(c.type, QS_CMD_FORMAT);
        assert_int_equal(c.u.format, cases[i].f);
    }
    expect_err("format rgb565le",
               F ":1: unknown format 'rgb565le' (expected rgb888, rgb565, rgb565be or gray8)");
    expect_err("format RGB888",
               F ":1: unknown format 'RGB888' (expected rgb888, rgb565, rgb565be or gray8)");
    expect_err("format", F ":1: format: expected 1 name, got 0");
    expect_err("format rgb888 gray8", F ":1: format: expected 1 name, got 2");
}

static void test_clear_color(void **st)
{
    (void)st;
    qs_cmd c = one("clear 0 128 255");
    assert_int_equal(c.type, QS_CMD_CLEAR);
    assert_int_equal(c.u.rgb[0], 0);
    assert_int_equal(c.u.rgb[1], 128);
    assert_int_equal(c.u.rgb[2], 255);
    c = one("color\t255\t+7  -0");
    assert_int_equal(c.type, QS_CMD_COLOR);
    assert_int_equal(c.u.rgb[0], 255);
    assert_int_equal(c.u.rgb[1], 7);
    assert_int_equal(c.u.rgb[2], 0);

    expect_err("color 300 0 0", F ":1: color: 300 is out of range 0..255");
    expect_err("color 0 256 0", F ":1: color: 256 is out of range 0..255");
    expect_err("clear 0 0 -1", F ":1: clear: -1 is out of range 0..255");
    expect_err("color 12.5 0 0", F ":1: color: '12.5' is not an integer");
    expect_err("color 1e2 0 0", F ":1: color: '1e2' is not an integer");
    expect_err("color 0x10 0 0", F ":1: color: '0x10' is not an integer");
    expect_err("color 1 2 3x", F ":1: color: '3x' is not an integer");
    expect_err("color 1 2 +", F ":1: color: '+' is not an integer");
    expect_err("color 1 2", F ":1: color: expected 3 numbers, got 2");
    expect_err("clear 1 2 3 4", F ":1: clear: expected 3 numbers, got 4");
    expect_err("clear", F ":1: clear: expected 3 numbers, got 0");
}

static void test_method(void **st)
{
    (void)st;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        char text[64], msg[128];
        snprintf(text, sizeof text, "method %s", qs_method_name((qs_method)m));
        if (qs_method_available((qs_method)m)) {
            qs_cmd c = one(text);
            assert_int_equal(c.type, QS_CMD_METHOD);
            assert_int_equal(c.u.method, m);
        } else {
            snprintf(msg, sizeof msg, F ":1: method '%s' is not compiled in",
                     qs_method_name((qs_method)m));
            expect_err(text, msg);
        }
    }
    expect_err("method fast", F ":1: unknown method 'fast'");
    expect_err("method Phong", F ":1: unknown method 'Phong'");
    expect_err("method", F ":1: method: expected 1 name, got 0");
    expect_err("method flat phong", F ":1: method: expected 1 name, got 2");
}

static void check_dir(const char *text, qs_cmd_type t, int32_t x, int32_t y, int32_t z)
{
    qs_cmd c = one(text);
    assert_int_equal(c.type, t);
    assert_int_equal(c.u.dir[0], x);
    assert_int_equal(c.u.dir[1], y);
    assert_int_equal(c.u.dir[2], z);
}

static void test_light_view(void **st)
{
    (void)st;
    check_dir("light 0 0 1", QS_CMD_LIGHT, 0, 0, 65536);
    check_dir("light 0 0 -2.5", QS_CMD_LIGHT, 0, 0, -65536);
    check_dir("light 3 4 0", QS_CMD_LIGHT, 39322, 52429, 0);   /* 39321.6, 52428.8 */
    check_dir("light -3 0 -4", QS_CMD_LIGHT, -39322, 0, -52429);
    check_dir("light 1 1 1", QS_CMD_LIGHT, 37837, 37837, 37837); /* 37837.23 */
    check_dir("light 1e300 1e300 0", QS_CMD_LIGHT, 46341, 46341, 0); /* no overflow */
    check_dir("light 1e-300 0 0", QS_CMD_LIGHT, 65536, 0, 0);       /* no underflow */
    check_dir("view 0 0 1", QS_CMD_VIEW, 0, 0, 65536);
    check_dir("view 0 -.5 0", QS_CMD_VIEW, 0, -65536, 0);

    expect_err("light 0 0 0", F ":1: light: direction is a zero vector");
    expect_err("view 0 -0 0.0", F ":1: view: direction is a zero vector");
    expect_err("light 0 0", F ":1: light: expected 3 numbers, got 2");
    expect_err("view 1 nan 0", F ":1: view: 'nan' is not a finite number");
    expect_err("light 1 0 -inf", F ":1: light: '-inf' is not a finite number");
    expect_err("light 1 0 1e999", F ":1: light: '1e999' is not a finite number");
    expect_err("light 1 0 1z", F ":1: light: '1z' is not a number");
}

static void test_material(void **st)
{
    (void)st;
    qs_cmd c = one("material 0.2 0.8 0.5 32");
    assert_int_equal(c.type, QS_CMD_MATERIAL);
    assert_int_equal(c.u.material.ka, 13107); /* 13107.2 */
    assert_int_equal(c.u.material.kd, 52429); /* 52428.8 */
    assert_int_equal(c.u.material.ks, 32768);
    assert_int_equal(c.u.material.n, 32);
    /* 2^-17 * 65536 = 0.5 rounds up; 3 * 2^-17 -> 1.5 -> 2; bounds 0 and 1 */
    c = one("material 0.00000762939453125 0.00002288818359375 1 1000");
    assert_int_equal(c.u.material.ka, 1);
    assert_int_equal(c.u.material.kd, 2);
    assert_int_equal(c.u.material.ks, 65536);
    assert_int_equal(c.u.material.n, 1000);
    c = one("material 0 -0 1.0 1");
    assert_int_equal(c.u.material.ka, 0);
    assert_int_equal(c.u.material.kd, 0);
    assert_int_equal(c.u.material.ks, 65536);
    assert_int_equal(c.u.material.n, 1);

    expect_err("material 0.2 0.8 1.5 32", F ":1: material: ks 1.5 is out of range 0..1");
    expect_err("material -0.1 0.8 0.5 32", F ":1: material: ka -0.1 is out of range 0..1");
    expect_err("material 0.2 1.0000001 0.5 32",
               F ":1: material: kd 1.0000001 is out of range 0..1");
    expect_err("material 0.2 0.8 0.5 0", F ":1: material: n 0 is out of range 1..1000");
    expect_err("material 0.2 0.8 0.5 1001", F ":1: material: n 1001 is out of range 1..1000");
    expect_err("material 0.2 0.8 0.5 2.5", F ":1: material: n '2.5' is not an integer");
    expect_err("material 0.2 0.8 0.5", F ":1: material: expected 4 numbers, got 3");
    expect_err("material 0.2 0.8 nan 3", F ":1: material: ks 'nan' is not a finite number");
}

static void test_tri(void **st)
{
    (void)st;
    qs_cmd c = one("tri 10 -3.25 255 0 0   1e2 0.03125 0 255 0   -0.03125 -0.09375 1 2 3");
    assert_int_equal(c.type, QS_CMD_TRI);
    assert_int_equal(c.u.tri[0].p.x_q4, 160);
    assert_int_equal(c.u.tri[0].p.y_q4, -52);
    assert_int_equal(c.u.tri[0].rgb[0], 255);
    assert_int_equal(c.u.tri[0].rgb[1], 0);
    assert_int_equal(c.u.tri[0].rgb[2], 0);
    assert_int_equal(c.u.tri[1].p.x_q4, 1600);
    assert_int_equal(c.u.tri[1].p.y_q4, 1);   /* 0.5 -> 1 (away from zero) */
    assert_int_equal(c.u.tri[1].rgb[1], 255);
    assert_int_equal(c.u.tri[2].p.x_q4, -1);  /* -0.5 -> -1 */
    assert_int_equal(c.u.tri[2].p.y_q4, -2);  /* -1.5 -> -2 */
    assert_int_equal(c.u.tri[2].rgb[0], 1);
    assert_int_equal(c.u.tri[2].rgb[1], 2);
    assert_int_equal(c.u.tri[2].rgb[2], 3);

    c = one("tri 32767 -32767 0 0 0  0.09375 0.01 0 0 0  .04 -0.0 0 0 0");
    assert_int_equal(c.u.tri[0].p.x_q4, 524272);
    assert_int_equal(c.u.tri[0].p.y_q4, -524272);
    assert_int_equal(c.u.tri[1].p.x_q4, 2); /* 1.5 -> 2 */
    assert_int_equal(c.u.tri[1].p.y_q4, 0); /* 0.16 */
    assert_int_equal(c.u.tri[2].p.x_q4, 1); /* 0.64 */
    assert_int_equal(c.u.tri[2].p.y_q4, 0);

    expect_err("tri 0 0 0 0 0  0 0 0 0 0  0 0 0 0",
               F ":1: tri: expected 15 numbers, got 14");
    expect_err("tri 0 0 0 0 0  0 0 0 0 0  0 0 0 0 0 0",
               F ":1: tri: expected 15 numbers, got 16");
    expect_err("tri 0 0 0 0 0  0 0 0 0 0  0 0 0 0 0 0 0 0 0 0 0 0 0 0 0",
               F ":1: tri: expected 15 numbers, got 25");
    expect_err("tri", F ":1: tri: expected 15 numbers, got 0");
    expect_err("tri 0 0 0 0 0  32767.5 0 0 0 0  0 0 0 0 0",
               F ":1: tri: vertex 2 x 32767.5 is out of range -32767..32767");
    expect_err("tri 0 0 0 0 0  0 0 0 0 0  0 -40000 0 0 0",
               F ":1: tri: vertex 3 y -40000 is out of range -32767..32767");
    expect_err("tri 0 0 0 0 0  0 0 0 256 0  0 0 0 0 0",
               F ":1: tri: vertex 2 g 256 is out of range 0..255");
    expect_err("tri 0 0 0 0 0.5  0 0 0 0 0  0 0 0 0 0",
               F ":1: tri: vertex 1 b '0.5' is not an integer");
    expect_err("tri 0 inf 0 0 0  0 0 0 0 0  0 0 0 0 0",
               F ":1: tri: vertex 1 y 'inf' is not a finite number");
    expect_err("tri 0 0 0 0 0  0 0 0 0 0  1e400 0 0 0 0",
               F ":1: tri: vertex 3 x '1e400' is not a finite number");
    expect_err("tri 0 0 0 0 0  10px 0 0 0 0  0 0 0 0 0",
               F ":1: tri: vertex 2 x '10px' is not a number");
}

static void test_ptri(void **st)
{
    (void)st;
    qs_cmd c = one("ptri 1.5 -2 0 0 1   -7.75 3 3 4 0   0.03125 0 1 1 1");
    assert_int_equal(c.type, QS_CMD_PTRI);
    assert_int_equal(c.u.ptri[0].p.x_q4, 24);
    assert_int_equal(c.u.ptri[0].p.y_q4, -32);
    assert_int_equal(c.u.ptri[0].n[0], 0);
    assert_int_equal(c.u.ptri[0].n[1], 0);
    assert_int_equal(c.u.ptri[0].n[2], 16384);
    assert_int_equal(c.u.ptri[1].p.x_q4, -124);
    assert_int_equal(c.u.ptri[1].p.y_q4, 48);
    assert_int_equal(c.u.ptri[1].n[0], 9830);  /* 9830.4 */
    assert_int_equal(c.u.ptri[1].n[1], 13107); /* 13107.2 */
    assert_int_equal(c.u.ptri[1].n[2], 0);
    assert_int_equal(c.u.ptri[2].p.x_q4, 1);
    assert_int_equal(c.u.ptri[2].n[0], 9459); /* 9459.48 */
    assert_int_equal(c.u.ptri[2].n[1], 9459);
    assert_int_equal(c.u.ptri[2].n[2], 9459);

    c = one("ptri 0 0 0 0 -5  0 0 -1 1 0  0 0 1e300 0 -1e300");
    assert_int_equal(c.u.ptri[0].n[2], -16384);
    assert_int_equal(c.u.ptri[1].n[0], -11585); /* 11585.24 */
    assert_int_equal(c.u.ptri[1].n[1], 11585);
    assert_int_equal(c.u.ptri[2].n[0], 11585);
    assert_int_equal(c.u.ptri[2].n[2], -11585);

    expect_err("ptri 0 0 0 0 1  0 0 0 0 0  0 0 0 0 1",
               F ":1: ptri: vertex 2 normal is a zero vector");
    expect_err("ptri 0 0 0 0 1  0 0 0 0 1  0 40000 0 0 1",
               F ":1: ptri: vertex 3 y 40000 is out of range -32767..32767");
    expect_err("ptri 0 0 0 nan 1  0 0 0 0 1  0 0 0 0 1",
               F ":1: ptri: vertex 1 normal 'nan' is not a finite number");
    expect_err("ptri 0 0 0 0 1  0 0 0 0 1  0 0 0 0", F ":1: ptri: expected 15 numbers, got 14");
}

/* ---- layout: comments, line numbers, line ends -------------------------------------------- */

static void test_layout(void **st)
{
    (void)st;
    const char *text = "# header\n"
                       "viewport 64 48   # size\n"
                       "\n"
                       "\t  clear 1 2 3\r\n"
                       "color 4 5 6#glued comment\n"
                       "   # indented comment\n"
                       "tri 0 0 1 1 1 8 0 2 2 2 0 8 3 3 3\n"
                       "method flat"; /* no final newline */
    qsim_script s = parse_ok(text);
    assert_int_equal(s.n, 5);
    static const size_t lines[] = {2, 4, 5, 7, 8};
    static const qs_cmd_type types[] = {QS_CMD_VIEWPORT, QS_CMD_CLEAR, QS_CMD_COLOR, QS_CMD_TRI,
                                        QS_CMD_METHOD};
    for (size_t i = 0; i < 5; i++) {
        assert_int_equal(s.lines[i], lines[i]);
        assert_int_equal(s.cmds[i].type, types[i]);
    }
    assert_int_equal(s.cmds[2].u.rgb[2], 6);
    qsim_script_free(&s);
    assert_null(s.cmds);

    /* UTF-8 BOM at the start is skipped */
    s = parse_ok("\xEF\xBB\xBF" "clear 1 2 3\n");
    assert_int_equal(s.n, 1);
    qsim_script_free(&s);

    /* many commands: growth keeps order and lines */
    size_t n = 3000;
    char *big = malloc(n * 16 + 1);
    assert_non_null(big);
    size_t o = 0;
    for (size_t i = 0; i < n; i++)
        o += (size_t)sprintf(big + o, "color %zu 0 0\n%s", i % 256, i % 2 ? "\n" : "");
    s = parse_ok(big);
    assert_int_equal(s.n, n);
    for (size_t i = 0, line = 1; i < n; i++) {
        assert_int_equal(s.cmds[i].u.rgb[0], i % 256);
        assert_int_equal(s.lines[i], line);
        line += i % 2 ? 2 : 1;
    }
    qsim_script_free(&s);
    free(big);
}

/* ---- error paths ---------------------------------------------------------------------------- */

static void test_unknown_and_first_error(void **st)
{
    (void)st;
    expect_err("trii 0 0", F ":1: unknown command 'trii'");
    expect_err("Tri 0 0", F ":1: unknown command 'Tri'");
    expect_err("\n\n  clear 0 0 0\nfoo\n", F ":4: unknown command 'foo'");
    expect_err("x\x01\xff'y", F ":1: unknown command 'x\\x01\\xff\\x27y'");
    expect_err("abcdefghijabcdefghijabcdefghijabcdefghijabcdefghij",
               F ":1: unknown command 'abcdefghijabcdefghijabcdefghijabcdefghij...'");
    /* parsing stops at the first error; earlier good lines are discarded */
    expect_err("color 1 2 3\ncolor 300 0 0\ntrii\n", F ":2: color: 300 is out of range 0..255");
}

static void test_long_lines_and_nul(void **st)
{
    (void)st;
    size_t L = QSIM_SCRIPT_MAX_LINE;
    char *t = malloc(L + 64);
    assert_non_null(t);
    /* exactly L bytes (a comment), also with CRLF: fine */
    memset(t, ' ', L);
    t[0] = '#';
    memcpy(t + L, "\r\nclear 1 2 3\n", 14);
    qsim_script s;
    assert_int_equal(qsim_script_parse(t, L + 14, F, &s, g_err, sizeof g_err), 0);
    assert_int_equal(s.n, 1);
    assert_int_equal(s.lines[0], 2);
    qsim_script_free(&s);
    /* L + 1 bytes on line 2 */
    memcpy(t, "clear 1 2 3\n", 12);
    memset(t + 12, ' ', L + 1);
    expect_err_n(t, 12 + L + 1, F ":2: line is too long (4097 bytes, at most 4096)");
    free(t);

    expect_err_n("color 1\0 2 3\n", 13, F ":1: embedded NUL byte");
    expect_err_n("clear 0 0 0\n# a \0 in a comment\n", 30, F ":2: embedded NUL byte");
    expect_err_n("\0", 1, F ":1: embedded NUL byte");
}

static void test_not_nul_terminated(void **st)
{
    (void)st;
    /* exact-size heap buffers: ASan catches any read past len */
    static const char *const texts[] = {"color 1 2 3", "color 1 2 3 # c", "tri 1", "c",
                                        "viewport 2048 2048", "#", "light 0 0 1e5"};
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        size_t n = strlen(texts[i]);
        char *b = malloc(n);
        assert_non_null(b);
        memcpy(b, texts[i], n);
        qsim_script s;
        (void)qsim_script_parse(b, n, F, &s, g_err, sizeof g_err);
        qsim_script_free(&s);
        free(b);
    }
    /* a prefix of a longer buffer: only len bytes count */
    qsim_script s;
    assert_int_equal(qsim_script_parse("color 1 2 3trii", 11, F, &s, g_err, sizeof g_err), 0);
    assert_int_equal(s.cmds[0].u.rgb[2], 3);
    qsim_script_free(&s);
}

static void test_err_buffer(void **st)
{
    (void)st;
    qsim_script s;
    /* no error buffer, tiny buffer: no crash, truncated NUL-terminated message */
    assert_int_equal(qsim_script_parse("trii", 4, F, &s, NULL, 0), -1);
    char small[8];
    assert_int_equal(qsim_script_parse("trii", 4, F, &s, small, sizeof small), -1);
    assert_string_equal(small, "t.qss:1");
    char two[16];
    assert_int_equal(qsim_script_parse("trii", 4, F, &s, two, 0), -1);
    /* NULL filename */
    assert_int_equal(qsim_script_parse("trii", 4, NULL, &s, g_err, sizeof g_err), -1);
    assert_string_equal(g_err, "<script>:1: unknown command 'trii'");
    assert_int_equal(qsim_script_parse("clear 1 2 3", 11, NULL, &s, g_err, sizeof g_err), 0);
    assert_string_equal(s.filename, "<script>");
    assert_string_equal(g_err, "");
    qsim_script_free(&s);
    /* NULL output */
    assert_int_equal(qsim_script_parse("clear 1 2 3", 11, F, NULL, g_err, sizeof g_err), -1);
}

/* ---- load, helpers ------------------------------------------------------------------------ */

static void test_load(void **st)
{
    (void)st;
    char path[] = "/tmp/qsim_test_script_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char *text = "viewport 32 16\nformat gray8\n\ntri 0 0 9 9 9 4 0 9 9 9 0 4 9 9 9\n";
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    qsim_script s;
    assert_int_equal(qsim_script_load(path, &s, g_err, sizeof g_err), 0);
    assert_int_equal(s.n, 3);
    assert_int_equal(s.lines[2], 4);
    assert_string_equal(s.filename, path);
    assert_int_equal(s.cmds[1].u.format, QS_FMT_GRAY8);
    qsim_script_free(&s);

    /* parse errors carry the path */
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs("clear 0 0 0\nclear 0 0\n", f);
    fclose(f);
    char msg[600];
    snprintf(msg, sizeof msg, "%s:2: clear: expected 3 numbers, got 2", path);
    assert_int_equal(qsim_script_load(path, &s, g_err, sizeof g_err), -1);
    assert_string_equal(g_err, msg);
    assert_null(s.cmds);
    unlink(path);

    /* unreadable */
    snprintf(msg, sizeof msg, "%s: cannot open: %s", path, strerror(ENOENT));
    assert_int_equal(qsim_script_load(path, &s, g_err, sizeof g_err), -1);
    assert_string_equal(g_err, msg);
    assert_null(s.cmds);
    assert_int_equal(qsim_script_load("/", &s, g_err, sizeof g_err), -1);
    assert_true(strncmp(g_err, "/: ", 3) == 0);
}

static void test_example_scenes(void **st)
{
    (void)st;
    static const char *const scenes[] = {"sim/scenes/basic.qss", "sim/scenes/lit.qss",
                                         "sim/scenes/formats.qss"};
    for (size_t i = 0; i < sizeof scenes / sizeof scenes[0]; i++) {
        FILE *f = fopen(scenes[i], "rb");
        if (!f)
            continue; /* not run from the repository root */
        fclose(f);
        qsim_script s;
        int rc = qsim_script_load(scenes[i], &s, g_err, sizeof g_err);
        if (rc && strstr(g_err, "is not compiled in"))
            continue; /* a reduced qshade_config.h */
        if (rc)
            print_error("%s\n", g_err);
        assert_int_equal(rc, 0);
        assert_true(s.n > 0);
        qsim_script_free(&s);
    }
}

static void test_helpers(void **st)
{
    (void)st;
    assert_string_equal(qsim_cmd_name(QS_CMD_VIEWPORT), "viewport");
    assert_string_equal(qsim_cmd_name(QS_CMD_PTRI), "ptri");
    assert_string_equal(qsim_cmd_name(QS_CMD_MATERIAL), "material");
    assert_string_equal(qsim_cmd_name(QS_CMD_COUNT), "?");
    qsim_script s = parse_ok("\nclear 0 0 0\n\n\ncolor 1 1 1\n");
    char e[128];
    assert_int_equal(qsim_script_errorf(&s, 1, e, sizeof e, "%s: %s", "color", "QS_ERANGE"), -1);
    assert_string_equal(e, F ":5: color: QS_ERANGE");
    qsim_script_errorf(&s, 0, e, sizeof e, "x");
    assert_string_equal(e, F ":2: x");
    qsim_script_errorf(&s, 2, e, sizeof e, "done");
    assert_string_equal(e, F ": done");
    qsim_script_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty_and_comments),
        cmocka_unit_test(test_viewport),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_clear_color),
        cmocka_unit_test(test_method),
        cmocka_unit_test(test_light_view),
        cmocka_unit_test(test_material),
        cmocka_unit_test(test_tri),
        cmocka_unit_test(test_ptri),
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_unknown_and_first_error),
        cmocka_unit_test(test_long_lines_and_nul),
        cmocka_unit_test(test_not_nul_terminated),
        cmocka_unit_test(test_err_buffer),
        cmocka_unit_test(test_load),
        cmocka_unit_test(test_example_scenes),
        cmocka_unit_test(test_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
