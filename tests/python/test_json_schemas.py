"""Every subcommand's --json output, and its errors in --json mode, validate against the JSON
Schemas in docs/schemas/ (issue 15); one shape per concept (a grasp is the same object in compute,
info and best).

Needs GRASPMAP_CLI (set by CTest) and python3-jsonschema (scripts/setup.sh installs it).
Run with the system interpreter: GRASPMAP_CLI=build/graspmap /usr/bin/python3 -m pytest tests/python
"""

import json
import pathlib

import pytest

from cli_run import run

jsonschema = pytest.importorskip("jsonschema", reason="python3-jsonschema is not installed (scripts/setup.sh)")

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
SCHEMA_DIR = SOURCE_DIR / "docs" / "schemas"
OBJECT = SOURCE_DIR / "examples" / "005_tomato_soup_can.obj"
QUICK = ["--resolution", "0.01", "--orientations", "72", "--points", "2000", "-q"]


def schemas():
    return {p.name: json.loads(p.read_text()) for p in sorted(SCHEMA_DIR.glob("*.schema.json"))}


def validator(name):
    store = {s["$id"]: s for s in schemas().values()}
    schema = schemas()[name]
    resolver = jsonschema.RefResolver(base_uri=schema["$id"], referrer=schema, store=store)
    return jsonschema.Draft202012Validator(schema, resolver=resolver)


def check(name, document):
    errors = sorted(validator(name).iter_errors(document), key=lambda e: list(e.path))
    assert not errors, "\n".join(f"{name}: {list(e.path)}: {e.message}" for e in errors[:10])


def json_stdout(*args, timeout=300):
    done = run(*args, "--json", timeout=timeout)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    folder = tmp_path_factory.mktemp("schemas")
    summary = json_stdout("compute", OBJECT, "-o", folder / "map.h5", *QUICK)
    empty = json_stdout("compute", OBJECT, "-o", folder / "empty.h5", *QUICK, "--min-support", "1")
    return folder, summary, empty


def test_the_schemas_are_valid_json_schemas():
    found = schemas()
    assert {"grasp.schema.json", "map-summary.schema.json", "best.schema.json", "comparison.schema.json",
            "quality.schema.json", "scan.schema.json", "validation-summary.schema.json",
            "trials.schema.json", "error.schema.json", "design-summary.schema.json", "view.schema.json"} <= set(found)
    for name, schema in found.items():
        jsonschema.Draft202012Validator.check_schema(schema)
        assert schema["$id"].endswith("/" + name), name


def test_compute_and_info_print_one_map_summary(work):
    folder, summary, empty = work
    check("map-summary.schema.json", summary)
    check("map-summary.schema.json", empty)
    assert summary["counts"]["cells_graspable"] > 0 and len(summary["best"]) == 1
    assert empty["counts"]["cells_graspable"] == 0 and empty["best"] == []
    info = json_stdout("info", folder / "map.h5", "-k", 3)
    check("map-summary.schema.json", info)
    assert len(info["best"]) == 3
    # The same concept, the same shape: compute's best grasp is info's first, key for key.
    assert info["best"][0] == summary["best"][0]
    assert set(info) - {"reference"} == set(summary) - {"reference"}
    assert info["counts"] == summary["counts"] and info["grid"] == summary["grid"]


def test_best_prints_grasps(work):
    folder, summary, _ = work
    best = json_stdout("best", folder / "map.h5", "-k", 4)
    check("best.schema.json", best)
    assert len(best["best"]) == 4 and best["best"][0] == summary["best"][0]
    for grasp in best["best"]:
        check("grasp.schema.json", grasp)


def test_compare_prints_a_comparison_with_null_recalls_for_an_empty_reference(work):
    folder, _, _ = work
    same = json_stdout("compare", folder / "map.h5", folder / "map.h5")
    check("comparison.schema.json", same)
    assert same["recall"] == 1 and same["shared_identical"] is True
    against_empty = json_stdout("compare", folder / "map.h5", folder / "empty.h5")
    check("comparison.schema.json", against_empty)
    assert against_empty["recall"] is None


def test_quality_prints_its_report(tmp_path):
    contacts = tmp_path / "contacts.json"
    contacts.write_text(json.dumps({"contacts": [
        {"position": [0.03, 0, 0], "normal": [-1, 0, 0]}, {"position": [-0.03, 0, 0], "normal": [1, 0, 0]},
        {"position": [0, 0.03, 0], "normal": [0, -1, 0]}]}))
    report = json_stdout("quality", contacts)
    check("quality.schema.json", report)
    assert report["contact_count"] == 3


def test_scan_prints_the_views_written(tmp_path):
    out = json_stdout("scan", OBJECT, "-o", tmp_path / "view.pcd", "--views", 2, "--width", 64, "--height", 48,
                      "--fx", 60, "--fy", 60, "--cx", 31.5, "--cy", 23.5, "-q")
    check("scan.schema.json", out)
    assert [pathlib.Path(v["file"]).name for v in out["views"]] == ["view-000.pcd", "view-001.pcd"]
    assert all(pathlib.Path(v["file"]).is_file() for v in out["views"])


def test_validate_prints_its_summary(work):
    folder, _, _ = work
    summary = json_stdout("validate", folder / "map.h5", "--trials", 3, "--top-k", 2, "--top10-sample", 1,
                          "-o", folder / "validation", "-q", timeout=600)
    check("validation-summary.schema.json", summary)
    assert summary["trials"] == 6
    # summary.json is the same document; trials.json holds each trial with its grasp, the shape
    # of a grasp everywhere.
    assert json.loads((folder / "validation" / "summary.json").read_text()) == summary
    trials = json.loads((folder / "validation" / "trials.json").read_text())
    check("trials.schema.json", trials)
    assert len(trials["trials"]) == 6
    best = json_stdout("best", folder / "map.h5", "-k", 2)["best"]
    assert [t["grasp"] for t in trials["trials"] if t["source"] == "top_k"] == best


def test_view_prints_what_it_drew(work):
    folder, _, _ = work
    done = run("view", folder / "map.h5", "-o", folder / "view.html", "-n", 5, "--json")
    if done.returncode == 1 and "has no 3D viewer" in done.stderr:
        pytest.skip("this build has no viewer bundle: " + done.stderr.strip())
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    check("view.schema.json", out)
    assert out["grasps"] == 5 and out["points"] > 0
    assert (folder / "view.html").is_file()


ERRORS = [  # (arguments, exit status): each subcommand once with a usage error, once with a bad input
    (["compute", "--no-such-option", "x.pcd"], 2),
    (["compute", "missing.pcd", "-o", "{tmp}/m.h5"], 1),
    (["info"], 2),
    (["info", "missing.h5"], 1),
    (["best", "missing.h5", "-k", "-3"], 2),
    (["best", "missing.h5"], 1),
    (["compare", "missing.h5"], 2),
    (["compare", "missing.h5", "missing.h5"], 1),
    (["quality", "missing.json"], 1),
    (["scan", "missing.obj", "--distance", "-1"], 2),
    (["scan", "missing.obj", "-o", "{tmp}/v.pcd"], 1),
    (["validate", "missing.h5", "--trials", "x"], 2),
    (["validate", "missing.h5", "-o", "{tmp}/v"], 1),
    (["view", "missing.h5", "-n", "x"], 2),
    (["view", "missing.h5", "-o", "{tmp}/v.html"], 1),
    (["no-such-subcommand"], 2),
]


@pytest.mark.parametrize("args,status", ERRORS, ids=[" ".join(a) for a, _ in ERRORS])
def test_errors_in_json_mode_are_one_json_object_on_stderr(tmp_path, args, status):
    args = [a.format(tmp=tmp_path) for a in args]
    done = run(*args, "--json")
    assert done.returncode == status, done.stderr
    assert done.stdout == ""
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    error = json.loads(lines[0])
    check("error.schema.json", error)
    assert error["error"]["exit_code"] == status
    # The same message as without --json.
    plain = run(*args)
    assert plain.returncode == status
    assert error["error"]["message"] in plain.stderr


def test_the_schemas_reject_the_old_shapes(work):
    """Not vacuous: compute's old `best` object, a quaternion of three numbers, an unknown key."""
    _, summary, _ = work
    old = dict(summary, best=summary["best"][0])
    assert list(validator("map-summary.schema.json").iter_errors(old))
    grasp = json.loads(json.dumps(summary["best"][0]))
    grasp["object_frame"]["quaternion_wxyz"] = grasp["object_frame"]["quaternion_wxyz"][:3]
    assert list(validator("grasp.schema.json").iter_errors(grasp))
    assert list(validator("grasp.schema.json").iter_errors(dict(summary["best"][0], extra=1)))
    assert list(validator("error.schema.json").iter_errors({"error": {"kind": "usage", "message": "x",
                                                                      "exit_code": 1}}))


def test_design_prints_its_summary(tmp_path):
    """`design --json` (docs/design.md): one good object and one that fails mid-batch (it exists
    when the design is checked but holds no cloud), both shapes of an object entry."""
    (tmp_path / "broken.xyz").write_text("not a cloud\n")
    design = tmp_path / "study.yaml"
    design.write_text(f"grippers: [robotiq-2f85]\nobjects: [{OBJECT}, broken.xyz]\n"
                      "map: {resolution: 0.01, orientations: 72, points: 2000}\n")
    summary = json_stdout("design", design, "-o", tmp_path / "out", "-q")
    check("design-summary.schema.json", summary)
    assert summary["jobs"] == {"total": 2, "computed": 1, "reused": 0, "failed": 1}
    assert [o["status"] for o in summary["designs"][0]["objects"]] == ["computed", "failed"]
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == summary


def test_design_with_physics_matches_the_schema(tmp_path):
    """`design --json` with a physics: section: the settings, the per-object trials, the aggregates."""
    design = tmp_path / "study.yaml"
    design.write_text(f"grippers: [robotiq-2f85]\nobjects: [{{path: {OBJECT}, collision: convex-hull}}]\n"
                      "map: {resolution: 0.01, orientations: 72, points: 2000}\n"
                      "physics: {trials: 2, seed: 4}\n")
    summary = json_stdout("design", design, "-o", tmp_path / "out", "-q")
    check("design-summary.schema.json", summary)
    assert summary["physics"]["trials"] == 2 and summary["physics"]["friction"] == "map"
    entry = summary["designs"][0]["objects"][0]
    assert entry["physics"]["status"] == "computed"
    assert entry["physics"]["trials"] == min(2, entry["physics"]["top_cells"])
    assert (tmp_path / "out" / entry["physics"]["file"]).is_file()
    # Not vacuous: a physics entry without its counts is refused.
    broken = json.loads(json.dumps(summary))
    del broken["designs"][0]["objects"][0]["physics"]["trials"]
    assert list(validator("design-summary.schema.json").iter_errors(broken))
