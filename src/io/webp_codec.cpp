// WebP through libwebp, from memory: features first (animation is refused, sizes
// compared with the header check), then WebPDecode into the caller's RGBA8 buffer
// (MODE_RGBA: straight alpha). libwebp reports failures as status codes, never aborts.
#include <webp/decode.h>

#include "io/codecs.h"
#include "io/pixel_buffer.h"

namespace glint {
namespace {

std::string status_text(VP8StatusCode status) {
    switch (status) {
        case VP8_STATUS_OUT_OF_MEMORY: return "libwebp ran out of memory";
        case VP8_STATUS_INVALID_PARAM: return "libwebp rejected the decode parameters";
        case VP8_STATUS_BITSTREAM_ERROR: return "corrupt WebP bitstream";
        case VP8_STATUS_UNSUPPORTED_FEATURE: return "WebP feature not supported by libwebp";
        case VP8_STATUS_NOT_ENOUGH_DATA: return "WebP data ends early";
        default: return "libwebp status " + std::to_string(int(status));
    }
}

// Decodes into `out` (allocated here), at 1 / scale_denominator of the size when the
// image has no alpha. Returns "" or the problem.
std::string webp_decode(const uint8_t* data, size_t size, int expect_w, int expect_h,
                        bool check_size, int scale_denominator, Rgba8Image& out) {
    WebPDecoderConfig config;
    if (!WebPInitDecoderConfig(&config)) return "libwebp version mismatch";
    const VP8StatusCode features = WebPGetFeatures(data, size, &config.input);
    if (features != VP8_STATUS_OK) return "corrupt image data: " + status_text(features);
    const WebPBitstreamFeatures& f = config.input;
    if (f.has_animation)
        return "animated WebP (ANIM/ANMF frames) is not supported; glint decodes still "
               "WebP images only";
    if (check_size && (f.width != expect_w || f.height != expect_h))
        return "decoder reports " + std::to_string(f.width) + "x" + std::to_string(f.height) +
               " but the header declares " + std::to_string(expect_w) + "x" +
               std::to_string(expect_h);
    if (f.width <= 0 || f.height <= 0) return "corrupt image data: WebP has no pixels";
    // libwebp's rescaler averages the decoded pixels over each output pixel's area while
    // it decodes (less memory, and no full-size buffer). As for PNG, an image with alpha
    // keeps its size: averaged coverage would move an alpha-MASK cutoff's edges.
    int out_w = f.width, out_h = f.height;
    if (scale_denominator > 1 && !f.has_alpha) {
        out_w = scaled_side(f.width, scale_denominator);
        out_h = scaled_side(f.height, scale_denominator);
        config.options.use_scaling = 1;
        config.options.scaled_width = out_w;
        config.options.scaled_height = out_h;
    }
    std::vector<uint8_t> pixels;
    resize_pixel_buffer(pixels, size_t(out_w) * size_t(out_h) * 4);
    config.output.colorspace = MODE_RGBA;
    config.output.is_external_memory = 1;
    config.output.u.RGBA.rgba = pixels.data();
    config.output.u.RGBA.stride = out_w * 4;
    config.output.u.RGBA.size = pixels.size();
    const VP8StatusCode status = WebPDecode(data, size, &config);
    WebPFreeDecBuffer(&config.output);  // external memory: frees nothing of ours
    if (status != VP8_STATUS_OK)
        return "truncated or corrupt image data: " + status_text(status);
    out.width = out_w;
    out.height = out_h;
    out.source_channels = f.has_alpha ? 4 : 3;
    out.pixels = std::move(pixels);
    return "";
}

}  // namespace

std::string decode_webp_rgba8(const uint8_t* data, size_t size, int expect_w, int expect_h,
                              Rgba8Image& out, int scale_denominator) {
    if (std::string problem = scale_denominator_problem("WebP", scale_denominator);
        !problem.empty())
        return problem;
    return webp_decode(data, size, expect_w, expect_h, true, scale_denominator, out);
}

std::string read_webp_file(const uint8_t* data, size_t size, FloatImage& out,
                           ImageFileInfo& info) {
    Rgba8Image rgba;
    const std::string problem = webp_decode(data, size, 0, 0, false, 1, rgba);
    if (!problem.empty()) return problem;
    rgba8_to_float_image(rgba, rgba.source_channels == 4
                                   ? std::vector<std::string>{"R", "G", "B", "A"}
                                   : std::vector<std::string>{"R", "G", "B"},
                         "webp", out, info);
    return "";
}

}  // namespace glint
