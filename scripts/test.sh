#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine (what CI runs): install packages, build
# (Release), run every GoogleTest suite through ctest.
#   --sanitize  also build the unit tests of the I/O-facing and algorithm-core suites with
#               AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/) and run them
#   --fuzz      also fuzz every file reader with libFuzzer for $TEXGRID_FUZZ_SECONDS (default 30) each
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${TEXGRID_JOBS:-$(nproc)}"
sanitize=0
fuzz=0
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    --fuzz) fuzz=1 ;;
    *) echo "usage: scripts/test.sh [--sanitize] [--fuzz]" >&2; exit 1 ;;
  esac
done

bash "$root/scripts/install_deps.sh"
bash "$root/scripts/build.sh"
build="${TEXGRID_BUILD_DIR:-$root/build}"

if [ "$sanitize" = 1 ]; then
  # the heavy library-bound suites (Embree, OpenVDB, PCL) stay in the normal build
  asan_tests=(atomic_file_test ply_test pcd_test xyz_test cloud_ops_test cloud_io_test trajectory_test
              scan_set_test camera_config_test grid2d_test robot_log_test runner_test localize_models_test
              localize_filter_test floor_projection_test floorline_test floorline_sensor_model_test)
  echo "== unit tests under ASan + UBSan ==" >&2
  asan="$root/build-asan"
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  CCACHE_BASEDIR="$root" cmake -S "$root" -B "$asan" -G Ninja "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTEXGRID_SANITIZE=ON -DTEXGRID_BUILD_BENCH=OFF >"$asan.configure.log" 2>&1 || { cat "$asan.configure.log"; exit 1; }
  CCACHE_BASEDIR="$root" cmake --build "$asan" -j "$jobs" --target "${asan_tests[@]}"
  (cd "$asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     ctest --output-on-failure -j "$jobs" --timeout 900 -E '_NOT_BUILT')
fi
if [ "$fuzz" = 1 ]; then
  echo "== fuzzing every reader for ${TEXGRID_FUZZ_SECONDS:-30} s each ==" >&2
  bash "$root/scripts/fuzz.sh" "${TEXGRID_FUZZ_SECONDS:-30}"
fi

echo "== the whole suite (Release) ==" >&2
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900
