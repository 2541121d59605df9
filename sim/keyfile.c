/* SPDX-License-Identifier: MIT */
/* sim/keyfile.c - the AES-128 key file and the persisted freshness floor (keyfile.h). Every
 * check is made on the descriptor that is then read (fstat after open, O_NOFOLLOW), so the
 * file cannot be swapped between the check and the read. */
#define _POSIX_C_SOURCE 200809L /* O_NOFOLLOW, O_CLOEXEC, O_DIRECTORY, fsync, fchmod */
#include "keyfile.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#define KEY_HEX_DIGITS (2u * QS_AES128_KEY_BYTES)
/* PATH.tmp and a path's directory are built in buffers of this many bytes (Linux's PATH_MAX);
 * a longer path is refused */
#define PATH_BYTES 4096u
/* O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer before fstat could
 * refuse it; it changes nothing for the regular file actually read */
#define OPEN_READ_FLAGS (O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY)
#define OPEN_CREATE_FLAGS (O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC)

void qsim_wipe(void *p, size_t n_bytes)
{
    if (!p) return;
    volatile uint8_t *v = p;
    while (n_bytes--) *v++ = 0;
}

static int fail(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

static unsigned mode_bits(const struct stat *st)
{
    return (unsigned)(st->st_mode & 07777);
}

static const char *file_type(mode_t m)
{
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* Open path for reading as a regular file owned by the effective uid or root; *st = its fstat.
 * 0 with *fd open, 1 if there is no such file (ENOENT, nothing reported), -1 with err. */
static int open_regular(const char *what, const char *path, int *fd, struct stat *st, char *err,
                        size_t errlen)
{
    *fd = -1;
    int f = open(path, OPEN_READ_FLAGS);
    if (f < 0) {
        int e = errno;
        if (e == ENOENT) return 1;
        struct stat lst;
        /* ELOOP (EMLINK on some BSDs) is O_NOFOLLOW's refusal of a link; lstat only picks the
         * message, the refusal is already made */
        if ((e == ELOOP || e == EMLINK) && lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode))
            return fail(err, errlen, "%s %s is a symbolic link: name the file itself", what, path);
        return fail(err, errlen, "%s %s: %s", what, path, strerror(e));
    }
    if (fstat(f, st) != 0) {
        int e = errno;
        close(f);
        return fail(err, errlen, "%s %s: fstat: %s", what, path, strerror(e));
    }
    if (!S_ISREG(st->st_mode)) {
        close(f);
        return fail(err, errlen, "%s %s is %s, not a regular file", what, path,
                    file_type(st->st_mode));
    }
    uid_t me = geteuid();
    if (st->st_uid != me && st->st_uid != 0) {
        close(f);
        if (me == 0)
            return fail(err, errlen, "%s %s is owned by uid %ju, not by root: chown root %s", what,
                        path, (uintmax_t)st->st_uid, path);
        return fail(err, errlen, "%s %s is owned by uid %ju, not by uid %ju (this process) or root",
                    what, path, (uintmax_t)st->st_uid, (uintmax_t)me);
    }
    *fd = f;
    return 0;
}

/* Read until end of file or cap bytes; 0 with *n, -1 with errno. */
static int read_all(int fd, char *buf, size_t cap, size_t *n)
{
    *n = 0;
    while (*n < cap) {
        ssize_t r = read(fd, buf + *n, cap - *n);
        if (r < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (r == 0) break;
        *n += (size_t)r;
    }
    return 0;
}

static int write_all(int fd, const char *buf, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, buf, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        buf += w;
        n -= (size_t)w;
    }
    return 0;
}

/* fsync the directory holding path, so a new name in it survives a crash. */
static int sync_dir(const char *what, const char *path, char *err, size_t errlen)
{
    char dir[PATH_BYTES];
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return fail(err, errlen, "%s %s: open directory %s: %s", what, path, dir, strerror(errno));
    int r = fsync(fd);
    int e = errno;
    close(fd);
    /* EINVAL: the file system has no fsync for directories (some network and FUSE ones); the
     * rename is then as durable as that file system makes it */
    if (r != 0 && e != EINVAL)
        return fail(err, errlen, "%s %s: fsync directory %s: %s", what, path, dir, strerror(e));
    return 0;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

static bool is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

/* The key of buf[0..n) as keyfile.h describes it into out; -1 with *line (1-based) and why.
 * why never quotes the content. */
static int parse_key(const char *buf, size_t n, uint8_t out[QS_AES128_KEY_BYTES], unsigned *line,
                     char *why, size_t whylen)
{
    bool found = false;
    *line = 0;
    for (size_t i = 0; i < n;) {
        size_t end = i;
        while (end < n && buf[end] != '\n') end++;
        ++*line;
        size_t a = i, b = end;
        while (a < b && is_blank(buf[a])) a++;
        while (b > a && is_blank(buf[b - 1])) b--;
        if (memchr(buf + i, '\0', end - i)) {
            snprintf(why, whylen, "a NUL byte (a key file is text)");
            return -1;
        }
        if (a < b && buf[a] != '#') {
            if (found) {
                snprintf(why, whylen, "a second key line (one key per file)");
                return -1;
            }
            if (b - a != KEY_HEX_DIGITS) {
                snprintf(why, whylen, "want 32 hex digits (an AES-128 key), found %zu characters",
                         b - a);
                return -1;
            }
            for (size_t k = 0; k < KEY_HEX_DIGITS; k++) {
                int v = hexval(buf[a + k]);
                if (v < 0) {
                    snprintf(why, whylen, "character %zu of the key is not a hex digit", k + 1u);
                    return -1;
                }
                if (k % 2u == 0)
                    out[k / 2u] = (uint8_t)(v << 4);
                else
                    out[k / 2u] = (uint8_t)(out[k / 2u] | v);
            }
            found = true;
        }
        i = end + 1u;
    }
    if (!found) {
        *line = 0;
        snprintf(why, whylen, "no key (want a line of 32 hex digits)");
        return -1;
    }
    return 0;
}

int qsim_key_load(const char *path, uint8_t key[QS_AES128_KEY_BYTES], char *err, size_t errlen)
{
    if (key) qsim_wipe(key, QS_AES128_KEY_BYTES);
    if (!path || !key) return fail(err, errlen, "key file: no path or no key buffer");
    int fd;
    struct stat st;
    int o = open_regular("key file", path, &fd, &st, err, errlen);
    if (o == 1) return fail(err, errlen, "key file %s: no such file", path);
    if (o != 0) return -1;

    unsigned m = mode_bits(&st);
    if (m & (S_IRWXO | S_IWGRP)) {
        close(fd);
        const char *how = (m & S_IROTH)   ? "readable by others"
                          : (m & S_IWOTH) ? "writable by others"
                          : (m & S_IXOTH) ? "accessible by others"
                                          : "writable by its group";
        return fail(err, errlen, "key file %s is %s (mode %04o): chmod 600 %s", path, how, m, path);
    }
    if (st.st_size > (off_t)QSIM_KEY_FILE_MAX_BYTES) {
        close(fd);
        return fail(err, errlen, "key file %s is too large (%jd bytes; at most %u)", path,
                    (intmax_t)st.st_size, QSIM_KEY_FILE_MAX_BYTES);
    }

    /* one byte more than allowed: a file that grew after fstat is caught here too */
    char buf[QSIM_KEY_FILE_MAX_BYTES + 1u];
    uint8_t tmp[QS_AES128_KEY_BYTES];
    size_t n;
    int r = -1;
    if (read_all(fd, buf, sizeof buf, &n) != 0) {
        int e = errno;
        close(fd);
        r = fail(err, errlen, "key file %s: read: %s", path, strerror(e));
        goto out;
    }
    close(fd);
    if (n > QSIM_KEY_FILE_MAX_BYTES) {
        r = fail(err, errlen, "key file %s is too large (over %u bytes)", path, QSIM_KEY_FILE_MAX_BYTES);
        goto out;
    }
    unsigned line;
    char why[96];
    if (parse_key(buf, n, tmp, &line, why, sizeof why) != 0) {
        if (line)
            r = fail(err, errlen, "key file %s: line %u: %s", path, line, why);
        else
            r = fail(err, errlen, "key file %s: %s", path, why);
        goto out;
    }
    uint8_t any = 0;
    for (size_t i = 0; i < QS_AES128_KEY_BYTES; i++) any = (uint8_t)(any | tmp[i]);
    if (!any) {
        r = fail(err, errlen, "key file %s: all-zero key: not a provisioned key", path);
        goto out;
    }
    memcpy(key, tmp, QS_AES128_KEY_BYTES);
    r = 0;
out:
    qsim_wipe(buf, sizeof buf);
    qsim_wipe(tmp, sizeof tmp);
    return r;
}

int qsim_key_write(const char *path, const uint8_t key[QS_AES128_KEY_BYTES], char *err,
                   size_t errlen)
{
    if (!path || !key) return fail(err, errlen, "key file: no path or no key");
    if (strlen(path) >= PATH_BYTES) return fail(err, errlen, "key file %s: path too long", path);
    uint8_t any = 0;
    for (size_t i = 0; i < QS_AES128_KEY_BYTES; i++) any = (uint8_t)(any | key[i]);
    if (!any) return fail(err, errlen, "key file %s: all-zero key: not a provisioned key", path);

    int fd = open(path, OPEN_CREATE_FLAGS, 0600);
    if (fd < 0) {
        if (errno == EEXIST)
            return fail(err, errlen, "key file %s exists: not replacing it", path);
        return fail(err, errlen, "key file %s: create: %s", path, strerror(errno));
    }
    static const char digits[] = "0123456789abcdef";
    char text[KEY_HEX_DIGITS + 1u];
    for (size_t i = 0; i < QS_AES128_KEY_BYTES; i++) {
        text[2u * i] = digits[key[i] >> 4];
        text[2u * i + 1u] = digits[key[i] & 15u];
    }
    text[KEY_HEX_DIGITS] = '\n';
    const char *step = NULL;
    /* the umask may have taken owner bits from 0600; the file must end up exactly 0600 */
    if (fchmod(fd, 0600) != 0)
        step = "chmod";
    else if (write_all(fd, text, sizeof text) != 0)
        step = "write";
    else if (fsync(fd) != 0)
        step = "fsync";
    int e = errno;
    qsim_wipe(text, sizeof text);
    if (close(fd) != 0 && !step) {
        step = "close";
        e = errno;
    }
    if (step) {
        unlink(path);
        return fail(err, errlen, "key file %s: %s: %s", path, step, strerror(e));
    }
    if (sync_dir("key file", path, err, errlen) != 0) {
        unlink(path);
        return -1;
    }
    return 0;
}

int qsim_fresh_load(const char *path, uint64_t *floor, bool *exists, char *err, size_t errlen)
{
    if (floor) *floor = 0;
    if (exists) *exists = false;
    if (!path || !floor || !exists) return fail(err, errlen, "freshness file: no path or no result");
    int fd;
    struct stat st;
    int o = open_regular("freshness file", path, &fd, &st, err, errlen);
    if (o == 1) return 0;
    if (o != 0) return -1;
    /* whoever can write the floor can lower it and make old messages acceptable again */
    unsigned m = mode_bits(&st);
    if (m & (S_IWGRP | S_IWOTH)) {
        close(fd);
        return fail(err, errlen, "freshness file %s is writable by %s (mode %04o): chmod 600 %s",
                    path, (m & S_IWOTH) ? "others" : "its group", m, path);
    }
    char buf[QSIM_FRESH_FILE_MAX_BYTES + 1u];
    size_t n;
    if (read_all(fd, buf, sizeof buf, &n) != 0) {
        int e = errno;
        close(fd);
        return fail(err, errlen, "freshness file %s: read: %s", path, strerror(e));
    }
    close(fd);
    /* 1..20 digits, no leading zero but "0", then exactly one newline, no overflow */
    size_t nd = 0;
    uint64_t v = 0;
    bool ok = n >= 2u && n <= QSIM_FRESH_FILE_MAX_BYTES && buf[n - 1u] == '\n' &&
              !(buf[0] == '0' && n > 2u);
    for (; ok && nd < n - 1u; nd++) {
        char c = buf[nd];
        if (c < '0' || c > '9') {
            ok = false;
            break;
        }
        uint64_t d = (uint64_t)(c - '0');
        if (v > (UINT64_MAX - d) / 10u) {
            ok = false;
            break;
        }
        v = v * 10u + d;
    }
    if (!ok)
        return fail(err, errlen,
                    "freshness file %s: want one decimal number 0..%" PRIu64 " and a newline", path,
                    UINT64_MAX);
    *floor = v;
    *exists = true;
    return 0;
}

int qsim_fresh_store(const char *path, uint64_t value, char *err, size_t errlen)
{
    if (!path) return fail(err, errlen, "freshness file: no path");
    char tmp[PATH_BYTES];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp)
        return fail(err, errlen, "freshness file %s: path too long", path);
    /* a stale PATH.tmp (a crash before the rename) is removed, then the new one made with
     * O_EXCL: whatever sat there, link or file, is never written through */
    if (unlink(tmp) != 0 && errno != ENOENT)
        return fail(err, errlen, "freshness file %s: remove %s: %s", path, tmp, strerror(errno));
    int fd = open(tmp, OPEN_CREATE_FLAGS, 0600);
    if (fd < 0) return fail(err, errlen, "freshness file %s: create %s: %s", path, tmp, strerror(errno));
    char text[QSIM_FRESH_FILE_MAX_BYTES + 1u];
    int len = snprintf(text, sizeof text, "%" PRIu64 "\n", value);
    const char *step = NULL;
    if (fchmod(fd, 0600) != 0)
        step = "chmod";
    else if (write_all(fd, text, (size_t)len) != 0)
        step = "write";
    else if (fsync(fd) != 0)
        step = "fsync";
    int e = errno;
    if (close(fd) != 0 && !step) {
        step = "close";
        e = errno;
    }
    if (!step && rename(tmp, path) != 0) {
        step = "rename";
        e = errno;
    }
    if (step) {
        unlink(tmp);
        return fail(err, errlen, "freshness file %s: %s %s: %s", path, step, tmp, strerror(e));
    }
    return sync_dir("freshness file", path, err, errlen);
}
