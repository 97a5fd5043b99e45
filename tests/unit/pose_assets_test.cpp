// Posing real assets (../shared/assets) through import_gltf -> evaluate_pose ->
// flatten_scene, checked against a small reference implementation of the glTF 2.0
// animation, morph and skin rules written here independently: it reads the .gltf JSON
// and .bin buffers itself (nlohmann-json), works in double precision, recurses over
// the hierarchy and does not normalize skin weights. Plus a few hand-derived facts.
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geom/render_mesh.h"
#include "glint/gltf_import.h"

namespace glint {
namespace {

using nlohmann::json;
using glm::dmat4;
using glm::dquat;
using glm::dvec3;
using glm::dvec4;

std::string asset_path(const std::string& model) {
    return std::string(GLINT_SHARED_ASSETS) + "/" + model + "/glTF/" + model + ".gltf";
}

bool assets_present() {
    std::ifstream f(asset_path("SimpleSkin"));
    return f.good();
}

// --- Reference reader -------------------------------------------------------------------

struct RefAsset {
    json j;
    std::vector<std::string> buffers;
};

bool load_ref(const std::string& path, RefAsset& a) {
    std::ifstream f(path);
    if (!f) return false;
    a.j = json::parse(f);
    const std::string dir = path.substr(0, path.find_last_of('/') + 1);
    for (const json& b : a.j["buffers"]) {
        std::ifstream bf(dir + b["uri"].get<std::string>(), std::ios::binary);
        std::stringstream ss;
        ss << bf.rdbuf();
        a.buffers.push_back(ss.str());
    }
    return true;
}

// Every element's components as doubles, normalized integers mapped per glTF 2.0 3.11
// ("Animation samplers ... normalized") and 3.6.2.3 (component types).
std::vector<std::vector<double>> read_accessor(const RefAsset& a, int index) {
    const json& acc = a.j["accessors"][index];
    const std::map<std::string, int> kComponents = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3},
                                                    {"VEC4", 4}, {"MAT4", 16}};
    const int comps = kComponents.at(acc["type"].get<std::string>());
    const int type = acc["componentType"];
    const int size = type == 5126 || type == 5125 ? 4 : type == 5123 || type == 5122 ? 2 : 1;
    const bool normalized = acc.value("normalized", false);
    const size_t count = acc["count"];
    const json& view = a.j["bufferViews"][acc["bufferView"].get<int>()];
    const size_t stride = view.value("byteStride", comps * size);
    const char* base = a.buffers[view["buffer"].get<int>()].data() +
                       view.value("byteOffset", 0) + acc.value("byteOffset", 0);
    std::vector<std::vector<double>> out(count, std::vector<double>(comps));
    for (size_t e = 0; e < count; ++e)
        for (int c = 0; c < comps; ++c) {
            const char* p = base + e * stride + c * size;
            double v = 0;
            if (type == 5126) { float f; std::memcpy(&f, p, 4); v = f; }
            if (type == 5125) { uint32_t u; std::memcpy(&u, p, 4); v = u; }
            if (type == 5123) { uint16_t u; std::memcpy(&u, p, 2); v = normalized ? u / 65535.0 : u; }
            if (type == 5121) { uint8_t u; std::memcpy(&u, p, 1); v = normalized ? u / 255.0 : u; }
            out[e][c] = v;
        }
    return out;
}

// --- Reference animation (glTF 2.0 Appendix C) -------------------------------------------

std::vector<double> ref_sample(const RefAsset& a, const json& sampler, double t, bool rot) {
    const auto in = read_accessor(a, sampler["input"]);
    const auto out = read_accessor(a, sampler["output"]);
    std::vector<double> flat;
    for (const auto& e : out) flat.insert(flat.end(), e.begin(), e.end());
    const std::string mode = sampler.value("interpolation", "LINEAR");
    const bool cubic = mode == "CUBICSPLINE";
    const size_t n = in.size();
    const size_t c = flat.size() / (n * (cubic ? 3 : 1));
    auto key = [&](size_t k, size_t part) {  // part: 0 in-tangent, 1 value, 2 out-tangent
        const size_t off = cubic ? (3 * k + part) * c : k * c;
        return std::vector<double>(flat.begin() + off, flat.begin() + off + c);
    };
    auto normalize = [](std::vector<double> q) {
        double l = 0;
        for (double x : q) l += x * x;
        for (double& x : q) x /= std::sqrt(l);
        return q;
    };
    // glTF 2.0 3.5.3: rotations are unit quaternions. Key values written with 3-4
    // digits (SimpleSkin's 0.707) are normalized before use.
    if (t <= in[0][0]) return rot ? normalize(key(0, 1)) : key(0, 1);
    if (t >= in[n - 1][0]) return rot ? normalize(key(n - 1, 1)) : key(n - 1, 1);
    size_t k = 0;
    while (!(t >= in[k][0] && t < in[k + 1][0])) ++k;
    const double td = in[k + 1][0] - in[k][0];
    const double u = (t - in[k][0]) / td;
    std::vector<double> r(c);
    if (mode == "STEP") return rot ? normalize(key(k, 1)) : key(k, 1);
    if (mode == "LINEAR") {
        auto v0 = key(k, 1), v1 = key(k + 1, 1);
        if (!rot) {
            for (size_t i = 0; i < c; ++i) r[i] = v0[i] + u * (v1[i] - v0[i]);
            return r;
        }
        v0 = normalize(v0);
        v1 = normalize(v1);
        double d = 0;
        for (size_t i = 0; i < 4; ++i) d += v0[i] * v1[i];
        if (d < 0) {
            for (double& x : v1) x = -x;
            d = -d;
        }
        if (d > 0.9999999) {
            for (size_t i = 0; i < 4; ++i) r[i] = v0[i] + u * (v1[i] - v0[i]);
            return normalize(r);
        }
        const double th = std::acos(d);
        for (size_t i = 0; i < 4; ++i)
            r[i] = (std::sin((1 - u) * th) * v0[i] + std::sin(u * th) * v1[i]) / std::sin(th);
        return r;
    }
    const auto p0 = key(k, 1), m0 = key(k, 2), p1 = key(k + 1, 1), m1 = key(k + 1, 0);
    for (size_t i = 0; i < c; ++i)
        r[i] = (2 * u * u * u - 3 * u * u + 1) * p0[i] +
               (u * u * u - 2 * u * u + u) * td * m0[i] + (-2 * u * u * u + 3 * u * u) * p1[i] +
               (u * u * u - u * u) * td * m1[i];
    return rot ? normalize(r) : r;
}

struct RefTriangle {
    dvec3 p[3];
    dvec3 n[3];
    bool has_normals = false;
};
using RefKey = std::tuple<int, int, int>;  // node, mesh, primitive

struct RefPose {
    std::map<RefKey, std::vector<RefTriangle>> triangles;
    Bounds3 bounds;
};

// The whole reference pipeline: animation at time t (per-sampler clamp, or loop over
// the animation's max key time), world transforms, morph, skin.
RefPose ref_pose(const RefAsset& a, int anim, double t, bool loop) {
    const json& j = a.j;
    const size_t node_count = j["nodes"].size();
    std::vector<dvec3> T(node_count), S(node_count);
    std::vector<dquat> R(node_count);
    std::vector<std::vector<double>> W(node_count);
    std::vector<bool> animated_w(node_count, false);
    for (size_t i = 0; i < node_count; ++i) {
        const json& n = j["nodes"][i];
        auto vec = [&](const char* k, dvec3 d) {
            return n.contains(k) ? dvec3(n[k][0], n[k][1], n[k][2]) : d;
        };
        T[i] = vec("translation", dvec3(0));
        S[i] = vec("scale", dvec3(1));
        R[i] = n.contains("rotation")
                   ? glm::normalize(dquat(n["rotation"][3], n["rotation"][0],
                                          n["rotation"][1], n["rotation"][2]))
                   : dquat(1, 0, 0, 0);
    }
    if (anim >= 0) {
        const json& A = j["animations"][anim];
        if (loop) {
            double dur = 0;
            for (const json& s : A["samplers"]) {
                const auto in = read_accessor(a, s["input"]);
                dur = std::max(dur, in.back()[0]);
            }
            t = std::fmod(t, dur);
            if (t < 0) t += dur;
        }
        for (const json& ch : A["channels"]) {
            const int node = ch["target"]["node"];
            const std::string path = ch["target"]["path"];
            const auto v = ref_sample(a, A["samplers"][ch["sampler"].get<int>()], t,
                                      path == "rotation");
            if (path == "translation") T[node] = dvec3(v[0], v[1], v[2]);
            if (path == "scale") S[node] = dvec3(v[0], v[1], v[2]);
            if (path == "rotation") R[node] = dquat(v[3], v[0], v[1], v[2]);
            if (path == "weights") {
                W[node] = v;
                animated_w[node] = true;
            }
        }
    }
    std::vector<dmat4> world(node_count, dmat4(1));
    std::function<void(int, const dmat4&)> walk = [&](int i, const dmat4& parent) {
        const json& n = j["nodes"][i];
        dmat4 local(1);
        if (n.contains("matrix")) {
            double m[16];
            for (int k = 0; k < 16; ++k) m[k] = n["matrix"][k];
            local = glm::make_mat4(m);
        } else {
            local = glm::translate(dmat4(1), T[i]) * glm::mat4_cast(R[i]) *
                    glm::scale(dmat4(1), S[i]);
        }
        world[i] = parent * local;
        for (int c : n.value("children", std::vector<int>{})) walk(c, world[i]);
    };
    std::vector<bool> has_parent(node_count, false);
    for (const json& n : j["nodes"])
        for (int c : n.value("children", std::vector<int>{})) has_parent[c] = true;
    for (size_t i = 0; i < node_count; ++i)
        if (!has_parent[i]) walk(static_cast<int>(i), dmat4(1));

    RefPose out;
    std::vector<int> stack = j["scenes"][j.value("scene", 0)]["nodes"];
    while (!stack.empty()) {
        const int ni = stack.back();
        stack.pop_back();
        const json& n = j["nodes"][ni];
        for (int c : n.value("children", std::vector<int>{})) stack.push_back(c);
        if (!n.contains("mesh")) continue;
        const int mi = n["mesh"];
        const json& mesh = j["meshes"][mi];
        std::vector<double> weights = animated_w[ni] ? W[ni]
                                      : n.contains("weights") ? n["weights"].get<std::vector<double>>()
                                      : mesh.value("weights", std::vector<double>{});
        std::vector<dmat4> joint_mats;
        if (n.contains("skin")) {
            const json& skin = j["skins"][n["skin"].get<int>()];
            const auto ibm = read_accessor(a, skin["inverseBindMatrices"]);
            for (size_t k = 0; k < skin["joints"].size(); ++k)
                joint_mats.push_back(world[skin["joints"][k].get<int>()] *
                                     glm::make_mat4(ibm[k].data()));
        }
        for (size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
            const json& prim = mesh["primitives"][pi];
            const json& attr = prim["attributes"];
            auto pos = read_accessor(a, attr["POSITION"]);
            std::vector<std::vector<double>> nrm;
            if (attr.contains("NORMAL")) nrm = read_accessor(a, attr["NORMAL"]);
            const auto targets = prim.value("targets", json::array());
            for (size_t ti = 0; ti < targets.size() && ti < weights.size(); ++ti) {
                if (targets[ti].contains("POSITION")) {
                    const auto d = read_accessor(a, targets[ti]["POSITION"]);
                    for (size_t v = 0; v < pos.size(); ++v)
                        for (int c = 0; c < 3; ++c) pos[v][c] += weights[ti] * d[v][c];
                }
                if (!nrm.empty() && targets[ti].contains("NORMAL")) {
                    const auto d = read_accessor(a, targets[ti]["NORMAL"]);
                    for (size_t v = 0; v < pos.size(); ++v)
                        for (int c = 0; c < 3; ++c) nrm[v][c] += weights[ti] * d[v][c];
                }
            }
            std::vector<dmat4> vm(pos.size(), world[ni]);
            if (!joint_mats.empty()) {
                for (size_t v = 0; v < pos.size(); ++v) vm[v] = dmat4(0);
                for (int set = 0; attr.contains("JOINTS_" + std::to_string(set)); ++set) {
                    const auto J = read_accessor(a, attr["JOINTS_" + std::to_string(set)]);
                    const auto Wt = read_accessor(a, attr["WEIGHTS_" + std::to_string(set)]);
                    for (size_t v = 0; v < pos.size(); ++v)
                        for (int k = 0; k < 4; ++k)
                            vm[v] += Wt[v][k] * joint_mats[static_cast<size_t>(J[v][k])];
                }
            }
            std::vector<uint32_t> idx;
            if (prim.contains("indices")) {
                for (const auto& e : read_accessor(a, prim["indices"]))
                    idx.push_back(static_cast<uint32_t>(e[0]));
            } else {
                for (size_t v = 0; v < pos.size(); ++v) idx.push_back(static_cast<uint32_t>(v));
            }
            auto& tris = out.triangles[RefKey{ni, mi, static_cast<int>(pi)}];
            for (size_t t0 = 0; t0 + 2 < idx.size(); t0 += 3) {
                RefTriangle tri;
                tri.has_normals = !nrm.empty();
                for (int c = 0; c < 3; ++c) {
                    const uint32_t v = idx[t0 + c];
                    tri.p[c] = dvec3(vm[v] * dvec4(pos[v][0], pos[v][1], pos[v][2], 1.0));
                    if (tri.has_normals)
                        tri.n[c] = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(vm[v]))) *
                                                  dvec3(nrm[v][0], nrm[v][1], nrm[v][2]));
                    out.bounds.extend(vec3(tri.p[c]));
                }
                tris.push_back(tri);
            }
        }
    }
    return out;
}

// --- Comparison -----------------------------------------------------------------------

struct Placed {
    const RenderMesh* mesh;
    mat4 world_from_object;
};

// Compares our flattened scene with the reference, triangle by triangle, to within
// 1e-4 of the reference's bounding-box diagonal (the acceptance tolerance).
void compare(const FlatScene& flat, const RefPose& ref, const std::string& label) {
    const double tol = 1e-4 * ref.bounds.diagonal();
    std::map<RefKey, std::vector<Placed>> ours;
    for (const RenderMesh& m : flat.baked)
        ours[RefKey{m.node, m.mesh, m.primitive}].push_back({&m, mat4(1.0f)});
    for (const RenderInstance& inst : flat.instances)
        for (const RenderMesh& m : flat.prototypes[inst.prototype].primitives)
            ours[RefKey{inst.node, m.mesh, m.primitive}].push_back({&m, inst.world_from_object});
    ASSERT_EQ(ours.size(), ref.triangles.size()) << label;
    EXPECT_EQ(flat.dropped_triangles, 0u) << label;
    for (const auto& [key, tris] : ref.triangles) {
        const auto it = ours.find(key);
        ASSERT_NE(it, ours.end()) << label;
        ASSERT_EQ(it->second.size(), 1u) << label;
        const RenderMesh& m = *it->second[0].mesh;
        const mat4& w = it->second[0].world_from_object;
        const mat3 nw = glm::transpose(glm::inverse(mat3(w)));
        ASSERT_EQ(m.triangle_count(), tris.size()) << label;
        int bad = 0;
        for (size_t t = 0; t < tris.size() && bad < 5; ++t) {
            dvec3 p[3], n[3];
            for (int c = 0; c < 3; ++c) {
                const uint32_t v = m.indices[3 * t + c];
                p[c] = dvec3(transform_point(w, m.positions[v]));
                n[c] = dvec3(glm::normalize(nw * m.normals[v]));
            }
            // Our winding may be reversed for mirrored transforms: corners 1 and 2 swap.
            const bool same = glm::length(p[1] - tris[t].p[1]) <= glm::length(p[1] - tris[t].p[2]);
            const int map[3] = {0, same ? 1 : 2, same ? 2 : 1};
            for (int c = 0; c < 3; ++c) {
                const double err = glm::length(p[c] - tris[t].p[map[c]]);
                if (err > tol) {
                    ++bad;
                    ADD_FAILURE() << label << " node " << std::get<0>(key) << " triangle " << t
                                  << " corner " << c << ": error " << err << " > " << tol;
                }
                // Normals: angle below ~0.5 degrees (float skinning of unit vectors).
                if (tris[t].has_normals && glm::dot(n[c], tris[t].n[map[c]]) < 0.99996) {
                    ++bad;
                    ADD_FAILURE() << label << " node " << std::get<0>(key) << " triangle " << t
                                  << " corner " << c << ": normal off by "
                                  << std::acos(std::min(1.0, glm::dot(n[c], tris[t].n[map[c]])))
                                  << " rad";
                }
            }
        }
    }
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(flat.bounds.min[c], ref.bounds.min[c], tol) << label;
        EXPECT_NEAR(flat.bounds.max[c], ref.bounds.max[c], tol) << label;
    }
}

void check_asset(const std::string& model, const std::vector<double>& times) {
    if (!assets_present()) GTEST_SKIP() << "shared assets absent";
    RefAsset ref;
    ASSERT_TRUE(load_ref(asset_path(model), ref));
    Diagnostics d;
    ImportOptions io;
    io.load_images = false;
    Result<Scene> scene = import_gltf(asset_path(model), io, d);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const int anims = static_cast<int>(ref.j.value("animations", json::array()).size());
    for (int anim = -1; anim < anims; ++anim) {
        for (double t : times) {
            for (bool loop : {false, true}) {
                if (anim < 0 && loop) continue;
                PoseOptions o;
                o.animation = anim < 0 ? kRestPose : anim;
                o.time_s = static_cast<float>(t);
                o.policy = loop ? TimePolicy::Loop : TimePolicy::Clamp;
                Diagnostics pd;
                const Pose pose = evaluate_pose(*scene, o, pd);
                const FlatScene flat = flatten_scene(*scene, pose, FlattenOptions{}, pd);
                EXPECT_TRUE(pd.empty()) << model << ": " << pd.warnings[0];
                const std::string label = model + " anim " + std::to_string(anim) + " t " +
                                          std::to_string(t) + (loop ? " loop" : " clamp");
                // The reference gets the float time we evaluated (clamp/loop its own way).
                compare(flat, ref_pose(ref, anim, static_cast<float>(t), loop), label);
            }
        }
    }
}

// Times before, inside and after the key ranges, plus exact keys of common 24/30 fps grids.
const std::vector<double> kTimes = {-1.0, 0.0, 0.25, 0.5, 0.8, 1.0, 1.3333, 2.0, 3.7, 100.0};

TEST(PoseAssets, SimpleSkin) { check_asset("SimpleSkin", kTimes); }
TEST(PoseAssets, RiggedSimple) { check_asset("RiggedSimple", kTimes); }
TEST(PoseAssets, RiggedFigure) { check_asset("RiggedFigure", kTimes); }
TEST(PoseAssets, CesiumMan) { check_asset("CesiumMan", kTimes); }
TEST(PoseAssets, SimpleMorph) { check_asset("SimpleMorph", kTimes); }
TEST(PoseAssets, AnimatedMorphCube) { check_asset("AnimatedMorphCube", kTimes); }
TEST(PoseAssets, BoxAnimated) { check_asset("BoxAnimated", kTimes); }
TEST(PoseAssets, InterpolationTest) { check_asset("InterpolationTest", kTimes); }
TEST(PoseAssets, AnimatedTriangle) { check_asset("AnimatedTriangle", kTimes); }

// Hand-derived: SimpleSkin at t = 1 s has joint 1 (node 2, at (0,1,0), inverse bind
// T(0,-1,0)) rotated 90 degrees about Z, so a vertex p bound to it moves to
// R(p - (0,1,0)) + (0,1,0). Vertex (0.5, 2) (weight 1) -> (-1, 1.5); vertex (0.5, 0.5)
// (weights 0.75 joint 0 at identity, 0.25 joint 1) -> 0.75 (0.5,0.5) + 0.25 (0.5,1.5)
// = (0.5, 0.75). Over all 10 vertices: x in [-1, 0.5], y in [0, 1.5].
TEST(PoseAssets, SimpleSkinByHand) {
    if (!assets_present()) GTEST_SKIP() << "shared assets absent";
    Diagnostics d;
    Result<Scene> scene = import_gltf(asset_path("SimpleSkin"), ImportOptions{}, d);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    PoseOptions o;
    o.time_s = 1.0f;
    const FlatScene f = flatten_scene(*scene, evaluate_pose(*scene, o, d), FlattenOptions{}, d);
    constexpr float kTol = 2e-6f;  // float rounding of unit-sized coordinates
    EXPECT_NEAR(f.bounds.min.x, -1.0f, kTol);
    EXPECT_NEAR(f.bounds.max.x, 0.5f, kTol);
    EXPECT_NEAR(f.bounds.min.y, 0.0f, kTol);
    EXPECT_NEAR(f.bounds.max.y, 1.5f, kTol);
    ASSERT_EQ(f.baked.size(), 1u);
    bool found_tip = false, found_mid = false;
    for (const vec3& p : f.baked[0].positions) {
        found_tip = found_tip || glm::length(p - vec3(-1.0f, 1.5f, 0.0f)) < kTol;
        found_mid = found_mid || glm::length(p - vec3(0.5f, 0.75f, 0.0f)) < kTol;
    }
    EXPECT_TRUE(found_tip);
    EXPECT_TRUE(found_mid);
    EXPECT_EQ(f.triangle_count, 8u);
}

// Hand-derived: AnimatedTriangle turns about +Z by 90 degrees per quarter second; the
// triangle (0,0,0) (1,0,0) (0,1,0) at 0.25 s is (0,0,0) (0,1,0) (-1,0,0); looping,
// 1.25 s is the same pose, and clamped, 1.25 s is the last key (a full turn).
TEST(PoseAssets, AnimatedTriangleByHand) {
    if (!assets_present()) GTEST_SKIP() << "shared assets absent";
    Diagnostics d;
    Result<Scene> scene = import_gltf(asset_path("AnimatedTriangle"), ImportOptions{}, d);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    constexpr float kTol = 1e-6f;  // float rounding of unit-sized coordinates
    auto bounds_at = [&](float t, TimePolicy policy) {
        PoseOptions o;
        o.time_s = t;
        o.policy = policy;
        return flatten_scene(*scene, evaluate_pose(*scene, o, d), FlattenOptions{}, d).bounds;
    };
    for (const Bounds3& b : {bounds_at(0.25f, TimePolicy::Clamp), bounds_at(1.25f, TimePolicy::Loop)}) {
        EXPECT_NEAR(b.min.x, -1.0f, kTol);
        EXPECT_NEAR(b.max.x, 0.0f, kTol);
        EXPECT_NEAR(b.min.y, 0.0f, kTol);
        EXPECT_NEAR(b.max.y, 1.0f, kTol);
    }
    const Bounds3 last = bounds_at(1.25f, TimePolicy::Clamp);
    EXPECT_NEAR(last.min.x, 0.0f, kTol);
    EXPECT_NEAR(last.max.x, 1.0f, kTol);
    EXPECT_NEAR(last.max.y, 1.0f, kTol);
}

}  // namespace
}  // namespace glint
