#!/usr/bin/python3
# Image arithmetic for the glint-vs-Cycles scripts: camera placement from bounds, linear
# EXR comparison (means, RMSE, coverage, side-by-side PNG) and RMSE against a reference.
# Needs Debian's python3-numpy and python3-openimageio (run with /usr/bin/python3).
import argparse
import json
import math
import sys

import numpy as np
import OpenImageIO as oiio

# Rec. 709 / sRGB luminance weights (linear RGB, the working space of both renderers).
LUM = np.array([0.2126, 0.7152, 0.0722], dtype=np.float64)

# A pixel counts as covered when its alpha is within 1e-3 of 1 in BOTH images: the
# interior of the silhouette, where the two renderers shade the same surface and edge
# antialiasing (a coverage question, measured separately) does not enter the means.
COVERED_ALPHA = 0.999


def read_rgba(path):
    inp = oiio.ImageInput.open(path)
    if inp is None:
        sys.exit("image_metrics: cannot open %s: %s" % (path, oiio.geterror()))
    spec = inp.spec()
    names = list(spec.channelnames)
    data = inp.read_image(0, 0, 0, spec.nchannels, oiio.FLOAT)
    inp.close()
    data = np.asarray(data, dtype=np.float64).reshape(spec.height, spec.width, spec.nchannels)
    out = np.zeros((spec.height, spec.width, 4))
    for i, c in enumerate("RGBA"):
        if c not in names:
            sys.exit("image_metrics: %s has no channel %s" % (path, c))
        out[..., i] = data[..., names.index(c)]
    extra = {}
    for name in names:
        if name not in ("R", "G", "B", "A"):
            extra[name] = data[..., names.index(name)]
    return out, extra


def srgb_encode(x):
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def display(rgba):
    # Premultiplied colour over a dark grey backdrop (linear 0.02), clamped, sRGB: the
    # same mapping for both renderers (Blender's "Standard" view), so panels compare.
    rgb = rgba[..., :3] + (1.0 - rgba[..., 3:4]) * 0.02
    return srgb_encode(rgb)


def diff_panel(a, b, scale):
    # Signed luminance difference: red where A (glint) is brighter, blue where B
    # (Cycles) is; full intensity at |dL| = scale (linear units).
    d = (a[..., :3] @ LUM) - (b[..., :3] @ LUM)
    t = np.clip(np.abs(d) / scale, 0.0, 1.0)
    out = np.zeros(a.shape[:2] + (3,))
    out[..., 0] = np.where(d > 0, t, 0.0)
    out[..., 2] = np.where(d < 0, t, 0.0)
    out[..., 1] = 0.15 * t
    return srgb_encode(out)


def write_png(path, rgb):
    h, w, _ = rgb.shape
    pixels = np.ascontiguousarray((np.clip(rgb, 0, 1) * 255.0 + 0.5).astype(np.uint8))
    out = oiio.ImageOutput.create(path)
    if out is None:
        sys.exit("image_metrics: cannot write %s: %s" % (path, oiio.geterror()))
    out.open(path, oiio.ImageSpec(w, h, 3, oiio.UINT8))
    out.write_image(pixels)
    out.close()


def cmd_camera(args):
    with open(args.inspect_json) as f:
        bounds = json.load(f)["bounds"]
    lo = np.array(bounds["min"], dtype=np.float64)
    hi = np.array(bounds["max"], dtype=np.float64)
    centre = 0.5 * (lo + hi)
    radius = 0.5 * float(np.linalg.norm(hi - lo))
    az = math.radians(args.azimuth)
    el = math.radians(args.elevation)
    back = np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
    # The bounding sphere fits the vertical FOV with the given margin (square images).
    distance = args.margin * radius / math.sin(math.radians(args.fov) / 2.0)
    pos = centre + distance * back
    fmt = lambda v: ",".join("%.6g" % x for x in v)
    print(fmt(pos), fmt(centre))


def cmd_make_env(args):
    # A directional sky in glint's convention (README.md "Lighting"): a dim uniform floor,
    # a bluish sky rising toward +Y and a warm soft lobe from (1, 1, 0.6) (glTF space,
    # right-upper-front), so normal maps and orientation show in the shading.
    w, h = args.width, args.width // 2
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    uu, vv = np.meshgrid(u, v)
    theta = vv * math.pi
    phi = (uu - 0.5) * 2.0 * math.pi
    x = np.sin(theta) * np.sin(phi)
    y = np.cos(theta)
    z = -np.sin(theta) * np.cos(phi)
    s = np.array([1.0, 1.0, 0.6]); s /= np.linalg.norm(s)
    lobe = np.maximum(0.0, x * s[0] + y * s[1] + z * s[2]) ** 16
    sky = np.maximum(0.0, y)
    img = np.zeros((h, w, 3), dtype=np.float32)
    for c, (floor, skyc, sun) in enumerate(zip((0.05, 0.05, 0.05), (0.2, 0.35, 0.6),
                                               (6.0, 5.0, 3.5))):
        img[..., c] = floor + skyc * sky + sun * lobe
    out = oiio.ImageOutput.create(args.out)
    out.open(args.out, oiio.ImageSpec(w, h, 3, oiio.FLOAT))
    out.write_image(img)
    out.close()


def cmd_compare(args):
    a, a_extra = read_rgba(args.glint)
    b, _ = read_rgba(args.cycles)
    if a.shape != b.shape:
        sys.exit("image_metrics: sizes differ: %s vs %s" % (a.shape, b.shape))
    la = a[..., :3] @ LUM
    lb = b[..., :3] @ LUM
    covered = (a[..., 3] >= COVERED_ALPHA) & (b[..., 3] >= COVERED_ALPHA)
    n_cov = int(covered.sum())
    res = {
        "pixels": int(la.size),
        "covered_pixels": n_cov,
        "mean_lum_glint": float(la.mean()),
        "mean_lum_cycles": float(lb.mean()),
        "coverage_glint": float(a[..., 3].mean()),
        "coverage_cycles": float(b[..., 3].mean()),
        "alpha_mean_abs_diff": float(np.abs(a[..., 3] - b[..., 3]).mean()),
        "rmse_rgb": float(np.sqrt(np.mean((a[..., :3] - b[..., :3]) ** 2))),
    }
    if n_cov > 0:
        ma = float(la[covered].mean())
        mb = float(lb[covered].mean())
        res["covered_mean_lum_glint"] = ma
        res["covered_mean_lum_cycles"] = mb
        res["covered_rel_diff"] = (ma - mb) / mb if mb > 0 else float("nan")
        rmse_cov = float(np.sqrt(np.mean((a[covered, :3] - b[covered, :3]) ** 2)))
        res["covered_rmse_rgb"] = rmse_cov
        res["covered_rel_rmse"] = rmse_cov / mb if mb > 0 else float("nan")
        # Per-channel ratio glint / Cycles over covered pixels: a colour-space or
        # base-colour mistake shows as channels disagreeing with each other.
        res["covered_channel_ratio"] = [
            float(a[covered, c].mean() / max(b[covered, c].mean(), 1e-12)) for c in range(3)]
        # Structure: the RMSE left after fitting Cycles' colour as an affine function of
        # glint's, per channel (b ~ k a + c, least squares), relative to glint's mean.
        # The expected BRDF differences are smooth: Burley's diffuse scales the diffuse
        # (k), Principled v1's specular added on top of the full diffuse is a nearly
        # constant offset under a uniform sky (c). A misplaced or mirrored texture, a
        # flipped normal map or a wrong orientation is not affine and stays.
        resid = []
        for ch in range(3):
            x = a[covered, ch]
            y = b[covered, ch]
            design = np.stack([x, np.ones_like(x)], axis=1)
            coef, *_ = np.linalg.lstsq(design, y, rcond=None)
            resid.append(y - design @ coef)
        struct = float(np.sqrt(np.mean(np.concatenate(resid) ** 2)))
        res["covered_struct_rel_rmse"] = struct / ma if ma > 0 else float("nan")
        # glint's noise floor: variance.Y is the per-pixel sample variance of luminance;
        # the standard error of the pixel mean is sqrt(var / n). Both renderers are
        # assumed equally noisy (same spp, both unbiased path tracers), so the noise part
        # of the structure figure is about sqrt(2) x glint's RMS standard error.
        if "variance.Y" in a_extra and "samples.N" in a_extra:
            n = np.maximum(a_extra["samples.N"][covered], 1.0)
            se = np.sqrt(np.maximum(a_extra["variance.Y"][covered], 0.0) / n)
            se_rms = float(np.sqrt(np.mean(se ** 2)))
            res["glint_lum_stderr_rms"] = se_rms
            res["covered_noise_rel"] = math.sqrt(2.0) * se_rms / ma if ma > 0 else float("nan")
    if args.png:
        panel = np.concatenate([display(a), display(b), diff_panel(a, b, args.diff_scale)],
                               axis=1)
        write_png(args.png, panel)
    text = json.dumps(res, indent=1)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print(text)


def cmd_rmse(args):
    a, _ = read_rgba(args.image)
    b, _ = read_rgba(args.reference)
    if a.shape != b.shape:
        sys.exit("image_metrics: sizes differ: %s vs %s" % (a.shape, b.shape))
    rmse = float(np.sqrt(np.mean((a[..., :3] - b[..., :3]) ** 2)))
    print("%.6g" % rmse)


def main():
    p = argparse.ArgumentParser(prog="image_metrics.py")
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("camera", help="camera position and target from glint inspect --json")
    c.add_argument("inspect_json")
    c.add_argument("--azimuth", type=float, default=35.0)
    c.add_argument("--elevation", type=float, default=20.0)
    c.add_argument("--fov", type=float, default=40.0)
    c.add_argument("--margin", type=float, default=1.05)
    c.set_defaults(func=cmd_camera)
    c = sub.add_parser("make-env", help="directional test sky, glint's mapping")
    c.add_argument("out")
    c.add_argument("--width", type=int, default=512)
    c.set_defaults(func=cmd_make_env)
    c = sub.add_parser("compare", help="glint EXR vs Cycles EXR")
    c.add_argument("glint")
    c.add_argument("cycles")
    c.add_argument("--png")
    c.add_argument("--json")
    c.add_argument("--diff-scale", type=float, default=0.1)
    c.set_defaults(func=cmd_compare)
    c = sub.add_parser("rmse", help="RMSE over all pixels, linear RGB")
    c.add_argument("image")
    c.add_argument("reference")
    c.set_defaults(func=cmd_rmse)
    args = p.parse_args()
    args.func(args)


if __name__ == "__main__":
    main()
