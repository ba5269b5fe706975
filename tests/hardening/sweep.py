#!/usr/bin/env python3
"""Bad-input sweep of the graspmap command line (issue 14, docs/development.md "Bad input").

Generates several hundred bad inputs of every class (clouds, meshes, gripper files, grade weights,
maps, options, special files, outputs), runs the CLI on each under a time and memory bound, and
checks that every one ends with a non-zero exit code (1 input error, 2 usage error; never a
signal), exactly one error line on stderr, that line naming the file or option at fault, and
nothing else on stderr but warnings. A few good inputs run too, so a CLI that refuses everything
fails the sweep.

    /usr/bin/python3 tests/hardening/sweep.py --cli build/graspmap [--keep DIR] [-k SUBSTRING] [-v]

Exit 0 when every case passes; otherwise each failing case is listed with its command and stderr.
Needs numpy and h5py (Debian's /usr/bin/python3).
"""
import argparse
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sweep_inputs as gen  # noqa: E402  (the generators of the bad inputs)

TIME_LIMIT_S = 30
MEMORY_LIMIT = 4 << 30  # address space per case


class Case:
    def __init__(self, name, args, names, good=False, warn=False, stdin=None):
        self.name = name        # unique, "class/what"
        self.args = args        # argv after the CLI
        self.names = names      # the error line must contain one of these (file base name, option, field)
        self.good = good        # a good input: exit 0 expected
        self.warn = warn        # a doubtful input: exit 0 and one warning line naming it
        self.stdin = stdin


def limit_resources():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run_case(cli, case, cwd, use_limits):
    t0 = time.monotonic()
    try:
        p = subprocess.run([cli] + case.args, cwd=cwd, capture_output=True, text=True, errors="replace",
                           timeout=TIME_LIMIT_S, stdin=subprocess.DEVNULL,
                           preexec_fn=limit_resources if use_limits else None)
    except subprocess.TimeoutExpired:
        return f"no answer within {TIME_LIMIT_S} s (hang)", "", time.monotonic() - t0
    seconds = time.monotonic() - t0
    err_lines = [l for l in p.stderr.splitlines() if l.strip()]
    if case.warn:
        warnings = [l for l in err_lines if l.startswith("graspmap: warning:")]
        if p.returncode != 0:
            return f"exit {p.returncode} where a warning was expected", p.stderr, seconds
        if not warnings or not all(any(n in l for l in warnings) for n in case.names):
            return f"no warning naming {case.names}", p.stderr, seconds
        return None, p.stderr, seconds
    if case.good:
        return (None if p.returncode == 0 else f"good input refused (exit {p.returncode})"), p.stderr, seconds
    if p.returncode < 0:
        return f"killed by signal {signal.Signals(-p.returncode).name}", p.stderr, seconds
    if p.returncode == 0:
        return "exit 0 on bad input", p.stderr, seconds
    if p.returncode not in (1, 2):
        return f"exit {p.returncode} (expected 1 or 2)", p.stderr, seconds
    errors = [l for l in err_lines if l.startswith("graspmap: error:") or l.startswith("graspmap: usage error:")]
    others = [l for l in err_lines if l not in errors and not l.startswith("graspmap: warning:")]
    if len(errors) != 1:
        return f"{len(errors)} error lines (expected 1)", p.stderr, seconds
    if others:
        return "stderr has lines that are neither the error nor warnings", p.stderr, seconds
    if case.names and not any(n in errors[0] for n in case.names):
        return f"the error names none of {case.names}", p.stderr, seconds
    if "bad_alloc" in errors[0] or "std::" in errors[0]:
        return "the error is a bare C++ exception", p.stderr, seconds
    return None, p.stderr, seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", required=True, help="the graspmap executable")
    ap.add_argument("--keep", help="write the inputs into this folder and keep them")
    ap.add_argument("-k", dest="select", help="only cases whose name contains this")
    ap.add_argument("-v", action="store_true", help="print every case")
    ap.add_argument("--no-limits", action="store_true", help="no memory limit (sanitizer builds)")
    a = ap.parse_args()
    cli = os.path.abspath(a.cli)
    work = a.keep or tempfile.mkdtemp(prefix="graspmap-sweep-")
    os.makedirs(work, exist_ok=True)
    try:
        t0 = time.monotonic()
        cases = gen.all_cases(Case, cli, work)
        names = [c.name for c in cases]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            sys.exit(f"sweep: duplicate case names: {sorted(dup)[:5]}")
        if a.select:
            cases = [c for c in cases if a.select in c.name]
        failures, by_class, slowest = [], {}, (0.0, "")
        for c in cases:
            problem, stderr, seconds = run_case(cli, c, work, not a.no_limits)
            cls = c.name.split("/")[0]
            ok_count, total = by_class.get(cls, (0, 0))
            by_class[cls] = (ok_count + (problem is None), total + 1)
            slowest = max(slowest, (seconds, c.name))
            if problem:
                failures.append((c, problem, stderr))
            if a.v:
                print(f"{'ok  ' if problem is None else 'FAIL'} {c.name}: {stderr.strip()[-160:]}")
        for c, problem, stderr in failures:
            print(f"FAIL {c.name}: {problem}\n  $ graspmap {' '.join(c.args)}\n  " +
                  "\n  ".join(stderr.strip().splitlines()[-4:]))
        bad = sum(1 for c in cases if not c.good and not c.warn)
        print("sweep: " + ", ".join(f"{k} {v[0]}/{v[1]}" for k, v in sorted(by_class.items())))
        print(f"sweep: {len(cases) - len(failures)}/{len(cases)} cases pass ({bad} bad inputs, "
              f"{len(cases) - bad} good or doubtful ones) in {time.monotonic() - t0:.0f} s; "
              f"slowest {slowest[0]:.1f} s ({slowest[1]})")
        return 1 if failures else 0
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
