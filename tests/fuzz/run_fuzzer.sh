#!/usr/bin/env bash
# Runs one libFuzzer target, then minimises what it found into the committed corpus.
# Usage: tests/fuzz/run_fuzzer.sh <build-dir> <target> <seconds> [libFuzzer flags...]
#   e.g. tests/fuzz/run_fuzzer.sh build-fuzz urdf 600 -max_len=65536
#   (seconds 0: only the minimisation, of the corpus and what earlier runs found)
# The run's own corpus and any crash (crash-*, leak-*, timeout-*, oom-*) go to
# <build-dir>/fuzz-work/<target>/; afterwards tests/fuzz/corpus/<target>/ holds the hand-
# written seeds (seed_*), the regression inputs (regress_*) and the -merge=1 minimum of the
# rest (named by content hash). The minimum is over edges (-use_counters=0), which keeps
# the committed corpus small; the full one (hit counts too) stays in fuzz-work/ for the
# next run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1 target=$2 seconds=$3
shift 3
bin="$build/tests/fuzz/fuzz_$target"
corpus="$here/corpus/$target"
work="$build/fuzz-work/$target"
mkdir -p "$work/found" "$work/artifacts" "$corpus"
dict=()
[ -f "$here/dict/$target.dict" ] && dict=(-dict="$here/dict/$target.dict")
if [ "$seconds" -gt 0 ]; then
  echo "fuzz_$target: ${seconds}s"
  rc=0
  nice -n 5 "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "${dict[@]}" "$@" "$work/found" "$corpus" >"$work/log.txt" 2>&1 || rc=$?
  grep -E "^#|ERROR|SUMMARY|stat::|Done" "$work/log.txt" | tail -25
  if [ "$rc" -ne 0 ]; then
    echo "fuzz_$target stopped (exit $rc): see $work/log.txt and $work/artifacts/; nothing merged" >&2
    exit 1
  fi
fi
# Minimise: the seeds and regression inputs stay as they are; the rest is replaced by the merge.
rm -rf "$work/min"
mkdir -p "$work/min"
nice -n 5 "$bin" -merge=1 -use_counters=0 -timeout=10 -rss_limit_mb=2048 "$@" "$work/min" "$corpus" "$work/found" >"$work/merge.txt" 2>&1
find "$corpus" -type f ! -name 'seed_*' ! -name 'regress_*' -delete
kept=$(find "$corpus" -type f -exec sha1sum {} + | cut -c1-40)
for f in "$work/min"/*; do
  [ -s "$f" ] || continue  # the empty input needs no file
  h=$(sha1sum "$f" | cut -c1-40)
  grep -q "$h" <<<"$kept" || cp "$f" "$corpus/${h:0:16}"
done
echo "corpus/$target: $(find "$corpus" -type f | wc -l) files, $(du -sb "$corpus" | cut -f1) bytes"
