// Image files through OpenImageIO: read_image (any readable format, as stored), and the
// atomic writers write_exr (float layers + string attributes), write_png (RGBA8 + tEXt)
// and write_animated (looping GIF). A writer fills a temporary file beside the target
// and renames it into place, so a crash or failure never leaves a partial image.
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>

#include "glint/image_io.h"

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

void add_metadata(OIIO::ImageSpec& spec, const ImageMetadata& meta) {
    for (const auto& [key, value] : meta.entries) spec.attribute(key, value);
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

// Writes one or more 8-bit subimages with `format` to a temporary file, then renames.
Status write_uint8_frames(const std::string& path, const char* format,
                          const std::vector<const uint8_t*>& frames,
                          std::vector<OIIO::ImageSpec>& specs) {
    using namespace OIIO;
    const std::string tmp = temporary_path_for(path);
    std::unique_ptr<ImageOutput> out = ImageOutput::create(format);
    if (!out) return Error{path + ": OpenImageIO has no " + format + " writer: " +
                           first_line(OIIO::geterror())};
    const int count = static_cast<int>(frames.size());
    const bool ok_open = count == 1 ? out->open(tmp, specs[0])
                                    : out->open(tmp, count, specs.data());
    if (!ok_open) return fail_write(tmp, path, out->geterror());
    for (int i = 0; i < count; ++i) {
        if (i > 0 && !out->open(tmp, specs[size_t(i)], ImageOutput::AppendSubimage))
            return fail_write(tmp, path, out->geterror());
        if (!out->write_image(TypeDesc::UINT8, frames[size_t(i)]))
            return fail_write(tmp, path, out->geterror());
    }
    if (!out->close()) return fail_write(tmp, path, out->geterror());
    return commit_temporary(tmp, path);
}

}  // namespace

Result<FloatImage> read_image(const std::string& path, ImageFileInfo* info) {
    using namespace OIIO;
    try {
        // Straight alpha for formats that store it so (PNG): values come back as stored.
        ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        std::unique_ptr<ImageInput> input = ImageInput::open(path, &config);
        if (!input) return Error{path + ": cannot read image: " + first_line(OIIO::geterror())};
        const ImageSpec& spec = input->spec();
        if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
            return Error{path + ": cannot read image: not a 2D image with channels"};
        std::vector<std::string> names;
        for (int c = 0; c < spec.nchannels; ++c) {
            std::string name = spec.channel_name(c);
            names.push_back(name.empty() ? "channel" + std::to_string(c) : name);
        }
        FloatImage image(spec.width, spec.height, names);
        if (!input->read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, image.data.data()) ||
            input->has_error())
            return Error{path + ": cannot read image: " + first_line(input->geterror())};
        if (info) {
            *info = ImageFileInfo{};
            info->format = input->format_name();
            info->bits_per_sample = static_cast<int>(spec.format.size() * 8);
            info->float_data = spec.format.is_floating_point();
            info->display_encoded = !info->float_data;
            info->color_space = spec.get_string_attribute("oiio:ColorSpace");
            for (const ParamValue& p : spec.extra_attribs)
                if (p.type() == TypeDesc::STRING)
                    info->metadata.set(p.name().string(), p.get_string());
            // Count subimages (animation frames); capped because only "more than one"
            // and small counts matter to callers, and each seek parses a header.
            int count = 1;
            while (count < 100000 && input->seek_subimage(count, 0)) ++count;
            info->subimages = count;
        }
        input->close();
        return image;
    } catch (const std::exception& e) {
        return Error{path + ": cannot read image: " + e.what()};
    }
}

Status write_exr(const std::string& path, const FloatImage& image,
                 const ImageMetadata& meta) {
    using namespace OIIO;
    if (image.empty()) return Error{path + ": cannot write image: it is empty"};
    if (image.data.size() != size_t(image.width) * size_t(image.height) * image.channels.size())
        return Error{path + ": cannot write image: pixel data does not match its size"};
    try {
        ImageSpec spec(image.width, image.height, image.channel_count(), TypeDesc::FLOAT);
        spec.channelnames = image.channels;
        spec.alpha_channel = image.find_channel("A");
        spec.z_channel = -1;
        spec.attribute("compression", "zip");
        // OpenImageIO stamps the current time as the EXR capDate unless DateTime is
        // set; an empty value suppresses it, keeping output bit-identical across runs.
        spec.attribute("DateTime", "");
        add_metadata(spec, meta);
        const std::string tmp = temporary_path_for(path);
        std::unique_ptr<ImageOutput> out = ImageOutput::create("openexr");
        if (!out) return Error{path + ": OpenImageIO has no OpenEXR writer: " +
                               first_line(OIIO::geterror())};
        if (!out->open(tmp, spec)) return fail_write(tmp, path, out->geterror());
        if (!out->write_image(TypeDesc::FLOAT, image.data.data()))
            return fail_write(tmp, path, out->geterror());
        if (!out->close()) return fail_write(tmp, path, out->geterror());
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
        std::vector<OIIO::ImageSpec> specs(1, OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8));
        specs[0].alpha_channel = 3;
        // The buffer is straight alpha: tell the writer not to un-premultiply.
        specs[0].attribute("oiio:UnassociatedAlpha", 1);
        add_metadata(specs[0], meta);
        return write_uint8_frames(path, "png", {rgba8.data()}, specs);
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
        // OIIO's GIF writer takes FramesPerSecond as a rational; 1/1000 steps suffice
        // because GIF itself keeps only 1/100 s.
        const int rate[2] = {static_cast<int>(fps * 1000.0 + 0.5), 1000};
        std::vector<OIIO::ImageSpec> specs(frames.size(),
                                           OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8));
        for (auto& spec : specs) {
            spec.alpha_channel = 3;
            spec.attribute("FramesPerSecond", OIIO::TypeRational, rate);
            spec.attribute("gif:LoopCount", 0);  // 0 = loop forever
            spec.attribute("oiio:UnassociatedAlpha", 1);
            add_metadata(spec, meta);
        }
        return write_uint8_frames(path, "gif", pointers, specs);
    } catch (const std::exception& e) {
        return Error{path + ": cannot write animation: " + e.what()};
    }
}

}  // namespace glint
