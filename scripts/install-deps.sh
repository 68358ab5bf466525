#!/usr/bin/env bash
# Installs exactly the Debian 12 packages that coilsim's build and tests need,
# and does nothing when they are all present. Run as root (or with sudo).
set -euo pipefail

packages=(
  g++ make cmake ninja-build pkg-config   # toolchain
  libeigen3-dev                           # linear algebra (physics)
  libfcl-dev                              # collision detection (physics)
  libvtk9-dev                             # mesh and image I/O, marching cubes (segmentation)
  libfastrtps-dev libfastcdr-dev          # Fast DDS 2.9 (server, clients)
  fastddsgen default-jre-headless         # IDL compiler, run at build time (needs Java)
  nlohmann-json3-dev                      # case, gesture and result files
  libgtest-dev libbenchmark-dev           # tests and benchmarks
  libfclib-dev                            # FCLIB contact problems (tests/fclib)
  nodejs                                  # test only: recordings read by @mcap/core (skipped without npm)
  python3                                 # make bench (its report, the tilted cases) and the report's test
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
