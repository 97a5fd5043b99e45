// glint inspect FILE [--json]: what a glTF/GLB asset holds, for people and for scripts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/exit_codes.h"
#include "common/subcommands.h"
#include "glint/geometry.h"
#include "glint/gltf_import.h"
#include "glint/image_io.h"
#include "glint/pose.h"

namespace glint::apps {

namespace {

using json = nlohmann::json;

const char* interpolation_name(Interpolation i) {
    switch (i) {
        case Interpolation::Step: return "STEP";
        case Interpolation::Linear: return "LINEAR";
        case Interpolation::CubicSpline: return "CUBICSPLINE";
    }
    return "?";
}

const char* path_name(AnimationPath p) {
    switch (p) {
        case AnimationPath::Translation: return "translation";
        case AnimationPath::Rotation: return "rotation";
        case AnimationPath::Scale: return "scale";
        case AnimationPath::Weights: return "weights";
        case AnimationPath::Visibility: return "visible";
        case AnimationPath::Property: return "property";
    }
    return "?";
}

// A channel's kind for the per-path counts: its core path, or what its
// KHR_animation_pointer property belongs to.
const char* channel_kind(const AnimationChannel& c) {
    if (c.path != AnimationPath::Property) return path_name(c.path);
    if (c.property >= AnimatedProperty::CameraYfov) return "camera";
    if (c.property >= AnimatedProperty::LightColor) return "light";
    return "material";
}

const char* alpha_name(AlphaMode m) {
    switch (m) {
        case AlphaMode::Opaque: return "OPAQUE";
        case AlphaMode::Mask: return "MASK";
        case AlphaMode::Blend: return "BLEND";
    }
    return "?";
}

// Colour space of each texture by how materials use it (glTF 2.0, 3.9: base colour and
// emissive are sRGB, everything else linear).
std::map<int32_t, std::set<std::string>> texture_uses(const Scene& scene) {
    std::map<int32_t, std::set<std::string>> uses;
    for (const Material& m : scene.materials) {
        if (m.base_color_texture.valid()) uses[m.base_color_texture.texture].insert("sRGB");
        if (m.emissive_texture.valid()) uses[m.emissive_texture.texture].insert("sRGB");
        if (m.specular_color_texture.valid())
            uses[m.specular_color_texture.texture].insert("sRGB");
        if (m.sheen_color_texture.valid()) uses[m.sheen_color_texture.texture].insert("sRGB");
        if (m.diffuse_transmission_color_texture.valid())
            uses[m.diffuse_transmission_color_texture.texture].insert("sRGB");
        for (const TextureRef* r : {&m.metallic_roughness_texture, &m.normal_texture,
                                    &m.occlusion_texture, &m.specular_texture,
                                    &m.clearcoat_texture, &m.clearcoat_roughness_texture,
                                    &m.clearcoat_normal_texture, &m.transmission_texture,
                                    &m.diffuse_transmission_texture,
                                    &m.sheen_roughness_texture, &m.anisotropy_texture,
                                    &m.iridescence_texture, &m.iridescence_thickness_texture})
            if (r->valid()) uses[r->texture].insert("linear");
    }
    return uses;
}

// `variant`: the KHR_materials_variants variant whose materials the primitives show
// (kInvalidIndex: the default materials).
json describe(const Scene& scene, const GeometrySummary& rest, const Diagnostics& diag,
              int32_t variant) {
    json j;
    j["file"] = scene.source_path;
    j["generator"] = scene.generator;
    j["scene"] = scene.render_scene();
    j["triangles"] = count_scene_triangles(scene, scene.render_scene(), true);
    j["meshes"] = scene.meshes.size();
    j["materials"] = scene.materials.size();
    j["skins"] = scene.skins.size();
    j["nodes"] = scene.nodes.size();
    // KHR_node_visibility: the rendered scene's nodes hidden at rest.
    j["hidden_nodes"] = rest.hidden_nodes;
    j["textures"] = scene.textures.size();
    j["images"] = scene.images.size();
    j["cameras"] = scene.cameras.size();
    j["lights"] = scene.lights.size();
    j["variants"] = scene.variants;  // KHR_materials_variants names, by index
    // The variant the primitives' materials are shown for (null: the defaults).
    j["variant"] = variant >= 0 && static_cast<size_t>(variant) < scene.variants.size()
                       ? json({{"index", variant}, {"name", scene.variants[size_t(variant)]}})
                       : json(nullptr);

    json scenes = json::array();
    for (const SceneRoot& s : scene.scenes) scenes.push_back({{"name", s.name}, {"nodes", s.nodes}});
    j["scene_list"] = scenes;

    json meshes = json::array();
    for (const Mesh& m : scene.meshes) {
        json prims = json::array();
        for (const Primitive& p : m.primitives) {
            json pj = {{"vertices", p.vertex_count()},
                       {"triangles", p.triangle_count()},
                       {"material", p.material},
                       {"morph_targets", p.targets.size()},
                       {"texcoord_sets", p.texcoords.size()},
                       {"color_sets", p.colors.size()},
                       {"joint_sets", p.joints.size()},
                       {"has_normals", !p.normals.empty()},
                       {"has_tangents", !p.tangents.empty()}};
            prims.push_back(pj);
        }
        meshes.push_back({{"name", m.name},
                          {"primitives", prims},
                          {"skipped_primitives", m.skipped_primitives},
                          {"weights", m.weights}});
    }
    j["mesh_list"] = meshes;

    json materials = json::array();
    for (const Material& m : scene.materials) {
        materials.push_back({{"name", m.name},
                             {"baseColorFactor", {m.base_color_factor.x, m.base_color_factor.y,
                                                  m.base_color_factor.z, m.base_color_factor.w}},
                             {"metallicFactor", m.metallic_factor},
                             {"roughnessFactor", m.roughness_factor},
                             {"alphaMode", alpha_name(m.alpha_mode)},
                             {"alphaCutoff", m.alpha_cutoff},
                             {"doubleSided", m.double_sided},
                             {"unlit", m.unlit},
                             {"emissiveStrength", m.emissive_strength},
                             {"ior", m.ior},
                             {"specularFactor", m.specular_factor},
                             {"specularColorFactor", {m.specular_color_factor.x,
                                                      m.specular_color_factor.y,
                                                      m.specular_color_factor.z}},
                             {"clearcoatFactor", m.clearcoat_factor},
                             {"clearcoatRoughnessFactor", m.clearcoat_roughness_factor},
                             {"transmissionFactor", m.transmission_factor},
                             {"diffuseTransmissionFactor", m.diffuse_transmission_factor},
                             {"diffuseTransmissionColorFactor",
                              {m.diffuse_transmission_color_factor.x,
                               m.diffuse_transmission_color_factor.y,
                               m.diffuse_transmission_color_factor.z}},
                             {"thicknessFactor", m.thickness_factor},
                             // null: +inf, the default (JSON has no infinity)
                             {"attenuationDistance", std::isfinite(m.attenuation_distance)
                                                         ? json(m.attenuation_distance)
                                                         : json(nullptr)},
                             {"attenuationColor", {m.attenuation_color.x, m.attenuation_color.y,
                                                   m.attenuation_color.z}},
                             {"volumeBoundary", m.is_volume_boundary()},
                             {"dispersion", m.dispersion},
                             {"sheenColorFactor", {m.sheen_color_factor.x,
                                                   m.sheen_color_factor.y,
                                                   m.sheen_color_factor.z}},
                             {"sheenRoughnessFactor", m.sheen_roughness_factor},
                             {"anisotropyStrength", m.anisotropy_strength},
                             {"anisotropyRotation", m.anisotropy_rotation},
                             {"iridescenceFactor", m.iridescence_factor},
                             {"iridescenceIor", m.iridescence_ior},
                             {"iridescenceThickness", {m.iridescence_thickness_min,
                                                       m.iridescence_thickness_max}},
                             {"unsupported_extensions", m.unsupported_extensions}});
    }
    j["material_list"] = materials;

    const auto uses = texture_uses(scene);
    json textures = json::array();
    for (size_t t = 0; t < scene.textures.size(); ++t) {
        const Texture& tex = scene.textures[t];
        json tj = {{"name", tex.name}, {"image", tex.image}, {"sampler", tex.sampler}};
        if (tex.image >= 0) {
            const Image& im = scene.images[static_cast<size_t>(tex.image)];
            tj["width"] = im.width;
            tj["height"] = im.height;
            tj["source"] = im.source;
            tj["usable"] = im.decoded();
        }
        auto u = uses.find(static_cast<int32_t>(t));
        std::string space = u == uses.end() ? "unused"
                            : u->second.size() > 1 ? "sRGB and linear" : *u->second.begin();
        tj["colorspace"] = space;
        textures.push_back(tj);
    }
    j["texture_list"] = textures;

    json animations = json::array();
    for (const Animation& a : scene.animations) {
        std::map<std::string, int> by_path;
        std::set<std::string> interps;
        for (const AnimationChannel& c : a.channels) {
            by_path[channel_kind(c)]++;
            interps.insert(interpolation_name(a.samplers[static_cast<size_t>(c.sampler)].interpolation));
        }
        animations.push_back({{"name", a.name},
                              {"duration", a.duration_s},
                              {"start", a.start_s},
                              {"channels", a.channels.size()},
                              {"channels_by_path", by_path},
                              {"interpolations", interps}});
    }
    j["animations"] = animations;

    json skins = json::array();
    for (size_t s = 0; s < scene.skins.size(); ++s) {
        size_t influences = 0;
        for (const Node& n : scene.nodes)
            if (n.skin == static_cast<int32_t>(s) && n.mesh >= 0)
                for (const Primitive& p : scene.meshes[static_cast<size_t>(n.mesh)].primitives)
                    influences = std::max(influences, p.joints.size() * 4);
        skins.push_back({{"name", scene.skins[s].name},
                         {"joints", scene.skins[s].joints.size()},
                         {"influences_per_vertex", influences},
                         {"skeleton", scene.skins[s].skeleton}});
    }
    j["skin_list"] = skins;

    json cameras = json::array();
    for (const Camera& c : scene.cameras) {
        json cj = {{"name", c.name},
                   {"type", c.type == CameraType::Perspective ? "perspective" : "orthographic"}};
        if (c.type == CameraType::Perspective) {
            cj["yfov"] = c.yfov_rad;
            cj["aspectRatio"] = c.aspect_ratio;
        } else {
            cj["xmag"] = c.xmag;
            cj["ymag"] = c.ymag;
        }
        cj["znear"] = c.znear;
        cj["zfar"] = c.zfar;
        cameras.push_back(cj);
    }
    j["camera_list"] = cameras;

    json lights = json::array();
    for (const Light& l : scene.lights) {
        const char* type = l.type == LightType::Point ? "point"
                           : l.type == LightType::Spot ? "spot" : "directional";
        lights.push_back({{"name", l.name},
                          {"type", type},
                          {"intensity", l.intensity},
                          {"color", {l.color.x, l.color.y, l.color.z}},
                          {"range", l.range}});
    }
    j["light_list"] = lights;

    json used = json::array(), required = json::array(), support = json::array();
    for (const ExtensionUse& e : scene.extensions) {
        used.push_back(e.name);
        if (e.required) required.push_back(e.name);
        support.push_back({{"name", e.name}, {"required", e.required},
                           {"supported", e.supported}, {"note", e.note}});
    }
    j["extensionsUsed"] = used;
    j["extensionsRequired"] = required;
    j["extensions"] = support;

    if (rest.bounds.empty()) {
        j["bounds"] = {{"min", json::array()}, {"max", json::array()}};
    } else {
        j["bounds"] = {{"min", {rest.bounds.min.x, rest.bounds.min.y, rest.bounds.min.z}},
                       {"max", {rest.bounds.max.x, rest.bounds.max.y, rest.bounds.max.z}}};
    }
    j["warnings"] = diag.warnings;
    return j;
}

void print_text(const json& j) {
    auto line = [](const std::string& s) { std::fputs((s + "\n").c_str(), stdout); };
    line(fmt::format("{}", j["file"].get<std::string>()));
    if (!j["generator"].get<std::string>().empty())
        line(fmt::format("  generator   {}", j["generator"].get<std::string>()));
    line(fmt::format("  scenes      {} (rendering scene {})", j["scene_list"].size(),
                     j["scene"].get<int>()));
    if (const auto hidden = j["hidden_nodes"].get<size_t>(); hidden > 0)
        line(fmt::format("  nodes       {} ({} of the scene's hidden at rest by "
                         "KHR_node_visibility)",
                         j["nodes"].get<size_t>(), hidden));
    else
        line(fmt::format("  nodes       {}", j["nodes"].get<size_t>()));
    line(fmt::format("  triangles   {} drawn at rest", j["triangles"].get<uint64_t>()));
    if (!j["bounds"]["min"].empty())
        line(fmt::format("  bounds      min ({:.4g}, {:.4g}, {:.4g})  max ({:.4g}, {:.4g}, {:.4g})",
                         j["bounds"]["min"][0].get<float>(), j["bounds"]["min"][1].get<float>(),
                         j["bounds"]["min"][2].get<float>(), j["bounds"]["max"][0].get<float>(),
                         j["bounds"]["max"][1].get<float>(), j["bounds"]["max"][2].get<float>()));
    else
        line("  bounds      (empty: nothing is drawn)");
    line(fmt::format("  meshes      {}", j["meshes"].get<size_t>()));
    size_t mi = 0;
    for (const json& m : j["mesh_list"]) {
        line(fmt::format("    [{}] \"{}\": {} primitive(s){}", mi++, m["name"].get<std::string>(),
                         m["primitives"].size(),
                         m["skipped_primitives"].get<size_t>()
                             ? fmt::format(", {} skipped", m["skipped_primitives"].get<size_t>())
                             : ""));
        for (const json& p : m["primitives"])
            line(fmt::format("        {} vertices, {} triangles, material {}{}{}{}",
                             p["vertices"].get<size_t>(), p["triangles"].get<size_t>(),
                             p["material"].get<int>(),
                             p["morph_targets"].get<size_t>()
                                 ? fmt::format(", {} morph targets", p["morph_targets"].get<size_t>())
                                 : "",
                             p["joint_sets"].get<size_t>()
                                 ? fmt::format(", {} influences", 4 * p["joint_sets"].get<size_t>())
                                 : "",
                             p["has_normals"].get<bool>() ? "" : ", no normals (flat)"));
    }
    line(fmt::format("  materials   {}", j["materials"].get<size_t>()));
    mi = 0;
    for (const json& m : j["material_list"])
        line(fmt::format("    [{}] \"{}\": {} metallic {:.3g} roughness {:.3g}{}{}{}", mi++,
                         m["name"].get<std::string>(), m["alphaMode"].get<std::string>(),
                         m["metallicFactor"].get<float>(), m["roughnessFactor"].get<float>(),
                         m["doubleSided"].get<bool>() ? " double-sided" : "",
                         m["unlit"].get<bool>() ? " unlit" : "",
                         m["unsupported_extensions"].empty()
                             ? ""
                             : " (not rendered: " + m["unsupported_extensions"].dump() + ")"));
    line(fmt::format("  textures    {}", j["textures"].get<size_t>()));
    mi = 0;
    for (const json& t : j["texture_list"])
        line(fmt::format("    [{}] \"{}\": {}x{} {}{}", mi++, t["name"].get<std::string>(),
                         t.value("width", 0), t.value("height", 0),
                         t["colorspace"].get<std::string>(),
                         t.value("usable", false) ? "" : " (unusable)"));
    line(fmt::format("  animations  {}", j["animations"].size()));
    mi = 0;
    for (const json& a : j["animations"]) {
        std::string paths;
        for (auto it = a["channels_by_path"].begin(); it != a["channels_by_path"].end(); ++it)
            paths += fmt::format("{}{} {}", paths.empty() ? "" : ", ", it.value().get<int>(), it.key());
        std::string interps;
        for (const json& s : a["interpolations"])
            interps += (interps.empty() ? "" : "/") + s.get<std::string>();
        line(fmt::format("    [{}] \"{}\": {:.4g} s, {} channel(s) ({}) {}", mi++,
                         a["name"].get<std::string>(), a["duration"].get<float>(),
                         a["channels"].get<size_t>(), paths, interps));
    }
    if (!j["variants"].empty()) {
        line(fmt::format("  variants    {}", j["variants"].size()));
        mi = 0;
        for (const json& v : j["variants"])
            line(fmt::format("    [{}] \"{}\"", mi++, v.get<std::string>()));
        if (!j["variant"].is_null())
            line(fmt::format("    primitives show variant [{}] \"{}\"'s materials",
                             j["variant"]["index"].get<int>(),
                             j["variant"]["name"].get<std::string>()));
    }
    line(fmt::format("  skins       {}", j["skins"].get<size_t>()));
    mi = 0;
    for (const json& s : j["skin_list"])
        line(fmt::format("    [{}] \"{}\": {} joints, up to {} influences per vertex", mi++,
                         s["name"].get<std::string>(), s["joints"].get<size_t>(),
                         s["influences_per_vertex"].get<size_t>()));
    line(fmt::format("  cameras     {}", j["cameras"].get<size_t>()));
    mi = 0;
    for (const json& c : j["camera_list"])
        line(fmt::format("    [{}] \"{}\": {}", mi++, c["name"].get<std::string>(),
                         c["type"].get<std::string>()));
    line(fmt::format("  lights      {}", j["lights"].get<size_t>()));
    mi = 0;
    for (const json& l : j["light_list"])
        line(fmt::format("    [{}] \"{}\": {} intensity {:.4g}", mi++, l["name"].get<std::string>(),
                         l["type"].get<std::string>(), l["intensity"].get<float>()));
    line(fmt::format("  extensions  {}", j["extensions"].size()));
    for (const json& e : j["extensions"])
        line(fmt::format("    {}{}: {} ({})", e["name"].get<std::string>(),
                         e["required"].get<bool>() ? " [required]" : "",
                         e["supported"].get<bool>() ? "supported" : "not fully supported",
                         e["note"].get<std::string>()));
    line(fmt::format("  warnings    {}", j["warnings"].size()));
    for (const json& w : j["warnings"]) line("    " + w.get<std::string>());
}

}  // namespace

int inspect_main(int argc, char** argv) {
    CLI::App app{"Print what a glTF 2.0 asset (.gltf or .glb) holds", "glint inspect"};
    std::string file;
    bool as_json = false;
    std::string variant_selector;
    app.add_option("FILE", file, "the .gltf or .glb asset")->required();
    app.add_flag("--json", as_json, "print one JSON object on stdout");
    app.add_option("--variant", variant_selector,
                   "show the primitives' materials under this KHR_materials_variants "
                   "variant, by index or name (default: the default materials)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }

    Diagnostics diag;
    Result<Scene> scene = import_gltf(file, ImportOptions{}, diag);
    if (!scene) {
        std::fprintf(stderr, "glint inspect: %s\n", scene.error().message.c_str());
        return exit_code::kError;
    }
    // As for pose and render: an unknown variant is a usage error listing the asset's.
    const Result<int32_t> variant = find_material_variant(*scene, variant_selector);
    if (!variant) {
        std::fprintf(stderr, "glint inspect: %s: --variant: %s\n", file.c_str(),
                     variant.error().message.c_str());
        return exit_code::kUsage;
    }
    select_material_variant(*scene, *variant);
    decode_images(*scene, ImageDecodeOptions{}, diag);
    PoseOptions rest;
    rest.animation = kRestPose;
    Diagnostics pose_diag;
    const Pose pose = evaluate_pose(*scene, rest, pose_diag);
    const GeometrySummary summary = summarize_geometry(*scene, pose, pose_diag);
    diag.merge(pose_diag);

    const json j = describe(*scene, summary, diag, *variant);
    if (as_json) std::printf("%s\n", j.dump(2).c_str());
    else print_text(j);
    return exit_code::kOk;
}

}  // namespace glint::apps
