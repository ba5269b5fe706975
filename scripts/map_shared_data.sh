#!/usr/bin/env bash
# Maps every YCB scan and real capture in ../shared/data with each shipped gripper and prints
# the best pose of each map (used for the physical-sense check in docs/benchmarks.md).
# Usage: scripts/map_shared_data.sh [OUTDIR]   (default: out/shared-maps)
set -euo pipefail
cd "$(dirname "$0")/.."
data=../shared/data
out=${1:-out/shared-maps}
[ -d "$data" ] || { echo "no $data: nothing to map"; exit 0; }
mkdir -p "$out"
objects=()
for d in "$data"/objects/0*/; do
  f=$(ls "$d"*_visual.obj 2>/dev/null | head -1 || true)
  [ -n "$f" ] || f=$(ls "$d"*_converted.ply | head -1)
  objects+=("$f")
done
# Real captures: scene clouds are segmented (table plane removed, largest cluster kept).
captures=("$data/clouds/pcl/milk.pcd" "$data/clouds/pcl/bun0.pcd")
scenes=("$data/clouds/pcl/table_scene_mug_stereo_textured.pcd"
        "$data/clouds/pcl/milk_cartoon_all_small_clorox.pcd" "$data/clouds/gpd/table_mug.pcd")
for g in robotiq-2f85 franka-hand radial-3f; do
  for f in "${objects[@]}" "${captures[@]}" "${scenes[@]}"; do
    name=$(basename "${f%.*}")
    extra=""
    for s in "${scenes[@]}"; do [ "$s" = "$f" ] && extra="--segment"; done
    echo "== $name with $g $extra"
    "${GRASPMAP:-build/graspmap}" compute "$f" --gripper "$g" $extra -q -o "$out/$name.$g.h5" | sed -n '3,6p'
  done
done
