// Header sniffing for the texture decoder: signatures and declared sizes of PNG
// (PNG spec 5.2, 11.2.2), JPEG (ITU T.81, B.2.2), WebP (RFC 9649, sections 2.5-2.7) and
// KTX2 (KTX File Format 2.0, section 3.1). Only fixed-offset fields are read.
#include "io/image_header.h"

#include <cstring>

namespace glint {
namespace {

uint32_t be16(const uint8_t* p) { return (uint32_t(p[0]) << 8) | p[1]; }
uint32_t be32(const uint8_t* p) { return (be16(p) << 16) | be16(p + 2); }
uint32_t le16(const uint8_t* p) { return uint32_t(p[0]) | (uint32_t(p[1]) << 8); }
uint32_t le24(const uint8_t* p) { return le16(p) | (uint32_t(p[2]) << 16); }

void set_size(EncodedHeader& h, uint64_t w, uint64_t hgt) {
    // Dimensions are stored as int; anything beyond 2^31 is absurd and reported as is.
    if (w == 0 || hgt == 0) {
        h.problem = "header declares a zero width or height";
    } else if (w > 0x7fffffff || hgt > 0x7fffffff) {
        h.problem = "header declares dimensions beyond 2^31 pixels per side";
    } else {
        h.width = static_cast<int>(w);
        h.height = static_cast<int>(hgt);
    }
}

void read_png(const uint8_t* d, size_t n, EncodedHeader& h) {
    // 8-byte signature, then the IHDR chunk: length(4) "IHDR" width(4) height(4).
    if (n < 24 || std::memcmp(d + 12, "IHDR", 4) != 0) {
        h.problem = "PNG data ends before its IHDR header";
        return;
    }
    set_size(h, be32(d + 16), be32(d + 20));
}

void read_jpeg(const uint8_t* d, size_t n, EncodedHeader& h) {
    // Walk the marker segments after SOI until a start-of-frame marker.
    size_t pos = 2;
    while (pos + 4 <= n) {
        if (d[pos] != 0xFF) {
            h.problem = "JPEG marker structure is corrupt";
            return;
        }
        const uint8_t marker = d[pos + 1];
        if (marker == 0xFF) {  // fill byte (T.81 B.1.1.2)
            ++pos;
            continue;
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {  // no length field
            pos += 2;
            continue;
        }
        const size_t length = be16(d + pos + 2);
        const bool is_sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 &&
                            marker != 0xC8 && marker != 0xCC;
        if (is_sof) {
            // SOFn: length(2) precision(1) lines Y(2) samples per line X(2).
            if (pos + 9 > n) break;
            set_size(h, be16(d + pos + 7), be16(d + pos + 5));
            return;
        }
        if (marker == 0xDA || marker == 0xD9) break;  // scan or end before any frame
        if (length < 2) {
            h.problem = "JPEG marker segment has an invalid length";
            return;
        }
        pos += 2 + length;
    }
    h.problem = "JPEG data ends before its frame header";
}

void read_webp(const uint8_t* d, size_t n, EncodedHeader& h) {
    if (n < 30) {
        h.problem = "WebP data ends before its frame header";
        return;
    }
    const uint8_t* chunk = d + 12;
    const uint8_t* payload = d + 20;
    if (std::memcmp(chunk, "VP8X", 4) == 0) {
        // Extended format: canvas width-1 and height-1, 24 bits each (RFC 9649 2.7).
        set_size(h, uint64_t(le24(payload + 4)) + 1, uint64_t(le24(payload + 7)) + 1);
    } else if (std::memcmp(chunk, "VP8L", 4) == 0) {
        // Lossless: signature 0x2f, then 14-bit width-1 and height-1 (RFC 9649 3.2).
        if (payload[0] != 0x2f) {
            h.problem = "WebP lossless signature is missing";
            return;
        }
        const uint32_t bits = le16(payload + 1) | (le16(payload + 3) << 16);
        set_size(h, uint64_t(bits & 0x3fff) + 1, uint64_t((bits >> 14) & 0x3fff) + 1);
    } else if (std::memcmp(chunk, "VP8 ", 4) == 0) {
        // Lossy: 3-byte frame tag, start code 9d 01 2a, then 14-bit width and height
        // (RFC 6386 9.1).
        if (payload[3] != 0x9d || payload[4] != 0x01 || payload[5] != 0x2a) {
            h.problem = "WebP lossy start code is missing";
            return;
        }
        set_size(h, le16(payload + 6) & 0x3fff, le16(payload + 8) & 0x3fff);
    } else {
        h.problem = "WebP data has no VP8, VP8L or VP8X chunk first";
    }
}

}  // namespace

EncodedHeader read_encoded_header(const uint8_t* d, size_t n) {
    EncodedHeader h;
    static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    static const uint8_t kKtx2[12] = {0xAB, 'K',  'T',  'X',  ' ',  '2',
                                      '0',  0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
    if (n >= 8 && std::memcmp(d, kPng, 8) == 0) {
        h.format = EncodedFormat::Png;
        read_png(d, n, h);
    } else if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) {
        h.format = EncodedFormat::Jpeg;
        read_jpeg(d, n, h);
    } else if (n >= 12 && std::memcmp(d, "RIFF", 4) == 0 &&
               std::memcmp(d + 8, "WEBP", 4) == 0) {
        h.format = EncodedFormat::WebP;
        read_webp(d, n, h);
    } else if (n >= 12 && std::memcmp(d, kKtx2, 12) == 0) {
        h.format = EncodedFormat::Ktx2;
        h.problem = "KTX2 container";
    } else {
        h.problem = "unrecognised signature bytes";
    }
    return h;
}

}  // namespace glint
