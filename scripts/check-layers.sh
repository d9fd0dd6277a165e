#!/usr/bin/env bash
# The layering check: fails when a folder includes one it must not. Floors, bottom up:
#   core/      nothing of ours but core
#   grammar/   core
#   compiler/  grammar, core (and its own IR, compiler/ir)
#   runtime/   the compiler's IR (lsys/ir) and core, never the compiler's parser or AST
#   extractor/ the compiler, core, and runtime's derive, turtle, grow, skeleton and scan (never
#              render)
#   libraries  never the CLI (cli/) or the web front end (web/)
# Usage: check-layers.sh [ROOT] (default: this checkout). Prints every offending include as
# FILE:LINE: FOLDER must not include HEADER, and exits 1 if there is one.
set -euo pipefail
root="${1:-$(dirname "$0")/..}"
cd "$root"

# The headers a folder may include, as patterns over the path inside lsys/.
allowed() {
  case "$1" in
    core) echo 'core/' ;;
    grammar) echo 'core/ grammar/' ;;
    compiler) echo 'core/ grammar/ compiler/ ir/' ;;
    runtime) echo 'core/ ir/ derive/ turtle/ grow/ mesh/ export/ render/ scan/ skeleton/ runtime/' ;;
    extractor) echo 'core/ grammar/ compiler/ ir/ derive/ turtle/ grow/ skeleton/ scan/ extractor/' ;;
  esac
}

status=0
for floor in core grammar compiler runtime extractor; do
  [ -d "$floor" ] || continue
  allow=$(allowed "$floor")
  while IFS=: read -r file line text; do
    header=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]([^>"]*)[>"].*/\1/' <<<"$text")
    ok=0
    case "$header" in
      lsys/*)
        for a in $allow; do [[ ${header#lsys/} == "$a"* ]] && ok=1; done ;;
      *cli/* | *web/* | ../*) ok=0 ;;  # a path out of the folder: never a library's business
      *) ok=1 ;;                       # the standard library, third parties, own private headers
    esac
    if [ $ok -eq 0 ]; then
      echo "$file:$line: $floor/ must not include $header" >&2
      status=1
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include' "$floor" --include='*.cpp' --include='*.hpp' --include='*.h' || true)
done
[ $status -eq 0 ] && echo "layers: every include is allowed"
exit $status
