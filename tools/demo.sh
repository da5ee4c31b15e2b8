#!/usr/bin/env bash
# Renders the built-in demo scene to out/demo.png and out/demo.exr, installing and building
# whatever is missing first.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/tools/build.sh"
mkdir -p "$root/out"
cd "$root"
build/apps/vkvol render scenes/demo.json -o out/demo.png -o out/demo.exr
