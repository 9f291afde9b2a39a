set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'ct_vcavity_schlick_a0.5_error_vs_time.png'
set xlabel 'seconds per estimate'
set ylabel 'relative RMSE'
set key outside right
set grid
set logscale xy
set format y '%.0e'
set format x '%.0e'
plot 'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 0 using 1:2 with linespoints title 'random + uniform', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 1 using 1:2 with linespoints title 'stratified + uniform', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 2 using 1:2 with linespoints title 'sobol_owen + uniform', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 3 using 1:2 with linespoints title 'random + cosine', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 4 using 1:2 with linespoints title 'stratified + cosine', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 5 using 1:2 with linespoints title 'sobol_owen + cosine', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 6 using 1:2 with linespoints title 'random + brdf', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 7 using 1:2 with linespoints title 'stratified + brdf', \
     'ct_vcavity_schlick_a0.5_error_vs_time.dat' index 8 using 1:2 with linespoints title 'sobol_owen + brdf'
