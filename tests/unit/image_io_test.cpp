// Image I/O: EXR channel and metadata round trip, PNG RGBA with text chunks, atomic
// writes, animated GIF (through the OpenImageIO module), and texture decoding from
// memory: PNG (written here byte by byte with stored deflate blocks, so expected pixels
// are known exactly), JPEG and PNG sample assets, corrupt, truncated, unsupported and
// oversize images turning into warnings. The native codecs are also checked against
// OpenImageIO, linked into this test only, as an independent oracle.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <chrono>
#include <vector>

#include "gltf_fixture.h"
#include "glint/film.h"
#include "glint/image_io.h"
#include "io/image_header.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

using testing::read_file;

fs::path output_dir(const std::string& sub) { return testing::scratch_dir("image_io", sub); }

// Files in `dir` whose name contains ".tmp" (the writers' temporary files).
int temporary_files(const fs::path& dir) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename().string().find(".tmp") != std::string::npos) ++count;
    return count;
}

// --- A minimal PNG writer (PNG spec 2nd ed.): CRC-32 over chunk type + data, zlib
// stream with stored (uncompressed) deflate blocks and an Adler-32 trailer. ---

uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0xffffffffu) {
    for (size_t i = 0; i < n; ++i) {
        crc ^= data[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc;
}

void put32(std::vector<uint8_t>& out, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

void put_chunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& data) {
    put32(png, uint32_t(data.size()));
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    png.insert(png.end(), body.begin(), body.end());
    put32(png, crc32(body.data(), body.size()) ^ 0xffffffffu);
}

// color_type: 0 gray, 2 RGB, 4 gray+alpha, 6 RGBA; bit_depth 8 or 16. `samples` holds
// width * height * channels values (0..255 or 0..65535), row-major.
std::vector<uint8_t> make_png(int w, int h, int color_type, int bit_depth,
                              const std::vector<int>& samples) {
    const int channels = color_type == 0 ? 1 : color_type == 2 ? 3 : color_type == 4 ? 2 : 4;
    std::vector<uint8_t> raw;  // filter byte 0 + scanline per row
    for (int y = 0; y < h; ++y) {
        raw.push_back(0);
        for (int i = 0; i < w * channels; ++i) {
            const int v = samples[size_t(y * w * channels + i)];
            if (bit_depth == 16) raw.push_back(uint8_t(v >> 8));
            raw.push_back(uint8_t(v & 0xff));
        }
    }
    std::vector<uint8_t> z = {0x78, 0x01};
    size_t pos = 0;
    do {
        const size_t len = std::min<size_t>(65535, raw.size() - pos);
        const bool last = pos + len == raw.size();
        z.push_back(last ? 1 : 0);
        z.push_back(uint8_t(len & 0xff));
        z.push_back(uint8_t(len >> 8));
        z.push_back(uint8_t(~len & 0xff));
        z.push_back(uint8_t((~len >> 8) & 0xff));
        z.insert(z.end(), raw.begin() + long(pos), raw.begin() + long(pos + len));
        pos += len;
    } while (pos < raw.size());
    uint32_t a = 1, b = 0;
    for (uint8_t v : raw) {
        a = (a + v) % 65521;
        b = (b + a) % 65521;
    }
    put32(z, (b << 16) | a);

    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    std::vector<uint8_t> ihdr;
    put32(ihdr, uint32_t(w));
    put32(ihdr, uint32_t(h));
    ihdr.insert(ihdr.end(), {uint8_t(bit_depth), uint8_t(color_type), 0, 0, 0});
    put_chunk(png, "IHDR", ihdr);
    put_chunk(png, "IDAT", z);
    put_chunk(png, "IEND", {});
    return png;
}

Scene scene_with(std::vector<std::vector<uint8_t>> encoded) {
    Scene scene;
    scene.source_path = "some/dir/asset.gltf";
    for (size_t i = 0; i < encoded.size(); ++i) {
        Image image;
        image.name = "img" + std::to_string(i);
        image.source = "bufferView " + std::to_string(i);
        image.encoded = std::move(encoded[i]);
        scene.images.push_back(std::move(image));
    }
    return scene;
}

// --- EXR -------------------------------------------------------------------------------

TEST(WriteExr, ChannelsAndMetadataRoundTrip) {
    const fs::path dir = output_dir("exr");
    const std::vector<std::string>& names = film_channel_names();
    FloatImage image(5, 3, names);
    for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = 0.125f * float(i) - 3.0f;
    ImageMetadata meta;
    meta.set("glint:version", "0.1.0");
    meta.set("glint:spp", "64");
    meta.set("glint:source_sha256", std::string(64, 'a'));
    const std::string path = (dir / "beauty.exr").string();
    const Status written = write_exr(path, image, meta);
    ASSERT_TRUE(written.ok()) << written.error().message;
    EXPECT_EQ(temporary_files(dir), 0);

    ImageFileInfo info;
    const Result<FloatImage> back = read_image(path, &info);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(info.format, "openexr");
    EXPECT_TRUE(info.float_data);
    EXPECT_FALSE(info.display_encoded);
    EXPECT_EQ(info.bits_per_sample, 32);
    ASSERT_EQ(back->width, 5);
    ASSERT_EQ(back->height, 3);
    ASSERT_EQ(back->channel_count(), int(names.size()));
    // Channels may come back in another order: compare by name, bit-exact (32-bit).
    for (size_t c = 0; c < names.size(); ++c) {
        const int bc = back->find_channel(names[c]);
        ASSERT_GE(bc, 0) << names[c];
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 5; ++x)
                EXPECT_EQ(back->at(x, y, bc), image.at(x, y, int(c))) << names[c];
    }
    ASSERT_NE(info.metadata.find("glint:spp"), nullptr);
    EXPECT_EQ(*info.metadata.find("glint:spp"), "64");
    EXPECT_EQ(*info.metadata.find("glint:version"), "0.1.0");
    EXPECT_EQ(*info.metadata.find("glint:source_sha256"), std::string(64, 'a'));
    ASSERT_NE(info.metadata.find("compression"), nullptr);
    EXPECT_EQ(*info.metadata.find("compression"), "zip");
}

TEST(ImageWriters, OutputIsBitIdenticalAcrossRuns) {
    // No time stamp may enter the file: write, wait past the 1 s resolution of EXR
    // capDate, write again, compare bytes.
    const fs::path dir = output_dir("exr_repeat");
    FloatImage image(4, 4, {"R", "G", "B", "A"});
    for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = float(i);
    ImageMetadata meta;
    meta.set("glint:seed", "7");
    ASSERT_TRUE(write_exr((dir / "a.exr").string(), image, meta).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    ASSERT_TRUE(write_exr((dir / "b.exr").string(), image, meta).ok());
    EXPECT_EQ(read_file(dir / "a.exr"), read_file(dir / "b.exr"));
    const std::vector<uint8_t> rgba(16 * 4, 99);
    ASSERT_TRUE(write_png((dir / "a.png").string(), rgba, 4, 4, meta).ok());
    ASSERT_TRUE(write_png((dir / "b.png").string(), rgba, 4, 4, meta).ok());
    EXPECT_EQ(read_file(dir / "a.png"), read_file(dir / "b.png"));
    // GIF: OpenImageIO 2.4 leaves palette slots that no colour uses uninitialised, so
    // the bytes of a frame with fewer than 256 colours can differ between runs; the
    // pixels cannot. With a full palette the bytes are stable too (64x64 of noise).
    std::vector<std::vector<uint8_t>> frames(3, std::vector<uint8_t>(64 * 64 * 4, 255));
    uint32_t state = 1;
    for (auto& frame : frames)
        for (size_t i = 0; i < frame.size(); ++i) {
            state = state * 1664525u + 1013904223u;  // Numerical Recipes LCG
            if (i % 4 != 3) frame[i] = uint8_t(state >> 24);
        }
    ASSERT_TRUE(write_animated((dir / "a.gif").string(), frames, 64, 64, 10.0).ok());
    ASSERT_TRUE(write_animated((dir / "b.gif").string(), frames, 64, 64, 10.0).ok());
    EXPECT_EQ(read_file(dir / "a.gif"), read_file(dir / "b.gif"));
}

TEST(WriteExr, RejectsInconsistentImage) {
    const fs::path dir = output_dir("exr_bad");
    FloatImage image(2, 2, {"R"});
    image.data.resize(3);
    EXPECT_FALSE(write_exr((dir / "bad.exr").string(), image, {}).ok());
    EXPECT_FALSE(fs::exists(dir / "bad.exr"));
    EXPECT_FALSE(write_exr((dir / "empty.exr").string(), FloatImage{}, {}).ok());
}

// --- PNG -------------------------------------------------------------------------------

TEST(WritePng, RgbaAndTextChunksRoundTrip) {
    const fs::path dir = output_dir("png");
    const int w = 3, h = 2;
    std::vector<uint8_t> rgba = {255, 0,  0,  255, 0,  255, 0,  128, 0,   0,  255, 0,
                                 10,  20, 30, 40,  50, 60,  70, 80,  200, 100, 50, 255};
    ImageMetadata meta;
    meta.set("Thumb::URI", "file:///models/chair%20v2.glb");
    meta.set("Thumb::MTime", "1700000000");
    meta.set("glint:settings", "sha256:abcdef");
    const std::string path = (dir / "thumb.png").string();
    const Status written = write_png(path, rgba, w, h, meta);
    ASSERT_TRUE(written.ok()) << written.error().message;
    EXPECT_EQ(temporary_files(dir), 0);

    ImageFileInfo info;
    const Result<FloatImage> back = read_image(path, &info);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(info.format, "png");
    EXPECT_TRUE(info.display_encoded);
    EXPECT_EQ(info.bits_per_sample, 8);
    ASSERT_EQ(back->channel_count(), 4);
    // Straight alpha survives: a fully transparent blue pixel keeps its colour.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
                EXPECT_EQ(std::lround(back->at(x, y, c) * 255.0f),
                          rgba[size_t((y * w + x) * 4 + c)])
                    << x << "," << y << "," << c;
    ASSERT_NE(info.metadata.find("Thumb::URI"), nullptr);
    EXPECT_EQ(*info.metadata.find("Thumb::URI"), "file:///models/chair%20v2.glb");
    EXPECT_EQ(*info.metadata.find("Thumb::MTime"), "1700000000");
    EXPECT_EQ(*info.metadata.find("glint:settings"), "sha256:abcdef");
}

TEST(WritePng, AtomicReplaceAndFailuresLeaveNoFile) {
    const fs::path dir = output_dir("png_atomic");
    const std::string path = (dir / "out.png").string();
    const std::vector<uint8_t> red = {255, 0, 0, 255}, green = {0, 255, 0, 255};
    ASSERT_TRUE(write_png(path, red, 1, 1, {}).ok());
    ASSERT_TRUE(write_png(path, green, 1, 1, {}).ok());  // replaces the first
    const Result<FloatImage> back = read_image(path);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->at(0, 0, 1), 1.0f);
    EXPECT_EQ(temporary_files(dir), 0);

    // Wrong buffer size, invalid keyword, missing directory: errors, nothing written,
    // and the existing file is untouched.
    EXPECT_FALSE(write_png((dir / "short.png").string(), {1, 2, 3}, 1, 1, {}).ok());
    ImageMetadata bad;
    bad.set(std::string(80, 'k'), "too long a keyword");
    EXPECT_FALSE(write_png(path, red, 1, 1, bad).ok());
    const Status missing_dir = write_png((dir / "no" / "such" / "x.png").string(), red, 1, 1, {});
    EXPECT_FALSE(missing_dir.ok());
    EXPECT_NE(missing_dir.error().message.find("x.png"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "short.png"));
    EXPECT_EQ(temporary_files(dir), 0);
    const Result<FloatImage> still = read_image(path);
    ASSERT_TRUE(still.ok());
    EXPECT_EQ(still->at(0, 0, 1), 1.0f);
}

TEST(ReadImage, MissingFileIsAnError) {
    const Result<FloatImage> r = read_image("definitely_missing_file.exr");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("definitely_missing_file.exr"), std::string::npos);
}

TEST(ReadImage, HdrEnvironmentIsLinearFloat) {
    const fs::path env = fs::path(GLINT_SHARED_ASSETS) / "environments" / "studio_small_03_1k.hdr";
    if (!fs::exists(env)) GTEST_SKIP() << "shared assets not available";
    ImageFileInfo info;
    const Result<FloatImage> image = read_image(env.string(), &info);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(info.format, "hdr");
    EXPECT_TRUE(info.float_data);
    EXPECT_EQ(image->width, 2 * image->height);  // equirectangular
    EXPECT_GE(image->find_channel("R"), 0);
}

// --- Animated GIF ----------------------------------------------------------------------

TEST(WriteAnimated, GifWithFrames) {
    const fs::path dir = output_dir("gif");
    const int w = 8, h = 6;
    std::vector<std::vector<uint8_t>> frames;
    for (int f = 0; f < 4; ++f) {
        std::vector<uint8_t> frame(size_t(w * h * 4), 255);
        for (int i = 0; i < w * h; ++i) frame[size_t(i * 4)] = uint8_t(f * 60);
        frames.push_back(frame);
    }
    const std::string path = (dir / "turntable.gif").string();
    const Status written = write_animated(path, frames, w, h, 12.0);
    ASSERT_TRUE(written.ok()) << written.error().message;
    EXPECT_EQ(temporary_files(dir), 0);
    ImageFileInfo info;
    const Result<FloatImage> first = read_image(path, &info);
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_EQ(info.format, "gif");
    EXPECT_EQ(info.subimages, 4);
    EXPECT_EQ(first->width, w);
    EXPECT_EQ(first->height, h);

    EXPECT_FALSE(write_animated((dir / "t.webp").string(), frames, w, h, 12.0).ok());
    EXPECT_FALSE(write_animated(path, {}, w, h, 12.0).ok());
    EXPECT_FALSE(write_animated(path, frames, w + 1, h, 12.0).ok());
    EXPECT_FALSE(write_animated(path, frames, w, h, 0.0).ok());
}

// --- Texture decoding ------------------------------------------------------------------

TEST(DecodeImages, PngColourTypesExpandToRgba) {
    // 2x1 images: gray, gray+alpha, RGB, RGBA at 8 bits, and RGBA at 16 bits.
    Scene scene = scene_with({
        make_png(2, 1, 0, 8, {0, 200}),
        make_png(2, 1, 4, 8, {10, 20, 30, 40}),
        make_png(2, 1, 2, 8, {1, 2, 3, 4, 5, 6}),
        make_png(2, 1, 6, 8, {1, 2, 3, 4, 5, 6, 7, 8}),
        // 16-bit: 65535 -> 255, 0 -> 0, 32896 = 128 * 257 -> 128, 257 -> 1.
        make_png(2, 1, 6, 16, {65535, 0, 32896, 257, 0, 65535, 257, 32896}),
    });
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    EXPECT_TRUE(diagnostics.empty()) << diagnostics.warnings.front();
    const std::vector<std::vector<uint8_t>> expected = {
        {0, 0, 0, 255, 200, 200, 200, 255},
        {10, 10, 10, 20, 30, 30, 30, 40},
        {1, 2, 3, 255, 4, 5, 6, 255},
        {1, 2, 3, 4, 5, 6, 7, 8},
        {255, 0, 128, 1, 0, 255, 1, 128},
    };
    const int channels[] = {1, 2, 3, 4, 4};
    for (size_t i = 0; i < expected.size(); ++i) {
        const Image& image = scene.images[i];
        EXPECT_FALSE(image.decode_failed) << i;
        EXPECT_TRUE(image.encoded.empty()) << i;
        EXPECT_EQ(image.width, 2);
        EXPECT_EQ(image.height, 1);
        EXPECT_EQ(image.source_channels, channels[i]) << i;
        EXPECT_EQ(image.pixels, expected[i]) << i;
    }
}

TEST(DecodeImages, SampleAssetPngAndJpeg) {
    const fs::path png = fs::path(GLINT_SHARED_ASSETS) / "BoxTextured" / "glTF" / "CesiumLogoFlat.png";
    const fs::path jpg = fs::path(GLINT_SHARED_ASSETS) / "InterpolationTest" / "glTF" / "l.jpg";
    if (!fs::exists(png) || !fs::exists(jpg)) GTEST_SKIP() << "shared assets not available";
    Scene scene = scene_with({read_file(png), read_file(jpg)});
    scene.images[0].mime_type = "image/png";
    scene.images[1].mime_type = "image/jpeg";
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    EXPECT_TRUE(diagnostics.empty()) << diagnostics.warnings.front();
    // Sizes as declared in the files' own headers (IHDR / SOF0).
    EXPECT_EQ(scene.images[0].width, 256);
    EXPECT_EQ(scene.images[0].height, 256);
    EXPECT_EQ(scene.images[0].source_channels, 3);
    EXPECT_EQ(scene.images[0].pixels.size(), size_t(256 * 256 * 4));
    EXPECT_EQ(scene.images[0].pixels[3], 255);  // RGB source: opaque
    EXPECT_EQ(scene.images[1].width, 1000);
    EXPECT_EQ(scene.images[1].height, 100);
    EXPECT_EQ(scene.images[1].pixels.size(), size_t(1000 * 100 * 4));
}

TEST(DecodeImages, CorruptTruncatedAndUnsupportedBecomeWarnings) {
    std::vector<uint8_t> good = make_png(16, 16, 2, 8, std::vector<int>(16 * 16 * 3, 77));
    std::vector<uint8_t> truncated(good.begin(), good.begin() + long(good.size() / 2));
    std::vector<uint8_t> corrupt = good;
    for (size_t i = 40; i < corrupt.size() - 12; ++i) corrupt[i] ^= 0x5a;  // IDAT garbage
    const std::vector<uint8_t> garbage = {'G', 'I', 'F', '8', '9', 'a', 0, 0, 1, 2, 3};
    const std::vector<uint8_t> ktx2 = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB,
                                       0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 0};
    const std::vector<uint8_t> jpeg_start = {0xFF, 0xD8, 0xFF, 0xE0, 0x00};
    Scene scene = scene_with({truncated, corrupt, garbage, ktx2, jpeg_start, good});
    scene.images[2].mime_type = "image/gif";
    scene.images[3].mime_type = "image/ktx2";
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    ASSERT_EQ(diagnostics.warnings.size(), 5u);
    for (size_t i = 0; i < 5; ++i) {
        const std::string& w = diagnostics.warnings[i];
        EXPECT_EQ(w.rfind("asset.gltf: images[" + std::to_string(i) + "] (\"img" +
                              std::to_string(i) + "\", bufferView " + std::to_string(i) +
                              "): ", 0),
                  0u)
            << w;
        EXPECT_NE(w.find("; material falls back to its factors"), std::string::npos) << w;
        EXPECT_TRUE(scene.images[i].decode_failed) << i;
        EXPECT_FALSE(scene.images[i].decoded()) << i;
        EXPECT_TRUE(scene.images[i].encoded.empty()) << i;
    }
    EXPECT_NE(diagnostics.warnings[2].find("image/gif"), std::string::npos);
    EXPECT_NE(diagnostics.warnings[3].find("KHR_texture_basisu"), std::string::npos);
    EXPECT_NE(diagnostics.warnings[4].find("JPEG"), std::string::npos);
    // The intact image after the broken ones still decodes.
    EXPECT_TRUE(scene.images[5].decoded());
    EXPECT_EQ(scene.images[5].pixels[0], 77);
}

TEST(DecodeImages, TruncatedJpegIsAWarning) {
    const fs::path jpg = fs::path(GLINT_SHARED_ASSETS) / "InterpolationTest" / "glTF" / "l.jpg";
    if (!fs::exists(jpg)) GTEST_SKIP() << "shared assets not available";
    std::vector<uint8_t> bytes = read_file(jpg);
    bytes.resize(bytes.size() / 3);  // header intact, scan data cut
    Scene scene = scene_with({bytes});
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    ASSERT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_NE(diagnostics.warnings[0].find("truncated"), std::string::npos)
        << diagnostics.warnings[0];
    EXPECT_TRUE(scene.images[0].decode_failed);
}

TEST(DecodeImages, OversizeDeclaredDimensionsRejectedFromTheHeader) {
    // A PNG whose IHDR declares 60000 x 50000 (3e9 pixels, 12 GB as RGBA) followed by a
    // tiny IDAT: it must be refused from the header, before any decoder allocates.
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    std::vector<uint8_t> ihdr;
    put32(ihdr, 60000);
    put32(ihdr, 50000);
    ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});
    put_chunk(png, "IHDR", ihdr);
    put_chunk(png, "IEND", {});
    Scene scene = scene_with({png});
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    ASSERT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_NE(diagnostics.warnings[0].find("60000x50000"), std::string::npos)
        << diagnostics.warnings[0];
    EXPECT_NE(diagnostics.warnings[0].find("limit"), std::string::npos);
    EXPECT_TRUE(scene.images[0].decode_failed);
}

// Renders decode only what they sample: an occlusion-only image, an image no material
// uses and the images of a material no primitive uses (a KHR_materials_variants variant
// not selected) stay encoded and undecoded, with no warning; an image shared by the
// occlusion and metallic-roughness slots (a packed ORM map) is decoded, and so are the
// sheen's. Without the option, all are.
TEST(DecodeImages, OnlyRenderedImagesSkipsOcclusionAndUnusedImages) {
    const std::vector<uint8_t> png = make_png(2, 2, 2, 8, std::vector<int>(12, 50));
    auto make_scene = [&] {
        Scene scene = scene_with({png, png, png, png, png});
        for (int i = 0; i < 5; ++i) {
            Texture t;
            t.image = i;
            scene.textures.push_back(t);
        }
        Material m;
        m.base_color_texture.texture = 0;
        m.occlusion_texture.texture = 1;     // occlusion only
        m.normal_texture.texture = 3;
        Material orm;
        orm.occlusion_texture.texture = 2;   // shared with metallic-roughness
        orm.metallic_roughness_texture.texture = 2;
        orm.emissive_texture.texture = 4;
        scene.materials = {m, orm};
        scene.textures[4].image = 4;
        scene.images.push_back(scene.images[0]);  // images[5]: no texture uses it
        scene.images[5].encoded = png;
        // images[6] and [7]: KHR_materials_sheen's colour and roughness slots.
        for (int i = 6; i < 8; ++i) {
            scene.images.push_back(scene.images[5]);
            Texture t;
            t.image = i;
            scene.textures.push_back(t);
        }
        Material sheen;
        sheen.sheen_color_factor = vec3(1.0f);
        sheen.sheen_color_texture.texture = 5;
        sheen.sheen_roughness_texture.texture = 6;
        scene.materials.push_back(sheen);
        // images[8]: the base colour of material 3, which no primitive uses.
        scene.images.push_back(scene.images[5]);
        Texture unused;
        unused.image = 8;
        scene.textures.push_back(unused);
        Material variant;
        variant.base_color_texture.texture = 7;
        scene.materials.push_back(variant);
        Mesh mesh;
        for (int32_t material : {0, 1, 2, 1}) {
            Primitive p;
            p.material = material;
            mesh.primitives.push_back(p);
        }
        scene.meshes.push_back(mesh);
        return scene;
    };
    Scene scene = make_scene();
    ImageDecodeOptions options;
    options.only_rendered_images = true;
    Diagnostics diagnostics;
    decode_images(scene, options, diagnostics);
    EXPECT_TRUE(diagnostics.empty());
    const bool expected[] = {true, false, true, true, true, false, true, true, false};
    for (size_t i = 0; i < 9; ++i) {
        EXPECT_EQ(scene.images[i].decoded(), expected[i]) << i;
        EXPECT_FALSE(scene.images[i].decode_failed) << i;
        // Decoded images release their bytes; skipped ones keep them (glint diff).
        EXPECT_EQ(scene.images[i].encoded.empty(), expected[i]) << i;
    }
    Scene all = make_scene();
    decode_images(all, ImageDecodeOptions{}, diagnostics);
    for (size_t i = 0; i < 9; ++i) EXPECT_TRUE(all.images[i].decoded()) << i;
}

TEST(DecodeImages, TotalBudgetCountsInImageOrder) {
    const std::vector<uint8_t> small = make_png(4, 4, 0, 8, std::vector<int>(16, 9));
    Scene scene = scene_with({small, small, small});
    ImageDecodeOptions options;
    options.max_texture_pixels = 16;         // each image just fits
    options.max_total_texture_pixels = 40;   // two of them fit, the third does not
    Diagnostics diagnostics;
    decode_images(scene, options, diagnostics);
    EXPECT_TRUE(scene.images[0].decoded());
    EXPECT_TRUE(scene.images[1].decoded());
    EXPECT_TRUE(scene.images[2].decode_failed);
    ASSERT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_NE(diagnostics.warnings[0].find("images[2]"), std::string::npos);
    EXPECT_NE(diagnostics.warnings[0].find("budget"), std::string::npos);

    options.max_texture_pixels = 15;  // now each image is over the per-image limit
    Scene again = scene_with({small});
    Diagnostics d2;
    decode_images(again, options, d2);
    EXPECT_TRUE(again.images[0].decode_failed);
}

TEST(DecodeImages, ManyImagesDecodeDeterministically) {
    std::vector<std::vector<uint8_t>> encoded;
    for (int i = 0; i < 24; ++i) {
        std::vector<int> samples(size_t(8 * 8 * 4));
        for (size_t k = 0; k < samples.size(); ++k) samples[k] = int((k * 31 + size_t(i) * 7) % 256);
        encoded.push_back(make_png(8, 8, 6, 8, samples));
    }
    encoded[5].resize(30);  // one broken image among them
    Scene a = scene_with(encoded), b = scene_with(encoded);
    Diagnostics da, db;
    {
        // One worker thread against the default pool: same pixels, same warnings.
        tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
        decode_images(a, ImageDecodeOptions{}, da);
    }
    decode_images(b, ImageDecodeOptions{}, db);
    EXPECT_EQ(da.warnings, db.warnings);
    ASSERT_EQ(da.warnings.size(), 1u);
    for (size_t i = 0; i < a.images.size(); ++i) {
        EXPECT_EQ(a.images[i].pixels, b.images[i].pixels);
        if (i != 5) {
            EXPECT_EQ(a.images[i].pixels[4], uint8_t((4 * 31 + i * 7) % 256));
        }
    }
}

TEST(DecodeImages, DefaultLimitsMatchTheImporter) {
    const ImportLimits limits;
    const ImageDecodeOptions defaults;
    EXPECT_EQ(defaults.max_texture_pixels, limits.max_texture_pixels);
    EXPECT_EQ(defaults.max_total_texture_pixels, limits.max_total_texture_pixels);
    ImportLimits custom;
    custom.max_texture_pixels = 123;
    EXPECT_EQ(make_decode_options(custom).max_texture_pixels, 123u);
}

TEST(DecodeImages, ImagesWithoutBytesAreLeftAlone) {
    Scene scene = scene_with({{}});
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    EXPECT_TRUE(diagnostics.empty());
    EXPECT_FALSE(scene.images[0].decode_failed);
}

// --- Header sniffing (the sizes checked before decoding) -----------------------------

std::vector<uint8_t> riff_webp(const char* chunk, std::vector<uint8_t> payload) {
    const std::string head = std::string("RIFF\0\0\0\0WEBP", 12) + std::string(chunk, 4);
    std::vector<uint8_t> out;
    for (char c : head) out.push_back(static_cast<uint8_t>(c));
    const uint32_t n = uint32_t(payload.size());
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(n >> (8 * i)));
    for (uint8_t b : payload) out.push_back(b);
    out.resize(std::max<size_t>(out.size(), 40), 0);
    return out;
}

TEST(EncodedHeader, WebPVariants) {
    // VP8L: signature 0x2f, 14-bit (width - 1), 14-bit (height - 1), little-endian
    // bit-packed: width 300, height 200.
    const uint32_t bits = (300 - 1) | ((200 - 1) << 14);
    const auto lossless = riff_webp("VP8L", {0x2f, uint8_t(bits), uint8_t(bits >> 8),
                                             uint8_t(bits >> 16), uint8_t(bits >> 24)});
    EncodedHeader h = read_encoded_header(lossless.data(), lossless.size());
    EXPECT_EQ(h.format, EncodedFormat::WebP);
    EXPECT_EQ(h.width, 300);
    EXPECT_EQ(h.height, 200);
    // VP8X: flags + 3 reserved bytes, then 24-bit (width - 1) and (height - 1).
    const auto extended = riff_webp("VP8X", {0x10, 0, 0, 0, 0x0f, 0, 0, 0x1f, 0, 0});
    h = read_encoded_header(extended.data(), extended.size());
    EXPECT_EQ(h.width, 16);
    EXPECT_EQ(h.height, 32);
    // VP8 (lossy): 3-byte frame tag, start code 9d 01 2a, 14-bit width and height.
    const auto lossy = riff_webp("VP8 ", {0, 0, 0, 0x9d, 0x01, 0x2a, 0x40, 0x01, 0xf0, 0x00});
    h = read_encoded_header(lossy.data(), lossy.size());
    EXPECT_EQ(h.width, 320);
    EXPECT_EQ(h.height, 240);
}

TEST(EncodedHeader, JpegFrameHeaderAfterOtherSegments) {
    // SOI, an APP0 segment of length 16, then SOF2 (progressive): precision 8,
    // height 0x0300 = 768, width 0x0400 = 1024.
    std::vector<uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10};
    jpeg.resize(jpeg.size() + 14, 0);
    jpeg.insert(jpeg.end(), {0xFF, 0xC2, 0x00, 0x11, 0x08, 0x03, 0x00, 0x04, 0x00, 0x03});
    const EncodedHeader h = read_encoded_header(jpeg.data(), jpeg.size());
    EXPECT_EQ(h.format, EncodedFormat::Jpeg);
    EXPECT_EQ(h.width, 1024);
    EXPECT_EQ(h.height, 768);
}

TEST(DecodeImages, OversizeWebPRejectedFromTheHeader) {
    // VP8L's maximum 16384 x 16384 = 2.7e8 pixels is over the default 8192^2 limit.
    const uint32_t bits = 16383u | (16383u << 14);
    Scene scene = scene_with({riff_webp("VP8L", {0x2f, uint8_t(bits), uint8_t(bits >> 8),
                                                 uint8_t(bits >> 16), uint8_t(bits >> 24)})});
    Diagnostics diagnostics;
    decode_images(scene, ImageDecodeOptions{}, diagnostics);
    ASSERT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_NE(diagnostics.warnings[0].find("16384x16384"), std::string::npos)
        << diagnostics.warnings[0];
    EXPECT_TRUE(scene.images[0].decode_failed);
}

}  // namespace
}  // namespace glint
