#!/usr/bin/env bash
# The main job from a fresh Debian 12 machine: install packages, build, run the demo on the
# embedded sample data. Output goes to out/demo (or the folder given as $1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/demo}"
bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
build="${TEXGRID_BUILD_DIR:-$root/build}"
"$build/cli/texgrid" demo -o "$out"
