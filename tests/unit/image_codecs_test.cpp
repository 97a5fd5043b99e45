// glint's native image codecs (src/io/codecs.h) against known pixels: PNG files built
// byte by byte here (every colour type, low bit depths, palette + tRNS, 16-bit, Adam7),
// JPEG and WebP made with libjpeg-turbo's and libwebp's own encoders, Radiance HDR
// files written by hand (flat and RLE), OpenEXR round trips; OpenImageIO (linked into
// this test only) as an independent oracle on real assets; truncated and corrupt inputs
// of every format; the on-demand OpenImageIO module and its lookup.
#include <gtest/gtest.h>

#include <cstdio>
// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>
#include <webp/encode.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "gltf_fixture.h"
#include "glint/gltf_import.h"
#include "glint/image_io.h"
#include "io/codecs.h"
#include "io/image_header.h"
#include "io/oiio_loader.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

using testing::read_file;
using testing::write_file;

fs::path output_dir(const std::string& sub) { return testing::scratch_dir("image_codecs", sub); }

// Decodes `bytes` the way decode_images() does for one image: header check first.
std::string decode_rgba8(const std::vector<uint8_t>& bytes, Rgba8Image& out) {
    const EncodedHeader h = read_encoded_header(bytes.data(), bytes.size());
    if (!h.problem.empty()) return "header: " + h.problem;
    switch (h.format) {
        case EncodedFormat::Png:
            return decode_png_rgba8(bytes.data(), bytes.size(), h.width, h.height, out);
        case EncodedFormat::Jpeg:
            return decode_jpeg_rgba8(bytes.data(), bytes.size(), h.width, h.height, out);
        case EncodedFormat::WebP:
            return decode_webp_rgba8(bytes.data(), bytes.size(), h.width, h.height, out);
        default: return "unknown format";
    }
}

// OpenImageIO's decode of `bytes` (written to `file`) expanded to straight RGBA8 the
// way glint expands channels: the oracle for the native decoders.
std::vector<uint8_t> oiio_rgba8(const std::vector<uint8_t>& bytes, const fs::path& file) {
    write_file(file, bytes);
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto input = OIIO::ImageInput::open(file.string(), &config);
    if (!input) return {};
    const OIIO::ImageSpec spec = input->spec();
    const int nc = spec.nchannels;
    std::vector<uint8_t> raw(size_t(spec.width) * size_t(spec.height) * size_t(nc));
    if (!input->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, raw.data())) return {};
    std::vector<uint8_t> rgba;
    for (size_t i = 0; i < raw.size() / size_t(nc); ++i) {
        const uint8_t* p = raw.data() + i * size_t(nc);
        if (nc <= 2) {
            rgba.insert(rgba.end(), {p[0], p[0], p[0], nc == 2 ? p[1] : uint8_t(255)});
        } else {
            rgba.insert(rgba.end(), {p[0], p[1], p[2], nc >= 4 ? p[3] : uint8_t(255)});
        }
    }
    return rgba;
}

// --- PNG built by hand (PNG spec 2nd ed.) ---------------------------------------------

uint32_t crc32(const uint8_t* data, size_t n) {
    uint32_t crc = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        crc ^= data[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
}

void put32(std::vector<uint8_t>& out, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

void put_chunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& data) {
    put32(png, uint32_t(data.size()));
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    png.insert(png.end(), body.begin(), body.end());
    put32(png, crc32(body.data(), body.size()));
}

// zlib stream of stored deflate blocks with its Adler-32 trailer (RFC 1950/1951).
std::vector<uint8_t> zlib_stored(const std::vector<uint8_t>& raw) {
    std::vector<uint8_t> z = {0x78, 0x01};
    size_t pos = 0;
    do {
        const size_t len = std::min<size_t>(65535, raw.size() - pos);
        z.push_back(pos + len == raw.size() ? 1 : 0);
        z.insert(z.end(), {uint8_t(len), uint8_t(len >> 8), uint8_t(~len), uint8_t(~len >> 8)});
        z.insert(z.end(), raw.begin() + long(pos), raw.begin() + long(pos + len));
        pos += len;
    } while (pos < raw.size());
    uint32_t a = 1, b = 0;
    for (uint8_t v : raw) {
        a = (a + v) % 65521;
        b = (b + a) % 65521;
    }
    put32(z, (b << 16) | a);
    return z;
}

struct PngSpec {
    int w = 1, h = 1;
    int color_type = 0;  // 0 gray, 2 RGB, 3 palette, 4 gray+alpha, 6 RGBA
    int depth = 8;       // 1, 2, 4, 8, 16
    bool interlaced = false;
    std::vector<uint8_t> plte;  // RGB triples (colour type 3)
    std::vector<uint8_t> trns;  // tRNS chunk payload as stored
};

PngSpec png_spec(int w, int h, int color_type, int depth, bool interlaced = false) {
    PngSpec p;
    p.w = w;
    p.h = h;
    p.color_type = color_type;
    p.depth = depth;
    p.interlaced = interlaced;
    return p;
}

int png_channels(int color_type) {
    return color_type == 0 || color_type == 3 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
}

// One filtered (filter 0) scanline of the pixels x = x0, x0 + dx, ... of row y.
void append_scanline(std::vector<uint8_t>& raw, const PngSpec& p, const std::vector<int>& s,
                     int y, int x0, int dx) {
    const int nc = png_channels(p.color_type);
    raw.push_back(0);
    uint32_t acc = 0;
    int bits = 0;
    for (int x = x0; x < p.w; x += dx)
        for (int c = 0; c < nc; ++c) {
            const int v = s[size_t((y * p.w + x) * nc + c)];
            if (p.depth == 16) {
                raw.push_back(uint8_t(v >> 8));
                raw.push_back(uint8_t(v));
            } else if (p.depth == 8) {
                raw.push_back(uint8_t(v));
            } else {
                acc = (acc << p.depth) | uint32_t(v);
                bits += p.depth;
                if (bits == 8) {
                    raw.push_back(uint8_t(acc));
                    acc = 0;
                    bits = 0;
                }
            }
        }
    if (bits > 0) raw.push_back(uint8_t(acc << (8 - bits)));  // pad the last byte
}

// `samples`: w * h * channels values (palette indices for colour type 3), row-major.
std::vector<uint8_t> make_png(const PngSpec& p, const std::vector<int>& samples) {
    std::vector<uint8_t> raw;
    if (!p.interlaced) {
        for (int y = 0; y < p.h; ++y) append_scanline(raw, p, samples, y, 0, 1);
    } else {
        // Adam7 (PNG spec 8.2): pass origins and steps; empty passes contribute nothing.
        const int pass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
        for (const auto& q : pass) {
            if (q[0] >= p.w || q[1] >= p.h) continue;
            for (int y = q[1]; y < p.h; y += q[3]) append_scanline(raw, p, samples, y, q[0], q[2]);
        }
    }
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    std::vector<uint8_t> ihdr;
    put32(ihdr, uint32_t(p.w));
    put32(ihdr, uint32_t(p.h));
    ihdr.insert(ihdr.end(), {uint8_t(p.depth), uint8_t(p.color_type), 0, 0,
                             uint8_t(p.interlaced ? 1 : 0)});
    put_chunk(png, "IHDR", ihdr);
    if (!p.plte.empty()) put_chunk(png, "PLTE", p.plte);
    if (!p.trns.empty()) put_chunk(png, "tRNS", p.trns);
    put_chunk(png, "IDAT", zlib_stored(raw));
    put_chunk(png, "IEND", {});
    return png;
}

struct PngCase {
    const char* name;
    PngSpec spec;
    std::vector<int> samples;
    std::vector<uint8_t> rgba;  // expected, by hand
    int source_channels;
};

std::vector<PngCase> png_cases() {
    std::vector<PngCase> cases;
    // Gray 1/2/4-bit: samples scaled to 8 bits by bit replication (v * 255 / (2^d - 1)).
    cases.push_back({"gray1", png_spec(4, 1, 0, 1), {0, 1, 1, 0},
                     {0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255}, 1});
    cases.push_back({"gray2", png_spec(3, 1, 0, 2), {0, 1, 3},
                     {0, 0, 0, 255, 85, 85, 85, 255, 255, 255, 255, 255}, 1});
    cases.push_back({"gray4", png_spec(2, 1, 0, 4), {5, 15}, {85, 85, 85, 255, 255, 255, 255, 255}, 1});
    // Gray 8 with tRNS gray value 7: that gray becomes transparent.
    PngCase gray_trns{"gray8_trns", png_spec(2, 1, 0, 8), {7, 8}, {7, 7, 7, 0, 8, 8, 8, 255}, 2};
    gray_trns.spec.trns = {0, 7};
    cases.push_back(gray_trns);
    // Gray 16: 65535 -> 255, 257 -> 1, 32896 = 128 * 257 -> 128.
    cases.push_back({"gray16", png_spec(3, 1, 0, 16), {65535, 257, 32896},
                     {255, 255, 255, 255, 1, 1, 1, 255, 128, 128, 128, 255}, 1});
    cases.push_back({"gray_alpha16", png_spec(1, 1, 4, 16), {257 * 9, 257 * 200}, {9, 9, 9, 200}, 2});
    // RGB with tRNS colour (1, 2, 3) as 16-bit values.
    PngCase rgb_trns{"rgb8_trns", png_spec(2, 1, 2, 8), {1, 2, 3, 4, 5, 6}, {1, 2, 3, 0, 4, 5, 6, 255}, 4};
    rgb_trns.spec.trns = {0, 1, 0, 2, 0, 3};
    cases.push_back(rgb_trns);
    cases.push_back({"rgb16", png_spec(1, 1, 2, 16), {0, 65535, 257 * 77}, {0, 255, 77, 255}, 3});
    // Palette, 2-bit indices, tRNS for the first two entries only (the rest opaque).
    PngCase pal{"palette2_trns", png_spec(4, 1, 3, 2), {0, 1, 2, 3},
                {10, 20, 30, 0, 40, 50, 60, 128, 70, 80, 90, 255, 100, 110, 120, 255}, 4};
    pal.spec.plte = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
    pal.spec.trns = {0, 128};
    cases.push_back(pal);
    PngCase pal8{"palette8", png_spec(2, 1, 3, 8), {1, 0}, {4, 5, 6, 255, 1, 2, 3, 255}, 3};
    pal8.spec.plte = {1, 2, 3, 4, 5, 6};
    cases.push_back(pal8);
    // Adam7 on 11 x 9 RGBA (every pass non-empty and ragged at the edges).
    PngCase inter{"rgba8_adam7", png_spec(11, 9, 6, 8, true), {}, {}, 4};
    for (int i = 0; i < 11 * 9; ++i)
        for (int c = 0; c < 4; ++c) {
            const int v = (i * 7 + c * 61) % 256;
            inter.samples.push_back(v);
            inter.rgba.push_back(uint8_t(v));
        }
    cases.push_back(inter);
    // Adam7 on 5 x 3 1-bit gray (packed sub-image rows).
    PngCase inter1{"gray1_adam7", png_spec(5, 3, 0, 1, true), {}, {}, 1};
    for (int i = 0; i < 15; ++i) {
        const int v = (i * 5 / 3) % 2;
        inter1.samples.push_back(v);
        const uint8_t g = uint8_t(v * 255);
        inter1.rgba.insert(inter1.rgba.end(), {g, g, g, 255});
    }
    cases.push_back(inter1);
    return cases;
}

TEST(PngCodec, EveryColourTypeDecodesToKnownRgba) {
    const fs::path dir = output_dir("png_types");
    for (const PngCase& c : png_cases()) {
        const std::vector<uint8_t> bytes = make_png(c.spec, c.samples);
        Rgba8Image out;
        const std::string problem = decode_rgba8(bytes, out);
        ASSERT_EQ(problem, "") << c.name;
        EXPECT_EQ(out.width, c.spec.w) << c.name;
        EXPECT_EQ(out.height, c.spec.h) << c.name;
        EXPECT_EQ(out.source_channels, c.source_channels) << c.name;
        EXPECT_EQ(out.pixels, c.rgba) << c.name;
        // OpenImageIO agrees (independent decoder configuration).
        EXPECT_EQ(oiio_rgba8(bytes, dir / (std::string(c.name) + ".png")), c.rgba) << c.name;
    }
}

TEST(PngCodec, SixteenBitScalingIsRoundedExhaustively) {
    // Every 16-bit value once: 256 x 256 gray, v = y * 256 + x -> round(v * 255 / 65535).
    const PngSpec spec = png_spec(256, 256, 0, 16);
    std::vector<int> samples(65536);
    for (int v = 0; v < 65536; ++v) samples[size_t(v)] = v;
    Rgba8Image out;
    ASSERT_EQ(decode_rgba8(make_png(spec, samples), out), "");
    int mismatches = 0;
    for (int v = 0; v < 65536; ++v) {
        // Integer rounding of v * 255 / 65535; no value lies exactly halfway because
        // v * 255 / 65535 = v / 257 and 257 is odd.
        const int expected = (v * 255 + 32767) / 65535;
        if (out.pixels[size_t(v) * 4] != expected) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0);
}

TEST(PngCodec, ReadImageKeepsStoredChannelsAndDepth) {
    const fs::path dir = output_dir("png_read");
    const PngSpec spec = png_spec(2, 1, 4, 16);
    write_file(dir / "ga16.png", make_png(spec, {0, 65535, 65535, 257}));
    ImageFileInfo info;
    Result<FloatImage> image = read_image((dir / "ga16.png").string(), &info);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(info.format, "png");
    EXPECT_EQ(info.bits_per_sample, 16);
    EXPECT_TRUE(info.display_encoded);
    ASSERT_EQ(image->channels, (std::vector<std::string>{"Y", "A"}));
    EXPECT_EQ(image->at(0, 0, 0), 0.0f);
    EXPECT_EQ(image->at(0, 0, 1), 1.0f);
    EXPECT_EQ(image->at(1, 0, 0), 1.0f);
    EXPECT_FLOAT_EQ(image->at(1, 0, 1), 257.0f / 65535.0f);
}

TEST(PngCodec, WrittenFileIsReadByOpenImageIoWithItsText) {
    const fs::path dir = output_dir("png_write");
    std::vector<uint8_t> rgba(7 * 5 * 4);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 37 % 251);
    ImageMetadata meta;
    meta.set("glint:spp", "16");
    meta.set("Thumb::URI", "file:///a%20b.glb");
    const std::string path = (dir / "out.png").string();
    ASSERT_TRUE(write_png(path, rgba, 7, 5, meta).ok());
    auto input = OIIO::ImageInput::open(path);
    ASSERT_TRUE(input);
    EXPECT_EQ(input->spec().nchannels, 4);
    EXPECT_EQ(input->spec().get_string_attribute("glint:spp"), "16");
    EXPECT_EQ(input->spec().get_string_attribute("Thumb::URI"), "file:///a%20b.glb");
    EXPECT_EQ(oiio_rgba8(read_file(path), dir / "copy.png"), rgba);
    // Same input, same bytes (no time chunk, fixed zlib level).
    const std::string again = (dir / "again.png").string();
    ASSERT_TRUE(write_png(again, rgba, 7, 5, meta).ok());
    EXPECT_EQ(read_file(path), read_file(again));
}

// --- JPEG through libjpeg-turbo's encoder --------------------------------------------

// Encodes `samples` (w * h * components, row-major) at `quality` with 1x1 sampling for
// every component (no chroma subsampling), optionally progressive or as YCCK.
std::vector<uint8_t> encode_jpeg(int w, int h, int components, J_COLOR_SPACE in_space,
                                 const std::vector<uint8_t>& samples, int quality,
                                 bool progressive = false, bool ycck = false) {
    jpeg_compress_struct c;
    jpeg_error_mgr err;
    c.err = jpeg_std_error(&err);
    jpeg_create_compress(&c);
    unsigned char* mem = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&c, &mem, &size);
    c.image_width = JDIMENSION(w);
    c.image_height = JDIMENSION(h);
    c.input_components = components;
    c.in_color_space = in_space;
    jpeg_set_defaults(&c);
    if (ycck) jpeg_set_colorspace(&c, JCS_YCCK);
    jpeg_set_quality(&c, quality, TRUE);
    for (int i = 0; i < c.num_components; ++i) {
        c.comp_info[i].h_samp_factor = 1;
        c.comp_info[i].v_samp_factor = 1;
    }
    if (progressive) jpeg_simple_progression(&c);
    jpeg_start_compress(&c, TRUE);
    while (c.next_scanline < c.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(samples.data() +
                                            size_t(c.next_scanline) * size_t(w * components));
        jpeg_write_scanlines(&c, &row, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    std::vector<uint8_t> out(mem, mem + size);
    std::free(mem);
    return out;
}

// A 16 x 16 image of four flat 8 x 8 blocks (one colour per DCT block, so quality 100
// reproduces each block up to colour-conversion rounding).
std::vector<uint8_t> four_blocks(int components, const std::vector<std::vector<uint8_t>>& colours) {
    std::vector<uint8_t> s;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const auto& col = colours[size_t((y / 8) * 2 + x / 8)];
            for (int c = 0; c < components; ++c) s.push_back(col[size_t(c)]);
        }
    return s;
}

// Largest |decoded - expected| over the 4 blocks' RGB, alpha must be 255.
int max_block_error(const Rgba8Image& out, const std::vector<std::vector<int>>& expected) {
    int worst = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const auto& e = expected[size_t((y / 8) * 2 + x / 8)];
            const uint8_t* p = out.pixels.data() + size_t(y * 16 + x) * 4;
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(p[c]) - e[size_t(c)]));
            if (p[3] != 255) worst = 1000;
        }
    return worst;
}

TEST(JpegCodec, GrayRgbProgressiveAndCmykDecodeToKnownColours) {
    // Tolerance 3: quality 100 leaves quantisation steps of 1, so a flat block's error
    // is the YCbCr/YCCK integer round trip (about +-1 each way) plus the CMYK product's
    // rounding; a colour or channel mix-up would be off by tens.
    constexpr int kTolerance = 3;
    const std::vector<std::vector<uint8_t>> gray = {{0}, {90}, {180}, {255}};
    Rgba8Image out;
    ASSERT_EQ(decode_rgba8(encode_jpeg(16, 16, 1, JCS_GRAYSCALE, four_blocks(1, gray), 100), out), "");
    EXPECT_EQ(out.source_channels, 1);
    EXPECT_LE(max_block_error(out, {{0, 0, 0}, {90, 90, 90}, {180, 180, 180}, {255, 255, 255}}),
              kTolerance);

    const std::vector<std::vector<uint8_t>> rgb = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {200, 150, 50}};
    const std::vector<std::vector<int>> rgb_expected = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {200, 150, 50}};
    for (bool progressive : {false, true}) {
        Rgba8Image o;
        ASSERT_EQ(decode_rgba8(encode_jpeg(16, 16, 3, JCS_RGB, four_blocks(3, rgb), 100, progressive), o), "");
        EXPECT_EQ(o.source_channels, 3);
        EXPECT_LE(max_block_error(o, rgb_expected), kTolerance) << progressive;
    }

    // Adobe-inverted CMYK (255 = no ink): R = C' * K' / 255.
    const std::vector<std::vector<uint8_t>> cmyk = {
        {255, 255, 255, 255}, {255, 128, 0, 255}, {255, 255, 255, 100}, {200, 100, 50, 200}};
    const std::vector<std::vector<int>> cmyk_expected = {
        {255, 255, 255}, {255, 128, 0}, {100, 100, 100}, {157, 78, 39}};
    for (bool ycck : {false, true}) {
        Rgba8Image o;
        ASSERT_EQ(decode_rgba8(encode_jpeg(16, 16, 4, JCS_CMYK, four_blocks(4, cmyk), 100, false, ycck), o), "");
        EXPECT_EQ(o.source_channels, 3);
        EXPECT_LE(max_block_error(o, cmyk_expected), kTolerance) << ycck;
    }
}

TEST(JpegCodec, TruncatedAndCorruptStreamsAreProblems) {
    std::vector<uint8_t> noise(64 * 64 * 3);
    uint32_t state = 7;
    for (uint8_t& v : noise) {
        state = state * 1664525u + 1013904223u;  // Numerical Recipes LCG
        v = uint8_t(state >> 24);
    }
    const std::vector<uint8_t> jpeg = encode_jpeg(64, 64, 3, JCS_RGB, noise, 90);
    Rgba8Image ok;
    ASSERT_EQ(decode_rgba8(jpeg, ok), "");
    // Cut anywhere after the frame header (the header check passes), down to 2 bytes
    // short of the end (just the EOI marker missing): every cut is reported.
    int cuts = 0;
    for (size_t len = 200; len + 2 <= jpeg.size(); len += 97) {
        std::vector<uint8_t> cut(jpeg.begin(), jpeg.begin() + long(len));
        Rgba8Image out;
        const std::string problem = decode_rgba8(cut, out);
        EXPECT_NE(problem, "") << len;
        EXPECT_TRUE(out.pixels.empty());
        ++cuts;
    }
    EXPECT_GT(cuts, 10);
    // Garbage in the entropy-coded data: libjpeg warns (or fails); either is a problem.
    std::vector<uint8_t> corrupt = jpeg;
    for (size_t i = jpeg.size() / 2; i < jpeg.size() / 2 + 64; ++i) corrupt[i] = 0xFF;
    Rgba8Image out;
    EXPECT_NE(decode_rgba8(corrupt, out), "");
}

// --- WebP through libwebp's encoder ---------------------------------------------------

std::vector<uint8_t> webp_lossless(const std::vector<uint8_t>& rgba, int w, int h) {
    uint8_t* mem = nullptr;
    const size_t size = WebPEncodeLosslessRGBA(rgba.data(), w, h, w * 4, &mem);
    std::vector<uint8_t> out(mem, mem + size);
    WebPFree(mem);
    return out;
}

void put_le(std::vector<uint8_t>& out, uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

// An animated WebP (RFC 9649, 2.7.1: VP8X with the animation flag, ANIM, ANMF frames)
// whose frames are the VP8L chunk of a still image.
std::vector<uint8_t> animated_webp(const std::vector<uint8_t>& still, int w, int h) {
    const std::vector<uint8_t> vp8l(still.begin() + 12, still.end());
    std::vector<uint8_t> body = {'W', 'E', 'B', 'P', 'V', 'P', '8', 'X'};
    put_le(body, 10, 4);
    body.push_back(0x02 | 0x10);  // animation, alpha
    put_le(body, 0, 3);
    put_le(body, uint32_t(w - 1), 3);
    put_le(body, uint32_t(h - 1), 3);
    body.insert(body.end(), {'A', 'N', 'I', 'M'});
    put_le(body, 6, 4);
    put_le(body, 0, 4);  // background colour
    put_le(body, 0, 2);  // loop forever
    for (int frame = 0; frame < 2; ++frame) {
        body.insert(body.end(), {'A', 'N', 'M', 'F'});
        put_le(body, uint32_t(16 + vp8l.size()), 4);
        put_le(body, 0, 3);
        put_le(body, 0, 3);
        put_le(body, uint32_t(w - 1), 3);
        put_le(body, uint32_t(h - 1), 3);
        put_le(body, 100, 3);  // duration, ms
        body.push_back(0);
        body.insert(body.end(), vp8l.begin(), vp8l.end());
    }
    std::vector<uint8_t> out = {'R', 'I', 'F', 'F'};
    put_le(out, uint32_t(body.size()), 4);
    out.insert(out.end(), body.begin(), body.end());
    return out;
}

TEST(WebPCodec, LosslessIsExactLossyIsCloseAnimationIsAProblem) {
    const int w = 9, h = 7;
    std::vector<uint8_t> rgba(size_t(w * h * 4));
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t((i * 53) % 256);
    for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = uint8_t(i % 7 == 0 ? 0 : 255 - i);
    const std::vector<uint8_t> lossless = webp_lossless(rgba, w, h);
    Rgba8Image out;
    ASSERT_EQ(decode_rgba8(lossless, out), "");
    EXPECT_EQ(out.source_channels, 4);
    // Exact for every pixel with alpha > 0; libwebp's lossless encoder may alter the
    // colour of fully transparent pixels (its "exact" option is off by default).
    for (size_t i = 0; i < rgba.size(); i += 4) {
        EXPECT_EQ(out.pixels[i + 3], rgba[i + 3]) << i;
        if (rgba[i + 3] == 0) continue;
        for (size_t c = 0; c < 3; ++c) EXPECT_EQ(out.pixels[i + c], rgba[i + c]) << i;
    }

    // Opaque lossy at quality 100: flat colour survives within 4 levels (VP8 codes
    // 4:2:0 YUV, so even a flat colour goes through a limited-range conversion).
    constexpr int kLossyTolerance = 4;
    std::vector<uint8_t> flat(size_t(16 * 16 * 3));
    for (size_t i = 0; i < flat.size(); i += 3) {
        flat[i] = 200;
        flat[i + 1] = 100;
        flat[i + 2] = 50;
    }
    uint8_t* mem = nullptr;
    const size_t size = WebPEncodeRGB(flat.data(), 16, 16, 16 * 3, 100.0f, &mem);
    const std::vector<uint8_t> lossy(mem, mem + size);
    WebPFree(mem);
    Rgba8Image lo;
    ASSERT_EQ(decode_rgba8(lossy, lo), "");
    EXPECT_EQ(lo.source_channels, 3);
    for (size_t i = 0; i < 256; ++i) {
        EXPECT_NEAR(lo.pixels[i * 4], 200, kLossyTolerance);
        EXPECT_NEAR(lo.pixels[i * 4 + 1], 100, kLossyTolerance);
        EXPECT_NEAR(lo.pixels[i * 4 + 2], 50, kLossyTolerance);
        EXPECT_EQ(lo.pixels[i * 4 + 3], 255);
    }

    Rgba8Image anim;
    const std::string problem = decode_rgba8(animated_webp(lossless, w, h), anim);
    EXPECT_NE(problem.find("animated WebP"), std::string::npos) << problem;

    // Every truncation is a problem, never a crash.
    for (size_t len = 30; len < lossless.size(); len += 3) {
        std::vector<uint8_t> cut(lossless.begin(), lossless.begin() + long(len));
        Rgba8Image o;
        EXPECT_NE(decode_rgba8(cut, o), "") << len;
    }
}

// --- Real assets: native decoders against OpenImageIO, bit for bit --------------------

TEST(NativeDecoders, MatchOpenImageIoOnSampleAssets) {
    const fs::path assets(GLINT_SHARED_ASSETS);
    const fs::path helmet = assets / "DamagedHelmet" / "glTF-Binary" / "DamagedHelmet.glb";
    if (!fs::exists(helmet)) GTEST_SKIP() << "shared assets not available";
    const fs::path dir = output_dir("oracle");
    std::vector<std::vector<uint8_t>> encoded;
    Diagnostics diagnostics;
    Result<Scene> scene = import_gltf(helmet.string(), ImportOptions{}, diagnostics);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    for (const Image& image : scene->images) encoded.push_back(image.encoded);
    for (const char* file : {"BoxTextured/glTF/CesiumLogoFlat.png", "InterpolationTest/glTF/l.jpg",
                             "WaterBottle/glTF/WaterBottle_baseColor.png"})
        if (fs::exists(assets / file)) encoded.push_back(read_file(assets / file));
    ASSERT_GE(encoded.size(), 6u);
    for (size_t i = 0; i < encoded.size(); ++i) {
        Rgba8Image native;
        ASSERT_EQ(decode_rgba8(encoded[i], native), "") << i;
        const std::vector<uint8_t> oracle =
            oiio_rgba8(encoded[i], dir / ("image" + std::to_string(i)));
        ASSERT_EQ(oracle.size(), native.pixels.size()) << i;
        size_t differing = 0;
        for (size_t k = 0; k < oracle.size(); ++k) differing += oracle[k] != native.pixels[k];
        EXPECT_EQ(differing, 0u) << "image " << i;
    }
}

// --- Radiance HDR written by hand -----------------------------------------------------

std::vector<uint8_t> hdr_file(const std::string& header, const std::vector<uint8_t>& body) {
    std::vector<uint8_t> out(header.begin(), header.end());
    out.insert(out.end(), body.begin(), body.end());
    return out;
}

// rgbe.c's mapping, computed in double: m * 2^(e - 136), 0 for e == 0.
float rgbe_value(int m, int e) { return e == 0 ? 0.0f : float(std::ldexp(double(m), e - 136)); }

void expect_hdr_pixels(const FloatImage& image, const std::vector<uint8_t>& rgbe) {
    ASSERT_EQ(image.channels, (std::vector<std::string>{"R", "G", "B"}));
    ASSERT_EQ(image.data.size(), rgbe.size() / 4 * 3);
    for (size_t i = 0; i < rgbe.size() / 4; ++i)
        for (size_t c = 0; c < 3; ++c)
            EXPECT_EQ(image.data[i * 3 + c], rgbe_value(rgbe[i * 4 + c], rgbe[i * 4 + 3]))
                << "pixel " << i << " channel " << c;
}

TEST(HdrReader, FlatScanlinesGiveExactFloats) {
    const fs::path dir = output_dir("hdr_flat");
    // 3 x 2 (narrower than 8, so flat by definition): black, 1.0/0.5/0.25, tiny (e = 1),
    // huge (e = 255), a (1,1,1,e) pixel read as a value, a mid grey.
    const std::vector<uint8_t> rgbe = {0,   0,   0,  0,   128, 64, 32, 129, 255, 1, 17, 1,
                                       200, 100, 50, 255, 1,   1,  1,  130, 99,  99, 99, 128};
    write_file(dir / "flat.hdr",
                hdr_file("#?RADIANCE\n# made by hand\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n"
                         "-Y 2 +X 3\n", rgbe));
    ImageFileInfo info;
    Result<FloatImage> image = read_image((dir / "flat.hdr").string(), &info);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(info.format, "hdr");
    EXPECT_TRUE(info.float_data);
    EXPECT_EQ(image->width, 3);
    EXPECT_EQ(image->height, 2);
    EXPECT_EQ(image->at(1, 0, 0), 1.0f);
    EXPECT_EQ(image->at(1, 0, 1), 0.5f);
    EXPECT_EQ(image->at(1, 0, 2), 0.25f);
    expect_hdr_pixels(*image, rgbe);
}

TEST(HdrReader, RunLengthAndFlatScanlinesMix) {
    const fs::path dir = output_dir("hdr_rle");
    const int w = 10;
    // Row 0, new-style RLE: R one run of 10; G 10 literals; B run of 4 then 6 literals;
    // E one run of 10.
    std::vector<uint8_t> body = {2, 2, 0, 10, 128 + 10, 77, 10};
    for (int x = 0; x < w; ++x) body.push_back(uint8_t(x * 20));
    body.insert(body.end(), {128 + 4, 5, 6, 1, 2, 3, 4, 5, 6, 128 + 10, 130});
    // Row 1, flat although the width allows RLE.
    std::vector<uint8_t> expected;
    for (int x = 0; x < w; ++x) {
        const uint8_t b = x < 4 ? 5 : uint8_t(x - 3);
        expected.insert(expected.end(), {77, uint8_t(x * 20), b, 130});
    }
    for (int x = 0; x < w; ++x) {
        const std::vector<uint8_t> p = {uint8_t(x), uint8_t(255 - x), 3, uint8_t(120 + x)};
        body.insert(body.end(), p.begin(), p.end());
        expected.insert(expected.end(), p.begin(), p.end());
    }
    write_file(dir / "rle.hdr", hdr_file("#?RGBE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 10\n", body));
    Result<FloatImage> image = read_image((dir / "rle.hdr").string());
    ASSERT_TRUE(image.ok()) << image.error().message;
    expect_hdr_pixels(*image, expected);

    // Broken variants: each a problem naming the cause, never a crash.
    struct Bad {
        std::string header;
        std::vector<uint8_t> body;
        const char* expect;
    };
    std::vector<uint8_t> overflow = {2, 2, 0, 10, 128 + 11, 1};
    std::vector<uint8_t> truncated(body.begin(), body.begin() + 30);
    const std::vector<Bad> bad = {
        {"#?RADIANCE\n\n+Y 2 +X 10\n", body, "orientation"},
        {"#?RADIANCE\n\n-Y 2 -X 10\n", body, "orientation"},
        {"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 2 +X 10\n", body, "xyze"},
        {"#?RADIANCE\n\n-Y 2 +X 10\n", overflow, "overflows"},
        {"#?RADIANCE\n\n-Y 2 +X 10\n", truncated, "ends early"},
        {"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n", {}, "header does not end"},
        {"#?RADIANCE\n\n-Y 70000 +X 70000\n", body, "2^30"},
    };
    for (size_t i = 0; i < bad.size(); ++i) {
        const fs::path file = dir / ("bad" + std::to_string(i) + ".hdr");
        write_file(file, hdr_file(bad[i].header, bad[i].body));
        Result<FloatImage> r = read_image(file.string());
        ASSERT_FALSE(r.ok()) << i;
        EXPECT_NE(r.error().message.find(bad[i].expect), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(file.filename().string()), std::string::npos);
    }
}

TEST(HdrReader, SharedEnvironmentMatchesOpenImageIo) {
    const fs::path env = fs::path(GLINT_SHARED_ASSETS) / "environments" / "studio_small_03_1k.hdr";
    if (!fs::exists(env)) GTEST_SKIP() << "shared assets not available";
    Result<FloatImage> native = read_image(env.string());
    ASSERT_TRUE(native.ok()) << native.error().message;
    auto input = OIIO::ImageInput::open(env.string());
    ASSERT_TRUE(input);
    ASSERT_EQ(input->spec().nchannels, 3);
    std::vector<float> oracle(size_t(input->spec().image_pixels()) * 3);
    ASSERT_TRUE(input->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, oracle.data()));
    ASSERT_EQ(native->data.size(), oracle.size());
    size_t differing = 0;
    for (size_t i = 0; i < oracle.size(); ++i) differing += native->data[i] != oracle[i];
    EXPECT_EQ(differing, 0u);
}

// --- OpenEXR --------------------------------------------------------------------------

TEST(ExrCodec, NativeWriteReadsInOpenImageIoAndBack) {
    const fs::path dir = output_dir("exr");
    FloatImage image(4, 3, {"R", "G", "B", "A", "albedo.R", "depth.Z", "normal.X"});
    for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = float(i) * 0.37f - 2.0f;
    ImageMetadata meta;
    meta.set("glint:camera", "auto azimuth 35");
    meta.set("glint:seed", "9");
    const std::string path = (dir / "film.exr").string();
    ASSERT_TRUE(write_exr(path, image, meta).ok());
    // Oracle: OpenImageIO sees the same channels, values and attributes.
    auto input = OIIO::ImageInput::open(path);
    ASSERT_TRUE(input);
    const OIIO::ImageSpec spec = input->spec();
    EXPECT_EQ(spec.get_string_attribute("glint:camera"), "auto azimuth 35");
    EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
    std::vector<float> oracle(size_t(spec.image_pixels()) * size_t(spec.nchannels));
    ASSERT_TRUE(input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, oracle.data()));
    for (int c = 0; c < spec.nchannels; ++c) {
        const int mine = image.find_channel(spec.channel_name(c));
        ASSERT_GE(mine, 0) << spec.channel_name(c);
        for (int p = 0; p < 12; ++p)
            EXPECT_EQ(oracle[size_t(p * spec.nchannels + c)], image.data[size_t(p) * 7 + size_t(mine)]);
    }
    // Native read: R, G, B, A first, every channel by name, metadata back.
    ImageFileInfo info;
    Result<FloatImage> back = read_image(path, &info);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(std::vector<std::string>(back->channels.begin(), back->channels.begin() + 4),
              (std::vector<std::string>{"R", "G", "B", "A"}));
    for (size_t c = 0; c < image.channels.size(); ++c) {
        const int bc = back->find_channel(image.channels[c]);
        ASSERT_GE(bc, 0);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) EXPECT_EQ(back->at(x, y, bc), image.at(x, y, int(c)));
    }
    EXPECT_EQ(*info.metadata.find("glint:seed"), "9");
    EXPECT_EQ(info.subimages, 1);
    // Duplicate channel names are refused, nothing is left behind.
    FloatImage dup(1, 1, {"R", "R"});
    EXPECT_FALSE(write_exr((dir / "dup.exr").string(), dup, {}).ok());
    EXPECT_FALSE(fs::exists(dir / "dup.exr"));
}

TEST(ExrCodec, ReadsHalfDataWindowFileWrittenByOpenImageIo) {
    const fs::path dir = output_dir("exr_half");
    const std::string path = (dir / "half.exr").string();
    OIIO::ImageSpec spec(3, 2, 2, OIIO::TypeDesc::HALF);
    spec.channelnames = {"Y", "A"};
    spec.x = 5;  // data window origin away from 0
    spec.y = -2;
    spec.attribute("owner", "someone");
    const std::vector<float> values = {0.5f, 1.0f, 2.0f, 0.25f, -1.0f, 0.0f,
                                       8.0f, 0.125f, 3.0f, 1.0f, 0.75f, 0.5f};
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out && out->open(path, spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, values.data()));
    ASSERT_TRUE(out->close());
    ImageFileInfo info;
    Result<FloatImage> image = read_image(path, &info);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(image->width, 3);
    EXPECT_EQ(image->height, 2);
    EXPECT_EQ(info.bits_per_sample, 16);
    const int y = image->find_channel("Y"), a = image->find_channel("A");
    ASSERT_GE(y, 0);
    ASSERT_GE(a, 0);
    for (int p = 0; p < 6; ++p) {  // all values are exact in half
        EXPECT_EQ(image->data[size_t(p) * 2 + size_t(y)], values[size_t(p) * 2]);
        EXPECT_EQ(image->data[size_t(p) * 2 + size_t(a)], values[size_t(p) * 2 + 1]);
    }
}

// --- Truncated and corrupt files through read_image ----------------------------------

TEST(ReadImage, TruncatedFilesOfEveryFormatAreErrors) {
    const fs::path dir = output_dir("truncated");
    std::vector<uint8_t> rgba(32 * 32 * 4);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 13 % 256);
    ASSERT_TRUE(write_png((dir / "full.png").string(), rgba, 32, 32, {}).ok());
    FloatImage film(32, 32, {"R", "G", "B"});
    for (size_t i = 0; i < film.data.size(); ++i) film.data[i] = float(i % 97);
    ASSERT_TRUE(write_exr((dir / "full.exr").string(), film, {}).ok());
    std::vector<uint8_t> rgb(32 * 32 * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 7 % 256);
    write_file(dir / "full.jpg", encode_jpeg(32, 32, 3, JCS_RGB, rgb, 90));
    write_file(dir / "full.webp", webp_lossless(rgba, 32, 32));
    std::vector<uint8_t> hdr_body;
    for (int i = 0; i < 32 * 32; ++i) hdr_body.insert(hdr_body.end(), {9, 8, 7, 128});
    write_file(dir / "full.hdr", hdr_file("#?RADIANCE\n\n-Y 32 +X 32\n", hdr_body));
    for (const char* name : {"full.png", "full.exr", "full.jpg", "full.webp", "full.hdr"}) {
        const std::vector<uint8_t> bytes = read_file(dir / name);
        ASSERT_TRUE(read_image((dir / name).string()).ok()) << name;
        for (double fraction : {0.1, 0.5, 0.9}) {
            const fs::path cut = dir / ("cut_" + std::to_string(int(fraction * 10)) + "_" + name);
            write_file(cut, std::vector<uint8_t>(bytes.begin(),
                                                  bytes.begin() + long(double(bytes.size()) * fraction)));
            Result<FloatImage> r = read_image(cut.string());
            EXPECT_FALSE(r.ok()) << cut.filename();
            if (!r.ok()) {
                EXPECT_NE(r.error().message.find(cut.filename().string()), std::string::npos);
            }
        }
        // Byte garbage over the middle: an error or a same-size image, never a crash.
        std::vector<uint8_t> garbage = bytes;
        for (size_t i = bytes.size() / 3; i < bytes.size() * 2 / 3; ++i) garbage[i] ^= 0xA5;
        write_file(dir / ("garbage_" + std::string(name)), garbage);
        Result<FloatImage> g = read_image((dir / ("garbage_" + std::string(name))).string());
        if (g.ok()) {
            EXPECT_EQ(g->width, 32) << name;
        }
    }
}

TEST(DecodeImages, TruncationAtEveryLengthNeverCrashes) {
    // Each texture format cut at every length: the header check or the decoder reports
    // it, the image is marked failed and nothing is decoded.
    std::vector<uint8_t> rgba(24 * 24 * 4, 0);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 29 % 256);
    std::vector<uint8_t> rgb(24 * 24 * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 3 % 256);
    std::vector<uint8_t> png;
    ASSERT_EQ(encode_png_rgba8(rgba.data(), 24, 24, {}, png), "");
    // An RGB PNG and an RGB WebP too: without alpha they are the ones reduced as they
    // decode.
    uint8_t* webp_mem = nullptr;
    const size_t webp_size = WebPEncodeRGB(rgb.data(), 24, 24, 24 * 3, 80.0f, &webp_mem);
    const std::vector<uint8_t> webp_rgb(webp_mem, webp_mem + webp_size);
    WebPFree(webp_mem);
    ASSERT_FALSE(webp_rgb.empty());
    const std::vector<std::vector<uint8_t>> inputs = {
        png, make_png(png_spec(24, 24, 2, 8), std::vector<int>(rgb.begin(), rgb.end())),
        encode_jpeg(24, 24, 3, JCS_RGB, rgb, 80), webp_lossless(rgba, 24, 24), webp_rgb};
    // At full size and at the smallest scale (min_texture_side 1: JPEGs at 1/8, the
    // RGB PNG averaged in 8 x 8 blocks, the RGB WebP rescaled to 3 x 3).
    for (const uint32_t min_side : {0u, 1u}) {
        for (const auto& full : inputs) {
            Scene scene;
            // Up to 2 bytes short of the end: a RIFF pad byte is not needed to decode.
            for (size_t len = 0; len + 2 <= full.size(); len += 5) {
                Image image;
                image.name = std::to_string(len);
                image.encoded.assign(full.begin(), full.begin() + long(len));
                scene.images.push_back(std::move(image));
            }
            Diagnostics diagnostics;
            ImageDecodeOptions options;
            options.min_texture_side = min_side;
            decode_images(scene, options, diagnostics);
            for (const Image& image : scene.images) {
                if (image.name == "0") continue;  // no bytes: left alone by contract
                EXPECT_TRUE(image.decode_failed) << image.name;
                EXPECT_FALSE(image.decoded()) << image.name;
            }
        }
    }
}

// The largest difference of an RGB channel from its quadrant's colour in an image of
// four blocks (colours in four_blocks' order), at whatever size it was decoded.
int max_quadrant_error(const Image& image, const std::vector<std::vector<uint8_t>>& colours) {
    int worst = 0;
    const int half = image.width / 2;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const auto& c = colours[size_t((y / half) * 2 + x / half)];
            const uint8_t* p = image.pixels.data() + size_t(y * image.width + x) * 4;
            for (int k = 0; k < 3; ++k)
                worst = std::max(worst, std::abs(int(p[k]) - int(c[size_t(k)])));
        }
    return worst;
}

// ImageDecodeOptions::min_texture_side: a JPEG is decoded at the smallest of 1/2, 1/4
// and 1/8 that keeps its larger side at least that long, in libjpeg's DCT domain (each
// output pixel about the mean of its block); a PNG with alpha stays at full size, and
// the budget counts declared sizes.
TEST(DecodeImages, MinTextureSideDecodesJpegsSmaller) {
    EXPECT_EQ(texture_scale_denominator(2048, 2048, 0), 1);
    EXPECT_EQ(texture_scale_denominator(2048, 2048, 1024), 2);
    EXPECT_EQ(texture_scale_denominator(2048, 1024, 512), 4);
    EXPECT_EQ(texture_scale_denominator(2048, 2048, 256), 8);
    EXPECT_EQ(texture_scale_denominator(2048, 2048, 1), 8);  // 1/8 at most
    EXPECT_EQ(texture_scale_denominator(2049, 64, 1025), 2);  // 1025 = ceil(2049 / 2)
    EXPECT_EQ(texture_scale_denominator(2048, 2048, 1025), 1);
    EXPECT_EQ(texture_scale_denominator(16, 16, 9), 1);

    // Four flat 8 x 8 blocks at quality 100 (see four_blocks), and the same as PNG.
    const std::vector<std::vector<uint8_t>> colours = {
        {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {200, 150, 50}};
    const std::vector<uint8_t> jpeg = encode_jpeg(16, 16, 3, JCS_RGB, four_blocks(3, colours), 100);
    const std::vector<uint8_t> rgb = four_blocks(3, colours);
    std::vector<uint8_t> rgba;
    for (size_t i = 0; i < rgb.size(); i += 3) rgba.insert(rgba.end(), {rgb[i], rgb[i + 1], rgb[i + 2], 255});
    std::vector<uint8_t> png;
    ASSERT_EQ(encode_png_rgba8(rgba.data(), 16, 16, {}, png), "");
    auto decode = [&](uint32_t min_side, uint64_t budget) {
        Scene scene;
        for (const std::vector<uint8_t>* bytes : {&jpeg, static_cast<const std::vector<uint8_t>*>(&png)}) {
            Image image;
            image.encoded = *bytes;
            scene.images.push_back(std::move(image));
        }
        ImageDecodeOptions options;
        options.min_texture_side = min_side;
        options.max_total_texture_pixels = budget;
        Diagnostics diagnostics;
        decode_images(scene, options, diagnostics);
        return scene;
    };
    // Each quadrant of the output holds its block's colour (tolerance 3, as in
    // GrayRgbProgressiveAndCmykDecodeToKnownColours).
    for (const auto& [min_side, side] : std::vector<std::pair<uint32_t, int>>{
             {0, 16}, {9, 16}, {8, 8}, {4, 4}, {2, 2}, {1, 2}}) {
        const Scene scene = decode(min_side, 1u << 20);
        ASSERT_TRUE(scene.images[0].decoded()) << min_side;
        EXPECT_EQ(scene.images[0].width, side) << min_side;
        EXPECT_EQ(scene.images[0].height, side) << min_side;
        EXPECT_LE(max_quadrant_error(scene.images[0], colours), 3) << min_side;
        EXPECT_EQ(scene.images[1].width, 16) << min_side;  // RGBA PNG: full size
        EXPECT_EQ(scene.images[1].pixels, rgba) << min_side;
    }
    // The budget counts declared sizes (a progressive JPEG's coefficients take full-size
    // memory at any scale): at 1/2 as at full size, the JPEG's 256 pixels fit in 320 and
    // the PNG's 256 after them do not.
    for (const uint32_t min_side : {0u, 8u}) {
        const Scene scene = decode(min_side, 320);
        EXPECT_TRUE(scene.images[0].decoded()) << min_side;
        EXPECT_TRUE(scene.images[1].decode_failed) << min_side;
    }
    // A frame that disagrees with the declared size is a problem at every scale, also
    // where the scaled sizes agree (37 and 38 are both 5 at 1/8).
    std::vector<uint8_t> odd(37 * 41 * 3, 128);
    const std::vector<uint8_t> odd_jpeg = encode_jpeg(37, 41, 3, JCS_RGB, odd, 90);
    for (const int scale : {1, 2, 4, 8}) {
        Rgba8Image out;
        EXPECT_EQ(decode_jpeg_rgba8(odd_jpeg.data(), odd_jpeg.size(), 37, 41, out, scale), "")
            << scale;
        EXPECT_EQ(out.width, scaled_side(37, scale));
        for (const auto& [w, h] : {std::pair{38, 41}, std::pair{36, 41}, std::pair{37, 40}}) {
            Rgba8Image bad;
            EXPECT_NE(decode_jpeg_rgba8(odd_jpeg.data(), odd_jpeg.size(), w, h, bad, scale), "")
                << scale << " " << w << "x" << h;
        }
    }
}

// A PNG without alpha is box-averaged as its rows are decoded (interlaced too, after
// the whole image): each output pixel the rounded mean of its block, the blocks at the
// right and bottom edges narrower. One with alpha keeps its size.
TEST(DecodeImages, MinTextureSideAveragesOpaquePngs) {
    constexpr int kW = 5, kH = 3;
    std::vector<int> rgb;
    for (int i = 0; i < kW * kH * 3; ++i) rgb.push_back((i * 53 + 7) % 256);
    // 5 x 3 at min side 3: 1/2 (ceil(5 / 2) = 3), not 1/4 (2 < 3): 3 x 2 pixels.
    std::vector<uint8_t> expected;
    for (int oy = 0; oy < 2; ++oy)
        for (int ox = 0; ox < 3; ++ox) {
            for (int c = 0; c < 3; ++c) {
                int sum = 0, n = 0;
                for (int y = 2 * oy; y < std::min(kH, 2 * oy + 2); ++y)
                    for (int x = 2 * ox; x < std::min(kW, 2 * ox + 2); ++x, ++n)
                        sum += rgb[size_t((y * kW + x) * 3 + c)];
                expected.push_back(uint8_t((sum + n / 2) / n));
            }
            expected.push_back(255);
        }
    PngSpec with_trns = png_spec(kW, kH, 2, 8);
    with_trns.trns = {0, 1, 0, 2, 0, 3};  // the RGB colour (1, 2, 3) is transparent
    for (const PngSpec& spec : {png_spec(kW, kH, 2, 8), png_spec(kW, kH, 2, 8, true), with_trns}) {
        Scene scene;
        Image image;
        image.encoded = make_png(spec, rgb);
        scene.images.push_back(std::move(image));
        ImageDecodeOptions options;
        options.min_texture_side = 3;
        Diagnostics diagnostics;
        decode_images(scene, options, diagnostics);
        const Image& out = scene.images[0];
        ASSERT_TRUE(out.decoded()) << diagnostics.warnings.front();
        if (!spec.trns.empty()) {
            EXPECT_EQ(out.width, kW);
            EXPECT_EQ(out.height, kH);
            EXPECT_EQ(out.source_channels, 4);
            continue;
        }
        EXPECT_EQ(out.width, 3) << spec.interlaced;
        EXPECT_EQ(out.height, 2) << spec.interlaced;
        EXPECT_EQ(out.pixels, expected) << spec.interlaced;
    }
}

// The same averaging over blocks that span libpng's 16-row chunks, at 1/4 and 1/8,
// for gray, palette and 16-bit RGB images of 37 x 41, against the test's own box
// average of the full-size decode.
TEST(DecodeImages, MinTextureSideAveragesAcrossRowChunks) {
    constexpr int kW = 37, kH = 41;
    auto box = [](const Image& full, int f) {
        std::vector<uint8_t> out;
        for (int oy = 0; oy < (full.height + f - 1) / f; ++oy)
            for (int ox = 0; ox < (full.width + f - 1) / f; ++ox)
                for (int c = 0; c < 4; ++c) {
                    int sum = 0, n = 0;
                    for (int y = oy * f; y < std::min(full.height, oy * f + f); ++y)
                        for (int x = ox * f; x < std::min(full.width, ox * f + f); ++x, ++n)
                            sum += full.pixels[size_t((y * full.width + x) * 4 + c)];
                    out.push_back(uint8_t((sum + n / 2) / n));
                }
        return out;
    };
    std::vector<int> gray, index, rgb16;
    for (int i = 0; i < kW * kH; ++i) {
        gray.push_back((i * 37 + i / kW * 11) % 256);
        index.push_back(i % 4);
    }
    for (int i = 0; i < kW * kH * 3; ++i) rgb16.push_back(257 * ((i * 29 + 3) % 256));
    PngSpec palette = png_spec(kW, kH, 3, 8);
    palette.plte = {10, 20, 30, 200, 100, 50, 0, 255, 0, 90, 90, 250};
    const std::vector<std::pair<PngSpec, std::vector<int>>> cases = {
        {png_spec(kW, kH, 0, 8), gray}, {palette, index}, {png_spec(kW, kH, 2, 16), rgb16}};
    // min side 10: 1/4 (ceil(41 / 4) = 11, ceil(41 / 8) = 6); min side 5: 1/8.
    for (const auto& [min_side, factor] : {std::pair{10u, 4}, std::pair{5u, 8}}) {
        for (const auto& [spec, samples] : cases) {
            Scene scene;
            for (int k = 0; k < 2; ++k) {
                Image image;
                image.encoded = make_png(spec, samples);
                scene.images.push_back(std::move(image));
            }
            // Image 0 at full size (the reference), image 1 reduced: decoded separately.
            Diagnostics diagnostics;
            Scene reduced;
            reduced.images.push_back(std::move(scene.images[1]));
            scene.images.pop_back();
            decode_images(scene, ImageDecodeOptions{}, diagnostics);
            ImageDecodeOptions options;
            options.min_texture_side = min_side;
            decode_images(reduced, options, diagnostics);
            ASSERT_TRUE(diagnostics.empty()) << diagnostics.warnings.front();
            const Image& out = reduced.images[0];
            EXPECT_EQ(out.width, (kW + factor - 1) / factor) << spec.color_type;
            EXPECT_EQ(out.height, (kH + factor - 1) / factor) << spec.color_type;
            EXPECT_EQ(out.pixels, box(scene.images[0], factor))
                << "colour type " << spec.color_type << ", depth " << spec.depth << ", 1/"
                << factor;
        }
    }
}

// A WebP without alpha is reduced by libwebp's rescaler as it decodes, to the scaled
// sides that JPEG and PNG get; one with alpha keeps its size and its exact pixels.
TEST(DecodeImages, MinTextureSideReducesOpaqueWebPs) {
    // Four flat 8 x 8 blocks, lossless without alpha: each output pixel averages texels
    // of one block only, so each quadrant keeps its block's colour.
    const std::vector<std::vector<uint8_t>> colours = {
        {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {200, 150, 50}};
    const std::vector<uint8_t> rgb = four_blocks(3, colours);
    uint8_t* mem = nullptr;
    size_t size = WebPEncodeLosslessRGB(rgb.data(), 16, 16, 16 * 3, &mem);
    ASSERT_GT(size, 0u);
    const std::vector<uint8_t> opaque(mem, mem + size);
    WebPFree(mem);
    // Lossy, 37 x 41: the reduced sides round up as scaled_side() says.
    const std::vector<uint8_t> odd_rgb(37 * 41 * 3, 90);
    mem = nullptr;
    size = WebPEncodeRGB(odd_rgb.data(), 37, 41, 37 * 3, 90.0f, &mem);
    ASSERT_GT(size, 0u);
    const std::vector<uint8_t> odd(mem, mem + size);
    WebPFree(mem);
    // With alpha (a cut-out corner): full size whatever the scale.
    std::vector<uint8_t> rgba;
    for (size_t i = 0; i < rgb.size(); i += 3)
        rgba.insert(rgba.end(), {rgb[i], rgb[i + 1], rgb[i + 2], uint8_t(i < 48 ? 0 : 255)});
    const std::vector<uint8_t> with_alpha = webp_lossless(rgba, 16, 16);
    auto decode = [](const std::vector<uint8_t>& bytes, uint32_t min_side) {
        Scene scene;
        Image image;
        image.encoded = bytes;
        scene.images.push_back(std::move(image));
        ImageDecodeOptions options;
        options.min_texture_side = min_side;
        Diagnostics diagnostics;
        decode_images(scene, options, diagnostics);
        EXPECT_TRUE(diagnostics.empty()) << diagnostics.warnings.front();
        return std::move(scene.images[0]);
    };
    const Image full_alpha = decode(with_alpha, 0);
    ASSERT_TRUE(full_alpha.decoded());
    for (const auto& [min_side, side] : std::vector<std::pair<uint32_t, int>>{
             {0, 16}, {9, 16}, {8, 8}, {4, 4}, {2, 2}, {1, 2}}) {
        const Image out = decode(opaque, min_side);
        ASSERT_TRUE(out.decoded()) << min_side;
        EXPECT_EQ(out.width, side) << min_side;
        EXPECT_EQ(out.height, side) << min_side;
        EXPECT_EQ(out.source_channels, 3) << min_side;
        EXPECT_LE(max_quadrant_error(out, colours), 1) << min_side;
        bool opaque_alpha = true;
        for (size_t i = 3; i < out.pixels.size(); i += 4) opaque_alpha &= out.pixels[i] == 255;
        EXPECT_TRUE(opaque_alpha) << min_side;
        const Image alpha = decode(with_alpha, min_side);
        EXPECT_EQ(alpha.width, 16) << min_side;
        EXPECT_EQ(alpha.height, 16) << min_side;
        EXPECT_EQ(alpha.pixels, full_alpha.pixels) << min_side;
    }
    for (const int scale : {1, 2, 4, 8}) {
        Rgba8Image out;
        EXPECT_EQ(decode_webp_rgba8(odd.data(), odd.size(), 37, 41, out, scale), "") << scale;
        EXPECT_EQ(out.width, scaled_side(37, scale)) << scale;
        EXPECT_EQ(out.height, scaled_side(41, scale)) << scale;
        EXPECT_EQ(out.pixels.size(), size_t(out.width) * size_t(out.height) * 4) << scale;
        // The declared size is still checked against the bitstream's at every scale.
        Rgba8Image bad;
        EXPECT_NE(decode_webp_rgba8(odd.data(), odd.size(), 38, 41, bad, scale), "") << scale;
    }
    Rgba8Image out;
    EXPECT_NE(decode_webp_rgba8(odd.data(), odd.size(), 37, 41, out, 3), "");
}

// --- The OpenImageIO module -----------------------------------------------------------

TEST(OiioModule, FormatsWithoutNativeCodecGoThroughIt) {
    // PPM (P6) written by hand: 2 x 1, max 255.
    const fs::path dir = output_dir("module");
    std::string ppm = "P6\n2 1\n255\n";
    ppm += std::string("\x0a\x14\x1e\xff\x80\x00", 6);
    write_file(dir / "two.ppm", std::vector<uint8_t>(ppm.begin(), ppm.end()));
    ImageFileInfo info;
    Result<FloatImage> image = read_image((dir / "two.ppm").string(), &info);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(info.format, "pnm");
    ASSERT_EQ(image->channel_count(), 3);
    EXPECT_EQ(std::lround(image->at(0, 0, 0) * 255.0f), 10);
    EXPECT_EQ(std::lround(image->at(0, 0, 2) * 255.0f), 30);
    EXPECT_EQ(std::lround(image->at(1, 0, 1) * 255.0f), 128);
    // An unknown format is an error from the module, naming the file.
    write_file(dir / "junk.bin", std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9});
    Result<FloatImage> junk = read_image((dir / "junk.bin").string());
    ASSERT_FALSE(junk.ok());
    EXPECT_NE(junk.error().message.find("junk.bin"), std::string::npos);
}

TEST(OiioModule, LookupOrderAndMissingModuleMessage) {
    const std::vector<std::string> defaults = oiio_module_candidates();
    ASSERT_GE(defaults.size(), 2u);
    setenv("GLINT_OIIO_MODULE", "/nonexistent/custom_module.so", 1);
    const std::vector<std::string> with_env = oiio_module_candidates();
    unsetenv("GLINT_OIIO_MODULE");
    ASSERT_EQ(with_env.size(), defaults.size() + 1);
    EXPECT_EQ(with_env[0], "/nonexistent/custom_module.so");
    // Second: beside the running executable.
    const std::string exe = fs::read_symlink("/proc/self/exe").parent_path().string();
    EXPECT_EQ(defaults[0].rfind(exe + "/", 0), 0u) << defaults[0];

    // A missing file and a file that is not a loadable module: nullptr and a message
    // that names the module and every place with its reason.
    const fs::path dir = output_dir("module_missing");
    std::string failure;
    const GlintOiioApi* none = load_oiio_module_from(
        {(dir / "absent.so").string(), std::string(GLINT_EXE)}, failure);
    EXPECT_EQ(none, nullptr);
    EXPECT_NE(failure.find("libglint_oiio"), std::string::npos) << failure;
    EXPECT_NE(failure.find("absent.so (absent)"), std::string::npos) << failure;
    EXPECT_NE(failure.find(GLINT_EXE), std::string::npos) << failure;
    EXPECT_NE(failure.find("GLINT_OIIO_MODULE"), std::string::npos) << failure;

    // The default places find the built module, of our ABI.
    const GlintOiioApi* api = load_oiio_module_from(defaults, failure);
    ASSERT_NE(api, nullptr) << failure;
    EXPECT_EQ(api->abi_version, GLINT_OIIO_ABI_VERSION);
    EXPECT_EQ(std::string(api->library).rfind("OpenImageIO ", 0), 0u);
}

}  // namespace
}  // namespace glint
