// The GLB container (glTF 2.0, 4.4 "Binary glTF Layout"): a 12-byte header, a JSON
// chunk, then an optional BIN chunk. Every length is checked against the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/status.h"

namespace glint::gltf {

struct GlbChunks {
    std::string json;
    const uint8_t* bin = nullptr;  // points into the caller's file bytes
    uint64_t bin_size = 0;
    bool has_bin = false;
};

bool looks_like_glb(const std::vector<uint8_t>& bytes);

// Splits a GLB file into its chunks. `bytes` must outlive the result (bin points
// into it). Errors describe the container problem (wrong magic, version, lengths,
// chunk order, truncation).
Result<GlbChunks> parse_glb(const std::vector<uint8_t>& bytes, Diagnostics& diagnostics,
                            const std::string& asset);

}  // namespace glint::gltf
