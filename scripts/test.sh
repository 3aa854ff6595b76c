#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine (what CI runs): install packages, build
# (Release), run every GoogleTest suite through ctest.
#   --sanitize  also build the unit tests of the reader, grid and algorithm-core suites with
#               AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh, build-asan/) and run them
#   --fuzz      also fuzz every file reader with libFuzzer, CI's fixed seeded runs (or for
#               $TEXGRID_FUZZ_SECONDS each when set)
#               (scripts/fuzz.sh, build-fuzz/)
# CI (.ci/run) runs this plain, then scripts/sanitize.sh and scripts/fuzz.sh.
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

echo "== the whole suite (Release) ==" >&2
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 900)

if [ "$sanitize" = 1 ]; then
  echo "== unit tests under ASan + UBSan (scripts/sanitize.sh) ==" >&2
  bash "$root/scripts/sanitize.sh"
fi
if [ "$fuzz" = 1 ]; then
  echo "== fuzzing every reader (scripts/fuzz.sh) ==" >&2
  bash "$root/scripts/fuzz.sh" ${TEXGRID_FUZZ_SECONDS:+"$TEXGRID_FUZZ_SECONDS"}
fi
