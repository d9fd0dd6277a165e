#!/usr/bin/env bash
# Scan every tree grammar of bench/trees at three levels (clean, standard, coarse).
# Usage: bench/trees/scan-all.sh [LSYS] [OUT]   (defaults: build/lsys build/trees)
# Writes OUT/NAME-LEVEL.ply and OUT/NAME.csv (the true skeleton); prints one line per scan.
set -euo pipefail
LSYS=${1:-build/lsys}
OUT=${2:-build/trees}
DIR=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$OUT"
start=$(date +%s.%N)
for f in "$DIR"/*.lsys; do
  name=$(basename "$f" .lsys)
  for level in clean standard coarse; do
    case $level in
      clean)    opts=(--noise 0 --angular-step 0.04) ;;
      standard) opts=(--stations 3 --noise 0.002 --angular-step 0.04) ;;
      coarse)   opts=(--noise 0.005 --angular-step 0.08 --dropout 0.1) ;;
    esac
    t0=$(date +%s.%N)
    if ! msg=$("$LSYS" scan "$f" -o "$OUT/$name-$level.ply" --truth "$OUT/$name.csv" --tube-sides 24 "${opts[@]}" 2>&1); then
      echo "$msg" >&2; exit 1
    fi
    t1=$(date +%s.%N)
    pts=$(grep -a -m1 '^element vertex' "$OUT/$name-$level.ply" | awk '{print $3}')
    printf '%-12s %-9s %10s points  %6.1f s\n' "$name" "$level" "$pts" "$(awk "BEGIN { print $t1 - $t0 }")"
  done
done
printf 'total %.1f s\n' "$(awk "BEGIN { print $(date +%s.%N) - $start }")"
