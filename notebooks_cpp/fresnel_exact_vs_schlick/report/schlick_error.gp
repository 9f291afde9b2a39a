set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'schlick_error.png'
set xlabel 'angle of incidence (deg)'
set ylabel 'F_Schlick - F_exact'
set key outside right
set grid

plot 'schlick_error.dat' index 0 using 1:2 with lines title 'glass (1.5)', \
     'schlick_error.dat' index 1 using 1:2 with lines title 'water (1.333)', \
     'schlick_error.dat' index 2 using 1:2 with lines title 'Au 550 nm (0.424 + 2.47i)', \
     'schlick_error.dat' index 3 using 1:2 with lines title 'Ag 550 nm (0.0596 + 3.6i)', \
     'schlick_error.dat' index 4 using 1:2 with lines title 'Cu 550 nm (1.01 + 2.58i)', \
     'schlick_error.dat' index 5 using 1:2 with lines title 'Al 550 nm (1.02 + 6.63i)', \
     'schlick_error.dat' index 6 using 1:2 with lines title 'Cr 550 nm (3.18 + 3.33i)', \
     'schlick_error.dat' index 7 using 1:2 with lines title 'Fe 550 nm (2.95 + 2.93i)', \
     'schlick_error.dat' index 8 using 1:2 with lines title 'Ni 550 nm (1.92 + 3.62i)', \
     'schlick_error.dat' index 9 using 1:2 with lines title 'Ti 550 nm (2.54 + 3.43i)'
