// decode_images(): glTF texture bytes -> RGBA8 pixels with glint's native codecs
// (libpng, libjpeg-turbo, libwebp; io/codecs.h), from memory, after the declared sizes
// have passed the limits. Runs per image in parallel with TBB; each task owns its image
// and its warning, which are merged in image order, so the outcome never depends on
// scheduling.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <filesystem>

#include "glint/image_io.h"
#include "io/codecs.h"
#include "io/image_header.h"

namespace glint {
namespace {

const char* kConsequence = "; material falls back to its factors";

std::string image_context(const std::string& asset, size_t index, const Image& image) {
    return asset + ": images[" + std::to_string(index) + "] (\"" + image.name + "\", " +
           (image.source.empty() ? std::string("no source") : image.source) + "): ";
}

// Decodes one image whose header passed the limits with the native codec for its
// format, straight into its final RGBA8 buffer. Returns "" on success or the problem.
std::string decode_one(Image& image, const EncodedHeader& header, int scale_denominator) {
    Rgba8Image out;
    const uint8_t* data = image.encoded.data();
    const size_t size = image.encoded.size();
    std::string problem;
    switch (header.format) {
        case EncodedFormat::Png:
            problem = decode_png_rgba8(data, size, header.width, header.height, out,
                                       scale_denominator);
            break;
        case EncodedFormat::Jpeg:
            problem = decode_jpeg_rgba8(data, size, header.width, header.height, out,
                                        scale_denominator);
            break;
        case EncodedFormat::WebP:
            problem = decode_webp_rgba8(data, size, header.width, header.height, out,
                                        scale_denominator);
            break;
        default: return "no decoder for this format";
    }
    if (!problem.empty()) return problem;
    image.width = out.width;
    image.height = out.height;
    image.source_channels = out.source_channels;
    image.pixels = std::move(out.pixels);
    return "";
}

// Runs decode_one, turning any escaped exception into a problem text: no exception may
// leave this module (STYLE 6).
std::string decode_guarded(Image& image, const EncodedHeader& header, int scale_denominator) {
    try {
        return decode_one(image, header, scale_denominator);
    } catch (const std::exception& e) {
        return std::string("decoder failure: ") + e.what();
    } catch (...) {
        return "decoder failure";
    }
}

std::string unsupported_problem(const Image& image, const EncodedHeader& header) {
    if (header.format == EncodedFormat::Ktx2 || image.mime_type == "image/ktx2")
        return "KTX2 / Basis Universal image (KHR_texture_basisu) cannot be decoded: "
               "glint has no KTX2 reader and bundles no Basis Universal transcoder";
    const std::string mime = image.mime_type.empty() ? "none declared" : image.mime_type;
    return "unsupported image format (mime type " + mime +
           ", " + header.problem + "); glint decodes image/png, image/jpeg (glTF 2.0, "
           "3.8.2) and image/webp (EXT_texture_webp)";
}

}  // namespace

int texture_scale_denominator(int w, int h, uint32_t min_texture_side) {
    if (min_texture_side == 0) return 1;
    const int side = std::max(w, h);
    int d = 1;
    while (d < 8 && scaled_side(side, 2 * d) >= static_cast<int64_t>(min_texture_side)) d *= 2;
    return d;
}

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
    std::vector<int> scale(count, 1);  // scale denominators (min_texture_side)
    // Images the renderer samples (ImageDecodeOptions::only_rendered_images).
    std::vector<char> rendered(count, options.only_rendered_images ? 0 : 1);
    if (options.only_rendered_images) {
        auto mark = [&](const TextureRef& ref) {
            if (ref.texture < 0 || ref.texture >= static_cast<int32_t>(scene.textures.size()))
                return;
            const int32_t image = scene.textures[static_cast<size_t>(ref.texture)].image;
            if (image >= 0 && static_cast<size_t>(image) < count)
                rendered[static_cast<size_t>(image)] = 1;
        };
        // Only the materials some primitive uses: a KHR_materials_variants asset lists
        // every variant's materials, and the ones not selected are never sampled.
        std::vector<char> used(scene.materials.size(), 0);
        for (const Mesh& mesh : scene.meshes)
            for (const Primitive& p : mesh.primitives)
                if (p.material >= 0 && static_cast<size_t>(p.material) < used.size())
                    used[static_cast<size_t>(p.material)] = 1;
        for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
            if (!used[mi]) continue;
            const Material& m = scene.materials[mi];
            mark(m.base_color_texture);
            mark(m.metallic_roughness_texture);
            mark(m.normal_texture);
            mark(m.emissive_texture);
            mark(m.specular_texture);
            mark(m.specular_color_texture);
            mark(m.clearcoat_texture);
            mark(m.clearcoat_roughness_texture);
            mark(m.clearcoat_normal_texture);
            mark(m.transmission_texture);
            mark(m.diffuse_transmission_texture);
            mark(m.diffuse_transmission_color_texture);
            mark(m.sheen_color_texture);
            mark(m.sheen_roughness_texture);
            mark(m.anisotropy_texture);
            mark(m.iridescence_texture);
            mark(m.iridescence_thickness_texture);
        }
    }

    // Phase 1, in image order: formats and declared sizes against the per-image limit
    // and the scene budget, before any pixel memory exists.
    uint64_t budget_used = 0;
    for (size_t i = 0; i < count; ++i) {
        const Image& image = scene.images[i];
        if (image.encoded.empty() || !rendered[i]) continue;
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
        // The budget counts the declared size even for an image decoded smaller
        // (min_texture_side): a progressive JPEG's coefficients take full-size memory at
        // any scale, and a PNG is reduced only when it turns out to have no alpha.
        if (pixels > options.max_total_texture_pixels - budget_used) {
            problems[i] = "declared size " + dims + " would exceed the total texture "
                          "budget of " + std::to_string(options.max_total_texture_pixels) +
                          " pixels (" + std::to_string(budget_used) + " already used)";
            continue;
        }
        budget_used += pixels;
        if (h.format == EncodedFormat::Jpeg || h.format == EncodedFormat::Png ||
            h.format == EncodedFormat::WebP)
            scale[i] = texture_scale_denominator(h.width, h.height, options.min_texture_side);
        to_decode[i] = 1;
    }

    // Phase 2, in parallel: decode. Each task touches only its own image and problem.
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
        if (to_decode[i]) problems[i] = decode_guarded(scene.images[i], headers[i], scale[i]);
    });

    // Phase 3, in image order: release bytes, mark failures, report.
    for (size_t i = 0; i < count; ++i) {
        Image& image = scene.images[i];
        if (!rendered[i]) continue;  // not sampled: stays encoded (diff compares the bytes)
        if (image.encoded.empty() && !to_decode[i] && problems[i].empty()) continue;
        std::vector<uint8_t>().swap(image.encoded);
        if (problems[i].empty()) continue;
        image.pixels.clear();
        image.decode_failed = true;
        diagnostics.warn(image_context(asset, i, image) + problems[i] + kConsequence);
    }
}

}  // namespace glint
