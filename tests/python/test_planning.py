"""The Planner from Python (python/bind_planning.cpp, docs/planning.md) and `graspmap plan`'s JSON
(docs/schemas/plan.schema.json), on a synthetic table scene: a box on a table and a second box
beside it as clutter, seen by a camera above; and on the real captures in ../shared when present.

Run by ctest's python_checks (PYTHONPATH=build/python, GRASPMAP_CLI=build/graspmap).
"""

import json
import os
import pathlib
import threading

import pytest

from cli_run import run

np = pytest.importorskip("numpy")
if os.environ.get("GRASPMAP_PYTHON_MODULE") == "1":
    import graspmap as gm
else:
    gm = pytest.importorskip("graspmap")

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
SHARED = SOURCE_DIR.parent / "shared" / "data" / "clouds"
CLUTTER_CENTER, CLUTTER_HALF = np.array([0.075, 0.0]), 0.02


def box_surface(size, center, step=0.004):
    """Points and outward normals of a box standing on z = 0, without its bottom face."""
    size, center = np.asarray(size, float), np.asarray(center, float)
    pts, nrm = [], []
    for axis in range(3):
        a, b = (axis + 1) % 3, (axis + 2) % 3
        ua = np.linspace(-size[a] / 2, size[a] / 2, int(round(size[a] / step)) + 1)
        ub = np.linspace(-size[b] / 2, size[b] / 2, int(round(size[b] / step)) + 1)
        ga, gb = np.meshgrid(ua, ub, indexing="ij")
        for side in (-1, 1):
            p = np.zeros((ga.size, 3))
            p[:, axis] = side * size[axis] / 2
            p[:, a], p[:, b] = ga.ravel(), gb.ravel()
            n = np.zeros_like(p)
            n[:, axis] = side
            pts.append(p + center)
            nrm.append(n)
    p, n = np.vstack(pts), np.vstack(nrm)
    p, idx = np.unique(np.round(p, 9), axis=0, return_index=True)
    n = n[idx]
    keep = p[:, 2] > 1e-9
    return p[keep], n[keep]


def scene_world(clutter=True):
    xs = np.arange(-0.25, 0.25 + 1e-9, 0.005)
    gx, gy = np.meshgrid(xs, xs, indexing="ij")
    table = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    under = (np.abs(table[:, 0]) < 0.025) & (np.abs(table[:, 1]) < 0.025)
    if clutter:
        under |= (np.abs(table[:, 0] - CLUTTER_CENTER[0]) < CLUTTER_HALF) & (np.abs(table[:, 1]) < CLUTTER_HALF)
    table = table[~under]
    parts = [(table, np.tile([0.0, 0.0, 1.0], (len(table), 1))), box_surface([0.05, 0.05, 0.10], [0, 0, 0.05])]
    if clutter:
        parts.append(box_surface([0.04, 0.04, 0.08], [0.075, 0, 0.04]))
    return np.vstack([p for p, _ in parts]), np.vstack([n for _, n in parts])


def camera_pose(eye=(-0.3, -0.4, 0.5)):
    eye = np.asarray(eye, float)
    z = -eye / np.linalg.norm(eye)
    x = np.cross(z, [0, 0, 1.0])
    x /= np.linalg.norm(x)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    pose[:3, 3] = eye
    return pose


def in_camera(points, normals, world_from_camera):
    r, t = world_from_camera[:3, :3], world_from_camera[:3, 3]
    return (points - t) @ r, normals @ r


def quick_params(**kw):
    p = gm.PlanParams(k=20, **kw)
    p.map.resolution = 0.01
    p.map.orientations = 88  # the aligned grid: top-down approaches exactly
    return p


@pytest.fixture(scope="module")
def gripper():
    return gm.load_gripper("robotiq-2f85")


@pytest.fixture(scope="module")
def camera_scene():
    pose = camera_pose()
    pts, nrm = in_camera(*scene_world(), pose)
    return pts, nrm, pose


def test_plan_finds_both_boxes_and_grasps_the_nearest_clear_of_clutter(gripper, camera_scene):
    pts, nrm, pose = camera_scene
    r = gm.Planner(gripper, quick_params()).plan(pts, nrm, world_from_camera=pose)
    assert len(r.clusters) == 2 and all(c.on_table for c in r.clusters)
    nearest = min(r.clusters, key=lambda c: c.camera_distance)
    assert r.chosen == nearest.id and r.chosen_by == "nearest the camera"
    assert np.linalg.norm(r.clusters[r.chosen].centroid[:2]) < 0.01
    assert np.allclose(r.table.normal, [0, 0, 1], atol=1e-3)
    assert r.grasps, r.hint
    assert r.rejected["collision_other_clusters"] > 0 and r.rejected["collision_table"] > 0
    for g in r.grasps:
        w = g.world_from_wrist
        assert np.allclose(w[:3, :3].T @ w[:3, :3], np.eye(3), atol=1e-9)
        assert np.allclose(g.camera_from_wrist, np.linalg.inv(pose) @ w, atol=1e-9)
        assert np.allclose(g.approach, w[:3, 2]) and np.allclose(g.closing, w[:3, 0])
        # the pre-grasp lies approach_clearance back along the approach, the retreat above
        assert np.allclose(w[:3, 3] - g.world_from_pregrasp[:3, 3], 0.05 * g.approach, atol=1e-9)
        assert np.allclose(g.world_from_retreat[:3, 3] - w[:3, 3], 0.1 * r.table.normal, atol=1e-9)
        # the TCP lies between the pads inside the chosen box, not in the clutter
        assert abs(g.tcp[0]) < 0.035 and abs(g.tcp[1]) < 0.035 and 0 < g.tcp[2] < 0.11
        q = g.quaternion_wxyz
        assert abs(np.linalg.norm(q) - 1) < 1e-9
    scores = [g.score for g in r.grasps]
    assert scores == sorted(scores, reverse=True)


def test_approach_cone_and_suppression(gripper, camera_scene):
    pts, nrm, pose = camera_scene
    p = quick_params(approach_direction=np.array([0, 0, -1.0]), approach_cone=np.radians(25),
                     min_distance=0.02, min_angle=np.radians(30))
    r = gm.Planner(gripper, p).plan(pts, nrm, world_from_camera=pose)
    assert r.grasps, r.hint
    assert r.rejected["approach_cone"] > 0
    for g in r.grasps:
        assert -g.approach[2] >= np.cos(np.radians(25)) - 1e-12
    tcps = r.tcps
    assert tcps.shape == (len(r.grasps), 3)
    for a in range(len(r.grasps)):
        for b in range(a):
            ra, rb = r.grasps[a].world_from_wrist[:3, :3], r.grasps[b].world_from_wrist[:3, :3]
            angle = np.arccos(np.clip((np.trace(ra.T @ rb) - 1) / 2, -1, 1))
            assert np.linalg.norm(tcps[a] - tcps[b]) >= 0.02 or angle >= np.radians(30)


def test_plan_releases_the_gil_and_reports_progress(gripper, camera_scene):
    pts, nrm, pose = camera_scene
    planner = gm.Planner(gripper, quick_params())
    ticks, calls = [], []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.005)

    t = threading.Thread(target=tick)
    t.start()
    try:
        planner.plan(pts, nrm, world_from_camera=pose, progress=lambda s, d, n: calls.append((s, d, n)))
    finally:
        stop.set()
        t.join()
    assert len(ticks) > 5 and calls
    assert {"segmentation", "candidates", "evaluation"} <= {c[0] for c in calls}
    with pytest.raises(gm.Cancelled):
        planner.plan(pts, nrm, world_from_camera=pose, progress=lambda s, d, n: False)


def test_bad_scenes_and_parameters_raise_one_line_errors(gripper, camera_scene):
    pts, nrm, pose = camera_scene
    planner = gm.Planner(gripper, quick_params())
    table = pts[np.abs(scene_world()[0][:, 2]) < 1e-12]
    with pytest.raises(gm.Error, match="no cluster off the table plane"):
        planner.plan(table, world_from_camera=pose)
    with pytest.raises(gm.Error, match="no table plane"):
        planner.plan(box_surface([0.03, 0.03, 0.03], [0, 0, 0.015])[0])
    bad = pose.copy()
    bad[:3, :3] *= 2
    with pytest.raises(gm.Error, match="world_from_camera: not a rigid transform"):
        planner.plan(pts, nrm, world_from_camera=bad)
    with pytest.raises(gm.Error, match="no cluster 5"):
        gm.Planner(gripper, quick_params(cluster=5)).segment(pts, nrm, world_from_camera=pose)
    with pytest.raises(gm.Error, match="PlanParams::k"):
        gm.Planner(gripper, gm.PlanParams(k=0))


def test_avoid_unobserved_rejects_grasps_into_unseen_space(gripper, camera_scene):
    pts, nrm, pose = camera_scene
    assert gm.PlanParams().avoid_unobserved is False
    off = gm.Planner(gripper, quick_params()).plan(pts, nrm, world_from_camera=pose)
    on = gm.Planner(gripper, quick_params(avoid_unobserved=True)).plan(pts, nrm, world_from_camera=pose)
    assert off.rejected["unobserved"] == 0
    assert on.rejected["unobserved"] > 0 and on.grasps, on.hint
    # the grasps kept approach from the camera's side or from above, never toward the camera
    camera = pose[:3, 3]
    for g in on.grasps:
        to_camera = camera - g.tcp
        to_camera[2] = 0
        assert g.approach @ (to_camera / np.linalg.norm(to_camera)) < 0.9


def test_cli_plan_json_matches_its_schema_and_the_file(tmp_path, camera_scene):
    from test_json_schemas import check  # the schema validator of the other suite

    pts, _, pose = camera_scene
    scene = tmp_path / "scene.xyz"
    np.savetxt(scene, pts, fmt="%.17g")
    q = np.empty(4)  # x, y, z, w from the rotation (Shepperd, w >= 0 branch is enough here)
    r = pose[:3, :3]
    w = np.sqrt(max(0.0, 1 + np.trace(r))) / 2
    q[:] = [(r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w), w]
    camera = ",".join(f"{v:.17g}" for v in [*pose[:3, 3], *q])
    out = tmp_path / "grasps.json"
    args = ["plan", scene, "--camera-pose", camera, "--resolution", "0.01", "--orientations", "88", "-o", out, "-q"]
    done = run(*args, "--json")
    assert done.returncode == 0, done.stderr
    plan = json.loads(done.stdout)
    check("plan.schema.json", plan)
    assert json.loads(out.read_text()) == plan
    assert plan["grasps"] and plan["quaternion_order"] == "wxyz" and plan["hint"] is None
    assert plan["rejected"]["unobserved"] == 0
    unseen = run(*args, "--json", "--avoid-unobserved")
    assert unseen.returncode == 0, unseen.stderr
    unseen_plan = json.loads(unseen.stdout)
    check("plan.schema.json", unseen_plan)
    assert unseen_plan["rejected"]["unobserved"] > 0 and unseen_plan["grasps"]
    text = run(*args)
    assert text.returncode == 0 and "clusters" in text.stdout and "on the table" in text.stdout
    bad = run("plan", scene, "--camera-pose", "0,0,0,0,0,0,2", "--json", timeout=60)
    assert bad.returncode == 1
    error = json.loads(bad.stderr)
    check("error.schema.json", error)
    assert "quaternion" in error["error"]["message"] and "unit" in error["error"]["message"]
    plain = run("plan", scene, "--camera-pose", "1,2,3")
    assert plain.returncode == 1 and plain.stderr.count("\n") == 1 and "--camera-pose" in plain.stderr


@pytest.mark.parametrize("capture", ["gpd/table_mug.pcd", "pcl/table_scene_mug_stereo_textured.pcd"])
def test_real_captures_give_grasps_on_the_mug_above_the_table(capture, gripper):
    path = SHARED / capture
    if not path.exists():
        pytest.skip(f"{path} is absent (../shared/data is not checked out)")
    cloud = gm.read_cloud(str(path))
    p = gm.PlanParams()
    r = gm.Planner(gripper, p).plan(cloud.points, viewpoint=cloud.viewpoint)
    on_table = [c for c in r.clusters if c.on_table]
    assert on_table and r.clusters[r.chosen].on_table
    chosen = r.clusters[r.chosen]
    assert 0.03 < max(chosen.extent) < 0.25  # mug-sized
    assert r.grasps, r.hint
    for g in r.grasps:
        assert r.table.height(g.tcp) > 0  # none through the table
