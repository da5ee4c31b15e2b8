#!/usr/bin/env bash
# Installs every build and test dependency of vkvol from Debian 12 packages. Idempotent: it
# touches apt only when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools
  libglm-dev libopenexr-dev libpng-dev zlib1g-dev nlohmann-json3-dev libvtk9-dev libgtest-dev valgrind
  python3-dev python3-venv
  libglfw3-dev libimgui-dev xvfb xauth xdotool
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "vkvol setup: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
