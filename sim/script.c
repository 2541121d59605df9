/* SPDX-License-Identifier: MIT */
/* sim/script.c - text scene script parser (see script.h). Host code: libc and double. */
#include "script.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/raster.h"
#include "qshade/shade.h"

#define MAX_TOKENS 17      /* ptri: keyword + 15 numbers, + 1 to detect extras */
#define TOK_SHOW 40        /* longest token quoted in a message */
#define COORD_MAX_PX 32767.0

typedef struct {
    const char *fname;
    size_t line;
    char *err;
    size_t errlen;
    const char *cmd; /* keyword of the command being parsed */
} pctx;

static void vset_err(char *err, size_t errlen, const char *fname, size_t line, const char *fmt,
                     va_list ap)
{
    if (!err || errlen == 0)
        return;
    int k = line ? snprintf(err, errlen, "%s:%zu: ", fname, line)
                 : snprintf(err, errlen, "%s: ", fname);
    if (k < 0) {
        err[0] = '\0';
        return;
    }
    if ((size_t)k < errlen)
        vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
}

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int fail(const pctx *p, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vset_err(p->err, p->errlen, p->fname, p->line, fmt, ap);
    va_end(ap);
    return -1;
}

/* Printable copy of tok for messages: non-printable bytes as \xNN, truncated with "...". */
static const char *show(char *dst, size_t dstlen, const char *tok)
{
    size_t o = 0, i = 0;
    for (; tok[i] && i < TOK_SHOW && o + 5 < dstlen; i++) {
        unsigned char c = (unsigned char)tok[i];
        if (c >= 0x20 && c < 0x7f && c != '\'' && c != '\\')
            dst[o++] = (char)c;
        else
            o += (size_t)snprintf(dst + o, dstlen - o, "\\x%02x", c);
    }
    if (tok[i] && o + 4 <= dstlen) {
        memcpy(dst + o, "...", 3);
        o += 3;
    }
    dst[o] = '\0';
    return dst;
}
#define SHOWBUF (TOK_SHOW * 4 + 8)

static bool is_digit(char c) { return c >= '0' && c <= '9'; }

static bool is_int_syntax(const char *s)
{
    if (*s == '+' || *s == '-')
        s++;
    if (!is_digit(*s))
        return false;
    while (is_digit(*s))
        s++;
    return *s == '\0';
}

/* [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]: no hex, nan, inf or junk. */
static bool is_dec_syntax(const char *s)
{
    size_t digits = 0;
    if (*s == '+' || *s == '-')
        s++;
    for (; is_digit(*s); s++)
        digits++;
    if (*s == '.')
        for (s++; is_digit(*s); s++)
            digits++;
    if (digits == 0)
        return false;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-')
            s++;
        if (!is_digit(*s))
            return false;
        while (is_digit(*s))
            s++;
    }
    return *s == '\0';
}

static bool looks_nonfinite(const char *s)
{
    if (*s == '+' || *s == '-')
        s++;
    char l[4] = {0};
    for (int i = 0; i < 3 && s[i]; i++)
        l[i] = (char)(s[i] | 0x20);
    return strcmp(l, "nan") == 0 || strcmp(l, "inf") == 0;
}

/* what: field description ("vertex 2 x") or "" */
#define SEP(what) ((what)[0] ? " " : "")

static int parse_int(const pctx *p, const char *what, const char *tok, long lo, long hi,
                     long *out)
{
    char sb[SHOWBUF];
    if (!is_int_syntax(tok))
        return fail(p, "%s: %s%s'%s' is not an integer", p->cmd, what, SEP(what),
                    show(sb, sizeof sb, tok));
    const char *s = tok;
    bool neg = false;
    if (*s == '+' || *s == '-')
        neg = *s++ == '-';
    long v = 0;
    bool big = false;
    for (; *s; s++) {
        if (v > 100000000L)
            big = true;
        else
            v = v * 10 + (*s - '0');
    }
    if (neg)
        v = -v;
    if (big || v < lo || v > hi)
        return fail(p, "%s: %s%s%s is out of range %ld..%ld", p->cmd, what, SEP(what),
                    show(sb, sizeof sb, tok), lo, hi);
    *out = v;
    return 0;
}

static int parse_dec(const pctx *p, const char *what, const char *tok, double *out)
{
    char sb[SHOWBUF];
    if (!is_dec_syntax(tok)) {
        if (looks_nonfinite(tok))
            return fail(p, "%s: %s%s'%s' is not a finite number", p->cmd, what, SEP(what),
                        show(sb, sizeof sb, tok));
        return fail(p, "%s: %s%s'%s' is not a number", p->cmd, what, SEP(what),
                    show(sb, sizeof sb, tok));
    }
    char *end = NULL;
    double v = strtod(tok, &end);
    if (!end || *end != '\0' || !isfinite(v))
        return fail(p, "%s: %s%s'%s' is not a finite number", p->cmd, what, SEP(what),
                    show(sb, sizeof sb, tok));
    *out = v;
    return 0;
}

/* Window coordinate -> 28.4, |v| <= 32767 px. */
static int parse_coord(const pctx *p, const char *what, const char *tok, int32_t *out)
{
    double v;
    if (parse_dec(p, what, tok, &v))
        return -1;
    if (!(fabs(v) <= COORD_MAX_PX)) {
        char sb[SHOWBUF];
        return fail(p, "%s: %s %s is out of range -32767..32767", p->cmd, what,
                    show(sb, sizeof sb, tok));
    }
    long q = lround(v * QS_SUBPIXEL_ONE);
    *out = (int32_t)q;
    return 0;
}

/* Three decimals, nonzero, normalized in double, scaled by `one` with lround. */
static int parse_dir(const pctx *p, const char *what, char *const tok[3], double one,
                     long q[3])
{
    double v[3], m = 0.0;
    for (int i = 0; i < 3; i++) {
        if (parse_dec(p, what, tok[i], &v[i]))
            return -1;
        if (fabs(v[i]) > m)
            m = fabs(v[i]);
    }
    if (m == 0.0)
        return fail(p, "%s: %s is a zero vector", p->cmd, what[0] ? what : "direction");
    double s2 = 0.0;
    for (int i = 0; i < 3; i++) {
        v[i] /= m; /* scale first: no overflow or underflow in the squares */
        s2 += v[i] * v[i];
    }
    double len = sqrt(s2);
    for (int i = 0; i < 3; i++)
        q[i] = lround(v[i] / len * one);
    return 0;
}

static int parse_rgb(const pctx *p, const char *vertex, char *const tok[3], uint8_t rgb[3])
{
    static const char *const ch[3] = {"r", "g", "b"};
    for (int i = 0; i < 3; i++) {
        char what[48];
        if (vertex[0])
            snprintf(what, sizeof what, "%s %s", vertex, ch[i]);
        else
            what[0] = '\0';
        long v;
        if (parse_int(p, what, tok[i], 0, 255, &v))
            return -1;
        rgb[i] = (uint8_t)v;
    }
    return 0;
}

static int parse_unit_q16(const pctx *p, const char *what, const char *tok, q16_16_t *out)
{
    double v;
    if (parse_dec(p, what, tok, &v))
        return -1;
    if (!(v >= 0.0 && v <= 1.0)) {
        char sb[SHOWBUF];
        return fail(p, "%s: %s %s is out of range 0..1", p->cmd, what, show(sb, sizeof sb, tok));
    }
    *out = (q16_16_t)lround(v * 65536.0);
    return 0;
}

typedef struct {
    const char *name;
    qs_cmd_type type;
    int nargs;
    const char *unit; /* "numbers" or "name" */
} cmd_def;

static const cmd_def CMDS[] = {
    {"viewport", QS_CMD_VIEWPORT, 2, "numbers"}, {"format", QS_CMD_FORMAT, 1, "name"},
    {"clear", QS_CMD_CLEAR, 3, "numbers"},       {"method", QS_CMD_METHOD, 1, "name"},
    {"light", QS_CMD_LIGHT, 3, "numbers"},       {"view", QS_CMD_VIEW, 3, "numbers"},
    {"material", QS_CMD_MATERIAL, 4, "numbers"}, {"color", QS_CMD_COLOR, 3, "numbers"},
    {"tri", QS_CMD_TRI, 15, "numbers"},          {"ptri", QS_CMD_PTRI, 15, "numbers"},
};
#define N_CMDS (sizeof CMDS / sizeof CMDS[0])

const char *qsim_cmd_name(qs_cmd_type t)
{
    for (size_t i = 0; i < N_CMDS; i++)
        if (CMDS[i].type == t)
            return CMDS[i].name;
    return "?";
}

static const struct { const char *name; qs_format fmt; } FORMATS[] = {
    {"rgb888", QS_FMT_RGB888},
    {"rgb565", QS_FMT_RGB565_LE},
    {"rgb565be", QS_FMT_RGB565_BE},
    {"gray8", QS_FMT_GRAY8},
};

/* Parse the arguments of one command (tok[0] is the keyword, ntok == def->nargs + 1). */
static int parse_cmd(const pctx *p, const cmd_def *def, char *const *tok, qs_cmd *c)
{
    char sb[SHOWBUF];
    char what[48];
    memset(c, 0, sizeof *c);
    c->type = def->type;
    switch (def->type) {
    case QS_CMD_VIEWPORT: {
        long w, h;
        if (parse_int(p, "width", tok[1], 1, QS_FB_MAX_DIM, &w) ||
            parse_int(p, "height", tok[2], 1, QS_FB_MAX_DIM, &h))
            return -1;
        c->u.viewport.w = (uint16_t)w;
        c->u.viewport.h = (uint16_t)h;
        return 0;
    }
    case QS_CMD_FORMAT:
        for (size_t i = 0; i < sizeof FORMATS / sizeof FORMATS[0]; i++)
            if (strcmp(tok[1], FORMATS[i].name) == 0) {
                c->u.format = FORMATS[i].fmt;
                return 0;
            }
        return fail(p, "unknown format '%s' (expected rgb888, rgb565, rgb565be or gray8)",
                    show(sb, sizeof sb, tok[1]));
    case QS_CMD_CLEAR:
    case QS_CMD_COLOR:
        return parse_rgb(p, "", tok + 1, c->u.rgb);
    case QS_CMD_METHOD: {
        qs_method m;
        qs_err e = qs_method_parse(tok[1], &m);
        if (e == QS_ENOTSUP)
            return fail(p, "method '%s' is not compiled in", show(sb, sizeof sb, tok[1]));
        if (e != QS_OK)
            return fail(p, "unknown method '%s'", show(sb, sizeof sb, tok[1]));
        c->u.method = m;
        return 0;
    }
    case QS_CMD_LIGHT:
    case QS_CMD_VIEW: {
        long q[3];
        if (parse_dir(p, "", tok + 1, 65536.0, q))
            return -1;
        for (int i = 0; i < 3; i++)
            c->u.dir[i] = (int32_t)q[i];
        return 0;
    }
    case QS_CMD_MATERIAL: {
        long n;
        if (parse_unit_q16(p, "ka", tok[1], &c->u.material.ka) ||
            parse_unit_q16(p, "kd", tok[2], &c->u.material.kd) ||
            parse_unit_q16(p, "ks", tok[3], &c->u.material.ks) ||
            parse_int(p, "n", tok[4], 1, QS_SHININESS_MAX, &n))
            return -1;
        c->u.material.n = (uint32_t)n;
        return 0;
    }
    case QS_CMD_TRI:
    case QS_CMD_PTRI:
        for (int v = 0; v < 3; v++) {
            char *const *t = tok + 1 + 5 * v;
            char vert[24];
            snprintf(vert, sizeof vert, "vertex %d", v + 1);
            qs_pt_q4 *pt = def->type == QS_CMD_TRI ? &c->u.tri[v].p : &c->u.ptri[v].p;
            snprintf(what, sizeof what, "%s x", vert);
            if (parse_coord(p, what, t[0], &pt->x_q4))
                return -1;
            snprintf(what, sizeof what, "%s y", vert);
            if (parse_coord(p, what, t[1], &pt->y_q4))
                return -1;
            if (def->type == QS_CMD_TRI) {
                if (parse_rgb(p, vert, t + 2, c->u.tri[v].rgb))
                    return -1;
            } else {
                long q[3];
                snprintf(what, sizeof what, "%s normal", vert);
                if (parse_dir(p, what, t + 2, 16384.0, q))
                    return -1;
                for (int i = 0; i < 3; i++)
                    c->u.ptri[v].n[i] = (q1_14_t)q[i];
            }
        }
        return 0;
    default:
        return fail(p, "internal error: command type %d", (int)def->type);
    }
}

static int push(qsim_script *s, size_t *cap, const qs_cmd *c, size_t line)
{
    if (s->n == *cap) {
        size_t nc = *cap ? *cap * 2 : 16;
        if (nc > SIZE_MAX / sizeof(qs_cmd) || nc < *cap)
            return -1;
        qs_cmd *cmds = realloc(s->cmds, nc * sizeof *cmds);
        if (!cmds)
            return -1;
        s->cmds = cmds;
        size_t *lines = realloc(s->lines, nc * sizeof *lines);
        if (!lines)
            return -1;
        s->lines = lines;
        *cap = nc;
    }
    s->cmds[s->n] = *c;
    s->lines[s->n] = line;
    s->n++;
    return 0;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

int qsim_script_parse(const char *text, size_t len, const char *filename, qsim_script *out,
                      char *err, size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!filename)
        filename = "<script>";
    pctx p = {filename, 0, err, errlen, ""};
    if (!out)
        return fail(&p, "internal error: no output");
    memset(out, 0, sizeof *out);
    if (!text && len)
        return fail(&p, "internal error: no text");
    qsim_script s = {0};
    size_t cap = 0;
    char buf[QSIM_SCRIPT_MAX_LINE + 1];
    size_t pos = 0;

    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        pos = 3; /* UTF-8 byte order mark */
    while (pos < len) {
        p.line++;
        p.cmd = "";
        const char *start = text + pos;
        const char *nl = memchr(start, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - start) : len - pos;
        pos += ll + (nl ? 1 : 0);
        if (ll > 0 && start[ll - 1] == '\r')
            ll--; /* CRLF line end */
        if (ll > QSIM_SCRIPT_MAX_LINE) {
            fail(&p, "line is too long (%zu bytes, at most %u)", ll, QSIM_SCRIPT_MAX_LINE);
            goto error;
        }
        if (memchr(start, '\0', ll)) {
            fail(&p, "embedded NUL byte");
            goto error;
        }
        memcpy(buf, start, ll);
        buf[ll] = '\0';
        char *hash = strchr(buf, '#');
        if (hash)
            *hash = '\0';

        char *tok[MAX_TOKENS];
        size_t ntok = 0;
        for (char *q = buf;;) {
            while (is_space(*q))
                q++;
            if (!*q)
                break;
            if (ntok < MAX_TOKENS)
                tok[ntok] = q;
            ntok++;
            while (*q && !is_space(*q))
                q++;
            if (*q)
                *q++ = '\0';
        }
        if (ntok == 0)
            continue;

        const cmd_def *def = NULL;
        for (size_t i = 0; i < N_CMDS; i++)
            if (strcmp(tok[0], CMDS[i].name) == 0)
                def = &CMDS[i];
        if (!def) {
            char sb[SHOWBUF];
            fail(&p, "unknown command '%s'", show(sb, sizeof sb, tok[0]));
            goto error;
        }
        p.cmd = def->name;
        if (ntok - 1 != (size_t)def->nargs) {
            fail(&p, "%s: expected %d %s, got %zu", def->name, def->nargs,
                 def->nargs == 1 ? def->unit : "numbers", ntok - 1);
            goto error;
        }
        if (def->type == QS_CMD_VIEWPORT && s.n > 0) {
            fail(&p, "viewport must be the first command (line %zu has '%s')", s.lines[0],
                 qsim_cmd_name(s.cmds[0].type));
            goto error;
        }
        qs_cmd c;
        if (parse_cmd(&p, def, tok, &c))
            goto error;
        if (push(&s, &cap, &c, p.line)) {
            fail(&p, "out of memory");
            goto error;
        }
    }
    s.filename = dup_str(filename);
    if (!s.filename) {
        p.line = 0;
        fail(&p, "out of memory");
        goto error;
    }
    *out = s;
    return 0;
error:
    qsim_script_free(&s);
    return -1;
}

int qsim_script_load(const char *path, qsim_script *out, char *err, size_t errlen)
{
    pctx p = {path ? path : "<null>", 0, err, errlen, ""};
    if (out)
        memset(out, 0, sizeof *out);
    if (!path || !out)
        return fail(&p, "internal error: no path or output");
    FILE *f = fopen(path, "rb");
    if (!f)
        return fail(&p, "cannot open: %s", strerror(errno));
    char *data = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n == cap) {
            if (cap >= QSIM_SCRIPT_MAX_FILE + (size_t)1) {
                free(data);
                fclose(f);
                return fail(&p, "file is too large (more than %u bytes)", QSIM_SCRIPT_MAX_FILE);
            }
            size_t nc = cap ? cap * 2 : 65536;
            if (nc > QSIM_SCRIPT_MAX_FILE + (size_t)1)
                nc = QSIM_SCRIPT_MAX_FILE + (size_t)1;
            char *d = realloc(data, nc);
            if (!d) {
                free(data);
                fclose(f);
                return fail(&p, "out of memory");
            }
            data = d;
            cap = nc;
        }
        size_t got = fread(data + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                int e = errno;
                free(data);
                fclose(f);
                return fail(&p, "read error: %s", e ? strerror(e) : "unknown");
            }
            break;
        }
    }
    fclose(f);
    if (n > QSIM_SCRIPT_MAX_FILE) {
        free(data);
        return fail(&p, "file is too large (more than %u bytes)", QSIM_SCRIPT_MAX_FILE);
    }
    int r = qsim_script_parse(data, n, path, out, err, errlen);
    free(data);
    return r;
}

void qsim_script_free(qsim_script *s)
{
    if (!s)
        return;
    free(s->cmds);
    free(s->lines);
    free(s->filename);
    memset(s, 0, sizeof *s);
}

int qsim_script_errorf(const qsim_script *s, size_t i, char *err, size_t errlen,
                       const char *fmt, ...)
{
    const char *fname = s && s->filename ? s->filename : "<script>";
    size_t line = s && i < s->n ? s->lines[i] : 0;
    va_list ap;
    va_start(ap, fmt);
    vset_err(err, errlen, fname, line, fmt, ap);
    va_end(ap);
    return -1;
}
