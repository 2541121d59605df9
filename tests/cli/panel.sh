#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of `qshade-panel` on the simulated panel, QSPD dumps and the Linux error
# paths that a host without SPI/GPIO can show (QS_PANEL=build/san/qshade-panel).
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=${QS_PANEL:-build/qshade-panel}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "panel-cli: FAIL: $*"; }
expect_rc() { # expect_rc RC DESC -- cmd...   (no hang: 60 s at most)
  local want=$1 desc=$2; shift 3
  timeout 60 "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" = "$want" ]; then ok; else bad "$desc: exit $rc, wanted $want"; cat "$tmp/out" "$tmp/err"; fi
}
expect_out() { grep -qE -e "$1" "$tmp/out" && ok || { bad "$2: stdout lacks /$1/:"; cat "$tmp/out"; }; }
expect_err() { grep -qE -e "$1" "$tmp/err" && ok || { bad "$2: stderr lacks /$1/:"; cat "$tmp/err"; }; }
is_png() { [ "$(head -c 4 "$1" | od -An -tx1 | tr -d ' ')" = 89504e47 ]; }

# the simulated glass equals the framebuffer render: every module, a few rotations and bands
for p in st7789:240x320 st7789:240x240 st7789:135x240 ili9341:240x320 gc9a01:240x240; do
  for r in 0 90 270; do
    expect_rc 0 "$p rot $r" -- "$bin" --panel "$p" --rotate "$r" --pattern --sim "$tmp/p.png" --check --band 7
    expect_out "^check: glass equals the framebuffer render \(0 of" "$p rot $r check"
    expect_out ", 0 protocol errors, HAL misuse 0x0" "$p rot $r protocol"
  done
done
is_png "$tmp/p.png" && ok || bad "p.png is not a PNG"
# a mesh with every buffering mode, mirrored, several frames
for b in 1 2; do
  expect_rc 0 "torus buffers $b" -- "$bin" --panel st7789:135x240 --rotate 180 --mirror xy --mesh torus \
    --method phong --buffers "$b" --band 16 --frames 3 --sim "$tmp/t$b.png" --check
  expect_out "^check: glass equals" "torus buffers $b check"
done
cmp -s "$tmp/t1.png" "$tmp/t2.png" && ok || bad "one and two buffers give different glass"
# the measurement lines
expect_rc 0 "fps" -- "$bin" --panel st7789:240x320 --pattern --sim "$tmp/f.png" --fps --frames 5 --band 16 --hz 62500000
expect_out "^frame 0: 153611 bytes, 25 HAL writes" "first frame line"
expect_out "^per frame \(from frame 1\): 153601 bytes, 21.0 HAL writes, 41.0 spidev transfers \(bufsiz 4096\), 20 bands of 16 rows" "per-frame line"
expect_out "^link: 19.66 ms/frame at 62500000 Hz = 50.9 fps at most" "link line"
expect_out "^RAM: 2 x 7680 B band buffers \(16 rows\)" "RAM line"

# dumps: the QSPD stream replays into the same glass; the raw file holds exactly the bytes
expect_rc 0 "dump" -- "$bin" --panel ili9341:240x320 --rotate 90 --pattern --sim "$tmp/a.png" --dump "$tmp/a.qspd" --mosi "$tmp/a.bin"
n=$(sed -nE 's/^sim: ([0-9]+) bytes.*/\1/p' "$tmp/out")
[ -n "$n" ] && [ "$(stat -c %s "$tmp/a.bin")" = "$n" ] && ok || bad "mosi file size $(stat -c %s "$tmp/a.bin") != $n bytes sent"
expect_rc 0 "decode" -- "$bin" --decode "$tmp/a.qspd" --panel ili9341:240x320 --rotate 90 --sim "$tmp/b.png"
expect_out "^decode: $n bytes, [0-9]+ commands, 76800 pixels, 0 protocol errors" "decode line"
cmp -s "$tmp/a.png" "$tmp/b.png" && ok || bad "decoded dump differs from the live simulated glass"
expect_rc 1 "decode raw" -- "$bin" --decode "$tmp/a.bin" --panel ili9341:240x320 --sim "$tmp/c.png"
expect_err "not a QSPD dump" "decode raw message"

# usage and value errors
expect_rc 2 "no panel" -- "$bin" --pattern --sim "$tmp/x.png"
expect_rc 2 "unknown panel" -- "$bin" --panel st7789:100x100 --pattern --sim "$tmp/x.png"
expect_err "--panel 'st7789:100x100': unknown panel; want one of: st7789:240x320" "unknown panel message"
expect_rc 2 "bad --sim extension" -- "$bin" --panel st7789:240x320 --pattern --sim "$tmp/x.jpg"
expect_err "--sim '.*x.jpg': want an image file name ending in .png or .ppm" "bad --sim extension named"
[ ! -s "$tmp/out" ] && ok || bad "bad --sim extension: the panel ran before refusing it"
expect_rc 2 "bad mirror" -- "$bin" --panel st7789:240x320 --pattern --sim "$tmp/x.png" --mirror z
expect_err "--mirror 'z': unknown mirroring; want one of: none x y xy" "bad mirror named"
expect_rc 2 "bad rotate" -- "$bin" --panel st7789:240x320 --rotate 45 --pattern --sim "$tmp/x.png"
expect_rc 2 "bad method" -- "$bin" --panel st7789:240x320 --mesh torus --method nope --sim "$tmp/x.png"
expect_rc 2 "mesh and pattern" -- "$bin" --panel st7789:240x320 --mesh torus --pattern --sim "$tmp/x.png"
expect_rc 2 "real panel without --dc" -- "$bin" --panel st7789:240x320 --pattern --spi /dev/spidev0.0 --gpiochip gpiochip0
expect_rc 1 "missing mesh" -- "$bin" --panel st7789:240x320 --mesh /nonexistent.obj --sim "$tmp/x.png"
expect_rc 1 "unwritable png" -- "$bin" --panel st7789:240x320 --pattern --sim /nonexistent/dir/x.png

# real-hardware error paths this host can show: clear messages, exit 1, no hang
expect_rc 1 "missing spidev" -- "$bin" --panel st7789:240x320 --pattern --spi /dev/spidev9.9 --gpiochip gpiochip0 --dc 25
expect_err "^qshade-panel: /dev/spidev9.9: No such file or directory \(no such SPI device" "missing spidev message"
expect_rc 1 "not a spidev" -- "$bin" --panel st7789:240x320 --pattern --spi /dev/null --gpiochip gpiochip0 --dc 25
expect_err "^qshade-panel: /dev/null: SPI setup ioctl failed" "not-a-spidev message"
expect_rc 1 "regular file" -- "$bin" --panel st7789:240x320 --pattern --spi "$tmp/a.bin" --gpiochip gpiochip0 --dc 25
expect_err "not a character device" "regular file message"

echo "panel-cli: $pass passed, $fail failed"
[ $fail = 0 ]
