#!/usr/bin/env bash
# Translucency against true multiple scattering (issue 17, docs/MODEL.md "Physical indirect
# light"): for each scene, single scattering (half-angle) and Kniss's hand-set translucency, then
# the physical model, all measured by `vkvol bench --reference ms` against one path-traced
# reference per scene (cached, shared by the two files). MS_SAMPLES paths per pixel (default
# 4096; ~10 minutes for the three scenes on two cores). Prints one line per point.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
vkvol=${VKVOL:-$root/build/apps/vkvol}
out=${OUT:-$root/out/translucency}
samples=${MS_SAMPLES:-4096}
mkdir -p "$out"
run() {  # scene techniques
  "$vkvol" bench "$here/$1.json" --size 128x128 --error-size 128x128 --sweep "technique=$2" --sweep slices=256 \
    --sweep precision=32f --sweep light-buffer=1 --frames 3 --no-ceiling --reference ms --ms-samples "$samples" \
    --out "$out/$1" --cache "$out/cache" > /dev/null
  # scene, technique, GPU ms (median), relative RMSE over RGB, the reference's noise
  awk -F, -v s="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { printf "%-16s %-12s %8.1f ms  %6.2f %%  (reference noise %.2f %%)\n", s, $col["technique"], $col["gpu_ms_median"],
             100 * $col["rel_rmse"], 100 * $col["reference_noise"] }' "$out/$1/bench.csv"
}
for scene in cloud wax marble; do
  run "${scene}_kniss" half-angle,translucent
  run "${scene}_physical" translucent
done
