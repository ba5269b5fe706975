#!/usr/bin/env bash
# Maps every YCB scan and the milk and mug captures with the 2F-85 and the Franka hand using two
# builds of the CLI, and checks the maps are the same bit for bit (scripts/same_maps.py).
#   usage: scripts/same_maps_shared_data.sh OLD_GRASPMAP [NEW_GRASPMAP] [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1
new=${2:-build/graspmap}
out=${3:-out/same-maps}
data=../shared/data
[ -d "$data" ] || { echo "no $data: nothing to compare"; exit 0; }
mkdir -p "$out"
pairs=()
run() {  # name, input, options...
  local name=$1 f=$2
  shift 2
  "$old" compute "$f" "$@" -q -o "$out/$name.old.h5" >/dev/null
  "$new" compute "$f" "$@" -q -o "$out/$name.new.h5" >/dev/null
  pairs+=("$out/$name.old.h5" "$out/$name.new.h5")
}
for f in "$data"/objects/0*/*_visual.obj "$data"/objects/0*/*_converted.ply "$data/clouds/pcl/milk.pcd"; do
  for g in robotiq-2f85 franka-hand; do
    run "$(basename "${f%.*}").$g" "$f" -g "grippers/$g.yaml"
  done
done
run table_mug.robotiq-2f85 "$data/clouds/gpd/table_mug.pcd" --segment -g grippers/robotiq-2f85.yaml
/usr/bin/python3 scripts/same_maps.py "${pairs[@]}"
