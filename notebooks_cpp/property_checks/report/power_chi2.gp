set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'power_chi2.png'
set xlabel 'defect d'
set ylabel 'rejection rate'
set key outside right
set grid
set yrange [0:1.05]
set logscale x 10
set xrange [0.002:0.06]
plot 'power_chi2.dat' index 0 using 1:2 with linespoints title 'sampler at alpha (1 + d)', \
     'power_chi2.dat' index 1 using 1:2 with linespoints title 'pdf x (1 +- d) across the plane of incidence'
