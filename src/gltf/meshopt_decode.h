// EXT_meshopt_compression bufferView decoding through libmeshoptimizer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/status.h"

namespace glint::gltf {

struct MeshoptView {
    uint64_t count = 0;
    uint64_t stride = 0;
    std::string mode;    // ATTRIBUTES, TRIANGLES, INDICES
    std::string filter;  // NONE (empty), OCTAHEDRAL, QUATERNION, EXPONENTIAL
};

// Decodes `size` compressed bytes into count * stride bytes.
Result<std::vector<uint8_t>> decode_meshopt(const uint8_t* data, uint64_t size,
                                            const MeshoptView& view);

}  // namespace glint::gltf
