// libglint_oiio.so: OpenImageIO behind the plain-C table of oiio_module_api.h, loaded by
// glint (src/io/oiio_loader.cpp) only for formats without a native codec and for
// animated GIF output. Built as a CMake MODULE; no exception or OIIO type leaves it.
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "io/oiio_module/oiio_module_api.h"

namespace {

char* copy_text(const std::string& text) {
    char* out = static_cast<char*>(std::malloc(text.size() + 1));
    if (out) std::memcpy(out, text.c_str(), text.size() + 1);
    return out;
}

std::string first_line(const std::string& text) {
    const size_t end = text.find('\n');
    return end == std::string::npos ? text : text.substr(0, end);
}

void free_strings(char** strings, int count) {
    if (!strings) return;
    for (int i = 0; i < count; ++i) std::free(strings[i]);
    std::free(strings);
}

char** copy_strings(const std::vector<std::string>& strings) {
    auto** out = static_cast<char**>(std::calloc(strings.size() + 1, sizeof(char*)));
    if (!out) return nullptr;
    for (size_t i = 0; i < strings.size(); ++i) out[i] = copy_text(strings[i]);
    return out;
}

void module_free_image(GlintOiioImage* image) {
    if (!image) return;
    free_strings(image->channel_names, image->channels);
    free_strings(image->metadata_keys, image->metadata_count);
    free_strings(image->metadata_values, image->metadata_count);
    std::free(image->format_name);
    std::free(image->color_space);
    std::memset(image, 0, sizeof *image);
}

void module_free_text(char* text) { std::free(text); }

std::string read_into(const char* path, void* context, GlintOiioPixelSink sink,
                      GlintOiioImage* out) {
    using namespace OIIO;
    // Straight alpha for formats that store it so: values come back as stored.
    ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    std::unique_ptr<ImageInput> input = ImageInput::open(path, &config);
    if (!input) return first_line(OIIO::geterror());
    const ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
        return "not a 2D image with channels";
    float* pixels = sink(context, spec.width, spec.height, spec.nchannels);
    if (!pixels) return "no memory for " + std::to_string(spec.width) + "x" +
                        std::to_string(spec.height) + " pixels";
    if (!input->read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, pixels) ||
        input->has_error())
        return first_line(input->geterror());
    std::vector<std::string> names, keys, values;
    for (int c = 0; c < spec.nchannels; ++c) {
        std::string name = spec.channel_name(c);
        names.push_back(name.empty() ? "channel" + std::to_string(c) : name);
    }
    for (const ParamValue& p : spec.extra_attribs)
        if (p.type() == TypeDesc::STRING) {
            keys.push_back(p.name().string());
            values.push_back(p.get_string());
        }
    out->width = spec.width;
    out->height = spec.height;
    out->channels = spec.nchannels;
    out->channel_names = copy_strings(names);
    out->format_name = copy_text(input->format_name());
    out->bits_per_sample = static_cast<int>(spec.format.size() * 8);
    out->float_data = spec.format.is_floating_point() ? 1 : 0;
    out->color_space = copy_text(spec.get_string_attribute("oiio:ColorSpace"));
    out->metadata_count = static_cast<int>(keys.size());
    out->metadata_keys = copy_strings(keys);
    out->metadata_values = copy_strings(values);
    // Count subimages (animation frames); capped because only "more than one" and small
    // counts matter to callers, and each seek parses a header.
    int count = 1;
    while (count < 100000 && input->seek_subimage(count, 0)) ++count;
    out->subimages = count;
    input->close();
    return "";
}

char* module_read_image(const char* path, void* context, GlintOiioPixelSink sink,
                        GlintOiioImage* out) {
    std::memset(out, 0, sizeof *out);
    try {
        const std::string problem = read_into(path, context, sink, out);
        if (problem.empty()) return nullptr;
        module_free_image(out);
        return copy_text(problem);
    } catch (const std::exception& e) {
        module_free_image(out);
        return copy_text(e.what());
    } catch (...) {
        module_free_image(out);
        return copy_text("unknown OpenImageIO failure");
    }
}

std::string write_frames(const char* path, const uint8_t* const* frames, int count, int w,
                         int h, int fps_milli, const char* const* keys,
                         const char* const* values, int metadata_count) {
    using namespace OIIO;
    std::unique_ptr<ImageOutput> out = ImageOutput::create("gif");
    if (!out) return "OpenImageIO has no gif writer: " + first_line(OIIO::geterror());
    // OIIO's GIF writer takes FramesPerSecond as a rational; 1/1000 steps suffice
    // because GIF itself keeps only 1/100 s.
    const int rate[2] = {fps_milli, 1000};
    std::vector<ImageSpec> specs(size_t(count), ImageSpec(w, h, 4, TypeDesc::UINT8));
    for (ImageSpec& spec : specs) {
        spec.alpha_channel = 3;
        spec.attribute("FramesPerSecond", TypeRational, rate);
        spec.attribute("gif:LoopCount", 0);  // 0 = loop forever
        spec.attribute("oiio:UnassociatedAlpha", 1);
        for (int i = 0; i < metadata_count; ++i) spec.attribute(keys[i], values[i]);
    }
    if (!out->open(path, count, specs.data())) return first_line(out->geterror());
    for (int i = 0; i < count; ++i) {
        if (i > 0 && !out->open(path, specs[size_t(i)], ImageOutput::AppendSubimage))
            return first_line(out->geterror());
        if (!out->write_image(TypeDesc::UINT8, frames[i])) return first_line(out->geterror());
    }
    if (!out->close()) return first_line(out->geterror());
    return "";
}

char* module_write_gif(const char* path, const uint8_t* const* frames, int count, int w,
                       int h, int fps_milli, const char* const* keys,
                       const char* const* values, int metadata_count) {
    try {
        const std::string problem =
            write_frames(path, frames, count, w, h, fps_milli, keys, values, metadata_count);
        return problem.empty() ? nullptr : copy_text(problem);
    } catch (const std::exception& e) {
        return copy_text(e.what());
    } catch (...) {
        return copy_text("unknown OpenImageIO failure");
    }
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const GlintOiioApi* glint_oiio_module(void) {
    static const std::string library = "OpenImageIO " OIIO_VERSION_STRING;
    static const GlintOiioApi api = {
        GLINT_OIIO_ABI_VERSION, sizeof(GlintOiioApi), library.c_str(),
        module_read_image,      module_free_image,    module_write_gif,
        module_free_text,
    };
    return &api;
}
