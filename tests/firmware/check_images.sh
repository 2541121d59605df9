#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The freestanding proof for every firmware target (tests/freestanding/check.sh's check, applied
# to the linked images and the libraries of every target):
#  - images (*.elf): no soft-float helper (__aeabi_f*, __aeabi_d*, __*sf*, __*df*) and no heap
#    (malloc, free, calloc, realloc, sbrk) linked in;
#  - libraries (*.a): every symbol the library needs from outside is a compiler helper (__*,
#    from libgcc): no libc call (memcpy, memset, ...), no heap, no float helper.
#   check_images.sh FILE...
set -euo pipefail
fail=0 n_elf=0 n_lib=0
forbidden='^(__aeabi_[fd]|__.*[sd]f[0-9]?(i|si|di)?[0-9]?$|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord|fix|fixuns|float|floatun|extend|trunc)[sdt]f|_?(malloc|free|calloc|realloc|_?sbrk)$)'
for f in "$@"; do
  case $f in */rv32/*) nm=riscv64-unknown-elf-nm ;; *) nm=arm-none-eabi-nm ;; esac
  case $f in
    *.a)
      n_lib=$((n_lib + 1))
      need=$(comm -23 <("$nm" -u "$f" 2>/dev/null | awk 'NF && $NF !~ /:$/ {print $NF}' | sort -u) \
                      <("$nm" --defined-only "$f" 2>/dev/null | awk 'NF == 3 {print $3}' | sort -u))
      bad=$(echo "$need" | grep -Ev '^(__|$)' || true)
      bad+=$(echo "$need" | grep -E "$forbidden" || true)
      [ -z "$bad" ] || { echo "check-images: $f needs symbols outside libgcc:" $bad; fail=1; } ;;
    *)
      n_elf=$((n_elf + 1))
      bad=$("$nm" "$f" | awk '{print $NF}' | grep -E "$forbidden" || true)
      [ -z "$bad" ] || { echo "check-images: $f: forbidden symbols:" $bad; fail=1; } ;;
  esac
done
[ $fail = 0 ] && echo "check-images: OK: $n_elf images without float helpers or heap, $n_lib libraries needing nothing but libgcc"
exit $fail
