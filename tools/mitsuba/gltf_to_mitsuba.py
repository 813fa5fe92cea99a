#!/usr/bin/env python3
"""Converts a glTF 2.0 scene to a Mitsuba 3 scene (XML plus binary PLY meshes), so Mitsuba renders what
rendertool renders: the peer renderer of `rendertool-bench render`. python3 stdlib only; Mitsuba is not
needed to convert.

Usage: gltf_to_mitsuba.py SCENE.gltf|SCENE.glb OUT.xml [--width W] [--height H] [--spp N] [--max-depth D]
           [--rr-start-bounce B] [--camera-json FILE] [--camera-index N] [--scene-index N] [--env R,G,B|none]

What is converted (the subset rendertool's benchmarks use):
  meshes      every triangle primitive of the chosen glTF scene, flattened with its node's world transform,
              one PLY per (node, primitive) in OUT_meshes/ beside OUT.xml; positions and normals in world space,
              winding flipped under mirroring transforms; non-finite and zero-area triangles dropped (as
              rendertool drops them); strips and fans become lists; points and lines are skipped
  materials   Lambertian `diffuse`, reflectance = baseColorFactor x COLOR_0; doubleSided ones in `twosided`,
              single-sided ones one-sided (the back absorbs, as in rendertool)
  emission    an `area` emitter on each primitive whose material emits: emissiveFactor x
              KHR_materials_emissive_strength (Mitsuba's area lights emit on the side the normal points to)
  lights      KHR_lights_punctual point, spot, directional; glTF's photometric units taken as radiometric,
              as rendertool takes them (intensity -> W/sr, directional lux -> irradiance)
  environment `constant`: --env R,G,B; by default white (radiance 1) when the scene has neither emission nor
              punctual lights, as rendertool does, else none
  camera      --camera-json (what rendertool actually used), else the glTF camera, else an approximation
              of rendertool's default framing (inside a room, or the bounds seen from +z; README.md)
  integrator  `path` with max_depth = D + 1 and rr_depth = B + 1 (see tools/mitsuba/README.md), box filter

Dropped, with a warning naming the material: every texture, metallic/roughness/specular (all surfaces are
Lambertian), alpha modes, transmission, unlit, normal maps; punctual light range; skins and morph targets.
"""
import argparse
import base64
import json
import math
import os
import pathlib
import struct
import sys
import xml.etree.ElementTree as ET
from array import array

GLB_MAGIC = 0x46546C67
GLB_CHUNK_JSON = 0x4E4F534A
GLB_CHUNK_BIN = 0x004E4942

COMPONENT_FORMAT = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
COMPONENT_MAX = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0, 5125: None, 5126: None}
TYPE_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}

MODE_TRIANGLES, MODE_STRIP, MODE_FAN = 4, 5, 6

# rendertool's default framing (engine/scene/camera.h): its fields of view, and the threshold of its former
# interior test (the share of the area facing the bounds centre), which the fallback camera still uses.
DEFAULT_FOV_DEGREES = 45.0
INTERIOR_FOV_DEGREES = 65.0
INTERIOR_SHARE = 0.6


class InputError(Exception):
    """A problem with the scene or the command line, reported as one sentence."""


# ---------------------------------------------------------------------------------------------------------
# Small vector and 4x4 matrix helpers; a matrix is 16 floats in row-major order, m[4 * row + column].

def mat_identity():
    return [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0]


def mat_mul(a, b):
    return [sum(a[4 * r + k] * b[4 * k + c] for k in range(4)) for r in range(4) for c in range(4)]


def mat_from_trs(node):
    if "matrix" in node:
        m = [float(v) for v in node["matrix"]]  # glTF stores column-major
        return [m[4 * c + r] for r in range(4) for c in range(4)]
    tx, ty, tz = node.get("translation", [0.0, 0.0, 0.0])
    qx, qy, qz, qw = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    sx, sy, sz = node.get("scale", [1.0, 1.0, 1.0])
    rot = [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
           2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
           2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]
    return [rot[0] * sx, rot[1] * sy, rot[2] * sz, tx,
            rot[3] * sx, rot[4] * sy, rot[5] * sz, ty,
            rot[6] * sx, rot[7] * sy, rot[8] * sz, tz,
            0.0, 0.0, 0.0, 1.0]


def mat_det3(m):
    return (m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
            m[2] * (m[4] * m[9] - m[5] * m[8]))


def normal_matrix(m):
    """The cofactor matrix of m's upper 3x3 (row-major 9 floats): det(m) times the inverse transpose, so it
    maps normals correctly up to scale for any invertible m; signed by det so mirrored normals keep facing
    out."""
    a, b, c, d, e, f, g, h, i = m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]
    cof = [e * i - f * h, f * g - d * i, d * h - e * g,
           c * h - b * i, a * i - c * g, b * g - a * h,
           b * f - c * e, c * d - a * f, a * e - b * d]
    sign = -1.0 if mat_det3(m) < 0 else 1.0
    return [sign * v for v in cof]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    n = length(a)
    return (a[0] / n, a[1] / n, a[2] / n) if n > 0 else a


def transform_dir(m, v):
    return (m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
            m[4] * v[0] + m[5] * v[1] + m[6] * v[2],
            m[8] * v[0] + m[9] * v[1] + m[10] * v[2])


def fmt(v):
    return ", ".join(f"{float(x):.9g}" for x in v)


# ---------------------------------------------------------------------------------------------------------
# glTF reading

def load_gltf(path):
    """Returns (document, [buffer bytes]) for a .gltf (data URIs or files beside it) or a .glb."""
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise InputError(f"cannot read {path}: {e.strerror}")
    embedded = None
    if len(raw) >= 12 and struct.unpack_from("<I", raw, 0)[0] == GLB_MAGIC:
        offset, doc = 12, None
        while offset + 8 <= len(raw):
            chunk_length, chunk_type = struct.unpack_from("<II", raw, offset)
            chunk = raw[offset + 8:offset + 8 + chunk_length]
            if chunk_type == GLB_CHUNK_JSON:
                doc = json.loads(chunk.decode("utf-8"))
            elif chunk_type == GLB_CHUNK_BIN and embedded is None:
                embedded = chunk
            offset += 8 + chunk_length + (-chunk_length % 4)
        if doc is None:
            raise InputError(f"{path}: a .glb without a JSON chunk")
    else:
        try:
            doc = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            raise InputError(f"{path} is neither glTF JSON nor a .glb ({e})")
    if not str(doc.get("asset", {}).get("version", "")).startswith("2"):
        raise InputError(f"{path}: asset.version is not 2.x")
    buffers = []
    for index, buf in enumerate(doc.get("buffers", [])):
        uri = buf.get("uri")
        if uri is None:
            if embedded is None:
                raise InputError(f"{path}: buffer {index} has no uri and the file has no binary chunk")
            buffers.append(bytes(embedded))
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            from urllib.parse import unquote
            try:
                buffers.append((path.parent / unquote(uri)).read_bytes())
            except OSError as e:
                raise InputError(f"{path}: buffer {index}: cannot read {uri}: {e.strerror}")
        if len(buffers[-1]) < buf.get("byteLength", 0):
            raise InputError(f"{path}: buffer {index} is shorter than its byteLength")
    return doc, buffers


class Accessors:
    """Reads accessors into flat Python lists (floats for normalized or float data, ints otherwise)."""

    def __init__(self, doc, buffers):
        self.doc, self.buffers, self.cache = doc, buffers, {}

    def read(self, index, where):
        if index in self.cache:
            return self.cache[index]
        accessors = self.doc.get("accessors", [])
        if not isinstance(index, int) or not 0 <= index < len(accessors):
            raise InputError(f"{where}: accessor {index} does not exist")
        acc = accessors[index]
        ctype, width, count = acc.get("componentType"), TYPE_WIDTH.get(acc.get("type")), acc.get("count", 0)
        if ctype not in COMPONENT_FORMAT or width is None:
            raise InputError(f"{where}, accessor {index}: unsupported componentType/type")
        fmt_char, size = COMPONENT_FORMAT[ctype], struct.calcsize(COMPONENT_FORMAT[ctype])
        n = count * width
        if "bufferView" in acc:
            view = self.doc["bufferViews"][acc["bufferView"]]
            data = self.buffers[view["buffer"]]
            start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
            stride = view.get("byteStride") or width * size
            end = start + (count - 1) * stride + width * size if count else start
            if end > view.get("byteOffset", 0) + view["byteLength"] or end > len(data):
                raise InputError(f"{where}, accessor {index}: reads past the end of its buffer view")
            if stride == width * size:
                values = array(fmt_char, data[start:start + n * size])
                if sys.byteorder != "little":
                    values.byteswap()
                values = list(values)
            else:
                row = struct.Struct(f"<{width}{fmt_char}")
                values = []
                for i in range(count):
                    values.extend(row.unpack_from(data, start + i * stride))
        else:
            values = [0] * n
        sparse = acc.get("sparse")
        if sparse:
            k = sparse["count"]
            idx = self._raw(sparse["indices"], sparse["indices"]["componentType"], 1, k)
            val = self._raw(sparse["values"], ctype, width, k)
            for j, target in enumerate(idx):
                values[target * width:(target + 1) * width] = val[j * width:(j + 1) * width]
        if acc.get("normalized") or ctype == 5126:
            scale = COMPONENT_MAX[ctype]
            values = [float(v) for v in values] if scale is None else [max(v / scale, -1.0) for v in values]
        self.cache[index] = values
        return values

    def _raw(self, part, ctype, width, count):
        view = self.doc["bufferViews"][part["bufferView"]]
        start = view.get("byteOffset", 0) + part.get("byteOffset", 0)
        fmt_char = COMPONENT_FORMAT[ctype]
        return list(struct.unpack_from(f"<{count * width}{fmt_char}", self.buffers[view["buffer"]], start))


def scene_nodes(doc, scene_index):
    """(node, world_from_node) for every node of the scene in depth-first order from its roots."""
    scenes = doc.get("scenes", [])
    if scene_index is None:
        scene_index = doc.get("scene", 0)
    if not scenes:
        roots = list(range(len(doc.get("nodes", []))))
    elif 0 <= scene_index < len(scenes):
        roots = scenes[scene_index].get("nodes", [])
    else:
        raise InputError(f"--scene-index {scene_index}: the file has {len(scenes)} scenes")
    nodes, order = doc.get("nodes", []), []
    stack = [(r, mat_identity(), ()) for r in reversed(roots)]
    while stack:
        n, parent, path = stack.pop()
        if not isinstance(n, int) or not 0 <= n < len(nodes):
            raise InputError(f"node {n} does not exist (the file has {len(nodes)} nodes)")
        if n in path:
            raise InputError(f"node {n} is its own ancestor")
        world = mat_mul(parent, mat_from_trs(nodes[n]))
        order.append((n, world))
        for child in reversed(nodes[n].get("children", [])):
            stack.append((child, world, path + (n,)))
    return order


# ---------------------------------------------------------------------------------------------------------
# Materials: what Mitsuba gets and what is dropped

def material_info(doc, index):
    """(name, base RGB, emitted RGB, doubleSided, [dropped features]) for material `index` (None = glTF's
    default material: base colour 1, metallic 1, roughness 1)."""
    if index is None:
        mat, name = {}, "gltf-default"
    else:
        mat = doc.get("materials", [])[index]
        name = mat.get("name") or f"material {index}"
    pbr = mat.get("pbrMetallicRoughness", {})
    base = [float(v) for v in pbr.get("baseColorFactor", [1.0, 1.0, 1.0, 1.0])[:3]]
    ext = mat.get("extensions", {})
    strength = float(ext.get("KHR_materials_emissive_strength", {}).get("emissiveStrength", 1.0))
    emitted = [float(v) * strength for v in mat.get("emissiveFactor", [0.0, 0.0, 0.0])]
    dropped = []
    for slot in ("baseColorTexture", "metallicRoughnessTexture"):
        if slot in pbr:
            dropped.append(slot)
    for slot in ("emissiveTexture", "normalTexture", "occlusionTexture"):
        if slot in mat:
            dropped.append(slot)
    metallic = float(pbr.get("metallicFactor", 1.0))
    specular = float(ext.get("KHR_materials_specular", {}).get("specularFactor", 1.0))
    if metallic > 0.0:
        dropped.append(f"metallic {metallic:g}")
    elif specular > 0.0:
        # A glTF dielectric has a Fresnel-weighted specular layer unless KHR_materials_specular sets it to 0.
        dropped.append(f"dielectric specular layer (roughness {float(pbr.get('roughnessFactor', 1.0)):g})")
    if mat.get("alphaMode", "OPAQUE") != "OPAQUE":
        dropped.append("alphaMode " + mat["alphaMode"])
    for known in ("KHR_materials_transmission", "KHR_materials_unlit", "KHR_materials_clearcoat",
                  "KHR_materials_sheen", "KHR_materials_volume"):
        if known in ext:
            dropped.append(known)
    return name, base, emitted, bool(mat.get("doubleSided", False)), dropped


# ---------------------------------------------------------------------------------------------------------
# Geometry

def primitive_triangles(prim, count, indices):
    """Vertex index triples of a triangle, strip or fan primitive."""
    mode = prim.get("mode", MODE_TRIANGLES)
    idx = indices if indices is not None else list(range(count))
    if mode == MODE_TRIANGLES:
        return [(idx[i], idx[i + 1], idx[i + 2]) for i in range(0, len(idx) - 2, 3)]
    if mode == MODE_STRIP:
        return [(idx[i], idx[i + 1], idx[i + 2]) if i % 2 == 0 else (idx[i + 1], idx[i], idx[i + 2])
                for i in range(len(idx) - 2)]
    if mode == MODE_FAN:
        return [(idx[0], idx[i], idx[i + 1]) for i in range(1, len(idx) - 1)]
    return None


class MeshPart:
    """One (node, primitive) in world space, ready to become a PLY."""

    def __init__(self, name, material, positions, normals, colors, triangles):
        self.name, self.material = name, material
        self.positions, self.normals, self.colors, self.triangles = positions, normals, colors, triangles


def gather_parts(doc, accessors, order, warnings):
    parts, dropped_triangles = [], 0
    meshes = doc.get("meshes", [])
    for node_index, world in order:
        node = doc["nodes"][node_index]
        if "mesh" not in node:
            continue
        mesh_index = node["mesh"]
        if not 0 <= mesh_index < len(meshes):
            raise InputError(f"node {node_index}: mesh {mesh_index} does not exist")
        mesh = meshes[mesh_index]
        if "skin" in node:
            warnings.add(f"node {node_index}: skin ignored (the mesh is rendered in its bind pose)")
        mirrored = mat_det3(world) < 0
        nmat = normal_matrix(world)
        for prim_index, prim in enumerate(mesh.get("primitives", [])):
            where = f"node {node_index}, mesh {mesh_index}, primitive {prim_index}"
            attrs = prim.get("attributes", {})
            if "POSITION" not in attrs:
                raise InputError(f"{where}: no POSITION attribute")
            if prim.get("targets"):
                warnings.add(f"{where}: morph targets ignored")
            pos = accessors.read(attrs["POSITION"], where)
            count = len(pos) // 3
            indices = accessors.read(prim["indices"], where) if "indices" in prim else None
            if indices is not None and any(not 0 <= i < count for i in indices):
                raise InputError(f"{where}: an index is out of range (the primitive has {count} vertices)")
            tris = primitive_triangles(prim, count, indices)
            if tris is None:
                warnings.add(f"{where}: mode {prim.get('mode')} (points or lines) skipped")
                continue
            world_pos = []
            for i in range(count):
                x, y, z = pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]
                world_pos.append((world[0] * x + world[1] * y + world[2] * z + world[3],
                                  world[4] * x + world[5] * y + world[6] * z + world[7],
                                  world[8] * x + world[9] * y + world[10] * z + world[11]))
            world_nrm = None
            if "NORMAL" in attrs:
                nrm = accessors.read(attrs["NORMAL"], where)
                world_nrm = [normalize((nmat[0] * nrm[3 * i] + nmat[1] * nrm[3 * i + 1] + nmat[2] * nrm[3 * i + 2],
                                        nmat[3] * nrm[3 * i] + nmat[4] * nrm[3 * i + 1] + nmat[5] * nrm[3 * i + 2],
                                        nmat[6] * nrm[3 * i] + nmat[7] * nrm[3 * i + 1] + nmat[8] * nrm[3 * i + 2]))
                             for i in range(count)]
            colors = None
            if "COLOR_0" in attrs:
                col = accessors.read(attrs["COLOR_0"], where)
                width = len(col) // count if count else 3
                colors = [tuple(col[width * i:width * i + 3]) for i in range(count)]
            kept = []
            for a, b, c in tris:
                pa, pb, pc = world_pos[a], world_pos[b], world_pos[c]
                if not all(math.isfinite(v) for v in pa + pb + pc):
                    dropped_triangles += 1
                    continue
                if not length(cross(sub(pb, pa), sub(pc, pa))) > 0.0:
                    dropped_triangles += 1
                    continue
                kept.append((a, c, b) if mirrored else (a, b, c))
            if not kept:
                continue
            material = prim.get("material")
            if material is not None and not 0 <= material < len(doc.get("materials", [])):
                raise InputError(f"{where}: material {material} does not exist")
            name = mesh.get("name") or f"mesh{mesh_index}"
            parts.append(MeshPart(f"{node_index:04d}_{prim_index}_{safe_name(name)}", material, world_pos,
                                  world_nrm, colors, kept))
    if dropped_triangles:
        warnings.add(f"{dropped_triangles} non-finite or zero-area triangles dropped")
    return parts


def safe_name(name):
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name)[:40] or "mesh"


def write_ply(path, part, base_color):
    """Binary little-endian PLY with only the vertices the triangles use. Colours are written as floats
    (linear, baseColorFactor already multiplied in), which Mitsuba exposes as the `vertex_color` attribute."""
    used = sorted({i for t in part.triangles for i in t})
    remap = {old: new for new, old in enumerate(used)}
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {len(used)}",
              "property float x", "property float y", "property float z"]
    if part.normals is not None:
        header += ["property float nx", "property float ny", "property float nz"]
    if part.colors is not None:
        header += ["property float r", "property float g", "property float b"]
    header += [f"element face {len(part.triangles)}", "property list uchar int vertex_indices", "end_header"]
    vertex = array("f")
    for i in used:
        vertex.extend(part.positions[i])
        if part.normals is not None:
            vertex.extend(part.normals[i])
        if part.colors is not None:
            c = part.colors[i]
            vertex.extend((c[0] * base_color[0], c[1] * base_color[1], c[2] * base_color[2]))
    if sys.byteorder != "little":
        vertex.byteswap()
    face = struct.Struct("<B3i")
    faces = bytearray(face.size * len(part.triangles))
    for k, (a, b, c) in enumerate(part.triangles):
        face.pack_into(faces, k * face.size, 3, remap[a], remap[b], remap[c])
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(vertex.tobytes())
        f.write(faces)


def bounds_of(parts):
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for part in parts:
        for t in part.triangles:
            for i in t:
                p = part.positions[i]
                for k in range(3):
                    lo[k], hi[k] = min(lo[k], p[k]), max(hi[k], p[k])
    if not parts:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return tuple(lo), tuple(hi)


def looks_like_interior(parts, centre):
    """rendertool's former interior test: most of the area faces the centre of the bounds. (rendertool now
    casts rays instead; --camera-json gives its exact camera.)"""
    inward = total = 0.0
    for part in parts:
        for a, b, c in part.triangles:
            pa, pb, pc = part.positions[a], part.positions[b], part.positions[c]
            area = 0.5 * length(cross(sub(pb, pa), sub(pc, pa)))
            if part.normals is not None:
                na, nb, nc = part.normals[a], part.normals[b], part.normals[c]
                n = (na[0] + nb[0] + nc[0], na[1] + nb[1] + nc[1], na[2] + nb[2] + nc[2])
            else:
                n = cross(sub(pb, pa), sub(pc, pa))
            centroid = tuple((pa[k] + pb[k] + pc[k]) / 3.0 for k in range(3))
            total += area
            if dot(n, sub(centre, centroid)) > 0.0:
                inward += area
    return total > 0.0 and inward / total > INTERIOR_SHARE


# ---------------------------------------------------------------------------------------------------------
# Camera and lights

def choose_camera(doc, order, parts, args):
    """{"position", "target", "up", "fov_y_degrees", "source", "near"} as rendertool chooses it."""
    lo, hi = bounds_of(parts)
    centre = tuple(0.5 * (lo[k] + hi[k]) for k in range(3))
    radius = 0.5 * length(sub(hi, lo))
    radius = radius if radius > 1e-6 and math.isfinite(radius) else 1.0
    if args.camera_json:
        try:
            cam = json.loads(pathlib.Path(args.camera_json).read_text())
            result = {k: [float(v) for v in cam[k]] for k in ("position", "target", "up")}
            result["fov_y_degrees"] = float(cam["fov_y_degrees"])
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise InputError(f"--camera-json {args.camera_json}: expected "
                             '{"position":[x,y,z],"target":[x,y,z],"up":[x,y,z],"fov_y_degrees":f} '
                             f"({type(e).__name__}: {e})")
        if not 0.0 < result["fov_y_degrees"] < 180.0:
            raise InputError(f"--camera-json {args.camera_json}: fov_y_degrees must lie in (0, 180)")
        if not length(sub(result["target"], result["position"])) > 0.0:
            raise InputError(f"--camera-json {args.camera_json}: position and target are the same point")
        result["source"] = f"camera JSON {args.camera_json}"
        result["near"] = None
        return result
    cameras = doc.get("cameras", [])
    for node_index, world in order:
        cam_index = doc["nodes"][node_index].get("camera")
        if cam_index is None:
            continue
        if not 0 <= cam_index < len(cameras):
            raise InputError(f"node {node_index}: camera {cam_index} does not exist")
        if args.camera_index is not None and cam_index != args.camera_index:
            continue
        camera = cameras[cam_index]
        if camera.get("type") != "perspective":
            if args.camera_index is not None:
                raise InputError(f"--camera-index {cam_index}: camera is not perspective")
            continue
        persp = camera["perspective"]
        position = (world[3], world[7], world[11])
        forward = normalize(transform_dir(world, (0.0, 0.0, -1.0)))
        up = transform_dir(world, (0.0, 1.0, 0.0))
        up = normalize(sub(up, tuple(forward[k] * dot(up, forward) for k in range(3))))
        to_focus = length(sub(centre, position))
        distance = to_focus if to_focus > 1e-4 else 1.0
        return {"position": list(position), "target": [position[k] + forward[k] * distance for k in range(3)],
                "up": list(up), "fov_y_degrees": math.degrees(float(persp["yfov"])),
                "near": persp.get("znear"), "source": f"glTF camera {cam_index} (node {node_index})"}
    if args.camera_index is not None:
        raise InputError(f"--camera-index {args.camera_index}: no node of the scene places that camera")
    if looks_like_interior(parts, centre):
        half = tuple(0.5 * (hi[k] - lo[k]) for k in range(3))
        axis = (1.0, 0.0, 0.0) if half[0] > half[2] else (0.0, 0.0, 1.0)
        reach = max(dot(half, axis), 1e-3)
        return {"position": [centre[k] + axis[k] * 0.5 * reach for k in range(3)],
                "target": [centre[k] - axis[k] * reach for k in range(3)], "up": [0.0, 1.0, 0.0],
                "fov_y_degrees": INTERIOR_FOV_DEGREES, "near": None, "source": "default, inside the scene"}
    fov_y = math.radians(DEFAULT_FOV_DEGREES)
    fov_x = 2.0 * math.atan(args.width / args.height * math.tan(0.5 * fov_y))
    distance = radius / math.sin(0.5 * min(fov_y, fov_x))
    direction = normalize((0.4, 0.3, 1.0))
    return {"position": [centre[k] + direction[k] * distance for k in range(3)], "target": list(centre),
            "up": [0.0, 1.0, 0.0], "fov_y_degrees": DEFAULT_FOV_DEGREES, "near": None,
            "source": "default, framing the bounds"}


def punctual_lights(doc, order, warnings):
    defs = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    lights = []
    for node_index, world in order:
        ref = doc["nodes"][node_index].get("extensions", {}).get("KHR_lights_punctual")
        if ref is None:
            continue
        index = ref.get("light")
        if not isinstance(index, int) or not 0 <= index < len(defs):
            raise InputError(f"node {node_index}: KHR_lights_punctual light {index} does not exist")
        light = defs[index]
        color = [max(float(c), 0.0) for c in light.get("color", [1.0, 1.0, 1.0])]
        intensity = max(float(light.get("intensity", 1.0)), 0.0)
        if light.get("range"):
            warnings.add(f"light {index}: range {light['range']} ignored (Mitsuba's lights have none)")
        kind = light.get("type")
        if kind not in ("point", "spot", "directional"):
            warnings.add(f"light {index}: type {kind!r} is unknown; skipped")
            continue
        entry = {"type": kind, "value": [c * intensity for c in color], "gltf_light": index,
                 "position": [world[3], world[7], world[11]],
                 "direction": list(normalize(transform_dir(world, (0.0, 0.0, -1.0))))}
        if kind == "spot":
            spot = light.get("spot", {})
            outer = min(max(float(spot.get("outerConeAngle", math.pi / 4)), 1e-4), math.pi / 2)
            inner = min(max(float(spot.get("innerConeAngle", 0.0)), 0.0), outer * 0.9999)
            entry["outer_degrees"], entry["inner_degrees"] = math.degrees(outer), math.degrees(inner)
        lights.append(entry)
    return lights


def any_perpendicular(d):
    helper = (0.0, 1.0, 0.0) if abs(d[1]) < 0.9 else (1.0, 0.0, 0.0)
    return normalize(cross(d, helper))


# ---------------------------------------------------------------------------------------------------------
# XML

def sub_element(parent, tag, **attrs):
    return ET.SubElement(parent, tag, {k: str(v) for k, v in attrs.items()})


def build_xml(args, camera, parts, materials, lights, env, near, far, notes):
    root = ET.Element("scene", version="3.0.0")
    for line in notes:
        root.append(ET.Comment(" " + line.replace("--", "") + " "))  # XML comments must not hold "--"
    integrator = sub_element(root, "integrator", type="path", id="integrator")
    sub_element(integrator, "integer", name="max_depth", value=args.max_depth + 1)
    sub_element(integrator, "integer", name="rr_depth", value=args.rr_start_bounce + 1)
    sub_element(integrator, "boolean", name="hide_emitters", value="false")

    sensor = sub_element(root, "sensor", type="perspective", id="camera")
    sub_element(sensor, "string", name="fov_axis", value="y")
    sub_element(sensor, "float", name="fov", value=f"{camera['fov_y_degrees']:.9g}")
    sub_element(sensor, "float", name="near_clip", value=f"{near:.9g}")
    sub_element(sensor, "float", name="far_clip", value=f"{far:.9g}")
    to_world = sub_element(sensor, "transform", name="to_world")
    sub_element(to_world, "lookat", origin=fmt(camera["position"]), target=fmt(camera["target"]),
                up=fmt(camera["up"]))
    sampler = sub_element(sensor, "sampler", type="independent")
    sub_element(sampler, "integer", name="sample_count", value=args.spp)
    film = sub_element(sensor, "film", type="hdrfilm", id="film")
    sub_element(film, "integer", name="width", value=args.width)
    sub_element(film, "integer", name="height", value=args.height)
    sub_element(film, "string", name="pixel_format", value="rgb")
    sub_element(film, "string", name="component_format", value="float32")
    sub_element(film, "rfilter", type="box")

    for (key, vertex_colored), mat in sorted(materials.items(), key=lambda kv: (str(kv[0][0]), kv[0][1])):
        if mat["double_sided"]:
            diffuse = sub_element(sub_element(root, "bsdf", type="twosided", id=mat["id"]), "bsdf", type="diffuse")
        else:
            diffuse = sub_element(root, "bsdf", type="diffuse", id=mat["id"])
        if vertex_colored:
            tex = sub_element(diffuse, "texture", type="mesh_attribute", name="reflectance")
            sub_element(tex, "string", name="name", value="vertex_color")
        else:
            sub_element(diffuse, "rgb", name="reflectance", value=fmt(mat["base"]))

    for part in parts:
        shape = sub_element(root, "shape", type="ply", id=part.name)
        sub_element(shape, "string", name="filename", value=part.file)
        if part.normals is None:
            # glTF: a primitive without normals is flat-shaded; Mitsuba would otherwise smooth it.
            sub_element(shape, "boolean", name="face_normals", value="true")
        sub_element(shape, "ref", id=part.bsdf_id)
        if part.emitted is not None:
            emitter = sub_element(shape, "emitter", type="area")
            sub_element(emitter, "rgb", name="radiance", value=fmt(part.emitted))

    for light in lights:
        if light["type"] == "point":
            emitter = sub_element(root, "emitter", type="point")
            sub_element(emitter, "point", name="position", value=fmt(light["position"]))
            sub_element(emitter, "rgb", name="intensity", value=fmt(light["value"]))
        elif light["type"] == "spot":
            emitter = sub_element(root, "emitter", type="spot")
            transform = sub_element(emitter, "transform", name="to_world")
            target = [light["position"][k] + light["direction"][k] for k in range(3)]
            sub_element(transform, "lookat", origin=fmt(light["position"]), target=fmt(target),
                        up=fmt(any_perpendicular(light["direction"])))
            sub_element(emitter, "rgb", name="intensity", value=fmt(light["value"]))
            sub_element(emitter, "float", name="cutoff_angle", value=f"{light['outer_degrees']:.9g}")
            sub_element(emitter, "float", name="beam_width", value=f"{light['inner_degrees']:.9g}")
        else:
            emitter = sub_element(root, "emitter", type="directional")
            sub_element(emitter, "vector", name="direction", value=fmt(light["direction"]))
            sub_element(emitter, "rgb", name="irradiance", value=fmt(light["value"]))

    if env is not None:
        emitter = sub_element(root, "emitter", type="constant", id="environment")
        sub_element(emitter, "rgb", name="radiance", value=fmt(env))
    ET.indent(root, space="    ")
    return ET.ElementTree(root)


def parse_env(text):
    if text is None or text == "none":
        return text
    try:
        rgb = [float(v) for v in text.split(",")]
    except ValueError:
        rgb = []
    if len(rgb) != 3 or not all(math.isfinite(v) and v >= 0.0 for v in rgb):
        raise InputError(f"--env {text}: expected R,G,B (finite, not negative) or none")
    return rgb


def convert(args):
    warnings = set()
    scene_path = pathlib.Path(args.scene)
    out_path = pathlib.Path(args.out)
    if not out_path.parent.is_dir():
        raise InputError(f"output directory {out_path.parent} does not exist")
    if args.width < 1 or args.height < 1 or args.spp < 1 or args.max_depth < 0 or args.rr_start_bounce < 0:
        raise InputError("--width, --height and --spp must be at least 1, --max-depth and --rr-start-bounce at least 0")
    env_arg = parse_env(args.env)
    doc, buffers = load_gltf(scene_path)
    required = set(doc.get("extensionsRequired", [])) - {"KHR_materials_emissive_strength",
                                                         "KHR_lights_punctual", "KHR_materials_specular"}
    if required:
        raise InputError(f"{scene_path}: requires unsupported extensions {', '.join(sorted(required))}")
    order = scene_nodes(doc, args.scene_index)
    parts = gather_parts(doc, Accessors(doc, buffers), order, warnings)
    lights = punctual_lights(doc, order, warnings)

    mesh_dir = out_path.parent / (out_path.stem + "_meshes")
    mesh_dir.mkdir(exist_ok=True)
    for stale in mesh_dir.glob("*.ply"):
        stale.unlink()
    materials, emissive_shapes = {}, 0
    for part in parts:
        name, base, emitted, double_sided, dropped = material_info(doc, part.material)
        label = f"material {part.material} ({name})" if part.material is not None else "the default material"
        if dropped:
            warnings.add(f"{label}: rendered as Lambertian diffuse; dropped " + ", ".join(dropped))
        key = (part.material, part.colors is not None)
        if key not in materials:
            suffix = "default" if part.material is None else str(part.material)
            materials[key] = {"id": f"bsdf-{suffix}" + ("-vertex-color" if key[1] else ""), "base": base,
                              "double_sided": double_sided}
        part.bsdf_id = materials[key]["id"]
        part.emitted = emitted if max(emitted) > 0.0 else None
        if part.emitted is not None:
            emissive_shapes += 1
            if double_sided:
                warnings.add(f"{label}: double-sided emission; Mitsuba's area light emits on the normal's side only")
        part.file = f"{mesh_dir.name}/{part.name}.ply"
        write_ply(mesh_dir / f"{part.name}.ply", part, base)

    if env_arg == "none":
        env, env_reason = None, "none (--env none)"
    elif env_arg is not None:
        env, env_reason = env_arg, "constant (--env)"
    elif emissive_shapes == 0 and not lights:
        env, env_reason = [1.0, 1.0, 1.0], "constant white: the scene has no emission and no punctual light"
    else:
        env, env_reason = None, "none: the scene's own lights light it"

    camera = choose_camera(doc, order, parts, args)
    lo, hi = bounds_of(parts)
    extent = length(sub(hi, lo)) + length(sub(camera["position"], [0.5 * (lo[k] + hi[k]) for k in range(3)]))
    extent = extent if extent > 0.0 else 1.0
    near = float(camera["near"]) if camera.get("near") else 1e-4 * extent
    far = 100.0 * extent

    notes = [f"written by rendertool tools/mitsuba/gltf_to_mitsuba.py from {scene_path.name}",
             f"rendertool max-depth {args.max_depth} (bounces) = Mitsuba max_depth {args.max_depth + 1} "
             f"(path segments); Russian roulette from bounce {args.rr_start_bounce} (the camera ray's hit is bounce 0) "
             f"= rr_depth {args.rr_start_bounce + 1}",
             f"camera: {camera['source']}; environment: {env_reason}"]
    notes += [f"dropped: {w}" for w in sorted(warnings)]
    tree = build_xml(args, camera, parts, materials, lights, env, near, far, notes)
    tmp = out_path.with_name(out_path.name + ".tmp")
    tree.write(tmp, encoding="utf-8", xml_declaration=True)
    os.replace(tmp, out_path)

    triangles = sum(len(p.triangles) for p in parts)
    print(f"gltf_to_mitsuba: wrote {out_path} ({len(parts)} shapes, {triangles} triangles in {mesh_dir.name}/, "
          f"{emissive_shapes} emissive, {len(lights)} punctual lights, environment {env_reason})")
    print(f"gltf_to_mitsuba: camera {camera['source']}: from {fmt(camera['position'])} at {fmt(camera['target'])}, "
          f"fov {camera['fov_y_degrees']:.4g} deg; {args.width}x{args.height}, {args.spp} spp, "
          f"max_depth {args.max_depth + 1}, rr_depth {args.rr_start_bounce + 1}")
    for w in sorted(warnings):
        print(f"gltf_to_mitsuba: warning: {w}", file=sys.stderr)
    return 0


def parse_args(argv):
    p = argparse.ArgumentParser(description="Converts a glTF 2.0 scene to a Mitsuba 3 XML scene with PLY meshes.")
    p.add_argument("scene", help="glTF 2.0 scene (.gltf or .glb)")
    p.add_argument("out", help="Mitsuba scene to write (.xml); meshes go to OUT_meshes/ beside it")
    p.add_argument("--width", type=int, default=512, help="image width (default 512, as rendertool)")
    p.add_argument("--height", type=int, default=384, help="image height (default 384, as rendertool)")
    p.add_argument("--spp", type=int, default=4, help="samples per pixel (default 4, as rendertool)")
    p.add_argument("--max-depth", type=int, default=5,
                   help="rendertool's --max-depth: bounces (0 = only emitters seen directly); default 5")
    p.add_argument("--rr-start-bounce", type=int, default=3,
                   help="rendertool's first bounce with Russian roulette, the camera ray's hit being bounce 0 "
                        "(default 3, as rendertool)")
    p.add_argument("--camera-json", help='{"position":[x,y,z],"target":[x,y,z],"up":[x,y,z],"fov_y_degrees":f}')
    p.add_argument("--camera-index", type=int, help="glTF camera to use (default: the first one placed)")
    p.add_argument("--scene-index", type=int, help="glTF scene to flatten (default: the file's)")
    p.add_argument("--env", help="constant environment R,G,B, or none (default: white if the scene has no light)")
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    try:
        return convert(args)
    except InputError as e:
        print(f"gltf_to_mitsuba: error: {e}", file=sys.stderr)
        return 2
    except (KeyError, IndexError, TypeError, ValueError, struct.error) as e:
        # Checks above name the glTF object where a benchmark scene could plausibly go wrong; anything
        # else malformed still ends in one sentence rather than a traceback.
        print(f"gltf_to_mitsuba: error: {args.scene} is malformed glTF ({type(e).__name__}: {e})", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
