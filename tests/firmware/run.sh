#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# firmware-test: run the test images under QEMU and compare with the host build.
#   run.sh OUT_DIR HOST_PROGRAM name:elf:qemu-system:machine:set ...
# set: full (the whole list), small (the micro:bit list: no sphere-bench), fault (the fault
# image: must print "FAULT" and exit with status 3), self (an image that checks itself, the
# HAL image: exit 0, no FAIL line, a last line "end N 0" with N its "ok" lines), stm32 (the STM32
# panel image on netduinoplus2: as self, and the plugin OUT_DIR/qshade-mmio.so counts the CPU's
# stores to SPI1 DR: one byte-wide device store per byte the image reports, plus its one bare
# store). The semihosting text of each run goes to
# OUT_DIR/run/NAME.txt (a chardev, so QEMU's own messages cannot mix in); "info" lines (stack
# high-water mark) are reported, not compared. Every other line must equal the host program's
# list, the image must exit 0 (SYS_EXIT_EXTENDED carries the status), and a run longer than
# FWT_TIMEOUT seconds (default 60) is cut and fails.
set -uo pipefail
out=$1 host=$2
shift 2
dir=$out/run
mkdir -p "$dir"
if ! "$host" --check >"$dir/host-full.txt"; then
  echo "firmware-test: the host program failed (its checks or its list): $host --check"; exit 1
fi
"$host" --small >"$dir/host-small.txt" || { echo "firmware-test: $host --small failed"; exit 1; }
fail=0
t_all=$(date +%s%N)
for spec in "$@"; do
  IFS=: read -r name elf qemu machine set <<<"$spec"
  extra=()
  case $qemu in *riscv*) extra=(-bios none) ;; esac
  [ "$set" = stm32 ] && rm -f "$dir/$name.mmio" && extra+=(-plugin "$out/qshade-mmio.so,addr=0x4001300c,out=$dir/$name.mmio")
  log=$dir/$name.txt
  rm -f "$log"
  t0=$(date +%s%N)
  timeout "${FWT_TIMEOUT:-60}" "$qemu" -M "$machine" "${extra[@]}" -nographic -monitor none -serial none \
    -chardev "file,id=sh0,path=$log" -semihosting-config enable=on,target=native,chardev=sh0 \
    -kernel "$elf" >"$dir/$name.qemu" 2>&1
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  [ -f "$log" ] || : >"$log"
  if [ $rc = 124 ]; then
    echo "firmware-test: FAIL $name: timeout after ${FWT_TIMEOUT:-60} s (hang?); output in $log"; fail=1; continue
  fi
  case $set in
    fault)
      if [ $rc = 3 ] && grep -q '^FAULT ' "$log"; then
        echo "firmware-test: ok   $name ($machine): fault reported, exit status 3: $(grep '^FAULT ' "$log")"
      else
        echo "firmware-test: FAIL $name ($machine): expected a FAULT line and exit status 3, got status $rc"; fail=1
      fi
      continue ;;
    self|stm32) # the image checks itself (image_hal.c): exit 0, no FAIL line, its "end N 0" line
      n=$(grep -c '^ok ' "$log"); end=$(grep '^end ' "$log" || true)
      dr=
      if [ "$set" = stm32 ]; then # the image's byte count against the stores QEMU saw at SPI1 DR
        bytes=$(sed -n 's/^info .* bytes \([0-9]*\) .*/\1/p' "$log")
        read -r _ st _ io _ b1 <"$dir/$name.mmio" 2>/dev/null || st=
        if [ -n "$bytes" ] && [ "$st" = $((bytes + 1)) ] && [ "$io" = "$st" ] && [ "$b1" = "$st" ]; then
          dr=", SPI1 DR: $st byte stores reached the device model = the $bytes bytes the driver handed to the HAL + 1 probe"
        else
          echo "firmware-test: FAIL $name ($machine): SPI1 DR stores '$st' (io '$io', byte-wide '$b1'), image bytes '$bytes' + 1"; fail=1; continue
        fi
      fi
      if [ $rc = 0 ] && ! grep -q '^FAIL' "$log" && [ "$end" = "end $n 0" ]; then
        echo "firmware-test: ok   $name ($machine): $n checks passed$dr, ${ms} ms"
      else
        echo "firmware-test: FAIL $name ($machine): exit status $rc; $(grep -m3 -E '^(FAIL|FAULT)' "$log" | tr '\n' ' ')"; fail=1
      fi
      continue ;;
    small) want=$dir/host-small.txt ;;
    *) want=$dir/host-full.txt ;;
  esac
  grep -v '^info ' "$log" >"$dir/$name.cmp"
  n=$(grep -vc '^end ' "$want")
  if [ $rc != 0 ]; then
    echo "firmware-test: FAIL $name ($machine): exit status $rc; $(grep -m3 -E '^(FAIL|FAULT)' "$log" | tr '\n' ' ')"; fail=1
  elif ! cmp -s "$dir/$name.cmp" "$want"; then
    echo "firmware-test: FAIL $name ($machine): checksums differ from the host's:"
    diff "$want" "$dir/$name.cmp" | head -10; fail=1
  else
    echo "firmware-test: ok   $name ($machine): $n checksums equal the host's, ${ms} ms, $(grep '^info stack' "$log" | sed 's/^info //')"
  fi
done
echo "firmware-test: $([ $fail = 0 ] && echo "all runs passed" || echo FAILED) ($((($(date +%s%N) - t_all) / 1000000)) ms)"
exit $fail
