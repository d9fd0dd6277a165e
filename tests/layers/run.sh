#!/usr/bin/env bash
# The layering check passes on this checkout and fails on trees with a wrong include.
set -uo pipefail
check="$1/scripts/check-layers.sh"
"$check" "$1" >/dev/null || { echo "FAIL: the checkout breaks the layering"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
expect_refused() {  # FOLDER FILE INCLUDE
  rm -rf "$tmp/tree" && mkdir -p "$(dirname "$tmp/tree/$1/$2")"
  printf '#include <vector>\n#include "lsys/core/error.hpp"\n#include %s\n' "$3" > "$tmp/tree/$1/$2"
  if out=$("$check" "$tmp/tree" 2>&1); then
    echo "FAIL: $1/$2 including $3 was accepted"; failures=$((failures + 1))
  elif ! grep -q "$1/$2:3: .* must not include" <<<"$out"; then
    echo "FAIL: $1/$2: the message does not name the line: $out"; failures=$((failures + 1))
  fi
}
expect_refused core point.hpp '"lsys/ir/program.hpp"'
expect_refused grammar grammar.hpp '"lsys/compiler/ast.hpp"'
expect_refused compiler src/lower.cpp '"lsys/derive/derive.hpp"'
expect_refused runtime/turtle src/turtle.cpp '"lsys/compiler/ast.hpp"'
expect_refused extractor src/emit.cpp '"lsys/render/render.hpp"'
expect_refused extractor src/cli.cpp '"../../cli/commands.hpp"'
rm -rf "$tmp/tree" && mkdir -p "$tmp/tree/runtime/mesh"
printf '#include "lsys/core/error.hpp"\n#include "lsys/ir/program.hpp"\n#include "lsys/turtle/geometry.hpp"\n' > "$tmp/tree/runtime/mesh/mesh.cpp"
"$check" "$tmp/tree" >/dev/null 2>&1 || { echo "FAIL: an allowed include was refused"; failures=$((failures + 1)); }
[ $failures -eq 0 ] && echo "layers: 8 passed, 0 failed" || { echo "layers: $failures failed"; exit 1; }
