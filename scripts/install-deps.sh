#!/usr/bin/env bash
# Installs the Debian 12 packages twin needs, only those that are missing.
# This is the one list of dependencies: README, CI and every other script call it.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-math-dev
  libbullet-dev libopencv-dev libosmesa6-dev libpng-dev libassimp-dev
  libavcodec-dev libavformat-dev libavutil-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib
  python3-dev pybind11-dev python3-numpy python3-pytest python3-distributed
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
