# Renders a glTF asset with Blender Cycles (3.4) under settings matched to glint's
# `glint render` (explicit camera, uniform environment, box pixel filter, linear EXR),
# as an independent path tracer to compare glint against (issues #4 and #7).
# Run: blender -b -noaudio --factory-startup -P scripts/cycles/render_cycles.py -- --gltf F ...
import argparse
import math
import os
import re
import sys
import tempfile
import time

import bpy
from mathutils import Matrix, Vector


def parse_vec3(text):
    parts = [float(p) for p in text.split(",")]
    if len(parts) != 3:
        raise argparse.ArgumentTypeError("expected X,Y,Z, got '%s'" % text)
    return parts


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    # argparse takes "-0.2,1,3" for an option; glue each vector value to its option.
    vec_options = ("--camera-position", "--camera-target", "--camera-up", "--env-color")
    glued = []
    i = 0
    while i < len(argv):
        if argv[i] in vec_options and i + 1 < len(argv):
            glued.append(argv[i] + "=" + argv[i + 1])
            i += 2
        else:
            glued.append(argv[i])
            i += 1
    argv = glued
    p = argparse.ArgumentParser(prog="render_cycles.py")
    p.add_argument("--gltf", required=True)
    p.add_argument("--out", required=True, help="32-bit float RGBA EXR")
    p.add_argument("--width", type=int, default=512)
    p.add_argument("--height", type=int, default=512)
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--camera-position", type=parse_vec3, required=True,
                   help="glTF world space (+Y up)")
    p.add_argument("--camera-target", type=parse_vec3, required=True,
                   help="glTF world space (+Y up)")
    p.add_argument("--camera-up", type=parse_vec3, default=[0.0, 1.0, 0.0],
                   help="glTF world space (+Y up)")
    p.add_argument("--fov", type=float, default=40.0, help="vertical field of view, degrees")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-bounces", type=int, default=8)
    p.add_argument("--env-color", type=parse_vec3, default=[1.0, 1.0, 1.0])
    p.add_argument("--env-map", default=None,
                   help="equirectangular map in glint's convention (see README.md); "
                        "replaces --env-color")
    return p.parse_args(argv)


# Column shift between glint's equirectangular convention and Blender's, as a fraction
# of the width (derived in README.md and checked by a render, see there).
ENV_U_SHIFT = float(os.environ.get("GLINT_CYCLES_ENV_SHIFT", "0.25"))


def gltf_to_blender(v):
    # glTF is +Y up, right-handed; the bundled importer maps (x, y, z) to Blender's +Z up
    # frame as (x, -z, y), so positions given in glTF space are converted the same way.
    return Vector((v[0], -v[2], v[1]))


def clear_scene():
    # --factory-startup brings a cube, a light and a camera: none of them is wanted.
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    for coll in (bpy.data.meshes, bpy.data.lights, bpy.data.cameras, bpy.data.materials):
        for block in list(coll):
            coll.remove(block)


def patch_numpy_aliases():
    # Debian 12 pairs Blender 3.4 with NumPy 1.24, which removed the deprecated `np.bool`
    # alias that the bundled importer (io_scene_gltf2 3.4.50) still uses when setting
    # face smoothing; restore the alias (it always meant the builtin bool) for this run.
    import numpy
    for name, value in (("bool", bool), ("int", int), ("float", float), ("object", object)):
        if name not in numpy.__dict__:
            setattr(numpy, name, value)


def import_gltf(path):
    patch_numpy_aliases()
    # NORMALS: the file's normals as glint uses them (flat where the file has none).
    result = bpy.ops.import_scene.gltf(filepath=path, import_shading="NORMALS",
                                       merge_vertices=False)
    if "FINISHED" not in result:
        raise RuntimeError("glTF import failed: %s" % path)
    # The asset's own cameras and KHR_lights_punctual lights are imported too: the
    # comparison uses our camera and only the environment, as glint does with the
    # assets compared here (none of them has punctual lights).
    for obj in list(bpy.data.objects):
        if obj.type in ("CAMERA", "LIGHT"):
            bpy.data.objects.remove(obj, do_unlink=True)


def load_env_map(path):
    # glint maps a glTF direction to u = 0.5 + atan2(x, -z) / (2 pi); Blender's
    # equirectangular texture, after the importer's (x, y, z) -> (x, -z, y), reads the
    # same direction at u - ENV_U_SHIFT. Rolling the columns by that shift makes both
    # renderers see one sky (rows agree: both put +Y / +Z up at the top row).
    import numpy
    src = bpy.data.images.load(path, check_existing=False)
    src.colorspace_settings.name = "Linear"
    w, h = src.size
    px = numpy.array(src.pixels[:], dtype=numpy.float32).reshape(h, w, 4)
    shift = int(round(ENV_U_SHIFT * w))
    # A new in-memory float image: Cycles reads its pixels from Blender, whereas a
    # file-backed image would be read again from the file, unrolled.
    img = bpy.data.images.new("glint_env", w, h, alpha=True, float_buffer=True)
    img.colorspace_settings.name = "Linear"
    img.pixels.foreach_set(numpy.roll(px, -shift, axis=1).ravel())
    img.update()
    return img


def set_world(scene, color, env_map=None):
    world = bpy.data.worlds.new("uniform") if scene.world is None else scene.world
    scene.world = world
    world.use_nodes = True
    nodes = world.node_tree.nodes
    nodes.clear()
    bg = nodes.new("ShaderNodeBackground")
    bg.inputs["Color"].default_value = (color[0], color[1], color[2], 1.0)
    if env_map:
        tex = nodes.new("ShaderNodeTexEnvironment")
        tex.image = load_env_map(env_map)
        tex.interpolation = "Linear"
        tex.projection = "EQUIRECTANGULAR"
        world.node_tree.links.new(tex.outputs["Color"], bg.inputs["Color"])
    bg.inputs["Strength"].default_value = 1.0
    out = nodes.new("ShaderNodeOutputWorld")
    world.node_tree.links.new(bg.outputs["Background"], out.inputs["Surface"])


def add_camera(scene, args):
    cam_data = bpy.data.cameras.new("glint_camera")
    cam_data.type = "PERSP"
    # Vertical FOV as glint's --fov: with sensor_fit VERTICAL the sensor height is the
    # reference, and lens = h / (2 tan(fov / 2)); the horizontal extent follows the
    # image aspect, as in glint.
    cam_data.sensor_fit = "VERTICAL"
    cam_data.sensor_height = 24.0
    cam_data.lens = cam_data.sensor_height / (2.0 * math.tan(math.radians(args.fov) / 2.0))
    cam_data.shift_x = 0.0
    cam_data.shift_y = 0.0
    # glint's explicit camera clips nothing in front of the asset; Cycles' default 0.1 m
    # near plane would cut small assets seen from close, so push the planes far apart.
    cam_data.clip_start = 1e-4
    cam_data.clip_end = 1e6
    cam = bpy.data.objects.new("glint_camera", cam_data)
    scene.collection.objects.link(cam)

    pos = gltf_to_blender(args.camera_position)
    target = gltf_to_blender(args.camera_target)
    up_hint = gltf_to_blender(args.camera_up)
    forward = (target - pos).normalized()
    right = forward.cross(up_hint).normalized()
    up = right.cross(forward)
    # Blender cameras look down local -Z with local +Y up (columns: right, up, back).
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0] = right[row]
        m[row][1] = up[row]
        m[row][2] = -forward[row]
        m[row][3] = pos[row]
    cam.matrix_world = m
    scene.camera = cam


def configure_materials():
    # Single-scatter GGX as in glTF Appendix B (Blender's Principled default in 3.4 is
    # GGX already; set it explicitly so a changed default cannot slip in multiscatter).
    count = 0
    for mat in bpy.data.materials:
        if not mat.use_nodes or mat.node_tree is None:
            continue
        for node in mat.node_tree.nodes:
            if node.type == "BSDF_PRINCIPLED":
                node.distribution = "GGX"
                count += 1
    return count


def configure_cycles(scene, args):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = args.spp
    c.seed = args.seed
    c.use_animated_seed = False
    c.time_limit = 0.0
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.use_preview_denoising = False
    # No clamping and no glossy blur: both bias the estimate (Cycles' defaults clamp
    # indirect light at 10 and blur glossy by 1.0).
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.max_bounces = args.max_bounces
    c.diffuse_bounces = args.max_bounces
    c.glossy_bounces = args.max_bounces
    c.transmission_bounces = args.max_bounces
    c.volume_bounces = 0
    # glint passes through up to 64 MASK/BLEND or culled surfaces without spending a
    # bounce; Cycles' transparent bounces are the same thing.
    c.transparent_max_bounces = 64
    # Blender 3.4 has no light tree (it arrived in 3.5); the only light is the world.
    if hasattr(c, "use_light_tree"):
        c.use_light_tree = True
    # Pixel filter: a box of width 1 pixel is exactly glint's uniform jitter inside the
    # pixel (Cycles' default is Blackman-Harris 1.5 px, which blurs).
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.use_auto_tile = False

    r = scene.render
    r.resolution_x = args.width
    r.resolution_y = args.height
    r.resolution_percentage = 100
    r.pixel_aspect_x = 1.0
    r.pixel_aspect_y = 1.0
    r.film_transparent = True  # alpha = coverage, environment not in the beauty
    r.use_motion_blur = False
    r.threads_mode = "FIXED"
    r.threads = args.threads
    r.use_persistent_data = False

    # Linear scene-referred output: Standard view, no look, no exposure or gamma change
    # (an EXR is written linear anyway; this keeps a PNG preview honest too).
    scene.display_settings.display_device = "sRGB"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.sequencer_colorspace_settings.name = "Linear"

    s = r.image_settings
    s.file_format = "OPEN_EXR"
    s.color_mode = "RGBA"
    s.color_depth = "32"
    s.exr_codec = "ZIP"
    r.use_file_extension = False
    r.filepath = args.out


def parse_cycles_log(log):
    """Cycles' timings from its --debug-cycles log (Blender 3.4 wording)."""
    out = {}
    # Render scheduler summary: "Path Tracing   <wall>   <average>" (seconds).
    m = re.search(r"^\s*Path Tracing\s+([0-9.]+)\s+[0-9.]+\s*$", log, re.M)
    if m:
        out["path_tracing_seconds"] = float(m.group(1))
    m = re.search(r"Render time \(without synchronization\): ([0-9.]+)", log)
    if m:
        out["render_without_sync_seconds"] = float(m.group(1))
    m = re.search(r"Total render time: ([0-9.]+)", log)
    if m:
        out["total_render_seconds"] = float(m.group(1))
    return out


def main():
    args = parse_args()
    t0 = time.perf_counter()
    clear_scene()
    import_gltf(args.gltf)
    t_import = time.perf_counter() - t0
    scene = bpy.context.scene
    scene.frame_set(scene.frame_start)
    set_world(scene, args.env_color, args.env_map)
    add_camera(scene, args)
    principled = configure_materials()
    configure_cycles(scene, args)

    # Cycles' own timings ("Full path tracing report", session totals) are glog lines on
    # standard error, printed only with Blender's --debug-cycles: copy file descriptor 2
    # into a temporary file during the render, then parse and replay it.
    capture = tempfile.TemporaryFile(mode="w+b")
    sys.stderr.flush()
    saved_fd = os.dup(2)
    os.dup2(capture.fileno(), 2)
    t1 = time.perf_counter()
    try:
        bpy.ops.render.render(write_still=True)
    finally:
        t_render = time.perf_counter() - t1
        sys.stderr.flush()
        os.dup2(saved_fd, 2)
        os.close(saved_fd)
    capture.seek(0)
    log = capture.read().decode("utf-8", "replace")
    capture.close()
    sys.stderr.write(log)
    sys.stderr.flush()
    timings = parse_cycles_log(log)

    print("render_cycles: principled_nodes=%d" % principled)
    print("render_cycles: import_seconds=%.3f" % t_import)
    print("render_cycles: render_call_seconds=%.3f" % t_render)
    if timings:
        for key in ("path_tracing_seconds", "render_without_sync_seconds",
                    "total_render_seconds"):
            if key in timings:
                print("render_cycles: %s=%.4f" % (key, timings[key]))
    else:
        print("render_cycles: note: run Blender with --debug-cycles for Cycles' own "
              "path tracing time")
    print("render_cycles: wrote %s" % args.out)


if __name__ == "__main__":
    try:
        main()
    except Exception as exc:  # report and exit non-zero instead of Blender's exit 0
        print("render_cycles: error: %s" % exc, file=sys.stderr)
        import traceback
        traceback.print_exc()
        sys.exit(2)
