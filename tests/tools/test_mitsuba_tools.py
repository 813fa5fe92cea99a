#!/usr/bin/env python3
"""tools/mitsuba: the glTF -> Mitsuba converter (XML and PLY read back here; no Mitsuba needed) and, when
tools/mitsuba_setup.sh has made build/mitsuba-venv, a tiny render with Mitsuba itself.

Usage: test_mitsuba_tools.py REPO_ROOT convert|render
  convert  the converter on the built-in Cornell box and on a small scene built here
  render   renders the converted Cornell box (32x32) and furnace (8x8, three depths) with scalar_rgb;
           exits 77 (ctest's SKIP_RETURN_CODE) when the virtual environment does not exist
"""
import base64
import json
import math
import os
import pathlib
import struct
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

REPO = None
SKIP = 77


def converter():
    return REPO / "tools" / "mitsuba" / "gltf_to_mitsuba.py"


def convert(scene, out, *options):
    result = subprocess.run([sys.executable, str(converter()), str(scene), str(out), *map(str, options)],
                            capture_output=True, text=True)
    return result.returncode, result.stdout, result.stderr


def read_ply(path):
    """(vertices as [(x, y, z, ...)], faces as [(a, b, c)], vertex property names) of a binary PLY."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[1] == "format binary_little_endian 1.0", header[1]
    props, counts, element = [], {}, None
    for line in header:
        words = line.split()
        if words[0] == "element":
            element = words[1]
            counts[element] = int(words[2])
        elif words[0] == "property" and element == "vertex":
            assert words[1] == "float", line
            props.append(words[2])
    vertex = struct.Struct("<" + "f" * len(props))
    vertices = [vertex.unpack_from(data, end + i * vertex.size) for i in range(counts["vertex"])]
    offset, faces = end + counts["vertex"] * vertex.size, []
    for _ in range(counts["face"]):
        n, a, b, c = struct.unpack_from("<B3i", data, offset)
        assert n == 3
        faces.append((a, b, c))
        offset += 13
    return vertices, faces, props


def floats(text):
    return [float(v) for v in text.replace(",", " ").split()]


def close(test, actual, expected, tol=1e-5):
    test.assertEqual(len(actual), len(expected))
    for a, e in zip(actual, expected):
        test.assertAlmostEqual(a, e, delta=tol, msg=f"{actual} != {expected}")


def named(element, tag, name):
    found = [e for e in element.findall(tag) if e.get("name") == name]
    assert len(found) == 1, (tag, name, ET.tostring(element)[:200])
    return found[0]


def gltf_accessors(doc):
    """Decodes the float and index accessors of a glTF with one embedded base64 buffer."""
    blob = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
    out = []
    for acc in doc["accessors"]:
        view = doc["bufferViews"][acc["bufferView"]]
        code = {5126: "f", 5125: "I", 5123: "H", 5121: "B"}[acc["componentType"]]
        n = acc["count"] * width[acc["type"]]
        out.append(list(struct.unpack_from(f"<{n}{code}", blob, view.get("byteOffset", 0) + acc.get("byteOffset", 0))))
    return out


class CornellBoxTest(unittest.TestCase):
    """The built-in scene: every mesh, material, emitter and the camera must match the glTF file."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.gltf_path = REPO / "scenes" / "cornell_box.gltf"
        cls.doc = json.loads(cls.gltf_path.read_text())
        cls.xml_path = pathlib.Path(cls.dir.name) / "cornell.xml"
        code, cls.stdout, cls.stderr = convert(cls.gltf_path, cls.xml_path, "--width", 256, "--height", 256,
                                               "--spp", 64, "--max-depth", 5)
        assert code == 0, cls.stderr
        cls.root = ET.parse(cls.xml_path).getroot()

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def bsdf_reflectance(self, bsdf_id, double_sided):
        bsdf = [b for b in self.root.findall("bsdf") if b.get("id") == bsdf_id]
        self.assertEqual(len(bsdf), 1)
        # Double-sided materials shade both sides; a single-sided one (the light) absorbs on its back.
        diffuse = bsdf[0].find("bsdf") if double_sided else bsdf[0]
        if double_sided:
            self.assertEqual(bsdf[0].get("type"), "twosided")
        self.assertEqual(diffuse.get("type"), "diffuse")
        return floats(named(diffuse, "rgb", "reflectance").get("value"))

    def test_every_mesh_becomes_a_shape_with_its_triangles_and_material(self):
        accessors = gltf_accessors(self.doc)
        shapes = self.root.findall("shape")
        self.assertEqual(len(shapes), len(self.doc["meshes"]))
        triangles = 0
        for node in self.doc["nodes"]:
            if "mesh" not in node:
                continue
            prim = self.doc["meshes"][node["mesh"]]["primitives"][0]
            shape = [s for s in shapes if s.get("id").endswith("_" + self.doc["meshes"][node["mesh"]]["name"])]
            self.assertEqual(len(shape), 1, node["name"])
            shape = shape[0]
            self.assertEqual(shape.get("type"), "ply")
            vertices, faces, props = read_ply(self.xml_path.parent / named(shape, "string", "filename").get("value"))
            self.assertEqual(props, ["x", "y", "z", "nx", "ny", "nz"])
            positions = accessors[prim["attributes"]["POSITION"]]
            normals = accessors[prim["attributes"]["NORMAL"]]
            indices = accessors[prim["indices"]]
            self.assertEqual(len(faces), len(indices) // 3)
            # The nodes have no transform: each PLY triangle is the glTF triangle, corner by corner.
            for f, face in enumerate(faces):
                for corner in range(3):
                    source = indices[3 * f + corner]
                    close(self, vertices[face[corner]][:3], positions[3 * source:3 * source + 3])
                    close(self, vertices[face[corner]][3:], normals[3 * source:3 * source + 3])
            material = self.doc["materials"][prim["material"]]
            close(self, self.bsdf_reflectance(shape.find("ref").get("id"), material["doubleSided"]),
                  material["pbrMetallicRoughness"]["baseColorFactor"][:3])
            triangles += len(faces)
        self.assertEqual(triangles, 32)
        self.assertIn("32 triangles", self.stdout)

    def test_only_the_light_emits_factor_times_strength(self):
        emitting = [s for s in self.root.findall("shape") if s.find("emitter") is not None]
        self.assertEqual([s.get("id") for s in emitting], ["0007_0_light"])
        emitter = emitting[0].find("emitter")
        self.assertEqual(emitter.get("type"), "area")
        close(self, floats(named(emitter, "rgb", "radiance").get("value")), [17.0, 12.0, 4.0], 1e-4)
        # Lit by its own light: no environment, no punctual light.
        self.assertEqual(self.root.findall("emitter"), [])

    def test_camera_is_the_gltf_camera(self):
        sensor = self.root.find("sensor")
        self.assertEqual(sensor.get("type"), "perspective")
        self.assertEqual(named(sensor, "string", "fov_axis").get("value"), "y")
        yfov = self.doc["cameras"][0]["perspective"]["yfov"]
        self.assertAlmostEqual(float(named(sensor, "float", "fov").get("value")), math.degrees(yfov), places=5)
        self.assertAlmostEqual(float(named(sensor, "float", "near_clip").get("value")), 0.01)
        lookat = sensor.find("transform").find("lookat")
        origin, target, up = (floats(lookat.get(k)) for k in ("origin", "target", "up"))
        close(self, origin, [2.78, 2.73, -8.0])
        direction = [t - o for t, o in zip(target, origin)]
        norm = math.sqrt(sum(d * d for d in direction))
        # The node's rotation (0, 1, 0, 0) turns the camera's -z into +z, the data's view direction.
        close(self, [d / norm for d in direction], [0.0, 0.0, 1.0])
        close(self, up, [0.0, 1.0, 0.0])
        film = sensor.find("film")
        self.assertEqual(named(film, "integer", "width").get("value"), "256")
        self.assertEqual(named(film, "integer", "height").get("value"), "256")
        self.assertEqual(film.find("rfilter").get("type"), "box")
        self.assertEqual(named(sensor.find("sampler"), "integer", "sample_count").get("value"), "64")

    def test_integrator_maps_bounces_to_path_length_and_roulette_to_bounce_3(self):
        integrator = self.root.find("integrator")
        self.assertEqual(integrator.get("type"), "path")
        # 5 bounces = 6 path segments; roulette from bounce 3 (0 = the camera ray's hit) = after the 4th
        # surface interaction.
        self.assertEqual(named(integrator, "integer", "max_depth").get("value"), "6")
        self.assertEqual(named(integrator, "integer", "rr_depth").get("value"), "4")


def data_uri_gltf(path, mirrored_scale_x=-1.0, with_lights=True):
    """A two-level hierarchy: a root translated by (10, 0, 0) and turned 90 degrees about +y, a child
    mirrored in x holding one coloured triangle; optionally a point, a spot and a directional light; a
    camera on the root."""
    positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    normals = [0.0, 0.0, 1.0] * 3
    colors = [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0]
    blob = struct.pack("<9f9f12f3H", *positions, *normals, *colors, 0, 1, 2) + b"\0\0"
    half = math.sqrt(0.5)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                     base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 72, "byteLength": 48}, {"buffer": 0, "byteOffset": 120, "byteLength": 6}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
                      {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC4"},
                      {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"}],
        "materials": [{"name": "half", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1.0],
                                                                 "metallicFactor": 0.0}}],
        "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "COLOR_0": 2},
                                                    "indices": 3, "material": 0}]}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.05}}],
        "nodes": [{"name": "root", "translation": [10.0, 0.0, 0.0], "rotation": [0.0, half, 0.0, half],
                   "children": [1, 2]},
                  {"name": "child", "scale": [mirrored_scale_x, 1.0, 1.0], "mesh": 0},
                  {"name": "camera", "translation": [0.0, 0.0, 5.0], "camera": 0}],
        "scenes": [{"nodes": [0]}], "scene": 0,
    }
    if with_lights:
        doc["extensions"] = {"KHR_lights_punctual": {"lights": [
            {"type": "point", "color": [1.0, 0.5, 0.25], "intensity": 4.0},
            {"type": "spot", "intensity": 2.0, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.4}},
            {"type": "directional", "intensity": 3.0}]}}
        doc["nodes"][0]["children"] += [3, 4, 5]
        doc["nodes"] += [{"translation": [0.0, 2.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 0}}},
                         {"translation": [0.0, 3.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 1}}},
                         {"extensions": {"KHR_lights_punctual": {"light": 2}}}]
    path.write_text(json.dumps(doc))


def rotate_y90_then_translate(p):
    # rotation (0, sin 45, 0, cos 45) = 90 degrees about +y: (x, y, z) -> (z, y, -x); then + (10, 0, 0).
    return [p[2] + 10.0, p[1], -p[0]]


class HierarchyAndLightsTest(unittest.TestCase):
    """A scene built here: node transforms, mirroring, vertex colours, punctual lights, the camera."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.d = pathlib.Path(self.dir.name)

    def tearDown(self):
        self.dir.cleanup()

    def run_converter(self, *options, **scene):
        data_uri_gltf(self.d / "s.gltf", **scene)
        code, out, err = convert(self.d / "s.gltf", self.d / "s.xml", *options)
        self.assertEqual(code, 0, err)
        return ET.parse(self.d / "s.xml").getroot()

    def test_world_space_vertices_and_mirrored_winding(self):
        root = self.run_converter()
        shape = root.find("shape")
        vertices, faces, props = read_ply(self.d / named(shape, "string", "filename").get("value"))
        self.assertEqual(props, ["x", "y", "z", "nx", "ny", "nz", "r", "g", "b"])
        self.assertEqual(len(faces), 1)
        local = [[-0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]  # the child's scale -1 in x
        world = [rotate_y90_then_translate(p) for p in local]
        a, b, c = (vertices[i] for i in faces[0])
        # Mirroring reverses the winding; the converter swaps two corners so that the triangle is again
        # counter-clockwise seen from the side its normal points to.
        close(self, a[:3], world[0])
        close(self, b[:3], world[2])
        close(self, c[:3], world[1])
        e1 = [b[k] - a[k] for k in range(3)]
        e2 = [c[k] - a[k] for k in range(3)]
        geometric = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        self.assertGreater(sum(g * n for g, n in zip(geometric, a[3:6])), 0.0)
        close(self, a[3:6], [1.0, 0.0, 0.0])  # +z turned 90 degrees about +y (mirroring x keeps z)
        # Vertex colours are baseColorFactor x COLOR_0, read through Mitsuba's vertex_color attribute.
        close(self, a[6:], [0.5, 0.0, 0.0])
        close(self, b[6:], [0.0, 0.0, 0.5])
        close(self, c[6:], [0.0, 0.5, 0.0])
        bsdf = root.find("bsdf")  # the material is single-sided: no twosided wrapper
        self.assertEqual(bsdf.get("type"), "diffuse")
        texture = bsdf.find("texture")
        self.assertEqual(texture.get("type"), "mesh_attribute")
        self.assertEqual(named(texture, "string", "name").get("value"), "vertex_color")

    def test_unmirrored_winding_is_kept(self):
        root = self.run_converter(mirrored_scale_x=1.0)
        vertices, faces, _ = read_ply(self.d / named(root.find("shape"), "string", "filename").get("value"))
        world = [rotate_y90_then_translate(p) for p in ([0, 0, 0], [1, 0, 0], [0, 1, 0])]
        for corner, expected in zip(faces[0], world):
            close(self, vertices[corner][:3], expected)

    def test_punctual_lights_are_placed_by_their_nodes(self):
        root = self.run_converter()
        emitters = {e.get("type"): e for e in root.findall("emitter")}
        self.assertEqual(sorted(emitters), ["directional", "point", "spot"])  # no environment: the scene is lit
        point = emitters["point"]
        close(self, floats(named(point, "point", "position").get("value")), [10.0, 2.0, 0.0])
        close(self, floats(named(point, "rgb", "intensity").get("value")), [4.0, 2.0, 1.0])
        spot = emitters["spot"]
        lookat = spot.find("transform").find("lookat")
        origin, target = floats(lookat.get("origin")), floats(lookat.get("target"))
        close(self, origin, [10.0, 3.0, 0.0])
        # A light shines down its node's -z; the root's turn about +y makes that -x.
        close(self, [t - o for t, o in zip(target, origin)], [-1.0, 0.0, 0.0])
        self.assertAlmostEqual(float(named(spot, "float", "cutoff_angle").get("value")), math.degrees(0.4), places=4)
        self.assertAlmostEqual(float(named(spot, "float", "beam_width").get("value")), math.degrees(0.2), places=4)
        directional = emitters["directional"]
        close(self, floats(named(directional, "vector", "direction").get("value")), [-1.0, 0.0, 0.0])
        close(self, floats(named(directional, "rgb", "irradiance").get("value")), [3.0, 3.0, 3.0])

    def test_unlit_scene_gets_white_environment_unless_told(self):
        root = self.run_converter(with_lights=False)
        env = [e for e in root.findall("emitter") if e.get("type") == "constant"]
        self.assertEqual(len(env), 1)
        close(self, floats(named(env[0], "rgb", "radiance").get("value")), [1.0, 1.0, 1.0])
        root = self.run_converter("--env", "none", with_lights=False)
        self.assertEqual(root.findall("emitter"), [])
        root = self.run_converter("--env", "0.5,0.25,0", with_lights=False)
        close(self, floats(named(root.find("emitter"), "rgb", "radiance").get("value")), [0.5, 0.25, 0.0])

    def test_camera_node_and_camera_json(self):
        root = self.run_converter()
        sensor = root.find("sensor")
        lookat = sensor.find("transform").find("lookat")
        origin, target = floats(lookat.get("origin")), floats(lookat.get("target"))
        close(self, origin, rotate_y90_then_translate([0.0, 0.0, 5.0]))
        view = [t - o for t, o in zip(target, origin)]
        norm = math.sqrt(sum(v * v for v in view))
        close(self, [v / norm for v in view], [-1.0, 0.0, 0.0])  # the camera's -z, turned
        self.assertAlmostEqual(float(named(sensor, "float", "fov").get("value")), math.degrees(0.5), places=5)
        self.assertAlmostEqual(float(named(sensor, "float", "near_clip").get("value")), 0.05)

        (self.d / "cam.json").write_text(json.dumps(
            {"position": [1, 2, 3], "target": [1, 2, 0], "up": [0, 1, 0], "fov_y_degrees": 30}))
        root = self.run_converter("--camera-json", self.d / "cam.json", "--max-depth", 0)
        sensor = root.find("sensor")
        lookat = sensor.find("transform").find("lookat")
        close(self, floats(lookat.get("origin")), [1, 2, 3])
        close(self, floats(lookat.get("target")), [1, 2, 0])
        close(self, floats(lookat.get("up")), [0, 1, 0])
        self.assertAlmostEqual(float(named(sensor, "float", "fov").get("value")), 30.0)
        # rendertool's 0 bounces: only emitters seen directly, Mitsuba's path length 1.
        self.assertEqual(named(root.find("integrator"), "integer", "max_depth").get("value"), "1")

    def test_bad_input_is_one_sentence_and_exit_2(self):
        data_uri_gltf(self.d / "s.gltf")
        (self.d / "cam.json").write_text('{"position": [0, 0, 0]}')
        for options in (["--camera-json", self.d / "cam.json"], ["--env", "1,2"], ["--spp", "0"]):
            code, out, err = convert(self.d / "s.gltf", self.d / "s.xml", *options)
            self.assertEqual(code, 2, options)
            self.assertEqual(len(err.strip().splitlines()), 1, err)
            self.assertTrue(err.startswith("gltf_to_mitsuba: error: "), err)
        code, _, err = convert(self.d / "missing.gltf", self.d / "s.xml")
        self.assertEqual(code, 2)
        self.assertIn("missing.gltf", err)
        # An accessor naming a buffer view the file lacks: one sentence, not a traceback.
        doc = json.loads((self.d / "s.gltf").read_text())
        doc["accessors"][0]["bufferView"] = 9
        (self.d / "bad.gltf").write_text(json.dumps(doc))
        code, _, err = convert(self.d / "bad.gltf", self.d / "s.xml")
        self.assertEqual(code, 2)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertIn("bad.gltf is malformed glTF", err)


class MitsubaRenderTest(unittest.TestCase):
    """Mitsuba itself renders converted scenes: the furnace's known answer per depth, the Cornell box's
    light and walls, and the timing report."""

    PYTHON = None

    def render(self, xml, exr, variant="scalar_rgb"):
        result = subprocess.run([str(self.PYTHON), str(REPO / "tools" / "mitsuba" / "render_mitsuba.py"),
                                 str(xml), "--variant", variant, "--threads", "1", "--out", str(exr), "--json"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def pixels(self, *exrs):
        """Per file, rows of (R, G, B) pixels, read back with Mitsuba (one process for all files)."""
        probe = ("import json, sys, mitsuba as mi\n"
                 "mi.set_variant('scalar_rgb')\n"
                 "for path in sys.argv[1:]:\n"
                 "    b = mi.Bitmap(path); w, h = b.size(); v = list(mi.TensorXf(b).array)\n"
                 "    print(json.dumps([[v[3 * (y * w + x):3 * (y * w + x) + 3] for x in range(w)] for y in range(h)]))\n")
        out = subprocess.run([str(self.PYTHON), "-c", probe, *map(str, exrs)],
                             capture_output=True, text=True, check=True).stdout
        return [json.loads(line) for line in out.splitlines()]

    def test_furnace_gives_the_partial_sums_of_rendertools_bounce_count(self):
        # scenes/README.md: Le = 1, albedo 0.5, so N surface interactions see 2 - 2^(1-N); rendertool's
        # D bounces are N = D + 1 interactions: 1, 1.5, ..., 1.9375 for D = 0, 1, 4 (roulette from bounce 3
        # on at D = 4 must keep the mean).
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            depths = (0, 1, 4)
            for bounces in depths:
                code, _, err = convert(REPO / "scenes" / "furnace.gltf", d / f"f{bounces}.xml", "--width", 8,
                                       "--height", 8, "--spp", 64, "--max-depth", bounces)
                self.assertEqual(code, 0, err)
                self.render(d / f"f{bounces}.xml", d / f"f{bounces}.exr")
            images = self.pixels(*(d / f"f{bounces}.exr" for bounces in depths))
        for bounces, image in zip(depths, images):
            values = [c for row in image for p in row for c in p]
            mean = sum(values) / len(values)
            self.assertAlmostEqual(mean, 2.0 - 2.0 ** -bounces, delta=0.01, msg=f"{bounces} bounces")

    def test_tiny_cornell_box_render(self):
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            code, _, err = convert(REPO / "scenes" / "cornell_box.gltf", d / "c.xml", "--width", 32, "--height", 32,
                                   "--spp", 4, "--max-depth", 3)
            self.assertEqual(code, 0, err)
            record = self.render(d / "c.xml", d / "c.exr")
            for field, value in (("variant", "scalar_rgb"), ("threads", 1), ("spp", 4), ("width", 32),
                                 ("height", 32), ("max_depth", 4), ("rr_depth", 4), ("passes", 1)):
                self.assertEqual(record[field], value, field)
            self.assertGreater(record["render_ms"], 0.0)
            self.assertGreaterEqual(record["warmup_ms"], 0.0)
            self.assertTrue(record["mitsuba_version"].startswith("3."))
            pixels = self.pixels(d / "c.exr")[0]
        self.assertEqual((len(pixels), len(pixels[0])), (32, 32))
        # Row 4, columns 14-17 lie inside the light's image (x 105-150, y 30-41 at 256 x 256): its
        # radiance (17, 12, 4) plus the little its 0.78 reflectance returns from the lit box below.
        for x in range(14, 18):
            r, g, b = pixels[4][x]
            self.assertGreaterEqual(r, 17.0 - 1e-3)
            self.assertLess(r, 18.0)
            self.assertAlmostEqual(g / r, 12.0 / 17.0, delta=0.02)
            self.assertAlmostEqual(b / r, 4.0 / 17.0, delta=0.02)
        # The red wall (x = 5.5 m) is on the left of the image, the green one on the right.
        left = [pixels[y][1] for y in range(8, 24)]
        right = [pixels[y][30] for y in range(8, 24)]
        self.assertGreater(sum(p[0] for p in left), 3 * sum(p[1] for p in left))
        self.assertGreater(sum(p[1] for p in right), 2 * sum(p[0] for p in right))


def main():
    global REPO
    if len(sys.argv) != 3 or sys.argv[2] not in ("convert", "render"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    REPO = pathlib.Path(sys.argv[1]).resolve()
    if sys.argv[2] == "convert":
        suite = unittest.TestSuite()
        for case in (CornellBoxTest, HierarchyAndLightsTest):
            suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(case))
    else:
        python = REPO / "build" / "mitsuba-venv" / "bin" / "python"
        if not python.exists():
            print(f"skipped: {python} does not exist (tools/mitsuba_setup.sh makes it)")
            return SKIP
        MitsubaRenderTest.PYTHON = python
        suite = unittest.defaultTestLoader.loadTestsFromTestCase(MitsubaRenderTest)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
