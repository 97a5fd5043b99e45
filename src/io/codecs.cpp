// Helpers shared by the native codecs (codecs.h).
#include "io/codecs.h"

#include <utility>

namespace glint {

void rgba8_to_float_image(const Rgba8Image& rgba, std::vector<std::string> channels,
                          const char* format, FloatImage& out, ImageFileInfo& info) {
    FloatImage image;
    image.width = rgba.width;
    image.height = rgba.height;
    image.channels = std::move(channels);
    const size_t nc = image.channels.size();
    const size_t count = size_t(rgba.width) * size_t(rgba.height);
    image.data.resize(count * nc);
    for (size_t i = 0; i < count; ++i)
        for (size_t c = 0; c < nc; ++c)
            image.data[i * nc + c] = float(rgba.pixels[i * 4 + c]) / 255.0f;
    info = ImageFileInfo{};
    info.format = format;
    info.bits_per_sample = 8;
    info.display_encoded = true;
    info.color_space = "sRGB";
    out = std::move(image);
}

}  // namespace glint
