#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Registry check: every method of firmware/include/qshade/methods.def (the one list of methods)
# has a name and an entry, a QS_CFG_METHOD_<ID> default in firmware/include/qshade/config.h, a
# `void <entry>(` definition under firmware/src/shade, a row in README.md's "Shading methods"
# table, rows in docs/tradeoffs.md (make bench: `| name |`, and in every per-scene results table
# `| name |` or auto's budget rows `| name-eN |`), and a row in docs/protocol.md's METHOD codes
# table with its WIRE code and family, whose docs link names a page (and section) that exists and
# mentions the method. No table may list a method methods.def lacks.
# Usage: check.sh [ROOT]   (default: this checkout). Exit 0 and a summary line, or 1 and one
# line per problem naming the method (2: the check itself could not run).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "${1:-$here/../..}" && pwd)
PYTHONPATH="$here/../lib${PYTHONPATH:+:$PYTHONPATH}" exec python3 - "$root" <<'PY'
import os, re, sys, traceback
from csource import split_args, strip_c_comments  # tests/lib

root = sys.argv[1]
DEF, CFG, SHADE = "firmware/include/qshade/methods.def", "firmware/include/qshade/config.h", "firmware/src/shade"
README, BENCH, PROTO = "README.md", "docs/tradeoffs.md", "docs/protocol.md"
problems = []


def say(msg):
    problems.append("registry: " + msg)


class Missing(Exception):
    pass


def read(rel):
    try:
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        say(f"{rel}: cannot read ({e.strerror})")
        raise Missing() from e


def name_re(name):
    # the name as a word: not part of a longer method name (phong in phong-pair)
    return re.compile(r"(?<![\w-])" + re.escape(name) + r"(?![\w-])")


# ---- markdown helpers ----------------------------------------------------------------------
def md_lines(text):
    """(line, in_code) for every line; fenced blocks count as code."""
    fence = False
    for line in text.split("\n"):
        if re.match(r"^\s*(```|~~~)", line):
            fence = not fence; yield line, True; continue
        yield line, fence


def headings(text):
    """[(level, title, line_index)] outside fenced code."""
    out = []
    for i, (line, code) in enumerate(md_lines(text)):
        m = None if code else re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m: out.append((len(m.group(1)), m.group(2), i))
    return out


def slug(title):
    # GitHub's heading anchors: markup dropped, lower case, punctuation removed, spaces -> '-'
    t = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", title)
    t = t.replace("`", "").replace("*", "").lower()
    t = re.sub(r"[^\w\- ]", "", t)
    return t.replace(" ", "-")


def anchors(text):
    """{anchor: (start, end) line range of the section}"""
    hs, lines = headings(text), text.split("\n")
    out, seen = {}, {}
    for k, (lvl, title, i) in enumerate(hs):
        end = next((j for (l2, _, j) in hs[k + 1:] if l2 <= lvl), len(lines))
        s = slug(title)
        a = s if s not in seen else f"{s}-{seen[s]}"
        seen[s] = seen.get(s, 0) + 1
        out[a] = (i, end)
    return out


def section(text, pattern, level=None):
    """lines of the first section whose heading matches pattern (up to the next heading of
    the same or a higher level), or None"""
    hs, lines = headings(text), text.split("\n")
    for k, (lvl, title, i) in enumerate(hs):
        if re.search(pattern, title) and (level is None or lvl == level):
            end = next((j for (l2, _, j) in hs[k + 1:] if l2 <= lvl), len(lines))
            return lines[i + 1:end]
    return None


def table_rows(lines):
    """cells of the table rows in lines (header and separator rows included)"""
    rows = []
    for line in lines:
        if line.startswith("|"):
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    return rows


def is_sep(cells):
    return all(re.fullmatch(r":?-+:?", c) for c in cells)


def main():
    # ---- methods.def -----------------------------------------------------------------------
    src = strip_c_comments(read(DEF))
    methods = []
    for m in re.finditer(r"\bQS_METHOD_DEF\s*\(", src):
        depth, j = 1, m.end()
        while j < len(src) and depth:
            depth += {"(": 1, ")": -1}.get(src[j], 0); j += 1
        line = src.count("\n", 0, m.start()) + 1
        args = split_args(src[m.end():j - 1])
        ident = args[0] if args and args[0] else f"line {line}"
        if len(args) != 5:
            say(f"{ident}: {DEF}:{line} has {len(args)} fields, QS_METHOD_DEF takes 5 (ID, WIRE, \"name\", FLAGS, entry)")
            continue
        ident, wire, name, flags, entry = args
        nm = re.fullmatch(r'"(.*)"', name)
        meth = {"id": ident, "wire": wire, "name": nm.group(1) if nm else "", "flags": flags,
                "entry": entry, "line": line}
        meth["label"] = meth["name"] or ident or f"line {line}"
        if ident and meth["name"]: meth["label"] = f"{meth['name']} ({ident})"
        methods.append(meth)
        lab = meth["label"]
        if not ident: say(f"{lab}: no ID in {DEF}:{line}")
        elif not re.fullmatch(r"[A-Z][A-Z0-9_]*", ident): say(f"{lab}: ID {ident!r} is not an upper-case C identifier ({DEF}:{line})")
        if not nm: say(f"{lab}: name {name!r} is not a string literal ({DEF}:{line})")
        if not meth["name"]: say(f"{lab}: no name in {DEF}:{line}")
        elif not re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", meth["name"]):
            say(f"{lab}: name {meth['name']!r} is not lower-case words joined by '-' ({DEF}:{line})")
        if not entry: say(f"{lab}: no entry in {DEF}:{line}")
        elif not re.fullmatch(r"[A-Za-z_]\w*", entry): say(f"{lab}: entry {entry!r} is not a C identifier ({DEF}:{line})")
        if not re.fullmatch(r"\d+", wire):
            say(f"{lab}: WIRE {wire!r} is not a decimal number ({DEF}:{line})"); meth["wire"] = None
        else:
            meth["wire"] = int(wire)
        fams = re.findall(r"\bQS_MF_FAMILY_([A-Z]+)\b", flags)
        meth["family"] = fams[0].lower() if len(fams) == 1 else None
        if len(fams) != 1: say(f"{lab}: FLAGS {flags!r} name {len(fams)} QS_MF_FAMILY_* (one wanted) ({DEF}:{line})")
    if not methods:
        say(f"{DEF}: no QS_METHOD_DEF line"); return
    for key, what in (("id", "ID"), ("wire", "WIRE"), ("name", "name"), ("entry", "entry")):
        seen = {}
        for meth in methods:
            v = meth[key]
            if v in (None, ""): continue
            if v in seen: say(f"{meth['label']}: {what} {v} also belongs to {seen[v]['label']} ({DEF})")
            else: seen[v] = meth
    names = {m["name"]: m for m in methods if m["name"]}

    # ---- config defaults -------------------------------------------------------------------
    cfg = strip_c_comments(read(CFG))
    for meth in methods:
        if not meth["id"]: continue
        sw = "QS_CFG_METHOD_" + meth["id"]
        if not (re.search(r"(?m)^\s*#\s*ifndef\s+" + sw + r"\s*$", cfg)
                and re.search(r"(?m)^\s*#\s*define\s+" + sw + r"\b", cfg)):
            say(f"{meth['label']}: no default `#ifndef {sw}` / `#define {sw}` in {CFG}")

    # ---- entry definitions -----------------------------------------------------------------
    code = []
    for d, _, files in os.walk(os.path.join(root, SHADE)):
        for f in sorted(files):
            if f.endswith(".c"):
                with open(os.path.join(d, f), encoding="utf-8") as fh: code.append(strip_c_comments(fh.read()))
    code = "\n".join(code)
    for meth in methods:
        e = meth["entry"]
        if not e or not re.fullmatch(r"[A-Za-z_]\w*", e): continue
        if not re.search(r"(?m)^[ \t]*void[ \t]+" + e + r"[ \t]*\([^;{)]*\)\s*\{", code):
            say(f"{meth['label']}: no definition `void {e}(...) {{` in a .c file under {SHADE}/")

    # ---- README: Shading methods table -----------------------------------------------------
    sec = section(read(README), r"^Shading methods\b")
    if sec is None:
        say(f"{README}: no \"Shading methods\" section")
    else:
        rows = {}
        for cells in table_rows(sec):
            m = re.fullmatch(r"`([^`]+)`", cells[0])
            if m: rows[m.group(1)] = cells
        for meth in methods:
            if meth["name"] and meth["name"] not in rows:
                say(f"{meth['label']}: no row | `{meth['name']}` | in {README}'s Shading methods table")
        for n in rows:
            if n not in names: say(f"{n}: row in {README}'s Shading methods table, but no such method in {DEF}")

    # ---- docs/tradeoffs.md (make bench) ------------------------------------------------------
    bench = read(BENCH)
    bench_rows = set()
    for line, codeblk in md_lines(bench):
        if not codeblk and line.startswith("|"):
            bench_rows.add(line.strip().strip("|").split("|")[0].strip())
    results = section(bench, r"^Results$", level=2)
    tables = []  # (title, first cells)
    if results is None:
        say(f"{BENCH}: no \"## Results\" section (rerun `make bench`)")
    else:
        cur = None
        for line in results:
            m = re.match(r"^###\s+(.*?)\s*$", line)
            if m: cur = (m.group(1), set()); tables.append(cur); continue
            if cur and line.startswith("|"): cur[1].add(line.strip().strip("|").split("|")[0].strip())
        tables = [t for t in tables if t[1]]
        if not tables: say(f"{BENCH}: no per-scene results table under \"## Results\" (rerun `make bench`)")
    for meth in methods:
        n = meth["name"]
        if not n: continue
        if n not in bench_rows:
            say(f"{meth['label']}: no row | {n} | in {BENCH} (rerun `make bench`)")
        rx = re.compile(re.escape(n) + r"(-e\d+)?")
        miss = [t for t, cells in tables if not any(rx.fullmatch(c) for c in cells)]
        if miss:
            say(f"{meth['label']}: no row | {n} | (or | {n}-eN |) in {len(miss)} of the {len(tables)} results "
                f"tables of {BENCH}, first '{miss[0]}' (rerun `make bench`)")

    # ---- docs/protocol.md: METHOD codes table ------------------------------------------------
    proto = read(PROTO)
    sec = section(proto, r"\bMETHOD codes\b")
    if sec is None:
        say(f"{PROTO}: no \"METHOD codes\" section"); return
    rows = table_rows(sec)
    if not rows or [c.lower() for c in rows[0]] != ["code", "name", "family", "docs"]:
        say(f"{PROTO}: the METHOD codes table does not start with | code | name | family | docs |"); return
    seen = {}
    docdir = os.path.dirname(PROTO)
    for cells in rows[1:]:
        if is_sep(cells): continue
        if len(cells) != 4:
            say(f"{PROTO}: METHOD codes row {'|'.join(cells)!r} has {len(cells)} cells, not 4"); continue
        code_s, name_s, fam, docs = cells
        m = re.fullmatch(r"`([^`]*)`", name_s)
        n = m.group(1) if m else name_s
        if not m: say(f"{n}: METHOD codes row in {PROTO}: name {name_s!r} is not in backticks")
        if n in seen: say(f"{n}: two rows in {PROTO}'s METHOD codes table"); continue
        seen[n] = True
        meth = names.get(n)
        if meth is None:
            say(f"{n}: row (code {code_s}) in {PROTO}'s METHOD codes table, but no such method in {DEF}"); continue
        lab = meth["label"]
        if not re.fullmatch(r"\d+", code_s):
            say(f"{lab}: code {code_s!r} in {PROTO}'s METHOD codes table is not a decimal number")
        elif meth["wire"] is not None and int(code_s) != meth["wire"]:
            say(f"{lab}: WIRE {meth['wire']} in {DEF}, code {code_s} in {PROTO}'s METHOD codes table")
        if meth["family"] and fam != meth["family"]:
            say(f"{lab}: family {fam!r} in {PROTO}'s METHOD codes table, {meth['family']!r} by its FLAGS in {DEF}")
        links = re.findall(r"\[[^\]]*\]\(([^)\s]+)\)", docs)
        if len(links) != 1:
            say(f"{lab}: docs cell {docs!r} in {PROTO}'s METHOD codes table holds {len(links)} links, not 1"); continue
        target = links[0]
        path, _, anchor = target.partition("#")
        if re.match(r"^[a-z]+:", path) or path.startswith("/") or not path:
            say(f"{lab}: docs link {target} in {PROTO} is not a relative path to a page"); continue
        rel = os.path.normpath(os.path.join(docdir, path))
        full = os.path.join(root, rel)
        if not os.path.isfile(full):
            say(f"{lab}: docs link {target} in {PROTO}: {rel} does not exist"); continue
        with open(full, encoding="utf-8") as fh: page = fh.read()
        text = page
        if anchor:
            a = anchors(page)
            if anchor not in a:
                say(f"{lab}: docs link {target} in {PROTO}: {rel} has no heading #{anchor}"); continue
            s, e = a[anchor]
            text = "\n".join(page.split("\n")[s:e])
        if not name_re(n).search(text):
            say(f"{lab}: docs link {target} in {PROTO}: {rel}{' section #' + anchor if anchor else ''} does not mention {n}")
    for meth in methods:
        if meth["name"] and meth["name"] not in seen:
            say(f"{meth['label']}: no row in {PROTO}'s METHOD codes table")
    return len(methods)


n = 0
try:
    n = main()
except Missing:
    pass
except Exception:
    traceback.print_exc()
    print("registry: the check could not run", file=sys.stderr)
    sys.exit(2)
if problems:
    print("\n".join(problems))
    sys.exit(1)
print(f"registry: {n} methods, names, entries, config defaults, README, bench, protocol table and docs pages consistent")
PY
