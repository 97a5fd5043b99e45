// Contained resource resolution and strict data: URI decoding for the glTF importer.
#include "gltf/resolver.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace glint::gltf {

namespace fs = std::filesystem;

namespace {

bool has_uri_scheme(const std::string& uri) {
    // RFC 3986 3.1: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"
    if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
    for (size_t i = 1; i < uri.size(); ++i) {
        const char c = uri[i];
        if (c == ':') return true;
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.')
            return false;
    }
    return false;
}

// True when `path` equals `root` or lies below it (both canonical).
bool is_within(const fs::path& root, const fs::path& path) {
    auto r = root.begin();
    auto p = path.begin();
    for (; r != root.end(); ++r, ++p) {
        if (p == path.end() || *r != *p) return false;
    }
    return true;
}

}  // namespace

Result<std::vector<uint8_t>> read_regular_file(const std::string& path, uint64_t max_bytes) {
    // stat() first so that FIFOs and devices (/dev/zero) are refused before open().
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return Error{std::string("cannot open: ") + std::strerror(errno)};
    if (S_ISDIR(st.st_mode)) return Error{"is a directory, not a file"};
    if (!S_ISREG(st.st_mode)) return Error{"is not a regular file"};
    if (static_cast<uint64_t>(st.st_size) > max_bytes)
        return Error{"file is " + std::to_string(st.st_size) + " bytes, over the limit of " +
                     std::to_string(max_bytes)};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return Error{std::string("cannot open: ") + std::strerror(errno)};
    std::vector<uint8_t> bytes(static_cast<size_t>(st.st_size));
    const size_t got = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
    if (got != bytes.size()) return Error{"short read"};
    return bytes;
}

Resolver::Resolver(const std::string& asset_path) {
    std::error_code ec;
    fs::path dir = fs::path(asset_path).parent_path();
    if (dir.empty()) dir = ".";
    fs::path canonical = fs::canonical(dir, ec);
    if (!ec) root_ = canonical.string();
}

Result<std::vector<uint8_t>> Resolver::read_uri(const std::string& uri,
                                                uint64_t max_bytes) const {
    if (uri.empty()) return Error{"empty uri"};
    if (has_uri_scheme(uri))
        return Error{"uri '" + uri + "' has a scheme; only relative paths and data: URIs "
                     "are allowed"};
    Result<std::string> decoded = percent_decode(uri);
    if (!decoded) return Error{"uri '" + uri + "': " + decoded.error().message};
    const std::string& rel = *decoded;
    if (rel.find('\0') != std::string::npos) return Error{"uri contains a NUL byte"};
    if (rel[0] == '/' || rel[0] == '\\')
        return Error{"uri '" + uri + "' is an absolute path; only paths inside the asset's "
                     "folder are allowed"};
    if (rel.size() > 1 && rel[1] == ':' && std::isalpha(static_cast<unsigned char>(rel[0])))
        return Error{"uri '" + uri + "' is an absolute path"};
    if (root_.empty()) return Error{"the asset's folder cannot be resolved"};
    // Lexical containment first: "a/../../x" escapes whatever exists on disk, so it is
    // refused before any file-system call (canonical() below then catches symlinks).
    const fs::path lexical = fs::path(rel).lexically_normal();
    if (!lexical.empty() && *lexical.begin() == "..")
        return Error{"uri '" + uri + "' resolves outside the asset's folder; refused"};

    std::error_code ec;
    const fs::path joined = fs::path(root_) / fs::path(rel);
    // canonical() resolves "..", "." and every symlink, so the containment test below
    // sees the real location.
    const fs::path real = fs::canonical(joined, ec);
    if (ec) return Error{"file '" + rel + "' not found (" + ec.message() + ")"};
    if (!is_within(fs::path(root_), real))
        return Error{"uri '" + uri + "' resolves outside the asset's folder; refused"};
    Result<std::vector<uint8_t>> bytes = read_regular_file(real.string(), max_bytes);
    if (!bytes) return Error{"file '" + rel + "' " + bytes.error().message};
    return bytes;
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

Result<std::string> percent_decode(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') {
            out.push_back(text[i]);
            continue;
        }
        if (i + 2 >= text.size()) return Error{"truncated percent escape"};
        const int hi = hex(text[i + 1]);
        const int lo = hex(text[i + 2]);
        if (hi < 0 || lo < 0) return Error{"malformed percent escape"};
        const char c = static_cast<char>(hi * 16 + lo);
        if (c == '\0') return Error{"percent-encoded NUL"};
        out.push_back(c);
        i += 2;
    }
    return out;
}

Result<std::vector<uint8_t>> decode_base64_strict(const std::string& text) {
    if (text.size() % 4 != 0)
        return Error{"base64 length " + std::to_string(text.size()) +
                     " is not a multiple of 4"};
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<uint8_t> out;
    out.reserve(text.size() / 4 * 3);
    for (size_t i = 0; i < text.size(); i += 4) {
        const bool last = i + 4 == text.size();
        int v[4];
        int pad = 0;
        for (int k = 0; k < 4; ++k) {
            const char c = text[i + static_cast<size_t>(k)];
            if (c == '=' && last && k >= 2) {
                v[k] = 0;
                ++pad;
                continue;
            }
            if (pad > 0) return Error{"base64 data continues after '=' padding"};
            v[k] = value(c);
            if (v[k] < 0)
                return Error{"invalid base64 character at offset " +
                             std::to_string(i + static_cast<size_t>(k))};
        }
        const uint32_t triple = static_cast<uint32_t>(v[0] << 18 | v[1] << 12 | v[2] << 6 | v[3]);
        out.push_back(static_cast<uint8_t>(triple >> 16));
        if (pad < 2) out.push_back(static_cast<uint8_t>(triple >> 8));
        if (pad < 1) out.push_back(static_cast<uint8_t>(triple));
    }
    return out;
}

Result<std::vector<uint8_t>> decode_data_uri(const std::string& uri, std::string* mime_type) {
    const size_t comma = uri.find(',');
    if (!is_data_uri(uri) || comma == std::string::npos)
        return Error{"malformed data: URI (no ',' separator)"};
    const std::string header = uri.substr(5, comma - 5);
    const std::string kBase64 = ";base64";
    if (header.size() < kBase64.size() ||
        header.compare(header.size() - kBase64.size(), kBase64.size(), kBase64) != 0)
        return Error{"data: URI is not base64-encoded"};
    if (mime_type) *mime_type = header.substr(0, header.size() - kBase64.size());
    Result<std::vector<uint8_t>> bytes = decode_base64_strict(uri.substr(comma + 1));
    if (!bytes) return Error{"data: URI: " + bytes.error().message};
    return bytes;
}

}  // namespace glint::gltf
