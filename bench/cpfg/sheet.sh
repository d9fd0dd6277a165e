#!/bin/sh
# bench/cpfg/sheet.sh DIR OUT.png [SIZE]: renders every cpfg file (.l) under DIR that has
# cpfg's strings beside it (cpfg-strings/<name>/, the files bench/cpfg/run.sh compares) with
# `lsys render`, and puts the pictures in one contact sheet, labelled by object; a file lsys
# cannot render gets an empty grey panel and its message on standard error.
set -eu
if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  echo "usage: bench/cpfg/sheet.sh DIR OUT.png [SIZE, default 240x240]" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${LSYS_BUILD:-$root/build}
size=${3:-240x240}
for target in lsys cpfg_sheet; do
  [ -x "$build/$target" ] || [ -x "$build/bench/$target" ] || cmake --build "$build" --target "$target" >&2
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dir=$1
set -- "$2"
count=0
for l in $(find "$dir" -name '*.l' | sort); do
  name=$(basename "$l" .l)
  [ -d "$(dirname "$l")/cpfg-strings/$name" ] || continue
  count=$((count + 1))
  png="$work/$count.png"
  label="$(basename "$(dirname "$l")")/$name"
  if ! "$build/lsys" render "$l" -o "$png" --size "$size" > /dev/null 2> "$work/err"; then
    echo "$label: $(head -n 1 "$work/err")" >&2
  fi
  set -- "$@" "$png" "$label"
done
"$build/bench/cpfg_sheet" "$@"
echo "$count objects in $dir"
