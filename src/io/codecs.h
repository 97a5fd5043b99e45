// glint's own image codecs, used by decode_images() (textures) and read_image()/write_*
// (files): PNG (libpng), JPEG (libjpeg-turbo), WebP (libwebp), OpenEXR (OpenEXR 3.1) and
// Radiance RGBE (written here). Third-party headers stay in the .cpp files. Every
// function returns "" on success or a one-line problem text; none throws or aborts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "glint/image.h"
#include "glint/image_io.h"

namespace glint {

// ---------------------------------------------------------------------------------------
// Textures: encoded bytes -> straight-alpha RGBA8, row 0 at the top

// The outcome of a texture decode. `pixels` holds width * height * 4 bytes.
struct Rgba8Image {
    int width = 0;
    int height = 0;
    int source_channels = 0;  // channels in the file (palette counts as RGB, tRNS as A)
    std::vector<uint8_t> pixels;
};

// read_image()'s view of an 8-bit decode: `channels` (e.g. {"Y"} or {"R","G","B"}) take
// the first channels.size() bytes of each RGBA8 pixel, scaled to [0, 1] and left
// display-encoded (sRGB), and `info` describes an 8-bit `format` file.
void rgba8_to_float_image(const Rgba8Image& rgba, std::vector<std::string> channels,
                          const char* format, FloatImage& out, ImageFileInfo& info);

// PNG of any colour type, bit depth and interlacing. 16-bit samples are scaled to 8 bits
// as round(v * 255 / 65535). `expect_w`/`expect_h` are the sizes the header check saw;
// a decoder that disagrees is reported as a problem. `scale_denominator` 2, 4 or 8
// box-averages an image without alpha (gray or RGB, no tRNS) to that fraction of its
// size, ceil(w / d) x ceil(h / d), as its rows are decoded; an image with alpha keeps
// its size.
[[nodiscard]] std::string decode_png_rgba8(const uint8_t* data, size_t size, int expect_w,
                                           int expect_h, Rgba8Image& out,
                                           int scale_denominator = 1);
// Baseline or progressive JPEG in gray, YCbCr/RGB or CMYK/YCCK (Adobe-inverted, as
// Photoshop writes it). A stream libjpeg only warns about (truncated, corrupt entropy
// data) is a problem. `scale_denominator` 2, 4 or 8 decodes at that fraction of the
// size (libjpeg's DCT-domain scaling: each output pixel is about the mean of a 2 x 2,
// 4 x 4 or 8 x 8 block, for less inverse-DCT work and memory); the output is then
// scaled_side(expect_w) x scaled_side(expect_h).
[[nodiscard]] std::string decode_jpeg_rgba8(const uint8_t* data, size_t size, int expect_w,
                                            int expect_h, Rgba8Image& out,
                                            int scale_denominator = 1);
// The texture decoders' scales (ImageDecodeOptions::min_texture_side): 1, 2, 4 or 8.
inline bool is_scale_denominator(int d) { return d == 1 || d == 2 || d == 4 || d == 8; }
// The decoders' answer to a scale they cannot take ("" for 1, 2, 4 and 8), naming the
// format ("JPEG", "PNG", "WebP").
inline std::string scale_denominator_problem(const char* format, int d) {
    if (is_scale_denominator(d)) return "";
    return std::string(format) + " scale 1/" + std::to_string(d) + " is not 1, 1/2, 1/4 or 1/8";
}
// A side of `size` pixels decoded at 1 / scale_denominator: rounded up, as libjpeg does
// and as the PNG reduction's narrower edge blocks give.
inline int scaled_side(int size, int scale_denominator) {
    return static_cast<int>((int64_t(size) + scale_denominator - 1) / scale_denominator);
}
// Still WebP, lossy or lossless, with or without alpha. Animated WebP is a problem.
// `scale_denominator` 2, 4 or 8 reduces an image without alpha to scaled_side(expect_w)
// x scaled_side(expect_h) as it decodes (libwebp's rescaler, an area average); an image
// with alpha keeps its size.
[[nodiscard]] std::string decode_webp_rgba8(const uint8_t* data, size_t size, int expect_w,
                                            int expect_h, Rgba8Image& out,
                                            int scale_denominator = 1);

// ---------------------------------------------------------------------------------------
// Files read as stored (read_image): integer formats scaled to [0, 1], channels named as
// OpenImageIO names them ("Y", "Y A", "R G B", "R G B A"); `info` filled in full.

[[nodiscard]] std::string read_png_file(const uint8_t* data, size_t size, FloatImage& out,
                                        ImageFileInfo& info);
[[nodiscard]] std::string read_jpeg_file(const uint8_t* data, size_t size, FloatImage& out,
                                         ImageFileInfo& info);
[[nodiscard]] std::string read_webp_file(const uint8_t* data, size_t size, FloatImage& out,
                                         ImageFileInfo& info);
// Radiance RGBE (.hdr/.pic): 32-bit_rle_rgbe, flat or new-style RLE scanlines, standard
// orientation "-Y H +X W" only. Channels R, G, B, linear.
[[nodiscard]] std::string read_hdr_file(const uint8_t* data, size_t size, FloatImage& out,
                                        ImageFileInfo& info);
// OpenEXR, first part, every channel as 32-bit float, read from `path`.
[[nodiscard]] std::string read_exr_file(const std::string& path, FloatImage& out,
                                        ImageFileInfo& info);

// ---------------------------------------------------------------------------------------
// Writers (the caller makes them atomic: these write the path they are given)

// Encodes 8-bit RGBA as PNG bytes with `meta` as tEXt chunks before the image data.
// Deterministic: fixed zlib level and filters, no time chunk.
[[nodiscard]] std::string encode_png_rgba8(const uint8_t* rgba, int w, int h,
                                           const ImageMetadata& meta,
                                           std::vector<uint8_t>& out);
// Writes a 32-bit float, ZIP-compressed OpenEXR file with `image`'s channel names and
// `meta` as string attributes.
[[nodiscard]] std::string write_exr_file(const std::string& path, const FloatImage& image,
                                         const ImageMetadata& meta);

}  // namespace glint
