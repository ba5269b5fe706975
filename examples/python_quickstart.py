#!/usr/bin/python3
"""graspmap from Python, step by step (docs/python.md).

Run it from the repository root after ./scripts/setup.sh (which builds the module and puts it on
/usr/bin/python3's path):

    /usr/bin/python3 examples/python_quickstart.py [--quick] [--output map.h5]

It maps the bundled YCB tomato soup can with the Robotiq 2F-85, prints the five best wrist
poses, evaluates a pose between grid cells and writes the map. `--quick` uses a coarse grid
(1 cm, 72 orientations) and fewer points, for the tests.
"""

import argparse
import pathlib

import numpy as np

import graspmap

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--quick", action="store_true", help="coarse grid and fewer points (seconds -> a fraction)")
parser.add_argument("--output", default="quickstart_map.h5", help="map file to write")
args = parser.parse_args()

# %% 1. The object. load_object reads a cloud or a mesh (metres) and prepares the object model:
# meshes are sampled evenly (ObjectInputParams.sampling), normals are estimated when missing, and
# the object frame is put at the points' centroid with the file's axes (docs/conventions.md).
object_params = graspmap.ObjectInputParams()
object_params.sampling.point_count = 2000 if args.quick else 5000
obj = graspmap.load_object(str(HERE / "005_tomato_soup_can.obj"), object_params)
print(f"object: {len(obj)} points, radius {obj.radius:.4f} m")
# The same from numpy: points (N, 3) and optional outward normals (N, 3), e.g. from a camera:
#   obj = graspmap.prepare_object(points, normals, viewpoint=camera_position)

# %% 2. The gripper: a YAML file (docs/gripper.md). load_gripper also takes the name of a shipped
# gripper ("robotiq-2f85", "franka-hand", "radial-3f"), found with graspmap.gripper_dir().
gripper = graspmap.load_gripper(str(ROOT / "grippers" / "robotiq-2f85.yaml"))
print(f"gripper: {gripper.name} ({gripper.kind}, {len(gripper.fingers)} fingers)")

# %% 3. The map. MapParams holds the CLI's defaults (5 mm voxels, 88 orientations, surface scan);
# every field can be set by keyword or attribute. build_map releases the GIL while it works; the
# optional progress callback gets (stage, done, total) and may return False to cancel (graspmap.Cancelled).
params = graspmap.MapParams()
if args.quick:
    params.resolution = 0.01
    params.orientations = 72


def progress(stage, done, total):
    if stage == "evaluation" and done == total:
        print(f"  evaluated {total} candidate cells")


grasp_map = graspmap.build_map(obj, gripper, params, progress=progress)
counts = grasp_map.counts
print(f"map: {counts.cells_graspable} graspable of {counts.cells_evaluated} evaluated cells "
      f"({counts.cells_in_grid} in the grid) in {grasp_map.timings['total']:.2f} s")

# %% 4. The five best wrist poses. A pose is the wrist frame in the object frame: position = palm
# centre (m), quaternion in (w, x, y, z) order, scalar first. The cells' data are numpy arrays
# with one row per cell: positions (N, 3), quaternions (N, 4), measures (N, MEASURE_COUNT).
names = graspmap.measure_names()
best = graspmap.best_indices(grasp_map, 5)
print("five best wrist poses (object frame; quaternion (w, x, y, z)):")
for rank, i in enumerate(best, 1):
    p = grasp_map.positions[i]
    q = grasp_map.quaternions[i]
    m = grasp_map.measures[i]
    print(f"  #{rank} grade {m[names.index('grade')]:.3f}  position [{p[0]:+.4f} {p[1]:+.4f} {p[2]:+.4f}]"
          f"  quaternion [{q[0]:+.4f} {q[1]:+.4f} {q[2]:+.4f} {q[3]:+.4f}]")
# For a robot, the pose in the input file's frame as a 4x4 matrix:
top = grasp_map.cell(int(best[0]))
print("best pose in the input frame (4x4):\n", np.round(graspmap.cell_pose_in_input(grasp_map, top), 4))

# %% 5. A pose between cells. CellEvaluator runs the same simulation, measures and acceptance tests
# as build_map at any wrist pose (object frame). On the map's grid with the map's parameters it
# reproduces the map's cells exactly. Poses go in as (position, quaternion w-x-y-z) or as a 4x4
# object_from_wrist matrix; here the best cell's pose is moved 3 mm along the wrist's y axis and
# turned 10 degrees about its approach (z) axis, which is not a grid cell.
evaluator = graspmap.CellEvaluator(obj, gripper, grasp_map.grid, params)
outcome, cell = evaluator.evaluate_pose(top.position, top.quaternion)
print(f"at the best cell: {outcome.name}, grade {cell.grade:.3f} (map: {top.grade:.3f})")
angle = np.radians(10.0)
turn = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
pose = top.pose.copy()                     # 4x4 [R t; 0 0 0 1], columns of R = wrist x, y, z
pose[:3, 3] += 0.003 * pose[:3, 1]         # 3 mm along the wrist's y axis
pose[:3, :3] = pose[:3, :3] @ turn         # then 10 degrees about its approach axis
outcome, cell = evaluator.evaluate_pose(pose)
if cell is not None:  # Rejected or Graspable come with every measure
    print(f"between cells: {outcome.name}, grade {cell.grade:.3f}, support {cell.measure('support'):.3f}")
else:  # Collision or TooFewContacts
    print(f"between cells: {outcome.name}")

# %% 6. Write the map (HDF5, docs/map-format.md; read it back with graspmap.read_map or h5py).
# build_map leaves the input file's name and hash empty; the CLI fills them in, so do we.
grasp_map.input_file = str(HERE / "005_tomato_soup_can.obj")
grasp_map.input_hash = graspmap.file_hash(grasp_map.input_file)
graspmap.write_map(grasp_map, args.output)
print(f"map written to {args.output} ({len(graspmap.read_map(args.output))} cells)")
