"""The bad inputs of tests/hardening/sweep.py, by class. Each generator writes its files into the
work folder and returns Case objects: (name, argv, names the error must mention, good?)."""
import copy
import os
import shutil
import stat
import struct
import subprocess

import h5py
import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRIPPER = os.path.join(ROOT, "grippers", "robotiq-2f85.yaml")
WEIGHTS = os.path.join(ROOT, "config", "grade-weights.yaml")
CUTS = (0.0, 0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.995)  # truncation points, share of the file


# ---------------------------------------------------------------------------------------------
# Good inputs: a 40 x 50 x 60 mm box (points with outward normals) and its 12-triangle mesh.

def box_cloud(size=(0.04, 0.05, 0.06), step=0.0025):
    pts, nrm = [], []
    for ax in range(3):
        o = [i for i in range(3) if i != ax]
        for sign in (-1.0, 1.0):
            for u in np.arange(-size[o[0]] / 2 + step / 2, size[o[0]] / 2, step):
                for v in np.arange(-size[o[1]] / 2 + step / 2, size[o[1]] / 2, step):
                    p, n = [0.0] * 3, [0.0] * 3
                    p[ax], p[o[0]], p[o[1]], n[ax] = sign * size[ax] / 2, u, v, sign
                    pts.append(p)
                    nrm.append(n)
    return np.array(pts), np.array(nrm)


def box_mesh(size=(0.04, 0.05, 0.06)):
    h = np.array(size) / 2
    v = np.array([[x, y, z] for x in (-h[0], h[0]) for y in (-h[1], h[1]) for z in (-h[2], h[2])])
    f = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
         (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    return v, np.array(f)


def pcd_bytes(pts, nrm=None, data="ascii", header=None, dtype="F", size=4):
    fields = ["x", "y", "z"] + (["normal_x", "normal_y", "normal_z"] if nrm is not None else [])
    a = pts if nrm is None else np.hstack([pts, nrm])
    n = len(a)
    h = header or {}
    lines = ["# .PCD v0.7", "VERSION " + h.get("VERSION", "0.7"), "FIELDS " + h.get("FIELDS", " ".join(fields)),
             "SIZE " + h.get("SIZE", " ".join([str(size)] * len(fields))),
             "TYPE " + h.get("TYPE", " ".join([dtype] * len(fields))),
             "COUNT " + h.get("COUNT", " ".join(["1"] * len(fields))),
             "WIDTH " + h.get("WIDTH", str(n)), "HEIGHT " + h.get("HEIGHT", "1"),
             "POINTS " + h.get("POINTS", str(n)), "DATA " + h.get("DATA", data)]
    lines = [l for l in lines if not l.endswith(" DROP")]
    head = ("\n".join(lines) + "\n").encode()
    if data == "ascii":
        return head + "".join(" ".join(f"{x:.7g}" for x in row) + "\n" for row in a).encode()
    return head + a.astype("<f4" if size == 4 else "<f8").tobytes()


def ply_bytes(pts, nrm=None, fmt="ascii", count=None, props=None, faces=None, end_header=True):
    a = pts if nrm is None else np.hstack([pts, nrm])
    names = props or (["x", "y", "z"] + (["nx", "ny", "nz"] if nrm is not None else []))
    fmt_name = {"ascii": "ascii", "binary": "binary_little_endian"}[fmt]
    head = ["ply", f"format {fmt_name} 1.0", f"element vertex {len(a) if count is None else count}"]
    head += [f"property float {p}" for p in names]
    if faces is not None:
        head += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    if end_header:
        head.append("end_header")
    out = ("\n".join(head) + "\n").encode()
    if fmt == "ascii":
        out += "".join(" ".join(f"{x:.7g}" for x in row) + "\n" for row in a).encode()
        if faces is not None:
            out += "".join("3 " + " ".join(map(str, f)) + "\n" for f in faces).encode()
    else:
        out += a.astype("<f4").tobytes()
        if faces is not None:
            out += b"".join(struct.pack("<B3i", 3, *map(int, f)) for f in faces)
    return out


def xyz_bytes(pts, nrm=None):
    a = pts if nrm is None else np.hstack([pts, nrm])
    return "".join(" ".join(f"{x:.7g}" for x in row) + "\n" for row in a).encode()


def obj_bytes(v, f):
    return ("".join(f"v {a:.7g} {b:.7g} {c:.7g}\n" for a, b, c in v) +
            "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f)).encode()


def stl_binary(v, f, count=None):
    tris = [v[list(t)] for t in f]
    out = b"\0" * 80 + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        n = np.cross(t[1] - t[0], t[2] - t[0])
        n = n / np.linalg.norm(n)
        out += struct.pack("<12fH", *n, *t[0], *t[1], *t[2], 0)
    return out


def stl_ascii(v, f, end=True):
    s = "solid box\n"
    for t in f:
        p = v[list(t)]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        n = n / np.linalg.norm(n)
        s += f" facet normal {n[0]:g} {n[1]:g} {n[2]:g}\n  outer loop\n"
        s += "".join(f"   vertex {a:.7g} {b:.7g} {c:.7g}\n" for a, b, c in p)
        s += "  endloop\n endfacet\n"
    return (s + ("endsolid box\n" if end else "")).encode()


def off_bytes(v, f, header=None):
    head = header or f"OFF\n{len(v)} {len(f)} 0\n"
    return (head + "".join(f"{a:.7g} {b:.7g} {c:.7g}\n" for a, b, c in v) +
            "".join(f"3 {a} {b} {c}\n" for a, b, c in f)).encode()


class Writer:
    """Writes files into the work folder under unique names."""

    def __init__(self, work):
        self.work = work
        os.makedirs(os.path.join(work, "in"), exist_ok=True)
        os.makedirs(os.path.join(work, "out"), exist_ok=True)

    def put(self, name, data):
        path = os.path.join(self.work, "in", name)
        with open(path, "wb") as fh:
            fh.write(data)
        return path

    def out(self, name):
        return os.path.join(self.work, "out", name)


def truncations(data, mid_line=False):
    """(label, bytes) for each cut; with mid_line, each cut is moved to just after a line's first
    token, so that a format without a count (xyz) sees a short line, not a shorter file."""
    for share in CUTS:
        at = int(len(data) * share)
        if mid_line:
            nl = data.rfind(b"\n", 0, at) + 1
            sp = data.find(b" ", nl)
            at = sp + 1 if sp >= 0 else at
        yield f"cut{share:g}", data[:at]


# ---------------------------------------------------------------------------------------------
# The classes.

def cloud_cases(Case, w):
    cases = []
    pts, nrm = box_cloud()

    def compute(name, path, names=None, extra=()):
        base = os.path.basename(path)
        cases.append(Case(name, ["compute", path, "-q", "-o", w.out(base + ".h5"), *extra],
                          names if names is not None else [base]))

    # Good ones in every format.
    good = {"good.pcd": pcd_bytes(pts, nrm), "good_bin.pcd": pcd_bytes(pts, nrm, data="binary"),
            "good.ply": ply_bytes(pts, nrm), "good_bin.ply": ply_bytes(pts, nrm, fmt="binary"),
            "good.xyz": xyz_bytes(pts, nrm)}
    for name, data in good.items():
        path = w.put(name, data)
        cases.append(Case("good/" + name, ["compute", path, "-q", "-o", w.out(name + ".h5"),
                                           "--resolution", "0.01"], [], good=True))
    # Truncations.
    for name, data in good.items():
        for label, cut in truncations(data, mid_line=name.endswith(".xyz")):
            if name.startswith("good.pcd") and label == "cut0.995":
                continue  # an ascii PCD cut in its last line's number still parses: not detectable
            compute(f"cloud/truncated/{name}/{label}", w.put(f"trunc_{label}_{name}", cut))
    # PCD headers.
    n = str(len(pts))
    for data in ("ascii", "binary"):
        for label, h in {
            "no_x": {"FIELDS": "a y z normal_x normal_y normal_z"},
            "fields_short": {"FIELDS": "x y"},
            "size_count": {"SIZE": "4 4 4"},
            "type_bad": {"TYPE": "Q Q Q Q Q Q"},
            "size_3": {"SIZE": "3 3 3 3 3 3"},
            "count_0": {"COUNT": "0 0 0 0 0 0"},
            "width_neg": {"WIDTH": "-1"},
            "width_text": {"WIDTH": "many"},
            "width_huge": {"WIDTH": "1000000000000", "POINTS": "1000000000000"},
            "height_0": {"HEIGHT": "0"},
            "points_small": {"POINTS": str(len(pts) // 2), "WIDTH": str(len(pts) // 2)},
            "points_large": {"POINTS": str(len(pts) * 2), "WIDTH": str(len(pts) * 2)},
            "points_vs_wh": {"POINTS": str(len(pts) - 1)},
            "data_bad": {"DATA": "sideways"},
            "data_missing": {"DATA": "DROP"},
            "dup_fields": {"FIELDS": "x x z normal_x normal_y normal_z"},
        }.items():
            name = f"hdr_{label}_{data}.pcd"
            compute(f"cloud/pcd_header/{data}/{label}", w.put(name, pcd_bytes(pts, nrm, data=data, header=h)))
    # PLY headers.
    for fmt in ("ascii", "binary"):
        for label, kw in {"count_neg": dict(count=-1), "count_huge": dict(count=10 ** 12),
                          "count_large": dict(count=len(pts) * 2), "no_end": dict(end_header=False),
                          "no_x": dict(props=["a", "y", "z", "nx", "ny", "nz"])}.items():
            compute(f"cloud/ply_header/{fmt}/{label}", w.put(f"hdr_{label}_{fmt}.ply", ply_bytes(pts, nrm, fmt=fmt, **kw)))
        body = ply_bytes(pts, nrm, fmt=fmt)
        compute(f"cloud/ply_header/{fmt}/format_bad", w.put(f"hdr_fmt_{fmt}.ply", body.replace(b"format ", b"format x", 1)))
        compute(f"cloud/ply_header/{fmt}/type_bad", w.put(f"hdr_type_{fmt}.ply", body.replace(b"property float x", b"property quux x", 1)))
        compute(f"cloud/ply_header/{fmt}/magic", w.put(f"hdr_magic_{fmt}.ply", b"plx" + body[3:]))
    # Non-finite values. A point with a NaN or inf coordinate is an invalid measurement (no return,
    # out of range), dropped as PCL and Open3D drop it (make_cloud, docs/cli.md): a good input. A
    # cloud with nothing else is bad.
    for label, val in (("nan", np.nan), ("inf", np.inf), ("ninf", -np.inf)):
        bad = pts.copy()
        bad[5, 1] = val
        for ext, data in ((".ply", ply_bytes(bad, nrm)), ("_bin.ply", ply_bytes(bad, nrm, fmt="binary")),
                          (".xyz", xyz_bytes(bad, nrm)), (".pcd", pcd_bytes(bad, nrm, data="binary"))):
            path = w.put(f"val_{label}{ext}", data)
            cases.append(Case(f"good/value_{label}{ext}", ["compute", path, "-q", "-o", w.out(f"v_{label}{ext}.h5"),
                                                          "--resolution", "0.01"], [], good=True))
    allnan = np.full_like(pts, np.nan)
    compute("cloud/value/all_nan.pcd", w.put("val_all_nan.pcd", pcd_bytes(allnan, nrm, data="binary")))
    compute("cloud/value/text.xyz", w.put("val_text.xyz", b"0 0 0\n1 2 banana\n"))
    compute("cloud/value/binary_garbage.xyz", w.put("val_garbage.xyz", bytes(range(256)) * 20))
    # Degenerate and mis-scaled clouds.
    rng = np.random.default_rng(1)
    deg = {
        "empty": np.zeros((0, 3)), "one": pts[:1], "two": pts[:2], "three": pts[:3],
        "identical": np.tile([[0.01, 0.02, 0.03]], (2000, 1)),
        "collinear": np.outer(np.linspace(0, 0.1, 2000), [1.0, 0.5, 0.25]),
        "coplanar": np.c_[rng.uniform(-0.05, 0.05, (2000, 2)), np.zeros(2000)],
        "km_scale": pts * 1000.0, "mm_scale": pts * 1000.0 * 1.0001,
        "tiny": pts * 1e-5,
    }
    for label, p in deg.items():
        for ext in ("xyz", "pcd"):
            data = xyz_bytes(p) if ext == "xyz" else pcd_bytes(p, data="binary")
            path = w.put(f"deg_{label}.{ext}", data)
            if label == "coplanar":  # may be one face of a thin object: mapped, with a warning
                cases.append(Case(f"warn/coplanar.{ext}", ["compute", path, "-q", "-o", w.out(f"deg_{label}.{ext}.h5")],
                                  [os.path.basename(path), "plane"], warn=True))
            else:
                compute(f"cloud/degenerate/{label}.{ext}", path)
    utm = pts + np.array([4.5e5, 5.4e6, 120.0])  # UTM coordinates in float32 lose millimetres
    compute("cloud/degenerate/utm_float32.pcd", w.put("deg_utm.pcd", pcd_bytes(utm, data="binary")))
    compute("cloud/degenerate/utm_float32.ply", w.put("deg_utm.ply", ply_bytes(utm, fmt="binary")))
    # Unknown extension and empty files.
    compute("cloud/format/unknown_ext", w.put("cloud.abc", xyz_bytes(pts)))
    for ext in ("pcd", "ply", "xyz", "obj", "stl", "off"):
        compute(f"cloud/format/empty.{ext}", w.put(f"empty.{ext}", b""))
    return cases


def mesh_cases(Case, w):
    cases = []
    v, f = box_mesh()

    def compute(name, path):
        cases.append(Case(name, ["compute", path, "-q", "-o", w.out(os.path.basename(path) + ".h5")],
                          [os.path.basename(path)]))

    good = {"mesh.obj": obj_bytes(v, f), "mesh.stl": stl_binary(v, f), "mesh_ascii.stl": stl_ascii(v, f),
            "mesh.off": off_bytes(v, f), "mesh.ply": ply_bytes(v, faces=f)}
    for name, data in good.items():
        path = w.put(name, data)
        cases.append(Case("good/" + name, ["compute", path, "-q", "-o", w.out(name + ".h5"),
                                           "--resolution", "0.01"], [], good=True))
    for name in ("mesh.stl", "mesh_ascii.stl", "mesh.off", "mesh.ply"):
        for label, cut in truncations(good[name]):
            if name == "mesh.off" and label == "cut0.995":
                continue  # the last face's last digit: still a face
            compute(f"mesh/truncated/{name}/{label}", w.put(f"trunc_{label}_{name}", cut))
    compute("mesh/stl/no_endsolid", w.put("noend.stl", stl_ascii(v, f, end=False)))
    compute("mesh/stl/count_huge", w.put("count_huge.stl", stl_binary(v, f, count=2 ** 31)))
    compute("mesh/stl/count_large", w.put("count_large.stl", stl_binary(v, f, count=len(f) + 5)))
    compute("mesh/stl/count_zero", w.put("count_zero.stl", stl_binary(v, f, count=0)[:84]))
    nanv = v.copy()
    nanv[2, 1] = np.nan
    for label, data in {
        "obj_index_0": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
        "obj_index_high": obj_bytes(v, f) + b"f 1 2 99\n",
        "obj_index_neg": obj_bytes(v, f) + b"f -1 -2 -99\n",
        "obj_two_coords": b"v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        "obj_nan": obj_bytes(nanv, f),
        "obj_no_faces": b"v 0 0 0\nv 1 0 0\nv 0 1 0\n",
        "obj_face_two": obj_bytes(v, f) + b"f 1 2\n",
        "obj_text": b"v a b c\n",
        "off_magic": off_bytes(v, f, header=f"OFX\n{len(v)} {len(f)} 0\n"),
        "off_neg": off_bytes(v, f, header="OFF\n-8 12 0\n"),
        "off_huge": off_bytes(v, f, header="OFF\n100000000000 12 0\n"),
        "off_index": off_bytes(v, np.vstack([f, [[0, 1, 42]]])),
        "off_nan": off_bytes(nanv, f),
        "stl_nan": stl_binary(nanv, f),
        "ply_face_index": ply_bytes(v, faces=np.vstack([f, [[0, 1, 42]]])),
    }.items():
        ext = label.split("_")[0]
        compute(f"mesh/value/{label}", w.put(f"{label}.{ext}", data))
    return cases


def gripper_cases(Case, w, cloud):
    cases = []
    base = yaml.safe_load(open(GRIPPER))

    def compute(name, path, names):
        cases.append(Case(name, ["compute", cloud, "-q", "-g", path, "-o", w.out(os.path.basename(path) + ".h5")],
                          [os.path.basename(path)] + names))

    required = ["kind", "palm", "palm.width", "palm.depth", "palm.height", "max_aperture", "finger_length",
                "pad", "pad.width", "pad.height", "pad.thickness"]
    for key in required:
        g = copy.deepcopy(base)
        parts = key.split(".")
        del (g[parts[0]] if len(parts) == 2 else g)[parts[-1]]
        compute(f"gripper/missing/{key}", w.put(f"g_missing_{key}.yaml", yaml.safe_dump(g).encode()), [parts[-1]])

    leaves = []
    for k, val in base.items():
        if isinstance(val, dict):
            leaves += [(k, kk) for kk, vv in val.items() if isinstance(vv, (int, float))]
        elif isinstance(val, (int, float)) and k != "min_aperture":
            leaves.append((k,))
    for leaf in leaves:
        for label, val in (("nan", ".nan"), ("inf", ".inf"), ("neg", -1.0), ("huge", 1e308), ("text", "wide"),
                           ("zero", 0)):
            if label == "zero" and leaf[-1] in ("tcp_offset",):
                continue
            g = copy.deepcopy(base)
            holder = g if len(leaf) == 1 else g[leaf[0]]
            holder[leaf[-1]] = val
            text = yaml.safe_dump(g)
            if isinstance(val, str) and val.startswith("."):
                text = text.replace(f"'{val}'", val)
            name = "_".join(leaf)
            compute(f"gripper/value/{name}/{label}", w.put(f"g_{name}_{label}.yaml", text.encode()), [leaf[-1]])
    for label, val in (("neg", -0.01), ("above_max", 0.2), ("nan", ".nan")):
        g = copy.deepcopy(base)
        g["min_aperture"] = val
        compute(f"gripper/value/min_aperture/{label}", w.put(f"g_minap_{label}.yaml",
                yaml.safe_dump(g).replace("'.nan'", ".nan").encode()), ["min_aperture"])
    for label, val in (("kind", "telescopic"), ("closing", "sideways")):
        g = copy.deepcopy(base)
        g[label] = val
        compute(f"gripper/value/{label}/unknown", w.put(f"g_{label}_unknown.yaml", yaml.safe_dump(g).encode()), [label])
    text = open(GRIPPER, "rb").read()
    for label, cut in truncations(text):
        if label in ("cut0.9", "cut0.995"):
            continue  # the cut falls in the optional drive fields: still a gripper
        compute(f"gripper/truncated/{label}", w.put(f"g_trunc_{label}.yaml", cut), [])
    compute("gripper/format/list", w.put("g_list.yaml", b"- 1\n- 2\n"), [])
    compute("gripper/format/tabs", w.put("g_tabs.yaml", b"name: x\n\tkind: parallel\n"), [])
    compute("gripper/format/binary", w.put("g_binary.yaml", bytes(range(256))), [])
    cases.append(Case("gripper/name/unknown", ["compute", cloud, "-q", "-g", "nosuchgripper", "-o", w.out("g.h5")],
                      ["nosuchgripper"]))
    return cases


def weights_cases(Case, w, cloud):
    cases = []
    base = yaml.safe_load(open(WEIGHTS))
    items = list(base.items())

    def compute(name, path, names):
        cases.append(Case(name, ["compute", cloud, "-q", "--weights", path, "-o", w.out(os.path.basename(path) + ".h5")],
                          [os.path.basename(path)] + names))

    for key, _ in items[:8]:
        for label, val in (("nan", ".nan"), ("neg", -1.0), ("huge", 1e308), ("text", "heavy")):
            g = dict(base)
            g[key] = val
            text = yaml.safe_dump(g).replace("'.nan'", ".nan")
            compute(f"weights/{key}/{label}", w.put(f"w_{key}_{label}.yaml", text.encode()), [key])
    g = {k: 1e308 for k in base}
    compute("weights/sum_overflow", w.put("w_sum_overflow.yaml", yaml.safe_dump(g).encode()), [])
    g = {k: 0.0 for k in base}
    compute("weights/all_zero", w.put("w_all_zero.yaml", yaml.safe_dump(g).encode()), [])
    g = dict(base)
    g["wobble"] = 0.1
    compute("weights/unknown_name", w.put("w_unknown.yaml", yaml.safe_dump(g).encode()), ["wobble"])
    g = dict(base)
    g["epsilon_l1"] = 0.3
    compute("weights/wrench_without_flag", w.put("w_wrench.yaml", yaml.safe_dump(g).encode()), ["wrench"])
    compute("weights/format/list", w.put("w_list.yaml", b"- 1\n"), [])
    return cases


def map_cases(Case, w, cli, cloud):
    cases = []
    good = w.out("good_map.h5")
    subprocess.run([cli, "compute", cloud, "-q", "--resolution", "0.01", "-o", good], check=True,
                   capture_output=True)
    with h5py.File(good) as f:
        n = f["cells/cell_id"].shape[0]
    assert n > 10, "the good map has too few cells for the sweep"
    for cmd in (["info", good], ["best", good], ["compare", good, good]):
        cases.append(Case("good/map_" + cmd[0], cmd, [], good=True))

    def crafted(label, edit):
        path = os.path.join(w.work, "in", f"map_{label}.h5")
        shutil.copyfile(good, path)
        with h5py.File(path, "r+") as f:
            edit(f)
        return path

    def replace(f, name, data):
        attrs = dict(f[name].attrs)
        del f[name]
        d = f.create_dataset(name, data=data)
        for k, v in attrs.items():
            d.attrs[k] = v

    def column(col, value):
        def edit(f):
            names = [s.decode() if isinstance(s, bytes) else s for s in f["cells/measures"].attrs["names"]]
            m = f["cells/measures"][...]
            m[3, names.index(col)] = value
            replace(f, "cells/measures", m)
        return edit

    def dataset(name, fn):
        def edit(f):
            replace(f, name, fn(f[name][...]))
        return edit

    def setattr_(obj, key, value):
        def edit(f):
            f[obj].attrs[key] = value
        return edit

    def swap(a):
        a = a.copy()
        a[[2, 3]] = a[[3, 2]]
        return a

    def dup(a):
        a = a.copy()
        a[3] = a[2]
        return a

    def declared_rows(rows):
        def edit(f):
            for name in list(f["cells"].keys()):
                old = f["cells/" + name]
                shape = (rows,) + old.shape[1:]
                attrs = dict(old.attrs)
                dt = old.dtype
                del f["cells/" + name]
                d = f.create_dataset("cells/" + name, shape=shape, dtype=dt,
                                     chunks=(min(rows, 4096),) + old.shape[1:], compression="gzip")
                for k, v in attrs.items():
                    d.attrs[k] = v
        return edit

    def delete(name):
        def edit(f):
            del f[name]
        return edit

    def wrap_q(fn):
        return dataset("cells/quaternion", fn)

    edits = {
        "dims_overflow": setattr_("grid", "dims", np.array([2097152, 2097152, 4194304], dtype=np.int32)),
        "dims_zero": setattr_("grid", "dims", np.array([0, 27, 28], dtype=np.int32)),
        "dims_negative": setattr_("grid", "dims", np.array([26, -27, 28], dtype=np.int32)),
        "resolution_zero": setattr_("grid", "resolution", 0.0),
        "resolution_nan": setattr_("grid", "resolution", np.nan),
        "origin_nan": setattr_("grid", "origin", np.array([np.nan, 0.0, 0.0])),
        "orientation_count_bad": setattr_("grid", "orientation_count", 7),
        "orientation_count_zero": setattr_("grid", "orientation_count", 0),
        "grade_nan": column("grade", np.nan),
        "grade_inf": column("grade", np.inf),
        "grade_above_one": column("grade", 2.0),
        "grade_negative": column("grade", -0.5),
        "support_nan": column("support", np.inf),
        "position_nan": dataset("cells/position", lambda a: np.where(np.arange(a.size).reshape(a.shape) == 4, np.nan, a)),
        "quaternion_zero": wrap_q(lambda a: np.vstack([a[:2], np.zeros((1, 4)), a[3:]])),
        "quaternion_long": wrap_q(lambda a: np.vstack([a[:2], 2 * a[2:3], a[3:]])),
        "cell_id_unsorted": dataset("cells/cell_id", swap),
        "cell_id_duplicate": dataset("cells/cell_id", dup),
        "cell_id_negative": dataset("cells/cell_id", lambda a: np.r_[-5, a[1:]]),
        "cell_id_out_of_grid": dataset("cells/cell_id", lambda a: np.r_[a[:-1], 10 ** 12]),
        "voxel_mismatch": dataset("cells/voxel", lambda a: np.r_[a[:1] + 1, a[1:]]),
        "orientation_out_of_range": dataset("cells/orientation", lambda a: np.r_[a[:1] * 0 + 500, a[1:]].astype(a.dtype)),
        "finger_support_negative": dataset("cells/finger_support", lambda a: -a),
        "rows_mismatch": dataset("cells/position", lambda a: a[:-1]),
        "measures_short": dataset("cells/measures", lambda a: a[:, :3]),
        "missing_cell_id": delete("cells/cell_id"),
        "missing_measures": delete("cells/measures"),
        "missing_quaternion": delete("cells/quaternion"),
        "missing_grid": delete("grid"),
        "missing_orientations": delete("grid/orientations"),
        "orientations_shape": dataset("grid/orientations", lambda a: a[:, :3]),
        "counts_negative": setattr_("metadata/counts", "cells_graspable", -3),
        "method_unknown": setattr_("/", "method", "sideways"),
        "observation_unknown": setattr_("/", "observation", "glimpsed"),
        "format_version": setattr_("/", "format_version", 99),
        "format_name": setattr_("/", "format", "not-a-map"),
        "input_from_object_nan": dataset("metadata/input_from_object", lambda a: a * np.nan),
        "support_plane_bad": setattr_("/", "support_plane", np.array([0.0, 0.0, 0.0, 0.1])),
        "declared_2e26_rows": declared_rows(2 ** 26),
    }
    paths = {label: crafted(label, e) for label, e in edits.items()}
    data = open(good, "rb").read()
    for label, cut in truncations(data):
        paths["truncated_" + label] = w.put(f"map_trunc_{label}.h5", cut)
    paths["text_file"] = w.put("map_text.h5", b"this is not a map\n")
    # `view` reads maps too, in builds that have the viewer (without it every run is that one error).
    with_viewer = subprocess.run([cli, "view", good, "-o", w.out("good_view.html"), "-q"],
                                 capture_output=True).returncode == 0
    if with_viewer:
        cases.append(Case("good/map_view", ["view", good, "-o", w.out("good_view.html")], [], good=True))
    for label, path in paths.items():
        if with_viewer:
            cases.append(Case(f"map/view/{label}", ["view", path, "-o", w.out("view_" + os.path.basename(path) + ".html")],
                              [os.path.basename(path)]))
        base = os.path.basename(path)
        cases.append(Case(f"map/info/{label}", ["info", path], [base]))
        cases.append(Case(f"map/best/{label}", ["best", path, "-k", "3"], [base]))
        cases.append(Case(f"map/compare/{label}", ["compare", good, path], [base]))
        cases.append(Case(f"map/reference/{label}", ["compute", cloud, "-q", "--reference", path, "-o",
                                                     w.out("ref_" + base)], [base]))
    return cases


def option_cases(Case, w, cli, cloud, mesh, good_map):
    cases = []

    def numeric_options(sub):
        help_text = subprocess.run([cli, sub, "--help"], capture_output=True, text=True).stdout
        opts = []
        for line in help_text.splitlines():
            parts = line.split()
            if not parts or not parts[0].startswith("-"):
                continue
            flag = parts[0].split(",")[-1]
            kind = parts[1] if len(parts) > 1 else ""
            if flag.startswith("-") and flag != "-h" and (kind.startswith("FLOAT") or kind.startswith("INT") or kind.startswith("UINT")):
                opts.append((flag, kind))
        return opts

    commands = {
        "compute": ["compute", cloud, "-q", "-o", w.out("opt.h5")],
        "validate": ["validate", good_map, "--object", cloud, "-q", "-o", w.out("validate_out")],
        "scan": ["scan", mesh, "-o", w.out("opt.pcd")],
        "best": ["best", good_map],
        "info": ["info", good_map],
    }
    for sub, argv in commands.items():
        opts = numeric_options(sub)
        assert opts, f"no numeric options found in '{sub} --help'"
        for flag, kind in opts:
            for label, value in (("nan", "nan"), ("text", "abc"), ("neg_huge", "-1e300")):
                if label == "neg_huge" and flag in ("--collision-margin",):
                    value = "-1"
                cases.append(Case(f"option/{sub}/{flag}/{label}", argv + [flag, value], [flag]))
    for flag in ("--pick", "--viewpoint", "--up"):
        for label, value in (("short", "1,2"), ("text", "a,b,c"), ("nan", "nan,0,0"), ("long", "1,2,3,4")):
            extra = ["--segment"] if flag == "--pick" else []
            cases.append(Case(f"option/compute/{flag}/{label}", commands["compute"] + extra + [flag, value], [flag]))
    cases.append(Case("option/compute/--up/zero", commands["compute"] + ["--up", "0,0,0"], ["--up"]))
    for label, value in (("word", "floor"), ("z_text", "z=high"), ("plane_short", "plane=0,0,1"),
                         ("plane_zero", "plane=0,0,0,1"), ("plane_nan", "plane=nan,0,1,0")):
        cases.append(Case(f"option/compute/--support/{label}", commands["compute"] + ["--support", value], ["--support"]))
    for flag in ("--direction", "--target"):
        for label, value in (("short", "1,2"), ("nan", "nan,0,0"), ("zero", "0,0,0")):
            if flag == "--target" and label == "zero":
                continue  # the origin is a fine target
            cases.append(Case(f"option/scan/{flag}/{label}", commands["scan"] + [flag, value], [flag]))
    cases.append(Case("option/compute/resolution_tiny", commands["compute"] + ["--resolution", "1e-7"],
                      ["--resolution", os.path.basename(cloud)]))
    cases.append(Case("option/compute/orientations_invalid", commands["compute"] + ["--orientations", "5"],
                      ["--orientations", "orientation"]))
    cases.append(Case("option/compute/method", commands["compute"] + ["--method", "sideways"], ["--method"]))
    cases.append(Case("option/compute/frame", commands["compute"] + ["--frame", "sideways"], ["--frame"]))
    cases.append(Case("option/compute/unknown_flag", commands["compute"] + ["--frobnicate"], ["--frobnicate"]))
    cases.append(Case("option/unknown_subcommand", ["frobnicate"], ["frobnicate"]))
    cases.append(Case("option/no_subcommand", [], ["subcommand"]))
    cases.append(Case("option/compute/missing_input", ["compute"], ["INPUT"]))
    return cases


def special_file_cases(Case, w, cloud, good_map, contacts):
    cases = []
    fifo = os.path.join(w.work, "in", "a_fifo")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    folder = os.path.join(w.work, "in", "a_folder.pcd")
    os.makedirs(folder, exist_ok=True)
    specials = {"dev_zero": "/dev/zero", "dev_urandom": "/dev/urandom", "fifo": fifo, "folder": folder,
                "missing": os.path.join(w.work, "in", "missing.pcd"), "empty": w.put("special_empty.pcd", b"")}
    roles = {
        "compute_input": lambda p: ["compute", p, "-q", "-o", w.out("special.h5")],
        "gripper": lambda p: ["compute", cloud, "-q", "-g", p, "-o", w.out("special.h5")],
        "weights": lambda p: ["compute", cloud, "-q", "--weights", p, "-o", w.out("special.h5")],
        "info_map": lambda p: ["info", p],
        "compare_b": lambda p: ["compare", good_map, p],
        "reference": lambda p: ["compute", cloud, "-q", "--reference", p, "-o", w.out("special.h5")],
        "validate_object": lambda p: ["validate", good_map, "--object", p, "-q", "-o", w.out("special_v")],
        "scan_mesh": lambda p: ["scan", p, "-o", w.out("special.pcd")],
        "quality": lambda p: ["quality", p],
    }
    for role, argv in roles.items():
        for label, path in specials.items():
            names = [os.path.basename(path)]
            cases.append(Case(f"special/{role}/{label}", argv(path), names))
    return cases


def output_cases(Case, w, cloud, mesh):
    cases = []
    inp = w.put("output_input.xyz", open(cloud, "rb").read())
    fifo = os.path.join(w.work, "out", "out_fifo")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    folder = os.path.join(w.work, "out", "a_folder")
    os.makedirs(folder, exist_ok=True)
    # Device nodes of our own (never the system's: a CLI that replaces its target would destroy
    # them); without the right to make them, those cases are left out.
    devices = {}
    for label, minor in (("dev_full", 7), ("dev_null", 3)):
        node = os.path.join(w.work, "out", label)
        try:
            if not os.path.exists(node):
                os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, minor))
            devices[label] = node
        except OSError:
            pass
    targets = {**devices, "fifo": fifo, "folder": folder,
               "missing_dir": os.path.join(w.work, "out", "no_such_dir", "m.h5"), "empty": "",
               "the_input": inp}
    for label, target in targets.items():
        names = [os.path.basename(target) or "output"] + ([os.path.basename(os.path.dirname(target))] if label == "missing_dir" else [])
        cases.append(Case(f"output/compute/{label}", ["compute", inp, "-q", "-o", target], names))
    for label in [l for l in ("dev_full", "folder", "missing_dir", "fifo") if l in targets]:
        t = targets[label]
        names = [os.path.basename(t)] + ([os.path.basename(os.path.dirname(t))] if label == "missing_dir" else [])
        cases.append(Case(f"output/scan/{label}", ["scan", mesh, "-o", t], names))
    mesh_copy = w.put("output_mesh.obj", open(mesh, "rb").read())
    cases.append(Case("output/scan/the_input", ["scan", mesh_copy, "-o", mesh_copy], ["output_mesh.obj"]))
    return cases


def quality_cases(Case, w):
    cases = []
    good = {"contacts": [{"position": [0.02, 0, 0], "normal": [-1, 0, 0]},
                         {"position": [-0.02, 0, 0], "normal": [1, 0, 0]}]}
    import json
    path = w.put("contacts.json", json.dumps(good).encode())
    cases.append(Case("good/quality", ["quality", path], [], good=True))
    for label, text in {
        "garbage": "{not json", "empty": "", "no_contacts": "{}", "contacts_not_list": '{"contacts": 3}',
        "no_normal": '{"contacts": [{"position": [0,0,0]}]}',
        "nan": '{"contacts": [{"position": [NaN,0,0], "normal": [1,0,0]}]}',
        "short_position": '{"contacts": [{"position": [0,0], "normal": [1,0,0]}]}',
        "zero_normal": '{"contacts": [{"position": [0,0,0], "normal": [0,0,0]}, {"position": [1,0,0], "normal": [1,0,0]}]}',
        "huge": '{"contacts": [{"position": [1e308,0,0], "normal": [1,0,0]}, {"position": [-1e308,0,0], "normal": [1,0,0]}]}',
    }.items():
        p = w.put(f"q_{label}.json", text.encode())
        cases.append(Case(f"quality/{label}", ["quality", p], [os.path.basename(p)]))
    return cases, path


def design_cases(Case, w, cloud):
    """`graspmap design` files (docs/design.md): each bad one fails before any map, naming the
    file and the field."""
    cases = []
    objects = f"objects: [{cloud}]\n"
    coarse = "map: {resolution: 0.01, orientations: 72}\n"
    good = w.put("d_good.yaml", ("grippers: [robotiq-2f85]\n" + objects + coarse).encode())
    cases.append(Case("good/design", ["design", good, "-q", "-o", w.out("design_good")], [], good=True))
    for label, text, field in (
        ("unknown_key", "grippers: [robotiq-2f85]\n" + objects + "colour: red\n", "colour"),
        ("unknown_map_key", "grippers: [robotiq-2f85]\n" + objects + "map: {resolutoin: 0.01}\n", "map.resolutoin"),
        ("empty_sweep", "base: robotiq-2f85\nsweep: {max_aperture: []}\n" + objects, "sweep.max_aperture"),
        ("sweep_text", "base: robotiq-2f85\nsweep: {max_aperture: [wide]}\n" + objects, "sweep.max_aperture[0]"),
        ("sweep_invalid_gripper", "base: robotiq-2f85\nsweep: {max_aperture: [0.08, 3]}\n" + objects,
         "sweep.max_aperture[1]"),
        ("sweep_unknown_field", "base: robotiq-2f85\nsweep: {open_radius: [0.05]}\n" + objects, "sweep"),
        ("sweep_not_lists", "base: robotiq-2f85\nsweep: {max_aperture: 0.08}\n" + objects, "sweep.max_aperture"),
        ("zip_lengths", "base: robotiq-2f85\ncombine: zip\nsweep: {max_aperture: [0.08, 0.09], finger_length: [0.05]}\n"
         + objects, "combine"),
        ("missing_object", "grippers: [robotiq-2f85]\nobjects: [no_such_object.ply]\n", "objects[0]"),
        ("glob_no_match", "grippers: [robotiq-2f85]\nobjects: ['*.nothing']\n", "objects[0]"),
        ("no_objects", "grippers: [robotiq-2f85]\nobjects: []\n", "objects"),
        ("objects_missing", "grippers: [robotiq-2f85]\n", "objects"),
        ("no_grippers", objects, "grippers"),
        ("empty_grippers", "grippers: []\n" + objects, "grippers"),
        ("unknown_gripper", "grippers: [no-such-gripper]\n" + objects, "grippers[0]"),
        ("bad_support", f"grippers: [robotiq-2f85]\nobjects: [{{path: {cloud}, support: table}}]\n", "objects[0].support"),
        ("bad_mass", f"grippers: [robotiq-2f85]\nobjects: [{{path: {cloud}, mass: -2}}]\n", "objects[0].mass"),
        ("bad_orientations", "grippers: [robotiq-2f85]\n" + objects + "map: {orientations: 5}\n", "map.orientations"),
        ("bad_resolution", "grippers: [robotiq-2f85]\n" + objects + "map: {resolution: nan}\n", "map.resolution"),
        ("bad_grade", "grippers: [robotiq-2f85]\n" + objects + "metrics: {grade: 2}\n", "metrics.grade"),
        ("physics_unknown_key", "grippers: [robotiq-2f85]\n" + objects + "physics: {trials: 5, trails: 3}\n",
         "physics.trails"),
        ("physics_no_trials", "grippers: [robotiq-2f85]\n" + objects + "physics: {seed: 3}\n", "physics.trials"),
        ("physics_bad_timestep", "grippers: [robotiq-2f85]\n" + objects + "physics: {trials: 5, timestep: 0.5}\n",
         "physics.timestep"),
        ("physics_bad_table", "grippers: [robotiq-2f85]\n" + objects + "physics: {trials: 5, table: 2}\n",
         "physics.table"),
        ("bad_collision", f"grippers: [robotiq-2f85]\nobjects: [{{path: {cloud}, collision: no_hulls}}]\n",
         "objects[0].collision"),
        ("yaml_syntax", "grippers: [robotiq-2f85\n", "YAML"),
        ("empty", "", "empty design file"),
        ("a_list", "- 1\n- 2\n", "top level"),
    ):
        path = w.put(f"d_{label}.yaml", text.encode())
        cases.append(Case(f"design/{label}", ["design", path, "-q", "-o", w.out(f"design_{label}")], [field]))
    return cases


def all_cases(Case, cli, work):
    w = Writer(work)
    pts, nrm = box_cloud()
    cloud = w.put("base.xyz", xyz_bytes(pts, nrm))
    v, f = box_mesh()
    mesh = w.put("base.obj", obj_bytes(v, f))
    good_map = w.out("base_map.h5")
    subprocess.run([cli, "compute", cloud, "-q", "--resolution", "0.01", "-o", good_map], check=True,
                   capture_output=True)
    q_cases, contacts = quality_cases(Case, w)
    return (cloud_cases(Case, w) + mesh_cases(Case, w) + gripper_cases(Case, w, cloud) +
            weights_cases(Case, w, cloud) + map_cases(Case, w, cli, cloud) +
            option_cases(Case, w, cli, cloud, mesh, good_map) +
            special_file_cases(Case, w, cloud, good_map, contacts) + output_cases(Case, w, cloud, mesh) + q_cases +
            design_cases(Case, w, cloud))
