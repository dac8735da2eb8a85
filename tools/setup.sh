#!/usr/bin/env bash
# Installs what is missing from Debian 12's apt, then configures and builds AdaptSPH in build/.
# Safe to run again: it installs nothing that is present and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ccache pkg-config git
  libboost-dev libboost-program-options-dev   # Boost.DLL (header-only) and program_options
  libmuparser-dev libeigen3-dev libvtk9-dev
  libhdf5-dev                                 # checkpoints (framework/src/run/checkpoint.cpp)
  libgtest-dev libgmock-dev
  clang libclang-rt-14-dev                    # libFuzzer for the deck-parser fuzz test
  paraview                                    # pvbatch, for the ParaView test (tests/paraview)
  xvfb xauth                                  # xvfb-run: a display for pvbatch renders (docs pictures)
  python3-matplotlib                          # the pictures of `adaptsph pattern-map` and `adaptsph study`
  python3-h5py                                # the checkpoint layout test reads a checkpoint as a user would (tests/restart)
  calculix-ccx                                # ccx: the notched specimen's FE reference (tools/fe, tests/notched)
  gmsh                                        # its mesh (tools/fe/notched_reference.py)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# pvbatch needs ParaView's Python modules (python3-paraview), but on Debian 12 that package
# conflicts with python3-vtk9, which libvtk9-dev needs. So the package is unpacked privately
# (apt-get download + dpkg-deb -x, nothing installed) and only the ParaView test points at it.
pv_python=""
pv_dir=$(pwd)/.cache/python3-paraview
if [ -d "$pv_dir/usr/lib/python3/dist-packages/paraview" ]; then
  pv_python=$pv_dir/usr/lib/python3/dist-packages
elif command -v pvbatch >/dev/null && command -v apt-get >/dev/null; then
  echo "== unpacking python3-paraview into .cache/ for the ParaView test"
  tmp=$(mktemp -d)
  if (cd "$tmp" && apt-get download python3-paraview >/dev/null 2>&1) ||
     { apt-get update -qq && (cd "$tmp" && apt-get download python3-paraview >/dev/null 2>&1); }; then
    mkdir -p "$pv_dir" && dpkg-deb -x "$tmp"/python3-paraview_*.deb "$pv_dir"
    pv_python=$pv_dir/usr/lib/python3/dist-packages
  else
    echo "   (could not download python3-paraview; the ParaView test will be skipped)"
  fi
  rm -rf "$tmp"
fi

jobs=$(nproc 2>/dev/null || echo 2)
echo "== configuring and building in build/ ($jobs jobs)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DADAPTSPH_PARAVIEW_PYTHONPATH="$pv_python" >build-configure.log 2>&1 ||
  { cat build-configure.log; exit 1; }
cmake --build build -j "$jobs"
