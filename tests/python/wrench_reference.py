"""Independent reference implementation of graspmap's wrench-space conventions.

Written from the specification in docs/measures.md ("Wrench-space measures"), with numpy and
scipy.spatial.ConvexHull only, and deliberately by a different route than the C++ code:
  * the grasp matrix G is built explicitly and its singular values come from numpy's SVD;
  * the Linf wrench space is the hull of the FULL Minkowski sum ((m+1)^k points, no pruning);
  * flatness is judged from the SVD of the centred wrench matrix.

Conventions (docs/measures.md):
  inward unit normal n; t = normalize(n x a), a = (1,0,0) if |n_x| < 0.9 else (0,1,0); b = n x t
  cone edges f_j = n + mu (cos(2 pi j/m) t + sin(2 pi j/m) b), j = 0..m-1
  wrench w = [f ; (p - c) x f / rho]
  L1 space = conv(all w); Linf space = conv(sum over contacts of {0, w_1..w_m})
  flat set: sigma_6 <= 1e-6 sigma_1 of the centred 6 x N matrix -> no hull (volume 0, no closure)
  force closure: every facet offset < -1e-10 (origin strictly inside the L1 hull)
  epsilon: min over facets of -offset (0 without force closure)
  G = [I3 ; [(p_i - c)/rho]x] (6 x 3k); its 6 singular values (zeros when 3k < 6)
"""
import itertools

import numpy as np
from scipy.spatial import ConvexHull
from scipy.spatial import QhullError

FLAT_RATIO = 1e-6
INSIDE_TOLERANCE = 1e-10


def tangent_basis(n):
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t = np.cross(n, a)
    t = t / np.linalg.norm(t)
    b = np.cross(n, t)
    return t, b


def primitive_wrenches(position, normal, friction, cone_edges, center, torque_scale):
    """The m primitive wrenches of one contact, as an (m, 6) array."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    p = np.asarray(position, dtype=float)
    c = np.asarray(center, dtype=float)
    t, b = tangent_basis(n)
    rows = []
    for j in range(cone_edges):
        ang = 2.0 * np.pi * j / cone_edges
        f = n + friction * (np.cos(ang) * t + np.sin(ang) * b)
        tau = np.cross(p - c, f) / torque_scale
        rows.append(np.concatenate([f, tau]))
    return np.array(rows)


def is_flat(points):
    if points.shape[0] < 7:
        return True
    centred = points - points.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    return not (s[-1] > FLAT_RATIO * s[0]) if len(s) == 6 else True


def hull_facts(points):
    """(offsets, volume) of the hull, or None for a flat set / Qhull failure."""
    if is_flat(points):
        return None
    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    return hull.equations[:, -1], hull.volume


def grasp_matrix(positions, center, torque_scale):
    blocks = []
    for p in positions:
        r = (np.asarray(p, dtype=float) - np.asarray(center, dtype=float)) / torque_scale
        skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        blocks.append(np.vstack([np.eye(3), skew]))
    return np.hstack(blocks)


def measures(positions, normals, friction=0.5, cone_edges=8, center=None, torque_scale=None,
             linf=True):
    """Every wrench measure, as a dict under the names graspmap prints."""
    positions = [np.asarray(p, dtype=float) for p in positions]
    if center is None:
        center = np.mean(positions, axis=0)
    center = np.asarray(center, dtype=float)
    if torque_scale is None:
        torque_scale = max(np.linalg.norm(p - center) for p in positions)
        if torque_scale < 1e-12:
            torque_scale = 1.0

    G = grasp_matrix(positions, center, torque_scale)
    sv = np.linalg.svd(G, compute_uv=False)
    sv = np.concatenate([sv, np.zeros(6 - len(sv))]) if len(sv) < 6 else sv
    smax, smin = sv.max(), sv.min()
    if smin <= 1e-12 * smax:
        smin = 0.0
    out = {
        "force_closure": False,
        "epsilon_l1": 0.0,
        "epsilon_linf": 0.0,
        "gws_volume_l1": 0.0,
        "min_singular_value": float(smin),
        "isotropy": float(smin / smax) if smax > 0 else 0.0,
    }

    per_contact = [primitive_wrenches(p, n, friction, cone_edges, center, torque_scale)
                   for p, n in zip(positions, normals)]
    l1 = np.vstack(per_contact)
    facts = hull_facts(l1)
    if facts is None:
        return out
    offsets, volume = facts
    out["gws_volume_l1"] = float(volume)
    out["force_closure"] = bool(np.all(offsets < -INSIDE_TOLERANCE))
    if not out["force_closure"]:
        return out
    out["epsilon_l1"] = float(np.min(-offsets))

    if linf:
        choices = [np.vstack([np.zeros(6), w]) for w in per_contact]
        pts = np.array([np.sum(combo, axis=0) for combo in itertools.product(*choices)])
        facts = hull_facts(pts)
        if facts is not None and np.all(facts[0] < -INSIDE_TOLERANCE):
            out["epsilon_linf"] = float(np.min(-facts[0]))
    return out
