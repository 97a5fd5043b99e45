// KHR_draco_mesh_compression decoding through libdraco.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "glint/status.h"
#include "gltf/accessor.h"

namespace glint::gltf {

struct DracoPrimitive {
    std::map<std::string, std::vector<float>> attributes;  // semantic -> count * comps
    std::vector<uint32_t> indices;
};

// Decodes a Draco mesh. `ids` maps glTF semantics to Draco attribute ids; `accessors`
// gives each semantic's accessor (for component counts and normalization).
Result<DracoPrimitive> decode_draco(const uint8_t* data, uint64_t size,
                                    const std::map<std::string, int>& ids,
                                    const std::map<std::string, const AccessorInfo*>& accessors);

}  // namespace glint::gltf
