#!/usr/bin/env bash
# Configures and builds vkvol into build/ (dependencies first). Extra arguments go to CMake's
# configure step, e.g. tools/build.sh -DCMAKE_BUILD_TYPE=Debug.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/tools/setup.sh"
cmake -S "$root" -B "$root/build" -G Ninja "$@" >/dev/null
cmake --build "$root/build" -j "$(nproc)"
