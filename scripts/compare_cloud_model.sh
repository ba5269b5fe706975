#!/usr/bin/env bash
# Compares validate's collision model of a cloud (the default surface patches, or the model
# that CLOUD_ARGS selects) with the shared objects' CoACD hulls (--collision): the same map, the
# same cells (same seed), per-trial outcome agreement, top-10 % success and grade AUC of each
# (docs/validation.md, "The surface-patch model").
#
#   scripts/compare_cloud_model.sh [OUTDIR]
#
# Environment: GRASPMAP (build/graspmap), GRIPPER (robotiq-2f85), SEED (3), THREADS (2),
# OBJECTS (the four below), CLOUD_ARGS (extra validate arguments of the cloud run, e.g.
# "--cloud-model spheres"), TABLE_ARGS (extra arguments of both runs, e.g. "--no-table").
# The bowl's default map is empty (docs/validation.md): it is mapped with the acceptance tests off.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-/tmp/graspmap_cloud_model}
GRASPMAP=${GRASPMAP:-build/graspmap}
GRIPPER=${GRIPPER:-robotiq-2f85}
SEED=${SEED:-3}
THREADS=${THREADS:-2}
OBJECTS=${OBJECTS:-"005_tomato_soup_can 024_bowl 006_mustard_bottle 011_banana"}
DATA=../shared/data/objects
mkdir -p "$OUT"
for o in $OBJECTS; do
  mesh=$(ls "$DATA/$o"/*_visual.obj)
  extra=""
  [ "$o" = 024_bowl ] && extra="--min-support 0 --max-centroid-distance 1 --keep-outside-friction-cone"
  # shellcheck disable=SC2086
  "$GRASPMAP" compute "$mesh" -g "$GRIPPER" -o "$OUT/$o.h5" $extra >/dev/null
  # shellcheck disable=SC2086
  "$GRASPMAP" validate "$OUT/$o.h5" --collision "$DATA/$o/collision_hulls" --seed "$SEED" \
    --threads "$THREADS" -q ${TABLE_ARGS:-} -o "$OUT/$o.hulls" >/dev/null
  # shellcheck disable=SC2086
  "$GRASPMAP" validate "$OUT/$o.h5" --seed "$SEED" --threads "$THREADS" -q ${TABLE_ARGS:-} \
    ${CLOUD_ARGS:-} -o "$OUT/$o.cloud" >/dev/null
done
python3 - "$OUT" $OBJECTS <<'EOF'
import csv, json, sys
out, objects = sys.argv[1], sys.argv[2:]
def fmt(v):
    return "n/a" if v is None else f"{v:.3f}"
print("| object | trials | same outcome | same success | hulls: success | cloud: success | hulls: top 10 % | cloud: top 10 % | hulls: AUC grade | cloud: AUC grade | cloud trials/s |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for o in objects:
    runs = {}
    for m in ("hulls", "cloud"):
        rows = list(csv.DictReader(open(f"{out}/{o}.{m}/trials.csv")))
        runs[m] = ({r["trial"]: r for r in rows}, json.load(open(f"{out}/{o}.{m}/summary.json")))
    h, c = runs["hulls"][0], runs["cloud"][0]
    assert h.keys() == c.keys() and all(h[k]["cell_id"] == c[k]["cell_id"] for k in h)
    n = len(h)
    same = sum(h[k]["outcome"] == c[k]["outcome"] for k in h)
    same_success = sum((h[k]["outcome"] == "success") == (c[k]["outcome"] == "success") for k in h)
    sh, sc = runs["hulls"][1], runs["cloud"][1]
    print(f"| {o} | {n} | {same / n:.3f} | {same_success / n:.3f} | {fmt(sh['success_rate'])} | {fmt(sc['success_rate'])} "
          f"| {fmt(sh['top10_percent']['success_rate_estimate'])} | {fmt(sc['top10_percent']['success_rate_estimate'])} "
          f"| {fmt(sh['auc']['grade']['auc'])} | {fmt(sc['auc']['grade']['auc'])} | {sc['trials_per_second']:.2f} |")
EOF
