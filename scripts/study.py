#!/usr/bin/python3
"""The study (issue 4, part 3): one command regenerates docs/results.md and docs/results/*.png.

    scripts/study.py                    # from anywhere; needs ../shared/data next to the repo

It builds the Release tree if needed (cmake + ninja, build/ by default), drives the CLI
(build/graspmap) and the study programs (build/bench/...), keeps their JSON under out/study/,
and writes the markdown and the plots atomically. Every number in the markdown is printed next
to the command that produced it. Options: --help. About 10-13 minutes on the 2-core
development machine.

Parts: 1 surface vs volume scan, 2 how cost grows, 3 partial views, 4 measure validity,
5 real captures, m micro-benchmarks.
"""
import argparse
import datetime
import json
import math
import os
import platform
import re
import shlex
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The core issue's targets for the surface scan (docs/benchmarks.md).
RATIO_MUST, RATIO_AIM = 0.10, 0.02
RECALL_MUST, RECALL_AIM = 0.95, 0.99
PAD_HALF_SIDE_2F85 = 0.011  # half the 22 mm pad width, grippers/robotiq-2f85.yaml (caps the sample spacing)
LIBRARY_NORMAL_CONE = 75.0  # SurfaceScanParams::normal_cone (degrees), include/graspmap/map_builder.hpp

PARTIAL_OBJECTS = ["005_tomato_soup_can", "003_cracker_box", "006_mustard_bottle", "011_banana"]
PARTIAL_DOWNSAMPLE = 0.0025  # m: the views are thinned to about the full model's point spacing
GEOMETRIC = ["alignment_mean", "alignment_min", "friction_cone", "centroid_distance", "polygon_area",
             "polygon_shape", "support", "grade"]


class StudyError(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# statistics


def ranks(x):
    """Ranks 1..n with ties given their average rank (as Spearman's rho needs)."""
    x = np.asarray(x, dtype=float)
    order = np.argsort(x, kind="mergesort")
    r = np.empty(len(x))
    sx = x[order]
    i = 0
    while i < len(x):
        j = i
        while j + 1 < len(x) and sx[j + 1] == sx[i]:
            j += 1
        r[order[i:j + 1]] = 0.5 * (i + j) + 1
        i = j + 1
    return r


def spearman(a, b):
    """Spearman's rank correlation (Pearson on average ranks); NaN when either side is constant."""
    if len(a) < 3:
        return float("nan")
    ra, rb = ranks(a), ranks(b)
    ra -= ra.mean()
    rb -= rb.mean()
    den = math.sqrt(float((ra * ra).sum() * (rb * rb).sum()))
    return float((ra * rb).sum() / den) if den > 0 else float("nan")


def loglog_fit(x, y):
    """Least-squares slope and intercept of log y against log x: y ~ exp(b) x^a. Returns (a, b)."""
    a, b = np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)
    return float(a), float(b)


def median(v):
    v = sorted(v)
    return v[len(v) // 2] if v else float("nan")


def self_test():
    """Checks the statistics helpers against hand-computed values; exit 0 when they hold."""
    assert ranks([10, 20, 20, 5]).tolist() == [2, 3.5, 3.5, 1]
    assert abs(spearman([1, 2, 3, 4], [10, 20, 30, 40]) - 1) < 1e-12
    assert abs(spearman([1, 2, 3, 4], [4, 3, 2, 1]) + 1) < 1e-12
    # rho = 1 - 6 sum d^2 / (n (n^2 - 1)) without ties: d = (0, 1, -1, 0, 0) -> 1 - 12/120 = 0.9
    assert abs(spearman([1, 2, 3, 4, 5], [1, 3, 2, 4, 5]) - 0.9) < 1e-12
    assert math.isnan(spearman([1, 1, 1], [1, 2, 3]))
    a, b = loglog_fit([1, 10, 100], [3, 300, 30000])
    assert abs(a - 2) < 1e-9 and abs(math.exp(b) - 3) < 1e-9
    assert median([3, 1, 2]) == 2 and median([4, 1, 3, 2]) == 3
    old = "# T\n\nintro\n\n> **Note.** Part 3 regenerated before\n\n## A\n\na\n\n## B\n\nb\n\n## Build\n\nx\n"
    new = splice_sections(old, {"B": "## B\n\nb2", "C": "## C\n\nc"}, "> **Note.** Part 3 regenerated", "NOTE")
    assert new == "# T\n\nintro\n\nNOTE\n\n## A\n\na\n\n## B\n\nb2\n\n## C\n\nc\n\n## Build\n\nx\n", new
    print("study.py self-test: ok")


# ----------------------------------------------------------------------------------------------
# running commands


class Runner:
    """Runs commands from the repository root, records each command line (as shown in the
    markdown) under its part, and fails loudly with the command's stderr."""

    def __init__(self, verbose):
        self.commands = {}
        self.verbose = verbose

    def run(self, part, argv, record=True):
        argv = [str(a) for a in argv]
        text = " ".join(shlex.quote(a) for a in argv)
        if record:
            self.commands.setdefault(part, []).append(text)
        if self.verbose:
            print(f"[{part}] {text}", file=sys.stderr, flush=True)
        t0 = time.monotonic()
        p = subprocess.run(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wall = time.monotonic() - t0
        if p.returncode != 0:
            raise StudyError(f"{text}: exit status {p.returncode}\n{p.stderr.strip()[-3000:]}")
        return p.stdout, wall

    def run_json(self, part, argv):
        out, wall = self.run(part, argv)
        return json.loads(out), wall


def write_atomic(path, data):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp-", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data if isinstance(data, bytes) else data.encode())
            f.flush()
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; an ordinary file is what readers expect
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_figure(fig, path):
    """Saves a matplotlib figure as PNG atomically."""
    import io
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    write_atomic(path, buf.getvalue())
    import matplotlib.pyplot as plt
    plt.close(fig)


def read_pcd_binary(path):
    """Points and normals (n x 6 float32) of a `DATA binary` PCD with float fields x y z
    normal_x normal_y normal_z (what `graspmap scan` writes); rows with a NaN coordinate dropped."""
    raw = open(path, "rb").read()
    header, pos = {}, 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode().strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, *vals = line.split()
        header[key] = vals
        if key == "DATA":
            break
    fields = header["FIELDS"]
    if header["DATA"] != ["binary"] or any(t != "F" for t in header["TYPE"]) or any(z != "4" for z in header["SIZE"]):
        raise StudyError(f"{path}: expected a binary float32 PCD")
    want = ["x", "y", "z", "normal_x", "normal_y", "normal_z"]
    if any(w not in fields for w in want):
        raise StudyError(f"{path}: expected fields {' '.join(want)}, got {' '.join(fields)}")
    n = int(header["WIDTH"][0]) * int(header.get("HEIGHT", ["1"])[0])
    a = np.frombuffer(raw, dtype="<f4", count=n * len(fields), offset=pos).reshape(n, len(fields))
    a = a[:, [fields.index(w) for w in want]]
    return a[np.isfinite(a[:, :3]).all(axis=1)]


def merge_pcds(inputs, output):
    """Concatenates the views' finite points with their normals (each facing its own sensor) into
    one unorganised binary PCD. It has no VIEWPOINT: a cloud from several viewpoints has no single
    one, so `graspmap compute` reads it as a complete cloud and computes no unobserved flags."""
    a = np.concatenate([read_pcd_binary(os.path.join(ROOT, f)) for f in inputs]).astype("<f4")
    head = ("# .PCD v0.7 - merged by scripts/study.py from " + " ".join(os.path.basename(f) for f in inputs) + "\n"
            "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
            f"COUNT 1 1 1 1 1 1\nWIDTH {len(a)}\nHEIGHT 1\nPOINTS {len(a)}\nDATA binary\n")
    write_atomic(os.path.join(ROOT, output), head.encode() + a.tobytes())


def ycb_meshes(data):
    """One mesh per YCB object (folders whose name starts with a digit): *_visual.obj, else
    *_converted.ply - the same choice as bench/bench_util.hpp."""
    objects = os.path.join(data, "objects")
    out = {}
    for d in sorted(os.listdir(objects)):
        full = os.path.join(objects, d)
        if not (os.path.isdir(full) and d[0].isdigit()):
            continue
        files = sorted(os.listdir(full))
        visual = [f for f in files if f.endswith("_visual.obj")]
        converted = [f for f in files if f.endswith("_converted.ply")]
        pick = visual or converted
        if pick:
            out[d] = os.path.join(data, "objects", d, pick[0])
    return out


# ----------------------------------------------------------------------------------------------
# markdown helpers


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def commands_block(commands, summary="commands"):
    if not commands:
        return ""
    runs = []  # consecutive repeats of one command shown once, with their count
    for c in commands:
        if runs and runs[-1][0] == c:
            runs[-1][1] += 1
        else:
            runs.append([c, 1])
    commands = [c if n == 1 else f"{c}   # x{n}" for c, n in runs]
    if len(commands) <= 4:
        return "```sh\n" + "\n".join(commands) + "\n```\n"
    return (f"<details><summary>{summary} ({len(commands)}, in the order run)</summary>\n\n```sh\n" +
            "\n".join(commands) + "\n```\n\n</details>\n")


def f3(x):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.3f}"


def f4(x):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.4f}"


def fs(x):
    """Seconds with 3 significant digits."""
    return f"{x:.3g}"


# ----------------------------------------------------------------------------------------------
# the parts


class Study:
    def __init__(self, args):
        self.a = args
        self.build = args.build_dir
        self.data = args.data
        self.out = args.work
        self.r = Runner(args.verbose)
        self.results = {}
        self.sections = {}
        self.figures = args.figures
        self.cli = f"{self.build}/graspmap"
        self.bench = f"{self.build}/bench"
        self.compute_extra = []
        self.notes = []
        self.part_seconds = {}

    # -- setup ---------------------------------------------------------------------------------

    def do_build(self):
        cache = os.path.join(ROOT, self.build, "CMakeCache.txt")
        configure = ["cmake", "-S", ".", "-B", self.build, "-DCMAKE_BUILD_TYPE=Release",
                     "-DGRASPMAP_BUILD_BENCH=ON"]
        if not os.path.exists(cache):
            configure[5:5] = ["-G", "Ninja"]
        self.r.run("build", configure)
        self.r.run("build", ["cmake", "--build", self.build, "-j2", "--target", "graspmap",
                             "surface_vs_volume", "eval_cost", "partial_views", "measure_validity",
                             "captures", "micro_bench"])
        for exe in [self.cli] + [f"{self.bench}/{p}" for p in
                                 ("surface_vs_volume", "eval_cost", "partial_views", "measure_validity",
                                  "captures", "micro_bench")]:
            if not os.access(os.path.join(ROOT, exe), os.X_OK):
                raise StudyError(f"{exe}: not built (is Google Benchmark installed? libbenchmark-dev)")

    def check_cli(self):
        """The CLI's compute defaults the study depends on."""
        help_text, _ = self.r.run("setup", [self.cli, "compute", "--help"], record=False)
        m = re.search(r"--normal-cone\s[^\n]*?=([0-9.]+)", help_text)  # CLI11: "FLOAT:... in [0 - 90]=50"
        cone = float(m.group(1)) if m else None
        self.cli_normal_cone = cone
        if cone is not None and abs(cone - LIBRARY_NORMAL_CONE) > 1e-9:
            self.compute_extra = ["--normal-cone", f"{LIBRARY_NORMAL_CONE:g}"]
            self.notes.append(
                f"`graspmap compute` defaults to `--normal-cone {cone:g}` while the library "
                f"(`SurfaceScanParams`, and so `bench/surface_vs_volume`) defaults to "
                f"{LIBRARY_NORMAL_CONE:g}°; every `compute` below passes `--normal-cone "
                f"{LIBRARY_NORMAL_CONE:g}` so that all parts use the surface scan of part 1.")
        self.has_reference = "--reference" in help_text
        self.compute_help = help_text

    def mkdir(self, *parts):
        path = os.path.join(self.out, *parts)
        os.makedirs(os.path.join(ROOT, path), exist_ok=True)
        return path

    def compute(self, part, inp, out, *extra):
        """graspmap compute ... --json; returns (summary JSON, process wall seconds)."""
        return self.r.run_json(part, [self.cli, "compute", inp, *self.compute_extra, *extra, "-q", "--json",
                                      "-o", out])

    # -- part 1 --------------------------------------------------------------------------------

    def part1(self):
        d = self.mkdir("p1")
        runs = []
        plan = [(0.005, 1, 3), (0.01, 1, 3)]
        for res, vrep, srep in plan:
            out = f"{d}/surface_vs_volume-{res * 1000:g}mm.json"
            argv = [f"{self.bench}/surface_vs_volume", "--data", self.data, "--resolution", res,
                    "--volume-repeat", vrep, "--surface-repeat", srep, "--json", out]
            if self.a.quick:
                argv += ["--only", "005"]
            self.r.run("1", argv)
            runs.append(json.load(open(os.path.join(ROOT, out))))
        self.results["1"] = runs
        md = []
        for run in runs:
            res_mm = run["resolution"] * 1000
            rows = []
            for o in run["objects"]:
                v, s = o["volume"], o["surface"]
                rows.append([
                    o["object"], fs(v["wall_median_s"]), fs(s["wall_median_s"]), f4(o["time_ratio"]),
                    f4(o["cpu_ratio"]), v["cells_evaluated"], s["cells_evaluated"], f4(o["cells_ratio"]),
                    f"{1e6 * v['wall_median_s'] / v['cells_evaluated']:.2f}",
                    f"{1e6 * s['evaluation_s'] / s['cells_evaluated']:.1f}",
                    f"{s['candidates_s']:.2f}",
                    v["cells_graspable"], f4(o["recall"]), f4(o["weighted_recall"]), f4(o["top10_recall"]),
                    "yes" if o["shared_identical"] else f"**NO** ({o['shared_different']})",
                    f"{o['surface_evals_per_s_per_core']:.0f}"])
            md.append(f"### {res_mm:g} mm voxels, {run['orientations']} orientations\n")
            md.append(f"{run['gripper']}, {run['points']} points per object, {run['threads']} threads, "
                      f"normal cone {run['normal_cone_deg']:g}°; volume time: {run['volume_repeat']} run, "
                      f"surface time: median of {run['surface_repeat']} runs, alternated with the volume "
                      "run. *µs/cell* = wall time per evaluated cell (volume: whole scan; surface: "
                      "evaluation stage only); *cand. s* = the surface scan's candidate generation.\n")
            md.append(table(["object", "volume s", "surface s", "time ratio", "CPU ratio", "volume cells",
                             "surface cells", "cells ratio", "vol. µs/cell", "surf. µs/cell", "cand. s",
                             "graspable (vol)", "recall", "weighted recall", "top-10% recall", "identical",
                             "surface evals/s/core"], rows))
            md.append("")
        md.append(self.part1_verdict(runs))
        self.figure_part1(runs)
        md.append("![time ratio and grade-weighted recall per object](results/surface_vs_volume.png)\n")
        self.sections["1"] = "\n".join(md)

    def part1_verdict(self, runs):
        lines = []
        for run in runs:
            res_mm = run["resolution"] * 1000
            objs = run["objects"]
            if not objs:
                continue
            worst_ratio = max(objs, key=lambda o: o["time_ratio"])
            # A map with no graspable cells has a vacuous recall of 1: leave it out of the recalls.
            empty = [o["object"] for o in objs if o["volume"]["cells_graspable"] == 0]
            with_cells = [o for o in objs if o["volume"]["cells_graspable"] > 0] or objs
            worst_rec = min(with_cells, key=lambda o: o["weighted_recall"])
            over = [o for o in objs if o["time_ratio"] > RATIO_MUST]
            under = [o for o in with_cells if o["weighted_recall"] < RECALL_MUST]
            aim_r = sum(o["time_ratio"] <= RATIO_AIM for o in objs)
            aim_w = sum(o["weighted_recall"] >= RECALL_AIM for o in with_cells)
            ident = all(o["shared_identical"] for o in objs)
            s = (f"* **{res_mm:g} mm**: worst time ratio {worst_ratio['time_ratio']:.4f} "
                 f"({worst_ratio['object']}); worst grade-weighted recall "
                 f"{worst_rec['weighted_recall']:.4f} ({worst_rec['object']}); top-10 % recall ≥ "
                 f"{min(o['top10_recall'] for o in with_cells):.4f}; shared cells identical: "
                 f"{'yes, on every object' if ident else 'NO'}. ")
            if empty:
                s += (f"No graspable cells in either scan (the recalls are over the other objects): "
                      f"{', '.join(empty)}. ")
            if over:
                s += (f"Time ratio above the {RATIO_MUST} bound on {len(over)} of {len(objs)} objects: "
                      + ", ".join(f"{o['object']} {o['time_ratio']:.4f} (CPU {o['cpu_ratio']:.4f})" for o in over)
                      + ". ")
            else:
                s += f"Time ratio ≤ {RATIO_MUST} on every object. "
            if under:
                s += (f"Grade-weighted recall below {RECALL_MUST} on {len(under)}: "
                      + ", ".join(f"{o['object']} {o['weighted_recall']:.4f}" for o in under) + ". ")
            else:
                s += f"Grade-weighted recall ≥ {RECALL_MUST} on every object. "
            s += (f"Aims: ratio ≤ {RATIO_AIM} on {aim_r} of {len(objs)}, weighted recall ≥ {RECALL_AIM} "
                  f"on {aim_w} of {len(with_cells)}.")
            lines.append(s)
        # Why the time ratio is far above the cells ratio: per-cell costs differ.
        run = runs[0]
        if run["objects"]:
            vol_us = median([1e6 * o["volume"]["wall_median_s"] / o["volume"]["cells_evaluated"] for o in run["objects"]])
            sur_us = median([1e6 * o["surface"]["evaluation_s"] / o["surface"]["cells_evaluated"] for o in run["objects"]])
            cells = median([o["cells_ratio"] for o in run["objects"]])
            cand = median([o["surface"]["candidates_s"] / o["surface"]["wall_median_s"] for o in run["objects"]])
            lines.append(
                f"\nWhy the time ratio is not the cells ratio ({cells:.4f}, median at "
                f"{run['resolution'] * 1000:g} mm): both scans share one evaluator, but an average volume cell "
                f"costs {vol_us:.2f} µs (most are empty space or collide at their first point and exit "
                f"early) while an average surface cell costs {sur_us:.1f} µs of evaluation (nearly all are "
                f"contact-rich grasps), and candidate generation is {100 * cand:.0f} % of the surface "
                "scan's wall time (median). Against a baseline that pays the same per cell, as a "
                "physics-simulated map does, the ratio would be the cells ratio.")
            if len(runs) > 1 and runs[1]["objects"]:
                r2 = runs[1]
                r2_cells = [o for o in r2["objects"] if o["volume"]["cells_graspable"] > 0] or r2["objects"]
                worst = min(r2_cells, key=lambda o: o["weighted_recall"])
                r1_cells = [o for o in run["objects"] if o["volume"]["cells_graspable"] > 0] or run["objects"]
                worst_r1 = min(r1_cells, key=lambda o: o["weighted_recall"])
                lines.append(
                    f"At {r2['resolution'] * 1000:g} mm the median cells ratio is "
                    f"{median([o['cells_ratio'] for o in r2['objects']]):.4f} and the median time ratio "
                    f"{median([o['time_ratio'] for o in r2['objects']]):.4f} (at {run['resolution'] * 1000:g} mm: "
                    f"{cells:.4f} and {median([o['time_ratio'] for o in run['objects']]):.4f}); the worst grade-weighted "
                    f"recall is {worst['weighted_recall']:.4f} ({worst['object']}; at {run['resolution'] * 1000:g} mm: "
                    f"{worst_r1['weighted_recall']:.4f}).")
                if worst["weighted_recall"] < worst_r1["weighted_recall"]:
                    lines.append(
                        f"With surface samples {1000 * min(1.5 * r2['resolution'], PAD_HALF_SIDE_2F85):g} mm apart on "
                        "the coarse grid (1.5 voxels, at most half the pad's smaller side), pads that overlap an edge by "
                        "a few millimetres find no sample of their face: the known weakness in docs/benchmarks.md.")
        lines.append("\nAll volume times are single runs (a volume scan of the ten objects at 5 mm costs "
                     "minutes; three runs would not fit the study's 15-minute budget), so their ratios carry "
                     "the machine's noise; the CPU ratio (user + system time of the two scans) is less "
                     "disturbed by other load on this shared machine.")
        return "\n".join(lines) + "\n"

    def figure_part1(self, runs):
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(12, 4))
        names = [o["object"] for o in runs[0]["objects"]]
        x = np.arange(len(names))
        w = 0.8 / len(runs)

        def value(o, key):  # None (an object whose volume scan keeps no cell: no recall) -> no bar
            return np.nan if o[key] is None else o[key]

        for k, run in enumerate(runs):
            by = {o["object"]: o for o in run["objects"]}
            lab = f"{run['resolution'] * 1000:g} mm"
            axes[0].bar(x + k * w, [value(by[n], "time_ratio") for n in names], w, label=lab)
            axes[1].bar(x + k * w, [value(by[n], "weighted_recall") for n in names], w, label=lab)
        axes[0].axhline(RATIO_MUST, color="r", ls="--", lw=1, label=f"must ≤ {RATIO_MUST}")
        axes[0].axhline(RATIO_AIM, color="g", ls=":", lw=1, label=f"aim ≤ {RATIO_AIM}")
        axes[1].axhline(RECALL_MUST, color="r", ls="--", lw=1, label=f"must ≥ {RECALL_MUST}")
        axes[1].axhline(RECALL_AIM, color="g", ls=":", lw=1, label=f"aim ≥ {RECALL_AIM}")
        axes[0].set_ylabel("surface / volume wall time")
        axes[1].set_ylabel("grade-weighted recall")
        lo = min((o["weighted_recall"] for run in runs for o in run["objects"] if o["weighted_recall"] is not None),
                 default=1.0)
        axes[1].set_ylim(min(0.9, lo - 0.01), 1.0)
        for ax in axes:
            ax.set_xticks(x + w * (len(runs) - 1) / 2)
            ax.set_xticklabels([n.split("_", 1)[1] for n in names], rotation=40, ha="right")
            ax.legend(fontsize=8)
        fig.suptitle("Surface vs volume scan, YCB scans, Robotiq 2F-85")
        save_figure(fig, os.path.join(ROOT, self.figures, "surface_vs_volume.png"))

    # -- part 2 --------------------------------------------------------------------------------

    def repeated(self, part, inp, out, extra, repeat=None, cheap=3.0):
        """compute, repeated: `repeat` times, or 3 times when the first run's map took < `cheap` s.
        Returns a dict of medians (map seconds = timings.total, process wall) and the last JSON."""
        runs = []
        j, wall = self.compute(part, inp, out, *extra)
        runs.append((j, wall))
        n = repeat if repeat is not None else (3 if j["timings"]["total"] < cheap else 1)
        for _ in range(n - 1):
            runs.append(self.compute(part, inp, out, *extra))
        last = runs[-1][0]
        return {"repeat": n,
                "map_s": median([r[0]["timings"]["total"] for r in runs]),
                "candidates_s": median([r[0]["timings"]["candidates"] for r in runs]),
                "evaluation_s": median([r[0]["timings"]["evaluation"] for r in runs]),
                "process_s": median([r[1] for r in runs]),
                "counts": last["counts"], "object_points": last["object_points"]}

    def part2(self):
        d = self.mkdir("p2")
        meshes = ycb_meshes(self.data)
        can = meshes["005_tomato_soup_can"]
        res = {}
        # threads: 1 and 2 alternated, 3 runs each
        th = {1: [], 2: []}
        for _ in range(1 if self.a.quick else 3):
            for t in (1, 2):
                j, wall = self.compute("2", can, f"{d}/threads-{t}.h5", "--threads", t)
                th[t].append((j["timings"]["total"], wall))
        res["threads"] = {t: {"map_s": median([x[0] for x in v]), "process_s": median([x[1] for x in v]),
                              "runs": len(v)} for t, v in th.items()}
        # cloud size
        sizes = [1000, 3000, 10000] if self.a.quick else [1000, 3000, 10000, 30000, 100000]
        res["points"] = {n: self.repeated("2", can, f"{d}/points-{n}.h5", ["--points", n]) for n in sizes}
        # resolution
        resolutions = [0.01, 0.005] if self.a.quick else [0.01, 0.0075, 0.005, 0.0035]
        res["resolution"] = {r: self.repeated("2", can, f"{d}/resolution-{r * 1000:g}mm.h5", ["--resolution", r])
                             for r in resolutions}
        # orientations (the default aligned grid, 88, is the 5 mm run above; 600 is the next level)
        res["orientations"] = {88: res["resolution"][0.005]}
        if not self.a.quick:
            res["orientations"][600] = self.repeated("2", can, f"{d}/orientations-600.h5", ["--orientations", 600])
        # evaluation cost vs memory
        ec = f"{d}/eval_cost.json"
        self.r.run("2", [f"{self.bench}/eval_cost", "--mesh", can, "--max-cells", 20000, "--json", ec])
        res["eval_cost"] = json.load(open(os.path.join(ROOT, ec)))
        self.results["2"] = res
        self.sections["2"] = self.part2_markdown(res)
        self.figure_part2(res)

    def part2_markdown(self, res):
        md = ["All on the YCB tomato soup can (`../shared/data/objects/005_tomato_soup_can`), Robotiq "
              "2F-85, surface scan, default settings unless varied. *map s* = the map build "
              "(`timings.total` of `compute --json`: candidates + evaluation), *process s* = the whole "
              "command (reading and sampling the mesh, normals, map, HDF5 write). Medians of the stated "
              "runs.\n"]
        t1, t2 = res["threads"][1], res["threads"][2]
        md.append("**Threads.**\n")
        md.append(table(["threads", "runs", "map s", "process s", "speed-up (map)"],
                        [[1, t1["runs"], fs(t1["map_s"]), fs(t1["process_s"]), "1"],
                         [2, t2["runs"], fs(t2["map_s"]), fs(t2["process_s"]), f"{t1['map_s'] / t2['map_s']:.2f}"]]))
        load = os.getloadavg()
        md.append(f"\nThe two threads share this machine with other work (load average "
                  f"{load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} at the end of this part on {os.cpu_count()} "
                  "cores), so the speed-up is a floor, not the scan's parallel efficiency: the blocks are "
                  "independent (docs/map-builder.md) and the result is bit-identical for any thread count.\n")

        pts = res["points"]
        ns = sorted(pts)
        a_map, _ = loglog_fit(ns, [pts[n]["map_s"] for n in ns])
        a_eval, _ = loglog_fit(ns, [pts[n]["evaluation_s"] / pts[n]["counts"]["cells_evaluated"] for n in ns])
        a_proc, _ = loglog_fit(ns, [pts[n]["process_s"] for n in ns])
        md.append("**Cloud size** (`compute MESH --points N`).\n")
        md.append(table(["points", "runs", "cells evaluated", "graspable", "candidates s", "evaluation s", "map s",
                         "µs per evaluated cell", "process s"],
                        [[n, pts[n]["repeat"], pts[n]["counts"]["cells_evaluated"], pts[n]["counts"]["cells_graspable"],
                          fs(pts[n]["candidates_s"]), fs(pts[n]["evaluation_s"]), fs(pts[n]["map_s"]),
                          f"{1e6 * pts[n]['evaluation_s'] / pts[n]['counts']['cells_evaluated']:.1f}",
                          fs(pts[n]["process_s"])] for n in ns]))
        top = ns[-2:]
        a_top = math.log((pts[top[1]]["evaluation_s"] / pts[top[1]]["counts"]["cells_evaluated"]) /
                         (pts[top[0]]["evaluation_s"] / pts[top[0]]["counts"]["cells_evaluated"])) / math.log(top[1] / top[0])
        md.append(f"\nLog-log least-squares exponents over {ns[0]}–{ns[-1]} points: map time ∝ N^{a_map:.2f}, "
                  f"evaluation time per cell ∝ N^{a_eval:.2f}, whole process ∝ N^{a_proc:.2f}. The number of "
                  "cells evaluated hardly depends on N (the candidates come from surface samples at a spacing "
                  "set by the grid, not by the cloud); each evaluation touches the points in the pad's sweep, "
                  f"which grow with the density. It is not one power law: between {top[0]} and {top[1]} points the cost per "
                  f"evaluated cell grows as N^{a_top:.2f}.\n")

        rr = res["resolution"]
        rs = sorted(rr, reverse=True)
        inv = [1 / r for r in rs]
        a_t, _ = loglog_fit(inv, [rr[r]["map_s"] for r in rs])
        a_c, _ = loglog_fit(inv, [rr[r]["counts"]["cells_evaluated"] for r in rs])
        a_g, _ = loglog_fit(inv, [rr[r]["counts"]["cells_in_grid"] for r in rs])
        md.append("**Resolution** (`--resolution R`, 88 orientations).\n")
        md.append(table(["voxel mm", "runs", "cells in grid", "cells evaluated", "graspable", "candidates s",
                         "evaluation s", "map s"],
                        [[f"{r * 1000:g}", rr[r]["repeat"], rr[r]["counts"]["cells_in_grid"],
                          rr[r]["counts"]["cells_evaluated"], rr[r]["counts"]["cells_graspable"],
                          fs(rr[r]["candidates_s"]), fs(rr[r]["evaluation_s"]), fs(rr[r]["map_s"])] for r in rs]))
        md.append(f"\nExponents in 1/R: cells in the grid ∝ R^−{a_g:.2f} (a volume scan's cost), cells evaluated "
                  f"∝ R^−{a_c:.2f}, map time ∝ R^−{a_t:.2f} (for comparison: cells on a surface grow as R^−2, "
                  "cells in a volume as R^−3).\n")

        oo = res["orientations"]
        if 600 in oo:
            o_lo, o_hi = oo[88], oo[600]
            k_ratio = math.log(600 / 88)
            e_t = math.log(o_hi["map_s"] / o_lo["map_s"]) / k_ratio
            e_c = math.log(o_hi["counts"]["cells_evaluated"] / o_lo["counts"]["cells_evaluated"]) / k_ratio
            md.append("**Orientations** (`--orientations 600`, 5 mm; 88 and 600 are the aligned grids of "
                      "levels 0 and 1, docs/so3-grid.md).\n")
            md.append(table(["orientations", "runs", "cells evaluated", "graspable", "map s"],
                            [[k, oo[k]["repeat"], oo[k]["counts"]["cells_evaluated"], oo[k]["counts"]["cells_graspable"],
                              fs(oo[k]["map_s"])] for k in (88, 600)]))
            md.append(f"\nFrom the two points: cells evaluated ∝ K^{e_c:.2f}, map time ∝ K^{e_t:.2f} in the "
                      "orientation count K (every orientation of a candidate voxel is its own cell, so the cells "
                      f"grow linearly; the 600 map is {'one run' if o_hi['repeat'] == 1 else 'a median'}, on a machine "
                      "whose load varies, so the time exponent carries that noise).\n")

        ec = res["eval_cost"]
        bw1 = ec["triad_dram_bytes_per_s_1thread"] / 1e9
        bw2 = ec["triad_dram_bytes_per_s_2threads"] / 1e9
        bwc = ec["triad_cache_bytes_per_s_1thread"] / 1e9
        md.append("**Grasp evaluations per second per core vs the memory-bound limit** "
                  f"(`bench/eval_cost`, {ec['cells_measured']} of the {ec['surface_cells']} cells a surface scan "
                  "evaluates, one thread).\n")
        md.append(table(["quantity", "value"], [
            ["evaluations/s, one thread (simulation + geometric measures)", f"{ec['evals_per_s_1thread']:.0f}"],
            ["contact simulations/s, one thread", f"{ec['simulations_per_s_1thread']:.0f}"],
            ["points touched per evaluation (all cells / graspable cells)",
             f"{ec['points_touched_per_eval']:.0f} / {ec['points_touched_per_graspable_eval']:.0f}"],
            ["box queries per evaluation", f"{ec['box_queries_per_eval']:.1f}"],
            ["simulation time per touched point",
             f"{1e9 / (ec['simulations_per_s_1thread'] * ec['points_touched_per_eval']):.0f} ns"],
            ["bytes per touched point (x, y, z of the point grid's sorted arrays)", f"{ec['bytes_per_point']:.0f}"],
            ["bytes per evaluation", f"{ec['bytes_per_eval']:.0f}"],
            ["the object's working set (points)", f"{ec['working_set_bytes'] / 1024:.0f} KiB"],
            ["DRAM bandwidth, triad, 1 / 2 threads", f"{bw1:.1f} / {bw2:.1f} GB/s"],
            ["cache-resident triad (3 × 64 KiB), 1 thread", f"{bwc:.1f} GB/s"],
            ["indexed gather of the object's points, 1 thread", f"{ec['gather_points_per_s_1thread'] / 1e6:.0f} M points/s"],
            ["limit if every touched byte came from DRAM", f"{ec['limit_evals_per_s_dram']:.3g} evaluations/s"],
            ["limit at the cache-resident triad rate", f"{ec['limit_evals_per_s_cache']:.3g} evaluations/s"],
            ["limit at the gather rate", f"{ec['limit_evals_per_s_gather']:.3g} evaluations/s"],
        ]))
        frac = ec["evals_per_s_1thread"] / ec["limit_evals_per_s_dram"]
        md.append(f"\nEstimate: limit = bandwidth / (points touched per evaluation × bytes per point). The points "
                  "touched are counted by the simulation itself (`SimulationWorkspace::counts`: the points of "
                  "every run of point-grid cells its box queries read, the approach corridor's boxes, then the "
                  "slabs of each finger's sweep); the grid's cell offsets and the measures' own reads are left "
                  f"out, so the limits are upper bounds. Measured throughput is {100 * frac:.1f} % of the DRAM "
                  f"limit: the evaluation is not memory-bound. The object's {ec['working_set_bytes'] / 1024:.0f} KiB "
                  "stay in the core's caches, where gathering a point costs "
                  f"{1e9 / ec['gather_points_per_s_1thread']:.1f} ns, while the simulation spends "
                  f"{1e9 / (ec['simulations_per_s_1thread'] * ec['points_touched_per_eval']):.0f} ns per touched point: the "
                  "time goes to the work around the points (rasterising each query box over the point grid, "
                  "the sweep's slab loop, the transform and box test per point), and the geometric "
                  f"measures add {100 * (ec['simulations_per_s_1thread'] / ec['evals_per_s_1thread'] - 1):.0f} % on top "
                  "of the simulation.\n")
        md.append("![scaling](results/scaling.png)\n")
        return "\n".join(md)

    def figure_part2(self, res):
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 3, figsize=(14, 4))
        pts = res["points"]
        ns = np.array(sorted(pts), float)
        t = np.array([pts[n]["map_s"] for n in sorted(pts)])
        a, b = loglog_fit(ns, t)
        axes[0].loglog(ns, t, "o-", label="map")
        axes[0].loglog(ns, np.exp(b) * ns ** a, "k:", label=f"fit N^{a:.2f}")
        axes[0].loglog(ns, [pts[n]["process_s"] for n in sorted(pts)], "s--", label="process")
        axes[0].set_xlabel("cloud points N")
        axes[0].set_ylabel("seconds")
        axes[0].legend(fontsize=8)
        rr = res["resolution"]
        rs = sorted(rr, reverse=True)
        inv = np.array([1 / r for r in rs])
        tt = np.array([rr[r]["map_s"] for r in rs])
        a, b = loglog_fit(inv, tt)
        axes[1].loglog(inv, tt, "o-", label="map time")
        axes[1].loglog(inv, np.exp(b) * inv ** a, "k:", label=f"fit (1/R)^{a:.2f}")
        axes[1].set_xlabel("1 / voxel size (1/m)")
        axes[1].set_ylabel("seconds")
        axes[1].legend(fontsize=8)
        ax = axes[2]
        ax.loglog(inv, [rr[r]["counts"]["cells_in_grid"] for r in rs], "o-", label="cells in grid (volume scan)")
        ax.loglog(inv, [rr[r]["counts"]["cells_evaluated"] for r in rs], "s-", label="cells evaluated (surface)")
        ax.set_xlabel("1 / voxel size (1/m)")
        ax.set_ylabel("cells")
        ax.legend(fontsize=8)
        fig.suptitle("How the surface scan's cost grows (tomato soup can)")
        save_figure(fig, os.path.join(ROOT, self.figures, "scaling.png"))

    # -- part 3 --------------------------------------------------------------------------------

    def part3(self):
        if not self.has_reference:
            self.sections["3"] = (
                "**Not measured in this run**: `graspmap compute --reference REF.h5` (a partial-view map on "
                "the full-model map's grid and frame) and the per-cell unobserved flags are not in this "
                "build yet (`graspmap compute --help` has no `--reference`). The study's part 3 runs once "
                "they are: `graspmap scan --views N` of each object, `compute VIEW.pcd --reference "
                "FULL.h5`, and `bench/partial_views` for the full-model cells whose contact patches were "
                "observed.\n")
            return
        import h5py
        meshes = ycb_meshes(self.data)
        objs = PARTIAL_OBJECTS[:1] if self.a.quick else PARTIAL_OBJECTS
        rows = []
        for obj in objs:
            mesh = meshes[obj]
            d = self.mkdir("p3", obj)
            full = f"{d}/full.h5"
            self.compute("3", mesh, full)
            with h5py.File(os.path.join(ROOT, full), "r") as f:
                full_ids = f["cells/cell_id"][:]
                names = [str(n) for n in f["cells/measures"].attrs["names"]]
                full_grade = f["cells/measures"][:, names.index("grade")]
            variants = []
            for noise in ("default", "off"):
                for k in (1, 2, 3):
                    vd = self.mkdir("p3", obj, f"noise-{noise}", f"views-{k}")
                    view = f"{vd}/view.pcd"
                    argv = [self.cli, "scan", mesh, "--views", k, "-o", view]
                    if noise == "off":
                        argv.append("--no-noise")
                    self.r.run("3", argv)
                    files = [view] if k == 1 else [f"{vd}/view-{i:03d}.pcd" for i in range(k)]
                    variants.append((noise, k, vd, files))
            # The full-model cells whose contacts each view set observed (one re-simulation).
            sets = []
            for noise, k, vd, files in variants:
                sets += ["--set", f"{vd}/observed_side.bin", ",".join(files)]
            obs, _ = self.r.run_json("3", [f"{self.bench}/partial_views", "--mesh", mesh, "--full-map", full, *sets])
            for (noise, k, vd, files), o in zip(variants, obs["sets"]):
                cloud = files[0]
                if k > 1:
                    cloud = f"{vd}/merged.pcd"
                    merge_pcds(files, cloud)
                    self.r.commands.setdefault("3", []).append(
                        f"# scripts/study.py merges {' '.join(files)} into {cloud} (finite points and "
                        "normals, no VIEWPOINT)")
                partial = f"{vd}/partial.h5"
                self.r.run_json("3", [self.cli, "compute", cloud, *self.compute_extra, "--downsample", PARTIAL_DOWNSAMPLE,
                                      "--reference", full, "-q", "--json", "-o", partial])
                observed = np.fromfile(os.path.join(ROOT, o["ids"]), dtype="<i8")
                o["model_points"] = obs["model_points"]
                rows.append(self.partial_metrics(obj, noise, k, full_ids, full_grade, partial, observed, o))
        # Control: is what the one-view map misses on the observed side missing from the data, or
        # from the surface scan's candidates? A volume scan of the same view on the same grid says.
        control = None
        if not self.a.quick and not self.a.no_control:
            obj = PARTIAL_OBJECTS[0]
            vd = os.path.join(self.out, "p3", obj, "noise-off", "views-1")
            vol = f"{vd}/partial-volume.h5"
            j, wall = self.r.run_json("3", [self.cli, "compute", f"{vd}/view.pcd", *self.compute_extra, "--downsample",
                                            PARTIAL_DOWNSAMPLE, "--method", "volume", "--reference",
                                            os.path.join(self.out, "p3", obj, "full.h5"), "-q", "--json", "-o", vol])
            cmp_json, _ = self.r.run_json("3", [self.cli, "compare", f"{vd}/partial.h5", vol, "--json"])
            import h5py
            with h5py.File(os.path.join(ROOT, vol), "r") as f:
                vol_ids = set(int(c) for c in f["cells/cell_id"][:])
            with h5py.File(os.path.join(ROOT, vd, "partial.h5"), "r") as f:
                sur_ids = set(int(c) for c in f["cells/cell_id"][:])
            observed = [int(c) for c in np.fromfile(os.path.join(ROOT, vd, "observed_side.bin"), dtype="<i8")]
            control = {"object": obj, "volume_map_s": j["timings"]["total"], "volume_cells": len(vol_ids),
                       "surface_cells": len(sur_ids), "observed_side": len(observed),
                       "observed_in_volume": sum(c in vol_ids for c in observed) / max(1, len(observed)),
                       "observed_in_surface": sum(c in sur_ids for c in observed) / max(1, len(observed)),
                       "surface_vs_volume_recall": cmp_json["recall"],
                       "surface_vs_volume_weighted_recall": cmp_json["weighted_recall"]}
        self.results["3"] = {"rows": rows, "control": control}
        self.sections["3"] = self.part3_markdown(rows, control)
        self.figure_part3(rows)

    def partial_metrics(self, obj, noise, k, full_ids, full_grade, partial, observed, obs):
        import h5py
        with h5py.File(os.path.join(ROOT, partial), "r") as f:
            observation = f.attrs.get("observation", "")
            p_ids = f["cells/cell_id"][:]
            names = [str(n) for n in f["cells/measures"].attrs["names"]]
            p_grade = f["cells/measures"][:, names.index("grade")]
            unobs = f["cells/unobserved"][:] if "unobserved" in f["cells"] else np.zeros(len(p_ids), np.uint8)
        full_pos = {int(c): i for i, c in enumerate(full_ids)}
        p_pos = {int(c): i for i, c in enumerate(p_ids)}
        obs_set = [int(c) for c in observed]
        in_both = [c for c in obs_set if c in p_pos]
        g_obs = np.array([full_grade[full_pos[c]] for c in obs_set])
        g_both_full = np.array([full_grade[full_pos[c]] for c in in_both])
        g_both_part = np.array([p_grade[p_pos[c]] for c in in_both])
        flagged = unobs != 0
        only_partial = [i for i, c in enumerate(p_ids) if int(c) not in full_pos]
        return {
            "object": obj, "noise": noise, "views": k,
            "view_points": obs["view_points"],
            "model_points_observed": obs["model_points_observed"] / obs["model_points"],
            "full_cells": len(full_ids), "observed_side": len(obs_set),
            "partial_cells": len(p_ids), "flagged": int(flagged.sum()), "observation": observation,
            "weighted_recall": float(g_both_full.sum() / g_obs.sum()) if g_obs.sum() > 0 else float("nan"),
            "recall": len(in_both) / len(obs_set) if obs_set else float("nan"),
            "spearman": spearman(g_both_full, g_both_part),
            "only_partial": len(only_partial),
            "only_partial_flagged": int(flagged[only_partial].sum()) if only_partial else 0,
            "observed_side_flagged": int(sum(flagged[p_pos[c]] for c in in_both)),
        }

    def part3_markdown(self, rows, control):
        md = ["Simulated views (`graspmap scan MESH --views N`: N views on a Fibonacci sphere at 0.6 m, "
              "docs/sensor.md), with the default structured-light noise and with `--no-noise`; the partial-view "
              "map is computed on the full-model map's grid (`compute VIEW.pcd --downsample "
              f"{PARTIAL_DOWNSAMPLE} --reference FULL.h5`; the views are thinned to {PARTIAL_DOWNSAMPLE * 1000:g} mm, about "
              "the 5000-point full model's spacing; 2 and 3 views are merged into one cloud first). A "
              "full-model cell is *observed-side* when every point of every finger's contact patch (on the "
              "full model) has a view point within 4 mm (`bench/partial_views`). *weighted recall* = the full "
              "map's grade summed over observed-side cells also in the partial map / summed over all "
              "observed-side cells; *Spearman* = rank correlation of the full and partial grades over those "
              "shared cells; *flagged* = partial-map cells flagged unobserved; *extra* = partial-map cells "
              "that are not grasps on the full model (and how many of them are flagged).\n"]
        md.append(table(["object", "noise", "views", "view points", "model points seen", "full cells",
                         "observed-side", "partial cells", "flagged unobserved", "recall", "weighted recall",
                         "Spearman", "extra (flagged)", "observed-side flagged"],
                        [[r["object"], r["noise"], r["views"], r["view_points"], f"{100 * r['model_points_observed']:.0f} %",
                          r["full_cells"], r["observed_side"], r["partial_cells"],
                          r["flagged"] if r["observation"] == "single_view" else f"— ({r['observation'] or 'none'})",
                          f4(r["recall"]),
                          f4(r["weighted_recall"]), f3(r["spearman"]), f"{r['only_partial']} ({r['only_partial_flagged']})",
                          r["observed_side_flagged"]] for r in rows]))
        one = [r for r in rows if r["views"] == 1 and r["observation"] == "single_view"]
        if one:
            flagged = median([r["flagged"] / max(1, r["partial_cells"]) for r in one])
            extra = median([r["only_partial_flagged"] / max(1, r["only_partial"]) for r in one])
            false = median([r["observed_side_flagged"] / max(1, r["observed_side"] * r["recall"]) for r in one])
            md.append(f"\n**Unobserved flags (one view).** Median over objects and noise levels: {100 * flagged:.0f} % of "
                      f"a one-view map's cells are flagged; of the cells that are grasps on the partial cloud but not on the full model (the "
                      f"*extra* column), {100 * extra:.0f} % are flagged, so "
                      "`best --observed-only` removes most of them; of the observed-side cells the partial map shares "
                      f"with the full map, {100 * false:.0f} % are flagged: a flag tests each pad face's whole closing path "
                      "(docs/observation.md), so a pad whose contacts were seen can still have swept through space the "
                      "sensor did not see.")
        multi = [r for r in rows if r["views"] > 1]
        if multi and all(r["observation"] != "single_view" for r in multi):
            md.append("\n**Two and three views** are merged into one cloud with no single viewpoint, so the map has "
                      "no unobserved flags (`observation` = " + ", ".join(sorted({f'`{r["observation"]}`' for r in multi})) +
                      "; the observation model is of one view, docs/observation.md).")
        def finite(v):
            return [x for x in v if x is not None and math.isfinite(x)]

        def f3n(x):
            return "n/a" if not math.isfinite(x) else f"{x:.3f}"

        by_k = {k: median(finite([r["weighted_recall"] for r in rows if r["views"] == k])) for k in (1, 2, 3)}
        rho_k = {k: median(finite([r["spearman"] for r in rows if r["views"] == k])) for k in (1, 2, 3)}
        no_side = sorted({r["object"] for r in rows if r["views"] == 1 and not r["observed_side"]})
        two = {n: [r for r in rows if r["views"] == 2 and r["noise"] == n and r["weighted_recall"] is not None
                   and math.isfinite(r["weighted_recall"])] for n in ("default", "off")}
        noise_sentence = (
            "Two merged views with the default sensor noise keep "
            + ", ".join(f"{r['weighted_recall']:.3f} ({r['object']})" for r in two["default"])
            + " of the full model's grade-weighted grasps on the observed side, without noise "
            + ", ".join(f"{r['weighted_recall']:.3f}" for r in two["off"])
            + ". The collision tests keep their margin from a measured cloud's surface, not from its noisiest "
            "points (the margin less `noise_band` x the surface noise, docs/simulation.md); without noise the "
            "contact band is only the compliance, and a pad on a curved surface of a voxel-thinned scan takes in "
            "fewer points than `support` expects from the cloud's neighbour spacing (the rows where noise-free "
            "views keep less).")
        md.append(f"\n**Recall and rank agreement.** Median grade-weighted recall of the observed-side cells: "
                  f"{f3n(by_k[1])} / {f3n(by_k[2])} / {f3n(by_k[3])} for 1 / 2 / 3 views; median Spearman ρ of the grades: "
                  f"{f3n(rho_k[1])} / {f3n(rho_k[2])} / {f3n(rho_k[3])}"
                  + (f" (one view: over the objects with observed-side cells; {', '.join(no_side)} have none, as a "
                     "full-model grasp kept by the acceptance tests needs contacts on opposite sides, docs/map-builder.md)"
                     if no_side else "") + ". " + noise_sentence + " Three views cover the whole model, so their shortfall "
                  "from 1 is what a different cloud of the same surface changes (a scan's density, noise and silhouette "
                  "points instead of the evenly sampled mesh): grades move, and cells near the recall boundary come "
                  "and go.")
        if control:
            c = control
            md.append(f"\n**Control (one view, no noise, {c['object']}).** A volume scan of the same view on the same grid "
                      f"({c['volume_map_s']:.0f} s) holds {100 * c['observed_in_volume']:.1f} % of the observed-side cells, the "
                      f"surface scan {100 * c['observed_in_surface']:.1f} %: most of what the one-view map misses on the "
                      "observed side is missed by the surface scan's candidate rule on a partial cloud, not absent from the "
                      f"data. Against that volume scan the surface scan's recall is {c['surface_vs_volume_recall']:.3f} "
                      f"(grade-weighted {c['surface_vs_volume_weighted_recall']:.3f}): the cells it misses on a partial "
                      "cloud are mostly low-grade ones.")
        md.append("\n![partial views](results/partial_views.png)\n")
        return "\n".join(md)

    def figure_part3(self, rows):
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        for obj in dict.fromkeys(r["object"] for r in rows):
            for noise, ls in (("default", "-"), ("off", "--")):
                sel = [r for r in rows if r["object"] == obj and r["noise"] == noise]
                lab = f"{obj.split('_', 1)[1]}, noise {noise}"
                axes[0].plot([r["views"] for r in sel], [r["weighted_recall"] for r in sel], "o" + ls, label=lab)
                axes[1].plot([r["views"] for r in sel], [r["spearman"] for r in sel], "o" + ls, label=lab)
        axes[0].set_ylabel("grade-weighted recall (observed side)")
        axes[1].set_ylabel("Spearman ρ of grades")
        for ax in axes:
            ax.set_xlabel("views")
            ax.set_xticks([1, 2, 3])
        axes[1].legend(fontsize=7)
        fig.suptitle("Partial-view maps vs the full-model map")
        save_figure(fig, os.path.join(ROOT, self.figures, "partial_views.png"))

    # -- part 4 --------------------------------------------------------------------------------

    def part4(self):
        d = self.mkdir("p4")
        out = f"{d}/measure_validity.json"
        samples = 40 if self.a.quick else 120
        argv = [f"{self.bench}/measure_validity", "--data", self.data, "--samples", samples, "--json", out]
        if self.a.quick:
            argv += ["--only", "005"]
        self.r.run("4", argv)
        j = json.load(open(os.path.join(ROOT, out)))
        self.results["4"] = j
        measures = GEOMETRIC
        rows, pooled = [], {m: ([], []) for m in measures}
        pooled_fc = {m: ([], []) for m in measures}
        heat = []
        for o in j["objects"]:
            cells = o["cells"]
            eps = [c["measures"]["epsilon_l1"] for c in cells]
            fc = [c["measures"]["force_closure"] for c in cells]
            rho = []
            for m in measures:
                key = "grade_geometric" if m == "grade" else m
                vals = [c["measures"][key] for c in cells]
                rho.append(spearman(vals, eps))
                pooled[m][0].extend(vals)
                pooled[m][1].extend(eps)
                for v, e, f in zip(vals, eps, fc):
                    if f > 0:
                        pooled_fc[m][0].append(v)
                        pooled_fc[m][1].append(e)
            heat.append(rho)
            b10 = o.get("best10", [])
            rows.append([o["object"], o["samples"], f"{100 * np.mean(fc):.0f} %" if fc else "—",
                         f"{sum(b['force_closure'] > 0 for b in b10)} of {len(b10)}",
                         f"{1e3 * o['wrench_seconds'] * o['threads'] / max(1, o['samples']):.0f}"] + [f3(x) for x in rho])
        pooled_rho = [spearman(*pooled[m]) for m in measures]
        fc_rho = [spearman(*pooled_fc[m]) for m in measures]
        n_all = len(pooled[measures[0]][0])
        n_fc = len(pooled_fc[measures[0]][0])
        rows.append(["**pooled**", n_all, "", "", ""] + [f"**{f3(x)}**" for x in pooled_rho])
        rows.append(["pooled, force-closure cells only", n_fc, "", "", ""] + [f3(x) for x in fc_rho])
        md = [f"Spearman rank correlation of each geometric measure (and of the default geometric grade) with the "
              f"Ferrari–Canny ε (L1, `epsilon_l1`, computed on the full model) over map cells: per object, "
              f"{j['objects'][0]['samples'] if j['objects'] else 0} graspable cells of the default 5 mm surface "
              f"map drawn at random (seed {j['seed']}), re-evaluated with the wrench measures "
              "(`bench/measure_validity`; the geometric measures come out bit-identical). ε is 0 without force "
              "closure, so the all-cells correlation mixes \"is it force closure\" with \"how strong\"; the last "
              "row keeps force-closure cells only. `centroid_distance` is better when *smaller*, so a valid "
              "measure correlates negatively there. *ms/cell* = wrench measures per cell per thread.\n"]
        md.append(table(["object", "cells", "force closure", "10 best: force closure", "ms/cell"] +
                        [f"`{m}`" for m in measures], rows))
        empty = [o["object"] for o in j["objects"] if not o["cells"]]
        if empty:
            md.append(f"\n{', '.join(empty)}: no graspable cells (docs/map-builder.md, \"Which grasps a map keeps\"), "
                      "so nothing to correlate.")
        no_fc = [o["object"] for o in j["objects"]
                 if o["cells"] and not any(c["measures"]["force_closure"] > 0 for c in o["cells"])]
        all_fc = [o["object"] for o in j["objects"]
                  if o["cells"] and all(c["measures"]["force_closure"] > 0 for c in o["cells"])]
        if all_fc and len(all_fc) == len(j["objects"]) - len(empty):
            md.append("\nEvery sampled cell of every map is force closure: the acceptance tests (support, the "
                      "friction-cone test, centroid distance) keep no grasp without it, so the two pooled rows "
                      "coincide and the correlations say how well each measure orders ε among holding grasps.")
        if no_fc:
            md.append(f"\nNo sampled cell of {', '.join(no_fc)} is force closure (ε = 0 for all of them), so "
                      f"{'its row has' if len(no_fc) == 1 else 'their rows have'} no correlation; the *10 best* column "
                      "counts the force-closure cells among the map's ten highest-graded cells, for contrast with the "
                      "random sample.")
        best = max(range(len(measures)), key=lambda i: abs(pooled_rho[i]) if not math.isnan(pooled_rho[i]) else -1)
        best_fc = max(range(len(measures)), key=lambda i: abs(fc_rho[i]) if not math.isnan(fc_rho[i]) else -1)
        md.append(f"\nStrongest pooled association: `{measures[best]}` (ρ = {pooled_rho[best]:.3f}); among force-closure "
                  f"cells (how strong, given that it holds): `{measures[best_fc]}` (ρ = {fc_rho[best_fc]:.3f}). A measure with "
                  "|ρ| below about 0.2 carries little of ε's ordering; the geometric measures describe contact "
                  "quality (alignment, support, pad coverage), which ε — a worst-case wrench resistance about "
                  "the object centroid — only partly reflects.\n")
        md.append("![measure validity](results/measure_validity.png)\n")
        self.sections["4"] = "\n".join(md)
        self.figure_part4(j, measures, heat, pooled_rho, fc_rho)

    def figure_part4(self, j, measures, heat, pooled, fc):
        import matplotlib.pyplot as plt
        data = np.array(heat + [pooled, fc], float)
        labels = [o["object"].split("_", 1)[1] for o in j["objects"]] + ["pooled", "pooled, force closure"]
        fig, ax = plt.subplots(figsize=(10, 0.45 * len(labels) + 1.5))
        im = ax.imshow(data, cmap="coolwarm", vmin=-1, vmax=1, aspect="auto")
        ax.set_xticks(range(len(measures)))
        ax.set_xticklabels(measures, rotation=35, ha="right")
        ax.set_yticks(range(len(labels)))
        ax.set_yticklabels(labels)
        for i in range(data.shape[0]):
            for k in range(data.shape[1]):
                if not math.isnan(data[i, k]):
                    ax.text(k, i, f"{data[i, k]:.2f}", ha="center", va="center", fontsize=7)
        fig.colorbar(im, ax=ax, label="Spearman ρ with ε (L1)")
        ax.set_title("Geometric measures vs Ferrari–Canny ε over map cells")
        save_figure(fig, os.path.join(ROOT, self.figures, "measure_validity.png"))

    # -- part 5 --------------------------------------------------------------------------------

    def part5(self):
        d = self.mkdir("p5")
        c = os.path.join(self.data, "clouds")
        captures = [("pcl/milk.pcd", False, None), ("pcl/bun0.pcd", False, None),
                    ("pcl/table_scene_mug_stereo_textured.pcd", True, "0.06,0.07,0.76"),
                    ("pcl/milk_cartoon_all_small_clorox.pcd", True, None), ("gpd/table_mug.pcd", True, None)]
        if self.a.quick:
            captures = captures[2:3]
        rows = []
        for rel, seg, pick in captures:
            path = os.path.join(c, rel)
            name = os.path.splitext(os.path.basename(rel))[0]
            argv = [f"{self.bench}/captures", path]
            if seg:
                argv.append("--segment")
            if pick:
                argv += ["--pick", pick]
            info, _ = self.r.run_json("5", argv)
            extra = (["--segment"] if seg else []) + (["--pick", pick] if pick else [])
            out = f"{d}/{name}.h5"
            m = self.repeated("5", path, out, extra)
            m["bytes"] = os.path.getsize(os.path.join(ROOT, out))
            rows.append({"capture": rel, "segment": seg, "pick": pick, "info": info, "map": m})
        self.results["5"] = rows
        self.sections["5"] = self.part5_markdown(rows)

    def part5_markdown(self, rows):
        def cl(x):
            if not x:
                return "—"
            c, e = x["centroid"], x["extent"]
            return (f"{x['points']} pts at ({c[0]:+.2f}, {c[1]:+.2f}, {c[2]:+.2f}), "
                    f"{100 * e[0]:.0f}×{100 * e[1]:.0f}×{100 * e[2]:.0f} cm")
        tab = []
        for r in rows:
            i, m = r["info"], r["map"]
            chosen = i.get("picked") or i.get("largest")
            tab.append([f"`{r['capture']}`", "--segment" + (f" --pick {r['pick']}" if r["pick"] else "") if r["segment"] else "—",
                        i["read"]["points"], cl(i.get("largest")), cl(i.get("picked")) if r["pick"] else "—",
                        m["object_points"], m["counts"]["cells_evaluated"], m["counts"]["cells_graspable"],
                        f"{m['bytes'] / 1e6:.1f} MB", fs(m["map_s"]), fs(m["process_s"]), m["repeat"]])
            assert chosen is None or chosen["points"] == m["object_points"] or not r["segment"]
        md = ["The real captures in `../shared/data/clouds` (organised, noisy, scene clouds with a table), "
              "Robotiq 2F-85, surface scan at 5 mm. *points read* = finite points in the file; the clusters "
              "are in the sensor frame (centroid in m, bounding-box extent); *model points* = points of the "
              "object model the map was built from (the chosen cluster for scenes). Times are medians of the "
              "stated runs.\n"]
        md.append(table(["capture", "segmentation", "points read", "largest cluster (the default)", "picked cluster",
                         "model points", "cells evaluated", "graspable", "map file", "map s", "process s", "runs"], tab))
        mug = [r for r in rows if r["pick"]]
        if mug:
            r = mug[0]
            lg, pk = r["info"]["largest"], r["info"]["picked"]
            md.append(f"\n`table_scene_mug_stereo_textured.pcd`: after the table plane is removed the largest cluster "
                      f"({lg['points']} points, {100 * lg['extent'][0]:.0f} cm wide, {lg['centroid'][2]:.1f} m from the "
                      f"camera) is background, not the mug; `--pick {r['pick']}` selects the mug ({pk['points']} points, "
                      f"{100 * pk['extent'][0]:.0f}×{100 * pk['extent'][1]:.0f}×{100 * pk['extent'][2]:.0f} cm at "
                      f"{pk['centroid'][2]:.2f} m).\n")
        return "\n".join(md)

    # -- micro-benchmarks ----------------------------------------------------------------------

    def micro(self):
        d = self.mkdir("micro")
        out = f"{d}/micro_bench.json"
        self.r.run("m", [f"{self.bench}/micro_bench", "--benchmark_min_time=0.2", "--benchmark_repetitions=3",
                         "--benchmark_report_aggregates_only=true", "--benchmark_format=json",
                         f"--benchmark_out={out}", "--benchmark_out_format=json"])
        j = json.load(open(os.path.join(ROOT, out)))
        self.results["m"] = j
        rows = []
        for b in j["benchmarks"]:
            if b.get("aggregate_name") != "median":
                continue
            unit = b.get("time_unit", "ns")
            counters = {k: v for k, v in b.items() if k in ("points_visited", "points_in_box")}
            rows.append([f"`{b['run_name']}`", f"{b['real_time']:.4g} {unit}", f"{b['cpu_time']:.4g} {unit}",
                         ", ".join(f"{k} {v:.0f}" for k, v in counters.items()) or ""])
        ctx = j.get("context", {})
        md = [f"Google Benchmark (`bench/micro_bench.cpp`), median of 3 repetitions of ≥ 0.2 s each; wall and CPU "
              f"time (they differ when the machine is loaded: load average {ctx.get('load_avg', ['?'])[0]:.1f} at the "
              "start). Simulation and evaluation of a 40 × 60 × 80 mm box cloud (2 mm spacing) with a test "
              "parallel-jaw gripper; ε for 2/3/4 fingers of 4 contacts each around a sphere's equator (L1: force "
              "closure, ε, volume, grasp matrix; L∞ costs 20–50 s per call for these contact sets and is left out); "
              "the pad sweep query: the point grid's `visit_box` for one finger's whole sweep (`slab:0`) and "
              "for the slab holding the first contact (`slab:1`); a 30 × 40 × 50 mm box surface map at 1 cm on "
              "one thread.\n"]
        md.append(table(["benchmark", "wall", "CPU", "counters (per query)"], rows))
        self.sections["m"] = "\n".join(md) + "\n"

    # -- the document --------------------------------------------------------------------------

    def machine(self):
        model = platform.processor() or "unknown CPU"
        try:
            for line in open("/proc/cpuinfo"):
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
        except OSError:
            pass
        mem = ""
        try:
            for line in open("/proc/meminfo"):
                if line.startswith("MemTotal"):
                    mem = f", {int(line.split()[1]) / 2 ** 20:.0f} GiB"
        except OSError:
            pass
        return f"{model}, {os.cpu_count()} cores{mem}"

    def git(self):
        try:
            head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                  text=True).stdout.strip()
            dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                                   capture_output=True, text=True).stdout.strip()
            return head + (" with uncommitted changes" if dirty else "")
        except OSError:
            return "unknown"

    def document(self, total_s, load_start, load_end, parts, update=None):
        titles = {"1": "1. Surface scan vs volume scan on the YCB scans",
                  "2": "2. How cost grows",
                  "3": "3. Partial views",
                  "4": "4. Measure validity: geometric measures vs ε",
                  "5": "5. The real captures",
                  "m": "Micro-benchmarks"}
        this_run = "" if self.build == "build" else f" (this run used `--build-dir {self.build}`)"
        head = [
            "# Results: the study",
            "",
            "<!-- generated by scripts/study.py; do not edit by hand -->",
            "",
            "Regenerated by one command, from the repository root with `../shared/data` present:",
            "",
            "```sh",
            "scripts/study.py",
            "```",
            "",
            f"It builds the Release tree (`build/`) if needed{this_run}, runs every command listed under each part, and rewrites "
            f"this file and the plots in `docs/results/`. This run: {datetime.date.today().isoformat()}, git "
            f"{self.git()}, {self.machine()}; the whole study took **{total_s / 60:.1f} min** (budget 15). The "
            f"machine is shared with other work (load average {load_start:.1f} at the start, {load_end:.1f} at the "
            "end; it varies): times are medians of repeated runs where a part could afford them (the repeats are "
            "stated), ratios are taken within one run, and CPU times are given next to wall times where load "
            "distorts them. Gripper: Robotiq 2F-85 (`grippers/robotiq-2f85.yaml`) throughout; objects sampled "
            "to 5000 points unless stated. Figures in docs/benchmarks.md came from earlier runs; this file is "
            "the current one.",
            "",
        ]
        for n in self.notes:
            head += [f"> **Note.** {n}", ""]
        blocks = {}
        for p in parts:
            if p not in self.sections:
                continue
            secs = self.part_seconds.get(p)
            blocks[titles[p]] = "\n".join([
                f"## {titles[p]}", "", self.sections[p], "",
                f"Commands ({secs:.0f} s for this part):\n" if secs else "Commands:\n",
                commands_block(self.r.commands.get(p, []))])
        if update is not None:
            return self.updated(update, blocks, parts, load_start, load_end)
        body = list(blocks.values())
        build = self.r.commands.get("build", [])
        if build:
            body += ["## Build", "", commands_block(build)]
        return "\n".join(head + body).rstrip() + "\n"

    def updated(self, old, blocks, parts, load_start, load_end):
        """The existing document `old` with the sections of `parts` replaced by this run's, and a
        note naming the run."""
        prefix = f"> **Note.** Part {', '.join(parts)} regenerated"
        note = (f"{prefix} alone on {datetime.date.today().isoformat()} (git {self.git()}, load average "
                f"{load_start:.1f} / {load_end:.1f}) by `scripts/study.py --parts {','.join(parts)} --update`; "
                "the other parts are from the run described above.")
        return splice_sections(old, blocks, prefix, note)


def splice_sections(old, blocks, note_prefix, note):
    """`old` (markdown) with each "## TITLE" section named in `blocks` replaced by blocks[TITLE]
    (one not in `old` is added before "## Build", else at the end), the other sections kept as
    they are, and `note` after the preamble in place of an earlier note starting `note_prefix`."""
    sections, order, current, preamble = {}, [], None, []
    for line in old.splitlines():
        if line.startswith("## "):
            current = line[3:].strip()
            order.append(current)
            sections[current] = []
        (sections[current] if current else preamble).append(line)
    for title in blocks:
        if title not in sections:
            order.insert(order.index("Build") if "Build" in order else len(order), title)
    preamble = [line for line in preamble if not line.startswith(note_prefix)]
    while preamble and not preamble[-1].strip():
        preamble.pop()
    out = preamble + ["", note, ""]
    for title in order:
        text = blocks[title] if title in blocks else "\n".join(sections[title])
        out.append(text.rstrip() + "\n")
    return "\n".join(out).rstrip() + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default="build", help="CMake build folder, relative to the repo (default build)")
    ap.add_argument("--data", default="../shared/data", help="shared data folder, relative to the repo")
    ap.add_argument("--work", default="out/study", help="where maps and JSON go (default out/study)")
    ap.add_argument("--output", default="docs/results.md", help="markdown to write (default docs/results.md)")
    ap.add_argument("--figures", default="docs/results", help="PNG folder (default docs/results)")
    ap.add_argument("--parts", default="1,2,3,4,5,m", help="parts to run, e.g. 2,5,m (default all)")
    ap.add_argument("--quick", action="store_true",
                    help="one object per part, fewer sizes (a smoke test; writes out/study/results-quick.md "
                         "unless --output is given)")
    ap.add_argument("--no-build", action="store_true", help="do not run cmake")
    ap.add_argument("--no-control", action="store_true",
                    help="part 3: skip the volume-scan control of one view (saves about a minute)")
    ap.add_argument("--update", action="store_true",
                    help="replace only the sections of --parts in the existing --output, keeping the others "
                         "(with a note naming this run)")
    ap.add_argument("--self-test", action="store_true", help="check the statistics helpers and exit")
    ap.add_argument("-v", "--verbose", action="store_true", help="print each command as it runs")
    a = ap.parse_args()
    if a.self_test:
        self_test()
        return 0
    if a.quick and a.output == "docs/results.md":
        a.output = os.path.join(a.work, "results-quick.md")
        a.figures = os.path.join(a.work, "figures")
    import matplotlib
    matplotlib.use("Agg")
    if not os.path.isdir(os.path.join(ROOT, a.data, "objects")):
        print(f"study: no shared data at {a.data} (relative to {ROOT}); nothing to measure", file=sys.stderr)
        return 1
    parts = [p.strip() for p in a.parts.split(",") if p.strip()]
    s = Study(a)
    t0 = time.monotonic()
    load_start = os.getloadavg()[0]
    try:
        if not a.no_build:
            s.do_build()
        s.check_cli()
        for p in parts:
            fn = {"1": s.part1, "2": s.part2, "3": s.part3, "4": s.part4, "5": s.part5, "m": s.micro}.get(p)
            if fn is None:
                raise StudyError(f"--parts: unknown part '{p}' (1, 2, 3, 4, 5, m)")
            tp = time.monotonic()
            fn()
            s.part_seconds[p] = time.monotonic() - tp
            print(f"study: part {p} done in {s.part_seconds[p]:.0f} s ({(time.monotonic() - t0) / 60:.1f} min so far)",
                  file=sys.stderr, flush=True)
    except StudyError as e:
        print(f"study: error: {e}", file=sys.stderr)
        return 1
    total = time.monotonic() - t0
    out_path = os.path.join(ROOT, a.output)
    previous = None
    if a.update:
        if not os.path.isfile(out_path):
            print(f"study: error: --update: {a.output} does not exist", file=sys.stderr)
            return 1
        with open(out_path, encoding="utf-8") as f:
            previous = f.read()
    write_atomic(out_path, s.document(total, load_start, os.getloadavg()[0], parts, previous))
    write_atomic(os.path.join(ROOT, a.work, "results.json"), json.dumps(s.results, indent=1, default=str))
    print(f"study: wrote {a.output} in {total / 60:.1f} min", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
