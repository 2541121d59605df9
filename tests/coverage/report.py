#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""docs/coverage.md from gcovr's JSON output (make coverage).

    report.py O1_SUMMARY SRC_SUMMARY SRC_COV UNCOVERED_TXT > docs/coverage.md

O1_SUMMARY   gcovr --json-summary of build/cov (-O1, every inlined copy counted)
SRC_SUMMARY  gcovr --json-summary of build/cov-src (-O0, no inlining: each source branch once)
SRC_COV      gcovr --json (per line) of build/cov-src: the uncovered lines
UNCOVERED_TXT the explanations, one per uncovered line (format below)

Writes the report to stdout. Exits 1, listing them on stderr (and in the report), when a line
of firmware/ is uncovered in SRC_COV without an explanation, or an explanation matches no
uncovered line (stale), or UNCOVERED_TXT has a malformed entry.

UNCOVERED_TXT: '#' starts a comment line; an entry is

    firmware/path.c:LINE | trimmed source text of the line | kind | reason

LINE is a hint only: an entry matches an uncovered line of the same file whose trimmed text
is equal, so the file stays valid when lines shift. Where one file has several uncovered
lines of the same text, the entries with that text are paired with them in line order. kind
is one word (see KINDS)."""
import json
import sys

LINE_TARGET, BRANCH_TARGET = 95.0, 90.0
KINDS = {
    "defensive": "a check or a default: branch behind a validation that already ran (the value "
                 "cannot be bad there)",
    "config": "reachable only in a configuration the unit tests do not build",
    "dead": "unreachable, with the proof in the reason (kept: removing it would change the firmware)",
    "safety-net": "a fallback for a case the analysis says cannot occur, without a full proof; no "
                  "test input reaches it",
}


def pct(covered, total):
    return 100.0 * covered / total if total else 100.0


def fmt_pct(covered, total):
    return "%.1f" % pct(covered, total) if total else "-"


def load(path):
    with open(path) as f:
        return json.load(f)


def uncovered_lines(cov):
    """[(file, line, trimmed text)] of every executable line with count 0."""
    out = []
    for f in cov["files"]:
        name = f["file"]
        if not name.startswith("firmware/"):
            continue
        missing = [l["line_number"] for l in f["lines"]
                   if not l.get("gcovr/noncode") and not l.get("gcovr/excluded") and l["count"] == 0]
        if not missing:
            continue
        with open(name) as src:
            text = src.read().split("\n")
        for n in sorted(missing):
            out.append((name, n, text[n - 1].strip() if n <= len(text) else ""))
    return out


def parse_explanations(path):
    """[(file, hint line or None, text, kind, reason, line number in path)], [errors]"""
    entries, errors = [], []
    with open(path) as f:
        for no, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = [p.strip() for p in line.split(" | ")]
            if len(parts) != 4 or not all(parts):
                errors.append("%s:%d: want 'file:LINE | text | kind | reason'" % (path, no))
                continue
            loc, text, kind, reason = parts
            fname, hint = loc, None
            if ":" in loc:
                fname, h = loc.rsplit(":", 1)
                if not h.isdigit():
                    errors.append("%s:%d: bad line number %r" % (path, no, h))
                    continue
                hint = int(h)
            if kind not in KINDS:
                errors.append("%s:%d: unknown kind %r (one of %s)" % (path, no, kind, ", ".join(KINDS)))
                continue
            entries.append((fname, hint, text, kind, reason, no))
    return entries, errors


def match(lines, entries):
    """Pair uncovered lines with explanations by (file, text), in line order within a group.
    Returns (matched [(file, line, text, kind, reason)], unexplained lines, stale entries)."""
    groups = {}
    for ln in lines:
        groups.setdefault((ln[0], ln[2]), [[], []])[0].append(ln)
    stale = []
    for e in entries:
        key = (e[0], e[2])
        if key in groups:
            groups[key][1].append(e)
        else:
            stale.append(e)
    matched, unexplained = [], []
    for key, (ls, es) in groups.items():
        ls.sort(key=lambda l: l[1])
        es.sort(key=lambda e: (e[1] if e[1] is not None else 0, e[5]))
        for i, l in enumerate(ls):
            if i < len(es):
                matched.append((l[0], l[1], l[2], es[i][3], es[i][4]))
            else:
                unexplained.append(l)
        stale.extend(es[len(ls):])
    matched.sort(key=lambda m: (m[0], m[1]))
    unexplained.sort(key=lambda l: (l[0], l[1]))
    stale.sort(key=lambda e: e[5])
    return matched, unexplained, stale


def md_code(s):
    s = s.replace("|", "\\|")
    return "`%s`" % s if "`" not in s else "<code>%s</code>" % s


def main(argv):
    if len(argv) != 5:
        sys.stderr.write(__doc__)
        return 2
    o1, src, cov, expl_path = load(argv[1]), load(argv[2]), load(argv[3]), argv[4]
    lines = uncovered_lines(cov)
    entries, errors = parse_explanations(expl_path)
    matched, unexplained, stale = match(lines, entries)

    o1_files = {f["filename"]: f for f in o1["files"]}
    src_files = {f["filename"]: f for f in src["files"]}
    names = sorted(set(o1_files) | set(src_files))
    out = []
    w = out.append
    w("# Coverage of firmware/ by the unit tests\n")
    w("Generated by `make coverage` (`tests/coverage/`: gcc `--coverage`, gcovr, `report.py`): every unit "
      "test of `tests/unit/` run once against two builds of the firmware; branches that gcc marks "
      "unreachable excluded. The HTML report with every line is `build/cov/index.html`. Fuzzing, the CLI "
      "and firmware tests are not counted here.\n")
    w("| build | lines | branches |\n|---|---:|---:|")
    for label, s in (("per source branch: `build/cov-src`, -O0, no inlining", src),
                     ("per inlined copy: `build/cov`, -O1 as shipped", o1)):
        lc, lt, bc, bt = s["line_covered"], s["line_total"], s["branch_covered"], s["branch_total"]
        w("| %s | **%.1f %%** (%d of %d) | **%.1f %%** (%d of %d) |" % (label, pct(lc, lt), lc, lt, pct(bc, bt), bc, bt))
    w("| target | %.0f %% | %.0f %% (per source branch) |\n" % (LINE_TARGET, BRANCH_TARGET))

    w("## How to read the two branch figures\n")
    w("gcc counts a branch once per copy of the code it emits. The span kernels (`shade/kernel/span.h`, "
      "`fb/pack.h`) are `always_inline` and instantiated per method, format class, depth test and dither, "
      "and phong-pair's loops once per format: at -O1 (`build/cov`) a copy that no test reaches (one "
      "format x depth x dither x tier combination) leaves all its branches uncovered, even where the same "
      "source branch is taken in other copies, and gcc keeps or folds branches of each copy differently. "
      "That figure measures how many of the shipped instantiations ran, not how much of the source was "
      "tested. `build/cov-src` compiles the same sources at -O0 with `-fno-inline` and `always_inline` "
      "turned into `noinline`, so every source branch exists once: that is the figure the targets apply "
      "to. Line coverage is per source line in both and nearly equal.\n")

    w("## Per file\n")
    w("Lines and the first branch column are per source (`build/cov-src`); the last column counts the "
      "inlined copies at -O1.\n")
    w("| file | lines | line % | branches | branch % | -O1 branches | -O1 branch % |\n"
      "|---|---:|---:|---:|---:|---:|---:|")
    low = []
    for n in names:
        s, o = src_files.get(n), o1_files.get(n)
        sl = (s["line_covered"], s["line_total"]) if s else (0, 0)
        sb = (s["branch_covered"], s["branch_total"]) if s else (0, 0)
        ob = (o["branch_covered"], o["branch_total"]) if o else (0, 0)
        w("| `%s` | %d / %d | %s | %d / %d | %s | %d / %d | %s |" % (
            n, sl[0], sl[1], fmt_pct(*sl), sb[0], sb[1], fmt_pct(*sb), ob[0], ob[1], fmt_pct(*ob)))
        why = []
        if sl[1] and pct(*sl) < LINE_TARGET:
            why.append("lines %.1f %%" % pct(*sl))
        if sb[1] and pct(*sb) < BRANCH_TARGET:
            why.append("branches %.1f %%" % pct(*sb))
        if why:
            low.append((n, why))

    w("\n## Uncovered lines\n")
    w("Every line of `firmware/` that no unit test executes in `build/cov-src`, with the reason from "
      "`tests/coverage/uncovered.txt` (matched on the file and the line's text; `report.py` fails on an "
      "unexplained line and on an explanation that matches none). Kinds:\n")
    for k, d in KINDS.items():
        n = sum(1 for m in matched if m[3] == k)
        w("- **%s** (%d): %s." % (k, n, d))
    w("")
    if matched:
        w("| line | source | kind | reason |\n|---|---|---|---|")
        for f, n, text, kind, reason in matched:
            w("| `%s:%d` | %s | %s | %s |" % (f, n, md_code(text), kind, reason.replace("|", "\\|")))
    else:
        w("None.")
    if unexplained or stale or errors:
        w("\n**Not explained** (`make coverage` fails until `tests/coverage/uncovered.txt` is updated):\n")
        for f, n, text in unexplained:
            w("- uncovered, no reason: `%s:%d` %s" % (f, n, md_code(text)))
        for e in stale:
            w("- stale reason (no such uncovered line): `%s:%s` %s" % (e[0], e[1] if e[1] is not None else "?", md_code(e[2])))
        for e in errors:
            w("- %s" % e)

    w("\n## Below a target\n")
    if not low:
        w("None: every file reaches %.0f %% of its lines and %.0f %% of its source branches." % (LINE_TARGET, BRANCH_TARGET))
    else:
        w("Per source (`build/cov-src`); the lines they miss are explained above, the branches are "
          "mostly the other side of a defensive check or a clamp:\n")
        for n, why in low:
            w("- `%s`: %s" % (n, ", ".join(why)))
    o1_low = sum(1 for n in names if n in o1_files and o1_files[n]["branch_total"]
                 and pct(o1_files[n]["branch_covered"], o1_files[n]["branch_total"]) < BRANCH_TARGET)
    w("\nAt -O1, counting inlined copies, %d files are below %.0f %% of their branches (see above why "
      "that figure is not the target's)." % (o1_low, BRANCH_TARGET))
    print("\n".join(out))

    if unexplained or stale or errors:
        for f, n, text in unexplained:
            sys.stderr.write("coverage: uncovered and unexplained: %s:%d: %s\n" % (f, n, text))
        for e in stale:
            sys.stderr.write("coverage: stale explanation (%s:%d): %s:%s | %s\n" % (expl_path, e[5], e[0], e[1], e[2]))
        for e in errors:
            sys.stderr.write("coverage: %s\n" % e)
        sys.stderr.write("coverage: update %s\n" % expl_path)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
