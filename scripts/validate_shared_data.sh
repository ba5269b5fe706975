#!/usr/bin/env bash
# Physics validation of the maps of every YCB object in ../shared/data/objects with the Robotiq
# 2F-85 and the Franka hand: builds each map (graspmap compute), runs graspmap validate on it
# (collision_hulls/ when the object has them, else the convex hull of the *_converted.ply mesh of
# the convex objects 002, 004, 010), then pools
# every trial: ROC AUC of the grade over all feasible trials, a per-object table, the success of
# the maps' top 10 % cells. Prints a markdown table; writes OUTDIR/aggregate.json.
#
# Usage: scripts/validate_shared_data.sh [OUTDIR]          (default: out/shared-validation)
# Environment: GRASPMAP (default build/graspmap), TRIALS (200 stratified trials per map),
#              TOP_K (20), TOP10_SAMPLE (50 cells drawn from the rest of each map's top 10 %), SEED (1), THREADS (0 = all cores), GRIPPERS ("robotiq-2f85 franka-hand"),
#              OBJECTS (glob of object folders, default "0*"), AGGREGATE_ONLY=1 (skip the runs),
#              WEIGHTS (a grade weights YAML for graspmap compute --weights; default: the built-in),
#              COMPUTE_ARGS (further graspmap compute options, e.g. "--orientations 600").
set -euo pipefail
cd "$(dirname "$0")/.."
data=../shared/data
out=${1:-out/shared-validation}
bin=${GRASPMAP:-build/graspmap}
trials=${TRIALS:-200}
top_k=${TOP_K:-20}
top10_sample=${TOP10_SAMPLE:-50}
seed=${SEED:-1}
threads=${THREADS:-0}
grippers=${GRIPPERS:-robotiq-2f85 franka-hand}
[ -d "$data/objects" ] || { echo "no $data/objects: nothing to validate"; exit 0; }
mkdir -p "$out"

if [ "${AGGREGATE_ONLY:-0}" != 1 ]; then
  for d in "$data"/objects/${OBJECTS:-0*}/; do
    name=$(basename "$d")
    # The scan: *_visual.obj (centred, bottom at z = 0), else *_converted.ply (original YCB
    # frame, not centred: the map's input_from_object handles it).
    f=$(ls "$d"*_visual.obj 2>/dev/null | head -1 || true)
    [ -n "$f" ] || f=$(ls "$d"*_converted.ply 2>/dev/null | head -1 || true)
    [ -n "$f" ] || { echo "== $name: no *_visual.obj or *_converted.ply, skipped" >&2; continue; }
    collision=() geometry=spheres
    if [ -d "$d/collision_hulls" ]; then collision=(--collision "$d/collision_hulls"); geometry="collision hulls"
    elif [[ "$f" == *_converted.ply ]]; then
      # 002, 004, 010: convex cans and a box given as a mesh, no decomposition: one convex hull of
      # the mesh's vertices, exact for a convex object (spheres: ~2000 geoms, 1.5 trials/s).
      collision=(--collision-hull-of-object); geometry="convex hull of the mesh"
    fi
    for g in $grippers; do
      dir="$out/$name/$g"
      mkdir -p "$dir"
      echo "== $name with $g: $(basename "$f"), $geometry" >&2
      "$bin" compute "$f" --gripper "$g" ${WEIGHTS:+--weights "$WEIGHTS"} ${COMPUTE_ARGS:-} --threads "$threads" -q -o "$dir/map.h5" >"$dir/compute.txt"
      "$bin" info "$dir/map.h5" --json >"$dir/info.json"
      rm -f "$dir/summary.json" "$dir/trials.json"
      if grep -q '"cells_graspable": 0' "$dir/info.json"; then
        # A gripper that cannot hold the object (e.g. wider than its aperture): nothing to try.
        echo "no graspable cells" >&2
        continue
      fi
      "$bin" validate "$dir/map.h5" --object "$f" "${collision[@]}" --trials "$trials" --top-k "$top_k" \
        --top10-sample "$top10_sample" --seed "$seed" --threads "$threads" -q -o "$dir" >"$dir/validate.txt"
      sed -n '3p;7p;8p' "$dir/validate.txt" >&2
    done
  done
fi

/usr/bin/python3 - "$out" <<'PY'
# Aggregation: reads OUT/<object>/<gripper>/{summary,trials}.json. The AUC is recomputed here
# (midranks, numpy) independently of the C++ code.
import json, os, sys
import numpy as np

out = sys.argv[1]

def auc(scores, labels):
    s = np.asarray(scores, float); y = np.asarray(labels, bool)
    keep = np.isfinite(s); s, y = s[keep], y[keep]
    npos, nneg = int(y.sum()), int((~y).sum())
    if npos == 0 or nneg == 0:
        return None
    order = np.argsort(s, kind="mergesort"); ranks = np.empty(len(s)); sorted_s = s[order]
    i = 0
    while i < len(s):  # midranks of tie groups (1-based)
        j = i
        while j + 1 < len(s) and sorted_s[j + 1] == sorted_s[i]:
            j += 1
        ranks[order[i:j + 1]] = (i + j) / 2 + 1
        i = j + 1
    u = ranks[y].sum() - npos * (npos + 1) / 2
    return float(u / (npos * nneg))

def rate(k, n):
    return None if n == 0 else k / n

def fmt(v, digits=3):
    return "n/a" if v is None else f"{v:.{digits}f}"

rows, empty, pooled_grade, pooled_success, pooled_by_gripper = [], [], [], [], {}
top10 = {"trials": 0, "successes": 0}; topk = {"trials": 0, "successes": 0}
for obj in sorted(os.listdir(out)):
    for grip in sorted(os.listdir(os.path.join(out, obj))) if os.path.isdir(os.path.join(out, obj)) else []:
        d = os.path.join(out, obj, grip)
        if not os.path.isfile(os.path.join(d, "summary.json")):
            info = os.path.join(d, "info.json")
            if os.path.isfile(info) and json.load(open(info))["counts"]["cells_graspable"] == 0:
                empty.append({"object": obj, "gripper": grip})
            continue
        summary = json.load(open(os.path.join(d, "summary.json")))
        trials = json.load(open(os.path.join(d, "trials.json")))["trials"]
        feasible = [t for t in trials if t["outcome"] not in ("infeasible", "table_collision")]
        g = [t["grasp"]["grade"] if t["grasp"]["grade"] is not None else float("nan") for t in feasible]
        y = [t["success"] for t in feasible]
        a = auc(g, y)
        c_auc = summary["auc"]["grade"]["auc"]
        if (a is None) != (c_auc is None) or (a is not None and abs(a - c_auc) > 1e-9):
            print(f"warning: {obj}/{grip}: AUC {a} recomputed here differs from summary.json's {c_auc}",
                  file=sys.stderr)
        pooled_grade += g; pooled_success += y
        pg = pooled_by_gripper.setdefault(grip, ([], []))
        pg[0].extend(g); pg[1].extend(y)
        for key, acc in (("top10_percent", top10), ("top_k", topk)):
            acc["trials"] += summary[key]["trials"]; acc["successes"] += summary[key]["successes"]
        rows.append({
            "object": obj, "gripper": grip, "geometry": summary["geometry"],
            "map_cells": summary["map_cells"], "trials": summary["trials"], "feasible": summary["feasible"],
            "successes": summary["successes"], "success_rate_feasible": summary["success_rate_feasible"],
            "auc_grade": a,
            "auc_alignment_min": summary["auc"]["alignment_min"]["auc"],
            "auc_support": summary["auc"]["support"]["auc"],
            "top10_trials": summary["top10_percent"]["trials"],
            "top10_cells": summary["top10_percent"]["map_cells"],
            "top10_success_estimate": summary["top10_percent"]["success_rate_estimate"],
            "top10_feasible_estimate": summary["top10_percent"]["feasible_rate_estimate"],
            "top_k_success_rate": summary["top_k"]["success_rate"],
            "deciles_success_rate": [e["success_rate"] for e in summary["deciles"]],
            "trials_per_second": summary["trials_per_second"],
        })

if not rows:
    print(f"no validation results under {out}")
    sys.exit(0)
overall = {
    "runs": len(rows),
    "trials": sum(r["trials"] for r in rows),
    "feasible": sum(r["feasible"] for r in rows),
    "successes": sum(r["successes"] for r in rows),
    "auc_grade_pooled": auc(pooled_grade, pooled_success),
    "auc_grade_pooled_by_gripper": {k: auc(*v) for k, v in pooled_by_gripper.items()},
    "top10_percent": dict(top10, success_rate=rate(top10["successes"], top10["trials"])),
    # Each map's estimate (its top-k census plus the uniform sample of the rest of its top 10 %),
    # averaged over the maps with graspable cells, and weighted by their top-10 % cell counts.
    "top10_success_estimate_mean": float(np.mean([r["top10_success_estimate"] for r in rows
                                                  if r["top10_success_estimate"] is not None])),
    "top10_feasible_estimate_mean": float(np.mean([r["top10_feasible_estimate"] for r in rows
                                                   if r["top10_feasible_estimate"] is not None])),
    "top10_success_estimate_cell_weighted": float(
        sum(r["top10_success_estimate"] * r["top10_cells"] for r in rows if r["top10_success_estimate"] is not None)
        / sum(r["top10_cells"] for r in rows if r["top10_success_estimate"] is not None)),
    "maps_without_graspable_cells": empty,
    "top_k": dict(topk, success_rate=rate(topk["successes"], topk["trials"])),
}
overall["success_rate_feasible"] = rate(overall["successes"], overall["feasible"])

print("| object | gripper | geometry | cells | trials | feasible | success (feasible) | AUC grade | AUC alignment_min | AUC support | top 10 % success (est.) | top 10 % feasible (est.) | top-k success | trials/s |")
print("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for r in rows:
    geo = ("hulls" if r["geometry"].startswith("collision hulls") else
           "mesh hull" if r["geometry"].startswith("convex hull") else "spheres")
    print(f"| {r['object']} | {r['gripper']} | {geo} | {r['map_cells']} | {r['trials']} | {r['feasible']} | {fmt(r['success_rate_feasible'])} "
          f"| {fmt(r['auc_grade'])} | {fmt(r['auc_alignment_min'])} | {fmt(r['auc_support'])} "
          f"| {fmt(r['top10_success_estimate'])} | {fmt(r['top10_feasible_estimate'])} | {fmt(r['top_k_success_rate'])} | {r['trials_per_second']:.1f} |")
for e in empty:
    print(f"| {e['object']} | {e['gripper']} | | 0 | no graspable cells: nothing tried | | | | | | | | | |")
print()
print(f"**Pooled** over {overall['runs']} maps: {overall['trials']} trials, {overall['feasible']} feasible, "
      f"{overall['successes']} successes (rate among feasible {fmt(overall['success_rate_feasible'])}); "
      f"ROC AUC of the grade {fmt(overall['auc_grade_pooled'])} "
      f"({', '.join(f'{k} {fmt(v)}' for k, v in overall['auc_grade_pooled_by_gripper'].items())}); "
      f"top 10 % cells: estimated success {fmt(overall['top10_success_estimate_mean'])} on average over the maps "
      f"({fmt(overall['top10_success_estimate_cell_weighted'])} weighted by their top-10 % cells; feasible "
      f"{fmt(overall['top10_feasible_estimate_mean'])}), from {top10['successes']}/{top10['trials']} top-k and sampled "
      f"trials succeeding; "
      f"top-k: {topk['successes']}/{topk['trials']} = {fmt(overall['top_k']['success_rate'])}; "
      f"{len(empty)} maps without graspable cells ({', '.join(e['object'] + '/' + e['gripper'] for e in empty) or 'none'}).")
path = os.path.join(out, "aggregate.json")
tmp = path + ".tmp"
with open(tmp, "w") as f:
    json.dump({"overall": overall, "runs": rows}, f, indent=2)
os.replace(tmp, path)
print(f"\n(written {path})")
PY
