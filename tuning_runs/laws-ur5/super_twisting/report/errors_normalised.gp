set terminal pngcairo size 1100,640 font ',10'
set output 'errors_normalised.png.tmp'
set title 'e_i / max|e_i|: joints arriving together'
set xlabel 't [s]'
set ylabel 'e_i / max|e_i|'
set grid
set key below horizontal maxcols 4 samplen 3
set xrange [0:1.924]
plot 'error_normalised_baseline.dat' using 1:2 with lines lc 1 dt 2 lw 1.5 title 'baseline shoulder_pan_joint' noenhanced, 'error_normalised_tuned.dat' using 1:2 with lines lc 1 lw 1.5 title 'tuned shoulder_pan_joint' noenhanced, 'error_normalised_baseline.dat' using 1:3 with lines lc 2 dt 2 lw 1.5 title 'baseline shoulder_lift_joint' noenhanced, 'error_normalised_tuned.dat' using 1:3 with lines lc 2 lw 1.5 title 'tuned shoulder_lift_joint' noenhanced, 'error_normalised_baseline.dat' using 1:4 with lines lc 3 dt 2 lw 1.5 title 'baseline elbow_joint' noenhanced, 'error_normalised_tuned.dat' using 1:4 with lines lc 3 lw 1.5 title 'tuned elbow_joint' noenhanced, 'error_normalised_baseline.dat' using 1:5 with lines lc 4 dt 2 lw 1.5 title 'baseline wrist_1_joint' noenhanced, 'error_normalised_tuned.dat' using 1:5 with lines lc 4 lw 1.5 title 'tuned wrist_1_joint' noenhanced, 'error_normalised_baseline.dat' using 1:6 with lines lc 5 dt 2 lw 1.5 title 'baseline wrist_2_joint' noenhanced, 'error_normalised_tuned.dat' using 1:6 with lines lc 5 lw 1.5 title 'tuned wrist_2_joint' noenhanced, 'error_normalised_baseline.dat' using 1:7 with lines lc 6 dt 2 lw 1.5 title 'baseline wrist_3_joint' noenhanced, 'error_normalised_tuned.dat' using 1:7 with lines lc 6 lw 1.5 title 'tuned wrist_3_joint' noenhanced
