#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Layering check for firmware/: every #include must stay within its own module or go down the
# order declared in modules.txt, form no cycle, and name a file that exists in the tree; the
# umbrella header (firmware/include/qshade.h, module "umbrella") includes every public header
# but those declared umbrella-skip. System headers: stdint, stddef, stdbool, limits; a compiler's
# ISA intrinsics header only inside its per-ISA folder (<arm_neon.h> under .../neon/,
# <arm_mve.h> under .../helium/).
# Usage: check.sh [ROOT]   (default: this checkout). Exit 0 and a summary line, or 1 and one
# line per offence. The order comes from ROOT/tests/layering/modules.txt (or the one beside this
# script), so a planted tree is judged by its own declaration.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "${1:-$here/../..}" && pwd)
mods=$root/tests/layering/modules.txt
[ -f "$mods" ] || mods=$here/modules.txt
exec python3 - "$root" "$mods" <<'PY'
import os, re, sys

root, mods_file = sys.argv[1:]
SYSTEM = {"stdint.h", "stddef.h", "stdbool.h", "limits.h"}  # all firmware may use (README)
# the compiler's ISA intrinsics, each only in the per-ISA folder of its vector kernels
ISA = {"arm_neon.h": "neon", "arm_mve.h": "helium"}
FW, SRC, PUB, CFG = "firmware", "firmware/src", "firmware/include/qshade", "firmware/config"
TOP = "firmware/include"  # the umbrella header's folder
SEARCH = ["firmware/include", CFG]  # the compiler's -I paths, after the includer's folder

rank, folder, header, skip = {}, {}, {}, set()
for line in open(mods_file):
    w = line.split("#", 1)[0].split()
    if len(w) == 1: rank[w[0]] = len(rank); folder[w[0]] = w[0]
    elif len(w) == 3 and w[0] == "folder": folder[w[1]] = w[2]
    elif len(w) == 3 and w[0] == "header": header[w[1]] = w[2]
    elif len(w) == 2 and w[0] == "umbrella-skip": skip.add(w[1])
    elif w: sys.exit(f"{mods_file}: cannot read line: {line.strip()}")
for name, m in list(folder.items()) + list(header.items()):
    if m not in rank: sys.exit(f"{mods_file}: {name} maps to undeclared module {m}")

bad = []
def module(path):  # None: a file the declaration does not place
    parts = path.split("/")
    if path.startswith(SRC + "/"): return folder.get(parts[2]) if len(parts) > 3 else None
    if path.startswith(PUB + "/"): return header.get(parts[3])
    if os.path.dirname(path) == TOP: return header.get(parts[2])
    if path.startswith(CFG + "/"): return "config"
    return None

files = sorted(os.path.relpath(os.path.join(d, f), root)
               for top in (SRC, PUB, CFG) for d, _, fs in os.walk(os.path.join(root, top))
               for f in fs if f.endswith((".c", ".h")))
files += sorted(os.path.join(TOP, f) for f in os.listdir(os.path.join(root, TOP))
                if f.endswith(".h") and os.path.isfile(os.path.join(root, TOP, f)))

def resolve(f, name, quoted):
    dirs = ([os.path.dirname(f)] if quoted else []) + SEARCH
    for d in dirs:
        p = os.path.normpath(os.path.join(d, name))
        if os.path.isfile(os.path.join(root, p)): return p
    return None

edges, n_inc = {f: [] for f in files}, 0
INC = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
for f in files:  # grows: an included fragment (such as an X-macro .def) is scanned too
    for ln, text in enumerate(open(os.path.join(root, f), errors="replace"), 1):
        m = INC.match(text)
        if not m: continue  # also skips computed includes (#include QS_CONFIG_FILE)
        n_inc += 1
        quoted, name = m.group(1) == '"', m.group(2)
        shown = name if quoted else f"<{name}>"
        if not quoted and name in SYSTEM: continue
        if not quoted and name in ISA and f"/{ISA[name]}/" in f: continue
        t = resolve(f, name, quoted)
        if t is None:
            why = "" if quoted else " and is not an allowed system header"
            bad.append(f"{f}:{ln}: includes {shown}, which does not exist in the tree{why}"); continue
        if not t.startswith(FW + "/"):
            bad.append(f"{f}:{ln}: includes {shown} ({t}), outside firmware/"); continue
        if t not in edges: edges[t] = []; files.append(t)
        edges[f].append((t, ln))
        me, it = module(f), module(t)
        if me in rank and it in rank and rank[it] > rank[me]:
            bad.append(f"{f}:{ln}: includes {shown} (module {it}) above its own module {me}")
for f in files:
    if module(f) is None:
        what = f"folder {f.split('/')[2]}" if f.count("/") > 2 and f.startswith(SRC) else "file"
        bad.append(f"{f}: {what} not declared in {os.path.relpath(mods_file, root)}")

# the umbrella: every public header but the skipped ones, directly
for f in files:
    if module(f) != "umbrella" or os.path.dirname(f) != TOP: continue
    got = {t for t, _ in edges.get(f, [])}
    for h in sorted(os.listdir(os.path.join(root, PUB))):
        if h.endswith(".h") and h not in skip and os.path.join(PUB, h) not in got:
            bad.append(f"{f}: does not include qshade/{h} (the umbrella includes every public header)")

state, stack, seen = {}, [], set()  # depth-first search; an edge back into the stack closes a cycle
def visit(f):
    state[f] = 1; stack.append(f)
    for t, ln in edges.get(f, []):
        if state.get(t) == 1:
            cyc = stack[stack.index(t):]
            if frozenset(cyc) not in seen:
                seen.add(frozenset(cyc))
                bad.append(f"{f}:{ln}: include cycle: {' -> '.join(cyc + [t])}")
        elif t not in state: visit(t)
    stack.pop(); state[f] = 2
sys.setrecursionlimit(10000)
for f in files:
    if f not in state: visit(f)

if bad:
    print("\n".join(bad)); sys.exit(1)
print(f"layering: {len(files)} files, {n_inc} includes, order ok, no cycles")
PY
