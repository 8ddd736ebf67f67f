set terminal pngcairo size 1500,900 font 'sans,10'
set output "docs/bench/geometric_error_vs_time.png"
set multiplot layout 2,3
set grid
set key left top font 'sans,8'
set title "camera rays, all terrains, 1 thread"
set xlabel "ns per ray"
set ylabel "99.9th pct |dt|/t vs bvh (floor 1e-9)"
set logscale x
set logscale y
set format y '10^{%L}'
set key outside right top
plot "docs/bench/data/geometric_error_vs_time.dat" index 0 using 1:2 with points lt 1 pt 1 title "dda", "docs/bench/data/geometric_error_vs_time.dat" index 1 using 1:2 with points lt 2 pt 2 title "dda16", "docs/bench/data/geometric_error_vs_time.dat" index 2 using 1:2 with points lt 3 pt 3 title "dda-normals", "docs/bench/data/geometric_error_vs_time.dat" index 3 using 1:2 with points lt 4 pt 4 title "dda-nocellbounds", "docs/bench/data/geometric_error_vs_time.dat" index 4 using 1:2 with points lt 5 pt 5 title "dda-flat", "docs/bench/data/geometric_error_vs_time.dat" index 5 using 1:2 with points lt 6 pt 6 title "dda-finest2", "docs/bench/data/geometric_error_vs_time.dat" index 6 using 1:2 with points lt 7 pt 7 title "dda-finest4", "docs/bench/data/geometric_error_vs_time.dat" index 7 using 1:2 with points lt 8 pt 8 title "bvh", "docs/bench/data/geometric_error_vs_time.dat" index 8 using 1:2 with points lt 9 pt 9 title "bvh-compact", "docs/bench/data/geometric_error_vs_time.dat" index 9 using 1:2 with points lt 10 pt 10 title "bvh-robust", "docs/bench/data/geometric_error_vs_time.dat" index 10 using 1:2 with points lt 11 pt 11 title "bvh-high", "docs/bench/data/geometric_error_vs_time.dat" index 11 using 1:2 with points lt 12 pt 12 title "grid"
set title "topdown rays, all terrains, 1 thread"
set xlabel "ns per ray"
set ylabel "99.9th pct |dt|/t vs bvh (floor 1e-9)"
set logscale x
set logscale y
set format y '10^{%L}'
set key outside right top
plot "docs/bench/data/geometric_error_vs_time.dat" index 12 using 1:2 with points lt 1 pt 1 title "dda", "docs/bench/data/geometric_error_vs_time.dat" index 13 using 1:2 with points lt 2 pt 2 title "dda16", "docs/bench/data/geometric_error_vs_time.dat" index 14 using 1:2 with points lt 3 pt 3 title "dda-normals", "docs/bench/data/geometric_error_vs_time.dat" index 15 using 1:2 with points lt 4 pt 4 title "dda-nocellbounds", "docs/bench/data/geometric_error_vs_time.dat" index 16 using 1:2 with points lt 5 pt 5 title "dda-flat", "docs/bench/data/geometric_error_vs_time.dat" index 17 using 1:2 with points lt 6 pt 6 title "dda-finest2", "docs/bench/data/geometric_error_vs_time.dat" index 18 using 1:2 with points lt 7 pt 7 title "dda-finest4", "docs/bench/data/geometric_error_vs_time.dat" index 19 using 1:2 with points lt 8 pt 8 title "bvh", "docs/bench/data/geometric_error_vs_time.dat" index 20 using 1:2 with points lt 9 pt 9 title "bvh-compact", "docs/bench/data/geometric_error_vs_time.dat" index 21 using 1:2 with points lt 10 pt 10 title "bvh-robust", "docs/bench/data/geometric_error_vs_time.dat" index 22 using 1:2 with points lt 11 pt 11 title "bvh-high", "docs/bench/data/geometric_error_vs_time.dat" index 23 using 1:2 with points lt 12 pt 12 title "grid"
set title "grazing rays, all terrains, 1 thread"
set xlabel "ns per ray"
set ylabel "99.9th pct |dt|/t vs bvh (floor 1e-9)"
set logscale x
set logscale y
set format y '10^{%L}'
set key outside right top
plot "docs/bench/data/geometric_error_vs_time.dat" index 24 using 1:2 with points lt 1 pt 1 title "dda", "docs/bench/data/geometric_error_vs_time.dat" index 25 using 1:2 with points lt 2 pt 2 title "dda16", "docs/bench/data/geometric_error_vs_time.dat" index 26 using 1:2 with points lt 3 pt 3 title "dda-normals", "docs/bench/data/geometric_error_vs_time.dat" index 27 using 1:2 with points lt 4 pt 4 title "dda-nocellbounds", "docs/bench/data/geometric_error_vs_time.dat" index 28 using 1:2 with points lt 5 pt 5 title "dda-flat", "docs/bench/data/geometric_error_vs_time.dat" index 29 using 1:2 with points lt 6 pt 6 title "dda-finest2", "docs/bench/data/geometric_error_vs_time.dat" index 30 using 1:2 with points lt 7 pt 7 title "dda-finest4", "docs/bench/data/geometric_error_vs_time.dat" index 31 using 1:2 with points lt 8 pt 8 title "bvh", "docs/bench/data/geometric_error_vs_time.dat" index 32 using 1:2 with points lt 9 pt 9 title "bvh-compact", "docs/bench/data/geometric_error_vs_time.dat" index 33 using 1:2 with points lt 10 pt 10 title "bvh-robust", "docs/bench/data/geometric_error_vs_time.dat" index 34 using 1:2 with points lt 11 pt 11 title "bvh-high", "docs/bench/data/geometric_error_vs_time.dat" index 35 using 1:2 with points lt 12 pt 12 title "grid"
set title "random rays, all terrains, 1 thread"
set xlabel "ns per ray"
set ylabel "99.9th pct |dt|/t vs bvh (floor 1e-9)"
set logscale x
set logscale y
set format y '10^{%L}'
set key outside right top
plot "docs/bench/data/geometric_error_vs_time.dat" index 36 using 1:2 with points lt 1 pt 1 title "dda", "docs/bench/data/geometric_error_vs_time.dat" index 37 using 1:2 with points lt 2 pt 2 title "dda16", "docs/bench/data/geometric_error_vs_time.dat" index 38 using 1:2 with points lt 3 pt 3 title "dda-normals", "docs/bench/data/geometric_error_vs_time.dat" index 39 using 1:2 with points lt 4 pt 4 title "dda-nocellbounds", "docs/bench/data/geometric_error_vs_time.dat" index 40 using 1:2 with points lt 5 pt 5 title "dda-flat", "docs/bench/data/geometric_error_vs_time.dat" index 41 using 1:2 with points lt 6 pt 6 title "dda-finest2", "docs/bench/data/geometric_error_vs_time.dat" index 42 using 1:2 with points lt 7 pt 7 title "dda-finest4", "docs/bench/data/geometric_error_vs_time.dat" index 43 using 1:2 with points lt 8 pt 8 title "bvh", "docs/bench/data/geometric_error_vs_time.dat" index 44 using 1:2 with points lt 9 pt 9 title "bvh-compact", "docs/bench/data/geometric_error_vs_time.dat" index 45 using 1:2 with points lt 10 pt 10 title "bvh-robust", "docs/bench/data/geometric_error_vs_time.dat" index 46 using 1:2 with points lt 11 pt 11 title "bvh-high", "docs/bench/data/geometric_error_vs_time.dat" index 47 using 1:2 with points lt 12 pt 12 title "grid"
set title "shadow rays, all terrains, 1 thread"
set xlabel "ns per ray"
set ylabel "occluded/visible disagreements (fraction, floor 1e-7)"
set logscale x
set logscale y
set format y '10^{%L}'
set key outside right top
plot "docs/bench/data/geometric_error_vs_time.dat" index 48 using 1:2 with points lt 1 pt 1 title "dda", "docs/bench/data/geometric_error_vs_time.dat" index 49 using 1:2 with points lt 2 pt 2 title "dda16", "docs/bench/data/geometric_error_vs_time.dat" index 50 using 1:2 with points lt 3 pt 3 title "dda-normals", "docs/bench/data/geometric_error_vs_time.dat" index 51 using 1:2 with points lt 4 pt 4 title "dda-nocellbounds", "docs/bench/data/geometric_error_vs_time.dat" index 52 using 1:2 with points lt 5 pt 5 title "dda-flat", "docs/bench/data/geometric_error_vs_time.dat" index 53 using 1:2 with points lt 6 pt 6 title "dda-finest2", "docs/bench/data/geometric_error_vs_time.dat" index 54 using 1:2 with points lt 7 pt 7 title "dda-finest4", "docs/bench/data/geometric_error_vs_time.dat" index 55 using 1:2 with points lt 8 pt 8 title "bvh", "docs/bench/data/geometric_error_vs_time.dat" index 56 using 1:2 with points lt 9 pt 9 title "bvh-compact", "docs/bench/data/geometric_error_vs_time.dat" index 57 using 1:2 with points lt 10 pt 10 title "bvh-robust", "docs/bench/data/geometric_error_vs_time.dat" index 58 using 1:2 with points lt 11 pt 11 title "bvh-high", "docs/bench/data/geometric_error_vs_time.dat" index 59 using 1:2 with points lt 12 pt 12 title "grid"
set title "scene rays, all terrains, 1 thread"
set xlabel "ns per ray"
set ylabel "99.9th pct |dt|/t vs bvh (floor 1e-9)"
set logscale x
set logscale y
set format y '10^{%L}'
set key outside right top
plot "docs/bench/data/geometric_error_vs_time.dat" index 60 using 1:2 with points lt 1 pt 1 title "dda", "docs/bench/data/geometric_error_vs_time.dat" index 61 using 1:2 with points lt 2 pt 2 title "dda16", "docs/bench/data/geometric_error_vs_time.dat" index 62 using 1:2 with points lt 3 pt 3 title "dda-normals", "docs/bench/data/geometric_error_vs_time.dat" index 63 using 1:2 with points lt 4 pt 4 title "dda-nocellbounds", "docs/bench/data/geometric_error_vs_time.dat" index 64 using 1:2 with points lt 5 pt 5 title "dda-flat", "docs/bench/data/geometric_error_vs_time.dat" index 65 using 1:2 with points lt 6 pt 6 title "dda-finest2", "docs/bench/data/geometric_error_vs_time.dat" index 66 using 1:2 with points lt 7 pt 7 title "dda-finest4", "docs/bench/data/geometric_error_vs_time.dat" index 67 using 1:2 with points lt 8 pt 8 title "bvh", "docs/bench/data/geometric_error_vs_time.dat" index 68 using 1:2 with points lt 9 pt 9 title "bvh-compact", "docs/bench/data/geometric_error_vs_time.dat" index 69 using 1:2 with points lt 10 pt 10 title "bvh-robust", "docs/bench/data/geometric_error_vs_time.dat" index 70 using 1:2 with points lt 11 pt 11 title "bvh-high", "docs/bench/data/geometric_error_vs_time.dat" index 71 using 1:2 with points lt 12 pt 12 title "grid"
unset multiplot
