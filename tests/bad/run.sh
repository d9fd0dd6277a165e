#!/usr/bin/env bash
# Replays tests/bad/cases: each bad input must give its exit status and message, leave no
# output file (nor a temporary one) behind when it fails, and never change an input.
# Usage: run.sh LSYS
set -u
lsys="$(realpath "$1")"
cd "$(dirname "$0")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/gen"
# Megabyte-long lines, made here rather than kept in the tree.
{ printf 'axiom: F'; for _ in $(seq 100000); do printf ' F F F F F'; done; printf ' )\n'; } \
  >"$tmp/gen/long-line.lsys"
{ printf '0 0 0\n1 2 3'; for _ in $(seq 100000); do printf ' 4 5 6 7 8'; done; printf '\n'; } \
  >"$tmp/gen/long-line.xyz"
{ printf 'ply\nformat binary_little_endian 1.0\ncomment '; head -c 1048576 /dev/zero | tr '\0' x
  printf '\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nend_header\n'; } \
  >"$tmp/gen/long-comment.ply"

before=$(sha256sum -- * | sha256sum)
pass=0
fail=0
while IFS= read -r line; do
  case "$line" in '#'* | '') continue ;; esac
  want="${line%% | *}"
  rest="${line#* | }"
  text="${rest%% | *}"
  args="${rest#* | }"
  if [ "$args" = "$rest" ]; then  # no arguments: "STATUS | TEXT |"
    text="${rest% |}"
    args=""
  fi
  out="$tmp/out"
  rm -rf "$out"
  mkdir "$out"
  argv=()
  for a in $args; do
    case "$a" in
      @out.*) argv+=("$out/${a#@}") ;;
      @gen/*) argv+=("$tmp/gen/${a#@gen/}") ;;
      *) argv+=("$a") ;;
    esac
  done
  timeout 120 "$lsys" "${argv[@]}" >"$tmp/stdout" 2>"$tmp/stderr"
  got=$?
  problems=""
  [ "$got" = "$want" ] || problems="exit $got, expected $want; "
  grep -qF -- "$text" "$tmp/stderr" "$tmp/stdout" || problems+="no '$text' in the output; "
  if [ "$want" != 0 ] && [ -n "$(ls -A "$out")" ]; then
    problems+="left $(ls -A "$out" | tr '\n' ' ')behind; "
  fi
  if [ -z "$problems" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL lsys $args: $problems"
    head -c 600 "$tmp/stderr" | sed 's/^/  | /'
  fi
done <cases
after=$(sha256sum -- * | sha256sum)
if [ "$before" != "$after" ]; then
  fail=$((fail + 1))
  echo "FAIL an input in tests/bad was changed"
fi
echo "bad input: $pass passed, $fail failed"
[ "$fail" = 0 ]
