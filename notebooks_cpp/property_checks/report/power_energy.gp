set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'power_energy.png'
set xlabel 'excess / sigma_target'
set ylabel 'rejection rate'
set key outside right
set grid
set yrange [0:1.05]
plot 'power_energy.dat' index 0 using 1:2 with linespoints title 'energy, KnownEnergy(1 + d)'
