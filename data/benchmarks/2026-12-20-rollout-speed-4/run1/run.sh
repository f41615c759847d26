#!/usr/bin/env bash
# Same-minutes comparison: b90100d (old) vs 3afb3ab (new) on this VM.
set -e
old=old; new=new   # build/bench of b90100d and of 3afb3ab
uptime > uptime.txt
for i in 1 2 3 4 5; do
  $old/bench_walk_loop --benchmark_filter='BM_WalkLoop/10/' --benchmark_format=json > old_$i.json
  $new/bench_walk_loop --benchmark_filter='simbody_kinematics:0' --benchmark_format=json > new_$i.json
done
for i in 1 2; do
  $old/bench_planner --benchmark_filter='BM_Plan/n_step:2/knots:4/.*warm:1' --benchmark_format=json > pl_old_$i.json
  $new/bench_planner --benchmark_filter='BM_Plan/n_step:2/knots:4/.*warm:1.*dense:0' --benchmark_format=json > pl_new_$i.json
done
uptime >> uptime.txt
$new/bench_train --benchmark_filter='RolloutsPerCore|Projected' --benchmark_format=json > train_new.json
uptime >> uptime.txt
