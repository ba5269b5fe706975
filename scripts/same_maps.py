#!/usr/bin/env python3
"""Checks that two map files hold the same map bit for bit: every dataset and attribute except
the timings (metadata/timings), the map file's own name and the writing version.

usage: /usr/bin/python3 scripts/same_maps.py A.h5 B.h5 [C.h5 D.h5 ...]   (pairs)
Exit status 0 when every pair is the same, 1 otherwise (the first difference is printed).
Used to show that a refactoring changes no map (docs/layout.md)."""
import sys

import h5py
import numpy as np

SKIP = {"metadata/timings"}
SKIP_ATTRS = {"version"}


def items(f):
    out = {}

    def visit(name, obj):
        if any(name == s or name.startswith(s + "/") for s in SKIP):
            return
        if isinstance(obj, h5py.Dataset):
            out["dataset " + name] = obj[()]
        for k, v in obj.attrs.items():
            out[f"attribute {name}@{k}"] = v

    f.visititems(visit)
    for k, v in f.attrs.items():
        if k not in SKIP_ATTRS:
            out["attribute /@" + k] = v
    return out


def same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype == object or b.dtype == object:  # variable-length strings
            return a.shape == b.shape and a.tolist() == b.tolist()
        return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
    return a == b


def main(paths):
    if len(paths) < 2 or len(paths) % 2:
        print(__doc__, file=sys.stderr)
        return 2
    ok = True
    for pa, pb in zip(paths[::2], paths[1::2]):
        with h5py.File(pa, "r") as fa, h5py.File(pb, "r") as fb:
            ia, ib = items(fa), items(fb)
            diff = sorted(set(ia) ^ set(ib)) or [k for k in sorted(ia) if not same(ia[k], ib[k])]
            if diff:
                ok = False
                print(f"{pa} vs {pb}: differ in {diff[0]} ({len(diff)} items)")
            else:
                n = len(fa["cells/cell_id"])
                print(f"{pa} vs {pb}: same ({n} cells, {len(ia)} items)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
