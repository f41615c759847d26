#!/usr/bin/env bash
# Records what a build does, so that a refactor can be checked byte for byte against the
# build before it: eight walks (step table and 100 Hz log of each), evaluate on a small
# grid, and three generations of the paper's training run.
#
#   tools/behaviour_check.sh record BIN_DIR OUT_DIR   # e.g. build/bin /tmp/before
#   tools/behaviour_check.sh compare DIR_A DIR_B      # exits 1 if any file differs
#
# What is compared leaves out what is not behaviour: wall times, RSS and the commit id
# (generations.csv's seconds, rss_mb, peak_rss_mb, commit; state.bin's elapsed time).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

record() {
  local bin=$1 out=$2
  mkdir -p "$out"
  local learned=$root/data/theta/learned_lip_monomial2.csv
  local i=0
  # straight, turning, incline up and down, learned θ, yaw offset, planner delay, CoM height,
  # and Simbody's and MuJoCo's integrators.
  while IFS= read -r args; do
    i=$((i + 1))
    local log=(--log "$out/walk_$i.log.csv")
    [[ $args == *--simulator* ]] && log=()  # the 100 Hz log is the project simulator's
    # shellcheck disable=SC2086
    "$bin/walk" $args --quiet --steps "$out/walk_$i.steps.csv" "${log[@]}" > "$out/walk_$i.txt" 2>&1 ||
      echo "exit $?" >> "$out/walk_$i.txt"
  done <<EOF
--stride 0.2 --duration 5
--stride 0.1 --turn 0.5 --duration 5
--stride 0.1 --incline 0.1 --duration 5
--stride 0.15 --incline -0.1 --duration 5
--stride 0.2 --theta $learned --duration 5
--stride 0.15 --yaw-offset 0.3 --duration 4
--stride 0.1 --delay 0.02 --height 0.75 --duration 5
--stride 0.1 --simulator simbody --duration 2.5
--stride 0.1 --simulator mujoco --duration 2.5
EOF
  "$bin/walk" --stride 0.2 --turn 0.3 --duration 3 --quiet --replay "$out/walk.replay.html" > "$out/walk_replay.txt" 2>&1 ||
    echo "exit $?" >> "$out/walk_replay.txt"
  "$bin/evaluate" --theta "$learned" --against "$root/data/theta/theta0_lip_monomial2.csv" \
    --stride-values 0,0.2 --turning-values 0,0.4 --incline-values 0 --plane stride-turning \
    --duration 3 --settle 2 --workers 1 --out "$out/evaluate" > "$out/evaluate.txt" 2>&1 ||
    echo "exit $?" >> "$out/evaluate.txt"
  "$bin/train" --paper --generations 3 --workers 1 --quiet --out "$out/train" > "$out/train.txt" 2>&1 ||
    echo "exit $?" >> "$out/train.txt"
}

generations() {  # generations.csv less the columns that are not behaviour
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, h in enumerate(rows[0]) if h not in {'seconds', 'rss_mb', 'peak_rss_mb', 'commit'}]
for r in rows:
    print(','.join(r[i] for i in keep if i < len(r)))
PY
}

# A file as compared: its own folder's path written as OUT (the figures' scripts and the
# summaries name it), and a summary's timing lines left out.
normalized() {  # normalized DIR FILE
  case $2 in
    *.txt) grep -v '^time:' "$1/$2" | sed "s|$1|OUT|g" ;;
    *.csv | *.bin | *.png | *.html) cat "$1/$2" ;;
    *) sed "s|$1|OUT|g" "$1/$2" ;;
  esac
}

compare() {
  local a=$1 b=$2 status=0 n=0
  while IFS= read -r f; do
    case $f in
      train/generations.csv)
        diff -q <(generations "$a/$f") <(generations "$b/$f") > /dev/null || { echo "differs: $f"; status=1; } ;;
      # wall times, PIDs and dates inside
      train/checkpoint/state*.bin | */summary.md | evaluate.txt | train.txt | train/train.log | train/.lock) continue ;;
      *) cmp -s <(normalized "$a" "$f") <(normalized "$b" "$f") || { echo "differs: $f"; status=1; } ;;
    esac
    n=$((n + 1))
  done < <(cd "$a" && find . -type f | sed 's|^\./||' | sort)
  (cd "$b" && find . -type f | sed 's|^\./||' | sort) | comm -13 <(cd "$a" && find . -type f | sed 's|^\./||' | sort) - |
    sed 's/^/only in B: /' | grep . && status=1
  ((status == 0)) && echo "identical: $n files (timing lines, wall times, PIDs and the folders' names aside)"
  return $status
}

case ${1:-} in
  record) record "$2" "$3" ;;
  compare) compare "$2" "$3" ;;
  *) sed -n '2,10p' "$0"; exit 2 ;;
esac
