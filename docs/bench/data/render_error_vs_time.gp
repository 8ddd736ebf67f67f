set terminal pngcairo size 1800,1140 font 'sans,10'
set output "docs/bench/render_error_vs_time.png"
set multiplot layout 3,4
set grid
set key left top font 'sans,8'
set title "hftest: RMSE against render time"
set xlabel "seconds, build + render"
set ylabel "RMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 0 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 1 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 2 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "hftest: relMSE against render time"
set xlabel "seconds, build + render"
set ylabel "relMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 3 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 4 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 5 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-0: RMSE against render time"
set xlabel "seconds, build + render"
set ylabel "RMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 6 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 7 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 8 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-0: relMSE against render time"
set xlabel "seconds, build + render"
set ylabel "relMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 9 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 10 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 11 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-1: RMSE against render time"
set xlabel "seconds, build + render"
set ylabel "RMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 12 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 13 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 14 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-1: relMSE against render time"
set xlabel "seconds, build + render"
set ylabel "relMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 15 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 16 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 17 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-2: RMSE against render time"
set xlabel "seconds, build + render"
set ylabel "RMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 18 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 19 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 20 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-2: relMSE against render time"
set xlabel "seconds, build + render"
set ylabel "relMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 21 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 22 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 23 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "texture: RMSE against render time"
set xlabel "seconds, build + render"
set ylabel "RMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 24 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 25 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 26 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "texture: relMSE against render time"
set xlabel "seconds, build + render"
set ylabel "relMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 27 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 28 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 29 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-big: RMSE against render time"
set xlabel "seconds, build + render"
set ylabel "RMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 30 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 31 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 32 using 1:2 with linespoints lt 3 pt 3 title "bvh"
set title "landsea-big: relMSE against render time"
set xlabel "seconds, build + render"
set ylabel "relMSE vs reference"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/render_error_vs_time.dat" index 33 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/render_error_vs_time.dat" index 34 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/render_error_vs_time.dat" index 35 using 1:2 with linespoints lt 3 pt 3 title "bvh"
unset multiplot
