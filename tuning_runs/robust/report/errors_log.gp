set terminal pngcairo size 900,520 font ',10'
set output 'errors_log.png.tmp'
set title '|e_i| (log scale), robust-0'
set xlabel 't [s]'
set ylabel '|e_i| [rad]'
set grid
set key outside right
set logscale y
set format y '10^{%L}'
plot 'error_baseline.dat' using 1:2 with lines dt 2 lw 1.5 title 'baseline joint 1', 'error_tuned.dat' using 1:2 with lines lw 1.5 title 'tuned joint 1', 'error_baseline.dat' using 1:3 with lines dt 2 lw 1.5 title 'baseline joint 2', 'error_tuned.dat' using 1:3 with lines lw 1.5 title 'tuned joint 2'
