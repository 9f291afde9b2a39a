$d0_0 << EOD
0 0.005
1 0.465
2 0.92
3 0.995
4 1
EOD
set terminal pngcairo noenhanced size 900,560 font 'Sans,10'
set output 'power_energy.png'
reset
set grid
set key top left
set title ''
set xlabel 'excess / sigma_target'
set ylabel 'rejection rate'
set key outside right
set yrange [0:1.05]
plot $d0_0 using 1:2 with linespoints title 'energy, KnownEnergy(1 + d)'
