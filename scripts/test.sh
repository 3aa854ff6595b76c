#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: install packages, build, run ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
build="${TEXGRID_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure -j "${TEXGRID_JOBS:-$(nproc)}" --timeout 900
