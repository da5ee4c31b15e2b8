#!/usr/bin/env bash
# Valgrind memcheck over the loaders and the CLI's error table: the loader unit tests run under
# memcheck, and every row of the CLI error table runs the vkvol binary under memcheck (through
# $VKVOL_TEST_CLI), so an invalid read or write, a use of uninitialised memory or an invalid free
# fails the run (--error-exitcode). Leaks are not checked: the Vulkan driver and VTK keep
# allocations for the life of the process. Called by tools/test.sh; expects build/ to be built.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build"
logs="$build/valgrind"
rm -rf "$logs"
mkdir -p "$logs"
memcheck=(valgrind -q --error-exitcode=99 --leak-check=no --suppressions="$root/tests/valgrind.supp")

echo "vkvol valgrind: loader and input tests" >&2
"${memcheck[@]}" --log-file="$logs/unit.%p.log" "$build/tests/vkvol_unit_tests" \
  --gtest_filter='Loaders*:InputFile*:TextFiles*:StrictJson*:Printable*:SceneFile*:TransferFunction*' >"$logs/unit.out" 2>&1 ||
  { cat "$logs/unit.out" "$logs"/unit.*.log >&2; echo "vkvol valgrind: loader tests failed" >&2; exit 1; }

# The CLI rows run vkvol through this wrapper; a memcheck error makes vkvol exit 99, which no row
# expects. Rows that fail only after rendering or at a device limit are left out: under memcheck
# each spends 10-40 s in the driver's shader compiler (two thirds of this pass), while the host code
# they reach after the device is the engine's, which the sanitizer pass runs under ASan and UBSan.
# Other rows still create a device under memcheck (DeviceEmpty, BackgroundHugeInScene).
device_rows='DiskFull|LightIntensityHugeInScene|AxisAlignedStackOverTheLayerLimit|VolumeOverThe3DImageLimit|OrthoHeightHugeExplainOnly'
wrapper="$logs/vkvol.sh"
printf '#!/bin/sh\nexec %s --log-file=%s/vkvol.%%p.log %s "$@"\n' "${memcheck[*]}" "$logs" "$build/apps/vkvol" >"$wrapper"
chmod +x "$wrapper"
echo "vkvol valgrind: the CLI error table, vkvol under memcheck" >&2
if ! VKVOL_TEST_CLI="$wrapper" ctest --test-dir "$build" -j "$(nproc)" --timeout 900 -R 'CliErrors' -E "$device_rows" \
  >"$logs/cli.out" 2>&1; then
  grep -l . "$logs"/vkvol.*.log 2>/dev/null | head -5 | xargs -r cat >&2
  tail -20 "$logs/cli.out" >&2
  echo "vkvol valgrind: the CLI error table failed under memcheck" >&2
  exit 1
fi
echo "vkvol valgrind: clean ($(ls "$logs"/vkvol.*.log | wc -l) vkvol runs, $(ls "$logs"/unit.*.log | wc -l) test process)" >&2
