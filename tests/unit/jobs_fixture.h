// Shared helpers for the end-to-end tests of glint thumb, turntable and diff: running
// the built executable (GLINT_EXE) in a scratch folder under GLINT_TEST_OUTPUT_DIR,
// generating small glTF scenes with nlohmann-json, and measuring PNG alpha coverage.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/image.h"
#include "glint/image_io.h"
#include "gltf/resolver.h"

namespace glint::jobs_test {

namespace fs = std::filesystem;
using json = nlohmann::json;

// A fresh, empty scratch folder for one test.
inline fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(GLINT_TEST_OUTPUT_DIR) / "jobs" / name;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir);
    return dir;
}

inline std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

struct CliRun {
    int exit_code = -1;
    std::string out;
    std::string err;
};

// Runs `glint <args>` with `cwd` as the working directory (args are shell words, quoted
// by the caller when needed); stdout and stderr are captured through files.
inline CliRun run_glint(const fs::path& cwd, const std::string& args,
                     const std::string& env = "") {
    const fs::path out = cwd / "stdout.txt", err = cwd / "stderr.txt";
    const std::string cmd = "cd '" + cwd.string() + "' && " + env + " '" + GLINT_EXE + "' " +
                            args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

inline std::vector<json> read_jsonl(const fs::path& path) {
    std::vector<json> lines;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) lines.push_back(json::parse(line));
    return lines;
}

inline size_t count_substr(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1))
        ++n;
    return n;
}

// Alpha coverage of a PNG read with read_image (values in [0, 1]).
struct Coverage {
    int width = 0, height = 0;
    int covered = 0;                 // pixels with alpha > 0.5
    int x0 = -1, y0 = -1, x1 = -1, y1 = -1;  // inclusive bbox of those pixels
    float corner_alpha_max = 0.0f;   // the four corner pixels
};

inline Coverage alpha_coverage(const FloatImage& img, int x_begin = 0, int x_end = -1) {
    Coverage c;
    c.width = img.width;
    c.height = img.height;
    const int a = img.find_channel("A");
    if (a < 0) return c;
    if (x_end < 0) x_end = img.width;
    for (int y = 0; y < img.height; ++y)
        for (int x = x_begin; x < x_end; ++x) {
            // 0.5: half coverage, the usual silhouette definition of an antialiased edge.
            if (img.at(x, y, a) <= 0.5f) continue;
            ++c.covered;
            if (c.x0 < 0 || x < c.x0) c.x0 = x;
            if (c.y0 < 0 || y < c.y0) c.y0 = y;
            c.x1 = std::max(c.x1, x);
            c.y1 = std::max(c.y1, y);
        }
    for (int y : {0, img.height - 1})
        for (int x : {0, img.width - 1}) c.corner_alpha_max = std::max(c.corner_alpha_max, img.at(x, y, a));
    return c;
}

inline std::string base64(const std::string& bytes) {
    static const char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (unsigned(uint8_t(bytes[i])) << 16) | (unsigned(uint8_t(bytes[i + 1])) << 8) |
                           unsigned(uint8_t(bytes[i + 2]));
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
    }
    if (i < bytes.size()) {
        unsigned v = unsigned(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= unsigned(uint8_t(bytes[i + 1])) << 8;
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63],
                i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=', '='};
    }
    return out;
}

// Two unit cubes side by side, a gap between them: node "Left" at x = -gap/2 - 0.5 with
// mesh "LeftMesh" and material "Paint" (red), node "Right" at the mirror position with
// material "Body" (grey). One embedded buffer (data: URI), per-face normals.
inline json two_cubes_gltf(float gap = 2.0f) {
    std::vector<float> pos, nrm;
    std::vector<uint16_t> idx;
    const float faces[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int f = 0; f < 6; ++f) {
        const float n[3] = {faces[f][0], faces[f][1], faces[f][2]};
        // Two axes spanning the face, ordered so that u x v = n (counter-clockwise front,
        // glTF 2.0, 3.7.2.1).
        float u[3] = {n[1], n[2], n[0]}, v[3];
        v[0] = n[1] * u[2] - n[2] * u[1];
        v[1] = n[2] * u[0] - n[0] * u[2];
        v[2] = n[0] * u[1] - n[1] * u[0];
        const uint16_t base = static_cast<uint16_t>(pos.size() / 3);
        const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const auto& c : corners) {
            for (int k = 0; k < 3; ++k) {
                pos.push_back(0.5f * (n[k] + c[0] * u[k] + c[1] * v[k]));
                nrm.push_back(n[k]);
            }
        }
        for (int t : {0, 1, 2, 0, 2, 3}) idx.push_back(static_cast<uint16_t>(base + t));
    }
    std::string bin;
    bin.append(reinterpret_cast<const char*>(pos.data()), pos.size() * 4);
    bin.append(reinterpret_cast<const char*>(nrm.data()), nrm.size() * 4);
    bin.append(reinterpret_cast<const char*>(idx.data()), idx.size() * 2);
    const size_t pos_bytes = pos.size() * 4, idx_bytes = idx.size() * 2;
    json g;
    g["asset"] = {{"version", "2.0"}};
    g["scene"] = 0;
    g["scenes"] = json::array({{{"nodes", {0, 1}}}});
    const float x = 0.5f + 0.5f * gap;
    g["nodes"] = json::array({{{"name", "Left"}, {"mesh", 0}, {"translation", {-x, 0, 0}}},
                              {{"name", "Right"}, {"mesh", 1}, {"translation", {x, 0, 0}}}});
    auto prim = [](int material) {
        return json{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2},
                    {"material", material}};
    };
    g["meshes"] = json::array({{{"name", "LeftMesh"}, {"primitives", {prim(0)}}},
                               {{"name", "RightMesh"}, {"primitives", {prim(1)}}}});
    g["materials"] = json::array(
        {{{"name", "Paint"},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {0.8, 0.1, 0.1, 1.0}}, {"metallicFactor", 0.0},
            {"roughnessFactor", 0.6}}}},
         {{"name", "Body"},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0},
            {"roughnessFactor", 0.6}}}}});
    g["buffers"] = json::array(
        {{{"byteLength", bin.size()},
          {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    g["bufferViews"] = json::array(
        {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", pos_bytes}},
         {{"buffer", 0}, {"byteOffset", pos_bytes}, {"byteLength", pos_bytes}},
         {{"buffer", 0}, {"byteOffset", 2 * pos_bytes}, {"byteLength", idx_bytes}}});
    g["accessors"] = json::array(
        {{{"bufferView", 0}, {"componentType", 5126}, {"count", pos.size() / 3}, {"type", "VEC3"},
          {"min", {-0.5, -0.5, -0.5}}, {"max", {0.5, 0.5, 0.5}}},
         {{"bufferView", 1}, {"componentType", 5126}, {"count", nrm.size() / 3}, {"type", "VEC3"}},
         {{"bufferView", 2}, {"componentType", 5123}, {"count", idx.size()}, {"type", "SCALAR"}}});
    return g;
}

inline void write_json(const fs::path& path, const json& j) {
    std::ofstream(path) << j.dump();
}

// Moves buffer 0 of `g` (a data: URI, as two_cubes_gltf makes it) into the file
// `dir / name` and points the uri at it: the .gltf then depends on a file its own
// digest does not cover.
inline void externalize_buffer(json& g, const fs::path& dir, const std::string& name) {
    Result<std::vector<uint8_t>> bytes =
        gltf::decode_data_uri(g["buffers"][0]["uri"].get<std::string>(), nullptr);
    ASSERT_TRUE(bytes) << bytes.error().message;
    std::ofstream(dir / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes->data()),
               static_cast<std::streamsize>(bytes->size()));
    g["buffers"][0]["uri"] = name;
}

// Scales the 24 cube corners at the start of an externalized two_cubes_gltf buffer in
// place (0 < s <= 1 stays inside the accessor's min/max): other geometry, same JSON.
inline void scale_cube_positions(const fs::path& bin, float s) {
    std::string bytes = read_text(bin);
    ASSERT_GE(bytes.size(), 24u * 3u * sizeof(float));
    for (size_t k = 0; k < 24 * 3; ++k) {
        float v = 0.0f;
        std::memcpy(&v, bytes.data() + k * sizeof(float), sizeof(float));
        v *= s;
        std::memcpy(bytes.data() + k * sizeof(float), &v, sizeof(float));
    }
    std::ofstream(bin, std::ios::binary) << bytes;
}

inline bool have_assets() { return fs::is_directory(GLINT_SHARED_ASSETS); }

}  // namespace glint::jobs_test
