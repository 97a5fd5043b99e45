// decode_images(): glTF texture bytes -> RGBA8 pixels through OpenImageIO, reading from
// memory (Filesystem::IOMemReader), after the declared sizes have passed the limits.
// Runs per image in parallel with TBB; each task owns its image and its warning, which
// are merged in image order, so the outcome never depends on scheduling.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <memory>

#include "glint/image_io.h"
#include "io/image_header.h"

namespace glint {
namespace {

const char* kConsequence = "; material falls back to its factors";

std::string image_context(const std::string& asset, size_t index, const Image& image) {
    return asset + ": images[" + std::to_string(index) + "] (\"" + image.name + "\", " +
           (image.source.empty() ? std::string("no source") : image.source) + "): ";
}

std::string first_line(const std::string& text) {
    const size_t end = text.find('\n');
    return end == std::string::npos ? text : text.substr(0, end);
}

// Decodes one image whose header passed the limits. Returns "" on success or the
// problem text.
std::string decode_one(Image& image, const EncodedHeader& header) {
    using namespace OIIO;
    Filesystem::IOMemReader reader(image.encoded.data(), image.encoded.size());
    std::unique_ptr<ImageInput> input =
        ImageInput::create(oiio_format_name(header.format), false, nullptr, &reader);
    if (!input) return "OpenImageIO has no " + std::string(oiio_format_name(header.format)) +
                       " reader: " + first_line(OIIO::geterror());
    // Keep alpha straight: glTF texels are unassociated (glTF 2.0, 3.9.2 base colour
    // alpha is coverage), and OIIO would premultiply PNG and WebP alpha by default.
    ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    void* proxy = &reader;
    config.attribute("oiio:ioproxy", TypeDesc::PTR, &proxy);
    ImageSpec spec;
    if (!input->open("memory", spec, config))
        return "corrupt image data: " + first_line(input->geterror());
    if (spec.width != header.width || spec.height != header.height)
        return "decoder reports " + std::to_string(spec.width) + "x" +
               std::to_string(spec.height) + " but the header declares " +
               std::to_string(header.width) + "x" + std::to_string(header.height);
    const int channels = spec.nchannels;
    if (channels < 1) return "image has no channels";
    const size_t pixel_count = size_t(spec.width) * size_t(spec.height);
    std::vector<uint8_t> raw(pixel_count * size_t(channels));
    // UINT8 conversion rescales 16-bit samples (v * 255 / 65535, rounded).
    const bool read_ok = input->read_image(0, 0, 0, channels, TypeDesc::UINT8, raw.data());
    // libjpeg reports a truncated stream as a warning and returns gray filler; OIIO
    // records it as an error while returning success, so has_error() decides.
    if (!read_ok || input->has_error())
        return "truncated or corrupt image data: " + first_line(input->geterror());
    input->close();

    // Expand to RGBA: 1 = gray, 2 = gray + alpha, 3 = RGB, 4+ = RGBA (extra dropped).
    std::vector<uint8_t> rgba(pixel_count * 4);
    for (size_t i = 0; i < pixel_count; ++i) {
        const uint8_t* s = raw.data() + i * size_t(channels);
        uint8_t* d = rgba.data() + i * 4;
        if (channels <= 2) {
            d[0] = d[1] = d[2] = s[0];
            d[3] = channels == 2 ? s[1] : 255;
        } else {
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
            d[3] = channels >= 4 ? s[3] : 255;
        }
    }
    image.width = spec.width;
    image.height = spec.height;
    image.source_channels = channels;
    image.pixels = std::move(rgba);
    return "";
}

// Runs decode_one, turning any escaped exception into a problem text: no exception may
// leave this module (STYLE 6).
std::string decode_guarded(Image& image, const EncodedHeader& header) {
    try {
        return decode_one(image, header);
    } catch (const std::exception& e) {
        return std::string("decoder failure: ") + e.what();
    } catch (...) {
        return "decoder failure";
    }
}

std::string unsupported_problem(const Image& image, const EncodedHeader& header) {
    if (header.format == EncodedFormat::Ktx2 || image.mime_type == "image/ktx2")
        return "KTX2 / Basis Universal image (KHR_texture_basisu) cannot be decoded: "
               "Debian's OpenImageIO 2.4 has no KTX2 reader and glint bundles no "
               "transcoder";
    const std::string mime = image.mime_type.empty() ? "none declared" : image.mime_type;
    return "unsupported image format (mime type " + mime +
           ", " + header.problem + "); glint decodes image/png, image/jpeg (glTF 2.0, "
           "3.8.2) and image/webp (EXT_texture_webp)";
}

}  // namespace

void decode_images(Scene& scene, const ImageDecodeOptions& options,
                   Diagnostics& diagnostics) {
    const std::string asset =
        scene.source_path.empty()
            ? std::string("<memory>")
            : std::filesystem::path(scene.source_path).filename().string();
    const size_t count = scene.images.size();
    std::vector<EncodedHeader> headers(count);
    std::vector<std::string> problems(count);
    std::vector<char> to_decode(count, 0);

    // Phase 1, in image order: formats and declared sizes against the per-image limit
    // and the scene budget, before any pixel memory exists.
    uint64_t budget_used = 0;
    for (size_t i = 0; i < count; ++i) {
        const Image& image = scene.images[i];
        if (image.encoded.empty()) continue;
        headers[i] = read_encoded_header(image.encoded.data(), image.encoded.size());
        const EncodedHeader& h = headers[i];
        if (h.format == EncodedFormat::Unknown || h.format == EncodedFormat::Ktx2) {
            problems[i] = unsupported_problem(image, h);
            continue;
        }
        if (!h.problem.empty()) {
            problems[i] = "corrupt image header: " + h.problem;
            continue;
        }
        const uint64_t pixels = uint64_t(h.width) * uint64_t(h.height);
        const std::string dims = std::to_string(h.width) + "x" + std::to_string(h.height);
        if (pixels > options.max_texture_pixels) {
            problems[i] = "declared size " + dims + " exceeds the limit of " +
                          std::to_string(options.max_texture_pixels) + " pixels per image";
            continue;
        }
        if (pixels > options.max_total_texture_pixels - budget_used) {
            problems[i] = "declared size " + dims + " would exceed the total texture "
                          "budget of " + std::to_string(options.max_total_texture_pixels) +
                          " pixels (" + std::to_string(budget_used) + " already used)";
            continue;
        }
        budget_used += pixels;
        to_decode[i] = 1;
    }

    // Phase 2, in parallel: decode. Each task touches only its own image and problem.
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
        if (to_decode[i]) problems[i] = decode_guarded(scene.images[i], headers[i]);
    });

    // Phase 3, in image order: release bytes, mark failures, report.
    for (size_t i = 0; i < count; ++i) {
        Image& image = scene.images[i];
        if (image.encoded.empty() && !to_decode[i] && problems[i].empty()) continue;
        std::vector<uint8_t>().swap(image.encoded);
        if (problems[i].empty()) continue;
        image.pixels.clear();
        image.decode_failed = true;
        diagnostics.warn(image_context(asset, i, image) + problems[i] + kConsequence);
    }
}

}  // namespace glint
