#!/usr/bin/env bash
# The milestone of a training run at a budget of rollouts, not of generations: finds the
# first generation whose cumulative rollouts (generations.csv) reach N and runs
# tools/milestone.sh there, so learners with different tasks per generation are compared
# at equal cost. Prints "generation,rollouts" first, then milestone.sh's row.
# Usage: tools/milestone_at_rollouts.sh RUN_DIR ROLLOUTS [--long] [evaluate flags]
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:?usage: tools/milestone_at_rollouts.sh RUN_DIR ROLLOUTS [--long] [evaluate flags]}
budget=${2:?usage: tools/milestone_at_rollouts.sh RUN_DIR ROLLOUTS [--long] [evaluate flags]}
shift 2
[[ "$budget" =~ ^[0-9]+$ ]] || { echo "milestone_at_rollouts: ROLLOUTS must be a whole number, not '$budget'" >&2; exit 2; }
csv=$run/generations.csv
[ -f "$csv" ] || { echo "milestone_at_rollouts: no $csv" >&2; exit 2; }
at=$(awk -F, -v n="$budget" 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
  {s += $c["rollouts"]; if (s >= n) {print $1 "," s; exit}}' "$csv")
[ -n "$at" ] || { echo "milestone_at_rollouts: $run has not reached $budget rollouts yet" >&2; exit 2; }
echo "$at"
exec tools/milestone.sh "$run" "${at%%,*}" "$@"
