#!/usr/bin/env bash
# Installs the Debian 12 packages Camber needs (only those missing), then configures and builds
# Camber in Release into ./build. Idempotent; run from anywhere as root (or with sudo rights).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libeigen3-dev libadolc-dev libboost-dev
  libboost-system-dev libsundials-dev libnlopt-cxx-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev qt6-base-dev qt6-charts-dev qt6-svg-dev libqt6opengl6-dev libosmesa6-dev
  libgl-dev libpng-dev xvfb xauth libopenmpi-dev openmpi-bin python3)

. tools/apt_missing.sh
apt_install_missing "${packages[@]}"

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j"$(nproc)"
