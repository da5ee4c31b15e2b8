#!/usr/bin/env bash
# Sanitizer and fuzzing pass: builds the unit and stability tests and the libFuzzer targets with
# Clang, AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ (one build: the fuzzers
# link the engine's own parser objects), runs the tests and the API fuzzer, then runs each libFuzzer
# target for VKVOL_FUZZ_SECONDS (default 12) on its seed corpus, one per core at a time. Called by
# tools/test.sh; VKVOL_SKIP_SANITIZE=1 skips it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="$(nproc)"
seconds="${VKVOL_FUZZ_SECONDS:-12}"

# Leak checking is off: lavapipe's LLVM JIT and the validation layers keep allocations for the
# life of the process, which LeakSanitizer would report on every GPU test.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

say_time() { echo "vkvol sanitize: $1 in $((SECONDS - phase)) s" >&2; phase=$SECONDS; }
phase=$SECONDS
installed="$(dpkg-query -W -f='${Status}\n' clang-14 libclang-rt-14-dev 2>/dev/null | grep -c "install ok installed" || true)"
if [ "$installed" -ne 2 ]; then
  echo "vkvol sanitize: installing clang-14 and its runtimes (the sanitizer build and libFuzzer)" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends clang-14 libclang-rt-14-dev
fi
# Clang, not GCC: it compiles the instrumented engine and tests in 222 s against GCC's 268 s here,
# and the suite then sees both compilers (the main build is GCC's). -O1 with line tables only
# (NDEBUG as in the main build): reports still name functions and lines.
asan="$root/build-asan"
grep -qs "CMAKE_CXX_COMPILER:.*clang++-14" "$asan/CMakeCache.txt" || rm -rf "$asan"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$asan" -G Ninja -DVKVOL_SANITIZE=address,undefined -DVKVOL_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=Asan -DCMAKE_CXX_FLAGS_ASAN="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_ASAN="-O1 -g1 -DNDEBUG" >/dev/null
targets=(scene_json tf_json tf_import raw_volume nrrd_header nrrd_volume meta_image vti legacy_vtk nifti)
cmake --build "$asan" -j "$jobs" --target vkvol_unit_tests vkvol_stability_tests vkvol_fuzz_api "${targets[@]/#/vkvol_fuzz_}"
say_time "installed Clang and built the ASan+UBSan tests and fuzz targets"
ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs" --timeout 900 -L 'unit|stability'
say_time "ran them"
# The public API with random values through set_volume, plan and render, on the engine built
# with the sanitizers and validation on (a seeded random driver rather than libFuzzer: only the
# parser layers carry coverage instrumentation).
echo "vkvol sanitize: driving the API with random values for ${seconds}s" >&2
VKVOL_FUZZ_REPORT=1 "$root/build-asan/tests/vkvol_fuzz_api" -seconds="$seconds" -seed="${VKVOL_FUZZ_SEED:-1}" >&2
say_time "drove the API"

# Seeds for the loaders: small valid files of every encoding, from the test suite's own writers
# (built in build/ by tools/test.sh).
seeds="$asan/fuzz-seeds"
rm -rf "$seeds"
cmake --build "$root/build" --target vkvol_fuzz_seeds >/dev/null
"$root/build/tests/vkvol_fuzz_seeds" "$seeds"
fuzz_one() {
  local t="$1" work="$asan/fuzz-corpus/$1" log="$asan/fuzz_$1.log" rc=0 c
  mkdir -p "$work"
  # New inputs go to the build tree; the committed seeds (and past crashes) are read only.
  local corpora=()
  for c in "$root/tests/fuzz/corpus/$t" "$seeds/$t"; do [ -d "$c" ] && corpora+=("$c"); done
  # The loaders allocate what a (small) input declares: at most 1032 times its size, so the memory
  # limit stays far from any input libFuzzer generates (-max_len 64 KiB). Leaks are checked too.
  (cd "$asan" && ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" \
    "./tests/fuzz/vkvol_fuzz_$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 "$work" "${corpora[@]}") >"$log" 2>&1 || rc=$?
  grep -E '^stat::number_of_executed_units|ERROR|SUMMARY|Test unit written' "$log" | sed "s/^/$t: /" >&2 || true
  if [ "$rc" -ne 0 ]; then
    echo "vkvol sanitize: fuzz_$t failed (exit $rc); see $log" >&2
    return 1
  fi
}
# One fuzzer per core at a time: each is single-threaded.
echo "vkvol sanitize: fuzzing ${#targets[@]} loaders for ${seconds}s each, $jobs at a time" >&2
failed=0
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  pids=()
  for t in "${targets[@]:i:jobs}"; do
    fuzz_one "$t" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
done
say_time "fuzzed the loaders"
[ "$failed" -eq 0 ] || exit 1
