#!/bin/sh
# The design batch on one machine, one process against MPI ranks (docs/design.md, "Scale-out"):
# the 10 shared YCB objects x 6 apertures of the 2F-85 (60-110 mm) at default map settings, run
#   1. by one process with THREADS threads (2),
#   2. again into the same folder (every map cached),
#   3. by `mpirun -np RANKS` (2) with one thread per rank, into a fresh folder,
# then prints the wall times, the speed-up and the rerun's share of the first run, and checks
# that both summaries agree but for the timing fields.
# Usage: bench/design_scaleout.sh [build/graspmap] [objects (1-10, default 10)]
# Environment: THREADS, RANKS, KEEP=1 (keep the work folder), MPIRUN (default
# "mpirun --oversubscribe", plus --allow-run-as-root when run as root).
set -eu
CLI=${1:-build/graspmap}
COUNT=${2:-10}
THREADS=${THREADS:-2}
RANKS=${RANKS:-2}
DATA=${GRASPMAP_SHARED_DATA:-$(dirname "$0")/../../shared/data}
[ -d "$DATA/objects" ] || { echo "design_scaleout: no shared data in $DATA (set GRASPMAP_SHARED_DATA)"; exit 0; }
DATA=$(cd "$DATA" && pwd)
command -v mpirun >/dev/null || { echo "design_scaleout: mpirun not found (apt-get install openmpi-bin)"; exit 1; }
MPIRUN=${MPIRUN:-mpirun --oversubscribe}
[ "$(id -u)" = 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
WORK=$(mktemp -d)
[ "${KEEP:-0}" = 1 ] && echo "design_scaleout: work folder $WORK" || trap 'rm -rf "$WORK"' EXIT

{
  echo "base: robotiq-2f85"
  echo "sweep: {max_aperture: [0.06, 0.07, 0.08, 0.09, 0.1, 0.11]}"
  echo "objects:"
  for f in 002_master_chef_can/002_master_chef_can_converted.ply 003_cracker_box/cracker_box_visual.obj \
           004_sugar_box/004_sugar_box_converted.ply 005_tomato_soup_can/tomato_soup_can_visual.obj \
           006_mustard_bottle/mustard_bottle_visual.obj 010_potted_meat_can/010_potted_meat_can_converted.ply \
           011_banana/banana_visual.obj 024_bowl/bowl_visual.obj 035_power_drill/power_drill_visual.obj \
           055_baseball/baseball_visual.obj; do
    echo "  - $DATA/objects/$f"
  done | head -n "$COUNT"
} > "$WORK/study.yaml"

now() { date +%s.%N; }
t0=$(now); "$CLI" design "$WORK/study.yaml" -o "$WORK/one" -q --threads "$THREADS" > "$WORK/one.txt"; t1=$(now)
cp "$WORK/one/summary.csv" "$WORK/first.csv"  # the rerun rewrites it (statuses "reused")
"$CLI" design "$WORK/study.yaml" -o "$WORK/one" -q --threads "$THREADS" > "$WORK/rerun.txt"; t2=$(now)
$MPIRUN -np "$RANKS" "$CLI" design "$WORK/study.yaml" -o "$WORK/ranks" -q --threads 1 > "$WORK/ranks.txt"; t3=$(now)
python3 - "$WORK" "$THREADS" "$RANKS" "$t0" "$t1" "$t2" "$t3" <<'PY'
import re, sys
work, threads, ranks = sys.argv[1], sys.argv[2], sys.argv[3]
t0, t1, t2, t3 = map(float, sys.argv[4:])
def summary(path):
    text = open(f"{work}/{path}").read()
    return re.sub(r"(maps/[0-9a-f]{16}\.h5),[^,]*,", r"\1,_,", text)
same = summary("first.csv") == summary("ranks/summary.csv")
import csv
cost = {}
for row in csv.DictReader(open(f"{work}/first.csv")):
    if row["scope"] == "object":
        cost[row["object"]] = cost.get(row["object"], 0) + float(row["seconds"])
jobs = open(f"{work}/one.txt").readline().strip()
print(f"design_scaleout: {jobs}")
print(f"design_scaleout: 1 process x {threads} threads {t1 - t0:.1f} s, cached rerun {t2 - t1:.2f} s "
      f"(rerun/first = {(t2 - t1) / (t1 - t0):.4f})")
print(f"design_scaleout: {ranks} MPI ranks x 1 thread {t3 - t2:.1f} s, speed-up {(t1 - t0) / (t3 - t2):.2f}")
print(f"design_scaleout: an object's maps took {min(cost.values()):.1f} to {max(cost.values()):.1f} s "
      f"(one process)")
print(f"design_scaleout: summaries {'identical' if same else 'DIFFER'} but for the seconds column")
sys.exit(0 if same else 1)
PY
