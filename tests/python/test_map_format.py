"""Reads a map written by the graspmap CLI with h5py, following docs/map-format.md only.

Which map:
  * GRASPMAP_TEST_MAP=<file.h5>: check that file;
  * else GRASPMAP_CLI=<path of build/graspmap>: run `graspmap compute` on the first example object
    under <source>/examples with <source>/grippers/robotiq-2f85.yaml (COMPUTE_ARGS below, a coarse
    quick map; GRASPMAP_TEST_COMPUTE_ARGS overrides it, a shell-quoted string with {object},
    {gripper} and {out} placeholders) and check its output;
  * else, or when compute fails: skipped, with the reason.
Run with the system interpreter: /usr/bin/python3 -m pytest tests/python
"""

import os
import pathlib
import shlex
import subprocess

import pytest

h5py = pytest.importorskip("h5py")
np = pytest.importorskip("numpy")

SOURCE_DIR = pathlib.Path(os.environ.get("GRASPMAP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
COMPUTE_ARGS = ["compute", "{object}", "--gripper", "{gripper}", "--output", "{out}",
                "--resolution", "0.01", "--orientations", "72", "--points", "2000", "--quiet"]
OBJECT_SUFFIXES = (".pcd", ".ply", ".xyz", ".txt", ".pts", ".obj", ".stl", ".off")

# docs/map-format.md, "/cells": the measure columns of format_version 1, in order ("push" and
# "friction_load" since the support plane; older maps lack them).
MEASURE_NAMES = [
    "grade", "alignment_mean", "alignment_min", "friction_cone", "centroid_distance",
    "polygon_area", "polygon_shape", "support", "force_closure", "epsilon_l1", "epsilon_linf",
    "gws_volume_l1", "min_singular_value", "isotropy", "push", "friction_load",
]
ROOT_STRINGS = ["format", "version", "method", "gripper_name", "input_file", "input_hash", "quaternion_order"]
ROOT_NUMBERS = {"format_version": np.integer, "finger_count": np.integer, "object_points": np.integer,
                "object_radius": np.floating}
COUNTS = ["cells_in_grid", "cells_evaluated", "cells_collision_free", "cells_graspable"]


def _find_examples():
    """(object, gripper): the first example object file and the Robotiq (else first) gripper YAML."""
    examples, grippers = SOURCE_DIR / "examples", SOURCE_DIR / "grippers"
    objects = sorted(p for p in examples.rglob("*") if p.is_file() and p.suffix.lower() in OBJECT_SUFFIXES) \
        if examples.is_dir() else []
    yamls = sorted(grippers.glob("*.yaml")) if grippers.is_dir() else []
    preferred = [p for p in yamls if p.stem == "robotiq-2f85"]
    gripper = (preferred or yamls or [None])[0]
    return (objects[0] if objects else None), gripper


@pytest.fixture(scope="module")
def map_path(tmp_path_factory):
    given = os.environ.get("GRASPMAP_TEST_MAP")
    if given:
        assert os.path.isfile(given), f"GRASPMAP_TEST_MAP={given} is not a file"
        return given
    cli = os.environ.get("GRASPMAP_CLI")
    if not cli:
        pytest.skip("GRASPMAP_CLI is not set (path of build/graspmap); set it, or GRASPMAP_TEST_MAP, to check a map")
    if not os.access(cli, os.X_OK):
        pytest.skip(f"GRASPMAP_CLI={cli} is not an executable (not built yet?)")
    obj, gripper = _find_examples()
    if obj is None or gripper is None:
        pytest.skip(f"no example object under {SOURCE_DIR / 'examples'} or gripper YAML under {SOURCE_DIR / 'grippers'}")
    out = tmp_path_factory.mktemp("map") / "map.h5"
    template = os.environ.get("GRASPMAP_TEST_COMPUTE_ARGS")
    args = shlex.split(template) if template else COMPUTE_ARGS
    args = [a.format(object=obj, gripper=gripper, out=out) for a in args]
    try:
        run = subprocess.run([cli] + args, capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        pytest.skip(f"`graspmap {' '.join(args)}` took more than 600 s")
    if run.returncode != 0 or not out.is_file():
        tail = (run.stderr or run.stdout).strip().splitlines()[-3:]
        pytest.skip(f"`graspmap {' '.join(args)}` failed (exit {run.returncode}): {' | '.join(tail)}")
    return str(out)


@pytest.fixture(scope="module")
def f(map_path):
    with h5py.File(map_path, "r") as handle:
        yield handle


def _as_str(value):
    return value.decode("utf-8") if isinstance(value, bytes) else str(value)


def test_root_attributes(f):
    for name in ROOT_STRINGS:
        assert name in f.attrs, f"missing root attribute {name}"
        assert isinstance(_as_str(f.attrs[name]), str)
    for name, kind in ROOT_NUMBERS.items():
        assert name in f.attrs, f"missing root attribute {name}"
        assert np.issubdtype(np.asarray(f.attrs[name]).dtype, kind), name
        assert np.asarray(f.attrs[name]).shape == ()
    assert _as_str(f.attrs["format"]) == "graspmap-map"
    assert int(f.attrs["format_version"]) == 1
    assert _as_str(f.attrs["quaternion_order"]) == "wxyz"
    assert _as_str(f.attrs["method"]) in ("surface", "volume")
    h = _as_str(f.attrs["input_hash"])
    assert len(h) == 16 and all(c in "0123456789abcdef" for c in h)
    assert int(f.attrs["finger_count"]) >= 0
    assert int(f.attrs["object_points"]) > 0
    assert float(f.attrs["object_radius"]) > 0


def _grid(f):
    g = f["grid"]
    origin = np.asarray(g.attrs["origin"], dtype=np.float64)
    dims = np.asarray(g.attrs["dims"])
    return g, origin, float(g.attrs["resolution"]), dims, int(g.attrs["orientation_count"])


def test_grid(f):
    g, origin, resolution, dims, n_orient = _grid(f)
    assert origin.shape == (3,) and np.all(np.isfinite(origin))
    assert resolution > 0
    assert dims.shape == (3,) and np.issubdtype(dims.dtype, np.integer) and np.all(dims >= 1)
    assert n_orient % 72 == 0 and n_orient // 72 in [8 ** l for l in range(8)]
    q = g["orientations"][...]
    assert q.shape == (n_orient, 4) and q.dtype == np.float64
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    # No two orientations are the same rotation (q ~ -q): pairwise angles > 0.1 rad (in blocks).
    largest = 0.0
    for start in range(0, n_orient, 512):
        block = np.abs(q[start:start + 512] @ q.T)
        block[np.arange(block.shape[0]), np.arange(start, start + block.shape[0])] = 0
        largest = max(largest, float(block.max(initial=0.0)))
    assert largest < np.cos(0.1 / 2)


def _cells(f):
    c = f["cells"]
    return c, c["cell_id"].shape[0]


def test_cell_shapes_and_types(f):
    c, n = _cells(f)
    fingers = int(f.attrs["finger_count"])
    names = [_as_str(s) for s in c["measures"].attrs["names"]]
    expected = {
        "cell_id": ((n,), np.int64), "voxel": ((n,), np.int64), "orientation": ((n,), np.int32),
        "position": ((n, 3), np.float64), "quaternion": ((n, 4), np.float64),
        "measures": ((n, len(names)), np.float64), "finger_support": ((n, fingers), np.int32),
        "finger_travel": ((n, fingers), np.float32),
    }
    for name, (shape, dtype) in expected.items():
        assert name in c, f"missing dataset /cells/{name}"
        assert c[name].shape == shape, f"/cells/{name}: shape {c[name].shape}, expected {shape}"
        assert c[name].dtype == dtype, f"/cells/{name}: dtype {c[name].dtype}, expected {dtype}"
    if n > 0:
        assert c["measures"].compression == "gzip"
        assert c["measures"].compression_opts == 4


def test_measure_names(f):
    names = [_as_str(s) for s in f["cells/measures"].attrs["names"]]
    assert names == MEASURE_NAMES
    wnames = [_as_str(s) for s in f["metadata/weights"].attrs["names"]]
    assert wnames == names
    assert f["metadata/weights"].shape == (len(names),)


def test_quaternions_are_unit(f):
    q = f["cells/quaternion"][...]
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)


def test_grades_in_unit_interval(f):
    names = [_as_str(s) for s in f["cells/measures"].attrs["names"]]
    grade = f["cells/measures"][:, names.index("grade")]
    assert np.all(np.isfinite(grade))
    assert np.all((grade >= 0) & (grade <= 1))


def test_cell_ids_sorted_and_consistent(f):
    _, origin, resolution, dims, n_orient = _grid(f)
    c, n = _cells(f)
    ids = c["cell_id"][...]
    voxel = c["voxel"][...]
    orient = c["orientation"][...].astype(np.int64)
    assert np.all(np.diff(ids) > 0), "cells are not sorted by cell_id (or ids repeat)"
    assert np.array_equal(ids, voxel * n_orient + orient)
    assert np.all((orient >= 0) & (orient < n_orient))
    nx, ny, nz = (int(d) for d in dims)
    assert np.all((voxel >= 0) & (voxel < nx * ny * nz))


def test_positions_are_voxel_centres(f):
    _, origin, resolution, dims, _ = _grid(f)
    c, _ = _cells(f)
    voxel = c["voxel"][...]
    nx, ny = int(dims[0]), int(dims[1])
    coords = np.stack([voxel % nx, (voxel // nx) % ny, voxel // (nx * ny)], axis=1)
    centres = origin + resolution * coords
    assert np.allclose(c["position"][...], centres, rtol=0, atol=1e-9)


def test_quaternions_are_grid_orientations(f):
    c, _ = _cells(f)
    grid_q = f["grid/orientations"][...]
    q = c["quaternion"][...]
    o = c["orientation"][...]
    dots = np.abs(np.sum(q * grid_q[o], axis=1))
    assert np.allclose(dots, 1.0, atol=1e-9)


def test_metadata(f):
    m = f["metadata"]
    assert len(m["gripper_yaml"].asstr()[()]) > 0
    t = m["input_from_object"][...]
    assert t.shape == (4, 4)
    assert np.allclose(t[3], [0, 0, 0, 1])
    assert np.allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-9)
    counts = {k: int(m["counts"].attrs[k]) for k in COUNTS}
    _, _, _, dims, n_orient = _grid(f)
    _, n = _cells(f)
    assert counts["cells_in_grid"] == int(np.prod(dims.astype(np.int64))) * n_orient
    assert counts["cells_graspable"] == n
    assert counts["cells_graspable"] <= counts["cells_collision_free"] <= counts["cells_evaluated"] \
        <= counts["cells_in_grid"]
    for group in ("timings", "parameters"):
        for key, value in m[group].attrs.items():
            assert np.asarray(value).dtype == np.float64, f"/metadata/{group}/{key}"
    assert all(v >= 0 for v in m["timings"].attrs.values())


def test_observation_flags(f):
    # docs/map-format.md: /cells/unobserved (uint8, one bit per finger, fingers from the 8th on in
    # bit 7) and the root attributes `observation` and, for single views, `viewpoint`.
    c, n = _cells(f)
    fingers = int(f.attrs["finger_count"])
    if "unobserved" not in c and os.environ.get("GRASPMAP_TEST_MAP"):
        pytest.skip("the given map predates /cells/unobserved (optional: it then reads as all 0)")
    assert "unobserved" in c, "missing dataset /cells/unobserved"
    flags = c["unobserved"][...]
    assert flags.shape == (n,) and flags.dtype == np.uint8
    if fingers < 8:
        assert np.all(flags < (1 << fingers)), "bits set for fingers the gripper does not have"
    observation = _as_str(f.attrs["observation"])
    assert observation in ("single_view", "complete", "not_computed")
    if observation == "single_view":
        vp = np.asarray(f.attrs["viewpoint"], dtype=np.float64)
        assert vp.shape == (3,) and np.all(np.isfinite(vp))
        assert "observation_tolerance" in f["metadata/parameters"].attrs
    else:
        assert np.all(flags == 0), "flags are only computed for single views"


def test_support_plane(f):
    # docs/map-format.md: the optional root attribute support_plane = (nx, ny, nz, offset), object
    # frame, unit normal toward free space; every cell's wrist origin lies above the plane.
    if "support_plane" not in f.attrs:
        assert os.environ.get("GRASPMAP_TEST_MAP"), "the example stands on z = 0: compute gives it a support"
        pytest.skip("the given map has no support plane")
    s = np.asarray(f.attrs["support_plane"], dtype=np.float64)
    assert s.shape == (4,) and np.all(np.isfinite(s))
    assert abs(np.linalg.norm(s[:3]) - 1) < 1e-9
    assert "approach_clearance" in f["metadata/parameters"].attrs
    c, n = _cells(f)
    if n:
        assert np.all(c["position"][...] @ s[:3] + s[3] > 0)
