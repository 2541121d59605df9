/* SPDX-License-Identifier: MIT */
/* tests/unit/sim/test_keyfile.c - sim/keyfile: key file write and load (round trip, the
 * permission, owner and file-type refusals, the size bound at 4096 / 4097 bytes, accepted and
 * refused formats, the all-zero key) and the freshness file (round trip up to UINT64_MAX,
 * absent file, strict parsing, replacement by rename with no PATH.tmp left behind). Each test
 * works in its own mkdtemp directory under $TMPDIR (else /tmp), removed afterwards. The owner
 * checks need root to give a file away (chown to uid 1); run as another user they are skipped. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, mkfifo, symlink, lstat, fchown */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "keyfile.h"

#define ERR_BYTES 512u

/* RFC 4493's key, as in docs/protocol-auth.md's example */
static const uint8_t rfc_key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                    0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
static const char rfc_hex[] = "2b7e151628aed2a6abf7158809cf4f3c";

static char dir[512];

static int setup(void **state)
{
    (void)state;
    const char *t = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/qshade-keyfile-XXXXXX", t && *t ? t : "/tmp");
    return mkdtemp(dir) ? 0 : -1;
}

/* the test directory holds files, links, FIFOs and empty directories only */
static int teardown(void **state)
{
    (void)state;
    DIR *d = opendir(dir);
    if (!d) return -1;
    struct dirent *e;
    char p[1024];
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (unlink(p) != 0) rmdir(p);
    }
    closedir(d);
    return rmdir(dir);
}

/* dir/name in one of 8 buffers used in turn: valid until 8 more calls (copy to keep longer) */
static const char *at(const char *name)
{
    static char p[8][1024];
    static unsigned k;
    char *s = p[k++ % 8u];
    snprintf(s, sizeof p[0], "%s/%s", dir, name);
    return s;
}

/* name := n bytes of s with exactly mode (chmod, whatever the umask) */
static const char *put_n(const char *name, const char *s, size_t n, mode_t mode)
{
    const char *path = at(name);
    unlink(path);
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, s, n), (ssize_t)n);
    assert_int_equal(close(fd), 0);
    assert_int_equal(chmod(path, mode), 0);
    return path;
}

static const char *put(const char *name, const char *s, mode_t mode)
{
    return put_n(name, s, strlen(s), mode);
}

static size_t slurp(const char *path, char *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = fread(buf, 1, cap - 1u, f);
    fclose(f);
    buf[n] = '\0';
    return n;
}

static bool exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

static bool all_zero(const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (p[i]) return false;
    return true;
}

/* load must fail with a message containing want, naming path, leaving key zeroed and quoting
 * none of the file's hex */
static void refused(const char *path, const char *want)
{
    uint8_t key[16];
    memset(key, 0xA5, sizeof key);
    char err[ERR_BYTES] = "";
    assert_int_equal(qsim_key_load(path, key, err, sizeof err), -1);
    if (!strstr(err, want) || !strstr(err, path)) fail_msg("message '%s', want '%s'", err, want);
    assert_null(strchr(err, '\n'));
    assert_null(strstr(err, "2b7e1516"));
    assert_true(all_zero(key, sizeof key));
}

static void accepted(const char *path)
{
    uint8_t key[16] = {0};
    char err[ERR_BYTES] = "";
    if (qsim_key_load(path, key, err, sizeof err) != 0) fail_msg("refused: %s", err);
    assert_memory_equal(key, rfc_key, 16);
}

static void test_key_roundtrip(void **state)
{
    (void)state;
    char err[ERR_BYTES];
    const char *p = at("node.key");
    assert_int_equal(qsim_key_write(p, rfc_key, err, sizeof err), 0);
    struct stat st;
    assert_int_equal(stat(p, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    assert_int_equal(st.st_mode & 07777, 0600);
    char text[64];
    assert_int_equal(slurp(p, text, sizeof text), 33);
    assert_memory_equal(text, rfc_hex, 32);
    assert_int_equal(text[32], '\n');
    accepted(p);

    /* every byte value survives (0x00..0xFF over 16 keys) */
    for (unsigned k = 0; k < 16u; k++) {
        uint8_t in[16], out[16];
        for (unsigned i = 0; i < 16u; i++) in[i] = (uint8_t)(k * 16u + i);
        const char *q = at("all.key");
        unlink(q);
        assert_int_equal(qsim_key_write(q, in, err, sizeof err), 0);
        assert_int_equal(qsim_key_load(q, out, err, sizeof err), 0);
        assert_memory_equal(in, out, 16);
    }
}

static void test_key_write_refusals(void **state)
{
    (void)state;
    char err[ERR_BYTES];
    const char *p = at("k");
    assert_int_equal(qsim_key_write(p, rfc_key, err, sizeof err), 0);
    /* never replaces: the first key is still there */
    uint8_t other[16];
    memset(other, 0x11, sizeof other);
    assert_int_equal(qsim_key_write(p, other, err, sizeof err), -1);
    assert_non_null(strstr(err, "exists"));
    accepted(p);

    /* nor writes through a link (to a file absent or present) */
    assert_int_equal(symlink(at("target"), at("link")), 0);
    assert_int_equal(qsim_key_write(at("link"), rfc_key, err, sizeof err), -1);
    assert_false(exists(at("target")));

    /* the all-zero key is refused before anything is created */
    uint8_t zero[16] = {0};
    assert_int_equal(qsim_key_write(at("zero"), zero, err, sizeof err), -1);
    assert_non_null(strstr(err, "all-zero key"));
    assert_false(exists(at("zero")));

    /* a missing directory: refused, nothing left */
    assert_int_equal(qsim_key_write(at("no/such.key"), rfc_key, err, sizeof err), -1);
    assert_non_null(strstr(err, at("no/such.key")));

    /* whatever the umask, the file is 0600 and loads */
    mode_t old = umask(0277);
    int r = qsim_key_write(at("umask"), rfc_key, err, sizeof err);
    umask(old);
    assert_int_equal(r, 0);
    struct stat st;
    assert_int_equal(stat(at("umask"), &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
    accepted(at("umask"));
    old = umask(0);
    r = qsim_key_write(at("umask0"), rfc_key, err, sizeof err);
    umask(old);
    assert_int_equal(r, 0);
    assert_int_equal(stat(at("umask0"), &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
}

static void test_key_modes(void **state)
{
    (void)state;
    char line[40];
    snprintf(line, sizeof line, "%s\n", rfc_hex);
    /* others: any bit; group: write */
    static const struct {
        mode_t mode;
        const char *why;
    } bad[] = {
        {0644, "is readable by others (mode 0644)"},
        {0604, "is readable by others (mode 0604)"},
        {0620, "is writable by its group (mode 0620)"},
        {0660, "is writable by its group (mode 0660)"},
        {0602, "is writable by others (mode 0602)"},
        {0601, "is accessible by others (mode 0601)"},
        {0666, "is readable by others (mode 0666)"},
        {0622, "mode 0622"},
        {0607, "mode 0607"},
        {0670, "is writable by its group (mode 0670)"},
        {0400 | 02, "mode 0402"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const char *p = put("m.key", line, bad[i].mode);
        refused(p, bad[i].why);
        refused(p, "chmod 600");
    }
    /* the message as a user sees it */
    const char *p = put("m.key", line, 0644);
    uint8_t key[16];
    char err[ERR_BYTES], want[ERR_BYTES];
    assert_int_equal(qsim_key_load(p, key, err, sizeof err), -1);
    snprintf(want, sizeof want, "key file %s is readable by others (mode 0644): chmod 600 %s", p, p);
    assert_string_equal(err, want);

    static const mode_t good[] = {0600, 0640, 0400, 0440, 0700, 0610};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) accepted(put("m.key", line, good[i]));
}

static void test_key_not_regular(void **state)
{
    (void)state;
    char line[40];
    snprintf(line, sizeof line, "%s\n", rfc_hex);
    const char *real = put("real.key", line, 0600);
    accepted(real);
    /* a link to a good key file is still refused: the path must be the file */
    assert_int_equal(symlink(real, at("link.key")), 0);
    refused(at("link.key"), "is a symbolic link");
    assert_int_equal(symlink(at("nowhere"), at("dangling.key")), 0);
    refused(at("dangling.key"), "is a symbolic link");
    assert_int_equal(mkdir(at("dir.key"), 0700), 0);
    refused(at("dir.key"), "is a directory, not a regular file");
    /* a FIFO is refused at once, not waited on */
    assert_int_equal(mkfifo(at("fifo.key"), 0600), 0);
    refused(at("fifo.key"), "is a FIFO, not a regular file");
    refused(at("missing.key"), "no such file");
    refused(at("nodir/missing.key"), "no such file");
}

static void test_key_size(void **state)
{
    (void)state;
    /* exactly 4096 bytes: the key line and comment padding; one more byte is refused */
    char buf[QSIM_KEY_FILE_MAX_BYTES + 2u];
    size_t n = (size_t)snprintf(buf, sizeof buf, "%s\n#", rfc_hex);
    while (n < QSIM_KEY_FILE_MAX_BYTES - 1u) buf[n++] = 'x';
    buf[n++] = '\n';
    assert_int_equal(n, QSIM_KEY_FILE_MAX_BYTES);
    accepted(put_n("big.key", buf, n, 0600));
    buf[n - 1u] = 'x';
    buf[n++] = '\n';
    refused(put_n("big.key", buf, n, 0600), "is too large (4097 bytes; at most 4096)");
    /* a large file is refused by its size, before reading */
    static char huge[1u << 20];
    memset(huge, '\n', sizeof huge);
    memcpy(huge, rfc_hex, 32);
    refused(put_n("huge.key", huge, sizeof huge, 0600), "too large");
}

static void test_key_formats_accepted(void **state)
{
    (void)state;
    static const char *const good[] = {
        "2b7e151628aed2a6abf7158809cf4f3c\n",
        "2b7e151628aed2a6abf7158809cf4f3c",           /* no newline */
        "2B7E151628AED2A6ABF7158809CF4F3C\n",         /* upper case */
        "2b7E151628aEd2A6abf7158809Cf4f3C\n",         /* mixed */
        "  \t2b7e151628aed2a6abf7158809cf4f3c \t\n",  /* blanks around */
        "2b7e151628aed2a6abf7158809cf4f3c\r\n",       /* CRLF */
        "\n\n2b7e151628aed2a6abf7158809cf4f3c\n\n\n", /* blank lines */
        "# node 5\n# second comment\n2b7e151628aed2a6abf7158809cf4f3c\n",
        ("  # indented comment with 0123456789abcdef0123456789abcdef\n"
         "2b7e151628aed2a6abf7158809cf4f3c\n# trailing comment\n"),
        "#\n2b7e151628aed2a6abf7158809cf4f3c\n#",
        "# comment \xc3\xa9 UTF-8\r\n\r\n2b7e151628aed2a6abf7158809cf4f3c\r\n",
    };
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) accepted(put("f.key", good[i], 0600));
}

static void test_key_formats_refused(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        const char *why;
    } bad[] = {
        {"", "no key"},
        {"\n\n  \n", "no key"},
        {"# only a comment\n", "no key"},
        {"2b7e151628aed2a6abf7158809cf4f3\n", "line 1: want 32 hex digits (an AES-128 key), found 31"},
        {"2b7e151628aed2a6abf7158809cf4f3c0\n", "line 1: want 32 hex digits (an AES-128 key), found 33"},
        {"2b7e151628aed2a6abf7158809cf4f\n", "found 30"},
        {"# k\n2b7e151628aed2a6abf7158809cf4f3g\n", "line 2: character 32 of the key is not a hex digit"},
        {"2b7e151628aed2a6-bf7158809cf4f3c\n", "character 17 of the key is not a hex digit"},
        {"0x2b7e151628aed2a6abf7158809cf4f3c\n", "found 34"},
        {"2b7e1516 28aed2a6 abf71588 09cf4f3c\n", "found 35"},
        {"2b7e151628aed2a6abf7158809cf4f3c # node 5\n", "found 41"},
        {"2b7e151628aed2a6abf7158809cf4f3c\n2b7e151628aed2a6abf7158809cf4f3c\n",
         "line 2: a second key line"},
        {"2b7e151628aed2a6abf7158809cf4f3c\njunk\n", "line 2: a second key line"},
        {"2b7e151628aed2a6\nabf7158809cf4f3c\n", "line 1: want 32 hex digits"},
        {"\xef\xbb\xbf" "2b7e151628aed2a6abf7158809cf4f3c\n", "found 35"}, /* a UTF-8 BOM */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) refused(put("f.key", bad[i].text, 0600), bad[i].why);
    /* a NUL byte anywhere, even in a comment */
    static const char nul_key[] = "2b7e151628aed2a6\0bf7158809cf4f3c\n";
    refused(put_n("f.key", nul_key, sizeof nul_key - 1u, 0600), "NUL byte");
    static const char nul_comment[] = "# a\0b\n2b7e151628aed2a6abf7158809cf4f3c\n";
    refused(put_n("f.key", nul_comment, sizeof nul_comment - 1u, 0600), "line 1: a NUL byte");
}

static void test_key_all_zero(void **state)
{
    (void)state;
    refused(put("z.key", "00000000000000000000000000000000\n", 0600),
            "all-zero key: not a provisioned key");
    /* one bit set is a key */
    uint8_t key[16];
    char err[ERR_BYTES];
    assert_int_equal(qsim_key_load(put("z.key", "00000000000000000000000000000001\n", 0600), key, err,
                                   sizeof err),
                     0);
    assert_int_equal(key[15], 1);
    assert_true(all_zero(key, 15));
}

/* root may give a file away: a key file owned by uid 1 is refused (not by euid, not by root) */
static void test_key_owner(void **state)
{
    (void)state;
    char line[40];
    snprintf(line, sizeof line, "%s\n", rfc_hex);
    const char *p = put("own.key", line, 0600);
    accepted(p); /* owned by the euid */
    if (geteuid() != 0) skip(); /* giving a file to another uid needs root */
    assert_int_equal(chown(p, 1, (gid_t)-1), 0);
    assert_int_equal(chmod(p, 0600), 0);
    refused(p, "is owned by uid 1, not by root");
    /* the same file with the other checks passing but the owner: only the owner decides */
    assert_int_equal(chown(p, 0, (gid_t)-1), 0);
    accepted(p);
}

static void test_err_buffers(void **state)
{
    (void)state;
    uint8_t key[16];
    /* no message buffer, or a tiny one: refused all the same, the message cut and terminated */
    assert_int_equal(qsim_key_load(at("missing.key"), key, NULL, 0), -1);
    char small[8];
    memset(small, 'x', sizeof small);
    assert_int_equal(qsim_key_load(at("missing.key"), key, small, sizeof small), -1);
    assert_int_equal(strlen(small), 7);
    assert_int_equal(qsim_key_load(NULL, key, NULL, 0), -1);
    assert_int_equal(qsim_key_load(at("x"), NULL, NULL, 0), -1);
    assert_int_equal(qsim_key_write(NULL, rfc_key, NULL, 0), -1);
    uint64_t f = 7;
    bool ex = true;
    assert_int_equal(qsim_fresh_load(NULL, &f, &ex, NULL, 0), -1);
    assert_int_equal(f, 0);
    assert_false(ex);
    assert_int_equal(qsim_fresh_store(NULL, 1, NULL, 0), -1);
    /* qsim_wipe */
    uint8_t b[5] = {1, 2, 3, 4, 5};
    qsim_wipe(b, sizeof b);
    assert_true(all_zero(b, sizeof b));
    qsim_wipe(NULL, 3);
}

static void fresh_ok(const char *path, uint64_t want)
{
    uint64_t f = 12345;
    bool ex = false;
    char err[ERR_BYTES] = "";
    if (qsim_fresh_load(path, &f, &ex, err, sizeof err) != 0) fail_msg("refused: %s", err);
    assert_true(ex);
    assert_true(f == want);
}

static void fresh_refused(const char *path, const char *want)
{
    uint64_t f = 12345;
    bool ex = true;
    char err[ERR_BYTES] = "";
    assert_int_equal(qsim_fresh_load(path, &f, &ex, err, sizeof err), -1);
    if (!strstr(err, want) || !strstr(err, path)) fail_msg("message '%s', want '%s'", err, want);
    assert_true(f == 0);
    assert_false(ex);
}

static void test_fresh_roundtrip(void **state)
{
    (void)state;
    static const uint64_t values[] = {0,
                                      1,
                                      1024,
                                      UINT32_MAX,
                                      (uint64_t)UINT32_MAX + 1u,
                                      UINT64_MAX - UINT32_MAX - 1u, /* QS_AUTH_FRESH_LIMIT */
                                      UINT64_MAX - UINT32_MAX - 2u + 1024u,
                                      10000000000000000000u,
                                      UINT64_MAX - 1u,
                                      UINT64_MAX};
    char err[ERR_BYTES];
    const char *p = at("node.fresh");
    for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) {
        assert_int_equal(qsim_fresh_store(p, values[i], err, sizeof err), 0);
        fresh_ok(p, values[i]);
        char text[32], want[32];
        slurp(p, text, sizeof text);
        snprintf(want, sizeof want, "%llu\n", (unsigned long long)values[i]);
        assert_string_equal(text, want);
        struct stat st;
        assert_int_equal(stat(p, &st), 0);
        assert_int_equal(st.st_mode & 07777, 0600);
    }
    /* the bounds written by hand */
    fresh_ok(put("h.fresh", "0\n", 0600), 0);
    fresh_ok(put("h.fresh", "18446744073709551615\n", 0600), UINT64_MAX);
    fresh_ok(put("h.fresh", "7\n", 0644), 7); /* a floor is no secret: readable is fine */
}

static void test_fresh_absent(void **state)
{
    (void)state;
    uint64_t f = 99;
    bool ex = true;
    char err[ERR_BYTES] = "";
    assert_int_equal(qsim_fresh_load(at("none.fresh"), &f, &ex, err, sizeof err), 0);
    assert_false(ex);
    assert_true(f == 0);
    /* reading creates nothing */
    assert_false(exists(at("none.fresh")));
}

static void test_fresh_refused(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "",
        "\n",
        "12",                     /* no newline */
        "12\n\n",                 /* a second line */
        "12\nx",                  /* anything after the newline */
        " 12\n",
        "12 \n",
        "\t12\n",
        "+12\n",
        "-1\n",
        "012\n",                  /* leading zero */
        "00\n",
        "0x10\n",
        "1a\n",
        "1 2\n",
        "12\r\n",
        "1e3\n",
        "18446744073709551616\n", /* UINT64_MAX + 1 */
        "99999999999999999999\n", /* 20 digits, over */
        "100000000000000000000\n", /* 21 digits */
        "18446744073709551615\n\n",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        fresh_refused(put("g.fresh", bad[i], 0600), "want one decimal number 0..18446744073709551615 and a newline");
    static const char nul[] = "1\0\n";
    fresh_refused(put_n("g.fresh", nul, 3, 0600), "want one decimal number");
    static char big[8192];
    memset(big, '1', sizeof big);
    big[sizeof big - 1u] = '\n';
    fresh_refused(put_n("g.fresh", big, sizeof big, 0600), "want one decimal number");

    /* whoever may write the floor could lower it */
    fresh_refused(put("w.fresh", "5\n", 0666), "is writable by others (mode 0666): chmod 600");
    fresh_refused(put("w.fresh", "5\n", 0620), "is writable by its group (mode 0620)");
    fresh_ok(put("w.fresh", "5\n", 0640), 5);
    assert_int_equal(symlink(at("w.fresh"), at("l.fresh")), 0);
    fresh_refused(at("l.fresh"), "is a symbolic link");
    assert_int_equal(mkdir(at("d.fresh"), 0700), 0);
    fresh_refused(at("d.fresh"), "is a directory");
    assert_int_equal(mkfifo(at("p.fresh"), 0600), 0);
    fresh_refused(at("p.fresh"), "is a FIFO");
}

static void test_fresh_replace(void **state)
{
    (void)state;
    char err[ERR_BYTES];
    char p[1024], tmp[1024], victim[1024];
    snprintf(p, sizeof p, "%s", at("r.fresh"));
    snprintf(tmp, sizeof tmp, "%s", at("r.fresh.tmp"));
    assert_int_equal(qsim_fresh_store(p, 5, err, sizeof err), 0);
    assert_false(exists(tmp));
    struct stat a, b;
    assert_int_equal(stat(p, &a), 0);
    /* a hard link to the old file keeps its inode alive: it must still read 5 afterwards, so
     * the new value went into a new file renamed over the name, not into the old one */
    assert_int_equal(link(p, at("old.fresh")), 0);
    assert_int_equal(qsim_fresh_store(p, 6, err, sizeof err), 0);
    assert_int_equal(stat(p, &b), 0);
    assert_true(a.st_ino != b.st_ino);
    fresh_ok(p, 6);
    fresh_ok(at("old.fresh"), 5);
    assert_false(exists(tmp));

    /* a stale PATH.tmp from a crash: replaced, then gone */
    put("r.fresh.tmp", "garbage that is not a number", 0644);
    assert_int_equal(qsim_fresh_store(p, 7, err, sizeof err), 0);
    fresh_ok(p, 7);
    assert_false(exists(tmp));

    /* a PATH.tmp planted as a link is removed, never written through */
    snprintf(victim, sizeof victim, "%s", put("victim", "keep\n", 0600));
    assert_int_equal(symlink(victim, tmp), 0);
    assert_int_equal(qsim_fresh_store(p, 8, err, sizeof err), 0);
    fresh_ok(p, 8);
    assert_false(exists(tmp));
    char text[16];
    slurp(victim, text, sizeof text);
    assert_string_equal(text, "keep\n");

    /* a link at PATH itself is replaced by the file, its target untouched */
    assert_int_equal(unlink(p), 0);
    assert_int_equal(symlink(victim, p), 0);
    assert_int_equal(qsim_fresh_store(p, 9, err, sizeof err), 0);
    struct stat l;
    assert_int_equal(lstat(p, &l), 0);
    assert_true(S_ISREG(l.st_mode));
    fresh_ok(p, 9);
    slurp(victim, text, sizeof text);
    assert_string_equal(text, "keep\n");

    /* a failed store (PATH is a directory: the rename fails) leaves nothing behind */
    assert_int_equal(mkdir(at("dir.fresh"), 0700), 0);
    assert_int_equal(qsim_fresh_store(at("dir.fresh"), 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "rename"));
    assert_false(exists(at("dir.fresh.tmp")));
    /* nor in a missing directory */
    assert_int_equal(qsim_fresh_store(at("nodir/x.fresh"), 1, err, sizeof err), -1);
    assert_non_null(strstr(err, at("nodir/x.fresh")));

    /* whatever the umask, 0600 */
    mode_t old = umask(0277);
    int r = qsim_fresh_store(p, 10, err, sizeof err);
    umask(old);
    assert_int_equal(r, 0);
    assert_int_equal(stat(p, &b), 0);
    assert_int_equal(b.st_mode & 07777, 0600);
    fresh_ok(p, 10);

    /* a relative path (the directory synced is ".") */
    char cwd[1024];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0);
    r = qsim_fresh_store("rel.fresh", 11, err, sizeof err);
    assert_int_equal(chdir(cwd), 0);
    assert_int_equal(r, 0);
    fresh_ok(at("rel.fresh"), 11);
}

static void test_fresh_owner(void **state)
{
    (void)state;
    const char *p = put("o.fresh", "3\n", 0600);
    fresh_ok(p, 3);
    if (geteuid() != 0) skip(); /* giving a file to another uid needs root */
    assert_int_equal(chown(p, 1, (gid_t)-1), 0);
    fresh_refused(p, "is owned by uid 1, not by root");
}

#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_key_roundtrip),        T(test_key_write_refusals), T(test_key_modes),
        T(test_key_not_regular),      T(test_key_size),           T(test_key_formats_accepted),
        T(test_key_formats_refused),  T(test_key_all_zero),       T(test_key_owner),
        T(test_err_buffers),          T(test_fresh_roundtrip),    T(test_fresh_absent),
        T(test_fresh_refused),        T(test_fresh_replace),      T(test_fresh_owner),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
