// GLB container parsing with every length checked; see glb.h.
#include "gltf/glb.h"

#include <cstring>

namespace glint::gltf {

namespace {

constexpr uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

uint32_t read_u32(const uint8_t* p) {
    return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
           static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

bool looks_like_glb(const std::vector<uint8_t>& bytes) {
    return bytes.size() >= 4 && read_u32(bytes.data()) == kMagic;
}

Result<GlbChunks> parse_glb(const std::vector<uint8_t>& bytes, Diagnostics& diagnostics,
                            const std::string& asset) {
    const uint64_t size = bytes.size();
    if (size < 12) return Error{"GLB file is truncated: " + std::to_string(size) +
                                " bytes, shorter than the 12-byte header"};
    const uint8_t* p = bytes.data();
    if (read_u32(p) != kMagic) return Error{"not a GLB file (wrong magic)"};
    const uint32_t version = read_u32(p + 4);
    if (version != 2)
        return Error{"GLB version " + std::to_string(version) + " is not supported (glTF 2.0 "
                     "requires version 2)"};
    const uint64_t length = read_u32(p + 8);
    if (length > size)
        return Error{"GLB file is truncated: header says " + std::to_string(length) +
                     " bytes, file has " + std::to_string(size)};
    if (length < size)
        diagnostics.warn(asset + ": GLB header length " + std::to_string(length) +
                         " is shorter than the file (" + std::to_string(size) +
                         " bytes); trailing bytes ignored");

    GlbChunks out;
    uint64_t offset = 12;
    int chunk_index = 0;
    while (offset < length) {
        if (length - offset < 8)
            return Error{"GLB chunk " + std::to_string(chunk_index) + " header is truncated"};
        const uint64_t chunk_length = read_u32(p + offset);
        const uint32_t chunk_type = read_u32(p + offset + 4);
        offset += 8;
        if (chunk_length > length - offset)
            return Error{"GLB chunk " + std::to_string(chunk_index) + " length " +
                         std::to_string(chunk_length) + " runs past the end of the file"};
        if (chunk_index == 0) {
            if (chunk_type != kChunkJson)
                return Error{"GLB first chunk is not JSON (chunks out of order)"};
            out.json.assign(reinterpret_cast<const char*>(p + offset),
                            static_cast<size_t>(chunk_length));
        } else if (chunk_type == kChunkBin) {
            if (chunk_index != 1)
                return Error{"GLB BIN chunk must be the second chunk"};
            out.bin = p + offset;
            out.bin_size = chunk_length;
            out.has_bin = true;
        } else if (chunk_type == kChunkJson) {
            return Error{"GLB has a second JSON chunk"};
        }
        // glTF 2.0 4.4.3.1: unknown chunk types are ignored.
        offset += chunk_length;
        ++chunk_index;
    }
    if (chunk_index == 0) return Error{"GLB has no JSON chunk"};
    return out;
}

}  // namespace glint::gltf
