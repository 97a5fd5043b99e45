// Reads an encoded image's format and declared dimensions straight from its first bytes
// (PNG IHDR, JPEG SOFn, WebP VP8/VP8L/VP8X, KTX2 identifier) so size limits can be
// checked before any decoder allocates pixel memory. No third-party code involved.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace glint {

enum class EncodedFormat { Unknown, Png, Jpeg, WebP, Ktx2 };

struct EncodedHeader {
    EncodedFormat format = EncodedFormat::Unknown;
    int width = 0;   // 0 when the header could not be read
    int height = 0;
    std::string problem;  // why the dimensions are missing; empty when they were read
};

// Sniffs the signature and, for PNG/JPEG/WebP, the declared dimensions. Never reads past
// `size` bytes.
EncodedHeader read_encoded_header(const uint8_t* data, size_t size);

}  // namespace glint
