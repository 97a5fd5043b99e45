// Builds small glTF 2.0 assets at test time: a JSON document plus one binary buffer,
// written as .gltf with an external .bin, as .gltf with a base64 data: URI, or as .glb.
// The importer tests decode these files and compare with values computed by hand.
// Header-only; the base64 encoder and GLB writer follow RFC 4648 and glTF 2.0, 4.4.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace glint::testing {

namespace fixture_fs = std::filesystem;

// glTF componentType and mode numbers (glTF 2.0, 5.1.2 and 5.24.2).
enum : int {
    kGlByte = 5120,
    kGlUnsignedByte = 5121,
    kGlShort = 5122,
    kGlUnsignedShort = 5123,
    kGlUnsignedInt = 5125,
    kGlFloat = 5126,
};

inline std::string base64_encode(const std::vector<uint8_t>& bytes) {
    static const char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 3 <= bytes.size(); i += 3) {
        const uint32_t t = uint32_t(bytes[i]) << 16 | uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
        out += kAlphabet[t >> 18 & 63];
        out += kAlphabet[t >> 12 & 63];
        out += kAlphabet[t >> 6 & 63];
        out += kAlphabet[t & 63];
    }
    const size_t rest = bytes.size() - i;
    if (rest == 1) {
        const uint32_t t = uint32_t(bytes[i]) << 16;
        out += kAlphabet[t >> 18 & 63];
        out += kAlphabet[t >> 12 & 63];
        out += "==";
    } else if (rest == 2) {
        const uint32_t t = uint32_t(bytes[i]) << 16 | uint32_t(bytes[i + 1]) << 8;
        out += kAlphabet[t >> 18 & 63];
        out += kAlphabet[t >> 12 & 63];
        out += kAlphabet[t >> 6 & 63];
        out += '=';
    }
    return out;
}

inline void write_file(const fixture_fs::path& path, const void* data, size_t size) {
    fixture_fs::create_directories(path.parent_path());
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}
inline void write_file(const fixture_fs::path& path, const std::string& text) {
    write_file(path, text.data(), text.size());
}
inline void write_file(const fixture_fs::path& path, const std::vector<uint8_t>& bytes) {
    write_file(path, bytes.data(), bytes.size());
}
// The whole file (empty when it cannot be read).
inline std::vector<uint8_t> read_file(const fixture_fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// One asset under construction. Typical use:
//   GltfFixture f;
//   int v = f.add_view(f.append<float>({...}));
//   int a = f.add_accessor(v, kGlFloat, 3, "VEC3");
//   f.add_triangles_mesh({{"POSITION", a}});
//   std::string path = f.write_gltf(dir, "asset");
class GltfFixture {
public:
    nlohmann::json doc;
    std::vector<uint8_t> bin;

    GltfFixture() {
        doc["asset"] = {{"version", "2.0"}, {"generator", "glint gltf_fixture.h"}};
    }

    // Appends raw bytes, first padding the buffer to `align`; returns their offset.
    size_t append_bytes(const void* data, size_t size, size_t align = 4) {
        while (bin.size() % align) bin.push_back(0xEE);  // visible filler, never read
        const size_t offset = bin.size();
        const auto* p = static_cast<const uint8_t*>(data);
        bin.insert(bin.end(), p, p + size);
        return offset;
    }
    template <typename T>
    size_t append(const std::vector<T>& values, size_t align = 4) {
        return append_bytes(values.data(), values.size() * sizeof(T), align);
    }
    // Adds `count` filler bytes (for offsets that must skip data).
    size_t pad(size_t count, uint8_t value = 0xEE) {
        const size_t offset = bin.size();
        bin.insert(bin.end(), count, value);
        return offset;
    }

    // A bufferView over [offset, offset + length) of buffer 0; length 0 = to the end.
    int add_view(size_t offset, size_t length = 0, int stride = 0, int buffer = 0) {
        nlohmann::json v = {{"buffer", buffer},
                            {"byteOffset", offset},
                            {"byteLength", length ? length : bin.size() - offset}};
        if (stride) v["byteStride"] = stride;
        return push("bufferViews", v);
    }
    // Appends `values` and a bufferView over exactly them.
    template <typename T>
    int add_view_of(const std::vector<T>& values, int stride = 0) {
        const size_t offset = append(values);
        return add_view(offset, values.size() * sizeof(T), stride);
    }

    // An accessor; view < 0 leaves bufferView out (all zeros, glTF 2.0 3.6.2.1).
    int add_accessor(int view, int component_type, uint64_t count, const std::string& type,
                     size_t byte_offset = 0, bool normalized = false) {
        nlohmann::json a = {{"componentType", component_type}, {"count", count}, {"type", type}};
        if (view >= 0) a["bufferView"] = view;
        if (byte_offset) a["byteOffset"] = byte_offset;
        if (normalized) a["normalized"] = true;
        return push("accessors", a);
    }

    // A mesh of one primitive, a node showing it and scene 0 with that node.
    int add_mesh(const nlohmann::json& attributes, int indices = -1, int mode = 4) {
        nlohmann::json p = {{"attributes", attributes}};
        if (indices >= 0) p["indices"] = indices;
        if (mode != 4) p["mode"] = mode;
        const int mesh = push("meshes", {{"primitives", nlohmann::json::array({p})}});
        const int node = push("nodes", {{"mesh", mesh}});
        if (!doc.contains("scenes")) {
            doc["scenes"] = nlohmann::json::array({{{"nodes", nlohmann::json::array()}}});
            doc["scene"] = 0;
        }
        doc["scenes"][0]["nodes"].push_back(node);
        return mesh;
    }

    int push(const char* array, const nlohmann::json& value) {
        nlohmann::json& a = doc[array];
        if (!a.is_array()) a = nlohmann::json::array();
        a.push_back(value);
        return static_cast<int>(a.size() - 1);
    }

    // buffers[0] with the given uri (omitted for GLB); byteLength is the data size
    // unless doc already sets buffers[0].byteLength.
    nlohmann::json with_buffer(const std::string* uri) const {
        nlohmann::json d = doc;
        if (!bin.empty() || d.contains("bufferViews")) {
            if (!d["buffers"].is_array()) d["buffers"] = nlohmann::json::array();
            if (d["buffers"].empty()) d["buffers"].push_back(nlohmann::json::object());
            nlohmann::json& b = d["buffers"][0];
            if (!b.contains("byteLength")) b["byteLength"] = bin.size();
            if (uri) b["uri"] = *uri;
        }
        return d;
    }

    // `<dir>/<name>.gltf` + `<dir>/<bin_name>` (default `<name>.bin`); `bin_uri` is
    // written into the JSON verbatim (default: the bin file name).
    std::string write_gltf(const fixture_fs::path& dir, const std::string& name,
                           std::string bin_name = "", std::string bin_uri = "") const {
        if (bin_name.empty()) bin_name = name + ".bin";
        if (bin_uri.empty()) bin_uri = bin_name;
        write_file(dir / fixture_fs::u8path(bin_name), bin);
        const fixture_fs::path path = dir / fixture_fs::u8path(name + ".gltf");
        write_file(path, with_buffer(&bin_uri).dump(1));
        return path.string();
    }

    // `<dir>/<name>.gltf` with the buffer as a base64 data: URI.
    std::string write_embedded(const fixture_fs::path& dir, const std::string& name) const {
        const std::string uri = "data:application/octet-stream;base64," + base64_encode(bin);
        const fixture_fs::path path = dir / fixture_fs::u8path(name + ".gltf");
        write_file(path, with_buffer(&uri).dump(1));
        return path.string();
    }

    // The GLB container bytes (glTF 2.0, 4.4): header, JSON chunk padded with spaces,
    // BIN chunk padded with zeros.
    std::vector<uint8_t> glb_bytes() const {
        std::string json = with_buffer(nullptr).dump();
        while (json.size() % 4) json += ' ';
        std::vector<uint8_t> body = bin;
        while (body.size() % 4) body.push_back(0);
        std::vector<uint8_t> out;
        auto u32 = [&out](uint32_t v) {
            for (int k = 0; k < 4; ++k) out.push_back(static_cast<uint8_t>(v >> (8 * k)));
        };
        const uint32_t total = static_cast<uint32_t>(12 + 8 + json.size() +
                                                     (body.empty() ? 0 : 8 + body.size()));
        u32(0x46546C67);  // "glTF"
        u32(2);
        u32(total);
        u32(static_cast<uint32_t>(json.size()));
        u32(0x4E4F534A);  // "JSON"
        out.insert(out.end(), json.begin(), json.end());
        if (!body.empty()) {
            u32(static_cast<uint32_t>(body.size()));
            u32(0x004E4942);  // "BIN\0"
            out.insert(out.end(), body.begin(), body.end());
        }
        return out;
    }

    std::string write_glb(const fixture_fs::path& dir, const std::string& name) const {
        const fixture_fs::path path = dir / fixture_fs::u8path(name + ".glb");
        write_file(path, glb_bytes());
        return path.string();
    }
};

// A fresh, empty scratch directory under GLINT_TEST_OUTPUT_DIR for one test.
inline fixture_fs::path scratch_dir(const std::string& suite, const std::string& test) {
    const fixture_fs::path dir = fixture_fs::path(GLINT_TEST_OUTPUT_DIR) / suite / test;
    std::error_code ec;
    fixture_fs::remove_all(dir, ec);
    fixture_fs::create_directories(dir);
    return dir;
}

}  // namespace glint::testing
