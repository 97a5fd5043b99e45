// Image files: read_image dispatches on the file's signature bytes to glint's own codecs
// (PNG, JPEG, WebP, OpenEXR, Radiance HDR) and hands anything else to the OpenImageIO
// module, loaded on demand; the atomic writers write_exr, write_png and write_animated
// (GIF, through the module) fill a temporary file beside the target and rename it into
// place, so a crash or failure never leaves a partial image.
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "glint/image_io.h"
#include "io/codecs.h"
#include "io/oiio_loader.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string first_line(const std::string& text) {
    const size_t end = text.find('\n');
    return end == std::string::npos ? text : text.substr(0, end);
}

// A temporary path in the target's directory (rename is atomic only within one file
// system). Unique per process and call; never derived from time, so runs stay
// reproducible apart from this hidden, short-lived name.
std::string temporary_path_for(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    const fs::path target(path);
    const std::string name = "." + target.filename().string() + ".tmp-" +
                             std::to_string(::getpid()) + "-" +
                             std::to_string(counter.fetch_add(1));
    return (target.parent_path() / name).string();
}

// Moves a finished temporary file onto `path`, or removes it on failure.
Status commit_temporary(const std::string& tmp, const std::string& path) {
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        return Error{path + ": cannot move the finished image into place: " + ec.message()};
    }
    return Status::success();
}

Status fail_write(const std::string& tmp, const std::string& path, const std::string& why) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return Error{path + ": cannot write image: " + first_line(why)};
}

// PNG spec 11.3.4.2: keywords are 1-79 Latin-1 printable characters or spaces, no
// leading, trailing or consecutive spaces.
bool valid_png_keyword(const std::string& key) {
    if (key.empty() || key.size() > 79 || key.front() == ' ' || key.back() == ' ')
        return false;
    for (size_t i = 0; i < key.size(); ++i) {
        const auto c = static_cast<unsigned char>(key[i]);
        if (!((c >= 32 && c <= 126) || c >= 161)) return false;
        if (c == ' ' && i > 0 && key[i - 1] == ' ') return false;
    }
    return true;
}

// Reads a whole file into memory. Returns "" or the system's reason.
std::string read_file(const std::string& path, std::vector<uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return std::strerror(errno);
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, std::fclose);
    if (std::fseek(f, 0, SEEK_END) != 0) return std::strerror(errno);
    const long size = std::ftell(f);
    if (size < 0 || std::fseek(f, 0, SEEK_SET) != 0) return std::strerror(errno);
    bytes.resize(size_t(size));
    if (size > 0 && std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size())
        return "read error";
    return "";
}

// Writes `bytes` to `tmp`, then renames it onto `path`.
Status write_bytes_atomic(const std::string& path, const std::vector<uint8_t>& bytes) {
    const std::string tmp = temporary_path_for(path);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return Error{path + ": cannot write image: " + std::strerror(errno)};
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int saved = errno;
    if (std::fclose(f) != 0 || !written)
        return fail_write(tmp, path, written ? std::strerror(errno) : std::strerror(saved));
    return commit_temporary(tmp, path);
}

enum class FileKind { Png, Jpeg, WebP, Exr, Hdr, Other };

FileKind sniff(const uint8_t* d, size_t n) {
    static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    if (n >= 8 && std::memcmp(d, kPng, 8) == 0) return FileKind::Png;
    if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return FileKind::Jpeg;
    if (n >= 12 && std::memcmp(d, "RIFF", 4) == 0 && std::memcmp(d + 8, "WEBP", 4) == 0)
        return FileKind::WebP;
    // OpenEXR magic number 20000630, little-endian (OpenEXR file layout, "Magic Number").
    if (n >= 4 && d[0] == 0x76 && d[1] == 0x2f && d[2] == 0x31 && d[3] == 0x01)
        return FileKind::Exr;
    if (n >= 2 && d[0] == '#' && d[1] == '?') return FileKind::Hdr;
    return FileKind::Other;
}

// The first bytes of a file, enough for sniff(). Returns "" or the system's reason.
std::string read_prefix(const std::string& path, std::vector<uint8_t>& prefix) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return std::strerror(errno);
    prefix.resize(16);
    prefix.resize(std::fread(prefix.data(), 1, prefix.size(), f));
    std::fclose(f);
    return "";
}

Result<FloatImage> read_through_module(const std::string& path, ImageFileInfo* info) {
    std::string why;
    const GlintOiioApi* api = load_oiio_module(
        "reading " + path + " (not PNG, JPEG, WebP, OpenEXR or Radiance HDR)", why);
    if (!api) return Error{path + ": cannot read image: " + why};
    FloatImage image;
    auto sink = [](void* context, int w, int h, int channels) -> float* {
        auto* target = static_cast<FloatImage*>(context);
        try {
            target->width = w;
            target->height = h;
            target->data.resize(size_t(w) * size_t(h) * size_t(channels));
            return target->data.data();
        } catch (...) {
            return nullptr;
        }
    };
    GlintOiioImage read{};
    if (char* problem = api->read_image(path.c_str(), &image, sink, &read)) {
        const std::string text = problem;
        api->free_text(problem);
        return Error{path + ": cannot read image: " + text};
    }
    for (int c = 0; c < read.channels; ++c) image.channels.push_back(read.channel_names[c]);
    if (info) {
        *info = ImageFileInfo{};
        info->format = read.format_name;
        info->bits_per_sample = read.bits_per_sample;
        info->float_data = read.float_data != 0;
        info->display_encoded = !info->float_data;
        info->color_space = read.color_space;
        for (int i = 0; i < read.metadata_count; ++i)
            info->metadata.set(read.metadata_keys[i], read.metadata_values[i]);
        info->subimages = read.subimages;
    }
    api->free_image(&read);
    return image;
}

}  // namespace

Result<FloatImage> read_image(const std::string& path, ImageFileInfo* info) {
    try {
        std::vector<uint8_t> bytes;
        if (std::string why = read_prefix(path, bytes); !why.empty())
            return Error{path + ": cannot read image: " + why};
        const FileKind kind = sniff(bytes.data(), bytes.size());
        if (kind == FileKind::Other) return read_through_module(path, info);
        FloatImage image;
        ImageFileInfo found;
        std::string problem;
        if (kind == FileKind::Exr) {
            problem = read_exr_file(path, image, found);
        } else {
            if (std::string why = read_file(path, bytes); !why.empty())
                return Error{path + ": cannot read image: " + why};
            const uint8_t* d = bytes.data();
            const size_t n = bytes.size();
            switch (kind) {
                case FileKind::Png: problem = read_png_file(d, n, image, found); break;
                case FileKind::Jpeg: problem = read_jpeg_file(d, n, image, found); break;
                case FileKind::WebP: problem = read_webp_file(d, n, image, found); break;
                default: problem = read_hdr_file(d, n, image, found); break;
            }
        }
        if (!problem.empty()) return Error{path + ": cannot read image: " + problem};
        if (info) *info = std::move(found);
        return image;
    } catch (const std::exception& e) {
        return Error{path + ": cannot read image: " + e.what()};
    }
}

Status write_exr(const std::string& path, const FloatImage& image,
                 const ImageMetadata& meta) {
    if (image.empty()) return Error{path + ": cannot write image: it is empty"};
    if (image.data.size() != size_t(image.width) * size_t(image.height) * image.channels.size())
        return Error{path + ": cannot write image: pixel data does not match its size"};
    try {
        const std::string tmp = temporary_path_for(path);
        if (std::string problem = write_exr_file(tmp, image, meta); !problem.empty())
            return fail_write(tmp, path, problem);
        return commit_temporary(tmp, path);
    } catch (const std::exception& e) {
        return Error{path + ": cannot write image: " + e.what()};
    }
}

Status write_png(const std::string& path, const std::vector<uint8_t>& rgba8, int w, int h,
                 const ImageMetadata& meta) {
    if (w <= 0 || h <= 0 || rgba8.size() != size_t(w) * size_t(h) * 4)
        return Error{path + ": cannot write image: RGBA8 buffer does not match " +
                     std::to_string(w) + "x" + std::to_string(h)};
    for (const auto& entry : meta.entries)
        if (!valid_png_keyword(entry.first))
            return Error{path + ": cannot write image: \"" + entry.first +
                         "\" is not a valid PNG text keyword"};
    try {
        std::vector<uint8_t> encoded;
        if (std::string problem = encode_png_rgba8(rgba8.data(), w, h, meta, encoded);
            !problem.empty())
            return Error{path + ": cannot write image: " + problem};
        return write_bytes_atomic(path, encoded);
    } catch (const std::exception& e) {
        return Error{path + ": cannot write image: " + e.what()};
    }
}

Status write_animated(const std::string& path,
                      const std::vector<std::vector<uint8_t>>& frames, int w, int h,
                      double fps, const ImageMetadata& meta) {
    const fs::path target(path);
    std::string ext = target.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".gif")
        return Error{path + ": cannot write animation: only .gif is supported "
                            "(OpenImageIO 2.4 cannot write animated WebP)"};
    if (frames.empty()) return Error{path + ": cannot write animation: no frames"};
    if (!(fps > 0.0)) return Error{path + ": cannot write animation: fps must be > 0"};
    std::vector<const uint8_t*> pointers;
    for (const auto& frame : frames) {
        if (w <= 0 || h <= 0 || frame.size() != size_t(w) * size_t(h) * 4)
            return Error{path + ": cannot write animation: a frame does not match " +
                         std::to_string(w) + "x" + std::to_string(h) + " RGBA8"};
        pointers.push_back(frame.data());
    }
    try {
        std::string why;
        const GlintOiioApi* api = load_oiio_module("writing the animated GIF " + path, why);
        if (!api) return Error{path + ": cannot write animation: " + why};
        std::vector<const char*> keys, values;
        for (const auto& [key, value] : meta.entries) {
            keys.push_back(key.c_str());
            values.push_back(value.c_str());
        }
        const std::string tmp = temporary_path_for(path);
        char* problem = api->write_gif(tmp.c_str(), pointers.data(), int(pointers.size()), w,
                                       h, static_cast<int>(fps * 1000.0 + 0.5), keys.data(),
                                       values.data(), int(keys.size()));
        if (problem) {
            const std::string text = problem;
            api->free_text(problem);
            return fail_write(tmp, path, text);
        }
        return commit_temporary(tmp, path);
    } catch (const std::exception& e) {
        return Error{path + ": cannot write animation: " + e.what()};
    }
}

}  // namespace glint
