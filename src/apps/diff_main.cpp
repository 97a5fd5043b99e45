// glint diff: visual review of two versions of an asset (or two images). Assets are
// rendered with identical settings, seed and camera (one orbit framing per view on the
// union of both posed bounds), compared per view with a noise-aware changed-pixel test
// (per-pixel variance from the render), mean/max error, PSNR and LDR-FLIP, and
// summarised structurally (nodes, meshes, materials, textures, animations).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "common/asset.h"
#include "common/exit_codes.h"
#include "common/jobs.h"
#include "common/subcommands.h"
#include "common/thread_limit.h"
#include "glint/image_diff.h"

namespace glint::apps {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kCommand = "glint diff";
// Mid grey behind transparent pixels in the comparison images: what a reviewer sees.
constexpr uint8_t kGrey = 128;

struct View {
    std::string name;
    float azimuth_deg = 0.0f;
    float elevation_deg = 0.0f;
};

// Named views; anything else may be given as "AZ/EL" in degrees.
bool parse_view(const std::string& text, View& view) {
    static const std::map<std::string, std::pair<float, float>> kNamed = {
        {"front", {0.0f, 0.0f}},   {"three-quarter", {35.0f, 20.0f}},
        {"side", {90.0f, 0.0f}},   {"right", {90.0f, 0.0f}},
        {"left", {-90.0f, 0.0f}},  {"back", {180.0f, 0.0f}},
        {"top", {0.0f, 90.0f}},    {"bottom", {0.0f, -90.0f}},
    };
    auto it = kNamed.find(text);
    if (it != kNamed.end()) {
        view = {text, it->second.first, it->second.second};
        return true;
    }
    float az = 0, el = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%f/%f%c", &az, &el, &tail) == 2 && std::isfinite(az) &&
        std::isfinite(el) && el >= -90 && el <= 90) {
        view = {fmt::format("az{:g}_el{:g}", az, el), az, el};
        return true;
    }
    return false;
}

bool is_image_path(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".png" || ext == ".exr" || ext == ".jpg" || ext == ".jpeg" || ext == ".hdr" ||
           ext == ".tif" || ext == ".tiff" || ext == ".webp" || ext == ".bmp" || ext == ".tga";
}

// ---------------------------------------------------------------------------------------
// Structural comparison of two imported scenes

template <typename T>
std::vector<std::string> element_keys(const std::vector<T>& items) {
    std::map<std::string, int> count;
    for (const T& t : items) ++count[t.name];
    std::vector<std::string> keys;
    for (size_t i = 0; i < items.size(); ++i) {
        const std::string& n = items[i].name;
        keys.push_back(!n.empty() && count[n] == 1 ? "'" + n + "'" : "#" + std::to_string(i));
    }
    return keys;
}

std::string vec_text(const float* v, int n) {
    std::string s = "(";
    for (int i = 0; i < n; ++i) s += fmt::format("{}{:.4g}", i ? ", " : "", v[i]);
    return s + ")";
}

// Matches elements by unique name (else by index) and calls `modified` for pairs,
// reporting added/removed ones as "<kind> <key>: added/removed".
template <typename T, typename F>
void compare_lists(const char* kind, const std::vector<T>& a, const std::vector<T>& b,
                   std::vector<std::string>& out, F modified) {
    const std::vector<std::string> ka = element_keys(a), kb = element_keys(b);
    std::map<std::string, size_t> ib;
    for (size_t i = 0; i < kb.size(); ++i) ib[kb[i]] = i;
    std::set<std::string> seen;
    for (size_t i = 0; i < ka.size(); ++i) {
        auto it = ib.find(ka[i]);
        if (it == ib.end()) {
            out.push_back(fmt::format("{} {}: removed", kind, ka[i]));
            continue;
        }
        seen.insert(ka[i]);
        std::vector<std::string> what;
        modified(a[i], b[it->second], what);
        for (const std::string& w : what) out.push_back(fmt::format("{} {}: {}", kind, ka[i], w));
    }
    for (size_t i = 0; i < kb.size(); ++i)
        if (!seen.count(kb[i])) out.push_back(fmt::format("{} {}: added", kind, kb[i]));
}

std::vector<std::string> compare_structure(const Scene& a, const Scene& b) {
    std::vector<std::string> out;
    compare_lists("node", a.nodes, b.nodes, out,
                  [](const Node& x, const Node& y, std::vector<std::string>& w) {
        if (x.has_matrix != y.has_matrix || (x.has_matrix && x.matrix != y.matrix))
            w.push_back("matrix changed");
        // glTF 2.0, 3.5.3: a node with a matrix has no TRS, so only one pair applies.
        const bool trs = !x.has_matrix && !y.has_matrix;
        if (trs && x.translation != y.translation)
            w.push_back("translation changed " + vec_text(&x.translation.x, 3) + " -> " +
                        vec_text(&y.translation.x, 3));
        if (trs && x.rotation != y.rotation) w.push_back("rotation changed");
        if (trs && x.scale != y.scale)
            w.push_back("scale changed " + vec_text(&x.scale.x, 3) + " -> " +
                        vec_text(&y.scale.x, 3));
        if (x.mesh != y.mesh) w.push_back("mesh changed");
        if (x.skin != y.skin) w.push_back("skin changed");
        if (x.camera != y.camera) w.push_back("camera changed");
        if (x.light != y.light) w.push_back("light changed");
        if (x.children != y.children) w.push_back("children changed");
        if (x.weights != y.weights) w.push_back("morph weights changed");
        if (x.instances.size() != y.instances.size() ||
            !std::equal(x.instances.begin(), x.instances.end(), y.instances.begin()))
            w.push_back("instances changed");
    });
    compare_lists("mesh", a.meshes, b.meshes, out,
                  [](const Mesh& x, const Mesh& y, std::vector<std::string>& w) {
        if (x.primitives.size() != y.primitives.size()) {
            w.push_back(fmt::format("primitive count {} -> {}", x.primitives.size(),
                                    y.primitives.size()));
            return;
        }
        for (size_t i = 0; i < x.primitives.size(); ++i) {
            const Primitive& p = x.primitives[i];
            const Primitive& q = y.primitives[i];
            std::vector<std::string> parts;
            if (p.positions != q.positions) parts.push_back("POSITION");
            if (p.normals != q.normals) parts.push_back("NORMAL");
            if (p.tangents != q.tangents) parts.push_back("TANGENT");
            if (p.texcoords != q.texcoords) parts.push_back("TEXCOORD");
            if (p.colors != q.colors) parts.push_back("COLOR");
            if (p.joints != q.joints || p.weights != q.weights) parts.push_back("skinning");
            if (p.indices != q.indices) parts.push_back("indices");
            if (p.targets.size() != q.targets.size()) parts.push_back("morph targets");
            if (p.material != q.material) parts.push_back("material");
            const auto mapping = [](const Primitive::VariantMaterial& v) {
                return std::make_pair(v.variant, v.material);
            };
            if (!std::equal(p.variant_materials.begin(), p.variant_materials.end(),
                            q.variant_materials.begin(), q.variant_materials.end(),
                            [&](const auto& u, const auto& v) { return mapping(u) == mapping(v); }))
                parts.push_back("variant mappings");
            if (parts.empty()) continue;
            std::string list;
            for (const std::string& s : parts) list += (list.empty() ? "" : ", ") + s;
            w.push_back(fmt::format("primitive {}: {} changed ({} -> {} triangles)", i, list,
                                    p.triangle_count(), q.triangle_count()));
        }
        if (x.weights != y.weights) w.push_back("default morph weights changed");
    });
    compare_lists("material", a.materials, b.materials, out,
                  [](const Material& x, const Material& y, std::vector<std::string>& w) {
        auto tex = [&](const char* name, const TextureRef& p, const TextureRef& q) {
            if (p.texture != q.texture || p.tex_coord != q.tex_coord || p.scale != q.scale ||
                p.transform.present != q.transform.present ||
                p.transform.offset != q.transform.offset ||
                p.transform.scale != q.transform.scale ||
                p.transform.rotation != q.transform.rotation)
                w.push_back(std::string(name) + " changed");
        };
        auto factor = [&](const char* name, float p, float q) {
            if (p != q) w.push_back(fmt::format("{} changed {:.4g} -> {:.4g}", name, p, q));
        };
        auto color = [&](const char* name, const float* p, const float* q, int n) {
            if (!std::equal(p, p + n, q))
                w.push_back(std::string(name) + " changed " + vec_text(p, n) + " -> " +
                            vec_text(q, n));
        };
        color("baseColorFactor", &x.base_color_factor.x, &y.base_color_factor.x, 4);
        tex("baseColorTexture", x.base_color_texture, y.base_color_texture);
        factor("metallicFactor", x.metallic_factor, y.metallic_factor);
        factor("roughnessFactor", x.roughness_factor, y.roughness_factor);
        tex("metallicRoughnessTexture", x.metallic_roughness_texture,
            y.metallic_roughness_texture);
        tex("normalTexture", x.normal_texture, y.normal_texture);
        tex("occlusionTexture", x.occlusion_texture, y.occlusion_texture);
        color("emissiveFactor", &x.emissive_factor.x, &y.emissive_factor.x, 3);
        tex("emissiveTexture", x.emissive_texture, y.emissive_texture);
        if (x.emissive_strength != y.emissive_strength) w.push_back("emissiveStrength changed");
        if (x.alpha_mode != y.alpha_mode) w.push_back("alphaMode changed");
        if (x.alpha_cutoff != y.alpha_cutoff) w.push_back("alphaCutoff changed");
        if (x.double_sided != y.double_sided) w.push_back("doubleSided changed");
        if (x.unlit != y.unlit) w.push_back("KHR_materials_unlit changed");
        factor("ior", x.ior, y.ior);
        factor("specularFactor", x.specular_factor, y.specular_factor);
        tex("specularTexture", x.specular_texture, y.specular_texture);
        color("specularColorFactor", &x.specular_color_factor.x, &y.specular_color_factor.x, 3);
        tex("specularColorTexture", x.specular_color_texture, y.specular_color_texture);
        factor("clearcoatFactor", x.clearcoat_factor, y.clearcoat_factor);
        tex("clearcoatTexture", x.clearcoat_texture, y.clearcoat_texture);
        factor("clearcoatRoughnessFactor", x.clearcoat_roughness_factor,
               y.clearcoat_roughness_factor);
        tex("clearcoatRoughnessTexture", x.clearcoat_roughness_texture,
            y.clearcoat_roughness_texture);
        tex("clearcoatNormalTexture", x.clearcoat_normal_texture, y.clearcoat_normal_texture);
        factor("transmissionFactor", x.transmission_factor, y.transmission_factor);
        tex("transmissionTexture", x.transmission_texture, y.transmission_texture);
        factor("diffuseTransmissionFactor", x.diffuse_transmission_factor,
               y.diffuse_transmission_factor);
        tex("diffuseTransmissionTexture", x.diffuse_transmission_texture,
            y.diffuse_transmission_texture);
        color("diffuseTransmissionColorFactor", &x.diffuse_transmission_color_factor.x,
              &y.diffuse_transmission_color_factor.x, 3);
        tex("diffuseTransmissionColorTexture", x.diffuse_transmission_color_texture,
            y.diffuse_transmission_color_texture);
        factor("thicknessFactor", x.thickness_factor, y.thickness_factor);
        factor("attenuationDistance", x.attenuation_distance, y.attenuation_distance);
        color("attenuationColor", &x.attenuation_color.x, &y.attenuation_color.x, 3);
        factor("dispersion", x.dispersion, y.dispersion);
        color("sheenColorFactor", &x.sheen_color_factor.x, &y.sheen_color_factor.x, 3);
        tex("sheenColorTexture", x.sheen_color_texture, y.sheen_color_texture);
        factor("sheenRoughnessFactor", x.sheen_roughness_factor, y.sheen_roughness_factor);
        tex("sheenRoughnessTexture", x.sheen_roughness_texture, y.sheen_roughness_texture);
        factor("anisotropyStrength", x.anisotropy_strength, y.anisotropy_strength);
        factor("anisotropyRotation", x.anisotropy_rotation, y.anisotropy_rotation);
        tex("anisotropyTexture", x.anisotropy_texture, y.anisotropy_texture);
        factor("iridescenceFactor", x.iridescence_factor, y.iridescence_factor);
        tex("iridescenceTexture", x.iridescence_texture, y.iridescence_texture);
        factor("iridescenceIor", x.iridescence_ior, y.iridescence_ior);
        factor("iridescenceThicknessMinimum", x.iridescence_thickness_min,
               y.iridescence_thickness_min);
        factor("iridescenceThicknessMaximum", x.iridescence_thickness_max,
               y.iridescence_thickness_max);
        tex("iridescenceThicknessTexture", x.iridescence_thickness_texture,
            y.iridescence_thickness_texture);
    });
    compare_lists("texture", a.textures, b.textures, out,
                  [&](const Texture& x, const Texture& y, std::vector<std::string>& w) {
        if (x.sampler != y.sampler) w.push_back("sampler changed");
        if (x.image != y.image) {
            w.push_back("source image changed");
            return;
        }
        if (x.image < 0) return;
        const Image& p = a.images[static_cast<size_t>(x.image)];
        const Image& q = b.images[static_cast<size_t>(y.image)];
        if (p.width != q.width || p.height != q.height)
            w.push_back(fmt::format("image size {}x{} -> {}x{}", p.width, p.height, q.width,
                                    q.height));
        else if (p.pixels != q.pixels || p.encoded != q.encoded)
            w.push_back("image pixels changed");
    });
    compare_lists("animation", a.animations, b.animations, out,
                  [](const Animation& x, const Animation& y, std::vector<std::string>& w) {
        if (x.channels.size() != y.channels.size())
            w.push_back(fmt::format("channel count {} -> {}", x.channels.size(),
                                    y.channels.size()));
        if (x.duration_s != y.duration_s)
            w.push_back(fmt::format("duration {:.4g} s -> {:.4g} s", x.duration_s, y.duration_s));
        bool keys = x.samplers.size() != y.samplers.size();
        for (size_t i = 0; !keys && i < x.samplers.size(); ++i)
            keys = x.samplers[i].times != y.samplers[i].times ||
                   x.samplers[i].values != y.samplers[i].values ||
                   x.samplers[i].interpolation != y.samplers[i].interpolation;
        if (keys) w.push_back("keyframes changed");
    });
    auto counts = [&](const char* kind, size_t na, size_t nb) {
        if (na != nb) out.push_back(fmt::format("{} count {} -> {}", kind, na, nb));
    };
    counts("cameras", a.cameras.size(), b.cameras.size());
    counts("lights", a.lights.size(), b.lights.size());
    counts("skins", a.skins.size(), b.skins.size());
    // KHR_materials_variants: the variants by index (what --variant N selects).
    if (a.variants != b.variants)
        out.push_back(fmt::format("variants [{}] -> [{}]", fmt::join(a.variants, ", "),
                                  fmt::join(b.variants, ", ")));
    return out;
}

// ---------------------------------------------------------------------------------------
// Per-view comparison

// RGBA8 (straight alpha, sRGB) over grey as a FloatImage R, G, B in [0, 1] (display
// encoded): the picture a reviewer compares, for FLIP and the display metrics.
FloatImage display_image(const std::vector<uint8_t>& rgba, int w, int h) {
    const std::vector<uint8_t> flat = composite_over_grey(rgba, kGrey);
    FloatImage img(w, h, {"R", "G", "B"});
    for (size_t p = 0; p < static_cast<size_t>(w) * static_cast<size_t>(h); ++p)
        for (size_t c = 0; c < 3; ++c) img.data[p * 3 + c] = flat[p * 4 + c] / 255.0f;
    return img;
}

struct ViewResult {
    View view;
    std::vector<uint8_t> a, b;  // RGBA8
    int w = 0, h = 0;
    DiffReport changed;         // noise-aware changed pixels (linear, or as stored)
    DiffReport display;         // errors of the display pictures
    double flip_mean = 0.0;
    std::vector<uint8_t> heatmap;
    std::string verdict = "unchanged";
};

Status compare_view(ViewResult& v, const FloatImage& la, const FloatImage& lb,
                    const DiffThresholds& changed_thresholds, NoiseImage na, NoiseImage nb) {
    Result<DiffReport> changed = compare_images(la, lb, changed_thresholds, na, nb);
    if (!changed) return changed.error();
    v.changed = *changed;
    const FloatImage da = display_image(v.a, v.w, v.h), db = display_image(v.b, v.w, v.h);
    Result<DiffReport> display = compare_images(da, db);
    if (!display) return display.error();
    v.display = *display;
    Result<FloatImage> flip = compute_flip(da, db);
    if (!flip) return flip.error();
    double sum = 0;
    for (float f : flip->data) sum += f;
    v.flip_mean = flip->data.empty() ? 0.0 : sum / static_cast<double>(flip->data.size());
    // FLIP is in [0, 1] by construction: a fixed scale keeps heatmaps comparable.
    v.heatmap = make_diff_image(*flip, 1.0f);
    return Status::success();
}

std::vector<std::string> present_channels(const FloatImage& a, const FloatImage& b) {
    std::vector<std::string> out;
    for (const char* c : {"R", "G", "B", "A"})
        if (a.find_channel(c) >= 0 && b.find_channel(c) >= 0) out.push_back(c);
    return out;
}

std::string html_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

}  // namespace

int diff_main(int argc, char** argv) {
    const auto start = std::chrono::steady_clock::now();
    CLI::App app{
        "Compare two versions of a glTF/GLB asset (rendered with identical settings, seed\n"
        "and cameras framed on the union of both posed bounds, one render per --views\n"
        "entry) or two images. A pixel counts as changed when |A - B| exceeds 5 standard\n"
        "errors of the renders' own per-pixel noise (plus half an 8-bit step). Per view:\n"
        "mean/max error, PSNR and LDR-FLIP (Andersson et al. 2020) of the displayed\n"
        "pictures, the changed fraction and its bounding box; for assets also a structural\n"
        "summary (nodes, meshes, materials, textures, animations).\n"
        "Exit status: 0 no change (changed fraction <= --warn in every view), 1 changed\n"
        "beyond --threshold in some view, 5 beyond --warn only, 2 error (unreadable input,\n"
        "image size mismatch, failed render), 3 bad usage.",
        kCommand};
    std::string file_a, file_b, out_dir, report_path, html_path, views_text =
        "front,three-quarter,top";
    double threshold = 0.001, warn = 0.0;
    int size = 256;
    bool quiet = false;
    float fill = 0.9f, fov = 40.0f;
    PoseArgs pose_args;
    RenderArgs render_args;
    app.add_option("A", file_a, "reference: .gltf/.glb asset or an image")->required();
    app.add_option("B", file_b, "candidate: the same kind as A")->required();
    app.add_option("-o,--out", out_dir,
                   "directory for <view>_a.png, <view>_b.png, <view>_heatmap.png, "
                   "<view>_triptych.png");
    app.add_option("--threshold", threshold,
                   "changed-pixel fraction above which a view counts as changed (exit 1)")
        ->capture_default_str();
    app.add_option("--warn", warn,
                   "changed-pixel fraction above which a view counts as a warning (exit 5)")
        ->capture_default_str();
    app.add_option("--size", size, "render side in pixels (assets)")->capture_default_str();
    app.add_option("--views", views_text,
                   "comma-separated: front, three-quarter, side/right, left, back, top, "
                   "bottom, or AZ/EL degrees")->capture_default_str();
    app.add_option("--fill", fill, "fraction of the image the union of both models fills")
        ->capture_default_str();
    app.add_option("--fov", fov, "vertical field of view, degrees")->capture_default_str();
    app.add_option("--report", report_path, "JSON report file");
    app.add_option("--html", html_path, "self-contained HTML report (swipe/flicker per view)");
    app.add_flag("-q,--quiet", quiet, "no summary on stdout");
    add_pose_options(app, pose_args);
    add_render_options(app, render_args, 32);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }
    const ThreadLimit thread_limit(render_args.threads);
    auto usage = [&](const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", kCommand, message.c_str());
        return exit_code::kUsage;
    };
    auto error = [&](const std::string& message) {
        std::fprintf(stderr, "%s: error: %s\n", kCommand, message.c_str());
        return exit_code::kError;
    };
    if (!(threshold >= 0) || !(warn >= 0)) return usage("--threshold and --warn must be >= 0");
    if (size < 1 || size > 16384) return usage("--size must be in 1..16384");
    std::vector<View> views;
    {
        std::stringstream ss(views_text);
        std::string item;
        while (std::getline(ss, item, ',')) {
            View v;
            if (!parse_view(item, v)) return usage("--views: unknown view '" + item + "'");
            views.push_back(v);
        }
        if (views.empty()) return usage("--views is empty");
    }
    Result<ToneMapOptions> tonemap = make_tonemap_options(render_args);
    if (!tonemap) return usage(tonemap.error().message);
    const bool images = is_image_path(file_a);
    if (images != is_image_path(file_b))
        return usage("A and B must both be assets or both be images");

    std::vector<ViewResult> results;
    std::vector<std::string> structure;
    json settings_json;
    if (images) {
        ImageFileInfo ia, ib;
        Result<FloatImage> a = read_image(file_a, &ia);
        if (!a) return error(a.error().message);
        Result<FloatImage> b = read_image(file_b, &ib);
        if (!b) return error(b.error().message);
        if (a->width != b->width || a->height != b->height)
            return error(fmt::format("image sizes differ: {} is {}x{}, {} is {}x{}", file_a,
                                     a->width, a->height, file_b, b->width, b->height));
        ViewResult v;
        v.view = {"image", 0, 0};
        v.w = a->width;
        v.h = a->height;
        Result<std::vector<uint8_t>> ra = image_rgba8(*a, ia, *tonemap);
        if (!ra) return error(file_a + ": " + ra.error().message);
        Result<std::vector<uint8_t>> rb = image_rgba8(*b, ib, *tonemap);
        if (!rb) return error(file_b + ": " + rb.error().message);
        v.a = std::move(*ra);
        v.b = std::move(*rb);
        DiffThresholds t;
        t.channels = present_channels(*a, *b);
        if (t.channels.empty()) return error("the images share none of the channels R, G, B, A");
        // glint's own EXRs carry variance.Y / samples.N: use them when both have them.
        const bool noisy = a->find_channel("variance.Y") >= 0 && a->find_channel("samples.N") >= 0 &&
                           b->find_channel("variance.Y") >= 0 && b->find_channel("samples.N") >= 0;
        if (Status s = compare_view(v, *a, *b, t, noisy ? NoiseImage{&*a} : NoiseImage{},
                                    noisy ? NoiseImage{&*b} : NoiseImage{});
            !s)
            return error(s.error().message);
        results.push_back(std::move(v));
    } else {
        Diagnostics diagnostics;
        int failure_a = exit_code::kError;
        Result<LoadedAsset> a =
            load_posed_asset(file_a, pose_args, ImportOptions{}, diagnostics, &failure_a);
        print_warnings(kCommand, diagnostics);
        diagnostics.warnings.clear();
        if (!a) {
            error(a.error().message);
            return failure_a;  // kUsage for a --time/--scene/--animation it lacks
        }
        int failure_b = exit_code::kError;
        Result<LoadedAsset> b =
            load_posed_asset(file_b, pose_args, ImportOptions{}, diagnostics, &failure_b);
        print_warnings(kCommand, diagnostics);
        diagnostics.warnings.clear();
        if (!b) {
            error(b.error().message);
            return failure_b;  // kUsage for a --time/--scene/--animation it lacks
        }
        structure = compare_structure(a->scene, b->scene);

        RenderSettings settings;
        EnvironmentHolder env_holder;
        if (Status s = apply_render_args(render_args, settings, env_holder); !s)
            return usage(s.error().message);
        settings.width = settings.height = size;
        settings_json = {{"size", size}, {"spp", settings.spp}, {"seed", settings.seed},
                         {"environment", settings.environment.description}};
        const std::vector<FramingInfo> framing = {
            compute_framing_info(a->scene, a->pose, diagnostics),
            compute_framing_info(b->scene, b->pose, diagnostics)};
        for (const View& view : views) {
            // One framing per view on the union of both assets, shared by A and B.
            CameraSpec cam;
            cam.elevation_deg = view.elevation_deg;
            cam.fill = fill;
            cam.yfov_deg = fov;
            const OrbitFramingInfo orbit =
                compute_orbit(framing, {view.azimuth_deg}, cam, size, size);
            cam.mode = CameraMode::Orbit;
            cam.azimuth_deg = view.azimuth_deg;
            cam.orbit_target = orbit.target;
            cam.orbit_distance = orbit.distance;
            cam.orbit_znear = orbit.znear;
            cam.orbit_zfar = orbit.zfar;
            settings.camera = cam;
            ViewResult v;
            v.view = view;
            v.w = v.h = size;
            Result<RenderResult> ra = render_frame(a->scene, a->pose, settings, diagnostics);
            if (!ra) return error(file_a + ": " + ra.error().message);
            Result<RenderResult> rb = render_frame(b->scene, b->pose, settings, diagnostics);
            if (!rb) return error(file_b + ": " + rb.error().message);
            print_warnings(kCommand, diagnostics);
            diagnostics.warnings.clear();
            ToneMapOptions o = *tonemap;
            if (o.background == BackgroundMode::Environment) o.background_radiance = &ra->background;
            Result<std::vector<uint8_t>> pa = tonemap_to_rgba8(ra->image, o);
            if (o.background == BackgroundMode::Environment) o.background_radiance = &rb->background;
            Result<std::vector<uint8_t>> pb = tonemap_to_rgba8(rb->image, o);
            if (!pa || !pb) return error(!pa ? pa.error().message : pb.error().message);
            v.a = std::move(*pa);
            v.b = std::move(*pb);
            DiffThresholds t;
            t.channels = {"R", "G", "B", "A"};
            if (Status s = compare_view(v, ra->image, rb->image, t, NoiseImage{&ra->image},
                                        NoiseImage{&rb->image});
                !s)
                return error(s.error().message);
            results.push_back(std::move(v));
        }
    }

    // Verdicts.
    int exit_status = exit_code::kOk;
    for (ViewResult& v : results) {
        if (v.changed.changed_fraction > threshold) {
            v.verdict = "changed";
            exit_status = exit_code::kDiffChanged;
        } else if (v.changed.changed_fraction > warn) {
            v.verdict = "warn";
            if (exit_status == exit_code::kOk) exit_status = exit_code::kDiffWarn;
        }
    }
    const char* overall = exit_status == exit_code::kDiffChanged ? "changed"
                          : exit_status == exit_code::kDiffWarn  ? "warn"
                                                                 : "unchanged";

    // Images: -o DIR, or a scratch folder when only the HTML needs them.
    std::error_code ec;
    fs::path image_dir = out_dir;
    bool scratch = false;
    if (out_dir.empty() && !html_path.empty()) {
        image_dir = fs::temp_directory_path(ec) / fmt::format("glint-diff-{}", ::getpid());
        scratch = true;
    }
    std::vector<json> view_files(results.size());
    if (!image_dir.empty()) {
        fs::create_directories(image_dir, ec);
        if (ec) return error(image_dir.string() + ": cannot create the directory: " + ec.message());
        for (size_t i = 0; i < results.size(); ++i) {
            const ViewResult& v = results[i];
            const int tw = v.w * 3;
            std::vector<uint8_t> trip(static_cast<size_t>(tw) * static_cast<size_t>(v.h) * 4, 0);
            blit_rgba(trip, tw, v.h, composite_over_grey(v.a, kGrey), v.w, v.h, 0, 0);
            blit_rgba(trip, tw, v.h, composite_over_grey(v.b, kGrey), v.w, v.h, v.w, 0);
            blit_rgba(trip, tw, v.h, v.heatmap, v.w, v.h, 2 * v.w, 0);
            const std::string stem = (image_dir / v.view.name).string();
            const std::vector<std::tuple<std::string, const std::vector<uint8_t>*, int>> files = {
                {stem + "_a.png", &v.a, v.w}, {stem + "_b.png", &v.b, v.w},
                {stem + "_heatmap.png", &v.heatmap, v.w}, {stem + "_triptych.png", &trip, tw}};
            for (const auto& [path, px, w] : files) {
                if (Status s = write_png(path, *px, w, v.h, ImageMetadata{}); !s)
                    return error(s.error().message);
            }
            if (!scratch)
                view_files[i] = {{"a", stem + "_a.png"}, {"b", stem + "_b.png"},
                                 {"heatmap", stem + "_heatmap.png"},
                                 {"triptych", stem + "_triptych.png"}};
        }
    }

    // JSON report.
    json report;
    report["a"] = file_a;
    report["b"] = file_b;
    report["kind"] = images ? "images" : "assets";
    report["threshold"] = threshold;
    report["warn"] = warn;
    report["verdict"] = overall;
    report["exit_code"] = exit_status;
    if (!settings_json.is_null()) report["settings"] = settings_json;
    report["views"] = json::array();
    for (size_t i = 0; i < results.size(); ++i) {
        const ViewResult& v = results[i];
        json j;
        j["name"] = v.view.name;
        if (!images) {
            j["azimuth"] = v.view.azimuth_deg;
            j["elevation"] = v.view.elevation_deg;
        }
        j["width"] = v.w;
        j["height"] = v.h;
        j["mean_abs_error"] = v.display.mean_abs_error;
        j["max_abs_error"] = v.display.max_abs_error;
        j["rmse"] = v.display.rmse;
        j["psnr_db"] = std::isfinite(v.display.psnr_db) ? json(v.display.psnr_db) : json(nullptr);
        j["flip_mean"] = v.flip_mean;
        j["changed_pixels"] = v.changed.changed_pixels;
        j["changed_fraction"] = v.changed.changed_fraction;
        j["changed_bbox"] = v.changed.changed_x0 < 0
                                ? json(nullptr)
                                : json::array({v.changed.changed_x0, v.changed.changed_y0,
                                               v.changed.changed_x1, v.changed.changed_y1});
        j["verdict"] = v.verdict;
        if (!view_files[i].is_null()) j["images"] = view_files[i];
        report["views"].push_back(j);
    }
    report["structure"] = structure;
    if (!report_path.empty()) {
        std::ofstream f(report_path);
        f << report.dump(2) << "\n";
        if (!f) return error(report_path + ": cannot write the report");
    }

    // HTML report: everything inline, a swipe slider and a flicker toggle per view.
    if (!html_path.empty()) {
        std::string h;
        h += "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>glint diff</title>\n"
             "<style>body{font-family:sans-serif;margin:1em;background:#222;color:#eee}"
             ".v{margin-bottom:2em}.cmp{position:relative;display:inline-block;"
             "background:repeating-conic-gradient(#777 0 25%,#999 0 50%) 0 0/16px 16px}"
             ".cmp img{display:block}.top{position:absolute;left:0;top:0;overflow:hidden;"
             "height:100%;border-right:1px solid #f80}.top img{max-width:none}"
             "table{border-collapse:collapse}td{padding:2px 8px}"
             ".changed{color:#f66}.warn{color:#fc6}.unchanged{color:#6f6}</style></head><body>\n";
        h += fmt::format("<h1>glint diff: <span class=\"{}\">{}</span></h1>\n", overall, overall);
        h += "<p>A: " + html_escape(file_a) + "<br>B: " + html_escape(file_b) + "</p>\n";
        if (!structure.empty()) {
            h += "<h2>Structure</h2><ul>";
            for (const std::string& s : structure) h += "<li>" + html_escape(s) + "</li>";
            h += "</ul>\n";
        }
        for (size_t i = 0; i < results.size(); ++i) {
            const ViewResult& v = results[i];
            const std::string stem = (image_dir / v.view.name).string();
            std::string pa, pb, ph;
            if (!read_file_bytes(stem + "_a.png", pa) || !read_file_bytes(stem + "_b.png", pb) ||
                !read_file_bytes(stem + "_heatmap.png", ph))
                return error("cannot read back the view images for the HTML report");
            const std::string ua = "data:image/png;base64," + base64_encode(pa);
            const std::string ub = "data:image/png;base64," + base64_encode(pb);
            const std::string uh = "data:image/png;base64," + base64_encode(ph);
            const json& j = report["views"][i];
            h += fmt::format("<div class=\"v\"><h2>{} <span class=\"{}\">{}</span></h2>\n",
                             html_escape(v.view.name), v.verdict, v.verdict);
            h += fmt::format("<table><tr><td>changed</td><td>{} px ({:.4f}%)</td></tr>"
                             "<tr><td>bbox</td><td>{}</td></tr><tr><td>FLIP</td><td>{:.5f}"
                             "</td></tr><tr><td>PSNR</td><td>{}</td></tr><tr><td>mean / max"
                             "</td><td>{:.5f} / {:.5f}</td></tr></table>\n",
                             v.changed.changed_pixels, 100.0 * v.changed.changed_fraction,
                             j["changed_bbox"].dump(), v.flip_mean,
                             std::isfinite(v.display.psnr_db)
                                 ? fmt::format("{:.2f} dB", v.display.psnr_db)
                                 : std::string("identical"),
                             v.display.mean_abs_error, v.display.max_abs_error);
            h += fmt::format(
                "<div><div class=\"cmp\" id=\"c{0}\"><img src=\"{1}\" id=\"b{0}\">"
                "<div class=\"top\" id=\"t{0}\" style=\"width:50%\"><img src=\"{2}\"></div></div>"
                " <img src=\"{3}\" title=\"FLIP heatmap\"></div>\n"
                "<p>A | B swipe: <input type=\"range\" min=\"0\" max=\"100\" value=\"50\" "
                "oninput=\"document.getElementById('t{0}').style.width=this.value+'%'\"> "
                "<button onclick=\"flicker({0},this)\">flicker</button></p></div>\n",
                i, ub, ua, uh);
        }
        h += "<script>var timers={};function flicker(i,btn){var t=document.getElementById('t'+i);"
             "if(timers[i]){clearInterval(timers[i]);delete timers[i];t.style.width='50%';"
             "btn.textContent='flicker';return;}var on=true;timers[i]=setInterval(function(){"
             "on=!on;t.style.width=on?'100%':'0%';},500);btn.textContent='stop';}</script>\n"
             "</body></html>\n";
        std::ofstream f(html_path, std::ios::binary);
        f << h;
        if (!f) return error(html_path + ": cannot write the HTML report");
    }
    if (scratch) fs::remove_all(image_dir, ec);

    if (!quiet) {
        for (const ViewResult& v : results) {
            std::string bbox = "none";
            if (v.changed.changed_x0 >= 0)
                bbox = fmt::format("x {}..{}, y {}..{}", v.changed.changed_x0,
                                   v.changed.changed_x1, v.changed.changed_y0,
                                   v.changed.changed_y1);
            std::printf("%-14s %-9s changed %.4f%% (%llu px, bbox %s), FLIP %.5f, PSNR %s\n",
                        v.view.name.c_str(), v.verdict.c_str(),
                        100.0 * v.changed.changed_fraction,
                        static_cast<unsigned long long>(v.changed.changed_pixels), bbox.c_str(),
                        v.flip_mean,
                        std::isfinite(v.display.psnr_db)
                            ? fmt::format("{:.2f} dB", v.display.psnr_db).c_str()
                            : "inf (identical)");
        }
        for (const std::string& s : structure) std::printf("structure: %s\n", s.c_str());
        const double total_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("verdict: %s (exit %d) in %s\n", overall, exit_status,
                    format_seconds(total_s).c_str());
    }
    return exit_status;
}

}  // namespace glint::apps
