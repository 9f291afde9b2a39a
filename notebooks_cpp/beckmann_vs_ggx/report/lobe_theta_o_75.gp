set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'lobe_theta_o_75.png'
set xlabel 'theta_i (deg; mirror direction at +75)'
set ylabel 'f cos_i'
set key outside right
set grid
set logscale y
set yrange [1e-4:*]
plot 'lobe_theta_o_75.dat' index 0 using 1:2 with lines title 'Beckmann a=0.3', \
     'lobe_theta_o_75.dat' index 1 using 1:2 with lines title 'GGX a=0.3', \
     'lobe_theta_o_75.dat' index 2 using 1:2 with lines title 'GGX equal width'
