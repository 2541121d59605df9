#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# docs/protocol.md's code tables against the code they document. The numbers come from the
# headers as the compiler sees them (a probe built with cc against firmware/include: the
# X-macro list methods.def, the qs_err, qs_proto_reason and qs_isotp_reason enums, a few
# constants); the enumerator names are read from the enum bodies, so a new code needs a row.
# Tables checked (each by its heading):
#   "METHOD codes"           | code | name | ...           WIRE and name of every method
#   "TRI or PTRI per method" | code | name | TRI | PTRI |  TRI "refused" exactly for the phong
#                                                          family (QS_MF_FAMILY_PHONG), PTRI
#                                                          "accepted" for every method
#   "Error codes"            | err | name | ...            qs_err
#   "Reasons"                | code | name | err | ...     qs_proto_reason, the transport range
#                            0x40 + 1 .. 0x40 + QS_ISOTP_R_COUNT - 1, and each reason's err
#                            against the set_reason / fail / reply_error calls and the
#                            `*reason = R; return E;` pairs in firmware/src/proto/*.c
#   "Transport reasons"      | reason | name | qs_isotp_reason | ...   qs_isotp_reason
#   "What the receiver and the sender do ..."   every `NAME` (N) of its reason column
# and every "`CONSTANT` = N" / "N = `CONSTANT`" in the text for the constants the probe knows.
# Usage: protocol_tables.sh [ROOT]   (default: this checkout). Exit 0 and a summary line; 1 and
# one line per mismatch, the first mismatch first; 2 if the check itself could not run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "${1:-$here/../..}" && pwd)
PYTHONPATH="$here/../lib${PYTHONPATH:+:$PYTHONPATH}" exec python3 - "$root" "${CC:-cc}" <<'PY'
import os, re, shutil, subprocess, sys, tempfile, traceback
from csource import split_args, strip_c_comments  # tests/lib

root, cc = sys.argv[1], sys.argv[2]
DOC = "docs/protocol.md"
INC = "firmware/include/qshade"
ERR_H, PROTO_H, ISOTP_H, DEF = INC + "/err.h", INC + "/proto.h", INC + "/isotp.h", INC + "/methods.def"
SRC = "firmware/src/proto"
CONSTANTS = ["QS_CFG_PROTO_REPLY_MAX", "QS_PROTO_INDEX_NONE", "QS_PROTO_VERSION", "QS_PROTO_R_TRANSPORT",
             "QS_CFG_PROTO_MAX_SLOTS", "QS_PROTO_DATA_MAX", "QS_ISOTP_FF_DL_MAX_12BIT", "QS_PROTO_MSG_MIN",
             "QS_METHOD_COUNT", "QS_MF_FAMILY_PHONG"]
problems = []


class CannotRun(Exception):
    pass


def cannot_run(kind, value, tb):
    # any failure of the check itself (a file missing, the probe not compiling, a bug here): 2
    if kind is CannotRun: print(f"protocol-tables: the check could not run: {value}", file=sys.stderr)
    else: traceback.print_exception(kind, value, tb); print("protocol-tables: the check could not run", file=sys.stderr)
    sys.stderr.flush()
    os._exit(2)


sys.excepthook = cannot_run


def say(where, msg):
    problems.append(f"{where}: {msg}")


def read(rel):
    try:
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        raise CannotRun(f"{rel}: cannot read ({e.strerror})")


def calls(src, fname):
    """argument lists of every call fname(...) in src"""
    for m in re.finditer(r"\b" + fname + r"\s*\(", src):
        depth, j = 1, m.end()
        while j < len(src) and depth:
            depth += {"(": 1, ")": -1}.get(src[j], 0); j += 1
        yield split_args(src[m.end():j - 1])


def enum_names(rel, typename):
    """enumerator names of `typedef enum { ... } typename;` in rel, in order"""
    src = strip_c_comments(read(rel))
    m = re.search(r"typedef\s+enum\s*\{([^{}]*)\}\s*" + typename + r"\s*;", src)
    if not m:
        raise CannotRun(f"{rel}: no `typedef enum {{ ... }} {typename};`")
    names = []
    for part in split_args(m.group(1)):
        n = re.match(r"([A-Za-z_]\w*)", part.strip())
        if n: names.append(n.group(1))
    return names


# ---- the probe: values as the compiler sees them ---------------------------------------------
err_names = enum_names(ERR_H, "qs_err")
reason_names = enum_names(PROTO_H, "qs_proto_reason")
isotp_names = enum_names(ISOTP_H, "qs_isotp_reason")


def probe():
    lines = ['#include <stdio.h>', '#include "qshade/err.h"', '#include "qshade/isotp.h"',
             '#include "qshade/proto.h"', '#include "qshade/shade.h"', "int main(void)", "{",
             '#define QS_METHOD_DEF(ID, WIRE, NAME, FLAGS, ENTRY) '
             'printf("M %ld %s %lu\\n", (long)(WIRE), NAME, (unsigned long)(FLAGS));',
             '#include "qshade/methods.def"', "#undef QS_METHOD_DEF"]
    for tag, names in (("E", err_names), ("R", reason_names), ("I", isotp_names)):
        lines += [f'    printf("{tag} {n} %ld\\n", (long){n});' for n in names]
    lines += [f'    printf("K {n} %lu\\n", (unsigned long)({n}));' for n in CONSTANTS]
    lines += ["    return 0;", "}"]
    if not shutil.which(cc):
        raise CannotRun(f"no C compiler {cc!r} (set CC)")
    with tempfile.TemporaryDirectory() as tmp:
        c, exe = os.path.join(tmp, "probe.c"), os.path.join(tmp, "probe")
        with open(c, "w") as f: f.write("\n".join(lines) + "\n")
        inc = ["-I", os.path.join(root, "firmware/include"), "-I", os.path.join(root, "firmware/config")]
        r = subprocess.run([cc, "-std=c11", *inc, "-o", exe, c], capture_output=True, text=True)
        if r.returncode != 0:
            raise CannotRun("the probe against the headers does not compile:\n" + r.stderr.strip())
        out = subprocess.run([exe], capture_output=True, text=True, check=True).stdout
    methods, vals, consts = [], {"E": {}, "R": {}, "I": {}}, {}
    for line in out.splitlines():
        f = line.split(" ")
        if f[0] == "M": methods.append({"wire": int(f[1]), "name": f[2], "flags": int(f[3])})
        elif f[0] == "K": consts[f[1]] = int(f[2])
        else: vals[f[0]][f[1]] = int(f[2])
    return methods, vals["E"], vals["R"], vals["I"], consts


methods, errs, reasons, isotp, consts = probe()
R_PREFIX, I_PREFIX = "QS_PROTO_R_", "QS_ISOTP_R_"
TRANSPORT = consts["QS_PROTO_R_TRANSPORT"]
proto_reasons = {n[len(R_PREFIX):]: v for n, v in reasons.items()
                 if n not in (R_PREFIX + "COUNT", R_PREFIX + "TRANSPORT")}
isotp_reasons = {n[len(I_PREFIX):]: v for n, v in isotp.items() if n != I_PREFIX + "COUNT"}
isotp_count = isotp.get(I_PREFIX + "COUNT")

# ---- which err goes with which reason, from firmware/src/proto ----------------------------------
pairs = {}  # reason name -> {"const": set of QS_E*, "var": bool}


def pair(rname, err):
    p = pairs.setdefault(rname, {"const": set(), "var": False})
    if re.fullmatch(r"QS_E[A-Z]+|QS_OK", err): p["const"].add(err)
    else: p["var"] = True


src_dir = os.path.join(root, SRC)
for fn in sorted(os.listdir(src_dir)):
    if not fn.endswith(".c"): continue
    src = strip_c_comments(read(f"{SRC}/{fn}"))
    for name in ("set_reason", "fail"):
        for a in calls(src, name):
            if len(a) == 3:
                for r in re.findall(r"\bQS_PROTO_R_(\w+)", a[1]): pair(r, a[2])
    for a in calls(src, "reply_error"):
        if len(a) == 7:
            for r in re.findall(r"\bQS_PROTO_R_(\w+)", a[5]): pair(r, a[4])
    for m in re.finditer(r"\*\s*reason\s*=\s*QS_PROTO_R_(\w+)\s*;\s*return\s+(\w+)\s*;", src):
        pair(m.group(1), m.group(2))

# ---- docs/protocol.md --------------------------------------------------------------------------
doc = read(DOC)
doc_lines = doc.split("\n")


def headings():
    out, fence = [], False
    for i, line in enumerate(doc_lines):
        if re.match(r"^\s*(```|~~~)", line): fence = not fence; continue
        m = None if fence else re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m: out.append((len(m.group(1)), m.group(2), i))
    return out


HEADS = headings()


def table(pattern, columns):
    """rows [(line number, cells)] of the first table in the section whose heading matches
    pattern; columns: the header cells it must start with (lower case)"""
    for k, (lvl, title, i) in enumerate(HEADS):
        if not re.search(pattern, title): continue
        end = next((j for (l2, _, j) in HEADS[k + 1:] if l2 <= lvl), len(doc_lines))
        rows, started = [], False
        for ln in range(i + 1, end):
            line = doc_lines[ln]
            if line.startswith("|"):
                started = True
                rows.append((ln + 1, [c.strip() for c in line.strip().strip("|").split("|")]))
            elif started:
                break
        where = f"{DOC}:{i + 1}"
        if not rows:
            say(where, f"section \"{title}\" has no table"); return None
        head = [c.lower().strip("`") for c in rows[0][1]]
        if head[:len(columns)] != columns:
            say(f"{DOC}:{rows[0][0]}", f"the table of \"{title}\" must start with | {' | '.join(columns)} |, "
                f"not | {' | '.join(rows[0][1])} |"); return None
        body = [(ln, c) for ln, c in rows[1:] if not all(re.fullmatch(r":?-+:?", x) for x in c)]
        return title, body, f"{DOC}:{i + 1}"
    say(DOC, f"no section whose heading matches {pattern!r}")
    return None


def num(s):
    s = s.strip().strip("`")
    if re.fullmatch(r"0[xX][0-9A-Fa-f]+", s): return int(s, 16)
    if re.fullmatch(r"\d+", s): return int(s)
    return None


def unquote(s):
    return s.strip().strip("`").strip()


# methods: METHOD codes, then TRI or PTRI per method
by_name = {m["name"]: m for m in methods}
phong = consts["QS_MF_FAMILY_PHONG"]
for pattern, what in ((r"\bMETHOD codes\b", "METHOD codes"), (r"^TRI or PTRI per method\b", "TRI or PTRI")):
    cols = ["code", "name"] + (["tri", "ptri"] if what == "TRI or PTRI" else [])
    t = table(pattern, cols)
    if not t: continue
    title, body, at = t
    seen = set()
    for ln, c in body:
        where = f"{DOC}:{ln}"
        if len(c) < len(cols):
            say(where, f"{title}: row has {len(c)} cells"); continue
        code, name = num(c[0]), unquote(c[1])
        m = by_name.get(name)
        if m is None:
            say(where, f"{title}: method {name!r} (code {c[0]}) is not in {DEF}"); continue
        if name in seen: say(where, f"{title}: a second row for {name}")
        seen.add(name)
        if code != m["wire"]:
            say(where, f"{title}: {name} has code {c[0]} here, WIRE {m['wire']} in {DEF}")
        if what == "TRI or PTRI":
            refused = bool(m["flags"] & phong)
            if c[2].lower().startswith("refused") != refused:
                say(where, f"{title}: TRI for {name} must say {'refused' if refused else 'accepted'}"
                    f" ({'in' if refused else 'not in'} the phong family by its FLAGS in {DEF}; qs_draw_tri)")
            if not c[3].lower().startswith("accepted"):
                say(where, f"{title}: PTRI for {name} must say accepted (every method draws qs_draw_ptri)")
    for m in methods:
        if m["name"] not in seen:
            say(at, f"{title}: no row for {m['name']} (WIRE {m['wire']} in {DEF})")

# qs_err
t = table(r"^Error codes\b", ["err", "name"])
if t:
    title, body, at = t
    seen = set()
    for ln, c in body:
        where, v, n = f"{DOC}:{ln}", num(c[0]), unquote(c[1])
        if n not in errs: say(where, f"{title}: {n} (err {c[0]}) is not a qs_err in {ERR_H}"); continue
        seen.add(n)
        if v != errs[n]: say(where, f"{title}: {n} is {c[0]} here, {errs[n]} in {ERR_H}")
    for n in err_names:
        if n not in seen: say(at, f"{title}: no row for {n} (= {errs[n]} in {ERR_H})")

# qs_proto_reason and the err of each
t = table(r"^Reasons\b", ["code", "name", "err"])
if t:
    title, body, at = t
    seen = set()
    for ln, c in body:
        where = f"{DOC}:{ln}"
        if len(c) < 3: say(where, f"{title}: row has {len(c)} cells"); continue
        rng = re.fullmatch(r"`?(0x[0-9A-Fa-f]+|\d+)\.\.(0x[0-9A-Fa-f]+|\d+)`?", c[0].strip())
        doc_errs = set(re.findall(r"\bQS_E[A-Z]+\b|\bQS_OK\b", c[2]))
        if rng:
            lo, hi = num(rng.group(1)), num(rng.group(2))
            if isotp_count is None or (lo, hi) != (TRANSPORT + 1, TRANSPORT + isotp_count - 1):
                say(where, f"{title}: transport range {c[0]}, the headers give 0x{TRANSPORT + 1:02X}..0x"
                    f"{TRANSPORT + isotp_count - 1:02X} (QS_PROTO_R_TRANSPORT + 1 .. + QS_ISOTP_R_COUNT - 1)")
            rname = "TRANSPORT"
        else:
            rname = unquote(c[1])
            if rname not in proto_reasons:
                say(where, f"{title}: {rname} (code {c[0]}) is not a QS_PROTO_R_* in {PROTO_H}"); continue
            seen.add(rname)
            if num(c[0]) != proto_reasons[rname]:
                say(where, f"{title}: {rname} is {c[0]} here, QS_PROTO_R_{rname} = {proto_reasons[rname]} in {PROTO_H}")
        p = pairs.get(rname)
        src_txt = f"firmware/src/proto/*.c"
        if p is None:
            if doc_errs: say(where, f"{title}: err of {rname}: {', '.join(sorted(doc_errs))} here, but no call in "
                             f"{src_txt} sends reason {rname}")
        elif not p["var"] and doc_errs != p["const"]:
            say(where, f"{title}: err of {rname}: {', '.join(sorted(doc_errs)) or 'none'} here, "
                f"{', '.join(sorted(p['const']))} in {src_txt}")
        elif p["var"] and not p["const"] <= doc_errs:
            say(where, f"{title}: err of {rname} must name {', '.join(sorted(p['const'] - doc_errs))} "
                f"({src_txt} sends it)")
    for n, v in proto_reasons.items():
        if n not in seen: say(at, f"{title}: no row for {n} (QS_PROTO_R_{n} = {v} in {PROTO_H})")

# qs_isotp_reason
t = table(r"^Transport reasons\b", ["reason", "name", "qs_isotp_reason"])
if t:
    title, body, at = t
    seen = set()
    for ln, c in body:
        where = f"{DOC}:{ln}"
        n = unquote(c[1])
        n = n[len("isotp:"):] if n.startswith("isotp:") else n
        if n not in isotp_reasons: say(where, f"{title}: {c[1]} is not a QS_ISOTP_R_* in {ISOTP_H}"); continue
        seen.add(n)
        v = isotp_reasons[n]
        if num(c[2]) != v: say(where, f"{title}: {n} is {c[2]} here, QS_ISOTP_R_{n} = {v} in {ISOTP_H}")
        if num(c[0]) != TRANSPORT + v:
            say(where, f"{title}: the reason byte of {n} is {c[0]} here, 0x{TRANSPORT + v:02X} "
                f"(QS_PROTO_R_TRANSPORT + QS_ISOTP_R_{n}) in the headers")
    for n, v in isotp_reasons.items():
        if n != "NONE" and n not in seen: say(at, f"{title}: no row for {n} (QS_ISOTP_R_{n} = {v} in {ISOTP_H})")

t = table(r"^What the receiver and the sender do\b", ["situation", "action", "reason"])
if t:
    title, body, at = t
    for ln, c in body:
        for n, v in re.findall(r"`([A-Z_]+)`\s*\((\d+)\)", c[2]):
            if n not in isotp_reasons: say(f"{DOC}:{ln}", f"{title}: {n} is not a QS_ISOTP_R_* in {ISOTP_H}")
            elif int(v) != isotp_reasons[n]:
                say(f"{DOC}:{ln}", f"{title}: {n} is ({v}) here, QS_ISOTP_R_{n} = {isotp_reasons[n]} in {ISOTP_H}")

# constants named in the text
n_const = 0
for i, line in enumerate(doc_lines):
    found = [(a, b) for a, b in re.findall(r"`(QS_[A-Z0-9_]+)`\s*=\s*(0x[0-9A-Fa-f]+|\d+)\b", line)]
    found += [(b, a) for a, b in re.findall(r"\b(0x[0-9A-Fa-f]+|\d+)\s*=\s*`(QS_[A-Z0-9_]+)`", line)]
    for name, v in found:
        if name in consts:
            n_const += 1
            if num(v) != consts[name]:
                say(f"{DOC}:{i + 1}", f"`{name}` = {v} here, {consts[name]} in the headers")

if problems:
    print(f"protocol-tables: FAILED, first mismatch: {problems[0]}")
    for p in problems[1:]: print(f"protocol-tables: also: {p}")
    sys.exit(1)
print(f"protocol-tables: {DOC} agrees with the headers: {len(methods)} METHOD codes (and TRI/PTRI), "
      f"{len(err_names)} qs_err, {len(proto_reasons)} reasons with their err, {len(isotp_reasons) - 1} "
      f"transport reasons, {n_const} constants")
PY
