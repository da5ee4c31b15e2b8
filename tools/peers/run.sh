#!/usr/bin/env bash
# Runs tools/peers/vtk_peers.py (vkvol against VTK's volume mappers on the same scenes) in its own
# virtual environment, build/peers-venv: VTK's PyPI wheel, numpy, and the vkvol package built from
# python/ on the engine installed in build/stage, as tools/python.sh builds it. Arguments go to the
# script; `tools/peers/run.sh --help` lists them.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
venv="$root/build/peers-venv"
python="${PYTHON:-python3}"
pip=("$venv/bin/pip" install -q --disable-pip-version-check)

if [ ! -x "$venv/bin/python" ]; then
  echo "peers: creating $venv" >&2
  "$python" -m venv "$venv"
fi
# Pinned, so that a rerun compares against the same peer.
"${pip[@]}" "vtk==9.7.2" "numpy>=1.22" "scikit-build-core==0.11.6" "nanobind==2.12.0"

# The vkvol package, rebuilt when the installed engine is newer than the one it was built on. It is
# built in a scratch directory, so python/build (tools/python.sh's) is left alone.
stage="$root/build/stage"
stamp="$venv/.vkvol-engine-stamp"
if [ ! -e "$stage/lib/libvkvol.so" ]; then
  echo "peers: no engine in build/stage; run tools/build.sh and tools/python.sh first" >&2
  exit 1
fi
if [ ! -e "$stamp" ] || [ "$stage/lib/libvkvol.so" -nt "$stamp" ]; then
  scratch="$(mktemp -d)"
  echo "peers: pip install ./python (on build/stage)" >&2
  "${pip[@]}" --no-build-isolation --force-reinstall --no-deps \
    -Ccmake.define.CMAKE_PREFIX_PATH="$stage" -Cbuild-dir="$scratch" "$root/python"
  rm -rf "$scratch"
  touch "$stamp"
fi

cd "$root"
exec "$venv/bin/python" "$root/tools/peers/vtk_peers.py" "$@"
