"""scripts/closed_loop.py's core on one object and one scene at fast settings: the record's
structure, the table check, determinism (same seed -> the same record, timings aside), and the
bindings it uses (scan_mesh, PhysicsTrial). The full study stays out of ctest."""

import copy
import math
import pathlib
import runpy
import types

import pytest

np = pytest.importorskip("numpy")
gm = pytest.importorskip("graspmap")

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = SOURCE_DIR / "scripts" / "closed_loop.py"
DATA = SOURCE_DIR.parent / "shared" / "data"
CAN = DATA / "objects" / "005_tomato_soup_can"


def load_script():
    """The script's functions (its main does not run)."""
    return types.SimpleNamespace(**runpy.run_path(str(SCRIPT), run_name="closed_loop"))


def without_timings(record):
    r = copy.deepcopy(record)
    r.pop("timings")
    return r


def box_mesh(lo, hi):
    v = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])], float)
    f = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    return gm.Mesh(v, np.array(f))


def test_scan_mesh_sees_a_box_from_above_deterministically():
    box = box_mesh([-0.05, -0.05, 0], [0.05, 0.05, 0.1])
    pose = gm.look_at([0, 0, 0.6], [0, 0, 0])
    a = gm.scan_mesh(box, pose, noise=True, seed=3)
    b = gm.scan_mesh(box, pose, noise=True, seed=3)
    c = gm.scan_mesh(box, pose, noise=True, seed=4)
    assert (a["width"], a["height"]) == (640, 480)
    assert len(a["points"]) == a["pixels_with_return"] > 1000
    np.testing.assert_array_equal(a["points"], b["points"])
    assert not np.array_equal(a["points"], c["points"])
    exact = gm.scan_mesh(box, pose, noise=False)
    np.testing.assert_allclose(exact["points"][:, 2], 0.1, atol=1e-9)  # the top face only
    np.testing.assert_allclose(exact["viewpoint"], [0, 0, 0.6])


def test_physics_trial_of_a_pose_on_a_box_on_the_table():
    gripper = gm.load_gripper("robotiq-2f85")
    hull = box_mesh([-0.025, -0.025, 0], [0.025, 0.025, 0.1])
    with pytest.raises(KeyError):
        gm.PhysicsTrial(gm.convex_hull_of_mesh(str(write_obj(hull)), np.eye(4)), gripper, {"no_such_field": 1})
    trial = gm.PhysicsTrial(gm.convex_hull_of_mesh(str(write_obj(hull)), np.eye(4)), gripper,
                            {"object_mass": 0.1}, gm.SupportPlane(normal=[0, 0, 1], offset=0))
    assert trial.params["object_mass"] == 0.1
    top_down = np.eye(4)
    top_down[:3, :3] = np.diag([1.0, -1.0, -1.0])  # approach -z, closing along x
    top_down[:3, 3] = [0, 0, 0.1 - 0.02 + gripper.tcp_offset]  # the TCP 2 cm below the box's top
    r = trial.run(top_down)
    assert r.outcome == "success", r.detail
    below = top_down.copy()
    below[2, 3] = 0.03  # the palm inside the box
    assert not trial.run(below).feasible
    assert trial.run(top_down).outcome == r.outcome and trial.run(top_down).slip == r.slip


def write_obj(mesh, _dir=[]):
    import tempfile
    if not _dir:
        _dir.append(tempfile.mkdtemp())
    path = pathlib.Path(_dir[0]) / "box.obj"
    with open(path, "w") as f:
        for v in mesh.vertices:
            f.write(f"v {v[0]} {v[1]} {v[2]}\n")
        for t in mesh.faces:
            f.write(f"f {t[0] + 1} {t[1] + 1} {t[2] + 1}\n")
    return path


@pytest.mark.skipif(not CAN.is_dir(), reason="../shared/data (the YCB tomato soup can) is absent")
def test_one_scene_record_and_determinism():
    cl = load_script()
    obj = next(o for o in cl.shared_objects(str(DATA)) if o[0] == "005_tomato_soup_can")
    gripper = gm.load_gripper("robotiq-2f85")
    params = cl.plan_params(fast=True, threads=2)
    a = cl.run_scene(obj, 0, 7, gripper, params, top=2)
    b = cl.run_scene(obj, 0, 7, gripper, cl.plan_params(fast=True, threads=1), top=2)
    assert without_timings(a) == without_timings(b)
    assert a["object"] == "005_tomato_soup_can" and a["scene"] == 0 and a["error"] == ""
    assert 0 <= a["yaw"] < 2 * math.pi and 30 <= a["camera_elevation_deg"] <= 75
    assert a["view_points"] > 1000 and a["map_cells"] > 0 and a["collision"] == "hulls"
    assert 0.1 < a["object_mass"] < 0.3  # 500 kg/m^3 x the can's ~0.37 l hull
    assert 1 <= len(a["grasps"]) <= 2
    for g in a["grasps"]:
        assert set(g) >= {"score", "clearance", "approach", "outcome", "success", "detail"}
        assert g["clearance"] > 0  # no grasp through the table
        assert g["outcome"] in ("success", "infeasible", "no_grasp", "dropped_lift", "dropped_hold",
                                "dropped_shake", "slipped", "table_collision")
    assert {"scan", "plan_wall", "total"} <= set(a["timings"])
    other = cl.run_scene(obj, 1, 7, gripper, params, top=1, trials=False)
    assert other["yaw"] != a["yaw"] and "outcome" not in other["grasps"][0]
    rows, holdable, top1, scenes = cl.summarize([a, other], {"005_tomato_soup_can": 3134})
    assert holdable == ["005_tomato_soup_can"] and scenes == 2
    assert cl.summarize([a, other], {"005_tomato_soup_can": 0})[1] == []
    assert rows["005_tomato_soup_can"]["tried"] == 1


def test_lowest_clearance_sees_a_gripper_below_the_plane():
    cl = load_script()
    gripper = gm.load_gripper("robotiq-2f85")
    corners = cl.open_gripper_corners(gripper)

    class Grasp:  # the two fields lowest_clearance reads
        def __init__(self, z):
            self.world_from_wrist = np.eye(4)
            self.world_from_wrist[:3, :3] = np.diag([1.0, -1.0, -1.0])  # approach -z
            self.world_from_wrist[2, 3] = z
            self.cell = type("Cell", (), {"finger_travel": [0.0, 0.0]})()

    tip = max(float(f.pad_center[2] + f.pad_height / 2) for f in gripper.fingers)
    n = np.array([0, 0, 1.0])
    assert cl.lowest_clearance(Grasp(0.3), gripper, corners, n, 0.0, 0.05) == pytest.approx(0.3 - tip, abs=1e-9)
    assert cl.lowest_clearance(Grasp(tip - 0.001), gripper, corners, n, 0.0, 0.05) < 0
