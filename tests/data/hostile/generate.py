#!/usr/bin/env python3
"""Writes glint's hostile-input corpus: one folder per case under tests/data/hostile/
plus cases.json (file, expected outcome, message substring). Python 3 standard library
only and deterministic: running it twice gives identical bytes. Re-run after editing,
then commit the folders and cases.json. Usage: python3 generate.py [output-dir]

Outcomes: "error" = the load fails with a nonzero exit; "render" = the asset loads and
renders (possibly with warnings). "message" must appear in stderr/stdout. Optional keys:
  "setup":   prepared by the test at run time because git cannot store it
             ({"fifo": NAME} or {"sparse": [NAME, BYTES]});
  "only":    subcommands whose output must hold the message (default: all); e.g. image
             decoding warnings do not appear in `glint pose`, which reads no images;
  "outcome_<subcommand>", "message_<subcommand>": different for that subcommand;
  "transparent": the rendered image must be fully transparent (empty scenes).
"""
import base64
import json
import math
import os
import shutil
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else HERE

FLOAT, U8, U16, U32, I16 = 5126, 5121, 5123, 5125, 5122

CASES = []  # (name, files {relpath: bytes | ("symlink", target)}, meta)


def case(name, files, file, outcome, message, **extra):
    meta = {"name": name, "file": file, "outcome": outcome, "message": message}
    meta.update(extra)
    CASES.append((name, files, meta))


def dumps(doc):
    return json.dumps(doc, sort_keys=True, separators=(",", ":")).encode()


class Asset:
    """A glTF document with one binary buffer, written as .gltf + .bin, data: URI or GLB."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "glint hostile corpus"},
                    "buffers": [], "bufferViews": [], "accessors": []}
        self.bin = bytearray()

    def view(self, data, stride=None, align=4):
        while len(self.bin) % align:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            v["byteStride"] = stride
        self.bin += data
        self.doc["bufferViews"].append(v)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, view, ctype, count, type_, **kw):
        a = {"componentType": ctype, "count": count, "type": type_}
        if view is not None:
            a["bufferView"] = view
        a.update(kw)
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def floats(self, values, type_, **kw):
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}[type_]
        v = self.view(struct.pack("<%df" % len(values), *values))
        return self.accessor(v, FLOAT, len(values) // n, type_, **kw)

    def triangle(self, positions=None, indices=(0, 1, 2), material=None):
        """A one-triangle mesh drawn by node 0 of scene 0; returns (mesh, pos, idx)."""
        positions = positions or [0, 0, 0, 1, 0, 0, 0, 1, 0]
        finite = [p for p in positions if math.isfinite(p)] or [0.0]
        pos = self.floats(positions, "VEC3", min=[min(finite)] * 3, max=[max(finite)] * 3)
        idx = None
        prim = {"attributes": {"POSITION": pos}, "mode": 4}
        if indices is not None:
            iv = self.view(struct.pack("<%dH" % len(indices), *indices))
            idx = self.accessor(iv, U16, len(indices), "SCALAR")
            prim["indices"] = idx
        if material is not None:
            prim["material"] = material
        self.doc.setdefault("meshes", []).append({"primitives": [prim]})
        mesh = len(self.doc["meshes"]) - 1
        if "nodes" not in self.doc:
            self.doc["nodes"] = [{"mesh": mesh}]
            self.doc["scenes"] = [{"nodes": [0]}]
            self.doc["scene"] = 0
        return mesh, pos, idx

    def prim(self, mesh=0, k=0):
        return self.doc["meshes"][mesh]["primitives"][k]

    def finish_buffer(self, uri):
        while len(self.bin) % 4:
            self.bin.append(0)
        b = {"byteLength": len(self.bin)}
        if uri is not None:
            b["uri"] = uri
        self.doc["buffers"] = [b]

    def gltf(self, name="asset"):
        """.gltf with an external .bin: {asset.gltf, asset.bin}."""
        self.finish_buffer(name + ".bin")
        return {name + ".gltf": dumps(self.doc), name + ".bin": bytes(self.bin)}

    def embedded(self, name="asset"):
        self.finish_buffer("data:application/octet-stream;base64," +
                           base64.b64encode(bytes(self.bin)).decode())
        return {name + ".gltf": dumps(self.doc)}

    def glb_bytes(self):
        self.finish_buffer(None)
        return make_glb(dumps(self.doc), bytes(self.bin))

    def glb(self, name="asset"):
        return {name + ".glb": self.glb_bytes()}


def pad4(data, fill):
    return data + fill * ((4 - len(data) % 4) % 4)


def make_glb(json_bytes, bin_bytes, version=2, magic=b"glTF", length=None, chunks=None):
    """glTF 2.0, 4.4: 12-byte header, JSON chunk, optional BIN chunk."""
    if chunks is None:
        j = pad4(json_bytes, b" ")
        chunks = [(len(j), b"JSON", j)]
        if bin_bytes:
            b = pad4(bin_bytes, b"\0")
            chunks.append((len(b), b"BIN\0", b))
    body = b"".join(struct.pack("<I", n) + t + d for n, t, d in chunks)
    total = 12 + len(body) if length is None else length
    return magic + struct.pack("<II", version, total) + body


def png(width, height, truncate_at=None, corrupt=False, header_only=False):
    """An RGB PNG (RFC 2083): signature, IHDR, IDAT (zlib), IEND."""
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height,
                                                              8, 2, 0, 0, 0))
    if header_only:
        return out
    raw = b"".join(b"\0" + bytes([200, 100, 50]) * width for _ in range(height))
    data = zlib.compress(raw, 9)
    if corrupt:
        data = bytes([data[0], data[1]]) + bytes(b ^ 0x5A for b in data[2:])
        idat = struct.pack(">I", len(data)) + b"IDAT" + data + struct.pack(
            ">I", zlib.crc32(b"IDAT" + data))
    else:
        idat = chunk(b"IDAT", data)
    out += idat + chunk(b"IEND", b"")
    return out[:truncate_at] if truncate_at else out


def jpeg(width, height, scan=True):
    """A minimal baseline gray JPEG (ITU T.81): every 8x8 block DC 0, AC all zero."""
    soi = b"\xff\xd8"
    dqt = b"\xff\xdb" + struct.pack(">H", 67) + b"\x00" + b"\x01" * 64
    sof = b"\xff\xc0" + struct.pack(">HBHHB", 11, 8, height, width, 1) + b"\x01\x11\x00"
    # DC table 0: one code of length 1 for category 0; AC table 0: one code (EOB).
    dht_dc = b"\xff\xc4" + struct.pack(">H", 3 + 16 + 1) + b"\x00" + b"\x01" + b"\x00" * 15 + b"\x00"
    dht_ac = b"\xff\xc4" + struct.pack(">H", 3 + 16 + 1) + b"\x10" + b"\x01" + b"\x00" * 15 + b"\x00"
    sos = b"\xff\xda" + struct.pack(">HB", 8, 1) + b"\x01\x00" + b"\x00\x3f\x00"
    blocks = ((width + 7) // 8) * ((height + 7) // 8)
    bits = "00" * blocks  # DC category 0, then EOB, per block
    bits += "1" * ((8 - len(bits) % 8) % 8)
    data = bytes(int(bits[i:i + 8], 2) for i in range(0, len(bits), 8))
    data = data.replace(b"\xff", b"\xff\x00")
    eoi = b"\xff\xd9"
    out = soi + dqt + sof + dht_dc + dht_ac + sos
    return out + data + eoi if scan else out


def textured(image_entry, extra_files=None, name="asset"):
    """A textured triangle whose baseColorTexture uses `image_entry` (a glTF image)."""
    a = Asset()
    a.doc["images"] = [image_entry]
    a.doc["samplers"] = [{}]
    a.doc["textures"] = [{"source": 0, "sampler": 0}]
    a.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    mesh, pos, idx = a.triangle(material=0)
    uv = a.floats([0, 0, 1, 0, 0, 1], "VEC2")
    a.prim()["attributes"]["TEXCOORD_0"] = uv
    files = a.gltf(name)
    files.update(extra_files or {})
    return files


def with_doc(edit, kind="gltf", setup_asset=None):
    """A triangle asset whose JSON `edit(asset)` changes; returns (files, file name)."""
    a = Asset()
    a.triangle()
    if setup_asset:
        setup_asset(a)
    edit(a)
    if kind == "glb":
        return a.glb(), "asset.glb"
    if kind == "embedded":
        return a.embedded(), "asset.gltf"
    return a.gltf(), "asset.gltf"


def simple(name, edit, outcome, message, kind="gltf", **extra):
    files, file = with_doc(edit, kind)
    case(name, files, file, outcome, message, **extra)


def doc_only(name, doc, outcome, message, **extra):
    case(name, {"asset.gltf": dumps(doc) if not isinstance(doc, bytes) else doc},
         "asset.gltf", outcome, message, **extra)


# --- accessor / bufferView / buffer ranges ---------------------------------------------

def set_in(obj_path, key, value):
    def edit(a):
        o = a.doc
        for k in obj_path:
            o = o[k]
        o[key] = value
    return edit


simple("accessor_offset_near_2p32", set_in(["accessors", 0], "byteOffset", 2**32 - 4),
       "render", "reads past the end of bufferView 0")
simple("accessor_count_near_2p31", set_in(["accessors", 0], "count", 2**31 - 1),
       "render", "reads past the end of bufferView 0")
simple("accessor_count_2p32_plus", set_in(["accessors", 0], "count", 2**32 + 1),
       "render", "reads past the end of bufferView 0")
simple("accessor_count_2p62", set_in(["accessors", 0], "count", 2**62),
       "render", "is too large")
simple("accessor_count_huge_no_view",
       lambda a: (a.doc["accessors"][0].pop("bufferView"),
                  a.doc["accessors"][0].update(count=2**31 - 1)),
       "render", "more zeros than the buffer limit")
simple("accessor_bad_component_type", set_in(["accessors", 0], "componentType", 5130),
       "render", "componentType 5130 is not a glTF 2.0 component type")
simple("accessor_bad_type", set_in(["accessors", 0], "type", "VEC7"),
       "render", "type 'VEC7' is not a glTF accessor type")
simple("accessor_negative_count", set_in(["accessors", 0], "count", -3),
       "render", "count is missing or below 1")
simple("bufferview_offset_near_2p32", set_in(["bufferViews", 0], "byteOffset", 2**32 - 1),
       "render", "exceeds buffer 0")
simple("bufferview_length_near_2p32", set_in(["bufferViews", 0], "byteLength", 2**32 - 8),
       "render", "exceeds buffer 0")
simple("bufferview_length_2p64", set_in(["bufferViews", 0], "byteLength", 2**64 - 1),
       "render", "byteLength: is not a non-negative integer")


def short_buffer(a):
    a.finish_buffer("asset.bin")
    a.doc["buffers"][0]["byteLength"] = 100000


files, _ = with_doc(lambda a: None)
doc = json.loads(files["asset.gltf"])
doc["buffers"][0]["byteLength"] = 100000
files["asset.gltf"] = dumps(doc)
case("buffer_shorter_than_bytelength", files, "asset.gltf", "render",
     "byteLength is 100000 but the data has only")

simple("stride_not_multiple_of_4", set_in(["bufferViews", 0], "byteStride", 6),
       "render", "6 is not a multiple of 4 in [4, 252]")
simple("stride_too_large", set_in(["bufferViews", 0], "byteStride", 256),
       "render", "256 is not a multiple of 4 in [4, 252]")
simple("stride_smaller_than_element", set_in(["bufferViews", 0], "byteStride", 4),
       "render", "is smaller than the element size 12")


def stride_count(a):
    a.doc["bufferViews"][0]["byteStride"] = 252
    a.doc["accessors"][0]["count"] = 2**31 - 1


simple("stride_252_count_near_2p31", stride_count, "render",
       "reads past the end of bufferView 0")


def index_values(values, ctype=U16):
    def edit(a):
        fmt = {U16: "H", U32: "I", U8: "B"}[ctype]
        v = a.view(struct.pack("<%d%s" % (len(values), fmt), *values))
        a.prim()["indices"] = a.accessor(v, ctype, len(values), "SCALAR")
    return edit


simple("index_value_out_of_range", index_values([0, 1, 7]), "render",
       "index value 7 at position 2 is not below the vertex count 3")
simple("index_value_0xffffffff", index_values([0, 0xFFFFFFFF, 2], U32), "render",
       "index value 4294967295 at position 1 is not below the vertex count 3")


def float_indices(a):
    a.prim()["indices"] = a.floats([0, 1, 2], "SCALAR")


simple("index_float_component", float_indices, "render",
       "unsigned integers are required")


def sparse(indices, count=None, idx_offset=0, base_count=3):
    def edit(a):
        iv = a.view(struct.pack("<%dH" % len(indices), *indices))
        vv = a.view(struct.pack("<%df" % (3 * len(indices)), *([5.0] * 3 * len(indices))))
        a.doc["accessors"][0]["sparse"] = {
            "count": count if count is not None else len(indices),
            "indices": {"bufferView": iv, "componentType": U16, "byteOffset": idx_offset},
            "values": {"bufferView": vv}}
    return edit


simple("sparse_index_out_of_range", sparse([0, 5]), "render",
       "sparse index 5 is not below count 3")
simple("sparse_index_65535", sparse([1, 65535]), "render",
       "sparse index 65535 is not below count 3")
simple("sparse_indices_not_increasing", sparse([2, 1]), "render",
       "sparse indices do not strictly increase")
simple("sparse_count_exceeds_count", sparse([0, 1], count=2**31), "render",
       "sparse count 2147483648 exceeds count 3")
simple("sparse_indices_offset_near_2p32", sparse([0, 1], idx_offset=2**32 - 2), "render",
       "sparse.indices reads past the end of bufferView")

# --- object indices out of range --------------------------------------------------------

simple("index_mesh", set_in(["nodes", 0], "mesh", 5), "render", "nodes[0].mesh: mesh 5 does not exist")
simple("index_mesh_negative", set_in(["nodes", 0], "mesh", -1), "render",
       "nodes[0].mesh: is not a non-negative integer")
simple("index_material", lambda a: a.prim().update(material=9), "render",
       "material 9 does not exist")
simple("index_accessor_position", lambda a: a.prim()["attributes"].update(POSITION=99),
       "render", "accessor 99 does not exist")
simple("index_accessor_indices", lambda a: a.prim().update(indices=2**31), "render",
       "indices: does not name an existing accessor")
simple("index_accessor_normal", lambda a: a.prim()["attributes"].update(NORMAL=-2),
       "render", "NORMAL: does not name an existing accessor")
simple("index_bufferview", set_in(["accessors", 0], "bufferView", 7), "render",
       "bufferView 7 does not exist")
simple("index_buffer", set_in(["bufferViews", 0], "buffer", 3), "render",
       "bufferViews[0].buffer: buffer 3 does not exist")
simple("index_scene", lambda a: a.doc.update(scene=5), "render", "scene 5 does not exist")
simple("index_scene_root_node", set_in(["scenes", 0], "nodes", [9]), "render",
       "scenes[0].nodes[0]: is not a valid node index")
simple("index_child_node", set_in(["nodes", 0], "children", [4]), "render",
       "nodes[0].children[0]: is not a valid node index")
simple("index_camera", set_in(["nodes", 0], "camera", 2), "render", "camera 2 does not exist")
simple("index_skin", set_in(["nodes", 0], "skin", 4), "render", "skin 4 does not exist")


def tex_index(a):
    a.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 4}}}]
    a.prim()["material"] = 0


simple("index_texture", tex_index, "render", "texture 4 does not exist")


def image_index(a):
    a.doc["textures"] = [{"source": 3}]
    a.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    a.prim()["material"] = 0


simple("index_image", image_index, "render", "textures[0].source: image 3 does not exist")


def sampler_index(a):
    a.doc["images"] = [{"uri": "missing.png"}]
    a.doc["textures"] = [{"source": 0, "sampler": 2}]


simple("index_sampler", sampler_index, "render", "textures[0].sampler: sampler 2 does not exist")


def anim_base(a, times=(0.0, 1.0), values=None, interp="LINEAR", path="translation",
              node=0, sampler=0, ctype=FLOAT):
    values = values if values is not None else [0.0] * (3 * len(times))
    t = a.view(struct.pack("<%df" % len(times), *times))
    ta = a.accessor(t, FLOAT, len(times), "SCALAR")
    n = 4 if path == "rotation" else 3
    v = a.view(struct.pack("<%df" % len(values), *values))
    va = a.accessor(v, ctype, len(values) // n, "VEC4" if n == 4 else "VEC3")
    a.doc["animations"] = [{"samplers": [{"input": ta, "output": va, "interpolation": interp}],
                            "channels": [{"sampler": sampler,
                                          "target": {"node": node, "path": path}}]}]


simple("index_animation_node", lambda a: anim_base(a, node=9), "render",
       "target.node: node 9 does not exist")
simple("index_animation_sampler", lambda a: anim_base(a, sampler=3), "render",
       "channels[0].sampler: sampler 3 does not exist")

# --- node graphs --------------------------------------------------------------------------


def nodes(graph, roots):
    def edit(a):
        a.doc["nodes"] = [{"mesh": 0, "children": c} if c else {"mesh": 0} for c in graph]
        a.doc["scenes"] = [{"nodes": roots}]
    return edit


simple("node_cycle", nodes([[1], [2], [0]], [0]), "render", "makes a cycle")
simple("node_self_child", nodes([[0]], [0]), "render", "node 0 lists itself as a child")
simple("node_two_parents", nodes([[2], [2], []], [0, 1]), "render", "node 2 already has parent 0")
simple("node_root_is_child", nodes([[1], []], [0, 1]), "render", "node 1 is not a root")


def deep_chain(a):
    n = 20000
    a.doc["nodes"] = [{"children": [i + 1], "translation": [0.0001, 0, 0]}
                      for i in range(n - 1)] + [{"mesh": 0}]
    a.doc["scenes"] = [{"nodes": [0]}]


simple("node_chain_20000_deep", deep_chain, "render", "")

# --- skins -----------------------------------------------------------------------------


def skinned(joints=(1,), ibm_count=None, ibm_values=None, joint_attr=(0, 0, 0, 0)):
    def edit(a):
        j = a.view(struct.pack("<12B", *(list(joint_attr) * 3)))
        ja = a.accessor(j, U8, 3, "VEC4")
        w = a.floats([1, 0, 0, 0] * 3, "VEC4")
        a.prim()["attributes"].update(JOINTS_0=ja, WEIGHTS_0=w)
        a.doc["nodes"] = [{"mesh": 0, "skin": 0}, {}]
        a.doc["scenes"] = [{"nodes": [0, 1]}]
        skin = {"joints": list(joints)}
        count = ibm_count if ibm_count is not None else len(joints)
        if ibm_values is not None or ibm_count is not None:
            vals = ibm_values or [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] * count
            skin["inverseBindMatrices"] = a.floats(vals, "MAT4")
        a.doc["skins"] = [skin]
    return edit


simple("skin_joint_out_of_range", skinned(joints=[1, 7]), "render",
       "skins[0].joints[1]: is not a valid node index")
simple("skin_joints_empty", skinned(joints=[]), "render", "skins[0].joints: is empty")
simple("skin_ibm_count_short", skinned(joints=[1, 0], ibm_count=1), "render",
       "has 1 matrices for 2 joints")
simple("skin_ibm_overflow", skinned(ibm_values=[3e38] * 16), "render", "")
simple("skin_vertex_joint_beyond_skin", skinned(joint_attr=(5, 0, 0, 0)), "render",
       "vertex 0 uses joint 5 but skin 0 has 1 joints")


def skin_ibm_wrong_type(a):
    skinned()(a)
    a.doc["skins"][0]["inverseBindMatrices"] = a.floats([1.0] * 3, "VEC3")


simple("skin_ibm_not_mat4", skin_ibm_wrong_type, "render", "is not a MAT4 accessor")

# --- animation -------------------------------------------------------------------------

simple("anim_times_not_increasing", lambda a: anim_base(a, times=(0.0, 1.0, 1.0)), "render",
       "keyframe times do not strictly increase at key 2")
simple("anim_times_decreasing", lambda a: anim_base(a, times=(2.0, 1.0)), "render",
       "keyframe times do not strictly increase at key 1")
simple("anim_times_nan", lambda a: anim_base(a, times=(0.0, float("nan"))), "render",
       "keyframe time 1 is not finite")
simple("anim_times_inf", lambda a: anim_base(a, times=(0.0, float("inf"))), "render",
       "keyframe time 1 is not finite")
simple("anim_times_negative", lambda a: anim_base(a, times=(-1.0, 1.0)), "render",
       "keyframe time 0 is negative")
simple("anim_output_count_mismatch", lambda a: anim_base(a, values=[0.0] * 9), "render",
       "output has 9 values, expected 6")
simple("anim_cubicspline_count_mismatch",
       lambda a: anim_base(a, interp="CUBICSPLINE", values=[0.0] * 6), "render",
       "output has 6 values, expected 18")
simple("anim_output_nan",
       lambda a: anim_base(a, values=[0.0, float("nan"), 0, 0, 0, 0]), "render",
       "output value 1 is not finite")
simple("anim_scale_keys_zero_and_inf",
       lambda a: anim_base(a, path="scale", values=[0.0, 0.0, 0.0, float("inf"), 1, 1]),
       "render", "output value 3 is not finite")
simple("anim_scale_keys_zero", lambda a: anim_base(a, path="scale", values=[0.0] * 6),
       "render", "")
simple("anim_rotation_zero_quaternion",
       lambda a: anim_base(a, path="rotation", values=[0.0] * 8), "render", "")
simple("anim_bad_path", lambda a: anim_base(a, path="color"), "render",
       "'color' is not an animatable path")



def pointer_amplification(a):
    """KHR_animation_pointer "/meshes/0/weights" drives every node using mesh 0: 3000
    such nodes and 400 animations would expand into 1.2 million channels."""
    a.prim()["targets"] = [{"POSITION": a.floats([0.0, 0.0, 1.0] * 3, "VEC3")}]
    a.doc["nodes"] = [{"mesh": 0} for _ in range(3000)]
    a.doc["scenes"] = [{"nodes": list(range(3000))}]
    t = a.floats([0.0, 1.0], "SCALAR", min=[0.0], max=[1.0])
    w = a.floats([0.0, 1.0], "SCALAR")
    target = {"path": "pointer",
              "extensions": {"KHR_animation_pointer": {"pointer": "/meshes/0/weights"}}}
    a.doc["animations"] = [{"samplers": [{"input": t, "output": w}],
                            "channels": [{"sampler": 0, "target": target}]}
                           for _ in range(400)]
    a.doc["extensionsUsed"] = ["KHR_animation_pointer"]


simple("anim_pointer_mesh_weights_amplification", pointer_amplification, "render",
       "over the limit of 1048576 for mesh weights pointers", only=["inspect", "pose", "render"])


def pointer_properties_hostile(a):
    """KHR_animation_pointer material, light and camera pointers that name nothing:
    indices past 2^32, negative, empty, cut short, objects that do not exist, and one
    valid pointer whose values are far out of range (clamped, not rejected)."""
    a.doc["materials"] = [{}]
    a.prim()["material"] = 0
    t = a.floats([0.0, 1.0], "SCALAR", min=[0.0], max=[1.0])
    v4 = a.floats([1e30, -1e30, 0.5, 1.0, -5.0, 7.0, 0.5, 1.0], "VEC4")
    v3 = a.floats([1.0, 2.0, 3.0, 4.0, 5.0, 6.0], "VEC3")
    pointers = ["/materials/4294967296/emissiveFactor", "/materials/0/", "/materials/",
                "/materials/-1/emissiveFactor", "/materials/1/emissiveFactor",
                "/extensions/KHR_lights_punctual/lights/0/color", "/cameras/0/perspective/yfov",
                "/materials/0/pbrMetallicRoughness/baseColorFactor/0", "",
                "/materials/0/emissiveFactor"]
    channels = [{"sampler": 1, "target": {"path": "pointer", "extensions": {
        "KHR_animation_pointer": {"pointer": p}}}} for p in pointers]
    channels.append({"sampler": 0, "target": {"path": "pointer", "extensions": {
        "KHR_animation_pointer": {"pointer": "/materials/0/pbrMetallicRoughness/baseColorFactor"}}}})
    a.doc["animations"] = [{"samplers": [{"input": t, "output": v4}, {"input": t, "output": v3}],
                            "channels": channels}]
    a.doc["extensionsUsed"] = ["KHR_animation_pointer"]


simple("anim_pointer_properties_hostile", pointer_properties_hostile, "render",
       "'/materials/1/emissiveFactor': material 1 does not exist")


def variants_hostile(a):
    """KHR_materials_variants mappings of every wrong shape: not an array, entries that
    are not objects, variant lists that are not arrays, indices negative, fractional or
    past 2^63, a missing material, and a variant mapped twice."""
    a.doc["materials"] = [{}, {}]
    a.prim()["material"] = 0
    a.prim()["extensions"] = {"KHR_materials_variants": {"mappings": [
        5, {"material": 1}, {"material": 1, "variants": 3},
        {"material": 1, "variants": [-1, 0.5, 2**64, "0", 9, 0, 0]}, {"variants": [0]},
        {"material": 7, "variants": [0]}]}}
    a.doc["extensions"] = {"KHR_materials_variants": {"variants": [{"name": "a"}, 5]}}
    a.doc["extensionsUsed"] = ["KHR_materials_variants"]
    a.doc["meshes"].append({"primitives": [{"attributes": a.prim()["attributes"], "extensions": {
        "KHR_materials_variants": {"mappings": {"material": 0}}}}]})


simple("variants_mappings_hostile", variants_hostile, "render",
       "variant 0 is mapped twice")

def volume_hostile(a):
    """KHR_materials_volume (and KHR_materials_dispersion) with values of every wrong
    kind: a negative and a huge thickness, zero, negative and string attenuation distances, colours outside [0, 1],
    of the wrong length or not numbers, and the extension as a non-object; one material
    a real volume boundary with a black attenuation colour (an infinite coefficient) on
    an open mesh (a triangle: rays that enter never leave)."""
    trans = {"transmissionFactor": 1.0}
    a.doc["materials"] = [
        {"extensions": {"KHR_materials_transmission": trans, "KHR_materials_volume": {
            "thicknessFactor": 1.0, "attenuationDistance": 0.001, "attenuationColor": [0, 0, 0]}}},
        {"extensions": {"KHR_materials_transmission": trans, "KHR_materials_volume": {
            "thicknessFactor": -2.0, "attenuationDistance": 0, "attenuationColor": [2, -1, 0.5]}}},
        {"extensions": {"KHR_materials_transmission": trans, "KHR_materials_volume": {
            "thicknessFactor": 1e300, "attenuationDistance": -5, "attenuationColor": [1, 1]}}},
        {"extensions": {"KHR_materials_volume": {
            "thicknessFactor": "thick", "attenuationDistance": "far",
            "attenuationColor": ["red", 0, 0]}, "KHR_materials_dispersion": {"dispersion": "x"}}},
        {"extensions": {"KHR_materials_volume": 7, "KHR_materials_dispersion": {"dispersion": -3}}}]
    a.prim()["material"] = 0
    for m in range(1, 5):
        a.doc["meshes"].append({"primitives": [{"attributes": a.prim()["attributes"], "material": m}]})
        a.doc["nodes"].append({"mesh": len(a.doc["meshes"]) - 1})
        a.doc["scenes"][0]["nodes"].append(len(a.doc["nodes"]) - 1)
    a.doc["extensionsUsed"] = ["KHR_materials_transmission", "KHR_materials_volume",
                               "KHR_materials_dispersion"]


simple("material_volume_hostile", volume_hostile, "render",
       "attenuationDistance: 0 is not above 0")


def diffuse_transmission_hostile(a):
    """KHR_materials_diffuse_transmission with every field out of range or of the wrong
    kind: factors above 1 and below 0, colours outside [0, 1], of the wrong length or not
    numbers, a texture index past the textures, the extension as a non-object, and one
    full-strength sheet that is also a volume boundary with absorption (an open mesh)."""
    a.doc["materials"] = [
        {"extensions": {"KHR_materials_diffuse_transmission": {
            "diffuseTransmissionFactor": 7.5, "diffuseTransmissionColorFactor": [3, -1, 0.5],
            "diffuseTransmissionTexture": {"index": 99}}}},
        {"extensions": {"KHR_materials_diffuse_transmission": {
            "diffuseTransmissionFactor": -1, "diffuseTransmissionColorFactor": [1, 1],
            "diffuseTransmissionColorTexture": {"index": -4}}}},
        {"extensions": {"KHR_materials_diffuse_transmission": {
            "diffuseTransmissionFactor": "half", "diffuseTransmissionColorFactor": ["red", 0, 0]}}},
        {"extensions": {"KHR_materials_diffuse_transmission": [1]}},
        {"extensions": {"KHR_materials_diffuse_transmission": {"diffuseTransmissionFactor": 1.0},
                        "KHR_materials_transmission": {"transmissionFactor": 0.5},
                        "KHR_materials_volume": {"thicknessFactor": 1.0,
                                                 "attenuationDistance": 0.01,
                                                 "attenuationColor": [0, 0.5, 1]}}}]
    a.prim()["material"] = 0
    for m in range(1, 5):
        a.doc["meshes"].append({"primitives": [{"attributes": a.prim()["attributes"], "material": m}]})
        a.doc["nodes"].append({"mesh": len(a.doc["meshes"]) - 1})
        a.doc["scenes"][0]["nodes"].append(len(a.doc["nodes"]) - 1)
    a.doc["extensionsUsed"] = ["KHR_materials_diffuse_transmission",
                               "KHR_materials_transmission", "KHR_materials_volume"]


simple("material_diffuse_transmission_hostile", diffuse_transmission_hostile, "render",
       "diffuseTransmissionFactor: 7.5 is outside [0, 1]")

# --- NaN / Inf and degenerate transforms -------------------------------------------------

files, file = with_doc(lambda a: None, setup_asset=None)
a = Asset()
a.triangle(positions=[0, 0, 0, float("nan"), 0, 0, 0, float("inf"), 0, 1, 1, 0],
           indices=(0, 1, 2, 0, 3, 1))
case("vertex_nan_inf_positions", a.gltf(), "asset.gltf", "render",
     "2 vertices are NaN or infinite")


def nan_normals(a):
    a.prim()["attributes"]["NORMAL"] = a.floats([0, 0, 1, float("nan"), 0, 1, 0, 0, 1], "VEC3")


simple("vertex_nan_normals", nan_normals, "render",
       "NORMAL: holds NaN or infinite values")


def inf_uv(a):
    a.prim()["attributes"]["TEXCOORD_0"] = a.floats([0, 0, float("-inf"), 0, 0, 1], "VEC2")


simple("vertex_inf_texcoords", inf_uv, "render", "")


def big_positions(a):
    a.doc["accessors"][0]["bufferView"] = a.view(struct.pack(
        "<9f", 0, 0, 0, 3e38, 0, 0, 0, 3e38, 0))


simple("vertex_near_float_max", big_positions, "render", "")
simple("node_matrix_out_of_float_range",
       set_in(["nodes", 0], "matrix", [1e39, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
       "render", "nodes[0].matrix: element 0 is not a finite number")
simple("node_matrix_singular", set_in(["nodes", 0], "matrix", [0] * 16), "render", "")
simple("node_matrix_wrong_length", set_in(["nodes", 0], "matrix", [1, 0, 0]), "render",
       "nodes[0].matrix: must be an array of 16 numbers")
simple("node_translation_overflow", set_in(["nodes", 0], "translation", [1e300, 0, 0]),
       "render", "nodes[0].translation: element 0 is not a finite number")
simple("node_scale_zero", set_in(["nodes", 0], "scale", [0, 0, 0]), "render",
       "nodes[0].scale: has a zero component")
simple("node_scale_non_finite", set_in(["nodes", 0], "scale", [1e39, 1, 1]), "render",
       "nodes[0].scale: element 0 is not a finite number")
simple("node_rotation_zero", set_in(["nodes", 0], "rotation", [0, 0, 0, 0]), "render",
       "nodes[0].rotation: is a zero quaternion")


def weights_out_of_float_range(a):
    # Double -> float conversion of 1e300 is undefined behaviour (UBSan float-cast-overflow).
    a.doc["meshes"][0]["weights"] = [1e300, -1e300]
    a.doc["nodes"][0]["weights"] = [1e300, 5e-324]


simple("morph_weights_out_of_float_range", weights_out_of_float_range, "render", "")


def scale_overflow(a):
    a.doc["nodes"] = [{"scale": [1e30, 1e30, 1e30], "children": [1]},
                      {"scale": [1e30, 1e30, 1e30], "mesh": 0}]
    a.doc["scenes"] = [{"nodes": [0]}]


simple("node_scale_product_overflow", scale_overflow, "render", "")


def camera_nan(a):
    a.doc["cameras"] = [{"type": "perspective",
                         "perspective": {"yfov": 0, "znear": -1, "zfar": 1e39,
                                         "aspectRatio": -2}}]
    a.doc["nodes"][0]["camera"] = 0


simple("camera_degenerate", camera_nan, "render", "is outside (0, pi)")

# --- empty scenes ---------------------------------------------------------------------

# Nothing to draw is not an error: render/thumb give a transparent image, pose an empty
# OBJ with a warning.
doc_only("empty_asset_no_scene", {"asset": {"version": "2.0"}}, "render", "",
         message_pose="the asset has no scene", transparent=True)
doc_only("empty_scene_no_nodes",
         {"asset": {"version": "2.0"}, "scenes": [{"nodes": []}], "scene": 0}, "render", "",
         transparent=True)
doc_only("empty_scene_only_camera",
         {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "scene": 0,
          "nodes": [{"camera": 0}], "cameras": [{"type": "perspective",
                                                  "perspective": {"yfov": 0.8, "znear": 0.1}}]},
         "render", "", transparent=True)
simple("empty_mesh_primitives", lambda a: a.doc["meshes"][0].update(primitives=[]),
       "render", "", transparent=True)

# --- limits --------------------------------------------------------------------------

files, _ = with_doc(lambda a: None)
doc = json.loads(files["asset.gltf"])
doc["buffers"].append({"byteLength": 3 * 2**30, "uri": "asset.bin"})
files["asset.gltf"] = dumps(doc)
case("limit_buffer_bytes", files, "asset.gltf", "error",
     "buffers total more than the limit of 2147483648 bytes")


def huge_implicit_input(a):
    # 2^31 - 1 one-byte keyframe times with no bufferView: 8 GiB once decoded to floats.
    anim_base(a)
    a.doc["animations"][0]["samplers"][0]["input"] = a.accessor(None, U8, 2**31 - 1, "SCALAR")


simple("accessor_u8_implicit_2p31_animation_input", huge_implicit_input, "render",
       "more zeros than the buffer limit")


def limit_triangles(a):
    # 150,000,003 indices, all implicit zeros (no bufferView): 50,000,001 triangles.
    a.prim()["indices"] = a.accessor(None, U8, 150000003, "SCALAR")


simple("limit_triangles", limit_triangles, "error",
       "more than the limit of 50000000 triangles")


def limit_triangles_strip(a):
    a.prim()["mode"] = 5
    a.prim()["indices"] = a.accessor(None, U8, 60000000, "SCALAR")


simple("limit_triangles_strip", limit_triangles_strip, "error",
       "more than the limit of 50000000 triangles")

def limit_gpu_instances(a):
    # EXT_mesh_gpu_instancing with 100M implicit-zero translations: 6.4 GB of matrices.
    a.doc["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    t = a.accessor(None, FLOAT, 100000000, "VEC3")
    a.doc["nodes"][0]["extensions"] = {"EXT_mesh_gpu_instancing": {"attributes": {"TRANSLATION": t}}}


simple("limit_gpu_instances", limit_gpu_instances, "error",
       "100000000 instances exceed the limit of 50000000 triangles")


def limit_node_instances(a):
    # One mesh of 2^20 (implicit-zero) triangles drawn by 64 nodes: 67M triangles.
    a.prim()["indices"] = a.accessor(None, U8, 3 * 2**20, "SCALAR")
    a.doc["nodes"] = [{"mesh": 0} for _ in range(64)]
    a.doc["scenes"] = [{"nodes": list(range(64))}]


simple("limit_node_instances", limit_node_instances, "error",
       "draws 67108864 triangles (node and GPU instances counted), more than the limit")

case("limit_texture_pixels_png_header",
     textured({"uri": "huge.png", "mimeType": "image/png"},
              {"huge.png": png(100000, 100000, header_only=True)}),
     "asset.gltf", "render", "100000x100000", only=["inspect", "render", "thumb"])


def many_images():
    a = Asset()
    a.doc["images"] = [{"uri": "big%d.png" % i} for i in range(9)]
    a.doc["textures"] = [{"source": i} for i in range(9)]
    a.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                           "emissiveTexture": {"index": i}} for i in range(9)]
    a.triangle(material=0)
    # One primitive per material: only the materials that primitives use are decoded.
    a.doc["meshes"][0]["primitives"] = [dict(a.prim(), material=i) for i in range(9)]
    files = a.gltf()
    for i in range(9):
        files["big%d.png" % i] = png(8000, 8000, header_only=True)
    return files


case("limit_total_texture_pixels", many_images(), "asset.gltf", "render",
     "would exceed the total texture budget of 536870912 pixels",
     only=["inspect", "render", "thumb"])

doc_only("limit_json_depth_10000",
         b'{"asset":{"version":"2.0"},"extras":' + b"[" * 10000 + b"]" * 10000 + b"}",
         "error", "JSON nesting is deeper than the limit of 64")
case("limit_file_size", {"asset.gltf": b'{"asset":{"version":"2.0"}}'}, "asset.gltf",
     "error", "over the limit of 1073741824",
     setup={"sparse": ["asset.gltf", 1100000000]})

# --- file containment --------------------------------------------------------------------


def buffer_uri(uri, extra=None, kind="gltf"):
    def make():
        a = Asset()
        a.triangle()
        a.finish_buffer(uri)
        return {"asset.gltf": dumps(a.doc), **(extra or {})}
    return make


def uri_case(name, uri, message, extra=None, **kw):
    case(name, buffer_uri(uri, extra)(), "asset.gltf", "render", message, **kw)


uri_case("uri_absolute_etc_passwd", "/etc/passwd", "is an absolute path")
uri_case("uri_absolute_dev_zero", "/dev/zero", "is an absolute path")
uri_case("uri_windows_drive", "C:/Windows/win.ini", "has a scheme")
uri_case("uri_dotdot_escape", "../cases.json", "resolves outside the asset's folder")
uri_case("uri_dotdot_deep", "sub/../../../../../../../../../etc/passwd",
         "resolves outside the asset's folder", {"sub/keep.txt": b"keep\n"})
uri_case("uri_dotdot_dev_zero", "../../../../../../../../../../dev/zero",
         "resolves outside the asset's folder")
uri_case("uri_percent_dotdot", "%2e%2e/cases.json", "resolves outside the asset's folder")
uri_case("uri_percent_slash_dotdot", "..%2Fcases.json", "resolves outside the asset's folder")
uri_case("uri_percent_malformed", "%zz.bin", "malformed percent escape")
uri_case("uri_percent_nul", "asset.bin%00.png", "percent-encoded NUL")
uri_case("uri_symlink_escape", "link.bin", "resolves outside the asset's folder",
         {"link.bin": ("symlink", "../cases.json")})
uri_case("uri_symlink_absolute", "link.bin", "resolves outside the asset's folder",
         {"link.bin": ("symlink", "/etc/passwd")})
uri_case("uri_symlink_dev_zero", "zero.bin", "resolves outside the asset's folder",
         {"zero.bin": ("symlink", "/dev/zero")})
uri_case("uri_symlinked_dir_escape", "up/cases.json", "resolves outside the asset's folder",
         {"up": ("symlink", "..")})
uri_case("uri_fifo", "pipe.bin", "is not a regular file", setup={"fifo": "pipe.bin"})
uri_case("uri_directory", "sub", "is a directory", {"sub/keep.txt": b"keep\n"})
uri_case("uri_file_scheme", "file:///etc/passwd", "has a scheme")
uri_case("uri_http_scheme", "http://127.0.0.1:9/asset.bin", "has a scheme")
uri_case("uri_https_scheme", "https://example.invalid/asset.bin", "has a scheme")
uri_case("uri_missing_file", "nothere.bin", "not found")
# CVE-2022-3008: tinygltf 2.7 passed URIs to wordexp(), which runs command substitution.
# glint never calls tinygltf's loader; these must be plain (missing) file names.
uri_case("uri_wordexp_command", "$(touch PWNED).bin", "not found")
uri_case("uri_wordexp_backtick", "`touch PWNED`.bin", "not found")
uri_case("uri_wordexp_variable", "${HOME}/.profile", "not found")
uri_case("uri_wordexp_tilde", "~root/.profile", "not found")

# `glint pose` reads no images, so image messages appear only in these subcommands.
IMAGE_READERS = ["inspect", "render", "thumb"]

case("image_uri_absolute",
     textured({"uri": "/etc/passwd"}), "asset.gltf", "render", "is an absolute path",
     only=IMAGE_READERS)
case("image_uri_symlink_escape",
     textured({"uri": "tex.png"}, {"tex.png": ("symlink", "../cases.json")}), "asset.gltf",
     "render", "resolves outside the asset's folder", only=IMAGE_READERS)
case("image_uri_wordexp",
     textured({"uri": "$(touch PWNED).png"}), "asset.gltf", "render", "not found",
     only=IMAGE_READERS)

# --- data: URIs --------------------------------------------------------------------------

B64 = "data:application/octet-stream;base64,"
uri_case("base64_invalid_character", B64 + "AAA*AAAA", "invalid base64 character at offset 3")
uri_case("base64_length_not_multiple_of_4", B64 + "AAAAA", "is not a multiple of 4")
uri_case("base64_padding_in_middle", B64 + "AA==AAAA", "invalid base64 character at offset 2")
uri_case("base64_data_after_padding", B64 + "AAAAAA=A", "continues after '=' padding")
uri_case("base64_whitespace", B64 + "AAAA AAA", "invalid base64 character")
uri_case("base64_url_alphabet", B64 + "AA-_", "invalid base64 character")
uri_case("data_uri_not_base64", "data:application/octet-stream,AAAA", "is not base64-encoded")
uri_case("data_uri_no_comma", "data:application/octet-stream;base64", "no ',' separator")
case("image_data_uri_bad_base64", textured({"uri": "data:image/png;base64,iVBO!!!!"}),
     "asset.gltf", "render", "invalid base64 character", only=IMAGE_READERS)

# --- GLB container ----------------------------------------------------------------------


def glb_asset():
    a = Asset()
    a.triangle()
    a.finish_buffer(None)
    return dumps(a.doc), bytes(a.bin)


J, B = glb_asset()
good = make_glb(J, B)
jpad, bpad = pad4(J, b" "), pad4(B, b"\0")
case("glb_wrong_magic", {"asset.glb": b"glTX" + good[4:]}, "asset.glb", "error",
     "not a GLB file (wrong magic)")
case("glb_version_1", {"asset.glb": make_glb(J, B, version=1)}, "asset.glb", "error",
     "GLB version 1 is not supported")
case("glb_version_3", {"asset.glb": make_glb(J, B, version=3)}, "asset.glb", "error",
     "GLB version 3 is not supported")
case("glb_length_past_end", {"asset.glb": make_glb(J, B, length=len(good) + 4096)},
     "asset.glb", "error", "header says")
case("glb_length_0xffffffff", {"asset.glb": make_glb(J, B, length=0xFFFFFFFF)},
     "asset.glb", "error", "header says 4294967295 bytes")
case("glb_length_short_trailing", {"asset.glb": make_glb(J, B, length=12 + 8 + len(jpad)) },
     "asset.glb", "render", "trailing bytes ignored")
case("glb_json_chunk_length_past_end",
     {"asset.glb": make_glb(None, None, chunks=[(len(jpad) + 100, b"JSON", jpad)])},
     "asset.glb", "error", "runs past the end of the file")
case("glb_json_chunk_length_0xfffffff8",
     {"asset.glb": make_glb(None, None, chunks=[(0xFFFFFFF8, b"JSON", jpad)])},
     "asset.glb", "error", "length 4294967288 runs past the end of the file")
case("glb_bin_chunk_length_past_end",
     {"asset.glb": make_glb(None, None, chunks=[(len(jpad), b"JSON", jpad),
                                                (len(bpad) + 64, b"BIN\0", bpad)])},
     "asset.glb", "error", "GLB chunk 1 length")
case("glb_bin_chunk_first",
     {"asset.glb": make_glb(None, None, chunks=[(len(bpad), b"BIN\0", bpad),
                                                (len(jpad), b"JSON", jpad)])},
     "asset.glb", "error", "first chunk is not JSON")
case("glb_two_json_chunks",
     {"asset.glb": make_glb(None, None, chunks=[(len(jpad), b"JSON", jpad),
                                                (len(jpad), b"JSON", jpad)])},
     "asset.glb", "error", "second JSON chunk")
case("glb_bin_third_chunk",
     {"asset.glb": make_glb(None, None, chunks=[(len(jpad), b"JSON", jpad),
                                                (4, b"XTRA", b"\0\0\0\0"),
                                                (len(bpad), b"BIN\0", bpad)])},
     "asset.glb", "error", "BIN chunk must be the second chunk")
case("glb_truncated_mid_json", {"asset.glb": good[:40]}, "asset.glb", "error", "truncated")
case("glb_truncated_header", {"asset.glb": good[:9]}, "asset.glb", "error",
     "shorter than the 12-byte header")
case("glb_trailing_bytes",
     {"asset.glb": make_glb(None, None, chunks=[(len(jpad), b"JSON", jpad)]) + b"\0\0\0\0"},
     "asset.glb", "render", "trailing bytes ignored")
case("glb_chunk_header_cut",
     {"asset.glb": (lambda g: g[:8] + struct.pack("<I", len(g) + 4) + g[12:] + b"\0\0\0\0")(
         make_glb(None, None, chunks=[(len(jpad), b"JSON", jpad)]))},
     "asset.glb", "error", "GLB chunk 1 header is truncated")
case("glb_empty_json_chunk", {"asset.glb": make_glb(None, None, chunks=[(0, b"JSON", b"")])},
     "asset.glb", "error", "not valid glTF JSON")
case("glb_no_chunks", {"asset.glb": make_glb(None, None, chunks=[])}, "asset.glb", "error",
     "GLB has no JSON chunk")


def glb_bin_short():
    doc = json.loads(J)
    doc["buffers"][0]["byteLength"] = 4096
    j = pad4(dumps(doc), b" ")
    return make_glb(None, None, chunks=[(len(j), b"JSON", j), (len(bpad), b"BIN\0", bpad)])


case("glb_bin_shorter_than_buffer", {"asset.glb": glb_bin_short()}, "asset.glb", "render",
     "byteLength 4096 exceeds the BIN chunk")

# --- JSON document ---------------------------------------------------------------------

doc_only("json_empty_file", b"", "error", "file is empty")
doc_only("json_invalid", b'{"asset": {"version": "2.0"', "error", "not valid glTF JSON")
doc_only("json_top_level_array", b"[1, 2, 3]", "error", "JSON top level is not an object")
doc_only("json_missing_asset", {"scenes": []}, "error", "asset: missing")
doc_only("json_version_3", {"asset": {"version": "3.0"}}, "error", "glint reads glTF 2.x only")
doc_only("json_required_extension",
         {"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_hostile_unknown"],
          "extensionsRequired": ["EXT_hostile_unknown"]}, "error",
         "requires unsupported extension(s) EXT_hostile_unknown")
doc_only("json_wrong_types",
         {"asset": {"version": "2.0"}, "scene": "zero", "scenes": {"a": 1},
          "nodes": "none", "meshes": [{"primitives": 7}], "accessors": [None, 3, "x"],
          "materials": [{"pbrMetallicRoughness": {"baseColorFactor": "red"}}]},
         "render", "baseColorFactor: must be an array of 4 numbers")
case("json_binary_garbage", {"asset.gltf": bytes(range(256)) * 4}, "asset.gltf", "error",
     "not valid glTF JSON")

# --- images --------------------------------------------------------------------------

ONLY_IMG = ["inspect", "render", "thumb"]
case("png_truncated", textured({"uri": "tex.png"}, {"tex.png": png(16, 16, truncate_at=60)}),
     "asset.gltf", "render", "corrupt image data", only=ONLY_IMG)
case("png_corrupt_idat", textured({"uri": "tex.png"}, {"tex.png": png(16, 16, corrupt=True)}),
     "asset.gltf", "render", "corrupt image data", only=ONLY_IMG)
case("png_header_only", textured({"uri": "tex.png"}, {"tex.png": png(16, 16, header_only=True)}),
     "asset.gltf", "render", "image data", only=ONLY_IMG)
case("png_zero_size", textured({"uri": "tex.png"}, {"tex.png": png(0, 0, header_only=True)}),
     "asset.gltf", "render", "images[0]", only=ONLY_IMG)
case("png_2p31_wide", textured({"uri": "tex.png"},
                               {"tex.png": png(2**31 - 1, 1, header_only=True)}),
     "asset.gltf", "render", "images[0]", only=ONLY_IMG)
case("png_0xffffffff_square", textured({"uri": "tex.png"},
                                       {"tex.png": png(0xFFFFFFFF, 0xFFFFFFFF,
                                                       header_only=True)}),
     "asset.gltf", "render", "images[0]", only=ONLY_IMG)
case("jpeg_truncated", textured({"uri": "tex.jpg"}, {"tex.jpg": jpeg(16, 16, scan=False)}),
     "asset.gltf", "render", "images[0]", only=ONLY_IMG)
case("jpeg_absurd_dimensions", textured({"uri": "tex.jpg"},
                                        {"tex.jpg": jpeg(65535, 65535, scan=False)}),
     "asset.gltf", "render", "65535x65535", only=ONLY_IMG)
case("jpeg_garbage_after_soi", textured({"uri": "tex.jpg"},
                                        {"tex.jpg": b"\xff\xd8" + bytes(range(256)) * 2}),
     "asset.gltf", "render", "images[0]", only=ONLY_IMG)
case("image_gif_unsupported",
     textured({"uri": "tex.gif", "mimeType": "image/gif"},
              {"tex.gif": b"GIF89a\x01\x00\x01\x00\x00\x00\x00;"}),
     "asset.gltf", "render", "unsupported image format", only=ONLY_IMG)
case("image_ktx2_unsupported",
     textured({"uri": "tex.ktx2", "mimeType": "image/ktx2"},
              {"tex.ktx2": b"\xabKTX 20\xbb\r\n\x1a\n" + b"\0" * 64}),
     "asset.gltf", "render", "KTX2", only=ONLY_IMG)
case("image_webp_truncated",
     textured({"uri": "tex.webp", "mimeType": "image/webp"},
              {"tex.webp": b"RIFF\x24\x00\x00\x00WEBPVP8 \x18\x00\x00\x00"}),
     "asset.gltf", "render", "images[0]", only=ONLY_IMG)
case("image_no_source", textured({"name": "nothing"}), "asset.gltf", "render",
     "has neither a uri nor a bufferView", only=ONLY_IMG)
case("image_bufferview_out_of_range", textured({"bufferView": 40, "mimeType": "image/png"}),
     "asset.gltf", "render", "bufferView 40 does not exist")
case("jpeg_valid_control", textured({"uri": "tex.jpg"}, {"tex.jpg": jpeg(16, 16)}),
     "asset.gltf", "render", "")
case("png_valid_control", textured({"uri": "tex.png"}, {"tex.png": png(4, 4)}),
     "asset.gltf", "render", "")


# --- writing ------------------------------------------------------------------------------

def write_all():
    os.makedirs(OUT, exist_ok=True)
    names = set()
    for name, files, meta in CASES:
        assert name not in names, name
        names.add(name)
        folder = os.path.join(OUT, name)
        if os.path.lexists(folder):
            shutil.rmtree(folder)
        os.makedirs(folder)
        for rel, data in sorted(files.items()):
            path = os.path.join(folder, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            if isinstance(data, tuple) and data[0] == "symlink":
                os.symlink(data[1], path)
            else:
                with open(path, "wb") as f:
                    f.write(data)
    with open(os.path.join(OUT, "cases.json"), "w") as f:
        json.dump({"cases": [m for _, _, m in CASES]}, f, indent=1, sort_keys=True)
        f.write("\n")
    print("wrote %d cases to %s" % (len(CASES), OUT))


write_all()
