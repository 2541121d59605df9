#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Every source file of the repository (C, headers, assembly, linker scripts, C++, shell, make,
# python, gnuplot, CMake) carries `SPDX-License-Identifier: MIT` in its first three lines; the
# test-only Linux kernel module in tests/kernel/module/ is GPL-2.0 (the kernel's GPL-only
# symbols need it) and says so the same way.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v git >/dev/null && git rev-parse --git-dir >/dev/null 2>&1 || { echo "spdx: skipped: not a git checkout"; exit 0; } # .git is a file in a worktree
bad=0 n=0
while IFS= read -r f; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    want=MIT
    case "$f" in tests/kernel/module/*) want=GPL-2.0 ;; esac
    head -3 "$f" | grep -q "SPDX-License-Identifier: $want" || { echo "spdx: $f: no SPDX-License-Identifier: $want line at the top"; bad=1; }
done < <(git ls-files | grep -E '(\.(c|h|S|ld|def|cpp|sh|mk|py|gp)|(^|/)(Makefile|CMakeLists\.txt|Kbuild))$|^\.ci/run$|^tests/kernel/guest/init$')
[ $bad = 0 ] || exit 1
echo "spdx: $n source files, each with its SPDX line"
