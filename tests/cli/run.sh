#!/usr/bin/env bash
# Command-line contract: output formats, exit statuses, -D/-n/--seed, fmt -i, --help.
# Usage: run.sh LSYS SOURCE_DIR
set -u
lsys="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

expect() {  # expect NAME EXPECTED_STATUS COMMAND...
  local name="$1" want="$2"
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" = "$want" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL $name: exit $got, expected $want"
    sed 's/^/  | /' "$tmp/err" | head -5
  fi
}
contains() {  # contains NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL $1: '$3' not in $2:"; sed 's/^/  | /' "$2" | head -5; fi
}
same() {  # same NAME ACTUAL EXPECTED
  if [ "$2" = "$3" ]; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL $1: got '$2', expected '$3'"; fi
}

cat >"$tmp/p.lsys" <<'LSYS'
define r = 0.5
derivation length: 2
axiom: A(1)
A(x) --> F(x) [ +(25.7) A(x*r) ]
LSYS

expect "derive text" 0 "$lsys" derive "$tmp/p.lsys"
same "derive text output" "$(cat "$tmp/out")" "F(1)[+(25.7)F(0.5)[+(25.7)A(0.25)]]"
expect "derive json" 0 "$lsys" derive "$tmp/p.lsys" -n 1 --format json
same "derive json output" "$(cat "$tmp/out")" '[["F",1],["["],["+",25.7],["A",0.5],["]"]]'
expect "derive -D" 0 "$lsys" derive "$tmp/p.lsys" -n 1 -D r=5 -D r=2
same "derive -D output" "$(cat "$tmp/out")" "F(1)[+(25.7)A(2)]"
expect "derive -n 0" 0 "$lsys" derive "$tmp/p.lsys" -n 0
same "derive -n 0 output" "$(cat "$tmp/out")" "A(1)"
expect "derive --stats" 0 "$lsys" derive "$src/examples/fig1-24a.lsys" --stats --threads 2
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL stats json"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
assert set(d) == {"modules", "steps", "seconds", "peak_bytes"}, d
assert d["modules"] == 7811 and d["steps"] == 5 and d["seconds"] >= 0 and d["peak_bytes"] > 7811
PY
expect "derive unknown -D" 2 "$lsys" derive "$tmp/p.lsys" -D nothere=1
contains "unknown -D message" "$tmp/err" "no define of that name"
expect "derive bad -D" 2 "$lsys" derive "$tmp/p.lsys" -D r=abc
expect "unknown flag" 2 "$lsys" derive "$tmp/p.lsys" --frobnicate
expect "no subcommand" 2 "$lsys"
expect "missing file" 74 "$lsys" derive "$tmp/none.lsys"
contains "missing file message" "$tmp/err" "cannot read"
expect "max modules" 65 "$lsys" derive "$src/examples/fig1-24a.lsys" -n 12 --max-modules 100000
contains "max modules message" "$tmp/err" "derivation step"
printf 'axiom: A(1)\nA(x) --> A(x * 1e300)\n' >"$tmp/inf.lsys"
expect "non-finite parameter" 65 "$lsys" derive "$tmp/inf.lsys" -n 3
contains "non-finite message" "$tmp/err" "derivation step 2: the production at line 2 gives module A at position 0"
same "non-finite: no output" "$(cat "$tmp/out")" ""

# Query modules: the final string is printed with its answers. The query stands at z = 0.5,
# then 1.5 and 2.5 after one and two steps; the third step reads 2.5 and stops growing.
cat >"$tmp/q.lsys" <<'LSYS'
derivation length: 5
axiom: F(0.5) A ?P(0, 0, 0)
A > ?P(x, y, z) : z < 2 --> F(1) A ?P(0, 0, 0)
LSYS
expect "derive queries" 0 "$lsys" derive "$tmp/q.lsys"
same "derive queries output" "$(cat "$tmp/out")" "F(0.5) F(1) F(1) A ?P(0, 0, 2.5) ?P(0, 0, 2.5) ?P(0, 0, 2.5)"
expect "derive queries json" 0 "$lsys" derive "$tmp/q.lsys" -n 1 --format json
same "derive queries json output" "$(cat "$tmp/out")" '[["F",0.5],["F",1],["A"],["?P",0,0,1.5],["?P",0,0,1.5]]'
expect "fmt --check queries" 0 "$lsys" fmt --check "$tmp/q.lsys"
printf 'axiom: A ?P(1, 2)\n' >"$tmp/q2.lsys"
expect "query arity" 65 "$lsys" check "$tmp/q2.lsys"
contains "query arity message" "$tmp/err" "q2.lsys:1:10: error: query module '?P' takes 3 parameters (x, y, z), found 2"

printf 'axiom: F(\nF --> G(x)\nA(a, a) --> B\n' >"$tmp/bad.lsys"
expect "check bad" 65 "$lsys" check "$tmp/bad.lsys"
contains "check reports file:line:col" "$tmp/err" "bad.lsys:1:"
expect "check good" 0 "$lsys" check "$src/examples/fig2-06-honda.lsys" "$src/examples/fig1-24a.lsys"
same "check prints nothing on success" "$(cat "$tmp/out" "$tmp/err")" ""
printf 'axiom: F\nF --> F : 0.5\nF --> G : 0.4\n' >"$tmp/warn.lsys"
expect "check warning only" 0 "$lsys" check "$tmp/warn.lsys"
contains "check warning text" "$tmp/err" "warning: the probabilities"

printf '# a comment\naxiom:F F[ +F ]   # trailing\nF-->FF\n' >"$tmp/f.lsys"
expect "fmt" 0 "$lsys" fmt "$tmp/f.lsys"
same "fmt output" "$(cat "$tmp/out")" "$(printf '# a comment\naxiom: FF[+F]  # trailing\nF --> FF')"
cp "$tmp/f.lsys" "$tmp/g.lsys"
expect "fmt --check unformatted" 1 "$lsys" fmt --check "$tmp/g.lsys"
expect "fmt -i" 0 "$lsys" fmt -i "$tmp/g.lsys"
expect "fmt --check formatted" 0 "$lsys" fmt --check "$tmp/g.lsys"
same "fmt -i leaves no temporary file" "$(ls "$tmp" | grep -c tmp)" "0"
expect "fmt bad" 65 "$lsys" fmt "$tmp/bad.lsys"

# mesh and render
for ext in obj ply stl glb gltf; do
  expect "mesh .$ext" 0 "$lsys" mesh "$src/examples/fig2-08-ternary.lsys" -n 3 -o "$tmp/t.$ext"
  [ -s "$tmp/t.$ext" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL mesh .$ext: no file"; }
done
[ -s "$tmp/t.mtl" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL mesh .obj: no .mtl"; }
expect "mesh --frustums" 0 "$lsys" mesh "$src/examples/fig1-24a.lsys" -n 2 --frustums -o "$tmp/f.stl"
expect "mesh bad extension" 2 "$lsys" mesh "$src/examples/fig1-24a.lsys" -o "$tmp/t.xyz"
expect "mesh -o names the input" 2 "$lsys" mesh "$tmp/p.lsys" -o "$tmp/p.lsys"
same "mesh -o input untouched" "$(head -1 "$tmp/p.lsys")" "define r = 0.5"
expect "mesh unwritable" 74 "$lsys" mesh "$src/examples/fig1-24a.lsys" -n 1 -o "$tmp/no/such/dir/t.glb"
same "no partial output" "$(ls "$tmp" | grep -c lsys-tmp)" "0"
expect "render" 0 "$lsys" render "$src/examples/fig1-24a.lsys" -n 3 -o "$tmp/a.png" --size 120x90
python3 - "$tmp/a.png" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL render png size"; }
import struct, sys
d = open(sys.argv[1], "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n"
w, h = struct.unpack(">II", d[16:24])
assert (w, h) == (120, 90), (w, h)
PY
expect "render --steps" 0 "$lsys" render "$src/examples/fig1-24a.lsys" -n 2 --steps -o "$tmp/s.png" --size 64x64
expect "render --steps --same-scale" 0 "$lsys" render "$src/examples/fig1-24a.lsys" -n 2 --steps --same-scale -o "$tmp/s2.png" --size 64x64
expect "render views" 0 "$lsys" render "$src/examples/fig1-25.lsys" -n 2 --view iso --perspective -o "$tmp/i.png" --size 64x64
printf '0 0 0\n1 0 0\n0 0 1\n' >"$tmp/c.xyz"
expect "render cloud" 0 "$lsys" render "$tmp/c.xyz" -o "$tmp/c.png" --size 64x64
expect "render cloud | tree" 0 "$lsys" render "$tmp/c.xyz" "$src/examples/fig1-24a.lsys" -n 2 -o "$tmp/cr.png" --size 64x64
printf '0 0 0\n1 nan 0\n' >"$tmp/bad.xyz"
expect "render bad cloud" 65 "$lsys" render "$tmp/bad.xyz" -o "$tmp/b.png"
expect "render bad size" 2 "$lsys" render "$src/examples/fig1-24a.lsys" -o "$tmp/x.png" --size 0x10
expect "render not png" 2 "$lsys" render "$src/examples/fig1-24a.lsys" -o "$tmp/x.jpg"
same "render failures leave no file" "$(ls "$tmp" | grep -c -E '^(b|x)\.')" "0"

# scan and compare
expect "scan" 0 "$lsys" scan "$src/examples/fig2-06-honda.lsys" -n 5 --width-scale 0.02 --angular-step 0.2 --noise 0.002 -o "$tmp/h.ply" --truth "$tmp/h.csv"
same "scan truth header" "$(head -1 "$tmp/h.csv")" "node_id,parent_id,x,y,z,radius"
expect "scan .xyz" 0 "$lsys" scan "$src/examples/fig2-06-honda.lsys" -n 3 --width-scale 0.02 --angular-step 0.5 -o "$tmp/h.xyz" --truth "$tmp/h3.csv"
expect "scan deterministic" 0 "$lsys" scan "$src/examples/fig2-06-honda.lsys" -n 5 --width-scale 0.02 --angular-step 0.2 --noise 0.002 -o "$tmp/h2.ply" --truth "$tmp/h2.csv" --threads 1
same "scan same cloud for a seed and any thread count" "$(cmp -s "$tmp/h.ply" "$tmp/h2.ply" && echo same)" "same"
expect "scan bad extension" 2 "$lsys" scan "$src/examples/fig2-06-honda.lsys" -o "$tmp/h.obj" --truth "$tmp/t.csv"
expect "scan --foliage synthetic" 0 "$lsys" scan "$src/examples/fig2-06-honda.lsys" -n 5 --width-scale 0.02 --angular-step 0.2 --foliage synthetic --twig-radius 0.05 -o "$tmp/hf.ply" --truth "$tmp/hf.csv"
same "foliage leaves the truth alone" "$(cmp -s "$tmp/h.csv" "$tmp/hf.csv" && echo same)" "same"
expect "scan --foliage synthetic .xyz" 0 "$lsys" scan "$src/examples/fig2-06-honda.lsys" -n 5 --width-scale 0.02 --angular-step 0.5 --foliage synthetic --twig-radius 0.05 -o "$tmp/hf.xyz" --truth "$tmp/hf5.csv"
same "scan labels points wood (0) and leaf (1) in a fifth column" "$(awk '{print NF, $5}' "$tmp/hf.xyz" | sort -u | tr '\n' ,)" "5 0,5 1,"
same "scan without leaves labels every point wood" "$(awk '{print NF, $5}' "$tmp/h.xyz" | sort -u | tr '\n' ,)" "5 0,"
expect "scan --foliage bad" 2 "$lsys" scan "$src/examples/fig2-06-honda.lsys" --foliage trees -o "$tmp/x.ply" --truth "$tmp/x.csv"
expect "compare self" 0 "$lsys" compare "$tmp/h.csv" "$tmp/h.csv" --tol 0.01
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL compare json"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
for k in ["recall", "precision", "chamfer", "hausdorff", "radius_error", "fork_recall",
          "fork_precision", "fork_confusion", "length_ratio", "nodes"]:
    assert k in d, k
assert d["recall"] == 1 and d["precision"] == 1 and d["hausdorff"] < 1e-9, d
PY
expect "compare against a partial skeleton" 0 "$lsys" compare "$tmp/h.csv" "$tmp/h3.csv" --tol 0.01
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL compare partial"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
assert d["recall"] < 0.9 and d["precision"] > 0.99 and d["length_ratio"] < 1, d
PY
printf 'node_id,parent_id,x\n' >"$tmp/bad.csv"
expect "compare bad file" 65 "$lsys" compare "$tmp/h.csv" "$tmp/bad.csv"
contains "compare names the line" "$tmp/err" "bad.csv:1"
expect "compare a cloud with itself" 0 "$lsys" compare "$tmp/h.ply" "$tmp/h.ply"
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL compare clouds json"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
assert list(d) == ["height_ratio", "crown_width_ratio", "iou_3d", "silhouette_iou",
                   "profile_correlation", "height", "crown_width", "voxel", "points"], list(d)
assert set(d["silhouette_iou"]) == {"front", "side", "top", "mean"}, d
ones = [d["height_ratio"], d["crown_width_ratio"], d["iou_3d"], d["profile_correlation"]]
assert ones + list(d["silhouette_iou"].values()) == [1.0] * 8, d
assert d["points"]["reference"] == d["points"]["other"] > 1000 and d["voxel"] > 0, d
PY
expect "compare clouds of two formats" 0 "$lsys" compare "$tmp/h.ply" "$tmp/h.xyz"
expect "scan a bench tree to compare with its grammar" 0 "$lsys" scan "$src/bench/trees/honda.lsys" --foliage none --angular-step 0.1 -o "$tmp/honda.ply" --truth "$tmp/honda.csv"
expect "compare a cloud with its grammar" 0 "$lsys" compare "$tmp/honda.ply" "$src/bench/trees/honda.lsys" --seeds 1,2 --stations 3 --threads 2
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL compare fidelity json"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
assert [s["seed"] for s in d["seeds"]] == [1, 2], d
for r in d["seeds"] + [d["mean"]]:
    assert r["iou_3d"] > 0.85 and r["silhouette_iou"]["mean"] > 0.9, r
    assert abs(r["height_ratio"] - 1) < 0.02 and r["profile_correlation"] > 0.95, r
PY
expect "compare a cloud with a changed grammar" 0 "$lsys" compare "$tmp/honda.ply" "$src/bench/trees/honda.lsys" --seeds 1 -D l0=1.5
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL compare changed grammar"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())["mean"]
assert d["height_ratio"] > 1.2 and d["iou_3d"] < 0.7, d
PY
expect "compare a cloud with an unknown define" 2 "$lsys" compare "$tmp/honda.ply" "$src/bench/trees/honda.lsys" -D nothere=1
expect "compare a skeleton with a cloud" 2 "$lsys" compare "$tmp/h.csv" "$tmp/h.ply"
contains "compare mixed inputs says what pairs" "$tmp/err" "two skeletons (.csv), two point clouds"
expect "compare a grammar with a cloud" 2 "$lsys" compare "$src/bench/trees/honda.lsys" "$tmp/honda.ply"
contains "compare grammar first says the order" "$tmp/err" "the cloud comes first"
expect "compare clouds with --tol" 2 "$lsys" compare "$tmp/h.ply" "$tmp/h.ply" --tol 0.1
contains "compare --tol says why" "$tmp/err" "--tol does not apply to point clouds"
expect "compare skeletons with --seeds" 2 "$lsys" compare "$tmp/h.csv" "$tmp/h.csv" --seeds 1
expect "compare clouds with --stations" 2 "$lsys" compare "$tmp/h.ply" "$tmp/h.ply" --stations 2
printf '0 0 1\n1 0 1\n0 1 1\n' >"$tmp/flat.xyz"
expect "compare a flat reference" 65 "$lsys" compare "$tmp/flat.xyz" "$tmp/h.ply"
contains "compare flat names the file" "$tmp/err" "flat.xyz: the cloud has no height"
expect "compare a flat reference with a grammar" 65 "$lsys" compare "$tmp/flat.xyz" "$src/bench/trees/honda.lsys"
expect "compare a missing cloud" 74 "$lsys" compare "$tmp/h.ply" "$tmp/none.ply"
expect "compare an empty seed" 2 "$lsys" compare "$tmp/honda.ply" "$src/bench/trees/honda.lsys" --seeds ""
expect "compare a bad cloud" 65 "$lsys" compare "$tmp/h.ply" "$tmp/bad.xyz"
printf 'axiom: A\n' >"$tmp/nothing.lsys"
expect "compare a grammar that draws nothing" 65 "$lsys" compare "$tmp/h.ply" "$tmp/nothing.lsys"
contains "compare names the grammar and the seed" "$tmp/err" "nothing.lsys: seed 1: "

# extract
expect "scan a tree to extract" 0 "$lsys" scan "$src/bench/trees/sympodial.lsys" -n 5 --angular-step 0.08 --noise 0.002 --tube-sides 24 -o "$tmp/t.ply" --truth "$tmp/t.csv"
expect "extract compact" 0 "$lsys" extract "$tmp/t.ply" -o "$tmp/t.lsys" --skeleton "$tmp/tx.csv" --tables "$tmp/tables" --report "$tmp/t.json" --measurements "$tmp/tm.csv" --qsm "$tmp/tq.csv"
same "measurements header" "$(head -1 "$tmp/tm.csv")" "source,dbh,dbh_residual,dbh_height,buttress,height,crown_base,crown_projection_area,volume_total,volume_trunk,volume_branches,branch_count_by_order,length_by_order"
same "measurements: one row" "$(wc -l <"$tmp/tm.csv")" "2"
same "qsm header" "$(head -1 "$tmp/tq.csv")" "radius,length,start_x,start_y,start_z,axis_x,axis_y,axis_z,parent,extension,branch,branch_order,position_in_branch"
same "qsm: a cylinder per skeleton edge" "$(($(wc -l <"$tmp/tq.csv") - 1))" "$(($(wc -l <"$tmp/tx.csv") - 2))"
contains "extract summary" "$tmp/err" "forks"
expect "extract --leaves keep" 0 "$lsys" extract "$tmp/t.ply" -o "$tmp/tk.lsys" --leaves keep --report "$tmp/tk.json"
same "--leaves keep: nothing classified, nothing removed" "$(python3 -c "import json, sys; l = json.load(open(sys.argv[1]))['leaves']; print(l['mode'], l['classified'], l['removed'])" "$tmp/tk.json")" "keep 0 False"
expect "extract --leaves bogus" 2 "$lsys" extract "$tmp/t.ply" -o "$tmp/tk.lsys" --leaves bogus
expect "extracted compact grammar checks clean" 0 "$lsys" check "$tmp/t.lsys"
same "extracted compact grammar has no diagnostics" "$(cat "$tmp/out" "$tmp/err")" ""
expect "extracted compact grammar is formatted" 0 "$lsys" fmt --check "$tmp/t.lsys"
expect "extracted compact grammar derives" 0 "$lsys" derive "$tmp/t.lsys" --stats
for table in nodes segments segment-nodes parameters; do
  same "extract table $table" "$(test -s "$tmp/tables/$table.csv" && echo yes)" "yes"
done
same "Table 1 header" "$(head -1 "$tmp/tables/nodes.csv")" "node,parent,children,x,y,z,radius,layer"
expect "extracted skeleton against the truth" 0 "$lsys" compare "$tmp/t.csv" "$tmp/tx.csv" --tol 0.03
python3 - "$tmp/out" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL extract accuracy"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
assert d["recall"] > 0.85 and d["precision"] > 0.85, d
PY
python3 - "$tmp/t.json" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL extract report"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())
assert d["grammar"]["mode"] == "compact" and d["grammar"]["productions"] > 0, d
assert d["topology"]["segments"] > 3 and d["points"]["read"] > 1000, d
f = d["regrowth"]["fidelity"]
assert f["stations"] == 3 and [s["seed"] for s in f["seeds"]] == [1, 2, 3], f
m = f["mean"]
assert 0.9 < m["height_ratio"] < 1.1 and 0.8 < m["crown_width_ratio"] < 1.2, m
assert m["iou_3d"] > 0.3 and m["silhouette_iou"]["mean"] > 0.6 and m["profile_correlation"] > 0.8, m
t = d["tree"]
assert 0 < t["volume"]["trunk"] < t["volume"]["total"] and t["height"]["value"] > 0, t
assert all("method" in v for v in t.values()), t
PY
expect "extract exact" 0 "$lsys" extract "$tmp/t.ply" -o "$tmp/te.lsys" --mode exact --report "$tmp/te.json" --slicing height
expect "extracted exact grammar checks clean" 0 "$lsys" check "$tmp/te.lsys"
same "extracted exact grammar has no diagnostics" "$(cat "$tmp/out" "$tmp/err")" ""
expect "extracted exact grammar is formatted" 0 "$lsys" fmt --check "$tmp/te.lsys"
python3 - "$tmp/te.json" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL exact regrowth"; }
import json, sys
d = json.loads(open(sys.argv[1]).read())["regrowth"]
assert d["recall"] >= 0.99 and d["precision"] >= 0.99, d
assert d["fidelity"]["mean"]["iou_3d"] > 0.6, d["fidelity"]["mean"]
PY
awk 'NR == 1 || NR % 2 == 0 { print $1, $3, -$2 }' "$tmp/h.xyz" >"$tmp/yup.xyz"
expect "extract --up y" 0 "$lsys" extract "$tmp/yup.xyz" --up y -o "$tmp/y.lsys" --skeleton "$tmp/y.csv"
python3 - "$tmp/y.csv" <<'PY' && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL --up y skeleton frame"; }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
span = lambda k: max(float(r[k]) for r in rows) - min(float(r[k]) for r in rows)
assert len(rows) > 3 and span("y") > span("z") and span("y") > span("x"), (span("x"), span("y"), span("z"))
PY
printf '1 2 3\n4 5 nan\n' >"$tmp/nan.xyz"
expect "extract NaN" 65 "$lsys" extract "$tmp/nan.xyz" -o "$tmp/nan.lsys"
contains "extract NaN names the line" "$tmp/err" "nan.xyz:2"
same "extract NaN leaves no output" "$(ls "$tmp/nan.lsys" 2>/dev/null)" ""
printf '1 2 3\n' >"$tmp/one.xyz"
expect "extract one point" 65 "$lsys" extract "$tmp/one.xyz" -o "$tmp/one.lsys"
contains "extract one point says why" "$tmp/err" "too few"
expect "extract missing cloud" 74 "$lsys" extract "$tmp/none.ply" -o "$tmp/none.lsys"
printf 'LASF' >"$tmp/x.laz"
expect "extract LAZ" 65 "$lsys" extract "$tmp/x.laz" -o "$tmp/x.lsys"
contains "extract LAZ names the header" "$tmp/err" "x.laz: header: the file ends inside the header"
expect "extract -o the input" 2 "$lsys" extract "$tmp/t.ply" -o "$tmp/t.ply"
expect "extract -o not .lsys" 2 "$lsys" extract "$tmp/t.ply" -o "$tmp/t.txt"
expect "extract bad mode" 2 "$lsys" extract "$tmp/t.ply" -o "$tmp/t2.lsys" --mode fast

# convert: a cloud through each written format comes back as it was read, colours kept
printf '1000.25 2000.5 3.125 255 0 10\n1000.75 2001.0 4.0 0 128 255\n1001.0 2000.0 5.5 12 34 56\n' >"$tmp/c.xyz"
expect "convert xyz to las" 0 "$lsys" convert "$tmp/c.xyz" -o "$tmp/c.las"
contains "convert says what it wrote" "$tmp/err" "3 points with colours"
expect "convert las to ply" 0 "$lsys" convert "$tmp/c.las" -o "$tmp/c.ply"
expect "convert ply to xyz" 0 "$lsys" convert "$tmp/c.ply" -o "$tmp/c2.xyz"
same "convert round trip" "$(cat "$tmp/c2.xyz")" "$(printf '1000.250000 2000.500000 3.125000 255 0 10\n1000.750000 2001.000000 4.000000 0 128 255\n1001.000000 2000.000000 5.500000 12 34 56')"
expect "convert to an unknown format" 2 "$lsys" convert "$tmp/c.xyz" -o "$tmp/c.obj"
expect "convert a grammar" 2 "$lsys" convert "$tmp/p.lsys" -o "$tmp/p.xyz"
expect "convert a bad cloud" 65 "$lsys" convert "$tmp/x.laz" -o "$tmp/unread.xyz"
same "convert leaves no output on error" "$(ls "$tmp/unread.xyz" 2>/dev/null)" ""
expect "convert e57" 0 "$lsys" convert "$src/fuzz/seeds/cloud/scans.e57" -o "$tmp/e57.xyz"
contains "convert e57 reads both scans" "$tmp/err" "62 points"
head -c 2048 "$src/fuzz/seeds/cloud/scans.e57" >"$tmp/cut.e57"
expect "convert a cut e57" 65 "$lsys" convert "$tmp/cut.e57" -o "$tmp/cut.xyz"
contains "convert a cut e57 says so" "$tmp/err" "cut.e57: header: the header says the file is 4096 bytes, but it is 2048 (cut short?)"

for cmd in "" derive check fmt mesh render scan extract compare demo convert; do
  expect "help $cmd" 0 "$lsys" $cmd --help
  contains "help $cmd exit statuses" "$tmp/out" "Exit status"
done
expect "compare help" 0 "$lsys" compare --help
for text in "--seeds" "--stations" "--tol" "--up" "GRAMMAR.lsys" "a .csv is a skeleton here"; do
  contains "compare help $text" "$tmp/out" "$text"
done
expect "derive help lists flags" 0 "$lsys" derive --help
for flag in -n -D --seed --format --stats --threads --max-modules --dialect; do
  contains "derive help $flag" "$tmp/out" -- "$flag"
done

# cpfg files: read by extension or --dialect, converted to .lsys where they can be.
cat >"$tmp/koch.l" <<'CPFG'
#define ANGLE 60
Lsystem: 1
derivation length: 2
Axiom: #(0.5)F
F --> F+(ANGLE)F--(ANGLE)F+(ANGLE)F
endlsystem
CPFG
expect "derive cpfg" 0 "$lsys" derive "$tmp/koch.l" -n 1
same "derive cpfg output" "$(tr -d ' ' <"$tmp/out")" "#(0.5)F+(60)F--(60)F+(60)F"
cp "$tmp/koch.l" "$tmp/koch.txt"
expect "check --dialect cpfg" 0 "$lsys" check --dialect cpfg "$tmp/koch.txt"
expect "check a cpfg file as .lsys" 65 "$lsys" check --dialect lsys "$tmp/koch.l"
expect "convert cpfg" 0 "$lsys" convert "$tmp/koch.l" -o "$tmp/koch.lsys"
contains "convert cpfg writes the width module quoted" "$tmp/koch.lsys" 'axiom: `#`(0.5) F'
expect "derive converted" 0 "$lsys" derive "$tmp/koch.lsys"
same "converted derives the same" "$(tr -d ' ' <"$tmp/out")" \
  "$("$lsys" derive "$tmp/koch.l" | tr -d ' ')"
expect "converted is formatted" 0 "$lsys" fmt --check "$tmp/koch.lsys"
cat >"$tmp/blocks.l" <<'CPFG'
Lsystem: 1
Start: {n = 0;}
Axiom: A
A : {n = n + 1;} * --> B(n)
endlsystem
CPFG
expect "convert refuses blocks" 65 "$lsys" convert "$tmp/blocks.l" -o "$tmp/blocks.lsys"
contains "convert names the block" "$tmp/err" "blocks.l:2:9: error: cannot be written in .lsys: a statement block"
[ ! -e "$tmp/blocks.lsys" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL convert left a file"; }
expect "convert a cpfg file to a cloud" 2 "$lsys" convert "$tmp/koch.l" -o "$tmp/koch.ply"
expect "fmt refuses cpfg" 2 "$lsys" fmt "$tmp/koch.l"
contains "fmt points at convert" "$tmp/err" "lsys convert"

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
