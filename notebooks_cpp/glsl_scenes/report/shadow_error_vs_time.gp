set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'shadow_error_vs_time.png'
set xlabel 'frame time (ms)'
set ylabel 'rel RMS incl. shadow edges'
set key outside right
set grid
set logscale y
plot 'shadow_error_vs_time.dat' index 0 using 1:2 with linespoints title 'PCF 1x1', \
     'shadow_error_vs_time.dat' index 1 using 1:2 with linespoints title 'PCF 3x3', \
     'shadow_error_vs_time.dat' index 2 using 1:2 with linespoints title 'PCF 5x5'
