// Image input and output for glint: decoding glTF texture bytes into RGBA8 pixels,
// reading environment maps and images to compare, and writing EXR (linear, multi-layer),
// PNG (8-bit RGBA with text metadata) and animated GIF. Behind this header (src/io/):
// native codecs for PNG (libpng), JPEG (libjpeg-turbo), WebP (libwebp), OpenEXR and
// Radiance HDR, and an OpenImageIO module loaded only on demand for every other format
// read and for GIF output. No third-party type appears here. Every write is atomic.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "glint/gltf_import.h"
#include "glint/image.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

// ---------------------------------------------------------------------------------------
// Texture decoding

// Limits checked against each image's declared dimensions (read from its header) before
// any pixel memory is committed. Defaults equal ImportLimits in gltf_import.h.
struct ImageDecodeOptions {
    uint64_t max_texture_pixels = 8192ull * 8192;      // per image
    uint64_t max_total_texture_pixels = 512ull << 20;  // all images of the scene
    // Decode only the images the renderer samples: those of a material's base colour,
    // metallic-roughness, normal or emissive texture. The others (occlusion maps, which
    // a path tracer does not use, images no material uses, textures of extensions glint
    // does not implement) keep their encoded bytes (so `glint diff` still compares them),
    // get no pixels and no warning, and cost no decode time. Off: every image is decoded
    // (inspect reports them all).
    bool only_rendered_images = false;
    // Texture detail for small outputs (thumb): 0 decodes every image at full size.
    // Otherwise an image whose larger side is at least twice this many pixels is
    // decoded at 1/2, 1/4 or 1/8 of its size, the smallest of these that keeps its
    // larger side at least this: a JPEG by libjpeg's DCT-domain scaling (so also for
    // less work), a PNG without alpha by averaging blocks of its rows as they are
    // decoded (each pixel the rounded mean of its block, in the stored values), a WebP
    // without alpha by libwebp's rescaler (an area average) as it decodes. Its
    // Image::width and height are then the reduced ones; UVs address the same image.
    // PNGs and WebPs with alpha (averaging colour with transparent texels would bleed
    // into the edges, and averaged coverage would move alpha-MASK cutoffs) are decoded
    // at full size. The total budget still counts every image at its declared size (a
    // progressive JPEG's coefficients take full-size memory at any scale).
    uint32_t min_texture_side = 0;
};

// The scale denominator (1, 2, 4 or 8) that ImageDecodeOptions::min_texture_side picks
// for an image of w x h.
int texture_scale_denominator(int w, int h, uint32_t min_texture_side);

// The decode limits that go with an importer configuration.
inline ImageDecodeOptions make_decode_options(const ImportLimits& limits) {
    ImageDecodeOptions options;
    options.max_texture_pixels = limits.max_texture_pixels;
    options.max_total_texture_pixels = limits.max_total_texture_pixels;
    return options;
}

// Decodes every Image::encoded of `scene` (PNG, JPEG, WebP, recognised by their
// signature bytes, the declared mime type only naming the format in messages) into
// Image::pixels: 8-bit RGBA, straight (unassociated) alpha, row 0 at the top. Gray,
// gray+alpha and RGB are expanded (alpha 255 when absent); 16-bit channels are scaled to
// 8 bits. Fills width, height, source_channels and releases `encoded`.
// Images with no bytes are left untouched; with `options.only_rendered_images` so are
// the images no rendered texture slot uses. Images that cannot be used (unsupported
// format such as KTX2/Basis Universal, truncated or corrupt data, dimensions over
// `options.max_texture_pixels`, or the total budget exhausted, counted in image index
// order) get `decode_failed = true`, no pixels, and one warning in `diagnostics`:
//   "<asset file>: images[3] (\"name\", source): <problem>; material falls back to its
//   factors". Never throws or aborts on bad data. Images are decoded in parallel (TBB);
// pixels and warning order do not depend on the thread count.
void decode_images(Scene& scene, const ImageDecodeOptions& options,
                   Diagnostics& diagnostics);

// ---------------------------------------------------------------------------------------
// Metadata

// Ordered string key/value pairs stored with an image: EXR string attributes or PNG
// tEXt chunks. Keys are written as given; glint's own keys use the "glint:" prefix
// (e.g. "glint:version", "glint:spp", "glint:seed", "glint:camera", "glint:environment",
// "glint:source_sha256"); freedesktop thumbnails use "Thumb::URI" and "Thumb::MTime".
struct ImageMetadata {
    std::vector<std::pair<std::string, std::string>> entries;

    // Replaces the value of an existing key or appends a new pair.
    void set(const std::string& key, const std::string& value) {
        for (auto& entry : entries)
            if (entry.first == key) {
                entry.second = value;
                return;
            }
        entries.emplace_back(key, value);
    }
    // The value for `key`, or nullptr.
    const std::string* find(const std::string& key) const {
        for (const auto& entry : entries)
            if (entry.first == key) return &entry.second;
        return nullptr;
    }
};

// ---------------------------------------------------------------------------------------
// Reading

// What read_image() found out about a file besides its pixels.
struct ImageFileInfo {
    std::string format;           // OpenImageIO's format names: "openexr", "hdr", "png",
                                  // "jpeg", "webp", "gif", "tiff", ...
    int bits_per_sample = 0;      // as stored: 8, 16, 32 (float), ...
    bool float_data = false;      // stored as half/float: values are scene-linear
    // True when the stored values are display-encoded (8/16-bit integer formats such as
    // PNG and JPEG, normally sRGB): read_image() does NOT decode them to linear; call
    // srgb_decode per colour channel when linear values are wanted.
    bool display_encoded = false;
    std::string color_space;      // the file's declared colour space, if any ("sRGB",
                                  // "Linear", ...)
    ImageMetadata metadata;       // every string attribute of the file
    int subimages = 1;            // frames of an animation (GIF), parts of a multi-part EXR
};

// Reads the first subimage of an image file into a FloatImage, with the file's channel
// names (EXR layers such as "albedo.R" kept; bare R, G, B, A come first, other channels
// may be reordered, so look them up by name). The format is recognised by the file's
// signature bytes, not its name: PNG, JPEG, WebP, OpenEXR and Radiance HDR are read by
// glint's own codecs; anything else (TIFF, PNM, BMP, GIF, ...) through the OpenImageIO
// module, which is loaded on this first use (an error names the module file and where
// it was looked for when it is missing). Values are the stored values converted to
// float, NOT colour-converted: float formats (.hdr, .exr) are linear as stored; integer
// formats are scaled to [0, 1] and remain display-encoded (see
// ImageFileInfo::display_encoded). Alpha is returned as stored: straight for PNG,
// premultiplied RGB for EXR (OpenEXR's convention). Errors: unreadable, missing,
// corrupt or unsupported file; the message names the path and carries the reason.
Result<FloatImage> read_image(const std::string& path, ImageFileInfo* info = nullptr);

// ---------------------------------------------------------------------------------------
// Writing (all atomic: a temporary file in the destination directory, then a rename, so
// readers never see a partial file and a failure leaves no file behind)

// Writes `image` as a 32-bit float OpenEXR file, one EXR channel per FloatImage channel
// with the same names (layer-style "albedo.R", "normal.X", "depth.Z"), ZIP compression,
// and `meta` as string attributes (written with OpenEXR directly). Error: empty image,
// data size mismatch, duplicate channel names, a metadata key that clashes with a
// standard EXR attribute of another type, or an OpenEXR/file-system failure (message
// names the path).
Status write_exr(const std::string& path, const FloatImage& image,
                 const ImageMetadata& meta);

// Writes an 8-bit RGBA PNG (straight alpha, sRGB-encoded values as given) with `meta`
// as tEXt chunks. `rgba8` holds w * h * 4 bytes, row 0 at the top. PNG keywords must be
// 1-79 printable Latin-1 characters (PNG spec 11.3.4.2); other keys are an error.
// Written with libpng at a fixed zlib level and no time stamp, so the same pixels and
// metadata always give the same bytes.
Status write_png(const std::string& path, const std::vector<uint8_t>& rgba8, int w, int h,
                 const ImageMetadata& meta);

// Writes an animated GIF looping forever at `fps` frames per second (GIF stores frame
// delays in 1/100 s, so the rate is rounded to that). Each frame is w * h * 4 RGBA8
// bytes; OpenImageIO (through its on-demand module: an error when it cannot be loaded)
// quantises to a 256-colour palette per frame and GIF has 1-bit
// transparency. The path must end in ".gif": OpenImageIO 2.4 writes single-image WebP
// only, so animated WebP is not offered. Composite over a solid background first
// (BackgroundMode::Color): partial alpha does not survive GIF. Determinism: pixels are
// reproducible; file bytes are too unless a frame has fewer than 256 colours, where
// OpenImageIO 2.4 leaves unused palette slots uninitialised. Error: no frames, a frame
// of the wrong size, fps <= 0, or a write failure.
Status write_animated(const std::string& path,
                      const std::vector<std::vector<uint8_t>>& frames, int w, int h,
                      double fps, const ImageMetadata& meta = {});

}  // namespace glint
