// SHA-256 from FIPS 180-4: message schedule (6.2.2 step 1), compression (step 3),
// padding (5.1.1). Big-endian word order throughout, as the standard specifies.
#include "core/sha256.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <cpuid.h>
#include <immintrin.h>
#endif

namespace glint {
namespace {

// FIPS 180-4, 4.2.2: first 32 bits of the fractional parts of the cube roots of the
// first 64 primes.
constexpr uint32_t kRoundConstants[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
    0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
    0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
    0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
    0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
    0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
    0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
    0xc67178f2};

inline uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

// The portable compression of one block (6.2.2).
void compress_portable(std::array<uint32_t, 8>& state, const uint8_t* block) {
    // Message schedule W[0..63] (6.2.2 step 1), functions from 4.1.2.
    uint32_t w[64];
    for (int t = 0; t < 16; ++t) {
        w[t] = (uint32_t(block[4 * t]) << 24) | (uint32_t(block[4 * t + 1]) << 16) |
               (uint32_t(block[4 * t + 2]) << 8) | uint32_t(block[4 * t + 3]);
    }
    for (int t = 16; t < 64; ++t) {
        const uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
        const uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
        w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    // Compression rounds (6.2.2 steps 2-4).
    uint32_t a = state[0], b = state[1], c = state[2], d = state[3];
    uint32_t e = state[4], f = state[5], g = state[6], h = state[7];
    for (int t = 0; t < 64; ++t) {
        const uint32_t big_s1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
        const uint32_t ch = (e & f) ^ (~e & g);
        const uint32_t t1 = h + big_s1 + ch + kRoundConstants[t] + w[t];
        const uint32_t big_s0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
        const uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
        const uint32_t t2 = big_s0 + maj;
        h = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    state[0] += a;
    state[1] += b;
    state[2] += c;
    state[3] += d;
    state[4] += e;
    state[5] += f;
    state[6] += g;
    state[7] += h;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define GLINT_SHA_NI 1
// The same compression with the SHA extensions (Intel's instruction set reference):
// SHA256RNDS2 performs two rounds on the state held as ABEF and CDGH, with the two
// W + K words in the low half of its third operand; SHA256MSG1 and SHA256MSG2 compute
// the message schedule's sigma0 and sigma1 terms four words at a time.
__attribute__((target("sha,sse4.1,ssse3"))) void compress_sha_ni(uint32_t* state,
                                                                  const uint8_t* blocks,
                                                                  size_t count) {
    // Big-endian words: reverse the bytes of each 32-bit lane.
    const __m128i byte_swap = _mm_set_epi64x(0x0c0d0e0f08090a0bLL, 0x0405060700010203LL);
    // state = a..h. ABEF holds lanes 0..3 = (f, e, b, a), CDGH (h, g, d, c).
    const __m128i badc = _mm_shuffle_epi32(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(state)), 0xB1);
    const __m128i hgfe = _mm_shuffle_epi32(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(state + 4)), 0x1B);
    __m128i abef = _mm_alignr_epi8(badc, hgfe, 8);
    __m128i cdgh = _mm_blend_epi16(hgfe, badc, 0xF0);
    for (size_t block = 0; block < count; ++block, blocks += 64) {
        const __m128i abef_in = abef, cdgh_in = cdgh;
        __m128i m[4];  // W[4j .. 4j + 3] of the last four groups j, in m[j % 4]
        for (int j = 0; j < 16; ++j) {
            __m128i& w = m[j % 4];
            if (j < 4) {
                w = _mm_shuffle_epi8(
                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(blocks + 16 * j)),
                    byte_swap);
            } else {
                // W[t] = sigma1(W[t-2]) + W[t-7] + sigma0(W[t-15]) + W[t-16] for
                // t = 4j .. 4j+3: MSG1 gives W[t-16] + sigma0(W[t-15]), the alignment
                // adds W[t-7], MSG2 the sigma1 terms (the last two from its own words).
                const __m128i w4 = m[(j + 3) % 4];  // W[t-4 .. t-1]
                const __m128i w8 = m[(j + 2) % 4];  // W[t-8 .. t-5]
                __m128i t = _mm_sha256msg1_epu32(w, m[(j + 1) % 4]);
                t = _mm_add_epi32(t, _mm_alignr_epi8(w4, w8, 4));
                w = _mm_sha256msg2_epu32(t, w4);
            }
            __m128i wk = _mm_add_epi32(
                w, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kRoundConstants + 4 * j)));
            cdgh = _mm_sha256rnds2_epu32(cdgh, abef, wk);  // rounds 4j, 4j + 1: new ABEF
            wk = _mm_shuffle_epi32(wk, 0x0E);
            abef = _mm_sha256rnds2_epu32(abef, cdgh, wk);  // rounds 4j + 2, 4j + 3
        }
        abef = _mm_add_epi32(abef, abef_in);
        cdgh = _mm_add_epi32(cdgh, cdgh_in);
    }
    const __m128i abef_r = _mm_shuffle_epi32(abef, 0x1B);  // a b e f
    const __m128i cdgh_r = _mm_shuffle_epi32(cdgh, 0xB1);  // g h c d
    _mm_storeu_si128(reinterpret_cast<__m128i*>(state), _mm_blend_epi16(abef_r, cdgh_r, 0xF0));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(state + 4), _mm_alignr_epi8(cdgh_r, abef_r, 8));
}
#endif

}  // namespace

bool Sha256::hardware_available() {
#if defined(GLINT_SHA_NI)
    // CPUID (Intel SDM vol. 2A, "CPUID"): leaf 7 subleaf 0 EBX bit 29 is SHA; leaf 1
    // ECX bits 19 and 9 are SSE4.1 and SSSE3. Read directly: clang's
    // __builtin_cpu_supports knows no "sha".
    static const bool available = [] {
        unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
        if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return false;
        const bool sse = ((ecx >> 19) & 1u) != 0 && ((ecx >> 9) & 1u) != 0;
        if (!__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx)) return false;
        return sse && ((ebx >> 29) & 1u) != 0;
    }();
    return available;
#else
    return false;
#endif
}

Sha256::Sha256(bool use_hardware)
    : hardware_(use_hardware && hardware_available()),
      // FIPS 180-4, 5.3.3: initial hash value H(0).
      state_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
             0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19} {}

void Sha256::compress(const uint8_t* blocks, size_t count) {
#if defined(GLINT_SHA_NI)
    if (hardware_) {
        compress_sha_ni(state_.data(), blocks, count);
        return;
    }
#endif
    for (size_t i = 0; i < count; ++i) compress_portable(state_, blocks + 64 * i);
}

void Sha256::update(const void* data, size_t size) {
    const auto* bytes = static_cast<const uint8_t*>(data);
    total_bytes_ += size;
    // Top up a partial block first; whole blocks are compressed where they lie.
    if (buffered_ > 0) {
        const size_t take = std::min(size, buffer_.size() - buffered_);
        std::memcpy(buffer_.data() + buffered_, bytes, take);
        buffered_ += take;
        bytes += take;
        size -= take;
        if (buffered_ < buffer_.size()) return;
        compress(buffer_.data(), 1);
        buffered_ = 0;
    }
    const size_t whole = size / buffer_.size();
    if (whole > 0) compress(bytes, whole);
    bytes += whole * buffer_.size();
    size -= whole * buffer_.size();
    if (size > 0) std::memcpy(buffer_.data(), bytes, size);
    buffered_ = size;
}

std::array<uint8_t, 32> Sha256::finish() {
    // Padding (5.1.1): a 1 bit, zeros up to 56 mod 64 bytes, then the 64-bit
    // big-endian message length in bits.
    const uint64_t bit_length = total_bytes_ * 8;
    const uint8_t one = 0x80;
    update(&one, 1);
    const uint8_t zero = 0;
    while (buffered_ != 56) update(&zero, 1);
    uint8_t length_bytes[8];
    for (int i = 0; i < 8; ++i)
        length_bytes[i] = static_cast<uint8_t>(bit_length >> (56 - 8 * i));
    update(length_bytes, 8);

    std::array<uint8_t, 32> digest{};
    for (int i = 0; i < 8; ++i) {
        digest[4 * i] = static_cast<uint8_t>(state_[i] >> 24);
        digest[4 * i + 1] = static_cast<uint8_t>(state_[i] >> 16);
        digest[4 * i + 2] = static_cast<uint8_t>(state_[i] >> 8);
        digest[4 * i + 3] = static_cast<uint8_t>(state_[i]);
    }
    return digest;
}

std::string to_hex(const std::array<uint8_t, 32>& digest) {
    static const char kDigits[] = "0123456789abcdef";
    std::string out;
    out.reserve(64);
    for (uint8_t byte : digest) {
        out.push_back(kDigits[byte >> 4]);
        out.push_back(kDigits[byte & 15]);
    }
    return out;
}

std::string sha256_hex(const void* data, size_t size) {
    Sha256 hasher;
    hasher.update(data, size);
    return to_hex(hasher.finish());
}

Result<std::string> sha256_file_hex(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) return Error{path + ": cannot open for hashing"};
    Sha256 hasher;
    std::vector<uint8_t> chunk(1 << 16);
    size_t got = 0;
    while ((got = std::fread(chunk.data(), 1, chunk.size(), file)) > 0)
        hasher.update(chunk.data(), got);
    const bool failed = std::ferror(file) != 0;
    std::fclose(file);
    if (failed) return Error{path + ": read error while hashing"};
    return to_hex(hasher.finish());
}

}  // namespace glint
