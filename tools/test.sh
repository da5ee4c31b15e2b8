#!/usr/bin/env bash
# Builds vkvol and runs the whole test suite (unit, GPU on the default Vulkan device with
# validation, CLI, stability, embedding), installing dependencies first, then the Python package's
# tests in a virtual environment (tools/python.sh), valgrind memcheck over the loaders and the CLI
# error table (tools/valgrind.sh) and the sanitizer and fuzzing pass (tools/sanitize.sh). Extra
# arguments go to ctest and skip those passes; VKVOL_SKIP_SANITIZE=1 skips the last two. Each
# pass says how long it took, so the suite's time (CI allows 20 minutes) stays visible.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
timed() {
  local start=$SECONDS
  "$@"
  echo "vkvol test: $(basename "$1") took $((SECONDS - start)) s" >&2
}
# Line tables only (-g1): failures still name functions and lines, and full debug info would
# double the compile time (measured 16 s against 9 s on the largest file).
timed "$root/tools/build.sh" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"
timed ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)" --timeout 900 "$@"
if [ $# -eq 0 ]; then
  timed "$root/tools/python.sh"
fi
if [ $# -eq 0 ] && [ "${VKVOL_SKIP_SANITIZE:-0}" != 1 ]; then
  timed "$root/tools/valgrind.sh"
  timed "$root/tools/sanitize.sh"
fi
echo "vkvol test: all passed in $SECONDS s" >&2
