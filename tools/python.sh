#!/usr/bin/env bash
# Builds the Python package into a virtual environment (build/python-venv) exactly as the README's
# `pip install ./python` does, on the engine installed into build/stage, and runs its tests with
# pytest. Expects build/ to be built (tools/build.sh). Extra arguments go to pytest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/build/python-venv"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
  echo "vkvol python: creating $venv" >&2
  "$python" -m venv "$venv"
fi
# The build backend and test tools, pinned so a run today builds what it built yesterday.
"$venv/bin/pip" install -q --disable-pip-version-check \
  "scikit-build-core==0.11.6" "nanobind==2.12.0" "numpy>=1.22" "pytest>=7"

cmake --install "$root/build" --prefix "$root/build/stage" >/dev/null
echo "vkvol python: pip install ./python" >&2
"$venv/bin/pip" install -q --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps \
  -Ccmake.define.CMAKE_PREFIX_PATH="$root/build/stage" "$root/python"

# The tests drive the installed package from outside the source tree, as a user's script would.
cd "$root/build"
VKVOL_CLI="$root/build/apps/vkvol" VKVOL_REPO="$root" "$venv/bin/python" -m pytest -q -p no:cacheprovider \
  "$root/python/tests" "$@"
