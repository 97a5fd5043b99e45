// Content hashes for tools: SHA-256 (FIPS 180-4) of buffers and files, as lower-case hex.
// Used for the source-asset hash in image metadata and thumbnail reports.
#pragma once

#include <cstddef>
#include <string>

#include "glint/status.h"

namespace glint {

// Hex digest (64 characters) of a byte buffer.
std::string sha256_hex(const void* data, size_t size);
inline std::string sha256_hex(const std::string& bytes) {
    return sha256_hex(bytes.data(), bytes.size());
}

// Hex digest of a file's contents, read in chunks. Error: the file cannot be opened or
// read (message names the path).
Result<std::string> sha256_file_hex(const std::string& path);

}  // namespace glint
