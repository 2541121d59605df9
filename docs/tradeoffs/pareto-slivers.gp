# SPDX-License-Identifier: MIT
set terminal pngcairo size 1000,640 font ',9'
set output 'docs/tradeoffs/pareto-slivers.png'
set title 'slivers, RGB888: cost against max error (Pareto front of the fixed methods in red)'
set xlabel 'x86 instructions per covered pixel, whole frame (log)'
set ylabel 'max abs error (1/255, log; 0 drawn at 0.5)'
set logscale xy
set grid
set key off
set xrange [10:10000]
set yrange [0.4:100]
set lmargin at screen 0.08; set rmargin at screen 0.97; set bmargin at screen 0.09; set tmargin at screen 0.93
plot '< grep -v "^#" docs/tradeoffs/pareto-slivers.dat | awk "\$4==1" | sort -g' u 1:2 w lp lc rgb 'red' lw 2 pt 7, 'docs/tradeoffs/pareto-slivers.dat' u 1:2 w p pt 6 lc rgb 'blue', '' u 1:2:($5-$1):($6-$2) w vectors nohead lc rgb '#b0b0b0', '' u 5:6:3 w labels left offset 0.2,0 font ',7'
