#!/usr/bin/env bash
# Bit-identity check between two builds: renders the frames of tools/image_hashes/main.cpp (every
# scene of scenes/ and the GPU tests' volumes, every technique, pruning on and off) with the
# working tree's vkvol and with REV's (default db5beb7, before the frame-plan redesign), on this
# machine's default Vulkan device, and diffs the hashes. Exit 0 when every image is identical.
#   tools/image_hashes.sh [REV]
# The MNI152 scenes take part when data/ holds the template (README).
set -euo pipefail
shopt -s inherit_errexit  # a failed build inside $(hashes_of …) stops the script
root="$(cd "$(dirname "$0")/.." && pwd)"
rev="${1:-db5beb7}"
work="$root/build-hashes"
mkdir -p "$work"

# One vkvol, configured, built and installed under $work/$name; prints the hash list file.
hashes_of() {
  local name="$1" src="$2"
  cmake -S "$src" -B "$work/$name/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVKVOL_BUILD_TESTS=OFF \
    -DVKVOL_BUILD_APPS=OFF >/dev/null
  cmake --build "$work/$name/build" -j "$(nproc)" >/dev/null
  cmake --install "$work/$name/build" --prefix "$work/$name/prefix" >/dev/null
  cmake -S "$root/tools/image_hashes" -B "$work/$name/tool" -G Ninja -DCMAKE_PREFIX_PATH="$work/$name/prefix" \
    -DVKVOL_SOURCE="$root" >/dev/null
  cmake --build "$work/$name/tool" >/dev/null
  (cd "$root" && "$work/$name/tool/vkvol_image_hashes" "$root") >"$work/$name.txt"
  echo "$work/$name.txt"
}

if [ ! -d "$work/src-$rev" ]; then
  git -C "$root" worktree add -f "$work/src-$rev" "$rev" >/dev/null 2>&1
fi
before="$(hashes_of "rev-$rev" "$work/src-$rev")"
after="$(hashes_of current "$root")"
if diff "$before" "$after"; then
  echo "image_hashes: all $(wc -l <"$after") frames bit-identical to $rev"
else
  echo "image_hashes: frames differ from $rev (above: < $rev, > working tree)" >&2
  exit 1
fi
