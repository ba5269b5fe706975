"""Design studies from Python (python/bind_design.cpp, docs/design.md): load, run, cache, summary.

Run by ctest's python_checks (see test_bindings.py); skipped when the module is not importable.
A sphere and a box as text clouds, 1.2 cm voxels and 72 orientations keep it to seconds.
"""

import csv
import json
import math
import os

import pytest

np = pytest.importorskip("numpy")
if os.environ.get("GRASPMAP_PYTHON_MODULE") == "1":
    import graspmap as gm
else:
    gm = pytest.importorskip("graspmap")


def write_cloud(path, points, normals):
    with open(path, "w") as f:
        for p, n in zip(points, normals):
            f.write(" ".join(repr(float(v)) for v in (*p, *n)) + "\n")


def sphere(radius, n):
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(1 - z * z)
    phi = math.pi * (3 - math.sqrt(5)) * np.arange(n)
    d = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    return radius * d, d


def box(size, step):
    pts, nrm = [], []
    h = np.asarray(size) / 2
    for axis in range(3):
        a, b = (axis + 1) % 3, (axis + 2) % 3
        for side in (-1, 1):
            for u in np.arange(-h[a], h[a] + 1e-9, step):
                for v in np.arange(-h[b], h[b] + 1e-9, step):
                    p = np.zeros(3)
                    p[axis], p[a], p[b] = side * h[axis], u, v
                    n = np.zeros(3)
                    n[axis] = side
                    pts.append(p)
                    nrm.append(n)
    return np.array(pts), np.array(nrm)


@pytest.fixture
def study_file(tmp_path):
    write_cloud(tmp_path / "ball.xyz", *sphere(0.03, 1500))
    write_cloud(tmp_path / "brick.xyz", *box((0.05, 0.04, 0.06), 0.004))
    (tmp_path / "study.yaml").write_text(
        "grippers: [franka-hand]\n"
        "base: robotiq-2f85\n"
        "sweep: {finger_length: [0.05, 0.07]}\n"
        "objects:\n  - {path: ball.xyz, support: none}\n  - brick.xyz\n"
        "map: {resolution: 0.012, orientations: 72}\n"
        "metrics: {grade: 0.3, k: 3}\n"
    )
    return tmp_path / "study.yaml"


def test_load_run_cache_and_summary(study_file, tmp_path):
    study = gm.load_design(str(study_file))
    assert [d.name for d in study.designs] == [
        "franka-hand",
        "robotiq-2f85 finger_length=0.05",
        "robotiq-2f85 finger_length=0.07",
    ]
    assert study.designs[2].swept == {"finger_length": 0.07}
    assert [o.name for o in study.objects] == ["ball.xyz", "brick.xyz"]
    assert study.map.resolution == 0.012
    jobs = study.jobs()
    assert len(jobs) == 6 and len({j.key for j in jobs}) == 6

    stages = []
    out = tmp_path / "out"
    run = gm.run_design(study, str(out), progress=lambda s, d, t: stages.append((s, d, t)) or True)
    assert (run.computed, run.reused, run.failed) == (6, 0, 0)
    assert stages[0] == ("design maps", 0, 6) and stages[-1] == ("design maps", 6, 6)
    for r in run.jobs:
        assert r.status == "computed"
        assert (out / r.job.map_file).is_file()
        assert 0 <= r.metrics.approach_coverage <= 1
        # The metrics of the map file are the run's.
        m = gm.map_metrics(gm.read_map(str(out / r.job.map_file)), study.metrics)
        assert m.good_cells == r.metrics.good_cells
        assert m.cells_graspable == r.metrics.cells_graspable

    again = gm.run_design(study, str(out))
    assert (again.computed, again.reused) == (0, 6)

    gm.write_design_summary(study, again, str(out))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["format"] == "graspmap-design-summary"
    assert summary["jobs"]["reused"] == 6
    assert [d["name"] for d in summary["designs"]] == [d.name for d in study.designs]
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 3 * 3
    design_rows = [r for r in rows if r["scope"] == "design"]
    assert [r["objects"] for r in design_rows] == ["2", "2", "2"]
    aggregates = gm.design_aggregates(study, again)
    for d, r, a in zip(summary["designs"], design_rows, aggregates):
        assert float(r["object_coverage"]) == d["aggregate"]["object_coverage"] == a.object_coverage
        assert a.objects == 2 and a.objects_failed == 0


def test_errors_name_the_field(study_file, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("base: robotiq-2f85\nsweep: {max_aperture: [0.08, 5]}\nobjects: [brick.xyz]\n")
    with pytest.raises(gm.Error, match=r"bad\.yaml: field 'sweep\.max_aperture\[1\]': 5 makes an invalid gripper"):
        gm.load_design(str(bad))
    with pytest.raises(gm.Error, match="no such file"):
        gm.parse_design("grippers: [franka-hand]\nobjects: [nothing.ply]\n", "x.yaml", str(tmp_path))


def test_physics_success_cached_and_in_the_summary(tmp_path):
    write_cloud(tmp_path / "brick.xyz", *box((0.05, 0.04, 0.06), 0.004))
    # 30 mm cannot open around the 40 mm side; 85 mm holds the brick.
    lines = ["base: robotiq-2f85", "sweep: {max_aperture: [0.03, 0.085]}", "objects: [brick.xyz]",
             "map: {resolution: 0.012, orientations: 72}", "physics: {trials: 3, seed: 5}"]
    (tmp_path / "study.yaml").write_text("\n".join(lines) + "\n")
    study = gm.load_design(str(tmp_path / "study.yaml"))
    assert (study.physics.trials, study.physics.seed, study.physics.table) == (3, 5, True)
    assert study.objects[0].collision == "pieces"
    out = tmp_path / "out"
    run = gm.run_design(study, str(out))
    assert all(r.physics is None for r in run.jobs)
    stages = []
    run = gm.run_design_physics(study, str(out), run, progress=lambda s, d, t: stages.append((s, d, t)) or True)
    assert stages[-1] == ("physics trials", 6, 6)
    small, big = (r.physics for r in run.jobs)
    assert small.trials == 0 and math.isnan(small.success_rate)  # 30 mm: no cell around the brick
    assert big.trials == 3 and not big.reused and big.success_rate == big.successes / 3
    assert (out / big.file).is_file()
    cached = json.loads((out / big.file).read_text())
    assert cached["successes"] == big.successes and len(cached["trials_list"]) == 3
    again = gm.run_design_physics(study, str(out), gm.run_design(study, str(out)))
    assert [r.physics.reused for r in again.jobs] == [True, True]
    a = gm.design_aggregates(study, again)
    assert a[0].physics_success == 0 and math.isnan(a[0].physics_success_tried)
    assert a[1].physics_success == big.success_rate and a[1].physics_trials == 3
    gm.write_design_summary(study, again, str(out))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["physics"]["trials"] == 3
    assert summary["designs"][1]["objects"][0]["physics"]["status"] == "reused"
    assert summary["designs"][1]["aggregate"]["physics_success"] == big.success_rate


def test_report_and_map_view_pages(study_file, tmp_path):
    """write_design_report (report.html from summary.json) and write_map_view from Python."""
    study = gm.load_design(str(study_file))
    out = tmp_path / "out"
    run = gm.run_design(study, str(out))
    gm.write_design_summary(study, run, str(out))
    gm.write_design_report(str(out), top=5)
    page = (out / "report.html").read_text()
    for design in ("franka-hand", "robotiq-2f85 finger_length=0.07"):
        assert design in page
    assert 'data-metric="approach_coverage"' in page and "pareto" in page
    summary = json.loads((out / "summary.json").read_text())
    map_file = out / summary["designs"][0]["objects"][1]["map"]
    if not gm.viewer_available():
        assert 'id="graspmap-no-viewer"' in page
        with pytest.raises(gm.Error, match="no 3D viewer"):
            gm.write_map_view(str(map_file), str(tmp_path / "view.html"))
        return
    drawn = gm.write_map_view(str(map_file), str(tmp_path / "view.html"), top=4)
    assert drawn["grasps"] == 4 and drawn["points"] > 0
    assert drawn["cloud"].endswith("brick.xyz")
    view = (tmp_path / "view.html").read_text()
    assert 'id="graspmap-view-data"' in view
    with pytest.raises(gm.Error, match="none.xyz"):
        gm.write_map_view(str(map_file), str(tmp_path / "v.html"), cloud=str(tmp_path / "none.xyz"))
