#!/usr/bin/env bash
# Installs what is missing from Debian 12's apt, then configures and builds AdaptSPH in build/.
# Safe to run again: it installs nothing that is present and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ccache pkg-config git
  libboost-dev libboost-program-options-dev   # Boost.DLL (header-only) and program_options
  libmuparser-dev libeigen3-dev libvtk9-dev
  libgtest-dev libgmock-dev
  clang libclang-rt-14-dev                    # libFuzzer for the deck-parser fuzz test
  paraview                                    # pvbatch, for the ParaView test (tests/paraview)
  # Not python3-paraview: on Debian 12 it conflicts with python3-vtk9, which libvtk9-dev needs, so
  # apt would remove libvtk9-dev. Without it pvbatch cannot run Python and the ParaView test is
  # skipped; see tests/paraview/CMakeLists.txt for using an unpacked copy.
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

jobs=$(nproc 2>/dev/null || echo 2)
echo "== configuring and building in build/ ($jobs jobs)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j "$jobs"
