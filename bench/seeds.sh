#!/usr/bin/env bash
# Extractor accuracy across scanner noise seeds: scans every bench/trees grammar at the
# standard level (3 stations, 2 mm noise, 0.04 degrees, 24-sided tubes) once per seed,
# extracts and compares as bench/accuracy.sh does, and prints one line per tree and seed,
# then per tree the mean and the lowest of each measure over the seeds.
# Usage: bench/seeds.sh [LSYS] [OUT] [SEED...]   (defaults: build/lsys build/seeds 1 2 3)
set -euo pipefail
cd "$(dirname "$0")/.."
lsys="${1:-build/lsys}"
out="${2:-build/seeds}"
shift 2 || shift $#
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
mkdir -p "$out"
for f in bench/trees/*.lsys; do
  name=$(basename "$f" .lsys)
  for seed in "${seeds[@]}"; do
    base="$out/$name-$seed"
    "$lsys" scan "$f" -o "$base.ply" --truth "$base-truth.csv" --tube-sides 24 --stations 3 \
      --noise 0.002 --angular-step 0.04 --seed "$seed" >/dev/null
    "$lsys" extract "$base.ply" -o "$base.lsys" --skeleton "$base-extracted.csv" \
      --report "$base-report.json" 2>/dev/null
    md=$(python3 -c "import json; print(4 * json.load(open('$base-report.json'))['scales']['spacing'])")
    "$lsys" compare "$base-truth.csv" "$base-extracted.csv" --tol 0.02 --min-diameter "$md" \
      >"$base-compare.json"
  done
done
python3 - "$out" "${seeds[@]}" <<'PY'
import glob, json, os, sys
out, seeds = sys.argv[1], sys.argv[2:]
keys = ["recall", "precision", "thick R", "thick fR", "r err"]
def measures(d):
    return [d["recall"], d["precision"], d["thick"]["recall"], d["thick"]["fork_recall"],
            d["radius_error"]["thicker_half"]]
print("standard level; tol 0.02; 'thick' = diameter >= 4 point spacings; r err over the "
      "thicker half")
print(f"{'tree':<12} {'seed':>5}" + "".join(f"{k:>10}" for k in keys))
rows = {}
for path in sorted(glob.glob(os.path.join(out, "*.lsys"))):
    name, seed = os.path.basename(path)[:-5].rsplit("-", 1)
    if seed not in seeds:
        continue
    m = measures(json.load(open(os.path.join(out, f"{name}-{seed}-compare.json"))))
    rows.setdefault(name, []).append(m)
    print(f"{name:<12} {seed:>5}" + "".join(f"{v:10.3f}" for v in m))
print(f"\n{'tree':<12} {'':>5}" + "".join(f"{k:>10}" for k in keys))
for name, ms in rows.items():
    mean = [sum(c) / len(c) for c in zip(*ms)]
    worst = [min(c) for c in zip(*ms)]
    worst[-1] = max(m[-1] for m in ms)  # the radius error's worst is its largest
    print(f"{name:<12} {'mean':>5}" + "".join(f"{v:10.3f}" for v in mean))
    print(f"{'':<12} {'worst':>5}" + "".join(f"{v:10.3f}" for v in worst))
PY
