set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'time_vs_error.png'
set xlabel 'seconds'
set ylabel 'error'
set key outside right
set grid
set logscale xy
plot 'time_vs_error.dat' index 0 using 1:2 with linespoints title 'parameter error', \
     'time_vs_error.dat' index 1 using 1:2 with linespoints title 'held-out log metric'
