#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# An outside project adopts qshade: the root CMakeLists.txt builds and installs it into a temp
# prefix; examples/consumer builds against it with find_package, and again with pkg-config and
# a bare cc; both programs run. Skipped (with the reason) without cmake.
set -euo pipefail
command -v cmake >/dev/null || { echo "consumer: skipped: cmake not installed (apt-get install cmake)"; exit 0; }
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake -S "$root" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release >"$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
cmake --build "$tmp/build" -j2 >>"$tmp/log" 2>&1 || { tail -30 "$tmp/log"; exit 1; }
cmake --install "$tmp/build" --prefix "$tmp/prefix" >>"$tmp/log" 2>&1 || { tail -30 "$tmp/log"; exit 1; }
cmake -S "$root/examples/consumer" -B "$tmp/cons" -DCMAKE_PREFIX_PATH="$tmp/prefix" >>"$tmp/log" 2>&1 || { tail -30 "$tmp/log"; exit 1; }
cmake --build "$tmp/cons" >>"$tmp/log" 2>&1 || { tail -30 "$tmp/log"; exit 1; }
"$tmp/cons/consumer"
pc=$(find "$tmp/prefix" -name qshade.pc | head -1)
PKG_CONFIG_PATH=$(dirname "$pc") cc -std=c11 "$root/examples/consumer/main.c" \
    $(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs qshade) -o "$tmp/consumer-pc"
"$tmp/consumer-pc"
echo "consumer: cmake install, find_package and pkg-config builds ran"
