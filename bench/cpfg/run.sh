#!/bin/sh
# bench/cpfg/run.sh DIR: derives every cpfg file (.l) under DIR for steps 0-6 and compares each
# string with the one cpfg derived (cpfg-strings/<name>/ beside the file), printing one row
# per file (accepted, steps equal, first difference) and the totals.
set -eu
if [ $# -ne 1 ]; then
  echo "usage: bench/cpfg/run.sh DIR" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${LSYS_BUILD:-$root/build}
[ -x "$build/bench/cpfg_conformance" ] || cmake --build "$build" --target cpfg_conformance >&2
exec "$build/bench/cpfg_conformance" "$1"
