#!/usr/bin/env bash
# Builds vkvol and runs the whole test suite (unit, GPU on the default Vulkan device with
# validation, CLI, stability, embedding), installing dependencies first, then valgrind memcheck
# over the loaders and the CLI error table (tools/valgrind.sh) and the sanitizer and fuzzing pass
# (tools/sanitize.sh). Extra arguments go to ctest and skip those passes, as does
# VKVOL_SKIP_SANITIZE=1.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/tools/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)" --timeout 900 "$@"
if [ $# -eq 0 ] && [ "${VKVOL_SKIP_SANITIZE:-0}" != 1 ]; then
  "$root/tools/valgrind.sh"
  "$root/tools/sanitize.sh"
fi
