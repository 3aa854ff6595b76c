#!/usr/bin/env bash
# Builds the unit tests of the reader, grid and algorithm-core suites with AddressSanitizer +
# UndefinedBehaviorSanitizer (GCC, RelWithDebInfo, build-asan/) and runs them, plus the fuzz corpus
# replays. Only these targets and the libraries they link are compiled (formats, grid, localize
# core, floorline, runner); the suites that run the texgrid executable (cli, *_cli, runner_e2e,
# report), the Embree/PCL/assimp-bound ones (render, sim, register, camera, mesh) and the big
# simulations stay in the Release run (scripts/test.sh).
# Any ASan, LSan or UBSan report fails (exit 1); each suite's log is in build-asan/logs/.
#   bash scripts/sanitize.sh                       # CI: every suite and replay below
#   bash scripts/sanitize.sh ply_test pcd_fuzz_replay  # only these
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TEXGRID_ASAN_BUILD_DIR:-$root/build-asan}"
jobs="${TEXGRID_JOBS:-$(nproc)}"
suites=(
  # formats/: every reader and writer, atomic writes
  atomic_file_test ply_test pcd_test xyz_test cloud_ops_test cloud_io_test trajectory_test
  e57_test las_test ptx_test scanner_formats_real_test
  scan_set_test camera_config_test grid2d_test robot_log_test
  # formats/rosbag: wire formats, the three containers, transform tree and scans, the real bags
  rosbag_wire_test rosbag_containers_test rosbag_tf_scan_test rosbag_real_test
  # pipeline/grid: both backends, file round trips, the loaders' guards
  grid_test grid_backends_test grid_file_guard_test
  # localization and floor-boundary cores, the pipeline runner's config and stage logic
  localize_models_test localize_filter_test localize_quality_test localize_motion_noise_test floor_projection_test floorline_test
  floorline_sensor_model_test runner_test
)
# every reader's fuzz corpus (the world reader needs texgrid::sim and Embree: fuzzed, not replayed here)
replays=(ply pcd xyz tum kitti carmen scan_set camera_yaml map_yaml map_pgm grid_vdb grid_ot e57 las ptx motion_yaml
  mcap ros1_bag rosbag2_sqlite ros_messages)
if [ $# -gt 0 ]; then
  suites=() replays=()
  for name in "$@"; do
    case "$name" in
      *_fuzz_replay) replays+=("${name%_fuzz_replay}") ;;
      *) suites+=("$name") ;;
    esac
  done
fi

launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)  # none unless ccache is there and enabled
if command -v ccache >/dev/null 2>&1 && [ -z "${CCACHE_DISABLE:-}" ]; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$root"
fi
start=$(date +%s)
cmake -S "$root" -B "$build" -G Ninja "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTEXGRID_SANITIZE=ON -DTEXGRID_BUILD_BENCH=OFF >"$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$jobs" --target "${suites[@]}" "${replays[@]/%/_fuzz_replay}" || exit 1
echo "sanitize: build took $(( $(date +%s) - start )) s" >&2

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0"  # upstream leaks, each explained there
mkdir -p "$build/logs"
failed=()
printf '%-30s %6s %8s\n' suite result seconds
run() {  # run NAME COMMAND...
  local name=$1; shift
  local t0=$(date +%s)
  if timeout 900 "$@" >"$build/logs/$name.log" 2>&1; then
    printf '%-30s %6s %8s\n' "$name" ok $(( $(date +%s) - t0 ))
  else
    printf '%-30s %6s %8s\n' "$name" FAILED $(( $(date +%s) - t0 ))
    grep -E 'ERROR: (Address|Leak)Sanitizer|runtime error:|SUMMARY:|\[  FAILED  \]' "$build/logs/$name.log" | head -8 >&2
    failed+=("$name")
  fi
}
for s in "${suites[@]}"; do run "$s" "$build/tests/$s" --gtest_brief=1; done
for r in "${replays[@]}"; do run "${r}_fuzz_replay" "$build/tests/${r}_fuzz_replay" "$root/tests/fuzz/corpus/$r"; done
echo "sanitize: build + ${#suites[@]} suites + ${#replays[@]} corpus replays took $(( $(date +%s) - start )) s" >&2
if [ ${#failed[@]} -gt 0 ]; then
  echo "sanitize: FAILED: ${failed[*]} (logs in $build/logs/)" >&2
  exit 1
fi
