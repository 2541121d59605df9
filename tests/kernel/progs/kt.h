/* SPDX-License-Identifier: MIT */
/* tests/kernel/progs/kt.h - helpers shared by the programs that run inside the test VM.
 * Results are printed as "kt: PASS name" / "kt: FAIL name: why" (counted by the host).
 * Paths and line numbers come from the environment /init exports (see guest/init). */
#ifndef KT_H
#define KT_H

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int kt_failures;

__attribute__((format(printf, 2, 3), unused))
static int kt_result(int ok, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* msg is "name" or "name: why"; a pass prints only the name */
    if (ok) {
        char *colon = strstr(msg, ": ");
        if (colon) *colon = '\0';
        printf("kt: PASS %s\n", msg);
    } else {
        printf("kt: FAIL %s\n", msg);
        kt_failures++;
    }
    fflush(stdout);
    return ok;
}
#define KT_CHECK(cond, ...) kt_result((cond) ? 1 : 0, __VA_ARGS__)

__attribute__((unused)) static const char *kt_env(const char *name, const char *def)
{
    const char *v = getenv(name);
    return (v && *v) ? v : def;
}
__attribute__((unused)) static int kt_env_int(const char *name, int def)
{
    const char *v = getenv(name);
    return (v && *v) ? atoi(v) : def;
}

/* Read a whole file into a malloc'ed buffer (NUL-terminated); *len = bytes read. */
__attribute__((unused)) static char *kt_slurp(const char *path, size_t *len)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap + 1);
    for (;;) {
        if (!b) { close(fd); return NULL; }
        if (n == cap) { cap *= 2; char *nb = realloc(b, cap + 1); if (!nb) { free(b); close(fd); return NULL; } b = nb; }
        ssize_t r = read(fd, b + n, cap - n);
        if (r < 0) { if (errno == EINTR) continue; free(b); close(fd); return NULL; }
        if (r == 0) break;
        n += (size_t)r;
    }
    close(fd);
    b[n] = '\0';
    if (len) *len = n;
    return b;
}

/* Write a string to a sysfs/debugfs file; 0 on success, else -errno. */
__attribute__((unused)) static int kt_write_file(const char *path, const char *s)
{
    int fd = open(path, O_WRONLY);
    if (fd < 0) return -errno;
    ssize_t r = write(fd, s, strlen(s));
    int e = r < 0 ? -errno : 0;
    close(fd);
    return e;
}

/* First integer in a file, or def. */
__attribute__((unused)) static long kt_read_long(const char *path, long def)
{
    char *s = kt_slurp(path, NULL);
    if (!s) return def;
    char *end;
    long v = strtol(s, &end, 0);
    if (end == s) v = def;
    free(s);
    return v;
}

/* ---- gpio-sim ---------------------------------------------------------------------------- */
/* Level the kernel holds for a gpio-sim line (sysfs sim_gpioN/value): 0/1, -1 if unreadable. */
__attribute__((unused)) static int kt_sim_value(int line)
{
    char p[256];
    snprintf(p, sizeof p, "%s/sim_gpio%d/value", kt_env("KT_GPIOSIM_SYSFS", "/nonexistent"), line);
    return (int)kt_read_long(p, -1);
}
/* Set a gpio-sim line's pull ("pull-up"/"pull-down"): what an input reads, what a released
 * output returns to. 0 on success. */
__attribute__((unused)) static int kt_sim_pull(int line, const char *pull)
{
    char p[256];
    snprintf(p, sizeof p, "%s/sim_gpio%d/pull", kt_env("KT_GPIOSIM_SYSFS", "/nonexistent"), line);
    return kt_write_file(p, pull);
}

/* ---- qshade_vspi (the recording SPI controller) ----------------------------------------- */
typedef struct {
    uint32_t off, len, hz, bits, mode;
    char levels[8];    /* one character per watched line: '0', '1', '?' (or "-": none) */
    unsigned long long t_ns; /* CLOCK_MONOTONIC at the transfer's start */
} kt_xfer;

static const char *kt_vspi_path(const char *leaf)
{
    static char p[256];
    snprintf(p, sizeof p, "%s/%s", kt_env("KT_VSPI", "/sys/kernel/debug/qshade_vspi"), leaf);
    return p;
}
__attribute__((unused)) static int kt_vspi_clear(void) { return kt_write_file(kt_vspi_path("clear"), "1"); }
__attribute__((unused)) static int kt_vspi_watch(const char *spec) { return kt_write_file(kt_vspi_path("watch"), spec); }
/* The recorded MOSI bytes (malloc'ed). */
__attribute__((unused)) static uint8_t *kt_vspi_data(size_t *len)
{
    return (uint8_t *)kt_slurp(kt_vspi_path("data"), len);
}
/* The transfer records (malloc'ed); *n = count. */
__attribute__((unused)) static kt_xfer *kt_vspi_xfers(size_t *n)
{
    char *s = kt_slurp(kt_vspi_path("xfers"), NULL);
    *n = 0;
    if (!s) return NULL;
    size_t cap = 64, k = 0;
    kt_xfer *x = malloc(cap * sizeof *x);
    char *line = s, *nl;
    while (x && *line && (nl = strchr(line, '\n'))) {
        *nl = '\0';
        if (k == cap) { cap *= 2; kt_xfer *nx = realloc(x, cap * sizeof *x); if (!nx) { free(x); x = NULL; break; } x = nx; }
        kt_xfer *t = &x[k];
        memset(t, 0, sizeof *t);
        if (sscanf(line, "%u %u %u %u %u %7s %llu", &t->off, &t->len, &t->hz, &t->bits, &t->mode, t->levels,
                   &t->t_ns) == 7)
            k++;
        line = nl + 1;
    }
    free(s);
    *n = k;
    return x;
}
/* A counter from the stats file ("transfers", "bytes", ...), -1 if absent. */
__attribute__((unused)) static long kt_vspi_stat(const char *key)
{
    char *s = kt_slurp(kt_vspi_path("stats"), NULL);
    if (!s) return -1;
    long v = -1;
    size_t kl = strlen(key);
    for (char *l = s; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL)
        if (strncmp(l, key, kl) == 0 && l[kl] == ' ') { v = strtol(l + kl + 1, NULL, 10); break; }
    free(s);
    return v;
}

#endif
