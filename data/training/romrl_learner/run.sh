#!/usr/bin/env bash
# The long run of romrl's learner (docs/learning.md, "romrl's learner"; docs/results.md): from
# the LIP to 200 000 rollouts, with milestones on the coarse grid every 30 000. It began as
# the learner study's winning arm (its first 20 000 rollouts are that arm's, bit for bit: the
# same settings and seed), and goes on here. Same relay rules as the paper's run: resume it
# at the lowest priority whenever the project is built, commit it every 30 minutes
# (tools/commit_runs.sh), and it comes before the paper's run for the cores.
#   bash data/training/romrl_learner/run.sh              # resume in the background (nice 19)
#   bash data/training/romrl_learner/run.sh --milestones # the milestones that are due (pauses nothing)
set -euo pipefail
cd "$(dirname "$0")/../../.."
dir=data/training/romrl_learner
exe=${ROMRL_BUILD_DIR:-build}/bin/train
budget=${ROMRL_LEARNER_ROLLOUTS:-200000}
every=30000
if [ "${1:-}" = "--milestones" ]; then
  done_rollouts=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next} {s += $c["rollouts"]} END {print s + 0}' \
    "$dir/generations.csv")
  for ((n = every; n <= done_rollouts; n += every)); do
    mark=$dir/milestones/.at_$n
    [ -f "$mark" ] && continue
    mkdir -p "$dir/milestones"
    tools/milestone_at_rollouts.sh "$dir" "$n" --workers 2 && tools/milestone_at_rollouts.sh "$dir" "$n" --long --workers 2 &&
      touch "$mark"
  done
  exit 0
fi
[ -f "$dir/checkpoint/state.bin" ] || { echo "romrl_learner: no checkpoint in $dir (copy the study's winning arm here first)" >&2; exit 2; }
if pgrep -f "bin/train .*$dir( |\$)" > /dev/null; then echo "romrl_learner: running already"; exit 0; fi
echo "\$ train --resume $dir --generations 100000 --max-rollouts $budget --no-compare" >> "$dir/train.log"
nice -n 19 "$exe" --resume "$dir" --generations 100000 --max-rollouts "$budget" --no-compare > /dev/null 2>> "$dir/train.log" &
pid=$!
for t in /proc/$pid/task/*; do renice -n 19 -p "${t##*/}" > /dev/null 2>&1 || true; done
echo "romrl_learner: PID $pid -> $dir/train.log"
