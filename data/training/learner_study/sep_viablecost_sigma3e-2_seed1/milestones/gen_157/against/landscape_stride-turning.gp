# romrl figure; render with: cd data/training/learner_study/sep_viablecost_sigma3e-2_seed1/milestones/gen_157/against && gnuplot landscape_stride-turning.gp
set terminal pngcairo size 900,650 font 'sans,11'
set output 'landscape_stride-turning.png'
set datafile separator ','
set title "cost H (N^2m^2/s), LIP, stride-turning: 21 of 72 cells viable" noenhanced
set xlabel 'stride length (m)'
set ylabel 'turning rate (rad/s)'
set xrange [-0.15:0.65]
set yrange [-2.025:2.025]
set style fill solid 1.0 noborder
set key outside bottom center horizontal
set tics out
set palette defined (0 '#440154', 0.5 '#21918c', 1 '#fde725')
set cblabel 'H (N^2m^2 per s)'
plot 'landscape_stride-turning.csv' using 1:($5==0 ? $2 : NaN):3:4:6 with boxxyerror lc palette notitle, \
  'landscape_stride-turning.csv' using 1:($5==1 ? $2 : NaN):3:4 with boxxyerror lc rgb '#c8c8c8' title 'walked, not viable', \
  'landscape_stride-turning.csv' using 1:($5==2 ? $2 : NaN):3:4 with boxxyerror lc rgb '#505050' title 'fell or diverged'
unset output
