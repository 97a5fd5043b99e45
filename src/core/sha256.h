// SHA-256 (FIPS 180-4, section 6.2) of byte buffers and files, written from the standard.
// Used for the source-asset hash in EXR metadata and thumbnail reports.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "glint/hash.h"  // sha256_hex, sha256_file_hex
#include "glint/status.h"

namespace glint {

// Incremental hasher: update() any number of times, then finish() once. On CPUs with
// the x86 SHA extensions (SHA-NI: Intel since Goldmont and Ice Lake, AMD since Zen) the
// compression runs on them, about 5x faster than the portable code (a 3.7 MB asset:
// 25 ms of every thumbnail, which hashes before it loads); `use_hardware` false keeps
// the portable code (tests compare the two). The digest is the same either way.
class Sha256 {
public:
    explicit Sha256(bool use_hardware = true);
    void update(const void* data, size_t size);
    // Pads the message (FIPS 180-4, 5.1.1) and returns the 32-byte digest. The hasher
    // must not be updated afterwards.
    std::array<uint8_t, 32> finish();

    // Whether this CPU has the SHA extensions (and this build can use them).
    static bool hardware_available();

private:
    // Compresses `count` consecutive 64-byte blocks into state_.
    void compress(const uint8_t* blocks, size_t count);

    bool hardware_ = false;
    std::array<uint32_t, 8> state_;
    std::array<uint8_t, 64> buffer_{};
    size_t buffered_ = 0;
    uint64_t total_bytes_ = 0;
};

// Lower-case hexadecimal digest (64 characters).
std::string to_hex(const std::array<uint8_t, 32>& digest);

}  // namespace glint
