#!/usr/bin/env python3
"""Writes the built-in scenes scenes/cornell_box.gltf and scenes/furnace.gltf (python3 stdlib only).

The geometry lives here so that it can be reviewed; the generated files are committed. Run from anywhere:
    python3 tools/make_builtin_scenes.py            # rewrites both files in scenes/
See scenes/README.md for dimensions, reflectances, emission and the furnace's known answer.
"""
import argparse
import base64
import json
import math
import pathlib
import struct

# Classic Cornell box data (Cornell University Program of Computer Graphics, "Cornell Box Data"), in mm,
# scaled by 1/100: the box is 5.5 m. The camera looks along +z into the open side; +x is to the left.
SCALE = 0.01
ROOM = {
    "floor": [(552.8, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)],
    "ceiling": [(556.0, 548.8, 0.0), (556.0, 548.8, 559.2), (0.0, 548.8, 559.2), (0.0, 548.8, 0.0)],
    "back_wall": [(549.6, 0.0, 559.2), (0.0, 0.0, 559.2), (0.0, 548.8, 559.2), (556.0, 548.8, 559.2)],
    "right_wall": [(0.0, 0.0, 559.2), (0.0, 0.0, 0.0), (0.0, 548.8, 0.0), (0.0, 548.8, 559.2)],
    "left_wall": [(552.8, 0.0, 0.0), (549.6, 0.0, 559.2), (556.0, 548.8, 559.2), (556.0, 548.8, 0.0)],
}
SHORT_BLOCK_TOP = [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)]
TALL_BLOCK_TOP = [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)]
# The light is 130 x 105 mm in the data; it sits 0.1 mm (here 1 mm) below the ceiling so the two never coincide.
LIGHT = [(343.0, 548.7, 227.0), (343.0, 548.7, 332.0), (213.0, 548.7, 332.0), (213.0, 548.7, 227.0)]
ROOM_CENTRE = (278.0, 274.4, 279.6)
CAMERA_POSITION = (278.0, 273.0, -800.0)
CAMERA_YFOV = 2.0 * math.atan(0.0125 / 0.035)  # 25 mm film at 35 mm focal length: 39.31 degrees

WHITE = (0.73, 0.73, 0.73)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
LIGHT_REFLECTANCE = (0.78, 0.78, 0.78)
LIGHT_RADIANCE = (17.0, 12.0, 4.0)

FURNACE_ALBEDO = 0.5
FURNACE_EMISSION = 1.0
FURNACE_SUBDIVISIONS = 3


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def normalize(a):
    length = math.sqrt(dot(a, a))
    return tuple(x / length for x in a)


def quad_triangles(quad, facing):
    """Two triangles of a quad, wound counter-clockwise as seen from the `facing` side."""
    tris = [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    out = []
    for a, b, c in tris:
        if dot(cross(sub(b, a), sub(c, a)), facing) < 0:
            b, c = c, b
        out.append((a, b, c))
    return out


def block_quads(top):
    quads = [list(top)]
    for i in range(4):
        a, b = top[i], top[(i + 1) % 4]
        quads.append([a, b, (b[0], 0.0, b[2]), (a[0], 0.0, a[2])])
    return quads


def centroid(points):
    return tuple(sum(p[i] for p in points) / len(points) for i in range(3))


class GltfWriter:
    """Accumulates one buffer and the JSON that points into it; each mesh is one flat-shaded primitive."""

    def __init__(self):
        self.bin = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "rendertool tools/make_builtin_scenes.py"},
                    "buffers": [], "bufferViews": [], "accessors": [], "meshes": [], "materials": [],
                    "nodes": [], "scenes": [{"nodes": []}], "scene": 0}

    def view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data),
                                        "target": target})
        self.bin += data
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, data, component, count, kind, extra=None):
        acc = {"bufferView": self.view(data, 34963 if kind == "SCALAR" else 34962), "componentType": component,
               "count": count, "type": kind}
        acc.update(extra or {})
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def use_extension(self, mat, name, value):
        mat.setdefault("extensions", {})[name] = value
        self.doc.setdefault("extensionsUsed", [])
        if name not in self.doc["extensionsUsed"]:
            self.doc["extensionsUsed"].append(name)

    def material(self, name, base, emissive=None, double_sided=True, lambertian=False):
        """`lambertian`: KHR_materials_specular with specularFactor 0 takes away the dielectric's specular
        layer, so the surface is the pure diffuse reflector other renderers' Cornell boxes use."""
        mat = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": [*base, 1.0], "metallicFactor": 0.0,
                                                      "roughnessFactor": 1.0},
               "doubleSided": double_sided}
        if lambertian:
            self.use_extension(mat, "KHR_materials_specular", {"specularFactor": 0.0})
        if emissive is not None:
            strength = max(emissive)
            mat["emissiveFactor"] = [e / strength for e in emissive]
            if strength != 1.0:
                self.use_extension(mat, "KHR_materials_emissive_strength", {"emissiveStrength": strength})
        self.doc["materials"].append(mat)
        return len(self.doc["materials"]) - 1

    def mesh(self, name, positions, normals, indices, material):
        lo = [min(p[i] for p in positions) for i in range(3)]
        hi = [max(p[i] for p in positions) for i in range(3)]
        pos = self.accessor(b"".join(struct.pack("<3f", *p) for p in positions), 5126, len(positions), "VEC3",
                            {"min": lo, "max": hi})
        nrm = self.accessor(b"".join(struct.pack("<3f", *n) for n in normals), 5126, len(normals), "VEC3")
        idx = self.accessor(struct.pack(f"<{len(indices)}H", *indices), 5123, len(indices), "SCALAR")
        self.doc["meshes"].append({"name": name, "primitives": [
            {"attributes": {"POSITION": pos, "NORMAL": nrm}, "indices": idx, "material": material}]})
        return len(self.doc["meshes"]) - 1

    def node(self, node, root=True):
        self.doc["nodes"].append(node)
        index = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(index)
        return index

    def flat_mesh(self, name, triangles, material):
        positions, normals, indices = [], [], []
        for tri in triangles:
            n = normalize(cross(sub(tri[1], tri[0]), sub(tri[2], tri[0])))
            for p in tri:
                indices.append(len(positions))
                positions.append(p)
                normals.append(n)
        self.node({"name": name, "mesh": self.mesh(name, positions, normals, indices, material)})

    def text(self):
        self.doc["buffers"] = [{"byteLength": len(self.bin),
                                "uri": "data:application/octet-stream;base64," + base64.b64encode(self.bin).decode()}]
        return json.dumps(self.doc, indent=1) + "\n"


def scaled(points):
    return [tuple(round(c * SCALE, 6) for c in p) for p in points]


def cornell_box():
    w = GltfWriter()
    white = w.material("white", WHITE, lambertian=True)
    red = w.material("red", RED, lambertian=True)
    green = w.material("green", GREEN, lambertian=True)
    light = w.material("light", LIGHT_REFLECTANCE, emissive=LIGHT_RADIANCE, double_sided=False,
                       lambertian=True)
    colours = {"left_wall": red, "right_wall": green}
    for name, quad in ROOM.items():
        inward = sub(ROOM_CENTRE, centroid(quad))
        w.flat_mesh(name, [scaled(t) for t in quad_triangles(quad, inward)], colours.get(name, white))
    for name, top in (("short_block", SHORT_BLOCK_TOP), ("tall_block", TALL_BLOCK_TOP)):
        middle = centroid(top)
        middle = (middle[0], middle[1] / 2, middle[2])
        tris = [t for q in block_quads(top) for t in quad_triangles(q, sub(centroid(q), middle))]
        w.flat_mesh(name, [scaled(t) for t in tris], white)
    w.flat_mesh("light", [scaled(t) for t in quad_triangles(LIGHT, (0.0, -1.0, 0.0))], light)
    w.doc["cameras"] = [{"name": "classic", "type": "perspective",
                         "perspective": {"yfov": CAMERA_YFOV, "aspectRatio": 1.0, "znear": 0.01}}]
    # glTF cameras look down -Z; turning 180 degrees about +Y makes that the data's +Z.
    w.node({"name": "camera", "camera": 0, "translation": [c * SCALE for c in CAMERA_POSITION],
            "rotation": [0.0, 1.0, 0.0, 0.0]})
    return w.text()


def icosphere(subdivisions):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [normalize(v) for v in [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                                    (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        cache = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(verts)
                verts.append(normalize(tuple((x + y) / 2 for x, y in zip(verts[a], verts[b]))))
            return cache[key]

        new_faces = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            new_faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new_faces
    return verts, faces  # counter-clockwise seen from outside


def furnace():
    w = GltfWriter()
    mat = w.material("furnace", (FURNACE_ALBEDO,) * 3, emissive=(FURNACE_EMISSION,) * 3, double_sided=False,
                     lambertian=True)
    verts, faces = icosphere(FURNACE_SUBDIVISIONS)
    # Seen from inside: reverse the winding and point the normals at the centre.
    indices = [i for a, b, c in faces for i in (a, c, b)]
    normals = [tuple(-x for x in v) for v in verts]
    w.node({"name": "sphere", "mesh": w.mesh("sphere", verts, normals, indices, mat)})
    w.doc["cameras"] = [{"name": "centre", "type": "perspective",
                         "perspective": {"yfov": math.radians(60.0), "aspectRatio": 1.0, "znear": 0.001}}]
    w.node({"name": "camera", "camera": 0})
    return w.text()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parent.parent / "scenes")
    args = parser.parse_args()
    args.out_dir.mkdir(parents=True, exist_ok=True)
    for name, text in (("cornell_box.gltf", cornell_box()), ("furnace.gltf", furnace())):
        (args.out_dir / name).write_text(text)
        print(f"wrote {args.out_dir / name}")


if __name__ == "__main__":
    main()
