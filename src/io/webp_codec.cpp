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

// Decodes into `out` (allocated here). Returns "" or the problem.
std::string webp_decode(const uint8_t* data, size_t size, int expect_w, int expect_h,
                        bool check_size, Rgba8Image& out) {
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
    std::vector<uint8_t> pixels;
    resize_pixel_buffer(pixels, size_t(f.width) * size_t(f.height) * 4);
    config.output.colorspace = MODE_RGBA;
    config.output.is_external_memory = 1;
    config.output.u.RGBA.rgba = pixels.data();
    config.output.u.RGBA.stride = f.width * 4;
    config.output.u.RGBA.size = pixels.size();
    const VP8StatusCode status = WebPDecode(data, size, &config);
    WebPFreeDecBuffer(&config.output);  // external memory: frees nothing of ours
    if (status != VP8_STATUS_OK)
        return "truncated or corrupt image data: " + status_text(status);
    out.width = f.width;
    out.height = f.height;
    out.source_channels = f.has_alpha ? 4 : 3;
    out.pixels = std::move(pixels);
    return "";
}

}  // namespace

std::string decode_webp_rgba8(const uint8_t* data, size_t size, int expect_w, int expect_h,
                              Rgba8Image& out) {
    return webp_decode(data, size, expect_w, expect_h, true, out);
}

std::string read_webp_file(const uint8_t* data, size_t size, FloatImage& out,
                           ImageFileInfo& info) {
    Rgba8Image rgba;
    const std::string problem = webp_decode(data, size, 0, 0, false, rgba);
    if (!problem.empty()) return problem;
    rgba8_to_float_image(rgba, rgba.source_channels == 4
                                   ? std::vector<std::string>{"R", "G", "B", "A"}
                                   : std::vector<std::string>{"R", "G", "B"},
                         "webp", out, info);
    return "";
}

}  // namespace glint
