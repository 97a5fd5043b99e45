// Radiance RGBE (.hdr) reader, written from the format description (G. Ward, "Real
// Pixels", Graphics Gems II; Radiance's picture file notes): text header, resolution
// line, then one scanline per row, flat (4 bytes per pixel) or new-style run-length
// encoded (per component). This is the `--env FILE` path, so it decodes in one pass
// from memory with a table of exact powers of two.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "io/codecs.h"
#include "io/pixel_buffer.h"

namespace glint {
namespace {

// RGBE to float as in Bruce Walter's rgbe.c, which OpenImageIO also follows:
// v = m * 2^(e - 136) (mantissa over 256 times 2^(e - 128)), e == 0 meaning black.
// Ward's own colr_color adds 0.5 to m; glint keeps rgbe.c's mapping, so that 8-bit
// values in [0, 1] map back exactly. Every m * 2^(e - 136) is exact in float: m has 8
// bits and 2^(1 - 136) * 1 = 2^-135 is above the smallest subnormal, 2^-149.
struct RgbeScale {
    float value[256];
    RgbeScale() {
        value[0] = 0.0f;
        float f = 1.0f;
        for (int i = 0; i < 136 - 1; ++i) f *= 0.5f;  // 2^(1 - 136), exact
        for (int e = 1; e < 256; ++e, f *= 2.0f) value[e] = f;
    }
};

// A bounded cursor over the file bytes.
struct Cursor {
    const uint8_t* data;
    size_t size;
    size_t pos = 0;
    size_t left() const { return size - pos; }
};

// The next header line without its '\n' (a trailing '\r' dropped). False at the end of
// the data or when a line is absurdly long (no newline within the header budget).
bool next_line(Cursor& c, std::string& line) {
    // Radiance headers are a few hundred bytes; 64 KiB per line is generous and stops a
    // binary file without newlines from being scanned as one giant line.
    constexpr size_t kMaxLine = 64 * 1024;
    const size_t limit = std::min(c.left(), kMaxLine);
    const void* nl = std::memchr(c.data + c.pos, '\n', limit);
    if (!nl) return false;
    const size_t end = size_t(static_cast<const uint8_t*>(nl) - c.data);
    line.assign(reinterpret_cast<const char*>(c.data + c.pos), end - c.pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    c.pos = end + 1;
    return true;
}

// One scanline of `w` RGBE pixels into `rgbe` (w * 4 bytes, interleaved).
std::string read_scanline(Cursor& c, int w, uint8_t* rgbe, std::vector<uint8_t>& planes,
                          int row) {
    const auto where = [&] { return " in scanline " + std::to_string(row); };
    // New-style RLE starts with 2, 2, then the width as 15 bits big-endian; it is only
    // used for widths 8..32767 (shorter or longer scanlines are always flat).
    const bool rle_width = w >= 8 && w <= 0x7fff;
    if (rle_width && c.left() >= 4 && c.data[c.pos] == 2 && c.data[c.pos + 1] == 2 &&
        (c.data[c.pos + 2] & 0x80) == 0) {
        const int declared = (c.data[c.pos + 2] << 8) | c.data[c.pos + 3];
        if (declared != w)
            return "run-length scanline declares width " + std::to_string(declared) +
                   " instead of " + std::to_string(w) + where();
        c.pos += 4;
        // Each component separately: a count byte > 128 is a run of (count - 128)
        // copies of the next byte; 1..128 is that many literal bytes; 0 is invalid.
        for (int comp = 0; comp < 4; ++comp) {
            uint8_t* plane = planes.data() + size_t(comp) * size_t(w);
            int x = 0;
            while (x < w) {
                if (c.left() < 2) return "data ends early" + where();
                const int count = c.data[c.pos++];
                if (count > 128) {
                    const int run = count - 128;
                    if (run > w - x) return "a run overflows the scanline" + where();
                    std::memset(plane + x, c.data[c.pos++], size_t(run));
                    x += run;
                } else {
                    if (count == 0 || count > w - x)
                        return "a literal block overflows the scanline" + where();
                    if (c.left() < size_t(count)) return "data ends early" + where();
                    std::memcpy(plane + x, c.data + c.pos, size_t(count));
                    c.pos += size_t(count);
                    x += count;
                }
            }
        }
        for (int x = 0; x < w; ++x)
            for (int comp = 0; comp < 4; ++comp)
                rgbe[size_t(x) * 4 + size_t(comp)] = planes[size_t(comp) * size_t(w) + size_t(x)];
        return "";
    }
    // Flat: 4 bytes per pixel. Radiance 1.x run markers (1, 1, 1, n) are not expanded:
    // they read as the pixel value, as rgbe.c does; no current writer emits them.
    const size_t bytes = size_t(w) * 4;
    if (c.left() < bytes) return "data ends early" + where();
    std::memcpy(rgbe, c.data + c.pos, bytes);
    c.pos += bytes;
    return "";
}

// Parses "-Y H +X W". Any other orientation is reported (glint would need to flip or
// transpose, and no environment map in circulation uses one).
std::string parse_resolution(const std::string& line, int& w, int& h) {
    char ya[3] = {0}, xa[3] = {0};
    long hv = 0, wv = 0;
    int consumed = 0;
    if (std::sscanf(line.c_str(), "%2s %ld %2s %ld%n", ya, &hv, xa, &wv, &consumed) != 4 ||
        consumed != int(line.size()))
        return "resolution line '" + line.substr(0, 40) + "' is not '-Y height +X width'";
    if (std::strcmp(ya, "-Y") != 0 || std::strcmp(xa, "+X") != 0)
        return "orientation '" + line + "' is not supported; glint reads the standard "
               "top-to-bottom, left-to-right '-Y height +X width'";
    if (hv <= 0 || wv <= 0 || hv > 0x7fffffff || wv > 0x7fffffff)
        return "resolution '" + line + "' is out of range";
    w = int(wv);
    h = int(hv);
    return "";
}

// Pixel count above which read_hdr_file refuses: 2^30 pixels is 12 GiB of floats, far
// past any environment map, and stops a forged resolution line.
constexpr uint64_t kMaxHdrPixels = 1ull << 30;

}  // namespace

std::string read_hdr_file(const uint8_t* data, size_t size, FloatImage& out,
                          ImageFileInfo& info) {
    Cursor c{data, size};
    std::string line;
    if (!next_line(c, line) || line.rfind("#?", 0) != 0)
        return "not a Radiance file (no '#?' first line)";
    // Header variables until the empty line. FORMAT must be RGBE if present; EXPOSURE
    // and the rest are kept as metadata, not applied (read_image returns stored values).
    ImageMetadata meta;
    for (;;) {
        if (!next_line(c, line)) return "the header does not end (no empty line)";
        if (line.empty()) break;
        if (line[0] == '#') continue;  // comment
        const size_t eq = line.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
        if (key == "FORMAT") {
            if (value == "32-bit_rle_xyze")
                return "FORMAT=32-bit_rle_xyze (CIE XYZ) is not supported; glint reads "
                       "32-bit_rle_rgbe";
            if (value != "32-bit_rle_rgbe") return "unknown FORMAT=" + value.substr(0, 40);
        }
        meta.set("hdr:" + key, value);
    }
    if (!next_line(c, line)) return "the resolution line is missing";
    int w = 0, h = 0;
    if (std::string problem = parse_resolution(line, w, h); !problem.empty()) return problem;
    if (uint64_t(w) * uint64_t(h) > kMaxHdrPixels)
        return "resolution " + std::to_string(w) + "x" + std::to_string(h) +
               " exceeds the read limit of 2^30 pixels";

    static const RgbeScale kScale;
    FloatImage image;
    image.width = w;
    image.height = h;
    image.channels = {"R", "G", "B"};
    // Grow with the decoded rows rather than trusting the resolution line: a small
    // forged file then cannot commit gigabytes before it runs out of data. New-style RLE
    // packs at most 127 pixels into 2 bytes per component, so a real file is never
    // more than 64 times smaller than its pixels: reserve that much up front.
    const uint64_t plausible = std::min<uint64_t>(uint64_t(w) * uint64_t(h),
                                                  uint64_t(c.left()) * 64 + uint64_t(w));
    reserve_pixel_buffer(image.data, size_t(plausible) * 3);
    std::vector<uint8_t> rgbe(size_t(w) * 4), planes(size_t(w) * 4);
    const size_t row_floats = size_t(w) * 3;
    for (int y = 0; y < h; ++y) {
        if (std::string problem = read_scanline(c, w, rgbe.data(), planes, y);
            !problem.empty())
            return problem;
        image.data.resize(image.data.size() + row_floats);
        float* dst = image.data.data() + size_t(y) * row_floats;
        for (int x = 0; x < w; ++x) {
            const uint8_t* p = rgbe.data() + size_t(x) * 4;
            const float f = kScale.value[p[3]];
            dst[0] = float(p[0]) * f;
            dst[1] = float(p[1]) * f;
            dst[2] = float(p[2]) * f;
            dst += 3;
        }
    }
    info = ImageFileInfo{};
    info.format = "hdr";
    info.bits_per_sample = 32;
    info.float_data = true;
    info.display_encoded = false;
    info.color_space = "Linear";
    info.metadata = std::move(meta);
    out = std::move(image);
    return "";
}

}  // namespace glint
