// Every real asset in GLINT_SHARED_ASSETS loads in every variant present, states the
// facts its MANIFEST.md row lists, agrees with its other variants, and matches an
// independent decode by Debian's tinygltf (used only here, as an oracle: it parses the
// same files with its own code; sparse accessors it leaves unapplied are compared
// separately). Skipped when the assets folder is absent.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "glint/gltf_import.h"
#include "glint/image_io.h"
#include "glint/pose.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

const fs::path kAssets = GLINT_SHARED_ASSETS;

struct Variant {
    std::string model;
    std::string variant;  // glTF, glTF-Binary, glTF-Embedded, glTF-Quantized
    std::string path;
    bool quantized() const { return variant == "glTF-Quantized"; }
    std::string label() const { return model + "/" + variant; }
};

// Every <Model>/<variant>/<file>.gltf|.glb under the assets folder, sorted.
std::vector<Variant> all_variants() {
    std::vector<Variant> out;
    std::error_code ec;
    if (!fs::is_directory(kAssets, ec)) return out;
    for (const fs::directory_entry& model : fs::directory_iterator(kAssets)) {
        if (!model.is_directory()) continue;
        for (const char* v : {"glTF", "glTF-Binary", "glTF-Embedded", "glTF-Quantized"}) {
            const fs::path dir = model.path() / v;
            if (!fs::is_directory(dir, ec)) continue;
            for (const fs::directory_entry& f : fs::directory_iterator(dir)) {
                const std::string ext = f.path().extension().string();
                if (ext == ".gltf" || ext == ".glb")
                    out.push_back({model.path().filename().string(), v, f.path().string()});
            }
        }
    }
    std::sort(out.begin(), out.end(),
              [](const Variant& a, const Variant& b) { return a.path < b.path; });
    return out;
}

struct Loaded {
    Result<Scene> scene = Error{"not loaded"};
    Diagnostics diag;
};

// Imports once per path (the tests below look at the same assets several times).
const Loaded& load(const std::string& path) {
    static std::map<std::string, Loaded> cache;
    auto it = cache.find(path);
    if (it != cache.end()) return it->second;
    Loaded& l = cache[path];
    l.scene = import_gltf(path, ImportOptions{}, l.diag);
    return l;
}

std::string warnings_text(const Diagnostics& d) {
    std::string s;
    for (const std::string& w : d.warnings) s += "  " + w + "\n";
    return s;
}

#define SKIP_WITHOUT_ASSETS()                                                      \
    do {                                                                           \
        if (!fs::is_directory(kAssets)) GTEST_SKIP() << kAssets << " is absent"; \
    } while (0)

#define LOAD_OR_FAIL(name, path)                                                  \
    const Loaded& name##_loaded = load(path);                                    \
    ASSERT_TRUE(name##_loaded.scene) << name##_loaded.scene.error().message;     \
    const Scene& name = *name##_loaded.scene

// gtest prints parameters of failing tests; show the label, not the bytes.
void PrintTo(const Variant& v, std::ostream* os) { *os << v.label(); }

class ImportAsset : public ::testing::TestWithParam<Variant> {};

std::string param_name(const ::testing::TestParamInfo<Variant>& info) {
    std::string s = info.param.model + "_" + info.param.variant;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

std::vector<Variant> params() {
    std::vector<Variant> v = all_variants();
    if (v.empty()) v.push_back({"absent", "none", ""});  // reported as skipped
    return v;
}

// ---------------------------------------------------------------------------------------
// 1. Loads, and the Scene keeps the promises of gltf_import.h.

template <typename V>
bool all_finite(const std::vector<V>& v) {
    return std::all_of(v.begin(), v.end(), [](const V& e) { return is_finite(e); });
}

TEST_P(ImportAsset, LoadsSelfConsistent) {
    SKIP_WITHOUT_ASSETS();
    const Variant& v = GetParam();
    LOAD_OR_FAIL(s, v.path);
    const Diagnostics& diag = s_loaded.diag;
    std::cout << v.label() << ": " << count_scene_triangles(s, s.render_scene())
              << " triangles, " << diag.warnings.size() << " warning(s)\n"
              << warnings_text(diag);
    EXPECT_GT(count_scene_triangles(s, s.render_scene()), 0u);
    EXPECT_GE(s.render_scene(), 0);
    // Sample assets are valid glTF: nothing may be skipped or dropped. The only
    // acceptable warnings are about extensions glint does not render.
    for (const std::string& w : diag.warnings)
        EXPECT_TRUE(w.find(": extensionsUsed: ") != std::string::npos ||
                    w.find("are not rendered") != std::string::npos)
            << w;
    for (size_t m = 0; m < s.meshes.size(); ++m) {
        const Mesh& mesh = s.meshes[m];
        EXPECT_EQ(mesh.skipped_primitives, 0u) << "mesh " << m;
        for (size_t k = 0; k < mesh.primitives.size(); ++k) {
            SCOPED_TRACE("meshes[" + std::to_string(m) + "].primitives[" + std::to_string(k) + "]");
            const Primitive& p = mesh.primitives[k];
            const size_t n = p.vertex_count();
            ASSERT_GT(n, 0u);
            EXPECT_EQ(p.indices.size() % 3, 0u);
            EXPECT_TRUE(std::all_of(p.indices.begin(), p.indices.end(),
                                    [n](uint32_t i) { return i < n; }));
            EXPECT_TRUE(all_finite(p.positions));
            EXPECT_TRUE(p.normals.empty() || (p.normals.size() == n && all_finite(p.normals)));
            EXPECT_TRUE(p.tangents.empty() || (p.tangents.size() == n && all_finite(p.tangents)));
            for (const auto& set : p.texcoords) EXPECT_TRUE(set.empty() || set.size() == n);
            for (const auto& set : p.colors) EXPECT_TRUE(set.empty() || set.size() == n);
            EXPECT_EQ(p.joints.size(), p.weights.size());
            for (const auto& set : p.joints) EXPECT_EQ(set.size(), n);
            for (const MorphTarget& t : p.targets) {
                EXPECT_TRUE(t.positions.empty() || t.positions.size() == n);
                EXPECT_TRUE(t.normals.empty() || t.normals.size() == n);
                EXPECT_TRUE(t.tangents.empty() || t.tangents.size() == n);
            }
            EXPECT_LT(p.material, static_cast<int32_t>(s.materials.size()));
        }
    }
    for (const Node& node : s.nodes) {
        EXPECT_LT(node.mesh, static_cast<int32_t>(s.meshes.size()));
        EXPECT_LT(node.skin, static_cast<int32_t>(s.skins.size()));
        EXPECT_LT(node.camera, static_cast<int32_t>(s.cameras.size()));
        EXPECT_LT(node.light, static_cast<int32_t>(s.lights.size()));
    }
    for (const Animation& a : s.animations)
        for (const AnimationChannel& c : a.channels) {
            ASSERT_LT(c.sampler, static_cast<int32_t>(a.samplers.size()));
            // A property channel's `node` is its material, light or camera.
            if (c.path != AnimationPath::Property) {
                EXPECT_LT(c.node, static_cast<int32_t>(s.nodes.size()));
            }
        }
}

TEST_P(ImportAsset, ImagesDecode) {
    SKIP_WITHOUT_ASSETS();
    const Variant& v = GetParam();
    // Decoding needs a private copy (decode_images fills pixels in place).
    Diagnostics diag;
    Result<Scene> s = import_gltf(v.path, ImportOptions{}, diag);
    ASSERT_TRUE(s) << s.error().message;
    decode_images(*s, ImageDecodeOptions{}, diag);
    for (size_t i = 0; i < s->images.size(); ++i) {
        const Image& im = s->images[i];
        EXPECT_TRUE(im.decoded()) << "images[" << i << "] " << im.source;
        EXPECT_GT(im.width, 0);
        EXPECT_GT(im.height, 0);
        EXPECT_EQ(im.pixels.size(), size_t(im.width) * size_t(im.height) * 4);
    }
}

// ---------------------------------------------------------------------------------------
// 2. tinygltf as an independent oracle. Its loader reads the same file; the test
// decodes accessors from its model with its own few lines below (float and unsigned
// components only, as the compared attributes use), never through glint.

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
    return true;  // images are compared elsewhere; do not decode them twice
}

struct TinyModel {
    tinygltf::Model model;
    bool ok = false;
    std::string err;
};

const TinyModel& tiny_load(const std::string& path) {
    static std::map<std::string, TinyModel> cache;
    auto it = cache.find(path);
    if (it != cache.end()) return it->second;
    TinyModel& t = cache[path];
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&skip_image, nullptr);
    std::string warn;
    t.ok = fs::path(path).extension() == ".glb"
               ? loader.LoadBinaryFromFile(&t.model, &t.err, &warn, path)
               : loader.LoadASCIIFromFile(&t.model, &t.err, &warn, path);
    return t;
}

// Decodes accessor `index` (ignoring `sparse`) as doubles; false when a component type
// other than FLOAT/UNSIGNED_* appears, or the view is absent.
bool tiny_read(const tinygltf::Model& m, int index, std::vector<double>& out, int* comps) {
    if (index < 0 || index >= int(m.accessors.size())) return false;
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    const int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (comps) *comps = n;
    if (a.bufferView < 0) return false;
    const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
    const tinygltf::Buffer& buffer = m.buffers[size_t(view.buffer)];
    const int stride = a.ByteStride(view);
    const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (stride <= 0 || csize <= 0 || n <= 0 || n > 4) return false;  // no matrices here
    out.clear();
    for (size_t e = 0; e < a.count; ++e)
        for (int c = 0; c < n; ++c) {
            const size_t at = view.byteOffset + a.byteOffset + e * size_t(stride) + size_t(c * csize);
            if (at + size_t(csize) > buffer.data.size()) return false;
            const unsigned char* p = buffer.data.data() + at;
            switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                    float f;
                    std::memcpy(&f, p, 4);
                    out.push_back(f);
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out.push_back(p[0]); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    out.push_back(u);
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                    uint32_t u;
                    std::memcpy(&u, p, 4);
                    out.push_back(u);
                    break;
                }
                default: return false;
            }
        }
    return true;
}

bool is_float_accessor(const tinygltf::Model& m, int index) {
    return index >= 0 && index < int(m.accessors.size()) &&
           m.accessors[size_t(index)].componentType == TINYGLTF_COMPONENT_TYPE_FLOAT &&
           !m.accessors[size_t(index)].sparse.isSparse;
}

// Compares a glint attribute (vectors of N floats) with tinygltf's decode, exactly:
// both read the same float bits.
template <int N>
void expect_attribute(const tinygltf::Model& m, int accessor,
                      const std::vector<glm::vec<N, float>>& ours, const std::string& what) {
    if (!is_float_accessor(m, accessor)) return;  // quantized or sparse: checked elsewhere
    std::vector<double> ref;
    int comps = 0;
    ASSERT_TRUE(tiny_read(m, accessor, ref, &comps)) << what;
    ASSERT_EQ(ours.size() * size_t(std::min(comps, N)), ref.size() / size_t(comps) * size_t(std::min(comps, N)))
        << what;
    ASSERT_EQ(ours.size(), ref.size() / size_t(comps)) << what;
    size_t mismatches = 0;
    for (size_t e = 0; e < ours.size(); ++e)
        for (int c = 0; c < std::min(comps, N); ++c)
            if (ours[e][c] != float(ref[e * size_t(comps) + size_t(c)])) ++mismatches;
    EXPECT_EQ(mismatches, 0u) << what;
}

TEST_P(ImportAsset, MatchesTinygltf) {
    SKIP_WITHOUT_ASSETS();
    const Variant& v = GetParam();
    LOAD_OR_FAIL(s, v.path);
    const TinyModel& t = tiny_load(v.path);
    ASSERT_TRUE(t.ok) << "tinygltf: " << t.err;
    const tinygltf::Model& m = t.model;

    // Structure.
    ASSERT_EQ(s.meshes.size(), m.meshes.size());
    EXPECT_EQ(s.materials.size(), m.materials.size());
    EXPECT_EQ(s.textures.size(), m.textures.size());
    EXPECT_EQ(s.images.size(), m.images.size());
    EXPECT_EQ(s.samplers.size(), m.samplers.size());
    EXPECT_EQ(s.cameras.size(), m.cameras.size());
    EXPECT_EQ(s.lights.size(), m.lights.size());
    EXPECT_EQ(s.scenes.size(), m.scenes.size());
    EXPECT_EQ(s.default_scene, m.defaultScene);
    ASSERT_EQ(s.nodes.size(), m.nodes.size());
    for (size_t i = 0; i < s.nodes.size(); ++i) {
        SCOPED_TRACE("nodes[" + std::to_string(i) + "]");
        const tinygltf::Node& tn = m.nodes[i];
        EXPECT_EQ(s.nodes[i].mesh, tn.mesh);
        EXPECT_EQ(s.nodes[i].skin, tn.skin);
        EXPECT_EQ(s.nodes[i].camera, tn.camera);
        EXPECT_EQ(s.nodes[i].children, tn.children);
        EXPECT_EQ(s.nodes[i].has_matrix, tn.matrix.size() == 16);
        if (tn.matrix.size() == 16) {
            for (int k = 0; k < 16; ++k)
                EXPECT_EQ(s.nodes[i].matrix[k / 4][k % 4], float(tn.matrix[size_t(k)]));
        }
        if (tn.translation.size() == 3) {
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(s.nodes[i].translation[k], float(tn.translation[size_t(k)]));
        }
        if (tn.scale.size() == 3) {
            for (int k = 0; k < 3; ++k) EXPECT_EQ(s.nodes[i].scale[k], float(tn.scale[size_t(k)]));
        }
        if (tn.rotation.size() == 4) {
            // glint normalizes the quaternion (some assets store it with few digits);
            // compare with tinygltf's normalized in double. 1e-6 covers the float
            // rounding of a unit-length value.
            const quat& q = s.nodes[i].rotation;
            const double len = std::sqrt(tn.rotation[0] * tn.rotation[0] + tn.rotation[1] * tn.rotation[1] +
                                         tn.rotation[2] * tn.rotation[2] + tn.rotation[3] * tn.rotation[3]);
            EXPECT_NEAR(q.x, tn.rotation[0] / len, 1e-6);
            EXPECT_NEAR(q.y, tn.rotation[1] / len, 1e-6);
            EXPECT_NEAR(q.z, tn.rotation[2] / len, 1e-6);
            EXPECT_NEAR(q.w, tn.rotation[3] / len, 1e-6);
        }
    }

    // Geometry, exactly, for every primitive whose data is plain floats.
    for (size_t i = 0; i < m.meshes.size(); ++i) {
        ASSERT_EQ(s.meshes[i].primitives.size(), m.meshes[i].primitives.size());
        for (size_t k = 0; k < m.meshes[i].primitives.size(); ++k) {
            const std::string where =
                "meshes[" + std::to_string(i) + "].primitives[" + std::to_string(k) + "]";
            SCOPED_TRACE(where);
            const tinygltf::Primitive& tp = m.meshes[i].primitives[k];
            const Primitive& p = s.meshes[i].primitives[k];
            auto attr = [&](const char* name) {
                auto it = tp.attributes.find(name);
                return it == tp.attributes.end() ? -1 : it->second;
            };
            expect_attribute(m, attr("POSITION"), p.positions, where + ".POSITION");
            if (attr("NORMAL") >= 0) expect_attribute(m, attr("NORMAL"), p.normals, where + ".NORMAL");
            if (attr("TANGENT") >= 0) expect_attribute(m, attr("TANGENT"), p.tangents, where + ".TANGENT");
            if (attr("TEXCOORD_0") >= 0) {
                ASSERT_GE(p.texcoords.size(), 1u);
                expect_attribute(m, attr("TEXCOORD_0"), p.texcoords[0], where + ".TEXCOORD_0");
            }
            EXPECT_EQ(p.material, tp.material);
            EXPECT_EQ(p.targets.size(), tp.targets.size());
            for (size_t t2 = 0; t2 < std::min(p.targets.size(), tp.targets.size()); ++t2) {
                auto it = tp.targets[t2].find("POSITION");
                if (it != tp.targets[t2].end())
                    expect_attribute(m, it->second, p.targets[t2].positions, where + ".targets.POSITION");
            }
            if (tp.indices >= 0) {
                std::vector<double> idx;
                ASSERT_TRUE(tiny_read(m, tp.indices, idx, nullptr));
                ASSERT_EQ(p.indices.size(), idx.size());
                size_t mismatches = 0;
                for (size_t q = 0; q < idx.size(); ++q)
                    if (double(p.indices[q]) != idx[q]) ++mismatches;
                EXPECT_EQ(mismatches, 0u);
            } else {
                ASSERT_EQ(p.indices.size(), p.vertex_count());
                for (size_t q = 0; q < p.indices.size(); ++q) ASSERT_EQ(p.indices[q], q);
            }
        }
    }

    // Skins: joints and inverse bind matrices.
    ASSERT_EQ(s.skins.size(), m.skins.size());
    for (size_t i = 0; i < m.skins.size(); ++i) {
        EXPECT_EQ(s.skins[i].joints, m.skins[i].joints);
        EXPECT_EQ(s.skins[i].skeleton, m.skins[i].skeleton);
        const int ibm = m.skins[i].inverseBindMatrices;
        if (ibm >= 0 && is_float_accessor(m, ibm)) {
            const tinygltf::Accessor& a = m.accessors[size_t(ibm)];
            const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
            const unsigned char* base =
                m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + a.byteOffset;
            const size_t stride = view.byteStride ? view.byteStride : 64;
            ASSERT_EQ(s.skins[i].inverse_bind_matrices.size(), a.count);
            for (size_t j = 0; j < a.count; ++j) {
                float ref[16];
                std::memcpy(ref, base + j * stride, 64);
                for (int k = 0; k < 16; ++k)
                    EXPECT_EQ(s.skins[i].inverse_bind_matrices[j][k / 4][k % 4], ref[k]);
            }
        }
    }

    // Animations: channel targets, interpolation and key times.
    ASSERT_EQ(s.animations.size(), m.animations.size());
    for (size_t i = 0; i < m.animations.size(); ++i) {
        SCOPED_TRACE("animations[" + std::to_string(i) + "]");
        const tinygltf::Animation& ta = m.animations[i];
        const Animation& a = s.animations[i];
        EXPECT_EQ(a.name, ta.name);
        ASSERT_EQ(a.channels.size(), ta.channels.size());
        for (size_t c = 0; c < ta.channels.size(); ++c) {
            const tinygltf::AnimationChannel& tc = ta.channels[c];
            EXPECT_EQ(a.channels[c].node, tc.target_node);
            static const char* kPaths[] = {"translation", "rotation", "scale", "weights", "pointer"};
            EXPECT_EQ(kPaths[int(a.channels[c].path)], tc.target_path);
            const tinygltf::AnimationSampler& ts = ta.samplers[size_t(tc.sampler)];
            const AnimationSampler& as = a.samplers[size_t(a.channels[c].sampler)];
            static const char* kInterp[] = {"STEP", "LINEAR", "CUBICSPLINE"};
            EXPECT_EQ(kInterp[int(as.interpolation)], ts.interpolation.empty() ? "LINEAR" : ts.interpolation);
            std::vector<double> times;
            ASSERT_TRUE(tiny_read(m, ts.input, times, nullptr));
            ASSERT_EQ(as.times.size(), times.size());
            for (size_t k = 0; k < times.size(); ++k) EXPECT_EQ(as.times[k], float(times[k]));
            std::vector<double> values;
            if (is_float_accessor(m, ts.output) && tiny_read(m, ts.output, values, nullptr)) {
                ASSERT_EQ(as.values.size(), values.size());
                for (size_t k = 0; k < values.size(); ++k) EXPECT_EQ(as.values[k], float(values[k]));
            }
        }
    }

    // Materials: factors, modes and texture bindings.
    for (size_t i = 0; i < std::min(s.materials.size(), m.materials.size()); ++i) {
        SCOPED_TRACE("materials[" + std::to_string(i) + "]");
        const tinygltf::Material& tm = m.materials[i];
        const Material& mat = s.materials[i];
        const auto& pbr = tm.pbrMetallicRoughness;
        for (int k = 0; k < 4; ++k)
            EXPECT_EQ(mat.base_color_factor[k], float(pbr.baseColorFactor[size_t(k)]));
        EXPECT_EQ(mat.metallic_factor, float(pbr.metallicFactor));
        EXPECT_EQ(mat.roughness_factor, float(pbr.roughnessFactor));
        EXPECT_EQ(mat.base_color_texture.texture, pbr.baseColorTexture.index);
        EXPECT_EQ(mat.metallic_roughness_texture.texture, pbr.metallicRoughnessTexture.index);
        EXPECT_EQ(mat.normal_texture.texture, tm.normalTexture.index);
        EXPECT_EQ(mat.normal_texture.scale, float(tm.normalTexture.scale));
        EXPECT_EQ(mat.occlusion_texture.texture, tm.occlusionTexture.index);
        EXPECT_EQ(mat.emissive_texture.texture, tm.emissiveTexture.index);
        EXPECT_EQ(mat.emissive_texture.tex_coord, tm.emissiveTexture.texCoord);
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(mat.emissive_factor[k], float(tm.emissiveFactor[size_t(k)]));
        static const char* kModes[] = {"OPAQUE", "MASK", "BLEND"};
        EXPECT_EQ(kModes[int(mat.alpha_mode)], tm.alphaMode);
        EXPECT_EQ(mat.alpha_cutoff, float(tm.alphaCutoff));
        EXPECT_EQ(mat.double_sided, tm.doubleSided);
    }

    // Cameras and lights.
    for (size_t i = 0; i < std::min(s.cameras.size(), m.cameras.size()); ++i) {
        const tinygltf::Camera& tc = m.cameras[i];
        EXPECT_EQ(s.cameras[i].type == CameraType::Perspective, tc.type == "perspective");
        if (tc.type == "perspective") {
            EXPECT_EQ(s.cameras[i].yfov_rad, float(tc.perspective.yfov));
            EXPECT_EQ(s.cameras[i].znear, float(tc.perspective.znear));
        } else {
            EXPECT_EQ(s.cameras[i].xmag, float(tc.orthographic.xmag));
            EXPECT_EQ(s.cameras[i].ymag, float(tc.orthographic.ymag));
        }
    }
    for (size_t i = 0; i < std::min(s.lights.size(), m.lights.size()); ++i) {
        EXPECT_EQ(s.lights[i].intensity, float(m.lights[i].intensity));
        EXPECT_EQ(s.lights[i].type == LightType::Point, m.lights[i].type == "point");
    }
}

INSTANTIATE_TEST_SUITE_P(Assets, ImportAsset, ::testing::ValuesIn(params()), param_name);

// ---------------------------------------------------------------------------------------
// 3. Variants of one model agree.

// World-space triangles of the scene drawn at rest.
struct WorldGeometry {
    std::vector<vec3> vertices;
    std::vector<std::array<vec3, 3>> triangles;
    Bounds3 bounds;
    // Per drawn primitive, per morph target: vertices with that target at weight 1.
    std::vector<std::vector<vec3>> morphed;
};

WorldGeometry world_geometry(const Scene& s) {
    WorldGeometry g;
    PoseOptions rest;
    rest.animation = kRestPose;
    Diagnostics diag;
    const Pose pose = evaluate_pose(s, rest, diag);
    std::vector<int32_t> stack(s.scenes[size_t(s.render_scene())].nodes.rbegin(),
                               s.scenes[size_t(s.render_scene())].nodes.rend());
    while (!stack.empty()) {
        const int32_t n = stack.back();
        stack.pop_back();
        const Node& node = s.nodes[size_t(n)];
        if (node.mesh >= 0) {
            const mat4& world = pose.world_from_node[size_t(n)];
            for (const Primitive& p : s.meshes[size_t(node.mesh)].primitives) {
                std::vector<vec3> w(p.positions.size());
                for (size_t k = 0; k < w.size(); ++k) {
                    w[k] = vec3(world * vec4(p.positions[k], 1.0f));
                    g.bounds.extend(w[k]);
                }
                g.vertices.insert(g.vertices.end(), w.begin(), w.end());
                for (size_t t = 0; t + 2 < p.indices.size(); t += 3)
                    g.triangles.push_back({w[p.indices[t]], w[p.indices[t + 1]], w[p.indices[t + 2]]});
                for (const MorphTarget& target : p.targets) {
                    if (target.positions.empty()) continue;
                    std::vector<vec3> mw(p.positions.size());
                    for (size_t k = 0; k < mw.size(); ++k)
                        mw[k] = vec3(world * vec4(p.positions[k] + target.positions[k], 1.0f));
                    g.morphed.push_back(std::move(mw));
                }
            }
        }
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    }
    return g;
}

// Uniform hash grid for "is there a point within tol of q" queries.
class PointGrid {
public:
    PointGrid(const std::vector<vec3>& points, float cell) : cell_(cell) {
        for (size_t i = 0; i < points.size(); ++i) cells_[key(points[i])].push_back(points[i]);
    }
    float nearest(const vec3& q) const {
        float best = std::numeric_limits<float>::infinity();
        const glm::ivec3 c = coord(q);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    auto it = cells_.find(pack(c + glm::ivec3(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (const vec3& p : it->second) best = std::min(best, glm::length(p - q));
                }
        return best;
    }

private:
    glm::ivec3 coord(const vec3& p) const { return glm::ivec3(glm::floor(p / cell_)); }
    static uint64_t pack(const glm::ivec3& c) {
        return (uint64_t(uint32_t(c.x)) * 73856093u) ^ (uint64_t(uint32_t(c.y)) * 19349663u << 1) ^
               (uint64_t(uint32_t(c.z)) * 83492791u << 2);
    }
    uint64_t key(const vec3& p) const { return pack(coord(p)); }
    float cell_;
    std::unordered_map<uint64_t, std::vector<vec3>> cells_;
};

// Largest distance from a point of `a` to the nearest point of `b` (capped at `cell`:
// anything farther counts as "not found").
float directed_hausdorff(const std::vector<vec3>& a, const std::vector<vec3>& b, float cell) {
    const PointGrid grid(b, cell);
    float worst = 0.0f;
    for (const vec3& p : a) worst = std::max(worst, grid.nearest(p));
    return worst;
}

// Every triangle of `a` has a triangle in `b` with the same corners, in the same cyclic
// order (so the same winding), within `tol`. Triangles are found by their centroid.
size_t unmatched_triangles(const std::vector<std::array<vec3, 3>>& a,
                           const std::vector<std::array<vec3, 3>>& b, float tol) {
    std::vector<vec3> centroids;
    for (const auto& t : b) centroids.push_back((t[0] + t[1] + t[2]) / 3.0f);
    std::unordered_multimap<uint64_t, size_t> by_cell;
    auto coord = [tol](const vec3& p) { return glm::ivec3(glm::floor(p / (4.0f * tol))); };
    auto pack = [](const glm::ivec3& c) {
        return (uint64_t(uint32_t(c.x)) << 42) ^ (uint64_t(uint32_t(c.y)) << 21) ^ uint64_t(uint32_t(c.z));
    };
    for (size_t i = 0; i < centroids.size(); ++i) by_cell.emplace(pack(coord(centroids[i])), i);
    size_t missing = 0;
    for (const auto& t : a) {
        const vec3 c = (t[0] + t[1] + t[2]) / 3.0f;
        const glm::ivec3 cc = coord(c);
        bool found = false;
        for (int dx = -1; dx <= 1 && !found; ++dx)
            for (int dy = -1; dy <= 1 && !found; ++dy)
                for (int dz = -1; dz <= 1 && !found; ++dz) {
                    auto range = by_cell.equal_range(pack(cc + glm::ivec3(dx, dy, dz)));
                    for (auto it = range.first; it != range.second && !found; ++it) {
                        const auto& u = b[it->second];
                        for (int r = 0; r < 3 && !found; ++r)
                            found = glm::length(t[0] - u[size_t(r)]) <= tol &&
                                    glm::length(t[1] - u[size_t((r + 1) % 3)]) <= tol &&
                                    glm::length(t[2] - u[size_t((r + 2) % 3)]) <= tol;
                    }
                }
        if (!found) ++missing;
    }
    return missing;
}

TEST(ImportVariants, AgreeWithEachOther) {
    SKIP_WITHOUT_ASSETS();
    std::map<std::string, std::vector<Variant>> by_model;
    for (const Variant& v : all_variants()) by_model[v.model].push_back(v);
    for (const auto& [model, variants] : by_model) {
        if (variants.size() < 2) continue;
        // The reference is the first non-quantized variant ("glTF" sorts first).
        const Variant& ref = variants[0];
        ASSERT_FALSE(ref.quantized());
        const Loaded& a = load(ref.path);
        ASSERT_TRUE(a.scene) << a.scene.error().message;
        const WorldGeometry ga = world_geometry(*a.scene);
        const vec3 size = ga.bounds.extent();
        const float extent = std::max(size.x, std::max(size.y, size.z));
        for (size_t i = 1; i < variants.size(); ++i) {
            const Variant& other = variants[i];
            SCOPED_TRACE(ref.label() + " vs " + other.label());
            const Loaded& b = load(other.path);
            ASSERT_TRUE(b.scene) << b.scene.error().message;
            EXPECT_EQ(count_scene_triangles(*a.scene, a.scene->render_scene()),
                      count_scene_triangles(*b.scene, b.scene->render_scene()));
            const WorldGeometry gb = world_geometry(*b.scene);
            // Same data in another container decodes to identical floats: compare
            // the object-space meshes exactly, element by element.
            if (!other.quantized()) {
                ASSERT_EQ(a.scene->meshes.size(), b.scene->meshes.size());
                for (size_t m = 0; m < a.scene->meshes.size(); ++m) {
                    ASSERT_EQ(a.scene->meshes[m].primitives.size(), b.scene->meshes[m].primitives.size());
                    for (size_t k = 0; k < a.scene->meshes[m].primitives.size(); ++k) {
                        const Primitive& pa = a.scene->meshes[m].primitives[k];
                        const Primitive& pb = b.scene->meshes[m].primitives[k];
                        EXPECT_EQ(pa.positions, pb.positions);
                        EXPECT_EQ(pa.normals, pb.normals);
                        EXPECT_EQ(pa.texcoords, pb.texcoords);
                        EXPECT_EQ(pa.indices, pb.indices);
                        EXPECT_EQ(pa.targets.size(), pb.targets.size());
                    }
                }
                EXPECT_EQ(ga.vertices, gb.vertices);
                continue;
            }
            // Quantized (gltfpack, KHR_mesh_quantization): positions are 14-bit
            // integers, so each axis is off by at most half a step of extent/16383;
            // 1e-4 * extent bounds that (5.3e-5 * extent for all three axes) with
            // room for the float rounding of the dequantizing node transform.
            // gltfpack also reorders vertices, so the comparison is geometric: every
            // vertex and every triangle (with its winding) has a partner within tol.
            const float tol = 1e-4f * extent;
            EXPECT_LE(directed_hausdorff(ga.vertices, gb.vertices, 4 * tol), tol);
            EXPECT_LE(directed_hausdorff(gb.vertices, ga.vertices, 4 * tol), tol);
            EXPECT_EQ(unmatched_triangles(ga.triangles, gb.triangles, tol), 0u);
            EXPECT_EQ(unmatched_triangles(gb.triangles, ga.triangles, tol), 0u);
            ASSERT_EQ(ga.morphed.size(), gb.morphed.size());
            for (size_t t = 0; t < ga.morphed.size(); ++t) {
                EXPECT_LE(directed_hausdorff(ga.morphed[t], gb.morphed[t], 4 * tol), tol) << t;
                EXPECT_LE(directed_hausdorff(gb.morphed[t], ga.morphed[t], 4 * tol), tol) << t;
            }
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(ga.bounds.min[k], gb.bounds.min[k], tol);
                EXPECT_NEAR(ga.bounds.max[k], gb.bounds.max[k], tol);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// 4. Facts stated by MANIFEST.md (one test per model; every variant present is checked).

// Runs `check` on every variant of `model`; fails if the model has no variant at all.
void for_each_variant(const std::string& model,
                      const std::function<void(const Variant&, const Scene&)>& check) {
    size_t seen = 0;
    for (const Variant& v : all_variants()) {
        if (v.model != model) continue;
        ++seen;
        SCOPED_TRACE(v.label());
        const Loaded& l = load(v.path);
        ASSERT_TRUE(l.scene) << l.scene.error().message;
        check(v, *l.scene);
    }
    EXPECT_GT(seen, 0u) << model << " is missing from the assets folder";
}

#define MANIFEST_TEST(Model)     \
    void check_##Model(const Variant& v, const Scene& s); \
    TEST(ImportManifest, Model) {      \
        SKIP_WITHOUT_ASSETS();   \
        for_each_variant(#Model, check_##Model); \
    }                            \
    void check_##Model([[maybe_unused]] const Variant& v, const Scene& s)

size_t max_joints_of_skins(const Scene& s) {
    size_t j = 0;
    for (const Skin& k : s.skins) j = std::max(j, k.joints.size());
    return j;
}

std::set<std::string> channel_paths(const Animation& a) {
    static const char* kPaths[] = {"translation", "rotation", "scale", "weights", "pointer"};
    std::set<std::string> out;
    for (const AnimationChannel& c : a.channels) out.insert(kPaths[int(c.path)]);
    return out;
}

std::set<Interpolation> interpolations(const Scene& s) {
    std::set<Interpolation> out;
    for (const Animation& a : s.animations)
        for (const AnimationSampler& smp : a.samplers) out.insert(smp.interpolation);
    return out;
}

const Primitive& first_primitive(const Scene& s) {
    static const Primitive kNone;
    for (const Mesh& m : s.meshes)
        if (!m.primitives.empty()) return m.primitives[0];
    ADD_FAILURE() << "no primitive";
    return kNone;
}

bool extension_used(const Scene& s, const std::string& name) {
    for (const ExtensionUse& e : s.extensions)
        if (e.name == name) return true;
    return false;
}

// "minimal skinning: 2 joints, rotation animation; no NORMAL attribute and no material"
MANIFEST_TEST(SimpleSkin) {
    ASSERT_EQ(s.skins.size(), 1u);
    EXPECT_EQ(s.skins[0].joints.size(), 2u);
    ASSERT_EQ(s.animations.size(), 1u);
    EXPECT_TRUE(channel_paths(s.animations[0]).count("rotation"));
    const Primitive& p = first_primitive(s);
    EXPECT_TRUE(p.normals.empty());
    EXPECT_EQ(p.material, kInvalidIndex);
    EXPECT_TRUE(s.materials.empty());
    EXPECT_EQ(p.joints.size(), 1u);
}

// "skinning, 2 joints, LINEAR TRS animation, normals"
MANIFEST_TEST(RiggedSimple) {
    EXPECT_EQ(max_joints_of_skins(s), 2u);
    EXPECT_EQ(interpolations(s), std::set<Interpolation>{Interpolation::Linear});
    EXPECT_FALSE(first_primitive(s).normals.empty());
}

// "skinned figure, 19 joints, LINEAR TRS animation"
MANIFEST_TEST(RiggedFigure) {
    ASSERT_EQ(s.skins.size(), 1u);
    EXPECT_EQ(s.skins[0].joints.size(), 19u);
    EXPECT_EQ(interpolations(s), std::set<Interpolation>{Interpolation::Linear});
    ASSERT_FALSE(s.animations.empty());
    EXPECT_EQ(channel_paths(s.animations[0]),
              (std::set<std::string>{"translation", "rotation", "scale"}));
}

// "textured skinned walk cycle, 19 joints, TRS animation"
MANIFEST_TEST(CesiumMan) {
    ASSERT_EQ(s.skins.size(), 1u);
    EXPECT_EQ(s.skins[0].joints.size(), 19u);
    ASSERT_EQ(s.animations.size(), 1u);
    EXPECT_EQ(channel_paths(s.animations[0]),
              (std::set<std::string>{"translation", "rotation", "scale"}));
    ASSERT_FALSE(s.materials.empty());
    EXPECT_TRUE(s.materials[0].base_color_texture.valid());
    EXPECT_FALSE(first_primitive(s).texcoords.empty());
}

// "2 morph targets (POSITION), weights animation, no material"
MANIFEST_TEST(SimpleMorph) {
    const Primitive& p = first_primitive(s);
    ASSERT_EQ(p.targets.size(), 2u);
    for (const MorphTarget& t : p.targets) {
        EXPECT_EQ(t.positions.size(), p.vertex_count());
        EXPECT_TRUE(t.normals.empty());
    }
    EXPECT_EQ(p.material, kInvalidIndex);
    ASSERT_EQ(s.animations.size(), 1u);
    EXPECT_EQ(channel_paths(s.animations[0]), std::set<std::string>{"weights"});
}

// "2 morph targets with POSITION/NORMAL/TANGENT, weights animation; quantized form:
// KHR_mesh_quantization"
MANIFEST_TEST(AnimatedMorphCube) {
    const Primitive& p = first_primitive(s);
    ASSERT_EQ(p.targets.size(), 2u);
    for (const MorphTarget& t : p.targets) {
        EXPECT_EQ(t.positions.size(), p.vertex_count());
        EXPECT_EQ(t.normals.size(), p.vertex_count());
        // The quantized form drops the tangent deltas (gltfpack keeps POSITION and
        // NORMAL only); the float forms carry all three.
        if (!v.quantized()) {
            EXPECT_EQ(t.tangents.size(), p.vertex_count());
        }
    }
    ASSERT_EQ(s.animations.size(), 1u);
    EXPECT_EQ(channel_paths(s.animations[0]), std::set<std::string>{"weights"});
    EXPECT_EQ(extension_used(s, "KHR_mesh_quantization"), v.quantized());
}

// "node hierarchy, rotation + translation animation"
MANIFEST_TEST(BoxAnimated) {
    EXPECT_TRUE(std::any_of(s.nodes.begin(), s.nodes.end(),
                            [](const Node& n) { return n.parent != kInvalidIndex; }));
    ASSERT_EQ(s.animations.size(), 1u);
    const std::set<std::string> paths = channel_paths(s.animations[0]);
    EXPECT_TRUE(paths.count("rotation"));
    EXPECT_TRUE(paths.count("translation"));
}

// "rotation animation of one node, no material"
MANIFEST_TEST(AnimatedTriangle) {
    ASSERT_EQ(s.animations.size(), 1u);
    ASSERT_EQ(s.animations[0].channels.size(), 1u);
    EXPECT_EQ(s.animations[0].channels[0].path, AnimationPath::Rotation);
    EXPECT_EQ(first_primitive(s).material, kInvalidIndex);
    EXPECT_EQ(count_scene_triangles(s, s.render_scene()), 1u);
}

// "STEP, LINEAR and CUBICSPLINE samplers on translation, rotation, scale (9 separate
// animations, one per cube)"
MANIFEST_TEST(InterpolationTest) {
    ASSERT_EQ(s.animations.size(), 9u);
    std::set<std::pair<AnimationPath, Interpolation>> combos;
    std::set<int32_t> nodes;
    for (const Animation& a : s.animations) {
        ASSERT_EQ(a.channels.size(), 1u) << a.name;
        combos.insert({a.channels[0].path, a.samplers[size_t(a.channels[0].sampler)].interpolation});
        nodes.insert(a.channels[0].node);
        EXPECT_GT(a.duration_s, 0.0f);
    }
    EXPECT_EQ(combos.size(), 9u);  // every path x interpolation pair once
    EXPECT_EQ(nodes.size(), 9u);   // one cube each
}

// "grid of spheres sweeping metallicFactor and roughnessFactor, no textures"
MANIFEST_TEST(MetalRoughSpheresNoTextures) {
    EXPECT_TRUE(s.textures.empty());
    EXPECT_TRUE(s.images.empty());
    std::set<float> metallic, roughness;
    for (const Material& m : s.materials) {
        metallic.insert(m.metallic_factor);
        roughness.insert(m.roughness_factor);
    }
    EXPECT_GE(metallic.size(), 3u);
    EXPECT_GE(roughness.size(), 3u);
    EXPECT_LE(*metallic.begin(), 0.1f);  // the sweep spans (nearly) 0 .. 1
    EXPECT_GE(*metallic.rbegin(), 0.9f);
}

// "normal map without TANGENT attribute: tangents must be generated"
MANIFEST_TEST(NormalTangentTest) {
    ASSERT_FALSE(s.materials.empty());
    EXPECT_TRUE(s.materials[0].normal_texture.valid());
    for (const Mesh& m : s.meshes)
        for (const Primitive& p : m.primitives) EXPECT_TRUE(p.tangents.empty());
}

// "normal map with supplied TANGENT (including handedness w) and mirrored UVs"
MANIFEST_TEST(NormalTangentMirrorTest) {
    ASSERT_FALSE(s.materials.empty());
    EXPECT_TRUE(s.materials[0].normal_texture.valid());
    std::set<float> handedness;
    for (const Mesh& m : s.meshes)
        for (const Primitive& p : m.primitives) {
            ASSERT_EQ(p.tangents.size(), p.vertex_count());
            for (const vec4& t : p.tangents) handedness.insert(t.w);
        }
    EXPECT_EQ(handedness, (std::set<float>{-1.0f, 1.0f}));  // mirrored: both signs
}

// "UV origin and orientation relative to geometry"
MANIFEST_TEST(TextureCoordinateTest) {
    // Every textured primitive has the TEXCOORD_0 set its texture reads.
    size_t textured = 0;
    for (const Mesh& m : s.meshes)
        for (const Primitive& p : m.primitives) {
            if (p.material < 0 || !s.materials[size_t(p.material)].base_color_texture.valid())
                continue;
            ++textured;
            ASSERT_FALSE(p.texcoords.empty());
            EXPECT_EQ(p.texcoords[0].size(), p.vertex_count());
        }
    EXPECT_GT(textured, 0u);
}

// "sampler wrap modes (repeat, clamp, mirrored) per axis, single/double-sided materials"
MANIFEST_TEST(TextureSettingsTest) {
    std::set<WrapMode> wraps;
    for (const Sampler& smp : s.samplers) {
        wraps.insert(smp.wrap_s);
        wraps.insert(smp.wrap_t);
    }
    EXPECT_EQ(wraps, (std::set<WrapMode>{WrapMode::Repeat, WrapMode::ClampToEdge,
                                          WrapMode::MirroredRepeat}));
    std::set<bool> sided;
    for (const Material& m : s.materials) sided.insert(m.double_sided);
    EXPECT_EQ(sided, (std::set<bool>{false, true}));
}

// "alphaMode OPAQUE, MASK (alphaCutoff values, default cutoff), BLEND; TANGENT"
MANIFEST_TEST(AlphaBlendModeTest) {
    std::set<AlphaMode> modes;
    std::set<float> cutoffs;
    for (const Material& m : s.materials) {
        modes.insert(m.alpha_mode);
        if (m.alpha_mode == AlphaMode::Mask) cutoffs.insert(m.alpha_cutoff);
    }
    EXPECT_EQ(modes, (std::set<AlphaMode>{AlphaMode::Opaque, AlphaMode::Mask, AlphaMode::Blend}));
    EXPECT_TRUE(cutoffs.count(0.5f));  // the default cutoff (glTF 2.0, 5.19)
    EXPECT_GE(cutoffs.size(), 2u);
    EXPECT_TRUE(std::any_of(s.meshes.begin(), s.meshes.end(), [](const Mesh& m) {
        return std::any_of(m.primitives.begin(), m.primitives.end(),
                           [](const Primitive& p) { return !p.tangents.empty(); });
    }));
}

// "COLOR_0 multiplied with baseColor (texture and factor)"
MANIFEST_TEST(VertexColorTest) {
    bool has_color = false;
    for (const Mesh& m : s.meshes)
        for (const Primitive& p : m.primitives) has_color |= !p.colors.empty() && !p.colors[0].empty();
    EXPECT_TRUE(has_color);
}

// "KHR_texture_transform (offset, rotation, scale) on baseColorTexture". Expected
// values read from the file's JSON by the test itself.
MANIFEST_TEST(TextureTransformTest) {
    std::ifstream in(v.path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    ASSERT_EQ(s.materials.size(), doc["materials"].size());
    size_t with_offset = 0, with_rotation = 0, with_scale = 0;
    for (size_t i = 0; i < s.materials.size(); ++i) {
        SCOPED_TRACE("materials[" + std::to_string(i) + "]");
        const nlohmann::json& info = doc["materials"][i]["pbrMetallicRoughness"]["baseColorTexture"];
        const TextureRef& ref = s.materials[i].base_color_texture;
        const nlohmann::json* tt = nullptr;
        if (info.contains("extensions") && info["extensions"].contains("KHR_texture_transform"))
            tt = &info["extensions"]["KHR_texture_transform"];
        EXPECT_EQ(ref.transform.present, tt != nullptr);
        if (!tt) continue;
        const vec2 offset = tt->contains("offset")
                                ? vec2((*tt)["offset"][0].get<float>(), (*tt)["offset"][1].get<float>())
                                : vec2(0.0f);
        const vec2 scale = tt->contains("scale")
                               ? vec2((*tt)["scale"][0].get<float>(), (*tt)["scale"][1].get<float>())
                               : vec2(1.0f);
        const float rotation = tt->value("rotation", 0.0f);
        EXPECT_EQ(ref.transform.offset, offset);
        EXPECT_EQ(ref.transform.scale, scale);
        EXPECT_EQ(ref.transform.rotation, rotation);
        EXPECT_EQ(ref.tex_coord, tt->value("texCoord", info.value("texCoord", 0)));
        with_offset += offset != vec2(0.0f);
        with_rotation += rotation != 0.0f;
        with_scale += scale != vec2(1.0f);
    }
    EXPECT_GT(with_offset, 0u);
    EXPECT_GT(with_rotation, 0u);
    EXPECT_GT(with_scale, 0u);
    EXPECT_TRUE(extension_used(s, "KHR_texture_transform"));
}

// "node translations and rotations; axis conventions"
MANIFEST_TEST(OrientationTest) {
    size_t rotated = 0, translated = 0;
    for (const Node& n : s.nodes) {
        rotated += n.rotation != quat(1, 0, 0, 0);
        translated += n.translation != vec3(0.0f);
    }
    EXPECT_GT(rotated, 0u);
    EXPECT_GT(translated, 0u);
}

// "TEXCOORD_1: emissiveTexture uses texCoord: 1, baseColor uses set 0"
MANIFEST_TEST(MultiUVTest) {
    ASSERT_FALSE(s.materials.empty());
    const Material& m = s.materials[0];
    ASSERT_TRUE(m.emissive_texture.valid());
    EXPECT_EQ(m.emissive_texture.tex_coord, 1);
    ASSERT_TRUE(m.base_color_texture.valid());
    EXPECT_EQ(m.base_color_texture.tex_coord, 0);
    const Primitive& p = first_primitive(s);
    ASSERT_GE(p.texcoords.size(), 2u);
    EXPECT_EQ(p.texcoords[1].size(), p.vertex_count());
    EXPECT_NE(p.texcoords[0], p.texcoords[1]);
}

// "sparse accessor overriding 3 POSITION values". The oracle: tinygltf's model of the
// same file, whose base accessor data and sparse blocks the test decodes itself.
MANIFEST_TEST(SimpleSparseAccessor) {
    const TinyModel& t = tiny_load(v.path);
    ASSERT_TRUE(t.ok) << t.err;
    const tinygltf::Model& m = t.model;
    const int pos = m.meshes[0].primitives[0].attributes.at("POSITION");
    const tinygltf::Accessor& a = m.accessors[size_t(pos)];
    ASSERT_TRUE(a.sparse.isSparse);
    ASSERT_EQ(a.sparse.count, 3);
    std::vector<double> base;
    ASSERT_TRUE(tiny_read(m, pos, base, nullptr));  // the accessor without its sparse part
    // Sparse indices and values, read straight from their bufferViews.
    auto bytes_of = [&](int view, int offset) {
        const tinygltf::BufferView& bv = m.bufferViews[size_t(view)];
        return m.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + size_t(offset);
    };
    const unsigned char* ip = bytes_of(a.sparse.indices.bufferView, a.sparse.indices.byteOffset);
    const unsigned char* vp = bytes_of(a.sparse.values.bufferView, a.sparse.values.byteOffset);
    const int isize = tinygltf::GetComponentSizeInBytes(uint32_t(a.sparse.indices.componentType));
    std::vector<vec3> want(a.count);
    for (size_t k = 0; k < a.count; ++k)
        want[k] = vec3(float(base[3 * k]), float(base[3 * k + 1]), float(base[3 * k + 2]));
    std::set<uint32_t> replaced;
    for (int k = 0; k < a.sparse.count; ++k) {
        uint32_t index = 0;
        std::memcpy(&index, ip + k * isize, size_t(isize));  // little-endian, zero-extended
        vec3 value;
        std::memcpy(&value, vp + 12 * k, 12);
        ASSERT_LT(index, a.count);
        want[index] = value;
        replaced.insert(index);
    }
    EXPECT_EQ(replaced.size(), 3u);
    const Primitive& p = first_primitive(s);
    EXPECT_EQ(p.positions, want);
    size_t differ = 0;
    for (size_t k = 0; k < a.count; ++k)
        differ += p.positions[k] != vec3(float(base[3 * k]), float(base[3 * k + 1]), float(base[3 * k + 2]));
    EXPECT_EQ(differ, 3u);  // exactly the three overridden positions moved
}

// "one perspective and one orthographic camera on nodes"
MANIFEST_TEST(Cameras) {
    ASSERT_EQ(s.cameras.size(), 2u);
    std::set<CameraType> types = {s.cameras[0].type, s.cameras[1].type};
    EXPECT_EQ(types, (std::set<CameraType>{CameraType::Perspective, CameraType::Orthographic}));
    std::set<int32_t> on_nodes;
    for (const Node& n : s.nodes)
        if (n.camera >= 0) on_nodes.insert(n.camera);
    EXPECT_EQ(on_nodes, (std::set<int32_t>{0, 1}));
}

// "KHR_lights_punctual (5 point lights, intensities 1.5 to 180),
// KHR_materials_transmission, alpha BLEND, doubleSided, 7 textures"
MANIFEST_TEST(LightsPunctualLamp) {
    ASSERT_EQ(s.lights.size(), 5u);
    float lo = 1e30f, hi = 0.0f;
    for (const Light& l : s.lights) {
        EXPECT_EQ(l.type, LightType::Point);
        lo = std::min(lo, l.intensity);
        hi = std::max(hi, l.intensity);
    }
    EXPECT_FLOAT_EQ(lo, 1.5f);
    EXPECT_FLOAT_EQ(hi, 180.0f);
    size_t lit_nodes = 0;
    for (const Node& n : s.nodes) lit_nodes += n.light >= 0;
    EXPECT_EQ(lit_nodes, 5u);
    EXPECT_TRUE(extension_used(s, "KHR_lights_punctual"));
    bool transmission = false, blend = false, two_sided = false;
    for (const Material& m : s.materials) {
        // Read, not listed as unsupported: material 2's factor 1 x texture 6.
        for (const std::string& e : m.unsupported_extensions)
            EXPECT_NE(e, "KHR_materials_transmission");
        if (m.transmission_factor > 0.0f) {
            transmission = true;
            EXPECT_EQ(m.transmission_factor, 1.0f);
            EXPECT_EQ(m.transmission_texture.texture, 6);
        }
        blend |= m.alpha_mode == AlphaMode::Blend;
        two_sided |= m.double_sided;
    }
    EXPECT_TRUE(transmission);
    EXPECT_TRUE(blend);
    EXPECT_TRUE(two_sided);
    EXPECT_EQ(s.textures.size(), 7u);
}

// "base color, metallic-roughness, normal, occlusion, emissive textures"; 15452
// triangles as `glint inspect` reports (the brief's stated count).
MANIFEST_TEST(DamagedHelmet) {
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_TRUE(m.base_color_texture.valid());
    EXPECT_TRUE(m.metallic_roughness_texture.valid());
    EXPECT_TRUE(m.normal_texture.valid());
    EXPECT_TRUE(m.occlusion_texture.valid());
    EXPECT_TRUE(m.emissive_texture.valid());
    EXPECT_EQ(count_scene_triangles(s, s.render_scene()), 15452u);
}

// "4 PNGs (base color, occlusion-roughness-metallic packed, normal, emissive), TANGENT"
MANIFEST_TEST(WaterBottle) {
    EXPECT_EQ(s.images.size(), 4u);
    for (const Image& im : s.images) EXPECT_EQ(im.mime_type.empty() ? "image/png" : im.mime_type, "image/png") << im.source;
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_TRUE(m.base_color_texture.valid());
    EXPECT_TRUE(m.metallic_roughness_texture.valid());
    EXPECT_TRUE(m.occlusion_texture.valid());
    EXPECT_EQ(m.metallic_roughness_texture.texture, m.occlusion_texture.texture);  // packed
    EXPECT_TRUE(m.normal_texture.valid());
    EXPECT_TRUE(m.emissive_texture.valid());
    EXPECT_FALSE(first_primitive(s).tangents.empty());
}

// "one base color texture; the same model in all three file forms"
MANIFEST_TEST(BoxTextured) {
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_TRUE(s.materials[0].base_color_texture.valid());
    EXPECT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(count_scene_triangles(s, s.render_scene()), 12u);  // a box: 6 faces x 2
}

// "classic textured model with a camera; quantized form: KHR_mesh_quantization +
// KHR_texture_transform". Float vs quantized geometry: ImportVariants.AgreeWithEachOther.
MANIFEST_TEST(Duck) {
    EXPECT_EQ(s.cameras.size(), 1u);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_TRUE(s.materials[0].base_color_texture.valid());
    EXPECT_EQ(extension_used(s, "KHR_mesh_quantization"), v.quantized());
    EXPECT_EQ(s.materials[0].base_color_texture.transform.present, v.quantized());
}

// The quantized Duck's texture coordinates, put through its KHR_texture_transform,
// match the float Duck's within the 16-bit UV quantization: for every float vertex
// some quantized vertex at the same place (position tol as in AgreeWithEachOther)
// carries the same transformed UV.
TEST(ImportVariants, QuantizedDuckTexcoordsMatchAfterTextureTransform) {
    SKIP_WITHOUT_ASSETS();
    const Loaded& fa = load((kAssets / "Duck/glTF/Duck.gltf").string());
    const Loaded& qa = load((kAssets / "Duck/glTF-Quantized/Duck.gltf").string());
    ASSERT_TRUE(fa.scene && qa.scene);
    const Scene& f = *fa.scene;
    const Scene& q = *qa.scene;
    const TextureTransform& x = q.materials[0].base_color_texture.transform;
    ASSERT_TRUE(x.present);
    ASSERT_EQ(x.rotation, 0.0f);  // the file stores offset and scale only
    const WorldGeometry gf = world_geometry(f);
    const WorldGeometry gq = world_geometry(q);
    const vec3 size = gf.bounds.extent();
    const float tol = 1e-4f * std::max(size.x, std::max(size.y, size.z));
    const std::vector<vec2>& uf = first_primitive(f).texcoords.at(0);
    const std::vector<vec2>& uq = first_primitive(q).texcoords.at(0);
    ASSERT_EQ(uf.size(), gf.vertices.size());
    ASSERT_EQ(uq.size(), gq.vertices.size());
    // UV tolerance: gltfpack stores 12-bit texcoords (-vt 12) over the UV range; half
    // a step of a unit range is 1.2e-4; 5e-4 leaves room for ranges a little over 1.
    const float uv_tol = 5e-4f;
    size_t unmatched = 0;
    for (size_t i = 0; i < gf.vertices.size(); ++i) {
        bool found = false;
        for (size_t j = 0; j < gq.vertices.size() && !found; ++j)
            if (glm::length(gf.vertices[i] - gq.vertices[j]) <= tol) {
                const vec2 uv = x.offset + x.scale * uq[j];
                found = glm::length(uv - uf[i]) <= uv_tol;
            }
        unmatched += !found;
    }
    EXPECT_EQ(unmatched, 0u);
}

}  // namespace
}  // namespace glint
