// A float image with named channels, shared by the film, image I/O and diff.
// Pixels are interleaved, row 0 at the top, values linear unless a caller says otherwise.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace glint {

struct FloatImage {
    int width = 0;
    int height = 0;
    std::vector<std::string> channels;  // e.g. {"R","G","B","A"} or {"albedo.R", ...}
    std::vector<float> data;            // width * height * channels.size()

    FloatImage() = default;
    FloatImage(int w, int h, std::vector<std::string> names)
        : width(w), height(h), channels(std::move(names)),
          data(static_cast<size_t>(w) * static_cast<size_t>(h) * channels.size(), 0.0f) {}

    int channel_count() const { return static_cast<int>(channels.size()); }
    bool empty() const { return width <= 0 || height <= 0 || channels.empty(); }
    size_t index(int x, int y, int c) const {
        return (static_cast<size_t>(y) * static_cast<size_t>(width) +
                static_cast<size_t>(x)) * channels.size() + static_cast<size_t>(c);
    }
    float& at(int x, int y, int c) { return data[index(x, y, c)]; }
    float at(int x, int y, int c) const { return data[index(x, y, c)]; }
    // Index of a channel by name, or -1.
    int find_channel(const std::string& name) const {
        for (size_t i = 0; i < channels.size(); ++i)
            if (channels[i] == name) return static_cast<int>(i);
        return -1;
    }
};

}  // namespace glint
