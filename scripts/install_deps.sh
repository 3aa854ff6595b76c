#!/usr/bin/env bash
# Installs every Debian 12 package texgrid needs to build and test (add --bench for the benchmarks'
# peers), and three.js from the npm registry. Idempotent; run as root (or with sudo) on a fresh machine.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  # the seven libraries the pipeline stands on
  libpcl-dev libopenvdb-dev liboctomap-dev libembree-dev libopencv-dev libassimp-dev libeigen3-dev
  libtbb-dev libopenmpi-dev
  # CLI, logging, config
  libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev libyaml-cpp-dev
  # the E57 XML section
  libpugixml-dev
  # ROS bags: rosbag2 sqlite3 storage, MCAP chunks (zstd, lz4), ROS 1 bag chunks (bz2, lz4)
  libsqlite3-dev libzstd-dev liblz4-dev libbz2-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # real clients used by the tests to read what texgrid writes; the report test's browser
  octomap-tools assimp-utils chromium
  # the Slurm executor's test: a single-node cluster started by scripts/slurm_single_node.sh
  slurm-wlm munge
  # fuzzing (libFuzzer) and sanitizer builds
  clang libclang-rt-14-dev
)
# Peers the benchmarks compare against: `install_deps.sh --bench`.
if [ "${1:-}" = "--bench" ]; then
  PACKAGES+=(python3-open3d)
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} Debian packages already installed" >&2
else
  echo "install_deps: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Packages vendored from the npm registry with the lock file (three.js for the report's 3D view;
# web-e57, the cry-inc e57 reader compiled to WebAssembly, as the tests' independent E57 reader);
# the build copies them, nothing is fetched at run time.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -f "$root/third_party/npm/node_modules/three/build/three.min.js" ] ||
   [ ! -f "$root/third_party/npm/node_modules/web-e57/e57_bg.wasm" ]; then
  if ! command -v npm >/dev/null 2>&1; then  # machines that ship Node.js have npm already
    $SUDO apt-get install -y -qq --no-install-recommends npm
  fi
  (cd "$root/third_party/npm" && npm ci --no-audit --no-fund --loglevel=error)
fi
