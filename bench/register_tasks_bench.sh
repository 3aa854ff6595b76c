#!/usr/bin/env bash
# `texgrid register` in one process against the same registration as tasks (--grow, N x --pairs
# I/N, --solve): wall and CPU seconds and peak memory of each task (GNU time), the N pair tasks
# run at the same time, and whether the two scans.yaml are byte for byte the same. Scans: a
# simulated world's perturbed poses (default: the building preset, 60 stations).
#   bench/register_tasks_bench.sh [BUILD_DIR] [OUT_DIR]    WORLD=, PRESET=, TASKS= (default 2), VOXEL= (0.1),
#   ARGS= (more register options; default --allow-partial: the building's scan_34 diverges from its guess)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
out="${2:-$(mktemp -d /tmp/texgrid_register_tasks_bench.XXXXXX)}"
texgrid="$build/cli/texgrid"
world="${WORLD:-$root/sample_data/worlds/building.yaml}"
preset="${PRESET:-building}"
tasks="${TASKS:-2}"
voxel="${VOXEL:-0.1}"
read -r -a extra <<< "${ARGS---allow-partial}"
mkdir -p "$out/one" "$out/tasks"
[ -f "$out/sim/scans.yaml" ] || "$texgrid" simulate "$world" --preset "$preset" --seed 1 -o "$out/sim" --quiet
scans="$out/sim/scans.yaml"

timed() {  # timed NAME ARGS...: one register command, GNU time into $out/NAME.time
  local name=$1; shift
  /usr/bin/time -f '%e %U %S %M' -o "$out/$name.time" "$texgrid" register "$scans" --voxel "$voxel" --quiet "${extra[@]}" "$@"
}
row() {  # row LABEL NAME...: wall of the slowest, CPU summed, largest peak over the named tasks
  local label=$1; shift
  cat "${@/#/$out/}" | awk -v l="$label" '{ w = $1 > w ? $1 : w; c += $2 + $3; m = $4 > m ? $4 : m }
    END { printf "| %s | %.1f | %.1f | %.0f |\n", l, w, c, m / 1024 }'
}

timed one -o "$out/one/scans.yaml"
timed grow --grow -o "$out/tasks/grown.json"
pairs=()
for i in $(seq 1 "$tasks"); do
  timed "pairs_$i" --pairs "$i/$tasks" --grown "$out/tasks/grown.json" -o "$out/tasks/pairs_$i.json" &
  pairs+=("$out/tasks/pairs_$i.json")
done
wait
timed solve --solve "${pairs[@]}" --grown "$out/tasks/grown.json" -o "$out/tasks/scans.yaml"

echo "| task | wall s | CPU s | peak MiB |"
echo "|---|---|---|---|"
pair_times=$(for i in $(seq 1 "$tasks"); do echo "pairs_$i.time"; done)
row "one process" one.time
row "grow (map and pairs)" grow.time
row "$tasks pair tasks at once" $pair_times
row "solve (graph, figures)" solve.time
# the tasks one after another but the pair tasks together: walls added, CPU summed, largest peak
{ row x grow.time; row x $pair_times; row x solve.time; } | awk -F'|' '{ w += $3; c += $4; m = $5 > m ? $5 : m }
  END { printf "| tasks in all | %.1f | %.1f | %.0f |\n", w, c, m }'
echo "pairs: $(python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["pairs"]))' "$out/tasks/grown.json")"
cmp -s "$out/one/scans.yaml" "$out/tasks/scans.yaml" && echo "scans.yaml: byte for byte the same" || echo "scans.yaml: DIFFERENT"
