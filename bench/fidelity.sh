#!/usr/bin/env bash
# How faithfully the extracted grammars regrow the scanned trees: every bench/trees grammar
# scanned at the standard level (3 stations, 2 mm noise; bench/trees/scan-all.sh) but the
# one in leaf, and the real clouds of LSYS_DATA (default ../shared/data: adtree-tree1,
# archi-tree2, the PypeTree cloud; skipped when absent), each extracted in compact and in
# exact mode. The report's regrowth.fidelity is the grammar grown with seeds 1-3, scanned
# from 3 stations and compared with the cloud (`lsys compare CLOUD GRAMMAR` does the same):
# height and crown width ratios, 3-D voxel IoU (voxel = height / 25), mean silhouette IoU and
# the vertical occupancy profile's correlation, compact beside exact, then the means.
# Usage: bench/fidelity.sh [LSYS] [OUT]   (defaults: build/lsys build/trees)
set -euo pipefail
cd "$(dirname "$0")/.."
lsys="${1:-build/lsys}"
out="${2:-build/trees}"
data="${LSYS_DATA:-../shared/data}"
[ -f "$out/oak-standard.ply" ] || bench/trees/scan-all.sh "$lsys" "$out" >/dev/null

# extract NAME CLOUD [options...]: both grammars and their reports.
extract() {
  local name="$1" cloud="$2"
  shift 2
  for mode in compact exact; do
    "$lsys" extract "$cloud" --mode "$mode" -o "$out/$name-$mode.lsys" \
      --report "$out/$name-$mode-fidelity.json" "$@" 2>/dev/null
  done
}

names=()
for cloud in "$out"/*-standard.ply; do
  name=$(basename "$cloud" -standard.ply)
  [ "$name" = inleaf ] && continue
  extract "$name" "$cloud"
  names+=("$name")
done
if [ -d "$data" ]; then
  for entry in "adtree-tree1.xyz" "archi-tree2.las" "pypetree-artificial-cloud.asc --up y"; do
    read -r file flags <<<"$entry"
    [ -f "$data/$file" ] || continue
    name="${file%%.*}"
    # shellcheck disable=SC2086 # the flags are words
    extract "$name" "$data/$file" $flags
    names+=("$name")
  done
fi
python3 - "$out" "${names[@]}" <<'PY'
import json, os, sys
out, names = sys.argv[1], sys.argv[2:]
keys = ["height_ratio", "crown_width_ratio", "iou_3d", "silhouette", "profile_correlation"]
def measures(name, mode):
    m = json.load(open(os.path.join(out, f"{name}-{mode}-fidelity.json")))["regrowth"]["fidelity"]["mean"]
    return {**m, "silhouette": m["silhouette_iou"]["mean"]}
head = f"{'height':>7} {'width':>6} {'iou 3d':>7} {'silh':>6} {'prof':>6}"
print(f"{'':<26} {'compact':^36}   {'exact':^36}")
print(f"{'tree':<26} {head}   {head}")
rows = {mode: [] for mode in ("compact", "exact")}
for n in names:
    line = f"{n:<26}"
    for mode in rows:
        m = measures(n, mode)
        rows[mode].append(m)
        line += " " + " ".join(f"{m[k]:{6 if k in ('crown_width_ratio', 'silhouette', 'profile_correlation') else 7}.3f}" for k in keys) + "  "
    print(line)
line = f"{'mean':<26}"
for mode, ms in rows.items():
    line += " " + " ".join(f"{sum(m[k] for m in ms) / len(ms):{6 if k in ('crown_width_ratio', 'silhouette', 'profile_correlation') else 7}.3f}" for k in keys) + "  "
print(line)
worst = lambda k, lo, hi: sum(1 for m in rows["compact"] if not lo <= m[k] <= hi)
print(f"compact: height off by more than 10% on {worst('height_ratio', 0.9, 1.1)}, crown width by "
      f"more than 20% on {worst('crown_width_ratio', 0.8, 1.2)} of {len(names)} trees")
PY
