set terminal pngcairo size 1500,450 font 'sans,10'
set output "docs/bench/cost_vs_size.png"
set multiplot layout 1,3
set grid
set key left top font 'sans,8'
set title "camera rays: ns per ray against size (1 thread)"
set xlabel "height samples (nx*ny)"
set ylabel "ns per ray"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/cost_vs_size.dat" index 0 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/cost_vs_size.dat" index 1 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/cost_vs_size.dat" index 2 using 1:2 with linespoints lt 3 pt 3 title "bvh", "docs/bench/data/cost_vs_size.dat" index 3 using 1:2 with linespoints lt 4 pt 4 title "bvh-compact", "docs/bench/data/cost_vs_size.dat" index 4 using 1:2 with linespoints lt 5 pt 5 title "grid"
set title "random rays: ns per ray against size (1 thread)"
set xlabel "height samples (nx*ny)"
set ylabel "ns per ray"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/cost_vs_size.dat" index 5 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/cost_vs_size.dat" index 6 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/cost_vs_size.dat" index 7 using 1:2 with linespoints lt 3 pt 3 title "bvh", "docs/bench/data/cost_vs_size.dat" index 8 using 1:2 with linespoints lt 4 pt 4 title "bvh-compact", "docs/bench/data/cost_vs_size.dat" index 9 using 1:2 with linespoints lt 5 pt 5 title "grid"
set title "memory per height sample"
set xlabel "height samples (nx*ny)"
set ylabel "bytes per sample"
set logscale x
set logscale y
set format y '10^{%L}'
set key inside left top
plot "docs/bench/data/cost_vs_size.dat" index 10 using 1:2 with linespoints lt 1 pt 1 title "dda", "docs/bench/data/cost_vs_size.dat" index 11 using 1:2 with linespoints lt 2 pt 2 title "dda16", "docs/bench/data/cost_vs_size.dat" index 12 using 1:2 with linespoints lt 3 pt 3 title "bvh", "docs/bench/data/cost_vs_size.dat" index 13 using 1:2 with linespoints lt 4 pt 4 title "bvh-compact", "docs/bench/data/cost_vs_size.dat" index 14 using 1:2 with linespoints lt 5 pt 5 title "grid"
unset multiplot
