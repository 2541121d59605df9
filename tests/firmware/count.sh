#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Exact instruction counts of the sphere-bench scene under QEMU with the qshade-count plugin.
#   count.sh OUT_DIR PLUGIN.so  NAME:ELF:QEMU_SYSTEM:MACHINE ...
# For each target: runs the count image (image_count.c) with the plugin watching its marker
# functions, the rasterizer's calls of its span callback (spans drawn) and the entries of
# qs_raster_setup (triangles rasterized, per band), pairs the image's notes with the plugin's counts line by line, and
# prints per method (sphere-bench frame 0, RGB565, z-buffer):
#   prepare /vtx   vertex pass (transform, project, light) per mesh vertex (1089)
#   clear /px      colour + depth clear per frame pixel
#   a, b           least-squares fit of the draw count over six sizes 160x120 .. 640x480 (15
#                  bands each): draw = a * px + b * spans + c: a per shaded pixel, b per span
#                  (a triangle's row), fit err its largest relative residual; spans are the
#                  rasterizer's callback calls, so for a method on the fused walker (no call
#                  per span) the fit is draw = a * px + c and b is shown as -
#   v /tri /band   fit over 1, 5, 15, 30, 60 bands at 320x240: draw = d0 + d1 * bands; d1 /
#                  1984 = the cost of visiting a triangle in one more band (band rejection)
#   t /tri         one band at 320x240: (draw - a px - b spans) / triangles drawn: per drawn
#                  triangle (setup, planes, and the culled and outside ones' share)
#   frame          prepare + clears + draws at 320x240 in 15 bands of 16 rows (fits 128 KB
#                  of RAM) and in one band (needs 300 KB), per covered px, and the time at
#                  168 MHz if every instruction took one cycle (a lower bound on Cortex-M4)
#   cmac           AES-128 and AES-CMAC calls (qshade/cmac.h) one by one: instructions per call,
#                  per 16-byte block, and the CMAC's cost per further block (256 vs 64 bytes);
#                  the auth-* rows are qshade/auth.h calls, bytes = their records (the MAC
#                  input is 15 bytes more; auth-crc is refused before any block;
#                  auth-forged2 computes the tag twice, its blocks counted twice); the
#                  node-* rows are qshade/proto.h node calls (handle, take_reply), bytes =
#                  the records, no per-block figure (they do more than AES work)
#   depth          the convex sphere (sphere-bench's vertices, csphere) at 320x240 in 15 bands,
#                  frame 0, with its z-buffer and without one (qs_scene_depth_free): the frame's
#                  instructions (prepare, clears, draws), per covered px, the z-buffered clear
#                  per frame pixel, and what dropping the z-buffer saves
# Writes OUT_DIR/count-table.md, OUT_DIR/cmac-table.md, OUT_DIR/depth-table.md, OUT_DIR/count-raw.md
# (every size and band split) and OUT_DIR/NAME.count (the note / count pairs).
set -euo pipefail
out=$1 plugin=$2
shift 2
mkdir -p "$out"
table="$out/count-table.md"
printf '%s\n%s\n' \
  "| target | method | prepare /vtx | clear /px | a /px | b /span | t /tri | v /tri /band | fit err | 15 bands: insns | /px | ms @168 MHz | 1 band: insns | /px | ms @168 MHz |" \
  "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|" | tee "$table"
printf '%s\n%s\n' "| target | call | bytes | insns | /16 B block | per further block |" \
  "|---|---|---:|---:|---:|---:|" >"$out/cmac-table.md"
printf '%s\n%s\n' "| target | method | z-buffered: insns | /px | clear /frame px | without: insns | /px | saved /px | saved | ms saved @168 MHz |" \
  "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|" >"$out/depth-table.md"
printf '%s\n%s\n' "| target | method | size | bands | prepare | clear | draw | spans | px | tris drawn |" \
  "|---|---|---|---:|---:|---:|---:|---:|---:|---:|" >"$out/count-raw.md"
for spec in "$@"; do
  IFS=: read -r name elf qemu machine <<<"$spec"
  case $qemu in
    *riscv*) nm=riscv64-unknown-elf-nm objdump=riscv64-unknown-elf-objdump extra=(-bios none) ;;
    *) nm=arm-none-eabi-nm objdump=arm-none-eabi-objdump extra=() ;;
  esac
  addr() { "$nm" "$elf" | awk -v s="$1" '$3 == s && !f { print "0x" $1; f = 1 }'; } # no early exit: nm would get SIGPIPE (pipefail)
  # triangles: the raster setups (every draw call and batch draw sets one up per band)
  begin=$(addr fwt_mark_begin) end=$(addr fwt_mark_end) vtx=$(addr qs_raster_setup)
  [ -n "$begin" ] && [ -n "$end" ] && [ -n "$vtx" ] || { echo "count: markers missing in $elf"; exit 1; }
  # spans: qs_raster_walk calls its callback once per span (raster.h): count the indirect
  # calls in the walker (qs_raster_walk and its static helpers), whatever the method
  hits=$("$objdump" -d "$elf" | awk '
    /^[0-9a-f]+ <[^>]*>:$/ { inf = ($2 ~ /^<(qs_raster_walk|walk_[a-z_]*)(\.[a-z0-9.]+)?>:$/); next }
    inf && /\t(blx|jalr|c\.jalr)\t/ { a = $1; sub(":", "", a); printf ",hit=0x%s", a }
    inf && /\t(bx|jr|c\.jr)\t/ && !/\t(bx|jr|c\.jr)\t(lr|ra)/ { a = $1; sub(":", "", a); printf ",hit=0x%s", a }' |
    cut -d, -f1-16)
  [ -n "$hits" ] || { echo "count: no indirect call in qs_raster_walk of $elf (the span callback)"; exit 1; }
  hits+=",hit=$vtx"
  rm -f "$out/$name.plugin" "$out/$name.notes"
  if ! timeout 300 "$qemu" -M "$machine" "${extra[@]}" -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native \
        -plugin "$plugin,begin=$begin,end=$end,out=$out/$name.plugin$hits" \
        -kernel "$elf" 2>"$out/$name.notes" >/dev/null; then
    echo "count: $name: the count image failed (exit status or timeout); see $out/$name.notes"; exit 1
  fi
  nr=$(grep -c '^R ' "$out/$name.notes" || true)
  nc=$(grep -vc '^total' "$out/$name.plugin" || true)
  [ "$nr" = "$nc" ] && [ "$nr" -gt 1 ] || { echo "count: $name: $nr notes but $nc counts"; exit 1; }
  paste -d' ' <(grep '^R ' "$out/$name.notes") <(grep -v '^total' "$out/$name.plugin") >"$out/$name.count"
  awk -v name="$name" -v table="$table" -v raw="$out/count-raw.md" -v cmac="$out/cmac-table.md" -v depth="$out/depth-table.md" '
    # fields: R method SIZE part band px tris | insns h_span... h_vtx
    $2 == "empty" { empty = $3; next }
    # fields: R cmac OP BYTES | insns h...
    $2 == "cmac" { nc++; cop[nc] = $3; cby[nc] = $4; cin[nc] = $5 - empty; if ($3 == "mac") mac[$4] = cin[nc]; next }
    # fields: R depth method MODE part band px tris | insns h...
    $2 == "depth" {
      if (!($3 in dseen)) { dseen[$3] = 1; dord[++nd] = $3 }
      dtot[$3, $4] += $9 - empty
      if ($4 == "z" && $5 == "clear") dclr[$3] += $9 - empty
      if ($4 == "z" && $5 == "draw") dpx[$3] += $7
      next
    }
    {
      k = $2 " " $3; n = $8 - empty
      if (!(k in seen)) { seen[k] = 1; order[++nk] = k }
      if ($4 == "prepare") prep[k] += n
      else if ($4 == "clear") clr[k] += n
      else {
        drw[k] += n; px[k] += $6; tri[k] += $7; vtx[k] += $NF; nb[k]++
        for (f = 9; f < NF; f++) spans[k] += $f
      }
    }
    function solve3(A, b, x,    i, j, k, p, t, f) {   # Gaussian elimination, partial pivoting
      for (i = 1; i <= 3; i++) {
        p = i
        for (j = i + 1; j <= 3; j++) if ((A[j,i] < 0 ? -A[j,i] : A[j,i]) > (A[p,i] < 0 ? -A[p,i] : A[p,i])) p = j
        for (k = 1; k <= 3; k++) { t = A[i,k]; A[i,k] = A[p,k]; A[p,k] = t }
        t = b[i]; b[i] = b[p]; b[p] = t
        for (j = i + 1; j <= 3; j++) { f = A[j,i] / A[i,i]; for (k = i; k <= 3; k++) A[j,k] -= f * A[i,k]; b[j] -= f * b[i] }
      }
      for (i = 3; i >= 1; i--) { t = b[i]; for (k = i + 1; k <= 3; k++) t -= A[i,k] * x[k]; x[i] = t / A[i,i] }
    }
    END {
      for (i = 1; i <= nc; i++) {
        # blocks of a CMAC: max(1, ceil(bytes / 16)); the inits and auth-crc have none; an
        # auth call MACs node, dir, freshness, version and fresh_lo (15 bytes) with the records
        mb = cop[i] ~ /^auth-/ ? cby[i] + 15 : cby[i]
        blocks = mb > 16 ? int((mb + 15) / 16) : 1
        if (cop[i] == "auth-forged2") blocks *= 2
        per = cop[i] ~ /init|auth-crc|^node-/ ? "" : sprintf("%.0f", cin[i] / blocks)
        further = (cop[i] == "mac" && cby[i] == 256 && (64 in mac)) ? sprintf("%.0f", (mac[256] - mac[64]) / 12) : ""
        line = sprintf("| %s | %s | %d | %d | %s | %s |", name, cop[i], cby[i], cin[i], per, further)
        print line; print line >> cmac; fflush()
      }
      for (i = 1; i <= nd; i++) {
        dm = dord[i]; dz = dtot[dm, "z"]; dn = dtot[dm, "nz"]; dp = dpx[dm]
        line = sprintf("| %s | %s | %d | %.1f | %.1f | %d | %.1f | %.1f | %.1f %% | %.2f |", name, dm, dz, dz / dp, \
          dclr[dm] / 76800, dn, dn / dp, (dz - dn) / dp, 100 * (dz - dn) / dz, (dz - dn) / 168000)
        print line; print line >> depth; fflush()
      }
      for (i = 1; i <= nk; i++) { split(order[i], q, " "); m = q[1]; if (!(m in mseen)) { mseen[m] = 1; ms[++nm] = m } }
      for (j = 1; j <= nm; j++) {
        m = ms[j]
        # size sweep (15 bands each): draw = a px + b spans + c
        for (r = 1; r <= 3; r++) { b[r] = 0; for (c = 1; c <= 3; c++) A[r,c] = 0 }
        maxres = 0
        for (i = 1; i <= nk; i++) {
          split(order[i], q, " "); if (q[1] != m || index(q[2], "b")) continue
          k = order[i]; v[1] = px[k]; v[2] = spans[k]; v[3] = 1
          for (r = 1; r <= 3; r++) { b[r] += v[r] * drw[k]; for (c = 1; c <= 3; c++) A[r,c] += v[r] * v[c] }
        }
        # methods on the fused walker (span.h qs_tri_walk) make no call per span: there the
        # per-span cost is folded into a (draw = a px + c), b shown as -
        ns = 0
        for (i = 1; i <= nk; i++) { split(order[i], q, " "); if (q[1] == m && !index(q[2], "b")) ns += spans[order[i]] }
        if (ns == 0) { A[2,2] = 1; A[1,2] = A[2,1] = A[2,3] = A[3,2] = 0; b[2] = 0 }
        solve3(A, b, x)
        for (i = 1; i <= nk; i++) {
          split(order[i], q, " "); if (q[1] != m || index(q[2], "b")) continue
          k = order[i]; res = (x[1] * px[k] + x[2] * spans[k] + x[3] - drw[k]) / drw[k]
          if (res < 0) res = -res; if (res > maxres) maxres = res
        }
        # band sweep at 320x240: draw = d0 + d1 * bands; d1 = every triangle visited once more
        sx = sy = sxx = sxy = nbp = 0
        for (i = 1; i <= nk; i++) {
          split(order[i], q, " "); if (q[1] != m || !index(q[2], "b")) continue
          k = order[i]; sx += nb[k]; sy += drw[k]; sxx += nb[k] * nb[k]; sxy += nb[k] * drw[k]; nbp++
          if (nb[k] == 1) k1 = k
        }
        d1 = (nbp * sxy - sx * sy) / (nbp * sxx - sx * sx); d0 = (sy - d1 * sx) / nbp
        # one band: what is left after pixels and spans is per triangle (cull, setup)
        t = (drw[k1] - x[1] * px[k1] - x[2] * spans[k1]) / tri[k1]
        k = m " 320x240"
        tot = prep[k] + clr[k] + drw[k]; tot1 = prep[k1] + clr[k1] + drw[k1]
        bs = ns == 0 ? "-" : sprintf("%.1f", x[2])
        line = sprintf("| %s | %s | %.0f | %.2f | %.1f | %s | %.0f | %.0f | %.2f%% | %d | %.0f | %.1f | %d | %.0f | %.1f |", \
          name, m, prep[k] / 1089, clr[k] / 76800, x[1], bs, t, d1 / 1984, 100 * maxres, \
          tot, tot / px[k], tot / 168000, tot1, tot1 / px[k1], tot1 / 168000)
        print line; print line >> table; fflush()
        for (i = 1; i <= nk; i++) {
          split(order[i], q, " "); if (q[1] != m) continue
          k = order[i]; sz = q[2]; bands = nb[k]; sub(/b.*/, "", sz)
          printf("| %s | %s | %s | %d | %d | %d | %d | %d | %d | %d |\n", name, m, sz, bands, prep[k], clr[k], \
            drw[k], spans[k], px[k], tri[k]) >> raw
        }
      }
    }' "$out/$name.count"
done
echo "count: raw counts (every size and band split) in $out/count-raw.md"
