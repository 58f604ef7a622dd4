# xi0_map.gp: map of xi0 over (mu_s, mu_r) (Estrada et al. 2008, study figures)
# Written by rollcd sweep. Draws xi0_map.dat (beside this script) into xi0_map.png and xi0_map.svg;
# edit and redraw with 'gnuplot xi0_map.gp' in this folder.
set encoding utf8
datafile = 'xi0_map.dat'
width = 760; height = 620
font_spec = 'Sans,12'
set linetype 1 lc rgb '#000000' lw 1.5 pt 7 ps 0.7
set linetype 2 lc rgb '#d62728' lw 1.5 pt 7 ps 0.7
set linetype 3 lc rgb '#1f77b4' lw 1.5 pt 7 ps 0.7
set linetype 4 lc rgb '#2ca02c' lw 1.5 pt 7 ps 0.7
set linetype 5 lc rgb '#ff7f0e' lw 1.5 pt 7 ps 0.7
set linetype 6 lc rgb '#9467bd' lw 1.5 pt 7 ps 0.7
set linetype 7 lc rgb '#8c564b' lw 1.5 pt 7 ps 0.7
set linetype 8 lc rgb '#7f7f7f' lw 1.5 pt 7 ps 0.7
set linetype cycle 8
iso_colour = '#303030'; iso_width = 0.8
boundary_colour = '#d62728'; boundary_width = 3
do for [format in 'png svg'] {
if (format eq 'png') {
    set terminal pngcairo size width,height enhanced font font_spec
} else {
    set terminal svg size width,height dynamic enhanced font font_spec background rgb 'white'
}
set output 'xi0_map.'.format
reset
set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')
set title 'ξ_0 over (μ_s, μ_r)'
set label 2 'S1, S2 and (0.3, 0.3), I = 1e-4' at screen 0.99, screen 0.02 right noenhanced font ',9'
set rmargin 12
set xlabel 'μ_s'
set ylabel 'μ_r'
set cblabel 'ξ_0'
set xrange [0.25:0.85]
set yrange [-0.15:0.6]
set key below
set tics out
plot datafile index 0 using 1:2:6:7:8:9:3 with boxxyerror fs solid 1.0 noborder lc palette notitle
set output
}
