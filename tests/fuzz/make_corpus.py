#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into tests/fuzz/corpus/<target>/ (committed).

Small valid files of every flavour each reader knows, and a few near-valid ones (truncated, a
wrong count) so that the fuzzer starts next to the error paths too. Rerun after changing it:
    python3 tests/fuzz/make_corpus.py
"""
import math
import pathlib
import shutil
import struct

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/fuzz/corpus"


def lzf_literal(raw: bytes) -> bytes:
    """LZF stream of literal runs only, plus one back reference when the data repeats."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def lzf_with_reference(raw: bytes) -> bytes:
    """raw = a block repeated: the block as literals, the rest as one back reference."""
    block = raw[:8]
    assert raw == block * (len(raw) // 8) and len(raw) >= 16
    out = bytearray([len(block) - 1]) + block
    rest, back = len(raw) - len(block), len(block) - 1
    length = rest - 2  # lengths of 9 and more take the extension byte
    if length < 7:
        out += bytes([(length << 5) | (back >> 8), back & 0xFF])
    else:
        out += bytes([(7 << 5) | (back >> 8), length - 7, back & 0xFF])
    return bytes(out)


def pcd_header(fields, sizes, types, n, data, width=None, height=1, viewpoint=True):
    h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
    h += "FIELDS " + " ".join(fields) + "\n"
    h += "SIZE " + " ".join(map(str, sizes)) + "\n"
    h += "TYPE " + " ".join(types) + "\n"
    h += "COUNT " + " ".join("1" for _ in fields) + "\n"
    h += f"WIDTH {n if width is None else width}\nHEIGHT {height}\n"
    if viewpoint:
        h += "VIEWPOINT 0 0 0 1 0 0 0\n"
    h += f"POINTS {n}\nDATA {data}\n"
    return h.encode()


def pcd_seeds():
    pts = [(0.1, 0.2, 0.3), (-0.1, 0.0, 0.5), (0.0, -0.2, 0.25)]
    nrm = [(0, 0, 1), (1, 0, 0), (0, 2, 0)]
    seeds = {}
    ascii_body = "".join(f"{p[0]} {p[1]} {p[2]} {n[0]} {n[1]} {n[2]}\n" for p, n in zip(pts, nrm))
    f6 = ["x", "y", "z", "normal_x", "normal_y", "normal_z"]
    seeds["ascii_normals.pcd"] = pcd_header(f6, [4] * 6, ["F"] * 6, 3, "ascii") + ascii_body.encode()
    seeds["ascii_rgb.pcd"] = (pcd_header(["x", "y", "z", "rgb"], [4] * 4, ["F"] * 4, 2, "ascii", viewpoint=False)
                              + b"1 2 3 4.2e-38\nnan nan nan 0\n")
    seeds["ascii_truncated.pcd"] = pcd_header(["x", "y", "z"], [4] * 3, ["F"] * 3, 3, "ascii") + b"1 2 3\n4 5"
    # binary, organised 2 x 2 with a NaN point, a double and an integer field
    fields, sizes, types = ["x", "y", "z", "intensity", "label"], [4, 4, 8, 2, 4], ["F", "F", "F", "U", "I"]
    rows = [(0.1, 0.2, 0.3, 7, -1), (math.nan, math.nan, math.nan, 0, 0), (0.4, 0.5, 0.6, 65535, 3),
            (1.0, 1.0, 1.0, 1, 2)]
    body = b"".join(struct.pack("<ffdHi", *r) for r in rows)
    seeds["binary_organised.pcd"] = pcd_header(fields, sizes, types, 4, "binary", width=2, height=2) + body
    seeds["binary_truncated.pcd"] = seeds["binary_organised.pcd"][:-5]
    # binary_compressed: fields stored one after the other (column-wise)
    cols = [struct.pack("<3f", *[p[a] for p in pts]) for a in range(3)]
    raw = b"".join(cols)
    packed = lzf_literal(raw)
    seeds["compressed.pcd"] = (pcd_header(["x", "y", "z"], [4] * 3, ["F"] * 3, 3, "binary_compressed")
                               + struct.pack("<II", len(packed), len(raw)) + packed)
    raw = struct.pack("<2f", 0.5, 0.25) * 6  # 4 points, 48 bytes that repeat every 8
    packed = lzf_with_reference(raw)
    seeds["compressed_backref.pcd"] = (
        pcd_header(["x", "y", "z"], [4] * 3, ["F"] * 3, 4, "binary_compressed", viewpoint=False)
        + struct.pack("<II", len(packed), len(raw)) + packed)
    return seeds


def ply_seeds():
    seeds = {}
    seeds["ascii_normals.ply"] = (
        "ply\nformat ascii 1.0\ncomment made by make_corpus.py\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "element camera 1\nproperty float view_px\nend_header\n"
        "0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n0 1 0 0 0 2 0 0 255\n0.5\n").encode()
    tetra_v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    tetra_f = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    seeds["ascii_mesh.ply"] = (
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
        "property double z\nelement face 3\nproperty list uchar int vertex_indices\n"
        "property list uchar float texcoord\nend_header\n"
        + "".join(f"{x} {y} {z}\n" for x, y, z in tetra_v)
        + "3 0 2 1 0\n4 0 1 3 2 2 0.5 0.5\n3 1 2 3 6 0 0 1 0 0 1\n").encode()

    def binary(endian, fmt_name):
        e = "<" if endian == "le" else ">"
        head = (f"ply\nformat {fmt_name} 1.0\nelement vertex 4\nproperty float x\n"
                "property float y\nproperty float z\nproperty uchar flags\n"
                "element face 4\nproperty list uchar uint vertex_index\nend_header\n").encode()
        body = b"".join(struct.pack(e + "fffB", *v, 1) for v in tetra_v)
        body += b"".join(struct.pack(e + "B3I", 3, *f) for f in tetra_f)
        return head + body

    seeds["binary_le_mesh.ply"] = binary("le", "binary_little_endian")
    seeds["binary_be_mesh.ply"] = binary("be", "binary_big_endian")
    seeds["binary_truncated.ply"] = seeds["binary_le_mesh.ply"][:-7]
    seeds["no_vertex.ply"] = b"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
    return seeds


def obj_seeds():
    seeds = {}
    seeds["cube.obj"] = (
        "# unit cube, mixed reference forms\nmtllib cube.mtl\no cube\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 -1\nvn 0 0 1\ng sides\nusemtl m\ns off\n"
        "f 1/1/1 4/3/1 3/2/1 2/1/1\nf 5//2 6//2 7//2 8//2\nf 1/1 2/2 6/3 5/1\n"
        "f -6 -5 -1 -2\nf 3 4 8 7\nf 4 1 5 8\nl 1 2\n").encode()
    # The tomato soup can of examples/, cut to its first 26 vertices and the faces among them.
    lines = (ROOT / "examples/005_tomato_soup_can.obj").read_text().splitlines()
    verts = [l for l in lines if l.startswith("v ")][:26]
    faces = [l for l in lines if l.startswith("f ") and all(int(t.split("/")[0]) <= 26 for t in l.split()[1:])]
    head = [l for l in lines[:3]]
    seeds["tomato_soup_can_part.obj"] = ("\n".join(head + verts + faces[:20]) + "\n").encode()
    seeds["out_of_range.obj"] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"
    return seeds


def stl_seeds():
    tri = [((0, 0, 1), (0, 0, 0), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (0, 0, 0), (0, 1, 0), (1, 1, 0))]
    seeds = {}
    text = "solid two\n"
    for n, *vs in tri:
        text += f"  facet normal {n[0]} {n[1]} {n[2]}\n    outer loop\n"
        text += "".join(f"      vertex {v[0]} {v[1]} {v[2]}\n" for v in vs)
        text += "    endloop\n  endfacet\n"
    seeds["ascii.stl"] = (text + "endsolid two\n").encode()
    seeds["ascii_quad.stl"] = (b"solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                               b"vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid q\n")
    body = b"".join(struct.pack("<12fH", *n, *vs[0], *vs[1], *vs[2], 0) for n, *vs in tri)
    seeds["binary.stl"] = b"binary stl".ljust(80, b" ") + struct.pack("<I", len(tri)) + body
    seeds["binary_solid_header.stl"] = b"solid but binary".ljust(80, b"\0") + struct.pack("<I", len(tri)) + body
    seeds["binary_wrong_count.stl"] = b"\0" * 80 + struct.pack("<I", 3) + body
    return seeds


def off_seeds():
    return {
        "tetra.off": b"OFF\n# tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1 255 0 0\n"
                     b"3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3 0.5 0.5 0.5\n",
        "counts_on_header.off": b"OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
        "coff.off": b"COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n",
        "truncated.off": b"OFF\n1200 1 0\n0 0 0\n",
    }


def gripper_seeds():
    seeds = {}
    for path in sorted((ROOT / "grippers").glob("*.yaml")):
        text = "".join(l for l in path.read_text().splitlines(True) if not l.startswith("#"))
        seeds[path.name] = text.encode()
    for path in sorted((ROOT / "tests/data/grippers").glob("*.yaml")):
        seeds[path.name] = path.read_bytes()
    seeds["custom.yaml"] = b"""name: test-custom
kind: custom
closing: independent
palm:
  width: 0.02
  depth: 0.02
  height: 0.01
fingers:
  - base: [-0.05, 0, 0.1]
    direction: [2, 0, 0]
    travel: 0.03
    finger_length: 0.13
    link_width: 0.01
    pad: &pad {width: 0.02, height: 0.04, thickness: 0.01}
  - base: [0.05, 0, 0.1]
    direction: [-1, 0, 0]
    travel: 0.03
    pad: *pad
"""
    seeds["radial_angles.yaml"] = b"""name: r2
kind: radial
palm: {width: 0.1, depth: 0.1, height: 0.05}
finger_count: 2
angles: [0, 3.14159]
open_radius: 0.05
closed_radius: 0.02
finger_length: 0.06
pad: {width: 0.02, height: 0.03, thickness: 0.01}
closing: independent
"""
    seeds["anchors.yaml"] = b"""name: "quoted \\x41"
kind: parallel
tcp_offset: 1e-1
pad: &pad {width: .02, height: 0.03, thickness: 0.01}
palm: {width: +0.1, depth: 0.05, height: .inf}
max_aperture: 0.08
min_aperture: 0.0
finger_length: 0.05
closing: symmetric
"""
    return seeds


def map_seeds():
    """Edits of fuzz_map's well-formed map: target (1 byte), element (2), value (8)."""
    def edit(target, element, value):
        raw = struct.pack("<q", value) if isinstance(value, int) else struct.pack("<d", value)
        return struct.pack("<BH", target, element) + raw
    return {
        "none.bin": b"",
        "grade_half.bin": edit(5, 0, 0.25),
        "grade_nan.bin": edit(5, 16, math.nan),
        "position_inf.bin": edit(3, 4, math.inf),
        "quaternion_zero.bin": edit(4, 0, 0.0) + edit(4, 1, 0.0) + edit(4, 2, 0.0) + edit(4, 3, 0.0),
        "cell_id_swap.bin": edit(0, 1, 3),
        "dims_huge.bin": edit(14, 0, 2 ** 31 - 1) + edit(14, 1, 2 ** 31 - 1),
        "resolution_zero.bin": edit(12, 0, 0.0),
        "orientation_count.bin": edit(15, 0, 7),
        "counts_negative.bin": edit(16, 0, -1),
    }


def main():
    targets = {"fuzz_map": map_seeds(), "fuzz_pcd": pcd_seeds(), "fuzz_ply": ply_seeds(), "fuzz_obj": obj_seeds(),
               "fuzz_stl": stl_seeds(), "fuzz_off": off_seeds(), "fuzz_gripper": gripper_seeds()}
    for target, seeds in targets.items():
        folder = OUT / target
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        for name, data in seeds.items():
            (folder / name).write_bytes(data)
        print(f"{folder.relative_to(ROOT)}: {len(seeds)} seeds")


if __name__ == "__main__":
    main()
