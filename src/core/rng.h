// Random numbers for the renderer: PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast
// Space-Efficient Statistically Good Algorithms for Random Number Generation") and integer
// hashes used to seed per pixel / sample / dimension. Everything here is deterministic:
// the same inputs always give the same numbers, whatever thread runs them.
#pragma once

#include <cstdint>

namespace glint {

// ---------------------------------------------------------------------------------------
// Integer mixers

// 32-bit avalanche mixer ("lowbias32" constants found by C. Wellons' hash prospector;
// bias ~0.17, i.e. nearly every input bit flips every output bit with probability 1/2).
inline uint32_t mix32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// 64-bit finaliser of SplitMix64 (Steele, Lea, Flood 2014), a bijection on 64 bits.
inline uint64_t mix64(uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ull;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebull;
    x ^= x >> 31;
    return x;
}

// Hash of up to four 32-bit words into 32 bits. Words are folded one at a time through
// the 64-bit mixer so that (a, b) and (b, a) hash differently.
inline uint32_t hash_u32(uint32_t a, uint32_t b = 0, uint32_t c = 0, uint32_t d = 0) {
    uint64_t h = mix64((static_cast<uint64_t>(a) << 32) ^ b ^ 0x9e3779b97f4a7c15ull);
    h = mix64(h ^ ((static_cast<uint64_t>(c) << 32) | d));
    return static_cast<uint32_t>(h >> 32);
}

// Same, 64-bit result.
inline uint64_t hash_u64(uint32_t a, uint32_t b = 0, uint32_t c = 0, uint32_t d = 0) {
    uint64_t h = mix64((static_cast<uint64_t>(a) << 32) ^ b ^ 0x9e3779b97f4a7c15ull);
    return mix64(h ^ ((static_cast<uint64_t>(c) << 32) | d));
}

// Maps 32 random bits to a float in [0, 1): the top 24 bits are exactly representable, so
// the result is never rounded up to 1.
inline float bits_to_unit_float(uint32_t bits) {
    return static_cast<float>(bits >> 8) * 0x1p-24f;
}

// ---------------------------------------------------------------------------------------
// PCG32: 64-bit LCG state, XSH-RR output permutation, 2^64 period per stream.

class Pcg32 {
public:
    Pcg32() { seed(0x853c49e6748fea9bull, 0xda3e39cb94b95bdbull); }
    Pcg32(uint64_t init_state, uint64_t stream = 0xda3e39cb94b95bdbull) {
        seed(init_state, stream);
    }

    // Initialisation sequence of the PCG reference: any (state, stream) pair is valid.
    void seed(uint64_t init_state, uint64_t stream) {
        state_ = 0;
        inc_ = (stream << 1u) | 1u;  // the increment must be odd
        next_u32();
        state_ += init_state;
        next_u32();
    }

    uint32_t next_u32() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((0u - rot) & 31u));
    }

    // Uniform float in [0, 1).
    float next_float() { return bits_to_unit_float(next_u32()); }

private:
    uint64_t state_ = 0;
    uint64_t inc_ = 1;
};

}  // namespace glint
