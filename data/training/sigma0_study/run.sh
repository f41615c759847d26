#!/usr/bin/env bash
# The σ0 study of docs/learning.md: the paper's settings (train --paper) for 150 generations
# at σ0 = 4e-3, 1e-2 and 3e-2 (θ units), seeds 1 and 2, one worker each, all six at the
# lowest priority. Starts the runs that do not exist yet and resumes the others, so running
# it again (in a later session, on another machine) continues the study where it stopped.
#   bash data/training/sigma0_study/run.sh            # start or resume all six, in the background
#   bash data/training/sigma0_study/run.sh --wait     # … and wait for them
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=data/training/sigma0_study
exe=${ROMRL_BUILD_DIR:-build}/bin/train
generations=${SIGMA0_STUDY_GENERATIONS:-150}
pids=()
for sigma in 4e-3 1e-2 3e-2; do
  for seed in 1 2; do
    dir=$here/sigma${sigma}_seed${seed}
    if [ -f "$dir/checkpoint/state.bin" ]; then
      args=(--resume "$dir" --generations "$generations")
    else
      mkdir -p "$dir"
      args=(--paper --generations "$generations" --sigma0 "$sigma" --seed "$seed" --out "$dir")
    fi
    echo "\$ train ${args[*]} --workers 1 --no-compare" >> "$dir/train.log"
    # train appends its console lines to DIR/train.log itself; its errors go there too.
    nice -n 19 "$exe" "${args[@]}" --workers 1 --no-compare > /dev/null 2>> "$dir/train.log" &
    pids+=($!)
    echo "sigma0 $sigma seed $seed: PID $! -> $dir/train.log"
  done
done
if [ "${1:-}" = "--wait" ]; then wait "${pids[@]}"; fi
