#!/usr/bin/env bash
# The table-trial study behind the acceptance defaults (docs/validation.md, "Maps on a table"):
# for every YCB object in ../shared/data/objects and both parallel grippers, a map that keeps every
# touching cell (all acceptance tests off), physics trials of 200 cells stratified by grade on the
# map's support with the object's collision hulls (else the convex hull of its mesh) and the mass
# the map assumed; then, pooled over the feasible trials, the ROC AUC of the grade, of measures and
# of grade variants, and the precision (success rate) and recall (share of the successes kept) of
# acceptance rules. Prints the tables.
#
# Usage: scripts/acceptance_study.sh [OUTDIR]   (default out/acceptance-study)
# Environment: GRASPMAP (build/graspmap), TRIALS (200), SEED (1), AGGREGATE_ONLY=1 (skip the runs).
set -euo pipefail
cd "$(dirname "$0")/.."
data=../shared/data
out=${1:-out/acceptance-study}
bin=${GRASPMAP:-build/graspmap}
[ -d "$data/objects" ] || { echo "no $data/objects: nothing to study"; exit 0; }
mkdir -p "$out"
loose=(--min-support 0 --keep-outside-friction-cone --max-centroid-distance 1 --max-push 1 --max-friction-load inf)
if [ "${AGGREGATE_ONLY:-0}" != 1 ]; then
  for d in "$data"/objects/0*/; do
    name=$(basename "$d")
    f=$(ls "$d"*_visual.obj 2>/dev/null | head -1 || true)
    [ -n "$f" ] || f=$(ls "$d"*_converted.ply | head -1)
    collision=(--collision-hull-of-object)
    [ -d "$d/collision_hulls" ] && collision=(--collision "$d/collision_hulls")
    for g in robotiq-2f85 franka-hand; do
      run="$out/$name-$g"
      "$bin" compute "$f" -g "$g" -q "${loose[@]}" -o "$run.h5" >/dev/null
      "$bin" validate "$run.h5" --object "$f" "${collision[@]}" --trials "${TRIALS:-200}" --top-k 0 \
        --top10-sample 0 --seed "${SEED:-1}" -q -o "$run" >"$run.log"
      echo "$name $g: $(grep -E '^feasible' "$run.log")" >&2
    done
  done
fi
PYTHONPATH=${PYTHONPATH:-build/python} /usr/bin/python3 - "$out" <<'PY'
import csv, glob, os, sys
import numpy as np
import graspmap as gm

out = sys.argv[1]
names = gm.measure_names()
I = {k: i for i, k in enumerate(names)}

def auc(scores, labels):  # midranks
    s, y = np.asarray(scores, float), np.asarray(labels, bool)
    order = np.argsort(s, kind="mergesort"); r = np.empty(len(s)); ss = s[order]; i = 0
    while i < len(s):
        j = i
        while j + 1 < len(s) and ss[j + 1] == ss[i]: j += 1
        r[order[i:j + 1]] = (i + j) / 2 + 1; i = j + 1
    p, n = int(y.sum()), int((~y).sum())
    return (r[y].sum() - p * (p + 1) / 2) / (p * n) if p and n else float("nan")

ok, M, run_of = [], [], []
for trials in sorted(glob.glob(os.path.join(out, "*", "trials.csv"))):
    run = os.path.dirname(trials)
    m = gm.read_map(run + ".h5")
    row = {int(c): i for i, c in enumerate(m.cell_id)}
    for t in csv.DictReader(open(trials)):
        if t["outcome"] in ("infeasible", "table_collision"): continue
        ok.append(t["outcome"] == "success"); M.append(m.measures[row[int(t["cell_id"])]]); run_of.append(run)
ok, M = np.array(ok), np.array(M)
print(f"{len(ok)} feasible trials in {len(set(run_of))} maps, {ok.mean():.3f} succeed")
finite = lambda v: np.where(np.isfinite(v), v, 1e9)
print("| score | ROC AUC |\n| --- | --- |")
for k, sign in [("grade", 1), ("friction_load", -1), ("centroid_distance", -1), ("push", -1), ("support", 1),
                ("alignment_min", 1)]:
    print(f"| {k}{'' if sign > 0 else ' (lower is better)'} | {auc(sign * finite(M[:, I[k]]), ok):.3f} |")
g = M[:, I["grade"]]; align = np.clip(M[:, I["alignment_min"]], 0, 1)
load = 1 - np.clip(finite(M[:, I["friction_load"]]), 0, 1); centre = 1 - np.clip(M[:, I["centroid_distance"]], 0, 1)
push = 1 - np.clip(M[:, I["push"]] / 0.02, 0, 1)
gate = align * load * push  # the grade's gates (docs/measures.md)
mean = np.where(gate > 0, g / np.where(gate > 0, gate, 1), np.nan)  # the weighted mean
known = np.isfinite(mean)  # where every gate is > 0 the mean can be recovered
for label, v in [("grade (alignment, friction-load and push gates)", g),
                 ("alignment and friction-load gates", align * load * mean),
                 ("alignment and centroid gates (the previous default)", align * centre * mean),
                 ("all four gates", align * centre * load * push * mean)]:
    print(f"| {label}, cells with every gate > 0 | {auc(v[known], ok[known]):.3f} |")
print("\n| acceptance rule (support >= 0.1, friction cone, and) | kept | precision | recall |\n| --- | --- | --- | --- |")
base = (M[:, I["support"]] >= 0.1) & (M[:, I["friction_cone"]] == 1)
rules = [("centroid_distance <= 0.5 (the previous default)", M[:, I["centroid_distance"]] <= 0.5)]
rules += [(f"friction_load <= {L}", finite(M[:, I["friction_load"]]) <= L) for L in (0.25, 0.35, 0.5, 0.75, 1.0)]
rules += [(f"friction_load <= 0.5, push <= {P * 1000:.0f} mm",
           (finite(M[:, I["friction_load"]]) <= 0.5) & (M[:, I["push"]] <= P)) for P in (0.01, 0.015, 0.02)]
for label, r in rules:
    keep = base & r
    print(f"| {label} | {keep.sum()} | {ok[keep].mean():.3f} | {(keep & ok).sum() / ok.sum():.3f} |")
PY
