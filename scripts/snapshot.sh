#!/usr/bin/env bash
# The outputs a refactoring must keep byte for byte, made by this checkout's build/lsys into
# OUT: for every example, derive text and JSON, OBJ, render PNG and the --steps sheet; the
# demo's outputs and log; and extract (both modes, tables, skeleton, report) of every cloud in
# LSYS_DATA (default ../shared/data, skipped when absent). Timings and the checkout's and OUT's
# paths are masked, so that `diff -r` of two snapshots shows only real differences.
# Usage: scripts/snapshot.sh OUT [PARTS]   (PARTS: any of examples demo extract; default all)
set -uo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
out=$1
parts="${2:-examples demo extract}"
data=$(cd "${LSYS_DATA:-$src/../shared/data}" 2>/dev/null && pwd)
mkdir -p "$out" && out=$(cd "$out" && pwd)
lsys="$src/build/lsys"
cd "$src"
if [[ $parts == *examples* ]]; then
  for f in examples/*.lsys; do
    n=$(basename "$f" .lsys)
    $lsys derive "$f" > "$out/$n.txt" 2>&1
    echo "rc=$?" >> "$out/$n.txt"
    $lsys derive "$f" --format json > "$out/$n.json" 2>&1
    $lsys mesh "$f" -o "$out/$n.obj" > /dev/null 2>&1
    $lsys render "$f" -o "$out/$n.png" > /dev/null 2>&1
    $lsys render "$f" --steps -o "$out/$n-steps.png" > /dev/null 2>&1
  done
fi
[[ $parts == *demo* ]] && $lsys demo -o "$out/demo" > "$out/demo.log" 2>&1
if [[ $parts == *extract* && -n $data ]]; then
  for c in "$data"/*.{xyz,asc,las,laz,ply,pts}; do
    [ -f "$c" ] || continue
    up=z
    [[ $(basename "$c") == pypetree-* ]] && up=y  # PypeTree's clouds are Y up
    for m in compact exact; do
      d="$out/extract-$(basename "$c")-$m"
      mkdir -p "$d"
      $lsys extract "$c" --up $up --mode $m -o "$d/tree.lsys" --tables "$d/tables" \
        --skeleton "$d/skel.csv" --report "$d/report.json" > "$d/log" 2>&1
      echo "rc=$?" >> "$d/log"
    done
  done
fi
find "$out" \( -name '*.json' -o -name 'log' -o -name '*.log' \) -exec sed -i -E \
  's/("?(seconds|elapsed|time|ms)[a-z_]*"?[:=] ?)[0-9.e+-]+/\1T/g; s/in [0-9.]+ s\b/in T s/g' {} +
grep -rlI -e "$src" -e "$out" "$out" | xargs -r sed -i "s|$src|SRC|g; s|$out|OUT|g"
