set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'lambert_error_vs_n.png'
set xlabel 'N (samples per estimate)'
set ylabel 'relative RMSE'
set key outside right
set grid
set logscale xy
set format y '%.0e'
plot 'lambert_error_vs_n.dat' index 0 using 1:2 with linespoints title 'random + uniform', \
     'lambert_error_vs_n.dat' index 1 using 1:2 with linespoints title 'stratified + uniform', \
     'lambert_error_vs_n.dat' index 2 using 1:2 with linespoints title 'sobol_owen + uniform', \
     'lambert_error_vs_n.dat' index 3 using 1:2 with linespoints title 'random + cosine', \
     'lambert_error_vs_n.dat' index 4 using 1:2 with linespoints title 'stratified + cosine', \
     'lambert_error_vs_n.dat' index 5 using 1:2 with linespoints title 'sobol_owen + cosine', \
     'lambert_error_vs_n.dat' index 6 using 1:2 with linespoints title 'random + brdf', \
     'lambert_error_vs_n.dat' index 7 using 1:2 with linespoints title 'stratified + brdf', \
     'lambert_error_vs_n.dat' index 8 using 1:2 with linespoints title 'sobol_owen + brdf'
