#!/usr/bin/env bash
# How `texgrid build` grows with the stations of a building, and what a tiled shard holds against
# the whole build. The building preset is simulated once (sample_data/worlds/building.yaml,
# `--preset building`: every station at a 0.5 deg step); the scan sets are its first 10 stations,
# all of them, and all of them four times side by side (the building repeated 30 m apart along x).
# Each set is built once at 10 cm (OpenVDB, 2 threads); then the whole building as one shard tiled
# into 4 groups of 6 m tiles, each group on its own. Prints wall time, CPU time (user + system) and
# peak resident memory (GNU time) per build, and per station.
#   bench/building_scale_bench.sh [BUILD_DIR] [OUT_DIR]     SIM=DIR reuses a simulated building
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
out="${2:-$(mktemp -d /tmp/texgrid_building_scale.XXXXXX)}"
texgrid="$build/cli/texgrid"
mkdir -p "$out"
sim="${SIM:-$out/sim}"
if [ ! -f "$sim/scans.yaml" ]; then
  /usr/bin/time -f '%e %U %S %M' -o "$out/simulate.time" \
    "$texgrid" simulate "$root/sample_data/worlds/building.yaml" --preset building --seed 1 -o "$sim" --quiet
fi

# scans.yaml of the first N stations (N = 0: all), repeated R times 30 m apart; absolute scan paths
python3 - "$sim" "$out" <<'PY'
import os, sys, yaml
sim, out = sys.argv[1], sys.argv[2]
root = yaml.safe_load(open(os.path.join(sim, "scans.yaml")))
scans = root["scans"]
def write(name, entries):
    doc = {k: v for k, v in root.items() if k not in ("scans", "registration")}
    doc["scans"] = entries
    yaml.safe_dump(doc, open(os.path.join(out, name), "w"), sort_keys=False)
def copy(s, k):
    t = dict(s)
    t["id"] = f"{s['id']}_r{k}" if k else s["id"]
    t["file"] = os.path.join(sim, s["file"])
    t["pose"] = dict(s["pose"])
    x, y, z = s["pose"]["translation"]
    t["pose"]["translation"] = [x + 30.0 * k, y, z]
    return t
write("first10.yaml", [copy(s, 0) for s in scans[:10]])
write("all.yaml", [copy(s, 0) for s in scans])
write("all_x4.yaml", [copy(s, k) for k in range(4) for s in scans])
PY

stations() { grep -c '^  - id:\|^- id:' "$1"; }
row() {  # row LABEL STATIONS TIMEFILE
  read -r wall user sys rss < "$3"
  awk -v l="$1" -v n="$2" -v w="$wall" -v u="$user" -v s="$sys" -v m="$rss" \
    'BEGIN { c = u + s; printf "| %s | %d | %.1f | %.1f | %.0f | %.2f | %.1f |\n", l, n, w, c, m / 1024, c / n, m / 1024 / n }'
}
timed() {  # timed NAME ARGS...: one build, its GNU time in $out/NAME.time
  local name=$1; shift
  /usr/bin/time -f '%e %U %S %M' -o "$out/$name.time" "$texgrid" build "$@" --backend openvdb --resolution 0.1 --threads 2 --quiet
}

echo "| build | stations | wall s | CPU s | peak MiB | CPU s / station | peak MiB / station |"
echo "|---|---|---|---|---|---|---|"
for set in first10 all all_x4; do
  timed "$set" "$out/$set.yaml" -o "$out/map_$set"
  row "$set" "$(stations "$out/$set.yaml")" "$out/$set.time"
done
for j in 1 2 3 4; do
  timed "tile$j" "$out/all.yaml" --shard 1/1 --tile-size 6 --tile "$j/4" -o "$out/tile$j.part"
  row "all, tile group $j/4 (6 m tiles)" "$(stations "$out/all.yaml")" "$out/tile$j.time"
done
"$texgrid" merge "$out"/tile?.part -o "$out/map_tiles" --quiet
same=yes
for f in "$out"/map_all/*; do
  name=$(basename "$f")
  [ -f "$f" ] || continue
  cmp -s <(sed "s#$out/map_all#MAP#g" "$f") <(sed "s#$out/map_tiles#MAP#g" "$out/map_tiles/$name") || { same=no; echo "differs: $name" >&2; }
done
echo
echo "merged tile groups equal the whole build, file for file: $same"
