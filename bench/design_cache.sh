#!/bin/sh
# The design batch's cache (docs/design.md): a study of 2 shared YCB objects x 3 apertures of the
# 2F-85 at default map settings, run twice into a fresh folder; prints the first run's wall time,
# the cached rerun's and their ratio. Usage: bench/design_cache.sh [build/graspmap] [threads]
set -eu
CLI=${1:-build/graspmap}
THREADS=${2:-2}
DATA=${GRASPMAP_SHARED_DATA:-$(dirname "$0")/../../shared/data}
[ -d "$DATA/objects" ] || { echo "design_cache: no shared data in $DATA (set GRASPMAP_SHARED_DATA)"; exit 0; }
DATA=$(cd "$DATA" && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cat > "$WORK/study.yaml" <<YAML
base: robotiq-2f85
sweep: {max_aperture: [0.07, 0.085, 0.1]}
objects:
  - $DATA/objects/005_tomato_soup_can/tomato_soup_can_visual.obj
  - $DATA/objects/002_master_chef_can/002_master_chef_can_converted.ply
map: {threads: $THREADS}
YAML
now() { date +%s.%N; }
t0=$(now); "$CLI" design "$WORK/study.yaml" -o "$WORK/out" -q; t1=$(now)
"$CLI" design "$WORK/study.yaml" -o "$WORK/out" -q; t2=$(now)
python3 - "$t0" "$t1" "$t2" <<'PY'
import sys
t0, t1, t2 = map(float, sys.argv[1:])
first, rerun = t1 - t0, t2 - t1
print(f"design_cache: first run {first:.2f} s, cached rerun {rerun:.3f} s, rerun/first = {rerun / first:.4f}")
PY
