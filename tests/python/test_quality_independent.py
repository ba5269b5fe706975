"""Cross-checks `graspmap quality` against an independent implementation of the wrench
conventions (wrench_reference.py: numpy + scipy.spatial.ConvexHull, full Minkowski sum for Linf).

The CLI part needs GRASPMAP_CLI (the path of the graspmap binary; CTest sets it) and is skipped
without it. The reference itself is checked against hand-worked values first.
"""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import wrench_reference as ref

MEASURES = ["epsilon_l1", "epsilon_linf", "gws_volume_l1", "min_singular_value", "isotropy"]


# ---------------------------------------------------------------- the reference, by hand


def test_reference_tangent_convention():
    t, b = ref.tangent_basis(np.array([0.0, 0.0, 1.0]))  # a = x: t = z x x = y, b = z x y = -x
    assert np.allclose(t, [0, 1, 0]) and np.allclose(b, [-1, 0, 0])
    t, b = ref.tangent_basis(np.array([1.0, 0.0, 0.0]))  # |n_x| >= 0.9: a = y, t = x x y = z
    assert np.allclose(t, [0, 0, 1]) and np.allclose(b, [0, -1, 0])


def test_reference_primitive_wrench_by_hand():
    # n = z, mu = 0.5, m = 4, p = (1,0,0), c = 0, rho = 2: f_0 = z + 0.5 t = (0, .5, 1)
    w = ref.primitive_wrenches([1, 0, 0], [0, 0, 1], 0.5, 4, [0, 0, 0], 2.0)
    assert np.allclose(w[0], [0, 0.5, 1, 0, -0.5, 0.25])  # (1,0,0) x (0,.5,1) = (0,-1,.5)
    assert np.allclose(w[1], [-0.5, 0, 1, 0, -0.5, 0])    # f_1 = z + .5 b = (-.5,0,1)


def test_reference_grasp_matrix_by_hand():
    # r = e_x, e_y, e_z: eigenvalues of G G^T are 3, 2 and (5 +- sqrt 13)/2 (twice each).
    out = ref.measures([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [[-1, 0, 0], [0, -1, 0], [0, 0, -1]],
                       center=[0, 0, 0], torque_scale=1.0, linf=False)
    lo, hi = math.sqrt((5 - math.sqrt(13)) / 2), math.sqrt((5 + math.sqrt(13)) / 2)
    assert out["min_singular_value"] == pytest.approx(lo, rel=1e-12)
    assert out["isotropy"] == pytest.approx(lo / hi, rel=1e-12)


def test_reference_two_point_contacts_have_no_closure():
    out = ref.measures([[1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], [1, 0, 0]], friction=1.0)
    assert out["force_closure"] is False and out["epsilon_l1"] == 0 and out["gws_volume_l1"] == 0


def test_reference_three_contacts_at_120_degrees():
    # Planar symmetric grasp, mu = 0.5, m = 8, c = 0, rho = 1. The weakest direction is a pure
    # torque about z: each contact's edges give torque (p x f)_z = -mu sin(theta_j) (t . x-y
    # rotation), so in the L1 space the support along tau_z is mu * max_j |sin| = 0.5 — a bound
    # on epsilon that the facet distance must respect.
    P = [[math.cos(a), math.sin(a), 0] for a in (0, 2 * math.pi / 3, 4 * math.pi / 3)]
    N = [[-x, -y, 0] for x, y, _ in P]
    out = ref.measures(P, N, center=[0, 0, 0], torque_scale=1.0)
    assert out["force_closure"] is True
    assert 0 < out["epsilon_l1"] <= 0.5
    assert out["epsilon_l1"] == pytest.approx(0.275925155686099, rel=1e-9)
    assert out["epsilon_linf"] >= out["epsilon_l1"]
    # G: sum of S_i = 0 and sum r r^T = 1.5 (I - zz^T): G G^T = diag(3,3,3,1.5,1.5,3).
    assert out["min_singular_value"] == pytest.approx(math.sqrt(1.5), rel=1e-12)
    assert out["isotropy"] == pytest.approx(math.sqrt(0.5), rel=1e-12)


# ---------------------------------------------------------------- the CLI vs the reference


def random_sets(count=30, seed=20240611):
    rng = np.random.default_rng(seed)
    sets = []
    for i in range(count):
        k = [2, 3, 3, 4, 4][i % 5]
        m = int(rng.integers(3, 9)) if k < 4 else int(rng.integers(3, 6))
        mu = float(rng.uniform(0.1, 1.0))
        pos = rng.normal(size=(k, 3)) * rng.uniform(0.02, 2.0)
        if i % 3 == 2:
            nrm = rng.normal(size=(k, 3))  # arbitrary directions
        else:  # roughly inward: toward the positions' centroid, perturbed
            nrm = (pos.mean(axis=0) - pos) + 0.3 * rng.normal(size=(k, 3)) * np.linalg.norm(pos, axis=1, keepdims=True).mean()
        doc = {"contacts": [{"position": p.tolist(), "normal": n.tolist()} for p, n in zip(pos, nrm)],
               "friction": mu, "cone_edges": m}
        if i % 4 == 1:
            doc["center"] = rng.normal(size=3).tolist()
        if i % 4 == 3:
            doc["torque_scale"] = float(rng.uniform(0.5, 3.0))
        sets.append(doc)
    return sets


def run_cli(cli, path):
    proc = subprocess.run([cli, "quality", str(path)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_cli_matches_reference(tmp_path):
    cli = os.environ.get("GRASPMAP_CLI")
    if not cli:
        pytest.skip("GRASPMAP_CLI is not set (path of the graspmap binary)")
    closures = 0
    for i, doc in enumerate(random_sets()):
        path = tmp_path / f"contacts_{i}.json"
        path.write_text(json.dumps(doc))
        got = run_cli(cli, path)
        want = ref.measures([c["position"] for c in doc["contacts"]],
                            [c["normal"] for c in doc["contacts"]],
                            friction=doc["friction"], cone_edges=doc["cone_edges"],
                            center=doc.get("center"), torque_scale=doc.get("torque_scale"))
        assert got["force_closure"] is want["force_closure"], f"set {i}"
        closures += want["force_closure"]
        for name in MEASURES:
            assert got[name] == pytest.approx(want[name], rel=1e-6, abs=1e-12), f"set {i}: {name}"
        params = got["parameters"]
        assert params["friction"] == pytest.approx(doc["friction"], rel=1e-15)
        assert params["cone_edges"] == doc["cone_edges"]
        if "torque_scale" in doc:
            assert params["torque_scale"] == pytest.approx(doc["torque_scale"], rel=1e-15)
    # The sets exercise both outcomes.
    assert 3 <= closures <= 27


def test_cli_rejects_bad_normal(tmp_path):
    cli = os.environ.get("GRASPMAP_CLI")
    if not cli:
        pytest.skip("GRASPMAP_CLI is not set (path of the graspmap binary)")
    path = tmp_path / "contacts.json"
    path.write_text(json.dumps({"contacts": [{"position": [0, 0, 0], "normal": [1, 0, 0]},
                                             {"position": [1, 0, 0], "normal": [0, 0, 0]}]}))
    proc = subprocess.run([cli, "quality", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0
    assert "contacts[1].normal" in proc.stderr
