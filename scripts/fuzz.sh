#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, build-fuzz/) and fuzzes each reader from its
# seed corpus and dictionary. Prints executions, coverage and crashes per target. Any crash,
# timeout (> 10 s on one input), leak or out-of-memory (> 2 GiB) fails (exit 1): the input is kept
# as an artifact in build-fuzz/artifacts/<target>/ (or $TEXGRID_FUZZ_ARTIFACTS/<target>/), copied
# into tests/fuzz/corpus/<target>/ as a regression case (commit it with the fix; the
# *_fuzz_replay tests replay the corpus in every build), and printed as base64 so that it survives
# a CI run that keeps only the log.
#   bash scripts/fuzz.sh            # CI: a fixed number of runs per target (about 25 s each on the
#                                   # 2-core CI machine) from the seed corpus alone, seed 1: the
#                                   # same inputs on a rerun here (another machine's directory order
#                                   # can change libFuzzer's path, so a clean run here is a likely
#                                   # clean CI, not a certain one)
#   bash scripts/fuzz.sh 600        # explore: 10 minutes per target, keeping what earlier runs found
#   bash scripts/fuzz.sh 60 ply pcd # only these targets
# The mutation sequence is seeded (TEXGRID_FUZZ_SEED, default 1); set another seed to explore.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds=""  # empty: the CI mode of fixed run counts
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then seconds=$1; shift; fi
# CI run counts: about 25 s per target at the rates of the 2-core CI machine (docs/reliability.md).
declare -A ci_runs=([ply]=90000 [pcd]=55000 [xyz]=4500 [tum]=600000 [kitti]=900000 [carmen]=650000
  [scan_set]=95000 [camera_yaml]=100000 [map_yaml]=100000 [map_pgm]=85000 [world]=70000 [grid_vdb]=3000
  [grid_ot]=170000 [grid_part]=50000 [e57]=30000 [las]=100000 [ptx]=7500 [motion_yaml]=100000
  [mcap]=200000 [ros1_bag]=55000 [rosbag2_sqlite]=18000 [ros_messages]=1000000)
build="${TEXGRID_FUZZ_BUILD_DIR:-$root/build-fuzz}"
artifacts_root="${TEXGRID_FUZZ_ARTIFACTS:-$build/artifacts}"
targets=(ply pcd xyz tum kitti carmen scan_set camera_yaml map_yaml map_pgm world grid_vdb grid_ot grid_part e57 las ptx motion_yaml
  mcap ros1_bag rosbag2_sqlite ros_messages)
[ $# -gt 0 ] && targets=("$@")

launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)  # none unless ccache is there and enabled
if command -v ccache >/dev/null 2>&1 && [ -z "${CCACHE_DISABLE:-}" ]; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$root"
fi
start=$(date +%s)
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja "${launcher[@]}" -DTEXGRID_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "${TEXGRID_JOBS:-$(nproc)}" --target "${targets[@]/%/_fuzz}" || exit 1
if [ -n "$seconds" ]; then
  echo "fuzz: build took $(( $(date +%s) - start )) s; fuzzing ${#targets[@]} targets for $seconds s each" >&2
else
  echo "fuzz: build took $(( $(date +%s) - start )) s; fuzzing ${#targets[@]} targets, fixed runs from the seed corpus" >&2
fi

export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0"  # upstream leaks, each explained there
# known_upstream TARGET LOG: the report in LOG matches a line of TARGET in tests/fuzz/known_upstream.txt:
# its error regex matches the report's ERROR line and its frame regex one of the first 16 frames.
known_upstream() {
  local error_re frame_re
  while IFS=$'\t' read -r target error_re frame_re; do
    [ "$target" = "$1" ] || continue
    grep -E '^==[0-9]+== ?ERROR' "$2" | head -1 | grep -qE "$error_re" &&
      grep -E '^ +#[0-9]+ ' "$2" | head -16 | grep -qE "$frame_re" && return 0
  done < <(grep -v '^#' "$root/tests/fuzz/known_upstream.txt")
  return 1
}
failed=()
printf '%-12s %12s %10s %8s %9s %8s %8s\n' target executions exec/s cov features corpus crashes
for t in "${targets[@]}"; do
  seeds="$root/tests/fuzz/corpus/$t"
  work="$build/corpus/$t"
  artifacts="$artifacts_root/$t"
  if [ -n "$seconds" ]; then
    budget=(-max_total_time="$seconds")
  else
    rm -rf "$work"  # the seed corpus alone, as on a clean clone
    budget=(-runs="${ci_runs[$t]}" -max_total_time=300)
  fi
  mkdir -p "$work" "$artifacts" "$seeds"
  dict=()
  [ -f "$root/tests/fuzz/dict/$t.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  log="$build/$t.log"
  marker="$build/$t.started"
  touch "$marker"
  (cd "$build" && "./tests/fuzz/${t}_fuzz" "$work" "$seeds" "${dict[@]}" "${budget[@]}" \
      -seed="${TEXGRID_FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 -detect_leaks=1 \
      -artifact_prefix="$artifacts/" >"$log" 2>&1)
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}' | tail -1)
  rate=$(grep -oE 'exec/s: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  units=$(grep -oE 'corp: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  new_artifacts=$(find "$artifacts" -type f -newer "$marker")
  crashes=$(printf '%s' "$new_artifacts" | grep -c . || true)
  printf '%-12s %12s %10s %8s %9s %8s %8s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${units:-?}" "$crashes"
  if [ "$rc" -ne 0 ] && known_upstream "$t" "$log"; then
    echo "  $t: stopped on a known upstream limitation (tests/fuzz/known_upstream.txt); artifact kept:" >&2
    grep -E '^==[0-9]+==ERROR|^ +#1 ' "$log" | head -2 >&2
    for f in $new_artifacts; do echo "  $f" >&2; done
  elif [ "$rc" -ne 0 ] || [ "$crashes" -gt 0 ]; then
    failed+=("$t")
    echo "  $t: FAILED (exit $rc); log: $log" >&2
    grep -E '^==[0-9]+==ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -6 >&2
    for f in $new_artifacts; do
      cp "$f" "$seeds/regression-$(basename "$f")"
      echo "  kept $seeds/regression-$(basename "$f") (artifact $f)" >&2
      if [ "$(stat -c %s "$f")" -le 4096 ]; then
        echo "  base64: $(base64 -w 0 "$f")" >&2
      fi
    done
  fi
done
echo "fuzz: ${#targets[@]} targets, $(( $(date +%s) - start )) s in all" >&2
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}" >&2
  exit 1
fi
