#!/usr/bin/env bash
# The learner study of docs/learning.md ("romrl's learner"): candidate learners from the LIP,
# each to the same budget of rollouts (screening: 20 000, one seed), one worker each, all at
# the lowest priority. Every arm is the paper's setup (train --paper: curriculum, episode,
# λ, box) with the settings named below changed. Starts the arms that do not exist and
# resumes the others, so running it again continues the study where it stopped.
#   bash data/training/learner_study/run.sh            # start or resume every arm, in the background
#   bash data/training/learner_study/run.sh --wait     # … and wait for them
#   bash data/training/learner_study/run.sh ARM…       # only the arms named (folder names)
#   LEARNER_STUDY_ROLLOUTS=60000 bash data/training/learner_study/run.sh   # extend the budget
# The baseline at the same rollouts is the paper's run (data/training/paper_experiment) and,
# for σ0 = 3e-2 with the paper's fitness, data/training/sigma0_study/sigma3e-2_seed*.
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=data/training/learner_study
exe=${ROMRL_BUILD_DIR:-build}/bin/train
rollouts=${LEARNER_STUDY_ROLLOUTS:-20000}
# name | the flags that make it (after --paper)
arms=(
  "ranks_sigma3e-2_seed1|--fitness task-ranks --sigma0 3e-2 --seed 1"
  "ranks_sigma1e-2_seed1|--fitness task-ranks --sigma0 1e-2 --seed 1"
  "sep_ranks_sigma3e-2_seed1|--optimizer sep-cmaes --fitness task-ranks --sigma0 3e-2 --seed 1"
  "sep_ranks_sigma1e-2_seed1|--optimizer sep-cmaes --fitness task-ranks --sigma0 1e-2 --seed 1"
  # The gait first (viable-ranks): task-ranks lost cells that it still walks, not periodically.
  "sep_viable_sigma3e-2_seed1|--optimizer sep-cmaes --fitness viable-ranks --sigma0 3e-2 --seed 1"
  "viable_sigma3e-2_seed1|--fitness viable-ranks --sigma0 3e-2 --seed 1"
  # The cost beside the return among viable gaits (viable-cost): near the paper run's mean the
  # return's spread is its tracking terms, and a higher return means a costlier gait.
  "sep_viablecost_sigma3e-2_seed1|--optimizer sep-cmaes --fitness viable-cost --sigma0 3e-2 --seed 1"
  # … and the region guard: the mean on θ0's viable grid tasks every 10 generations, rolled
  # back with σ halved when it loses one.
  "sep_viablecost_guard10_sigma3e-2_seed1|--optimizer sep-cmaes --fitness viable-cost --sigma0 3e-2 --guard-every 10 --seed 1"
  # … with σ × 0.8 (not ½) at each rollback: halving took the steps to the paper's scale.
  "sep_viablecost_guard10_shrink0.8_sigma3e-2_seed1|--optimizer sep-cmaes --fitness viable-cost --sigma0 3e-2 --guard-every 10 --guard-shrink 0.8 --seed 1"
)
wait_for=0
only=()
for a in "$@"; do
  if [ "$a" = "--wait" ]; then wait_for=1; else only+=("$a"); fi
done
pids=()
for arm in "${arms[@]}"; do
  name=${arm%%|*}
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " =~ " $name " ]]; then continue; fi
  read -r -a flags <<< "${arm#*|}"
  dir=$here/$name
  # An arm still running (its folder locked by a live train) is left alone.
  if pgrep -f "bin/train .*$dir( |\$)" > /dev/null; then
    echo "$name: running already"
    continue
  fi
  if [ -f "$dir/checkpoint/state.bin" ]; then
    args=(--resume "$dir" --max-rollouts "$rollouts")
  else
    mkdir -p "$dir"
    args=(--paper "${flags[@]}" --max-rollouts "$rollouts" --out "$dir")
  fi
  echo "\$ train ${args[*]} --workers 1 --no-compare" >> "$dir/train.log"
  nice -n 19 "$exe" "${args[@]}" --workers 1 --no-compare > /dev/null 2>> "$dir/train.log" &
  pids+=($!)
  echo "$name: PID $! -> $dir/train.log"
done
if [ "$wait_for" = 1 ] && [ ${#pids[@]} -gt 0 ]; then wait "${pids[@]}"; fi
