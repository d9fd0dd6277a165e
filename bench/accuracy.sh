#!/usr/bin/env bash
# Extractor accuracy over the benchmark trees: scans every bench/trees grammar at each level
# (bench/trees/scan-all.sh), extracts a skeleton from every cloud with `lsys extract`, and
# compares it with the true skeleton (`lsys compare`, forks and recall also over the branches
# thicker than 4 point spacings, the spacing the extractor measured), printing one table.
# With ../shared/data present, the PypeTree cloud is measured against its model too, and the
# real clouds are extracted and timed.
# Usage: bench/accuracy.sh [LSYS] [OUT] [TOL]   (defaults: build/lsys build/trees 0.02)
set -euo pipefail
cd "$(dirname "$0")/.."
lsys="${1:-build/lsys}"
out="${2:-build/trees}"
tol="${3:-0.02}"
data="${LSYS_DATA:-../shared/data}"
[ -f "$out/oak-standard.ply" ] || bench/trees/scan-all.sh "$lsys" "$out" >/dev/null

# measure NAME CLOUD TRUTH RADII [extract options...]: extract, compare (RADII: what the
# truth's node radii are, `lsys compare --radii`), one JSON line per cloud.
measure() {
  local name="$1" cloud="$2" truth="$3" radii="$4"
  shift 4
  local t0 t1
  t0=$(date +%s.%N)
  "$lsys" extract "$cloud" -o "$out/$name.lsys" --skeleton "$out/$name-extracted.csv" \
    --report "$out/$name-report.json" "$@" 2>/dev/null
  t1=$(date +%s.%N)
  local md
  md=$(python3 -c "import json; print(4 * json.load(open('$out/$name-report.json'))['scales']['spacing'])")
  "$lsys" compare "$truth" "$out/$name-extracted.csv" --tol "$tol" --min-diameter "$md" \
    --radii "$radii" >"$out/$name-compare.json"
  python3 -c "import json; print(json.dumps({'name': '$name', 'seconds': $t1 - $t0}))" \
    >"$out/$name-time.json"
}

names=()
for cloud in "$out"/*-clean.ply "$out"/*-standard.ply "$out"/*-coarse.ply; do
  base=$(basename "$cloud" .ply)
  measure "$base" "$cloud" "$out/${base%-*}.csv" segment
  names+=("$base")
done
if [ -f "$data/pypetree-artificial-cloud.asc" ]; then
  measure pypetree "$data/pypetree-artificial-cloud.asc" "$data/pypetree-artificial-model.csv" taper --up y
  names+=(pypetree)
fi
python3 - "$out" "$tol" "${names[@]}" <<'PY'
import json, os, sys
out, tol, names = sys.argv[1], sys.argv[2], sys.argv[3:]
print(f"tolerance {tol}; 'thick' = diameter >= 4 point spacings; r err = median relative radius "
      "error over the thicker half of the tree by length")
print(f"{'cloud':<22} {'recall':>7} {'prec':>6} {'thick R':>8} {'fork R':>7} {'thick fR':>9} "
      f"{'fork P':>7} {'r err':>6} {'length':>7} {'s':>6}")
f = lambda v, w=7: f"{'-':>{w}}" if v is None else f"{v:{w}.3f}"
for n in names:
    d = json.load(open(os.path.join(out, n + "-compare.json")))
    t = json.load(open(os.path.join(out, n + "-time.json")))["seconds"]
    print(f"{n:<22} {f(d['recall'])} {f(d['precision'], 6)} {f(d['thick']['recall'], 8)} "
          f"{f(d['fork_recall'])} {f(d['thick']['fork_recall'], 9)} {f(d['fork_precision'])} "
          f"{f(d['radius_error']['thicker_half'], 6)} {f(d['length_ratio'])} {t:6.2f}")
PY
if [ -d "$data" ]; then
  for cloud in "$data"/adtree-tree1.xyz "$data"/archi-tree2.las; do
    [ -f "$cloud" ] || continue
    name=$(basename "$cloud"); name=${name%.*}
    t0=$(date +%s.%N)
    "$lsys" extract "$cloud" -o "$out/$name.lsys" --report "$out/$name-report.json" 2>/dev/null
    t1=$(date +%s.%N)
    "$lsys" check "$out/$name.lsys"
    printf '%-22s extracted in %.2f s, checks clean\n' "$name" "$(python3 -c "print($t1 - $t0)")"
  done
fi
