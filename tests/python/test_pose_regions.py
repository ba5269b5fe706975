"""The pose-level evaluator and the pose regions from Python (python/bind_regions.cpp) and
`graspmap plan --regions` (docs/planning.md, "Pose regions"), on the synthetic table scene of
test_planning.py: a box on a table with a clutter box beside it, seen from above.

Run by ctest's python_checks (PYTHONPATH=build/python, GRASPMAP_CLI=build/graspmap).
"""

import json
import os

import pytest

from cli_run import run

np = pytest.importorskip("numpy")
if os.environ.get("GRASPMAP_PYTHON_MODULE") == "1":
    import graspmap as gm
else:
    gm = pytest.importorskip("graspmap")

from test_plan_formats import rotation_wxyz  # noqa: E402
from test_planning import camera_pose, in_camera, scene_world  # noqa: E402  (the same scene)


def region_params():
    p = gm.PlanParams(k=5, approach_direction=np.array([0, 0, -1.0]), approach_cone=np.radians(45))
    p.map.resolution = 0.01
    p.map.orientations = 88
    p.regions.enabled = True
    p.regions.samples = 60
    p.regions.max_regions = 3
    return p


@pytest.fixture(scope="module")
def planned():
    pose = camera_pose()
    pts, nrm = in_camera(*scene_world(), pose)
    planner = gm.Planner(gm.load_gripper("robotiq-2f85"), region_params())
    return planner, planner.plan(pts, nrm, world_from_camera=pose)


def test_regions_cover_the_constrained_cells_largest_first(planned):
    _, r = planned
    assert r.regions is not None and r.regions.graded
    regions = r.regions.regions
    assert 1 <= len(regions) <= 3 and r.regions.found >= len(regions)
    sizes = [len(g.cell_ids) for g in regions]
    assert sizes == sorted(sizes, reverse=True) and sum(sizes) <= r.regions.cells
    down = np.array([0, 0, -1.0])
    world_from_object = np.array(r.map.input_from_object)
    cells = {int(i): k for k, i in enumerate(r.map.cell_id)}
    positions, quaternions = r.map.positions, r.map.quaternions
    for g in regions:
        assert g.best_grade >= g.mean_grade > 0 and g.samples == 60 and 0 <= g.samples_accepted <= 60
        assert g.best_cell_id in set(g.cell_ids.tolist())
        for cid in g.cell_ids[:50]:
            k = cells[int(cid)]
            approach = world_from_object[:3, :3] @ rotation_wxyz(quaternions[k])[:, 2]
            assert approach @ down >= np.cos(np.radians(45)) - 1e-9  # the cone holds for every member
            assert np.all(positions[k] >= g.position_min) and np.all(positions[k] <= g.position_max)


def test_pose_evaluator_regrades_the_grasps_and_names_failures(planned):
    planner, r = planned
    ev = planner.pose_evaluator(r)
    assert r.grasps
    for g in r.grasps:
        grade = ev.grade(g.world_from_wrist)
        assert grade.accepted and grade.reason == "accepted"
        assert abs(grade.grade - g.score) < 1e-9
        assert abs(grade.opening_width - g.opening_width) < 1e-9
        exact = ev.grade(g.object_from_wrist, frame="object")  # the cell's pose, object frame
        assert abs(exact.grade - g.score) < 1e-12 and exact.cell.finger_travel == g.cell.finger_travel
    positions = np.array([g.world_from_wrist[:3, 3] for g in r.grasps])
    quats = np.array([g.quaternion_wxyz for g in r.grasps])
    batch = ev.grade_poses(positions, quats)
    assert batch["accepted"].all() and np.allclose(batch["grade"], [g.score for g in r.grasps], atol=1e-9)
    low = r.grasps[0].world_from_wrist.copy()
    low[2, 3] = 0.02  # down through the table
    through = ev.grade(low)
    assert not through.accepted and through.reason == "collision_table" and through.collision == "table"
    assert through.cell is None and np.isnan(through.grade)
    assert ev.open_gripper_collision(low) == "table"
    with pytest.raises(gm.Error, match="frame"):
        ev.grade(low, frame="camera")


def test_sampler_reproduces_the_plans_sample_counts(planned):
    planner, r = planned
    ev = planner.pose_evaluator(r)
    region = r.regions.regions[0]
    sampler = gm.RegionSampler(region, r.map.grid, seed=1)  # the plan's default seed
    poses = sampler.samples(60)
    assert poses.shape == (60, 4, 4)
    assert np.all(poses[:, :3, 3] >= region.position_min - 1e-12)
    assert np.all(poses[:, :3, 3] <= region.position_max + 1e-12)
    assert np.array_equal(poses[7], sampler.sample(7))
    accepted = sum(ev.grade(p, frame="object").accepted for p in poses)
    assert accepted == region.samples_accepted
    assert all(sampler.distance(p) == 0 for p in poses[:10])
    every = gm.pose_regions(r.map)  # without the cone: every cell of the map in some region
    assert sum(len(g.cell_ids) for g in every) == len(r.map)
    if r.regions.found == len(r.regions.regions):  # all reported: their cells give the same regions again
        ids = np.concatenate([g.cell_ids for g in r.regions.regions])
        again = gm.pose_regions(r.map, cell_ids=ids)
        assert [g.cell_ids.tolist() for g in again] == [g.cell_ids.tolist() for g in r.regions.regions]


def test_cli_plan_regions_json_matches_its_schema(tmp_path):
    from test_json_schemas import check

    pts, _ = scene_world()
    scene = tmp_path / "scene.xyz"
    np.savetxt(scene, pts - [0, 0, 0.6], fmt="%.17g")  # a camera 60 cm above the table, axes the world's
    out = tmp_path / "grasps.json"
    args = ["plan", scene, "--camera-pose", "0,0,0.6,0,0,0,1", "--resolution", "0.01", "--orientations", "88",
            "--approach-dir", "0,0,-1", "--approach-cone", "45", "--regions", "--region-samples", "20",
            "--max-regions", "2", "-o", out, "-q"]
    done = run(*args, "--json")
    assert done.returncode == 0, done.stderr
    plan = json.loads(done.stdout)
    check("plan.schema.json", plan)
    regions = plan["regions"]
    assert regions["connectivity"] == 26 and regions["graded"] and regions["samples_per_region"] == 20
    assert 1 <= len(regions["regions"]) <= 2 and regions["found"] >= len(regions["regions"])
    for g in regions["regions"]:
        assert g["samples"] == 20 and 0 <= g["accepted_fraction"] <= 1
        assert len(g["central_pose"]["quaternion_wxyz"]) == 4
    again = run(*args, "--json", "--threads", "1")  # the same for any thread count
    assert json.loads(again.stdout)["regions"] == regions
    text = run(*args)
    assert text.returncode == 0 and "pose regions" in text.stdout
    bad = run(*args, "--region-connectivity", "8")
    assert bad.returncode != 0 and "--region-connectivity" in bad.stderr
