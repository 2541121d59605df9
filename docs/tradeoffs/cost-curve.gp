# SPDX-License-Identifier: MIT
set terminal pngcairo size 1000,640 font ',9'
set output 'docs/tradeoffs/cost-curve.png'
set title 'Cost curve, RGB888, frame 0: span loop (solid) against triangle + vertex part (dashed) per covered pixel; thin: whole frame'
set xlabel 'drawn triangles per 1000 covered px (log)'
set ylabel 'x86 instructions per covered pixel (log)'
set logscale xy
set grid
set key top left
set xrange [0.1:1000]
set x2range [0.1:1000]
set logscale x2
set xtics nomirror
set x2label 'covered px per drawn triangle'
set x2tics ("10000" 0.1, "1000" 1, "100" 10, "10" 100, "1" 1000)
plot 'docs/tradeoffs/cost-curve.dat' index 0 u 1:2 w lp lc rgb '#1f77b4' lw 2 pt 7 t 'gouraud-incr: span loop', '' index 0 u 1:3 w lp lc rgb '#1f77b4' lw 2 dt 2 pt 5 t 'gouraud-incr: triangle + vertex', '' index 0 u 1:4 w l lc rgb '#1f77b4' lw 1 dt 3 t 'gouraud-incr: whole frame', 'docs/tradeoffs/cost-curve.dat' index 1 u 1:2 w lp lc rgb '#d62728' lw 2 pt 7 t 'phong-pair: span loop', '' index 1 u 1:3 w lp lc rgb '#d62728' lw 2 dt 2 pt 5 t 'phong-pair: triangle + vertex', '' index 1 u 1:4 w l lc rgb '#d62728' lw 1 dt 3 t 'phong-pair: whole frame', 'docs/tradeoffs/cost-curve.dat' index 2 u 1:2 w lp lc rgb '#2ca02c' lw 2 pt 7 t 'phong-fd: span loop', '' index 2 u 1:3 w lp lc rgb '#2ca02c' lw 2 dt 2 pt 5 t 'phong-fd: triangle + vertex', '' index 2 u 1:4 w l lc rgb '#2ca02c' lw 1 dt 3 t 'phong-fd: whole frame'
