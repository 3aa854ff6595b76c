#!/usr/bin/env bash
# The building preset end to end (maps, floors, meshes, one laser localization per storey, eval)
# under the three ways of running a pipeline: one task at a time, the local pool (-j 2) and a
# single-node Slurm (scripts/slurm_single_node.sh). Prints wall time,
# CPU time and the peak memory of the largest task (GNU time over the run and its children; under
# Slurm the tasks are slurmd's children, so GNU time sees the submitting process alone), the tasks'
# own CPU seconds and the largest task's peak memory as each task's wrapper recorded them (wait4,
# STAGE/stage.json `tasks`: the same measure under every executor, no Slurm accounting needed),
# bytes written, and whether every artefact equals the single run's (work-folder path aside).
#   bench/executors_bench.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
out="${2:-$(mktemp -d /tmp/texgrid_executors_bench.XXXXXX)}"
texgrid="$build/cli/texgrid"
mkdir -p "$out"
cat > "$out/building.yaml" <<YAML
name: building
simulate: {world: $root/sample_data/worlds/building.yaml, preset: building, seed: 1}
register: false
build: {backends: [openvdb, octomap], resolution: 0.1}
floor: {}
mesh: {styles: [blocks], format: ply}
localize:
  - {sensor: laser, particles: 500, seed: 1}
eval: true
YAML

# artefacts of a work folder (hidden entries and stage records left out), the folder's path
# replaced; a localization's summary.json without its update times (mean_update_ms, update_ms)
untimed() {
  case "$1" in
    */summary.json) python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); [j.pop(k, None) for k in ("mean_update_ms", "update_ms")]; print(json.dumps(j, sort_keys=True))' "$1" ;;
    *) cat "$1" ;;
  esac
}
digest() {
  (cd "$1" && find . -path '*/.*' -prune -o -type f ! -name stage.json -print | sort | while read -r f; do
    printf '%s %s\n' "$f" "$(untimed "$f" | sed "s#$1#WORKDIR#g" | sha256sum | cut -c1-16)"; done)
}
# the tasks' CPU seconds summed and the largest task's peak MiB, from every stage record
task_usage() {
  python3 - "$1" <<'PY'
import glob, json, os, sys
cpu, peak = 0.0, 0.0
for record in glob.glob(os.path.join(sys.argv[1], "*", "stage.json")):
    for t in json.load(open(record)).get("tasks", []):
        cpu += t.get("cpu_seconds", 0.0)
        peak = max(peak, t.get("max_rss_mib", 0.0))
print(f"{cpu:.1f} {peak:.0f}")
PY
}
bytes() { (cd "$1" && find . -path '*/.*' -prune -o -type f ! -name stage.json -printf '%s\n' | awk '{s+=$1} END {print s}'); }

run() {  # run NAME ARGS...: one timed run into $out/NAME
  local name=$1; shift
  /usr/bin/time -f '%e %U %S %M' -o "$out/$name.time" "$texgrid" run "$out/building.yaml" -o "$out/$name" --quiet "$@" >/dev/null
  read -r wall user sys rss < "$out/$name.time"
  local same=yes
  [ "$name" = single ] || { diff <(digest "$out/single") <(digest "$out/$name") >/dev/null || same=no; }
  read -r task_cpu task_peak < <(task_usage "$out/$name")
  awk -v n="$name" -v w="$wall" -v u="$user" -v s="$sys" -v m="$rss" -v b="$(bytes "$out/$name")" -v same="$same" \
    -v tc="$task_cpu" -v tp="$task_peak" \
    'BEGIN { printf "| %s | %.1f | %.1f | %.0f | %s | %s | %.1f | %s |\n", n, w, u + s, m / 1024, tc, tp, b / 1048576, same }'
}

echo "| run | wall s | CPU s (GNU time) | peak MiB (GNU time) | tasks' CPU s (stage.json) | largest task MiB (stage.json) | MiB written | same artefacts as single |"
echo "|---|---|---|---|---|---|---|---|"
run single
run local-j2 --executor local -j 2
bash "$root/scripts/slurm_single_node.sh" start "$out/cluster"
trap 'bash "$root/scripts/slurm_single_node.sh" stop "$out/cluster"' EXIT
SLURM_CONF="$out/cluster/slurm.conf" run slurm --executor slurm
