// Contained file access for glTF resources. Every byte the importer reads from disk goes
// through here: a URI may resolve only to a regular file inside the asset's own
// directory tree (no absolute paths, no "..", no symlink escapes, no devices or FIFOs,
// no URI schemes but data:). Data URIs are decoded with strict base64 validation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/status.h"

namespace glint::gltf {

// Reads the whole regular file at `path` if it is at most `max_bytes` long.
Result<std::vector<uint8_t>> read_regular_file(const std::string& path, uint64_t max_bytes);

class Resolver {
public:
    // `asset_path` is the .gltf/.glb file; its directory is the containment root.
    explicit Resolver(const std::string& asset_path);

    // Resolves and reads a relative URI reference (already known not to be data:).
    // Errors name the problem without the asset prefix (the caller adds context).
    Result<std::vector<uint8_t>> read_uri(const std::string& uri, uint64_t max_bytes) const;

    const std::string& root() const { return root_; }

private:
    std::string root_;  // canonical directory of the asset; empty if it cannot be resolved
};

bool is_data_uri(const std::string& uri);

// Decodes "data:[<mime>][;base64],<payload>". Only base64 payloads are accepted (glTF
// 2.0, 2.8 "URIs" requires base64 for embedded resources). Strict: characters outside
// the base64 alphabet, bad padding or a length not a multiple of 4 are errors.
Result<std::vector<uint8_t>> decode_data_uri(const std::string& uri, std::string* mime_type);

// RFC 3986 percent-decoding; error on malformed escapes or an encoded NUL.
Result<std::string> percent_decode(const std::string& text);

// Strict RFC 4648 base64 decoding (no whitespace, '=' padding only at the end).
Result<std::vector<uint8_t>> decode_base64_strict(const std::string& text);

}  // namespace glint::gltf
