#!/usr/bin/env bash
# The main job (lsys demo) under valgrind's memcheck: fails on any invalid read or write, use of
# uninitialised memory, or definite leak. Usage: scripts/valgrind-demo.sh [LSYS] (default
# build/lsys).
set -euo pipefail
cd "$(dirname "$0")/.."
lsys="${1:-build/lsys}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --quiet --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite \
  --suppressions=tests/valgrind.supp "$lsys" demo -o "$out/demo"
test -s "$out/demo/demo.png"
echo "valgrind-demo: clean" >&2
