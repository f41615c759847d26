#!/usr/bin/env bash
# Quiet minutes (nothing else running): b90100d (old) and this stop (new: bench_walk_loop built at dbd1cb2; bench_planner, bench_train at 3afb3ab, whose code they run is unchanged since).
set -e
old=old; new=new
uptime > uptime.txt
for i in $(seq 1 10); do
  $old/bench_walk_loop --benchmark_filter='BM_WalkLoop/10/' --benchmark_format=json > old_$i.json
  $new/bench_walk_loop --benchmark_filter='simbody_kinematics:0' --benchmark_format=json > new_$i.json
done
uptime >> uptime.txt
for i in 1 2; do
  $old/bench_planner --benchmark_filter='BM_Plan/n_step:2/knots:4/.*warm:1' --benchmark_format=json > pl_old_$i.json
  $new/bench_planner --benchmark_filter='BM_Plan/n_step:2/knots:4/.*warm:1.*dense:0' --benchmark_format=json > pl_new_$i.json
done
$new/bench_train --benchmark_filter='RolloutsPerCore|Projected' --benchmark_format=json > train_new.json
uptime >> uptime.txt
