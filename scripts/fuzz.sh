#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for SECONDS (default 30).
# Prints executions, coverage and crashes per target. Any crash, timeout or leak fails (exit 1) and
# the input is kept in tests/fuzz/corpus/<target>/ as a regression case.
#   bash scripts/fuzz.sh            # CI: 30 s per target
#   bash scripts/fuzz.sh 600        # on demand: 10 minutes per target
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-30}"
build="${TEXGRID_FUZZ_BUILD_DIR:-$root/build-fuzz}"
targets=(ply pcd xyz tum kitti carmen scan_set camera_yaml map_yaml map_pgm world grid_vdb grid_ot)

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache) && export CCACHE_BASEDIR="$root"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja "${launcher[@]}" -DTEXGRID_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "${TEXGRID_JOBS:-$(nproc)}" --target "${targets[@]/%/_fuzz}" || exit 1

failed=0
printf '%-12s %12s %8s %8s %8s\n' target executions cov features crashes
for t in "${targets[@]}"; do
  seeds="$root/tests/fuzz/corpus/$t"
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$work" "$artifacts" "$seeds"
  dict=()
  [ -f "$root/tests/fuzz/dict/$t.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  log="$build/$t.log"
  (cd "$build" && "./tests/fuzz/${t}_fuzz" "$work" "$seeds" "${dict[@]}" -max_total_time="$seconds" \
      -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 -detect_leaks=1 \
      -artifact_prefix="$artifacts/" >"$log" 2>&1)
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}' | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  crashes=$(find "$artifacts" -type f | wc -l)
  printf '%-12s %12s %8s %8s %8s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$crashes"
  if [ "$rc" -ne 0 ] || [ "$crashes" -gt 0 ]; then
    failed=1
    echo "  $t: FAILED (exit $rc); log: $log" >&2
    grep -E 'ERROR|SUMMARY|==[0-9]+==' "$log" | head -5 >&2
    for f in "$artifacts"/*; do
      [ -f "$f" ] && cp "$f" "$seeds/regression-$(basename "$f")" && echo "  kept $seeds/regression-$(basename "$f")" >&2
    done
  fi
done
exit "$failed"
