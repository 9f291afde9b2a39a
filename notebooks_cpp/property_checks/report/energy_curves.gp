set terminal pngcairo noenhanced size 900,560 font 'Sans,11'
set output 'energy_curves.png'
set xlabel 'theta (deg)'
set ylabel 'integral of f cos dwo'
set key outside right
set grid
set yrange [0:1.35]
set arrow from 0,1 to 89,1 nohead dt 2
plot 'energy_curves.dat' index 0 using 1:2:3 with yerrorlines title 'schlick_n_dot_wo', \
     'energy_curves.dat' index 1 using 1:2:3 with yerrorlines title 'schlick_h_dot_wi', \
     'energy_curves.dat' index 2 using 1:2:3 with yerrorlines title 'denominator_pi', \
     'energy_curves.dat' index 3 using 1:2:3 with yerrorlines title 'denominator_4', \
     'energy_curves.dat' index 4 using 1:2:3 with yerrorlines title 'notes_cook_torrance', \
     'energy_curves.dat' index 5 using 1:2:3 with yerrorlines title 'notes_terms_physical', \
     'energy_curves.dat' index 6 using 1:2:3 with yerrorlines title 'lambert_1', \
     'energy_curves.dat' index 7 using 1:2:3 with yerrorlines title 'lambert_1', \
     'energy_curves.dat' index 8 using 1:2:3 with yerrorlines title 'beckmann_0.3x0', \
     'energy_curves.dat' index 9 using 1:2:3 with yerrorlines title 'beckmann_0', \
     'energy_curves.dat' index 10 using 1:2:3 with yerrorlines title 'gaussian_smith', \
     'energy_curves.dat' index 11 using 1:2:3 with yerrorlines title 'gaussian_vcavity'
