"""scripts/study.py's helpers (statistics, and the section splice of `--update`): its own
self-test, and a splice that keeps the untouched parts byte for byte."""

import importlib.util
import pathlib
import subprocess
import sys

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
STUDY = SOURCE_DIR / "scripts" / "study.py"


def load_study():
    spec = importlib.util.spec_from_file_location("study", STUDY)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_self_test_passes():
    done = subprocess.run([sys.executable, str(STUDY), "--self-test"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "self-test: ok" in done.stdout


def test_update_replaces_only_the_named_section():
    study = load_study()
    old = (SOURCE_DIR / "docs" / "results.md").read_text(encoding="utf-8")
    title = "3. Partial views"
    assert f"## {title}\n" in old
    new = study.splice_sections(old, {title: f"## {title}\n\nreplaced"}, "> **Note.** Part 3 regenerated", "> NOTE")
    assert "\nreplaced\n" in new and "> NOTE" in new
    # every other section is kept as it was
    def sections(text):
        parts = text.split("\n## ")
        return {p.split("\n", 1)[0]: p for p in parts[1:]}
    before, after = sections(old), sections(new)
    assert list(before) == list(after)
    for name in before:
        if name != title:
            assert before[name].rstrip() == after[name].rstrip(), name
    # splicing again replaces the note instead of adding a second one
    again = study.splice_sections(new, {title: f"## {title}\n\nreplaced"}, "> NOTE", "> NOTE")
    assert again.count("> NOTE") == 1


def test_part1_figure_leaves_out_objects_without_cells(tmp_path):
    # An object whose volume scan keeps no cell has no recall (None): its bar is left out, the
    # figure is still written.
    study = load_study()
    args = type("Args", (), {"build_dir": "build", "data": "data", "work": str(tmp_path), "verbose": False,
                             "figures": str(tmp_path)})()
    s = study.Study(args)
    objects = [{"object": "002_master_chef_can", "time_ratio": 0.07, "weighted_recall": None},
               {"object": "005_tomato_soup_can", "time_ratio": 0.12, "weighted_recall": 1.0}]
    s.figure_part1([{"resolution": 0.005, "objects": objects}, {"resolution": 0.01, "objects": objects}])
    png = tmp_path / "surface_vs_volume.png"
    assert png.read_bytes().startswith(b"\x89PNG")
