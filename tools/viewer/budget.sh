#!/usr/bin/env bash
# The viewer's frame budget on a scene: replays a recorded orbit and light drag (orbit_events.json:
# 60 moving frames, two refinements), offscreen and in a window under Xvfb, and prints each run's
# summary (interactive frames' median and maximum time against --frame-budget, full frames'
# median). Usage: tools/viewer/budget.sh [SCENE_OR_VOLUME [view flags]]; default scenes/demo.json.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
vkvol="$root/build/apps/vkvol"
scene=("${@:-$root/scenes/demo.json}")
events="$root/tools/viewer/orbit_events.json"
echo "offscreen:"
"$vkvol" view "${scene[@]}" --events "$events" --offscreen 2>&1 | grep -E "full frame|interactive frames"
echo "window (Xvfb):"
xvfb-run -a -s "-screen 0 1280x1024x24" "$vkvol" view "${scene[@]}" --events "$events" 2>&1 |
  grep -E "full frame|interactive frames"
