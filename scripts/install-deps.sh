#!/usr/bin/env bash
# Installs every Debian package turnlab needs to build, test, render and plot, and SUMO (the
# peer simulator of `turnlab peer sumo`, docs/sumo.md). Idempotent: it
# asks apt only for what is missing, and uses sudo when not run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libeigen3-dev libnlopt-cxx-dev libosmesa6-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libpugixml-dev
  libpng-dev libfreetype-dev fonts-dejavu-core
  ffmpeg
  sumo
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-14 libclang-rt-14-dev
  python3 python3-matplotlib python3-numpy
  pybind11-dev python3-pybind11 python3-dev python3-distributed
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

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
