#!/usr/bin/env bash
# The two landscapes of run.sh side by side: per model and plane, the cells viable on both
# simulators, on one only (the flips, each with its verdicts), and the cost ratio
# H_learned/H_LIP on the cells viable for both models on each simulator. Writes flips.md.
set -euo pipefail
d=$(dirname "$0")
{
  echo "| model | plane | viable on both | project only | MuJoCo only | neither |"
  echo "|---|---|---|---|---|---|"
  for m in "learned:cells.csv" "LIP:against/cells.csv"; do
    name=${m%%:*}; f=${m#*:}
    awk -F, -v name="$name" 'FNR == 1 { k++; next }
      { key = $1 FS $2 FS $3 FS $4; v[k, key] = $24; planes[$1] = 1; cells[key] = $1 }
      END { for (p in planes) { b = po = mo = n = 0
              for (c in cells) if (cells[c] == p) {
                a = v[1, c] == "yes"; z = v[2, c] == "yes"
                if (a && z) b++; else if (a) po++; else if (z) mo++; else n++ }
            printf "| %s | %s | %d | %d | %d | %d |\n", name, p, b, po, mo, n } }' \
      "$d/project/$f" "$d/mujoco/$f" | sort
  done
  echo
  echo "Flipped cells (viable on one simulator only): outcome / periodic (failed criterion) / achieved stride (m) / cost, project → MuJoCo"
  echo
  echo "| model | plane | stride | turning | incline | project | MuJoCo |"
  echo "|---|---|---|---|---|---|---|"
  for m in "learned:cells.csv" "LIP:against/cells.csv"; do
    name=${m%%:*}; f=${m#*:}
    awk -F, -v name="$name" 'FNR == 1 { k++; next }
      { key = $1 FS $2 FS $3 FS $4; v[k, key] = $24; cells[key] = 1
        r[k, key] = sprintf("%s, %s (%s), %.3f, %s%s", $24 == "yes" ? "viable" : "not viable", $8, $12, $18, $22,
                            $25 == "" ? "" : ", " $25) }
      END { for (c in cells) if (((1, c) in v) && ((2, c) in v) && v[1, c] != v[2, c]) {
              split(c, x, FS); printf "| %s | %s | %s | %s | %s | %s | %s |\n", name, x[1], x[2], x[3], x[4], r[1, c], r[2, c] } }' \
      "$d/project/$f" "$d/mujoco/$f" | sort -t'|' -k3,3 -k4,4n -k5,5n -k6,6n
  done
  echo
  echo "Cost ratio H_learned/H_LIP on the cells viable for both models (each simulator on its own cells), and on the cells viable for both models on both simulators:"
  echo
  echo "| plane | simulator | cells | mean ratio | min | max | cells common to both simulators | mean ratio there |"
  echo "|---|---|---|---|---|---|---|---|"
  awk -F, 'FNR == 1 { k++; next }
    { key = $1 FS $2 FS $3 FS $4; ok[k, key] = $24 == "yes"; H[k, key] = $22; planes[$1] = 1; cells[key] = $1 }
    END { # k: 1 project learned, 2 project LIP, 3 MuJoCo learned, 4 MuJoCo LIP
      for (p in planes) for (s = 0; s < 2; s++) {
        n = sum = 0; lo = 1e9; hi = 0; nc = sc = 0
        for (c in cells) if (cells[c] == p && ok[2 * s + 1, c] && ok[2 * s + 2, c]) {
          q = H[2 * s + 1, c] / H[2 * s + 2, c]; n++; sum += q; if (q < lo) lo = q; if (q > hi) hi = q
          if (ok[1, c] && ok[2, c] && ok[3, c] && ok[4, c]) { nc++; sc += q } }
        printf "| %s | %s | %d | %.4f | %.4f | %.4f | %d | %.4f |\n", p, s ? "MuJoCo" : "project", n, sum / n, lo, hi, nc, sc / nc } }' \
    "$d/project/cells.csv" "$d/project/against/cells.csv" "$d/mujoco/cells.csv" "$d/mujoco/against/cells.csv" | sort
} > "$d/flips.md"
cat "$d/flips.md"
