#!/usr/bin/env bash
# Builds vkvol and runs the whole test suite (unit, GPU on the default Vulkan device with
# validation, CLI, embedding), installing dependencies first. Extra arguments go to ctest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/tools/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)" --timeout 900 "$@"
