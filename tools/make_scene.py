#!/usr/bin/env python3
"""Writes large glTF scenes for scaling measurements (python3 stdlib only).

    make_scene.py --dragons 10x10 out.glb             grid of instances of chinesedragon's meshes (~10 M tris)
    make_scene.py --spheres 64 --subdiv 5 out.glb     grid of instances of one icosphere (20 * 4^K tris each)
    make_scene.py --random-triangles 1000000 out.glb  unique random triangles in a unit cube

Instanced scenes reference each mesh from many nodes, so the file stays small while the flattened scene
grows. A .glb output holds everything; a .gltf output gets its buffer in a .bin beside it. Prints the
triangle count of the written scene.
"""
import argparse
import base64
import json
import math
import pathlib
import random
import struct
import sys
from array import array

REPO = pathlib.Path(__file__).resolve().parent.parent
DEFAULT_DRAGON = REPO.parent / "shared" / "scenes" / "chinesedragon" / "chinesedragon.gltf"


class Output:
    """One buffer and the JSON document describing it."""

    def __init__(self):
        self.bin = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "rendertool tools/make_scene.py"},
                    "bufferViews": [], "accessors": [], "meshes": [], "materials": [], "nodes": [],
                    "scenes": [{"nodes": []}], "scene": 0}

    def add_bytes(self, data):
        while len(self.bin) % 4:
            self.bin.append(0)
        offset = len(self.bin)
        self.bin += data
        return offset

    def add_view(self, data, target=None):
        view = {"buffer": 0, "byteOffset": self.add_bytes(data), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.doc["bufferViews"].append(view)
        return len(self.doc["bufferViews"]) - 1

    def add_accessor(self, data, component, count, kind, extra=None):
        acc = {"bufferView": self.add_view(data), "componentType": component, "count": count, "type": kind}
        acc.update(extra or {})
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def add_diffuse(self, name, colour):
        self.doc["materials"].append({"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": [*colour, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}})
        return len(self.doc["materials"]) - 1

    def add_node(self, node, root=False):
        self.doc["nodes"].append(node)
        index = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(index)
        return index

    def write(self, path):
        path = pathlib.Path(path)
        while len(self.bin) % 4:
            self.bin.append(0)
        if path.suffix.lower() == ".glb":
            self.doc["buffers"] = [{"byteLength": len(self.bin)}]
            text = json.dumps(self.doc, separators=(",", ":")).encode()
            text += b" " * (-len(text) % 4)
            total = 12 + 8 + len(text) + 8 + len(self.bin)
            with open(path, "wb") as f:
                f.write(struct.pack("<4sII", b"glTF", 2, total))
                f.write(struct.pack("<I4s", len(text), b"JSON") + text)
                f.write(struct.pack("<I4s", len(self.bin), b"BIN\0"))
                f.write(self.bin)
        else:
            bin_path = path.with_suffix(".bin")
            bin_path.write_bytes(self.bin)
            self.doc["buffers"] = [{"byteLength": len(self.bin), "uri": bin_path.name}]
            path.write_text(json.dumps(self.doc, indent=1) + "\n")


# --- transforms, for the dragon's bounds --------------------------------------------------------------

def mat_mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def node_matrix(node):
    if "matrix" in node:
        m = node["matrix"]
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
    tx, ty, tz = node.get("translation", [0, 0, 0])
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    sx, sy, sz = node.get("scale", [1, 1, 1])
    rot = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
           [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
           [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    s = (sx, sy, sz)
    return [[rot[r][c] * s[c] for c in range(3)] + [(tx, ty, tz)[r]] for r in range(3)] + [[0, 0, 0, 1]]


def transform(m, p):
    return [sum(m[r][c] * v for c, v in enumerate((*p, 1.0))) for r in range(3)]


def scene_bounds(doc, roots):
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    stack = [(n, [[float(i == j) for j in range(4)] for i in range(4)]) for n in roots]
    while stack:
        index, parent = stack.pop()
        node = doc["nodes"][index]
        world = mat_mul(parent, node_matrix(node))
        for prim in doc["meshes"][node["mesh"]]["primitives"] if "mesh" in node else []:
            acc = doc["accessors"][prim["attributes"]["POSITION"]]
            for corner in range(8):
                p = [acc["max"][i] if corner >> i & 1 else acc["min"][i] for i in range(3)]
                q = transform(world, p)
                lo = [min(a, b) for a, b in zip(lo, q)]
                hi = [max(a, b) for a, b in zip(hi, q)]
        stack += [(c, world) for c in node.get("children", [])]
    return lo, hi


# --- scenes -----------------------------------------------------------------------------------------

def triangle_count(doc, mesh_index):
    count = 0
    for prim in doc["meshes"][mesh_index]["primitives"]:
        acc = doc["accessors"][prim["indices"] if "indices" in prim else prim["attributes"]["POSITION"]]
        count += acc["count"] // 3
    return count


def load_gltf_buffers(path):
    doc = json.loads(pathlib.Path(path).read_text())
    datas = []
    for buf in doc["buffers"]:
        uri = buf["uri"]
        if uri.startswith("data:"):
            datas.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            datas.append((pathlib.Path(path).parent / uri).read_bytes())
    return doc, datas


def dragons(out, rows, cols, source):
    src, datas = load_gltf_buffers(source)
    offsets = [out.add_bytes(d) for d in datas]
    for view in src["bufferViews"]:
        view = dict(view)
        view["byteOffset"] = offsets[view["buffer"]] + view.get("byteOffset", 0)
        view["buffer"] = 0
        out.doc["bufferViews"].append(view)
    out.doc["accessors"] = src["accessors"]
    out.doc["meshes"] = src["meshes"]
    out.doc["materials"] = src.get("materials", [])
    roots = src["scenes"][src.get("scene", 0)]["nodes"]
    lo, hi = scene_bounds(src, roots)
    spacing = 1.1 * max(hi[0] - lo[0], hi[2] - lo[2])
    per_copy = 0

    def copy(index):
        nonlocal per_copy
        node = {k: v for k, v in src["nodes"][index].items() if k != "children"}
        if "mesh" in node:
            per_copy += triangle_count(src, node["mesh"])
        kids = [copy(c) for c in src["nodes"][index].get("children", [])]
        if kids:
            node["children"] = kids
        return out.add_node(node)

    for r in range(rows):
        for c in range(cols):
            per_copy = 0
            children = [copy(n) for n in roots]
            out.add_node({"name": f"dragon {r},{c}", "translation": [c * spacing, 0.0, r * spacing],
                          "children": children}, root=True)
    return per_copy * rows * cols


def icosphere(subdivisions):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
             (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    verts = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in verts]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        cache = {}

        def midpoint(a, b):
            key = (a, b) if a < b else (b, a)
            index = cache.get(key)
            if index is None:
                m = [(x + y) / 2 for x, y in zip(verts[a], verts[b])]
                length = math.sqrt(sum(x * x for x in m))
                index = cache[key] = len(verts)
                verts.append(tuple(x / length for x in m))
            return index

        new_faces = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            new_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new_faces
    return verts, faces


def spheres(out, count, subdivisions):
    verts, faces = icosphere(subdivisions)
    flat = array("f", [c for v in verts for c in v])
    pos = out.add_accessor(flat.tobytes(), 5126, len(verts), "VEC3", {"min": [-1.0] * 3, "max": [1.0] * 3})
    nrm = out.add_accessor(flat.tobytes(), 5126, len(verts), "VEC3")  # unit sphere: normal = position
    idx = out.add_accessor(array("I", [i for f in faces for i in f]).tobytes(), 5125, 3 * len(faces), "SCALAR")
    material = out.add_diffuse("sphere", (0.8, 0.8, 0.8))
    out.doc["meshes"].append({"name": "icosphere", "primitives": [
        {"attributes": {"POSITION": pos, "NORMAL": nrm}, "indices": idx, "material": material}]})
    side = math.ceil(math.sqrt(count))
    for i in range(count):
        out.add_node({"mesh": 0, "translation": [2.5 * (i % side), 0.0, 2.5 * (i // side)]}, root=True)
    return count * len(faces)


def random_triangles(out, count, seed):
    rng = random.Random(seed)
    size = 2.0 / max(1.0, count ** (1.0 / 3.0))  # keeps the soup about as dense at any count
    coords = array("f")
    for _ in range(count):
        cx, cy, cz = rng.random(), rng.random(), rng.random()
        for _ in range(3):
            coords.append(cx + size * (rng.random() - 0.5))
            coords.append(cy + size * (rng.random() - 0.5))
            coords.append(cz + size * (rng.random() - 0.5))
    lo = [min(coords[i::3]) for i in range(3)]
    hi = [max(coords[i::3]) for i in range(3)]
    pos = out.add_accessor(coords.tobytes(), 5126, 3 * count, "VEC3", {"min": lo, "max": hi})
    material = out.add_diffuse("random", (0.7, 0.7, 0.7))
    out.doc["meshes"].append({"name": "random triangles", "primitives": [
        {"attributes": {"POSITION": pos}, "material": material}]})
    out.add_node({"mesh": 0}, root=True)
    return count


def parse_grid(text):
    try:
        rows, cols = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected RxC such as 10x10, got {text!r}")
    if rows < 1 or cols < 1:
        raise argparse.ArgumentTypeError("grid sides must be at least 1")
    return rows, cols


def positive(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    kind = parser.add_mutually_exclusive_group(required=True)
    kind.add_argument("--dragons", type=parse_grid, metavar="RxC", help="grid of chinesedragon instances")
    kind.add_argument("--spheres", type=positive, metavar="N", help="N instances of one icosphere")
    kind.add_argument("--random-triangles", type=positive, metavar="N", help="N unique random triangles")
    parser.add_argument("--subdiv", type=int, default=4, metavar="K", help="icosphere subdivisions (default 4)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    parser.add_argument("--dragon-file", type=pathlib.Path, default=DEFAULT_DRAGON)
    parser.add_argument("output", type=pathlib.Path, help=".glb or .gltf (+ .bin) to write")
    args = parser.parse_args()
    if args.output.suffix.lower() not in (".glb", ".gltf"):
        parser.error("output must end in .glb or .gltf")
    if not 0 <= args.subdiv <= 9:
        parser.error("--subdiv must be in 0..9")
    out = Output()
    if args.dragons:
        if not args.dragon_file.is_file():
            parser.error(f"{args.dragon_file}: not found (use --dragon-file)")
        triangles = dragons(out, *args.dragons, args.dragon_file)
    elif args.spheres:
        triangles = spheres(out, args.spheres, args.subdiv)
    else:
        triangles = random_triangles(out, args.random_triangles, args.seed)
    out.write(args.output)
    print(f"{args.output}: {triangles} triangles")


if __name__ == "__main__":
    sys.exit(main())
