"""docs/cli.md against the parser (issue 15): every option of every subcommand's --help is in the
subcommand's table with the same default, and every row of a table is an option; the defaults the
docs and help state are the ones the CLI uses; README and docs/map-format.md say what the CLI does.

The parser's own description comes from `graspmap --options-json` (GRASPMAP_CLI, set by CTest).
Run with the system interpreter: GRASPMAP_CLI=build/graspmap /usr/bin/python3 -m pytest tests/python
"""

import json
import math
import pathlib
import re

import pytest

from cli_run import run

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
CLI_MD = SOURCE_DIR / "docs" / "cli.md"


@pytest.fixture(scope="module")
def parser():
    done = run("--options-json")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


# ---- docs/cli.md tables ---------------------------------------------------------------------

def doc_tables(text):
    """{section name: [(names, default text, meaning), ...]} for every `## name` section's
    `| option | default | meaning |` table (sections without one are left out)."""
    tables, section, in_table = {}, None, False
    for line in text.splitlines():
        heading = re.match(r"^## (\S+)\s*$", line)
        if heading:
            section, in_table = heading.group(1), False
            continue
        if not line.startswith("|"):
            in_table = False
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[:3] == ["option", "default", "meaning"]:
            in_table = section is not None
            tables.setdefault(section, [])
            continue
        if in_table and not set(cells[0]) <= set("- "):
            tables[section].append((option_names(cells[0]), cells[1], cells[2]))
    return tables


def option_names(cell):
    """`--gripper, -g` -> {"--gripper", "-g"}; `--pick x,y,z` -> {"--pick"}; `INPUT` -> {"INPUT"}."""
    names = set()
    for part in cell.replace("`", "").split(", "):
        word = part.split()[0] if part.split() else ""
        if word.startswith("-") or re.fullmatch(r"[A-Z][A-Z_]*", word):
            names.add(word)
    return frozenset(names)


def default_token(text):
    """The value a table's default cell states: its first word without backticks and a trailing
    comment in parentheses ("1 (off)" -> "1", "`robotiq-2f85`" -> "robotiq-2f85")."""
    return text.replace("`", "").split()[0] if text.strip() else ""


def same_value(doc, given):
    try:
        return math.isclose(float(doc), float(given), rel_tol=1e-12, abs_tol=0)
    except ValueError:
        return doc == given


def is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def check_tables(parser, tables):
    """Every mismatch between the parser and the docs' tables, as lines."""
    problems = []
    for command, spec in parser.items():
        rows = tables.get(command)
        if rows is None:
            problems.append(f"{command}: no '## {command}' section with an option table in docs/cli.md")
            continue
        documented = {}
        for names, default, _ in rows:
            documented[names] = default
        for option in spec["options"]:
            names = frozenset(option["names"])
            label = ", ".join(option["names"])
            if names not in documented:
                problems.append(f"{command}: {label} is in --help but not in docs/cli.md")
                continue
            doc = default_token(documented.pop(names))
            if option["default"] is not None:
                if not same_value(doc, option["default"]):
                    problems.append(f"{command}: {label}: --help says {option['default']}, docs/cli.md says {doc}")
            elif option["flag"]:
                if doc != "off":
                    problems.append(f"{command}: flag {label}: docs/cli.md default should be 'off', is {doc}")
            elif is_number(doc):
                problems.append(f"{command}: {label}: docs/cli.md says {doc}, --help states no default")
        for names in documented:
            problems.append(f"{command}: docs/cli.md lists {', '.join(sorted(names))}, which --help does not have")
    for command in tables:
        if command not in parser:
            problems.append(f"docs/cli.md has an option table for '{command}', which is no subcommand")
    return problems


def test_docs_tables_match_the_parser(parser):
    problems = check_tables(parser, doc_tables(CLI_MD.read_text()))
    assert not problems, "\n".join(problems)


def test_the_check_catches_each_kind_of_mismatch(parser):
    """The mismatches of issue 15 (a default that differs, an option missing either way) are found."""
    text = CLI_MD.read_text()
    tables = doc_tables(text)
    assert not check_tables(parser, tables)
    wrong_k = text.replace("| `-k` | 5 |", "| `-k` | 10 |", 1)  # info -k: the docs said one number, help another
    assert wrong_k != text
    assert any("info: -k" in p for p in check_tables(parser, doc_tables(wrong_k)))
    missing = re.sub(r"\n\| `--json` \| off \| the views written.*", "", text)
    assert missing != text
    assert any("scan: --json is in --help but not" in p for p in check_tables(parser, doc_tables(missing)))
    extra = text.replace("| `--ascii` | off |", "| `--binary` | off | stale |\n| `--ascii` | off |", 1)
    assert any("--binary, which --help does not have" in p for p in check_tables(parser, doc_tables(extra)))
    flag = text.replace("| `--ascii` | off |", "| `--ascii` | on |", 1)
    assert any("flag --ascii" in p for p in check_tables(parser, doc_tables(flag)))


def test_every_subcommand_takes_json_and_quiet(parser):
    for command, spec in parser.items():
        names = {n for o in spec["options"] for n in o["names"]}
        assert {"--json", "--quiet", "-q"} <= names, command


def test_help_shows_no_raw_flag_syntax_and_names_every_input_format(parser):
    for command in parser:
        text = run(command, "--help").stdout
        assert "{false}" not in text and "{true}" not in text, command
    # The input formats: compute --help, docs/cli.md and the reader's error for an unknown one agree.
    help_formats = set(re.findall(r"\.[a-z]+", run("compute", "--help").stdout.split("Object cloud")[1].split("\n")[0]))
    row = next(m for names, _, m in doc_tables(CLI_MD.read_text())["compute"] if names == {"INPUT"})
    doc_formats = set(re.findall(r"\.[a-z]+", row))
    assert help_formats == doc_formats
    assert {".pcd", ".ply", ".xyz", ".txt", ".pts", ".obj", ".stl", ".off"} <= help_formats


def test_unknown_format_error_lists_the_documented_formats(tmp_path):
    bad = tmp_path / "object.abc"
    bad.write_text("1 2 3\n")
    done = run("compute", bad, "-o", tmp_path / "m.h5", "-q")
    assert done.returncode == 1
    row = next(m for names, _, m in doc_tables(CLI_MD.read_text())["compute"] if names == {"INPUT"})
    for ext in re.findall(r"\.[a-z]+", row):
        assert ext in done.stderr, (ext, done.stderr)


# ---- defaults in behaviour -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs") / "map.h5"
    done = run("compute", SOURCE_DIR / "examples" / "005_tomato_soup_can.obj", "-o", out, "--resolution", "0.01",
               "--orientations", "72", "--points", "2000", "-q", "--json")
    assert done.returncode == 0, done.stderr
    return out, json.loads(done.stdout)


def option_default(parser, command, name):
    return next(o["default"] for o in parser[command]["options"] if name in o["names"])


@pytest.mark.parametrize("command", ["info", "best"])
def test_k_default_is_what_the_command_prints(parser, small_map, command):
    path, summary = small_map
    k = int(option_default(parser, command, "-k"))
    assert summary["counts"]["cells_graspable"] > k, "the test map needs more cells than -k"
    out = json.loads(run(command, path, "--json").stdout)
    assert len(out["best"]) == k
    text = run(command, path).stdout
    assert len(re.findall(r"^#\d+ +grade", text, flags=re.M)) == k


def test_map_format_names_the_timing_keys_and_the_default_orientations(parser, small_map):
    _, summary = small_map
    text = (SOURCE_DIR / "docs" / "map-format.md").read_text()
    timing_row = next(line for line in text.splitlines() if line.startswith("| `timings` |"))
    assert set(re.findall(r"`([a-z_]+)`", timing_row)) - {"timings"} == set(summary["timings"])
    stated = re.findall(r"(\d+) = the default", text)
    assert stated == [option_default(parser, "compute", "--orientations")]


def test_readme_says_every_subcommand_takes_json(parser):
    readme = (SOURCE_DIR / "README.md").read_text()
    # No sentence may name a subset of the subcommands as the ones that take --json.
    for sentence in re.split(r"(?<=\.)\s", readme.replace("\n", " ")):
        if "take `--json`" in sentence or "takes `--json`" in sentence:
            named = {c for c in parser if f"`{c}`" in sentence}
            assert not named or named == set(parser), sentence
