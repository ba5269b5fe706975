#!/usr/bin/env python3
"""The report and the viewer in a real browser (ctest label `browser`; docs/viewer.md, "Tests").

Runs a small `graspmap design` (two 2F-85 apertures on an analytic box and cylinder, coarse grid)
and `graspmap view` on one of its maps, then opens both pages in Debian's headless chromium
through playwright-core (web/test/check_page.mjs) and asserts: no console errors, no page errors,
no request leaving the page (it works offline), a 3D canvas that is not blank (its screenshot has
non-background pixels), and, in the report, one scene per design in the design selector.
Exits 77 (ctest: skipped) with a message when chromium, node, web/node_modules or the build's
viewer bundle is absent.

  tests/browser/run.py --cli build/graspmap [--keep DIR]
"""

import argparse
import json
import math
import pathlib
import shutil
import subprocess
import sys
import tempfile

SOURCE = pathlib.Path(__file__).resolve().parents[2]
CHROMIUM = pathlib.Path("/usr/bin/chromium")
SKIP = 77


def skip(why):
    print(f"SKIPPED: {why}")
    sys.exit(SKIP)


def box_cloud(size, spacing):
    """Points and outward normals on the faces of a box centred at the origin ("x y z nx ny nz")."""
    rows = []
    half = [s / 2 for s in size]
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        nu, nv = max(2, round(size[u] / spacing)), max(2, round(size[v] / spacing))
        for side in (-1, 1):
            for i in range(nu + 1):
                for j in range(nv + 1):
                    p = [0.0, 0.0, 0.0]
                    n = [0.0, 0.0, 0.0]
                    p[axis], n[axis] = side * half[axis], float(side)
                    p[u] = -half[u] + size[u] * i / nu
                    p[v] = -half[v] + size[v] * j / nv
                    rows.append(p + n)
    return rows


def cylinder_cloud(radius, height, spacing):
    rows = []
    around = max(8, round(2 * math.pi * radius / spacing))
    for k in range(round(height / spacing) + 1):
        z = -height / 2 + height * k / round(height / spacing)
        for a in range(around):
            t = 2 * math.pi * a / around
            rows.append([radius * math.cos(t), radius * math.sin(t), z, math.cos(t), math.sin(t), 0.0])
    rings = max(1, round(radius / spacing))
    for side in (-1, 1):
        rows.append([0.0, 0.0, side * height / 2, 0.0, 0.0, float(side)])
        for r in range(1, rings + 1):
            rr = radius * r / rings
            n = max(6, round(2 * math.pi * rr / spacing))
            for a in range(n):
                t = 2 * math.pi * a / n
                rows.append([rr * math.cos(t), rr * math.sin(t), side * height / 2, 0.0, 0.0, float(side)])
    return rows


def write_xyz(path, rows):
    path.write_text("".join(" ".join(f"{v:.6f}" for v in r) + "\n" for r in rows))


def run(cmd, **kw):
    done = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=600, **kw)
    if done.returncode != 0:
        print(f"FAILED: {' '.join(map(str, cmd))} -> {done.returncode}\n{done.stdout}\n{done.stderr}")
        sys.exit(1)
    return done


def check_page(node, page, screenshot, expect_designs):
    done = run([node, SOURCE / "web" / "test" / "check_page.mjs", page, screenshot])
    result = json.loads(done.stdout.strip().splitlines()[-1])
    print(f"{page.name}: {json.dumps(result)}")
    problems = []
    if result["console_errors"]:
        problems.append(f"console errors: {result['console_errors']}")
    if result["page_errors"]:
        problems.append(f"page errors: {result['page_errors']}")
    if result["requests_outside"]:
        problems.append(f"requests outside the page (must work offline): {result['requests_outside']}")
    if result.get("no_viewer_note"):
        problems.append("the page says it has no 3D view")
    pixels = result.get("non_background_pixels")
    if not pixels or pixels["count"] < 0.002 * pixels["of"]:
        problems.append(f"the 3D canvas is blank: {pixels}")
    if not screenshot.is_file() or screenshot.stat().st_size == 0:
        problems.append("no screenshot")
    shown = result.get("scenes_shown", [])
    if expect_designs and len(set(shown)) != expect_designs:
        problems.append(f"expected {expect_designs} designs' scenes in the selector, got {shown}")
    return problems


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--keep", help="write the pages and screenshots here and keep them")
    args = parser.parse_args()
    node = shutil.which("node") or shutil.which("nodejs")
    if not CHROMIUM.exists():
        skip("/usr/bin/chromium is absent (Debian: apt-get install chromium; scripts/setup.sh installs it)")
    if not node:
        skip("node is absent (Debian: nodejs)")
    if not (SOURCE / "web" / "node_modules" / "playwright-core").is_dir():
        skip("web/node_modules/playwright-core is absent (run `npm ci` in web/; scripts/setup.sh does)")
    if args.keep:
        pathlib.Path(args.keep).mkdir(parents=True, exist_ok=True)
        status = check_pages(pathlib.Path(args.keep), node, args.cli)
        print(f"pages and screenshots kept in {args.keep}")
        return status
    with tempfile.TemporaryDirectory(prefix="graspmap-browser-") as folder:
        return check_pages(pathlib.Path(folder), node, args.cli)


def check_pages(folder, node, cli):
    """The study and the map view in `folder`, both pages checked; 0 when they pass."""
    (folder / "objects").mkdir(exist_ok=True)
    write_xyz(folder / "objects" / "box.xyz", box_cloud([0.05, 0.04, 0.07], 0.004))
    write_xyz(folder / "objects" / "cylinder.xyz", cylinder_cloud(0.025, 0.08, 0.004))
    (folder / "study.yaml").write_text(
        "base: robotiq-2f85\nsweep:\n  max_aperture: [0.07, 0.085]\nobjects:\n  - objects/*.xyz\n"
        "map: {resolution: 0.012, orientations: 72, threads: 2}\nmetrics: {grade: 0.3, k: 5}\n")
    out = folder / "out"
    run([cli, "design", folder / "study.yaml", "-o", out, "-q"])
    summary = json.loads((out / "summary.json").read_text())
    first_map = out / summary["designs"][0]["objects"][0]["map"]
    view = subprocess.run([str(cli), "view", str(first_map), "-o", str(folder / "view.html"), "-n", "20"],
                          capture_output=True, text=True)
    if view.returncode != 0 and "has no 3D viewer" in view.stderr:
        skip("this build has no viewer bundle (" + view.stderr.strip() + ")")
    if view.returncode != 0:
        print(f"FAILED: graspmap view -> {view.returncode}\n{view.stderr}")
        return 1
    problems = check_page(node, out / "report.html", folder / "report.png", len(summary["designs"]))
    problems += [f"view.html: {p}" for p in check_page(node, folder / "view.html", folder / "view.png", 0)]
    for p in problems:
        print(f"FAILED: {p}")
    if not problems:
        print("ok: report.html and view.html pass in headless chromium")
    return 1 if problems else 0

if __name__ == "__main__":
    sys.exit(main())
