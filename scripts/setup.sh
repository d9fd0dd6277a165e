#!/usr/bin/env bash
# Installs every build and test dependency from Debian packages. Idempotent; run as root (or
# with sudo available) on a fresh Debian 12 machine.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  tao-pegtl-dev libfmt-dev libeigen3-dev libglm-dev libosmesa6-dev doctest-dev
  libcli11-dev nlohmann-json3-dev libexpat1-dev libpng-dev libembree-dev
  python3 valgrind
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm (the LAZ tests' independent decoder), unless a node of another origin is there.
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# laz-perf (LASzip compiled to WebAssembly) from npm into build-npm/, for tests/laz; without
# it (no network) those tests are skipped.
npm_dir="$(cd "$(dirname "$0")/.." && pwd)/build-npm"
if [ ! -d "$npm_dir/node_modules/laz-perf" ]; then
  echo "setup: installing laz-perf from npm into $npm_dir" >&2
  npm install --prefix "$npm_dir" --no-audit --no-fund --silent laz-perf@0.0.7 >/dev/null ||
    echo "setup: laz-perf could not be installed; the LAZ tests will be skipped" >&2
fi
