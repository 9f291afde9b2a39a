set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'd_by_theta.png'
set xlabel 'theta_h (deg)'
set ylabel 'D (1/sr)'
set key outside right
set grid
set logscale y
set yrange [1e-6:1e3]
plot 'd_by_theta.dat' index 0 using 1:2 with lines title 'Beckmann a=0.1', \
     'd_by_theta.dat' index 1 using 1:2 with lines title 'GGX a=0.1', \
     'd_by_theta.dat' index 2 using 1:2 with lines title 'GGX a=0.129 (equal width)', \
     'd_by_theta.dat' index 3 using 1:2 with lines title 'Beckmann a=0.3', \
     'd_by_theta.dat' index 4 using 1:2 with lines title 'GGX a=0.3', \
     'd_by_theta.dat' index 5 using 1:2 with lines title 'GGX a=0.381 (equal width)', \
     'd_by_theta.dat' index 6 using 1:2 with lines title 'Beckmann a=0.6', \
     'd_by_theta.dat' index 7 using 1:2 with lines title 'GGX a=0.6', \
     'd_by_theta.dat' index 8 using 1:2 with lines title 'GGX a=0.685 (equal width)'
