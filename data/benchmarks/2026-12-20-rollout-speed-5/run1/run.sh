#!/usr/bin/env bash
# Quiet minutes: b90100d (old), abd3022 (base: the loop of the last stop, c941016), this stop (new, 995d245), interleaved.
set -e
uptime > uptime.txt
for i in $(seq 1 10); do
  old/bench_walk_loop --benchmark_filter='BM_WalkLoop/10/' --benchmark_format=json > old_$i.json
  base/bench_walk_loop --benchmark_filter='stride_cm:10/simbody_kinematics:0' --benchmark_format=json > base_$i.json
  new/bench_walk_loop --benchmark_filter='simbody_kinematics:0' --benchmark_format=json > new_$i.json
done
uptime >> uptime.txt
for i in 1 2; do
  old/bench_planner --benchmark_filter='BM_Plan/n_step:2/knots:4/.*warm:1' --benchmark_format=json > pl_old_$i.json
  new/bench_planner --benchmark_filter='BM_Plan/n_step:2/knots:4/.*warm:1.*dense:0' --benchmark_format=json > pl_new_$i.json
done
for i in 1 2; do
  base/bench_train --benchmark_filter='RolloutsPerCore|Projected' --benchmark_format=json > train_base_$i.json
  new/bench_train --benchmark_filter='RolloutsPerCore|Projected' --benchmark_format=json > train_new_$i.json
done
uptime >> uptime.txt
