#!/usr/bin/env bash
# Installs blastsim's build and run dependencies from Debian 12 packages. A no-op when they
# are all present. Needs root (or sudo) only when something is missing.
#   --with-reader (or BLAST_INSTALL_READER=1): also ParaView 5.11 and its Python modules, the
#   real XDMF reader with which tests/unit/io/xdmf_reader_check.py opens scene.xdmf (skipped
#   without it). python3-paraview replaces python3-vtk9, which lacks the XDMF readers.
set -euo pipefail

with_reader="${BLAST_INSTALL_READER:-0}"
for arg in "$@"; do
  case "$arg" in
    --with-reader) with_reader=1 ;;
    *) echo "install-deps: unknown option '$arg' (the only one is --with-reader)" >&2; exit 2 ;;
  esac
done

packages=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev            # dense and sparse linear algebra
  libhdf5-dev              # solid.h5 / gas.h5 field output
  libboost-dev             # Boost.Interprocess: shared-memory segment and semaphores
  nlohmann-json3-dev       # scene files
  libgtest-dev libgmock-dev  # the test suite
  libgmsh-dev              # solid meshes (Gmsh C++ API)
  libcli11-dev             # command-line options
  libfmt-dev libspdlog-dev # formatting and logging
  libxxhash-dev            # the checksum of the solid's restart states
  python3 python3-matplotlib python3-h5py python3-numpy  # plots of the results
)
if [ "$with_reader" = 1 ]; then packages+=(paraview python3-paraview); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
