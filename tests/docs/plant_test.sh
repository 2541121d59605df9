#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Shows protocol_tables.sh can fail: on a copy of docs/ and firmware/ it must pass clean, then
# reject each planted fault (one per copy: a code changed in a header or in the doc, a code
# added to a header, an err changed in the source) with exit 1 and a first line naming it.
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/clean/docs" "$tmp/clean/firmware/src" "$tmp/clean/tests" &&
  cp docs/protocol.md "$tmp/clean/docs/" && cp -r firmware/include firmware/config "$tmp/clean/firmware/" &&
  cp -r firmware/src/proto "$tmp/clean/firmware/src/" && cp -r tests/docs tests/lib "$tmp/clean/tests/"
check() { bash "$1/tests/docs/protocol_tables.sh" "$1"; }

fail=0
if check "$tmp/clean" >"$tmp/clean.log" 2>&1; then
  echo "plant-test: clean copy: $(cat "$tmp/clean.log")"
else
  echo "plant-test: FAILED: the clean copy does not pass:"; cat "$tmp/clean.log"; exit 1
fi

# edit DIR FILE OLD NEW: replace the one occurrence of OLD; fails when OLD is not there exactly
# once, so a plant that no longer applies is reported, not passed
edit() {
  python3 - "$1/$2" "$3" "$4" <<'PY'
import sys
path, old, new = sys.argv[1:]
s = open(path, encoding="utf-8").read()
if s.count(old) != 1: sys.exit(f"plant: {path}: {old!r} found {s.count(old)} times, not once")
open(path, "w", encoding="utf-8").write(s.replace(old, new))
PY
}
H=firmware/include/qshade
# NAME~FILE~OLD~NEW~words the first problem line must contain (NEW: printf %b escapes)
plants=(
  "err code changed in err.h~$H/err.h~QS_ERANGE = 2,~QS_ERANGE = 9,~QS_ERANGE"
  "err code added to err.h~$H/err.h~QS_EAUTH = 8 ~QS_EAUTH = 8, QS_ENEW = 9 ~QS_ENEW"
  "reason code changed in proto.h~$H/proto.h~QS_PROTO_R_FRAME_COUNT = 25,~QS_PROTO_R_FRAME_COUNT = 26,~FRAME_COUNT"
  "transport reason added to isotp.h~$H/isotp.h~    QS_ISOTP_R_COUNT~    QS_ISOTP_R_NEW = 19,\n    QS_ISOTP_R_COUNT~transport"
  "METHOD codes swapped in methods.def~$H/methods.def~PHONG_BISECT,       10,~PHONG_BISECT,       11,~phong-bisect"
  "err of a reason changed in proto.c~firmware/src/proto/proto.c~QS_PROTO_R_MESH_SIZE, QS_ENOSPC)~QS_PROTO_R_MESH_SIZE, QS_ERANGE)~MESH_SIZE"
  "qs_err row changed in the doc~docs/protocol.md~| 3 | \`QS_ENOSPC\` |~| 4 | \`QS_ENOSPC\` |~QS_ENOSPC"
  "reason row changed in the doc~docs/protocol.md~| 17 | MESH_CRC |~| 18 | MESH_CRC |~MESH_CRC"
  "transport row changed in the doc~docs/protocol.md~| 0x4D | isotp:TIMEOUT_BS | 13 |~| 0x4D | isotp:TIMEOUT_BS | 14 |~TIMEOUT_BS"
  "TRI of a phong method marked accepted~docs/protocol.md~| 10 | phong-bisect | refused~| 10 | phong-bisect | accepted~phong-bisect"
  "constant changed in the doc~docs/protocol.md~\`QS_CFG_PROTO_REPLY_MAX\` = 192 bytes: the whole~\`QS_CFG_PROTO_REPLY_MAX\` = 190 bytes: the whole~QS_CFG_PROTO_REPLY_MAX"
)
n=0
for p in "${plants[@]}"; do
  IFS='~' read -r name file old new want <<<"$p"
  n=$((n + 1)); d="$tmp/p$n"
  cp -r "$tmp/clean" "$d"
  edit "$d" "$file" "$old" "$(printf '%b' "$new")" || { echo "plant-test: FAILED: plant '$name' does not apply"; fail=1; continue; }
  check "$d" >"$d.log" 2>&1; rc=$?
  first=$(head -1 "$d.log")
  if [ $rc = 1 ] && [[ $first == *"$want"* ]]; then
    echo "plant-test: ok   $name -> ${first#protocol-tables: }"
  else
    echo "plant-test: FAILED: $name: exit $rc, first line: $first (want exit 1 and '$want')"; fail=1
  fi
done
[ $fail = 0 ] && echo "plant-test: protocol_tables.sh refused all $n planted faults"
exit $fail
