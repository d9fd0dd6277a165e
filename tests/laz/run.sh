#!/usr/bin/env bash
# LAZ against an independent decoder: laz-perf (LASzip compiled to WebAssembly, from npm), run
# with node. Clouds made here are written as LAZ by `lsys convert` (point formats 0 and 2,
# three chunks) and by MAKE_LAZ (formats 1 and 3 with GPS times, extra bytes, a variable chunk
# table; the layered formats 6, 7 and 8 with four scanner channels, near infrared and extra
# bytes); laz-perf must decode them to the points written, every record byte for byte, and lsys
# must read them back, point for point in file order, to 10 micrometres (colours exactly),
# their intensity, returns and classes kept exactly through `lsys convert` to PLY. The real LAZ files of DATA_DIR, when
# present, must read as laz-perf decodes them. Broken files exit 65 naming the
# file and what is wrong.
# Usage: run.sh LSYS MAKE_LAZ NODE_MODULES [DATA_DIR]   (exit 77, skipped, without node or
# laz-perf)
set -u
lsys="$1"
make_laz="$2"
modules="$3"
data="${4:-}"
here=$(cd "$(dirname "$0")" && pwd)
if ! command -v node >/dev/null 2>&1 || [ ! -d "$modules/laz-perf" ]; then
  echo "laz: skipped: node or $modules/laz-perf is missing (scripts/setup.sh installs them)"
  exit 77
fi
export NODE_PATH="$modules"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
ko() { fail=$((fail + 1)); echo "FAIL $1"; }

# near NAME A B: the same number of lines and of fields, every field within 1e-5.
near() {
  if awk 'NR == FNR { n = FNR; line[FNR] = $0; next }
          { m = split(line[FNR], a, " "); if (m != NF) bad++
            for (i = 1; i <= NF; i++) { d = a[i] - $i; if (d < 0) d = -d; if (d > 1e-5) bad++ } }
          END { if (FNR != n) bad++; exit bad > 0 }' "$2" "$3"; then ok; else
    ko "$1: $2 and $3 differ"; diff "$2" "$3" | head -4 | sed 's/^/  | /'; fi
}
# attributes NAME FILE.laz: laz-perf's intensity, returns and classes of each point equal
# those of the PLY that lsys converts it to.
attributes() {
  if ! "$lsys" convert "$2" -o "$tmp/attributes.ply" 2>"$tmp/err"; then ko "$1: convert"; return; fi
  node "$here/attributes.js" "$2" >"$tmp/attributes-lazperf.txt" 2>"$tmp/node.err" &&
    node "$here/attributes.js" "$tmp/attributes.ply" >"$tmp/attributes-lsys.txt" 2>>"$tmp/node.err"
  if cmp -s "$tmp/attributes-lazperf.txt" "$tmp/attributes-lsys.txt" && [ -s "$tmp/attributes-lsys.txt" ]; then ok; else
    ko "$1: intensity, returns and classes differ"; diff "$tmp/attributes-lazperf.txt" "$tmp/attributes-lsys.txt" | head -4 | sed 's/^/  | /'
    head -c 300 "$tmp/node.err" | sed 's/^/  | /'; fi
}
decode() {  # decode FILE.laz OUT.xyz: laz-perf's points
  if ! node "$here/lazperf-dump.js" "$1" >"$2" 2>"$tmp/node.err"; then
    ko "laz-perf cannot decode $1"; head -c 300 "$tmp/node.err" | sed 's/^/  | /'; fi
}
expect() {  # expect NAME STATUS COMMAND...: the exit status, stderr in $tmp/err
  local name="$1" want="$2"
  shift 2
  "$@" >/dev/null 2>"$tmp/err"
  local got=$?
  if [ "$got" = "$want" ]; then ok; else ko "$name: exit $got, expected $want"; sed 's/^/  | /' "$tmp/err" | head -3; fi
}
says() {  # says NAME TEXT: stderr holds TEXT
  if grep -qF -- "$2" "$tmp/err"; then ok; else ko "$1: '$2' not in:"; sed 's/^/  | /' "$tmp/err" | head -3; fi
}

# 120 000 points (chunks of 50 000) on a random walk with jumps, in UTM-sized coordinates
# within 100 m of the first (where the working frame's floats keep 10 micrometres);
# the second cloud with colours.
awk 'BEGIN { srand(7); x = 512345.125; y = 5123456.25; z = 310.5
  for (i = 0; i < 120000; i++) {
    x += (rand() - 0.5) * (i % 97 == 0 ? 4 : 0.05); y += (rand() - 0.5) * 0.05; z += (rand() - 0.5) * 0.02
    printf "%.4f %.4f %.4f\n", x, y, z
    printf "%.4f %.4f %.4f %d %d %d\n", x, y, z, int(rand() * 256), i % 256, (i * 7) % 256 > "/dev/stderr"
  } }' >"$tmp/plain.xyz" 2>"$tmp/colour.xyz"
for cloud in plain colour; do
  expect "convert $cloud to LAZ" 0 "$lsys" convert "$tmp/$cloud.xyz" -o "$tmp/$cloud.laz"
  decode "$tmp/$cloud.laz" "$tmp/$cloud-lazperf.xyz"
  near "laz-perf decodes lsys's $cloud LAZ" "$tmp/$cloud.xyz" "$tmp/$cloud-lazperf.xyz"
  expect "read $cloud LAZ" 0 "$lsys" convert "$tmp/$cloud.laz" -o "$tmp/$cloud-lsys.xyz"
  near "lsys reads its $cloud LAZ back" "$tmp/$cloud.xyz" "$tmp/$cloud-lsys.xyz"
done
"$make_laz" "$tmp" || ko "make_laz"
for name in gps extra f6 f7 f8; do
  decode "$tmp/$name.laz" "$tmp/$name-lazperf.xyz"
  near "laz-perf decodes $name.laz" "$tmp/$name.xyz" "$tmp/$name-lazperf.xyz"
  node "$here/lazperf-dump.js" --hex "$tmp/$name.laz" >"$tmp/$name-lazperf.hex" 2>"$tmp/node.err"
  if cmp -s "$tmp/$name.hex" "$tmp/$name-lazperf.hex"; then ok; else
    ko "laz-perf decodes $name.laz's records to other bytes than were written"
    diff "$tmp/$name.hex" "$tmp/$name-lazperf.hex" | head -4 | sed 's/^/  | /'; fi
  expect "read $name.laz" 0 "$lsys" convert "$tmp/$name.laz" -o "$tmp/$name-lsys.xyz"
  near "lsys reads $name.laz" "$tmp/$name.xyz" "$tmp/$name-lsys.xyz"
  attributes "$name.laz's attributes" "$tmp/$name.laz"
done
if [ "$(wc -c <"$tmp/plain.laz")" -lt "$(wc -c <"$tmp/plain.xyz")" ]; then ok; else ko "LAZ smaller than the text"; fi

for f in "$data"/*.laz; do
  [ -f "$f" ] || continue
  name=$(basename "$f" .laz)
  expect "read $name" 0 "$lsys" convert "$f" -o "$tmp/$name-lsys.xyz"
  decode "$f" "$tmp/$name-lazperf.xyz"
  near "$name as laz-perf decodes it" "$tmp/$name-lazperf.xyz" "$tmp/$name-lsys.xyz"
  attributes "$name's attributes" "$f"
done

# Broken files: cut inside the points, a byte changed in the second chunk (its points no
# longer use its bytes exactly), and a LASzip record that is not one.
size=$(wc -c <"$tmp/plain.laz")
head -c $((size / 2)) "$tmp/plain.laz" >"$tmp/cut.laz"
expect "a cut LAZ" 65 "$lsys" convert "$tmp/cut.laz" -o "$tmp/cut.xyz"
says "a cut LAZ names the chunk table" "cut.laz: header: the chunk table's offset"
[ ! -e "$tmp/cut.xyz" ] && ok || ko "a cut LAZ leaves an output"
cp "$tmp/plain.laz" "$tmp/flipped.laz"
printf '\x5a' | dd of="$tmp/flipped.laz" bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
expect "a corrupt chunk" 65 "$lsys" convert "$tmp/flipped.laz" -o "$tmp/flipped.xyz"
says "a corrupt chunk is named" "flipped.laz: chunk 2: "
cp "$tmp/plain.laz" "$tmp/items.laz"
printf '\x09' | dd of="$tmp/items.laz" bs=1 seek=$((227 + 54 + 34)) conv=notrunc 2>/dev/null
expect "an unknown LASzip item" 65 "$lsys" convert "$tmp/items.laz" -o "$tmp/items.xyz"
says "an unknown LASzip item is named" "items.laz: header: LASzip item 1 (type 9"

# A layered chunk with a byte changed inside its layers, and one cut short.
size=$(wc -c <"$tmp/f8.laz")
cp "$tmp/f8.laz" "$tmp/f8-flipped.laz"
printf '\x5a' | dd of="$tmp/f8-flipped.laz" bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
expect "a corrupt layered chunk" 65 "$lsys" convert "$tmp/f8-flipped.laz" -o "$tmp/f8-flipped.xyz"
says "a corrupt layered chunk is named" "f8-flipped.laz: chunk "
head -c $((size - 3000)) "$tmp/f8.laz" >"$tmp/f8-cut.laz"
expect "a cut layered file" 65 "$lsys" convert "$tmp/f8-cut.laz" -o "$tmp/f8-cut.xyz"

echo "laz: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
