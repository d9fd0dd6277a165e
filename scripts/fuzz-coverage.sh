#!/usr/bin/env bash
# Source coverage of what the fuzzers found: scripts/fuzz-coverage.sh [TARGET...] (default
# lsys cloud extract). Builds the replay programs with clang's coverage (preset
# fuzz-coverage), replays build-fuzz/corpus/TARGET (made by scripts/fuzz.sh) and prints the
# line and branch coverage of the sources each target exercises.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(lsys cloud extract)
cmake --preset fuzz-coverage >/dev/null
cmake --build --preset fuzz-coverage -- -j"$(nproc)" >/dev/null
declare -A sources=(
  [lsys]="grammar compiler/src runtime/derive/src runtime/turtle/src runtime/mesh/src"
  [cloud]="core/src/io"
  [extract]="extractor/src"
)
for t in "${targets[@]}"; do
  dir="build-fuzz-coverage/profiles/$t"
  rm -rf "$dir"
  mkdir -p "$dir"
  LLVM_PROFILE_FILE="$dir/%p.profraw" "build-fuzz-coverage/fuzz/${t}_replay" "build-fuzz/corpus/$t" >/dev/null
  llvm-profdata merge -sparse "$dir"/*.profraw -o "$dir/merged.profdata"
  paths=()
  for s in ${sources[$t]}; do paths+=("$PWD/$s"); done
  echo "== $t: $(ls "build-fuzz/corpus/$t" | wc -l) corpus inputs"
  llvm-cov report "build-fuzz-coverage/fuzz/${t}_replay" -instr-profile="$dir/merged.profdata" \
    "${paths[@]}"
done
