#!/usr/bin/env bash
# The building preset end to end under the three ways of running a pipeline: one task at a time,
# the local pool (-j 2) and a single-node Slurm (scripts/slurm_single_node.sh). Prints wall time,
# CPU time and the peak memory of the largest task (GNU time over the run and its children; under
# Slurm the tasks are slurmd's children, so only wall time and the outputs are measured there),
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
eval: false
YAML

# artefacts of a work folder (hidden entries and stage records left out), the folder's path replaced
digest() {
  (cd "$1" && find . -path '*/.*' -prune -o -type f ! -name stage.json -print | sort | while read -r f; do
    printf '%s %s\n' "$f" "$(sed "s#$1#WORKDIR#g" "$f" | sha256sum | cut -c1-16)"; done)
}
bytes() { (cd "$1" && find . -path '*/.*' -prune -o -type f ! -name stage.json -printf '%s\n' | awk '{s+=$1} END {print s}'); }

run() {  # run NAME ARGS...: one timed run into $out/NAME
  local name=$1; shift
  /usr/bin/time -f '%e %U %S %M' -o "$out/$name.time" "$texgrid" run "$out/building.yaml" -o "$out/$name" --quiet "$@" >/dev/null
  read -r wall user sys rss < "$out/$name.time"
  local same=yes
  [ "$name" = single ] || { diff <(digest "$out/single") <(digest "$out/$name") >/dev/null || same=no; }
  awk -v n="$name" -v w="$wall" -v u="$user" -v s="$sys" -v m="$rss" -v b="$(bytes "$out/$name")" -v same="$same" \
    'BEGIN { printf "| %s | %.1f | %.1f | %.0f | %.1f | %s |\n", n, w, u + s, m / 1024, b / 1048576, same }'
}

echo "| run | wall s | CPU s | peak MiB (largest task) | MiB written | same artefacts as single |"
echo "|---|---|---|---|---|---|"
run single
run local-j2 --executor local -j 2
bash "$root/scripts/slurm_single_node.sh" start "$out/cluster"
trap 'bash "$root/scripts/slurm_single_node.sh" stop "$out/cluster"' EXIT
SLURM_CONF="$out/cluster/slurm.conf" run slurm --executor slurm
