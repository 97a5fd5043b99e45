#!/usr/bin/env python3
"""Generates glint's bundled test scenes (glTF 2.0, one self-contained .gltf each with
base64 data: URIs). Run from anywhere: `python3 scenes/generate_scenes.py`. Standard
library only; the output is deterministic, so re-running it reproduces the committed
files byte for byte.

Scenes (named by feature, yocto-gl style):
  mr_spheres    3 x 3 spheres sweeping metallic (rows) and roughness (columns)
  furnace       one white Lambertian sphere (for white-furnace tests)
  skin_basic    a two-joint skinned column bending over 2 s (LINEAR rotation)
  morph_basic   a quad with one POSITION morph target, weights animated 0 -> 1 -> 0
  alpha_modes   four quads: OPAQUE, MASK below and above cutoff, BLEND 50 %
  emissive_quad an emissive panel (KHR_materials_emissive_strength) above a sphere
  glass         KHR_materials_transmission: a clear and a frosted sphere and a tinted
                pane in the sun, in front of a red sphere, on a grey floor
  sheen         KHR_materials_sheen: a velvet-blue sphere without the layer, the same
                with a white sheen (roughness 0.3), and a red one with a pink sheen
                (roughness 0.8)
  anisotropy    KHR_materials_anisotropy: three brushed-steel spheres with tangents
                along the parallels: isotropic, stretched along the parallels (strength
                0.8) and along the meridians (rotation pi/2)
  iridescence   KHR_materials_iridescence: a near-black glossy sphere under a 300 nm
                film, the same under a 600 nm film, and a gold sphere under a 250 nm
                film of IOR 1.8
  volume        KHR_materials_volume: a clear, dispersive glass ball (IOR 1.5, Abbe
                number 20, KHR_materials_dispersion), a frosted one
                (roughness 0.3) and an amber one that absorbs over 0.25 m, in front of
                coloured stripes on a grey floor
  diffuse_transmission  KHR_materials_diffuse_transmission: three green sheets with
                the sun behind them: opaque, transmitting half of the diffuse light
                in yellow-green, and all of it in red, on a grey floor
"""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

FLOAT, USHORT, UINT = 5126, 5123, 5125


class Builder:
    """Accumulates one binary buffer plus the glTF JSON that points into it."""

    def __init__(self):
        self.bin = bytearray()
        self.cache = {}  # id(list) -> accessor, so meshes can share vertex data
        self.gltf = {
            "asset": {"version": "2.0", "generator": "glint scenes/generate_scenes.py"},
            "buffers": [], "bufferViews": [], "accessors": [], "meshes": [],
            "materials": [], "nodes": [], "scenes": [{"nodes": []}], "scene": 0,
        }

    def _view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.bin += data
        self.gltf["bufferViews"].append(view)
        return len(self.gltf["bufferViews"]) - 1

    def accessor(self, values, kind, component=FLOAT, target=None, minmax=False):
        key = (id(values), kind, component)
        if key in self.cache:
            return self.cache[key][1]
        # Keep `values` alive with the entry so that its id() is never reused.
        self.cache[key] = (values, self._accessor(values, kind, component, target, minmax))
        return self.cache[key][1]

    def _accessor(self, values, kind, component, target, minmax):
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}[kind]
        fmt = {FLOAT: "f", USHORT: "H", UINT: "I"}[component]
        flat = [c for v in values for c in (v if isinstance(v, (list, tuple)) else [v])]
        data = struct.pack("<%d%s" % (len(flat), fmt), *flat)
        acc = {"bufferView": self._view(data, target), "componentType": component,
               "count": len(flat) // n, "type": kind}
        if minmax:
            acc["min"] = [min(flat[i::n]) for i in range(n)]
            acc["max"] = [max(flat[i::n]) for i in range(n)]
        self.gltf["accessors"].append(acc)
        return len(self.gltf["accessors"]) - 1

    def material(self, **m):
        self.gltf["materials"].append(m)
        return len(self.gltf["materials"]) - 1

    def mesh(self, positions, normals, indices, material, uvs=None, extra=None, targets=None):
        attrs = {"POSITION": self.accessor(positions, "VEC3", target=34962, minmax=True),
                 "NORMAL": self.accessor(normals, "VEC3", target=34962)}
        if uvs:
            attrs["TEXCOORD_0"] = self.accessor(uvs, "VEC2", target=34962)
        for key, (values, kind, comp) in (extra or {}).items():
            attrs[key] = self.accessor(values, kind, comp, target=34962)
        prim = {"attributes": attrs, "material": material,
                "indices": self.accessor(indices, "SCALAR", UINT if max(indices) > 65535 else USHORT,
                                         target=34963)}
        if targets:
            prim["targets"] = [{"POSITION": self.accessor(t, "VEC3", minmax=True)} for t in targets]
        self.gltf["meshes"].append({"primitives": [prim]})
        return len(self.gltf["meshes"]) - 1

    def node(self, root=True, **n):
        self.gltf["nodes"].append(n)
        index = len(self.gltf["nodes"]) - 1
        if root:
            self.gltf["scenes"][0]["nodes"].append(index)
        return index

    def write(self, name):
        self.gltf["buffers"] = [{
            "byteLength": len(self.bin),
            "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        g = {k: v for k, v in self.gltf.items() if v != []}
        path = os.path.join(HERE, name + ".gltf")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(g, f, indent=1, sort_keys=True)
            f.write("\n")
        print("wrote", os.path.relpath(path))


def r(x):
    """Rounds to float32-exact 6 decimals so the files are stable across platforms."""
    return round(x, 6)


def sphere(radius=1.0, rings=24, segments=48):
    pos, nrm, uv, idx = [], [], [], []
    for i in range(rings + 1):
        theta = math.pi * i / rings
        for j in range(segments + 1):
            phi = 2 * math.pi * j / segments
            n = (math.sin(theta) * math.sin(phi), math.cos(theta), math.sin(theta) * math.cos(phi))
            nrm.append([r(c) for c in n])
            pos.append([r(radius * c) for c in n])
            uv.append([r(j / segments), r(i / rings)])
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            # Counter-clockwise seen from outside (glTF front faces); the triangles
            # that collapse onto a pole are left out.
            if i > 0:
                idx += [a, b, a + 1]
            if i < rings - 1:
                idx += [a + 1, b, b + 1]
    return pos, nrm, uv, idx


def quad(w=1.0, h=1.0, z=0.0):
    pos = [[-w / 2, -h / 2, z], [w / 2, -h / 2, z], [w / 2, h / 2, z], [-w / 2, h / 2, z]]
    return pos, [[0, 0, 1]] * 4, [[0, 1], [1, 1], [1, 0], [0, 0]], [0, 1, 2, 0, 2, 3]


def mr_spheres():
    b = Builder()
    pos, nrm, uv, idx = sphere(0.45)
    for row, metallic in enumerate([0.0, 0.5, 1.0]):
        for col, rough in enumerate([0.05, 0.4, 0.9]):
            m = b.material(name="metal%.1f_rough%.2f" % (metallic, rough),
                           pbrMetallicRoughness={"baseColorFactor": [0.9, 0.55, 0.2, 1.0],
                                                 "metallicFactor": metallic, "roughnessFactor": rough})
            mesh = b.mesh(pos, nrm, idx, m, uv)
            b.node(mesh=mesh, name="sphere_%d_%d" % (row, col), translation=[col - 1.0, 1.0 - row, 0.0])
    b.write("mr_spheres")


def furnace():
    b = Builder()
    pos, nrm, uv, idx = sphere(1.0, 48, 96)
    m = b.material(name="white_lambert", pbrMetallicRoughness={"baseColorFactor": [1, 1, 1, 1],
                                                               "metallicFactor": 0.0,
                                                               "roughnessFactor": 1.0})
    b.node(mesh=b.mesh(pos, nrm, idx, m, uv), name="sphere")
    b.write("furnace")


def skin_basic():
    b = Builder()
    # A square column 2 units tall, 8 rings; vertices below y=1 follow joint 0, above
    # joint 1, blended across the middle ring.
    pos, nrm, idx, joints, weights = [], [], [], [], []
    rings, half = 8, 0.2
    corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
    normals = [(0, -1), (1, 0), (0, 1), (-1, 0)]
    for i in range(rings + 1):
        y = 2.0 * i / rings
        w1 = min(1.0, max(0.0, (y - 0.75) / 0.5))
        for side in range(4):
            for k in (0, 1):
                cx, cz = corners[(side + k) % 4]
                nx, nz = normals[side]
                pos.append([cx, y, cz])
                nrm.append([nx, 0.0, nz])
                joints.append([0, 1, 0, 0])
                weights.append([r(1 - w1), r(w1), 0.0, 0.0])
    for i in range(rings):
        for side in range(4):
            a = i * 8 + side * 2
            c = a + 8
            idx += [a, c + 1, a + 1, a, c, c + 1]
    m = b.material(name="column", pbrMetallicRoughness={"baseColorFactor": [0.3, 0.6, 0.9, 1],
                                                        "metallicFactor": 0.0, "roughnessFactor": 0.6})
    mesh = b.mesh(pos, nrm, idx, m, extra={"JOINTS_0": (joints, "VEC4", USHORT),
                                           "WEIGHTS_0": (weights, "VEC4", FLOAT)})
    root = b.node(name="joint0", children=[1])
    b.node(root=False, name="joint1", translation=[0.0, 1.0, 0.0])
    ibm = b.accessor([[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                      [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1]], "MAT4")
    b.gltf["skins"] = [{"joints": [root, 1], "inverseBindMatrices": ibm, "skeleton": root}]
    b.node(name="column", mesh=mesh, skin=0)
    times = b.accessor([0.0, 1.0, 2.0], "SCALAR", minmax=True)
    s = math.sin(math.radians(45) / 2)
    rots = b.accessor([[0, 0, 0, 1], [0, 0, r(s), r(math.cos(math.radians(45) / 2))], [0, 0, 0, 1]], "VEC4")
    b.gltf["animations"] = [{"name": "bend", "samplers": [{"input": times, "output": rots,
                                                           "interpolation": "LINEAR"}],
                             "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}]}]
    b.write("skin_basic")


def morph_basic():
    b = Builder()
    pos, nrm, uv, idx = quad(2.0, 2.0)
    target = [[0, 0, 0], [0, 0, 0], [0, 0.5, 0.5], [0, 0.5, 0.5]]
    m = b.material(name="sheet", doubleSided=True,
                   pbrMetallicRoughness={"baseColorFactor": [0.8, 0.3, 0.3, 1], "metallicFactor": 0.0,
                                         "roughnessFactor": 0.5})
    mesh = b.mesh(pos, nrm, idx, m, uv, targets=[target])
    b.gltf["meshes"][mesh]["weights"] = [0.0]
    b.node(name="sheet", mesh=mesh)
    times = b.accessor([0.0, 1.0, 2.0], "SCALAR", minmax=True)
    w = b.accessor([0.0, 1.0, 0.0], "SCALAR")
    b.gltf["animations"] = [{"name": "lift", "samplers": [{"input": times, "output": w}],
                             "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]
    b.write("morph_basic")


def alpha_modes():
    b = Builder()
    pos, nrm, uv, idx = quad(0.9, 0.9)
    specs = [("opaque", {}, 1.0), ("mask_hidden", {"alphaMode": "MASK"}, 0.3),
             ("mask_shown", {"alphaMode": "MASK", "alphaCutoff": 0.25}, 0.3),
             ("blend_half", {"alphaMode": "BLEND"}, 0.5)]
    for i, (name, extra, alpha) in enumerate(specs):
        m = b.material(name=name, doubleSided=True,
                       pbrMetallicRoughness={"baseColorFactor": [0.2, 0.7, 0.3, alpha],
                                             "metallicFactor": 0.0, "roughnessFactor": 0.7}, **extra)
        b.node(name=name, mesh=b.mesh(pos, nrm, idx, m, uv), translation=[i - 1.5, 0.0, 0.0])
    b.write("alpha_modes")


def emissive_quad():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_emissive_strength"]
    pos, nrm, uv, idx = sphere(0.5)
    grey = b.material(name="grey", pbrMetallicRoughness={"baseColorFactor": [0.7, 0.7, 0.7, 1],
                                                         "metallicFactor": 0.0, "roughnessFactor": 0.8})
    b.node(name="sphere", mesh=b.mesh(pos, nrm, idx, grey, uv))
    qpos, qnrm, quv, qidx = quad(1.0, 1.0)
    lamp = b.material(name="lamp", emissiveFactor=[1.0, 0.9, 0.7],
                      extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 4.0}},
                      pbrMetallicRoughness={"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0.0})
    # Quad faces +Z; rotate -90 degrees about X so it faces down (-Y), 1.2 above.
    s = math.sin(math.radians(90) / 2)
    b.node(name="lamp", mesh=b.mesh(qpos, qnrm, qidx, lamp, quv), translation=[0.0, 1.2, 0.0],
           rotation=[r(s), 0.0, 0.0, r(math.cos(math.radians(90) / 2))])
    b.write("emissive_quad")


def grey_floor(b):
    """A 3 x 2.6 grey, rough floor under the scene's objects (glass and volume)."""
    down = math.sin(math.radians(-90) / 2), math.cos(math.radians(-90) / 2)
    fpos, fnrm, fuv, fidx = quad(3.0, 2.6)
    floor = b.material(name="floor", pbrMetallicRoughness={"baseColorFactor": [0.6, 0.6, 0.6, 1],
                                                           "metallicFactor": 0.0, "roughnessFactor": 0.9})
    # The quad faces +Z; -90 degrees about X turns it to face up (+Y).
    b.node(name="floor", mesh=b.mesh(fpos, fnrm, fidx, floor, fuv), translation=[0.0, 0.0, -0.4],
           rotation=[r(down[0]), 0.0, 0.0, r(down[1])])


def glass():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_transmission", "KHR_lights_punctual"]
    grey_floor(b)
    pos, nrm, uv, idx = sphere(0.4, 32, 64)
    red = b.material(name="red", pbrMetallicRoughness={"baseColorFactor": [0.8, 0.1, 0.08, 1],
                                                       "metallicFactor": 0.0, "roughnessFactor": 0.6})
    b.node(name="red_sphere", mesh=b.mesh(pos, nrm, idx, red, uv), translation=[0.0, 0.4, -1.2])
    for name, x, rough in (("clear_glass", -0.9, 0.0), ("frosted_glass", 0.9, 0.35)):
        m = b.material(name=name, doubleSided=True,
                       extensions={"KHR_materials_transmission": {"transmissionFactor": 1.0}},
                       pbrMetallicRoughness={"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0,
                                             "roughnessFactor": rough})
        b.node(name=name, mesh=b.mesh(pos, nrm, idx, m, uv), translation=[x, 0.4, 0.0])
    ppos, pnrm, puv, pidx = quad(0.7, 0.7)
    amber = b.material(name="amber_pane", doubleSided=True,
                       extensions={"KHR_materials_transmission": {"transmissionFactor": 0.8}},
                       pbrMetallicRoughness={"baseColorFactor": [1.0, 0.6, 0.2, 1], "metallicFactor": 0.0,
                                             "roughnessFactor": 0.0})
    b.node(name="amber_pane", mesh=b.mesh(ppos, pnrm, pidx, amber, puv), translation=[0.0, 0.36, 0.4])
    # A sun from the upper right front: light's -Z turned down and sideways.
    b.gltf["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "intensity": 2.0, "color": [1.0, 0.97, 0.9], "name": "sun"}]}}
    q = (-0.3971313, 0.3099755, 0.144544, 0.8516507)  # about X by -50, then about Y by 40 degrees
    b.node(name="sun", rotation=[r(c) for c in q], extensions={"KHR_lights_punctual": {"light": 0}})
    b.write("glass")


def sheen():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_sheen"]
    pos, nrm, uv, idx = sphere(0.45, 32, 64)
    spheres = (("velvet_no_sheen", -1.0, [0.05, 0.08, 0.35], None),
               ("velvet_white_sheen", 0.0, [0.05, 0.08, 0.35],
                {"sheenColorFactor": [0.9, 0.9, 0.9], "sheenRoughnessFactor": 0.3}),
               ("red_pink_sheen", 1.0, [0.45, 0.03, 0.05],
                {"sheenColorFactor": [1.0, 0.55, 0.7], "sheenRoughnessFactor": 0.8}))
    for name, x, base, ext in spheres:
        extra = {"extensions": {"KHR_materials_sheen": ext}} if ext else {}
        m = b.material(name=name, pbrMetallicRoughness={"baseColorFactor": base + [1.0],
                                                        "metallicFactor": 0.0, "roughnessFactor": 0.9},
                       **extra)
        b.node(name=name, mesh=b.mesh(pos, nrm, idx, m, uv), translation=[x, 0.0, 0.0])
    b.write("sheen")


def sphere_tangents(rings, segments):
    """Unit tangents along increasing u (the parallels) for sphere(); w = -1 makes the
    bitangent w (N x T) point along increasing v (toward the south pole)."""
    tan = []
    for i in range(rings + 1):
        for j in range(segments + 1):
            phi = 2 * math.pi * j / segments
            tan.append([r(math.cos(phi)), 0.0, r(-math.sin(phi)), -1.0])
    return tan


def anisotropy():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_anisotropy"]
    pos, nrm, uv, idx = sphere(0.45, 32, 64)
    tan = sphere_tangents(32, 64)
    spheres = (("steel_isotropic", -1.0, None),
               ("steel_along_parallels", 0.0, {"anisotropyStrength": 0.8}),
               ("steel_along_meridians", 1.0,
                {"anisotropyStrength": 0.8, "anisotropyRotation": r(math.pi / 2)}))
    for name, x, ext in spheres:
        extra = {"extensions": {"KHR_materials_anisotropy": ext}} if ext else {}
        m = b.material(name=name, pbrMetallicRoughness={"baseColorFactor": [0.9, 0.9, 0.88, 1.0],
                                                        "metallicFactor": 1.0, "roughnessFactor": 0.3},
                       **extra)
        b.node(name=name, mesh=b.mesh(pos, nrm, idx, m, uv, extra={"TANGENT": (tan, "VEC4", FLOAT)}),
               translation=[x, 0.0, 0.0])
    b.write("anisotropy")


def iridescence():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_iridescence"]
    pos, nrm, uv, idx = sphere(0.45, 32, 64)
    spheres = (("film_300nm", -1.0, [0.02, 0.02, 0.02], 0.0,
                {"iridescenceFactor": 1.0, "iridescenceThicknessMaximum": 300.0}),
               ("film_600nm", 0.0, [0.02, 0.02, 0.02], 0.0,
                {"iridescenceFactor": 1.0, "iridescenceThicknessMaximum": 600.0}),
               ("gold_film_250nm", 1.0, [1.0, 0.78, 0.34], 1.0,
                {"iridescenceFactor": 1.0, "iridescenceIor": 1.8,
                 "iridescenceThicknessMaximum": 250.0}))
    for name, x, base, metal, ext in spheres:
        m = b.material(name=name, pbrMetallicRoughness={"baseColorFactor": base + [1.0],
                                                        "metallicFactor": metal, "roughnessFactor": 0.25},
                       extensions={"KHR_materials_iridescence": ext})
        b.node(name=name, mesh=b.mesh(pos, nrm, idx, m, uv), translation=[x, 0.0, 0.0])
    b.write("iridescence")


def volume():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_transmission", "KHR_materials_volume",
                                "KHR_materials_ior", "KHR_materials_dispersion"]
    grey_floor(b)
    # Vertical stripes behind the balls: the lens effect flips and shrinks them.
    spos, snrm, suv, sidx = quad(0.3, 1.2)
    for k, color in enumerate(([0.8, 0.1, 0.08], [0.9, 0.9, 0.9], [0.1, 0.2, 0.8], [0.9, 0.75, 0.1],
                               [0.8, 0.1, 0.08], [0.9, 0.9, 0.9], [0.1, 0.2, 0.8], [0.9, 0.75, 0.1])):
        m = b.material(name="stripe%d" % k, pbrMetallicRoughness={"baseColorFactor": color + [1],
                                                                  "metallicFactor": 0.0,
                                                                  "roughnessFactor": 0.8})
        b.node(name="stripe%d" % k, mesh=b.mesh(spos, snrm, sidx, m, suv),
               translation=[r(-1.05 + 0.3 * k), 0.6, -1.2])
    pos, nrm, uv, idx = sphere(0.4, 48, 96)
    for name, x, rough, volume_ext in (
            ("clear_glass", -0.9, 0.0, {"thicknessFactor": 0.8, "dispersion": 1.0}),
            ("frosted_glass", 0.0, 0.3, {"thicknessFactor": 0.8}),
            ("amber_glass", 0.9, 0.0, {"thicknessFactor": 0.8, "attenuationDistance": 0.25,
                                       "attenuationColor": [0.95, 0.55, 0.15]})):
        # Single-sided: doubleSided has no effect on volume boundaries.
        ext = {"KHR_materials_transmission": {"transmissionFactor": 1.0},
               "KHR_materials_volume": {k: v for k, v in volume_ext.items() if k != "dispersion"},
               "KHR_materials_ior": {"ior": 1.5}}
        if "dispersion" in volume_ext:
            ext["KHR_materials_dispersion"] = {"dispersion": volume_ext["dispersion"]}
        m = b.material(name=name, extensions=ext,
                       pbrMetallicRoughness={"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0,
                                             "roughnessFactor": rough})
        b.node(name=name, mesh=b.mesh(pos, nrm, idx, m, uv), translation=[x, 0.4, 0.0])
    b.write("volume")


def diffuse_transmission():
    b = Builder()
    b.gltf["extensionsUsed"] = ["KHR_materials_diffuse_transmission", "KHR_lights_punctual"]
    grey_floor(b)
    spos, snrm, suv, sidx = quad(0.7, 0.9)
    leaf = {"baseColorFactor": [0.25, 0.55, 0.12, 1], "metallicFactor": 0.0, "roughnessFactor": 0.6}
    for name, x, ext in (
            ("opaque_sheet", -0.9, None),
            ("half_sheet", 0.0, {"diffuseTransmissionFactor": 0.5,
                                 "diffuseTransmissionColorFactor": [0.6, 0.9, 0.2]}),
            ("red_sheet", 0.9, {"diffuseTransmissionFactor": 1.0,
                                "diffuseTransmissionColorFactor": [1.0, 0.2, 0.1]})):
        m = b.material(name=name, doubleSided=True, pbrMetallicRoughness=dict(leaf),
                       **({"extensions": {"KHR_materials_diffuse_transmission": ext}} if ext else {}))
        b.node(name=name, mesh=b.mesh(spos, snrm, sidx, m, suv), translation=[x, 0.46, 0.0])
    # The sun behind the sheets, shining toward the camera's side (+Z), down and a
    # little toward +X: the light's -Z turned onto that direction.
    d = (0.25, -0.5, 0.83)
    n = math.sqrt(sum(c * c for c in d))
    d = [c / n for c in d]
    q = [d[1], -d[0], 0.0, 1.0 - d[2]]  # rotates (0, 0, -1) onto d: (a x b, 1 + a.b)
    qn = math.sqrt(sum(c * c for c in q))
    b.gltf["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "intensity": 3.0, "color": [1.0, 0.97, 0.9], "name": "sun"}]}}
    b.node(name="sun", rotation=[r(c / qn) for c in q], extensions={"KHR_lights_punctual": {"light": 0}})
    b.write("diffuse_transmission")


if __name__ == "__main__":
    mr_spheres()
    furnace()
    skin_basic()
    morph_basic()
    alpha_modes()
    emissive_quad()
    glass()
    sheen()
    anisotropy()
    iridescence()
    volume()
    diffuse_transmission()
