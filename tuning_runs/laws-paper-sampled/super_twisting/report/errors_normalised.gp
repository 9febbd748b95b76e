set terminal pngcairo size 900,520 font ',10'
set output 'errors_normalised.png.tmp'
set title 'e_i / max|e_i|: joints arriving together'
set xlabel 't [s]'
set ylabel 'e_i / max|e_i|'
set grid
set key outside right
set xrange [0:1.742]
plot 'error_normalised_baseline.dat' using 1:2 with lines lc 1 dt 2 lw 1.5 title 'baseline joint 1' noenhanced, 'error_normalised_tuned.dat' using 1:2 with lines lc 1 lw 1.5 title 'tuned joint 1' noenhanced, 'error_normalised_baseline.dat' using 1:3 with lines lc 2 dt 2 lw 1.5 title 'baseline joint 2' noenhanced, 'error_normalised_tuned.dat' using 1:3 with lines lc 2 lw 1.5 title 'tuned joint 2' noenhanced
