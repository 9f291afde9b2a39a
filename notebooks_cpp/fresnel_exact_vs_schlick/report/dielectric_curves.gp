set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'dielectric_curves.png'
set xlabel 'angle of incidence (deg)'
set ylabel 'F'
set key outside right
set grid
set yrange [0:1]
plot 'dielectric_curves.dat' index 0 using 1:2 with lines title 'glass (1.5) exact', \
     'dielectric_curves.dat' index 1 using 1:2 with lines title 'glass (1.5) Schlick', \
     'dielectric_curves.dat' index 2 using 1:2 with lines title 'water (1.333) exact', \
     'dielectric_curves.dat' index 3 using 1:2 with lines title 'water (1.333) Schlick'
