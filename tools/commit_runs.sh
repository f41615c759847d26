#!/usr/bin/env bash
# Commits the training runs under data/training/ (the paper's experiment, the σ0 study):
# pauses every running `train` (SIGSTOP) so that the snapshot is taken between two writes,
# commits the folders, and lets them go on (SIGCONT), whatever happens in between.
# A snapshot taken without pausing resumes too (docs/learning.md, "Crash safety"); the pause
# only keeps a generation that is being written out of the commit.
# Usage: tools/commit_runs.sh ["message"]
set -euo pipefail
cd "$(dirname "$0")/.."
msg=${1:-"data/training: the runs' logs, θ files and checkpoints as of $(date -u '+%Y-%m-%d %H:%M UTC')"}
pids=$(pgrep -f 'bin/train( |$)' || true)
resume() { [ -z "$pids" ] || kill -CONT $pids 2>/dev/null || true; }
trap resume EXIT
[ -z "$pids" ] || kill -STOP $pids
git add -- data/training
if git diff --cached --quiet -- data/training; then
  echo "commit_runs: nothing new under data/training"
else
  git commit -q -m "$msg" -- data/training
  git log --oneline -1
fi
