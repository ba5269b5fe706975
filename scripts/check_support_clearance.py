#!/usr/bin/env python3
"""Independent check of the support plane (docs/map-builder.md, "Support"), from the gripper file
and the map alone: for each map's best K cells, the lowest corner of the open gripper (palm, pads,
links, built here from docs/gripper.md's finger geometry) and of its approach corridor (swept back
along -approach by the map's approach_clearance) above the map's support plane, and the cells'
push. Prints one line per map and exits 1 if any cell comes within the collision margin.

Usage: /usr/bin/python3 scripts/check_support_clearance.py MAP.h5 [MAP.h5 ...] [--top 100]
       [--plane nx,ny,nz,offset --clearance C]   (judge a map without a support against a plane,
                                                  input frame, e.g. a mesh's z = 0: 0,0,1,0)
"""
import argparse
import itertools
import sys

import numpy as np

import graspmap as gm


def corners(lo, hi):
    return np.array([[x, y, z] for x, y, z in itertools.product(*zip(lo, hi))])


def open_gripper_corners(gripper):
    """Corners of the palm and of each finger's pad and link boxes (wrist frame, open)."""
    palm = gripper.palm
    out = [corners(palm.center - palm.size / 2, palm.center + palm.size / 2)]
    for f in gripper.fingers:
        u = np.asarray(f.closing, float) / np.linalg.norm(f.closing)
        w = np.array([0.0, 0.0, 1.0])
        v = np.cross(w, u)
        c = np.asarray(f.pad_center, float)
        # pad: u in [-thickness, 0], v +-width/2, w +-height/2 around the contact-face centre
        pad = corners([-f.pad_thickness, -f.pad_width / 2, -f.pad_height / 2], [0, f.pad_width / 2, f.pad_height / 2])
        # link: from the palm face (z = 0) up to the pad's lower edge, link_width wide
        half = (f.link_width if f.link_width > 0 else f.pad_width) / 2
        link = corners([-f.pad_thickness, -half, -c[2]], [0, half, -f.pad_height / 2])
        for local in (pad, link):
            out.append(c + local[:, :1] * u + local[:, 1:2] * v + local[:, 2:3] * w)
    return np.vstack(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("maps", nargs="+")
    ap.add_argument("--top", type=int, default=100)
    ap.add_argument("--plane", help="nx,ny,nz,offset in the input frame, for maps without a support")
    ap.add_argument("--clearance", type=float, default=0.05, help="corridor length with --plane (m)")
    args = ap.parse_args()
    bad = 0
    for path in args.maps:
        m = gm.read_map(path)
        if args.plane:  # input frame -> object frame
            a = np.array([float(x) for x in args.plane.split(",")])
            T = np.asarray(m.input_from_object)
            n_in, d_in = a[:3] / np.linalg.norm(a[:3]), a[3] / np.linalg.norm(a[:3])
            n, d = T[:3, :3].T @ n_in, d_in + n_in @ T[:3, 3]
            back = args.clearance
        elif m.support is None:
            print(f"{path}: no support plane (give --plane to judge it against one)")
            continue
        else:
            n, d = np.asarray(m.support.normal), m.support.offset
            back = m.parameters["approach_clearance"]
        gripper = gm.parse_gripper(m.gripper_yaml, path)
        pts = open_gripper_corners(gripper)
        margin = m.parameters["collision_margin"]
        best = gm.best_cells(m, args.top)
        if not best:
            print(f"{path}: no graspable cells")
            continue
        lowest, lowest_corridor, pushes = np.inf, np.inf, []
        for c in best:
            R = c.pose[:3, :3]
            world = pts @ R.T + c.pose[:3, 3]
            h = world @ n + d
            descent = back * max(0.0, float(R[:, 2] @ n))  # backing out along -approach
            lowest = min(lowest, h.min())
            lowest_corridor = min(lowest_corridor, h.min() - descent)
            pushes.append(c.measures[gm.measure_index("push")])
        ok = lowest_corridor > margin - 1e-12
        bad += not ok
        top10 = np.array(pushes[:10]) * 1000
        print(f"{path}: {len(best)} best cells; lowest gripper corner {1000 * lowest:.1f} mm, corridor "
              f"{1000 * lowest_corridor:.1f} mm above the support (margin {1000 * margin:.1f} mm): "
              f"{'ok' if ok else 'THROUGH THE SUPPORT'}; top-10 push max {np.max(top10):.1f} mm")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
