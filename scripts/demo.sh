#!/usr/bin/env bash
# Quick start, part one: set up, build, and run the main job on a built-in example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
build/lsys demo -o build/demo
