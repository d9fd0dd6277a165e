#!/usr/bin/env bash
# Runs libFuzzer targets: scripts/fuzz.sh [SECONDS] [TARGET...] (default 60 s each; targets
# lsys, cloud, extract; all when none is named). Builds the fuzz preset (clang, ASan, UBSan),
# seeds build-fuzz/corpus/TARGET from the examples, the bad-input corpus and the regression
# corpus, runs each target for SECONDS, and prints executions and coverage. A crash, leak or
# timeout is written to build-fuzz/artifacts/TARGET/; add it to fuzz/regressions/TARGET/ once
# it is fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(lsys cloud extract)

command -v clang++ >/dev/null || {
  apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
}
scripts/setup.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -- -j"$(nproc)"

# A cloud seed is the file with the selector byte of its extension in front (cloud_fuzz.cpp).
cloud_seed() {
  local file="$1" out="$2" index
  case "${file##*.}" in
    xyz|txt|asc) index=0 ;; pts) index=1 ;; ptx) index=2 ;; ply) index=3 ;; las) index=4 ;;
    csv) index=5 ;; laz) index=6 ;; e57) index=7 ;; *) return 0 ;;
  esac
  { printf "\\x$(printf %02x "$index")"; head -c 65536 "$file"; } > "$out/$(basename "$file")"
}

declare -A max_len=([lsys]=4096 [cloud]=8192 [extract]=6001)
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t"
  artifacts="build-fuzz/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  case "$t" in
    lsys)
      cp examples/*.lsys stdlib/*.lsys bench/trees/*.lsys tests/bad/*.lsys fuzz/seeds/lsys/* \
        "$corpus"/ 2>/dev/null || true ;;
    cloud)
      for f in fuzz/seeds/cloud/* tests/bad/*; do cloud_seed "$f" "$corpus"; done ;;
    extract)
      cp fuzz/seeds/extract/* "$corpus"/ 2>/dev/null || true ;;
    *) echo "fuzz: unknown target '$t' (lsys, cloud, extract)" >&2; exit 2 ;;
  esac
  cp fuzz/regressions/"$t"/* "$corpus"/ 2>/dev/null || true
  echo "fuzz: $t for ${seconds} s" >&2
  log="build-fuzz/$t.log"
  status=0
  "build-fuzz/fuzz/${t}_fuzz" "$corpus" -max_total_time="$seconds" -max_len="${max_len[$t]}" \
    -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 \
    >"$log" 2>&1 || status=$?
  grep -aE "^#[0-9]+\s+(INITED|DONE)" "$log" | tail -2 || true
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$log" || true
  if [ "$status" -ne 0 ]; then
    echo "fuzz: $t found a failure (see $log and $artifacts)" >&2
    exit 1
  fi
done
