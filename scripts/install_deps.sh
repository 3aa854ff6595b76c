#!/usr/bin/env bash
# Installs every Debian 12 package texgrid needs to build, test and benchmark.
# Idempotent; run as root (or with sudo) on a fresh machine.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  # the seven libraries the pipeline stands on
  libpcl-dev libopenvdb-dev liboctomap-dev libembree-dev libopencv-dev libassimp-dev libeigen3-dev
  libtbb-dev libopenmpi-dev
  # CLI, logging, config
  libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev libyaml-cpp-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # real clients used by the tests to read what texgrid writes
  octomap-tools assimp-utils
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages already installed" >&2
  exit 0
fi

echo "install_deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
