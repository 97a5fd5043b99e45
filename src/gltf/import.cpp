// The glTF 2.0 importer: JSON (nlohmann-json) -> glint::Scene, with every index, range
// and value checked. Section numbers refer to the glTF 2.0 specification.
//
// Why not tinygltf's loader: Debian's tinygltf 2.7 does not apply sparse accessors,
// expands paths with wordexp (CVE-2022-3008), fails the whole load on one bad image and
// reports no JSON paths. glint parses the JSON itself so that every diagnostic names the
// file, the JSON path and the consequence, and every file read goes through Resolver.
// tinygltf serves as an independent oracle in the importer's tests.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string_view>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/matrix_decompose.hpp>
#include <nlohmann/json.hpp>

#include "glint/gltf_import.h"
#include "glint/hash.h"
#include "gltf/accessor.h"
#include "gltf/draco_decode.h"
#include "gltf/extensions.h"
#include "gltf/glb.h"
#include "gltf/meshopt_decode.h"
#include "gltf/resolver.h"

namespace glint {

namespace {

using json = nlohmann::json;
using gltf::AccessorInfo;
using gltf::BufferViewData;

// KHR_animation_pointer's material, light and camera targets: what a pointer animates
// and the values per key it needs.
struct PropertyPointer {
    AnimatedProperty property = AnimatedProperty::BaseColorFactor;
    TextureSlot slot = TextureSlot::None;
    int32_t target = kInvalidIndex;
    int components = 0;
};

struct PropertyName {
    const char* name;  // the pointer's part after the object's index
    AnimatedProperty property;
    int components;
};

// The material properties glint renders (glTF 2.0 3.9 and the KHR_materials_* it
// supports), by their JSON paths inside the material object.
constexpr PropertyName kMaterialProperties[] = {
    {"pbrMetallicRoughness/baseColorFactor", AnimatedProperty::BaseColorFactor, 4},
    {"pbrMetallicRoughness/metallicFactor", AnimatedProperty::MetallicFactor, 1},
    {"pbrMetallicRoughness/roughnessFactor", AnimatedProperty::RoughnessFactor, 1},
    {"emissiveFactor", AnimatedProperty::EmissiveFactor, 3},
    {"alphaCutoff", AnimatedProperty::AlphaCutoff, 1},
    {"normalTexture/scale", AnimatedProperty::NormalScale, 1},
    {"occlusionTexture/strength", AnimatedProperty::OcclusionStrength, 1},
    {"extensions/KHR_materials_emissive_strength/emissiveStrength",
     AnimatedProperty::EmissiveStrength, 1},
    {"extensions/KHR_materials_ior/ior", AnimatedProperty::Ior, 1},
    {"extensions/KHR_materials_specular/specularFactor", AnimatedProperty::SpecularFactor, 1},
    {"extensions/KHR_materials_specular/specularColorFactor",
     AnimatedProperty::SpecularColorFactor, 3},
    {"extensions/KHR_materials_clearcoat/clearcoatFactor", AnimatedProperty::ClearcoatFactor, 1},
    {"extensions/KHR_materials_clearcoat/clearcoatRoughnessFactor",
     AnimatedProperty::ClearcoatRoughnessFactor, 1},
    {"extensions/KHR_materials_clearcoat/clearcoatNormalTexture/scale",
     AnimatedProperty::ClearcoatNormalScale, 1},
    {"extensions/KHR_materials_sheen/sheenColorFactor", AnimatedProperty::SheenColorFactor, 3},
    {"extensions/KHR_materials_sheen/sheenRoughnessFactor",
     AnimatedProperty::SheenRoughnessFactor, 1},
    {"extensions/KHR_materials_anisotropy/anisotropyStrength",
     AnimatedProperty::AnisotropyStrength, 1},
    {"extensions/KHR_materials_anisotropy/anisotropyRotation",
     AnimatedProperty::AnisotropyRotation, 1},
    {"extensions/KHR_materials_iridescence/iridescenceFactor",
     AnimatedProperty::IridescenceFactor, 1},
    {"extensions/KHR_materials_iridescence/iridescenceIor", AnimatedProperty::IridescenceIor, 1},
    {"extensions/KHR_materials_iridescence/iridescenceThicknessMinimum",
     AnimatedProperty::IridescenceThicknessMinimum, 1},
    {"extensions/KHR_materials_iridescence/iridescenceThicknessMaximum",
     AnimatedProperty::IridescenceThicknessMaximum, 1},
    {"extensions/KHR_materials_transmission/transmissionFactor",
     AnimatedProperty::TransmissionFactor, 1},
    {"extensions/KHR_materials_volume/thicknessFactor", AnimatedProperty::ThicknessFactor, 1},
    {"extensions/KHR_materials_volume/attenuationDistance",
     AnimatedProperty::AttenuationDistance, 1},
    {"extensions/KHR_materials_volume/attenuationColor", AnimatedProperty::AttenuationColor, 3},
    {"extensions/KHR_materials_dispersion/dispersion", AnimatedProperty::Dispersion, 1},
    {"extensions/KHR_materials_diffuse_transmission/diffuseTransmissionFactor",
     AnimatedProperty::DiffuseTransmissionFactor, 1},
    {"extensions/KHR_materials_diffuse_transmission/diffuseTransmissionColorFactor",
     AnimatedProperty::DiffuseTransmissionColorFactor, 3},
};

// Texture slots whose KHR_texture_transform may be animated, and its three properties.
struct TextureSlotName {
    const char* name;
    TextureSlot slot;
};
constexpr TextureSlotName kTextureSlots[] = {
    {"pbrMetallicRoughness/baseColorTexture", TextureSlot::BaseColor},
    {"pbrMetallicRoughness/metallicRoughnessTexture", TextureSlot::MetallicRoughness},
    {"normalTexture", TextureSlot::Normal},
    {"occlusionTexture", TextureSlot::Occlusion},
    {"emissiveTexture", TextureSlot::Emissive},
    {"extensions/KHR_materials_specular/specularTexture", TextureSlot::Specular},
    {"extensions/KHR_materials_specular/specularColorTexture", TextureSlot::SpecularColor},
    {"extensions/KHR_materials_clearcoat/clearcoatTexture", TextureSlot::Clearcoat},
    {"extensions/KHR_materials_clearcoat/clearcoatRoughnessTexture",
     TextureSlot::ClearcoatRoughness},
    {"extensions/KHR_materials_clearcoat/clearcoatNormalTexture", TextureSlot::ClearcoatNormal},
    {"extensions/KHR_materials_sheen/sheenColorTexture", TextureSlot::SheenColor},
    {"extensions/KHR_materials_sheen/sheenRoughnessTexture", TextureSlot::SheenRoughness},
    {"extensions/KHR_materials_anisotropy/anisotropyTexture", TextureSlot::Anisotropy},
    {"extensions/KHR_materials_iridescence/iridescenceTexture", TextureSlot::Iridescence},
    {"extensions/KHR_materials_iridescence/iridescenceThicknessTexture",
     TextureSlot::IridescenceThickness},
    {"extensions/KHR_materials_transmission/transmissionTexture", TextureSlot::Transmission},
    {"extensions/KHR_materials_diffuse_transmission/diffuseTransmissionTexture",
     TextureSlot::DiffuseTransmission},
    {"extensions/KHR_materials_diffuse_transmission/diffuseTransmissionColorTexture",
     TextureSlot::DiffuseTransmissionColor},
};
constexpr PropertyName kTransformProperties[] = {
    {"offset", AnimatedProperty::TextureOffset, 2},
    {"rotation", AnimatedProperty::TextureRotation, 1},
    {"scale", AnimatedProperty::TextureScale, 2},
};

// KHR_lights_punctual light properties, and camera properties by camera type.
constexpr PropertyName kLightProperties[] = {
    {"color", AnimatedProperty::LightColor, 3},
    {"intensity", AnimatedProperty::LightIntensity, 1},
    {"range", AnimatedProperty::LightRange, 1},
    {"spot/innerConeAngle", AnimatedProperty::LightInnerConeAngle, 1},
    {"spot/outerConeAngle", AnimatedProperty::LightOuterConeAngle, 1},
};
constexpr PropertyName kPerspectiveProperties[] = {
    {"perspective/yfov", AnimatedProperty::CameraYfov, 1},
    {"perspective/aspectRatio", AnimatedProperty::CameraAspectRatio, 1},
    {"perspective/znear", AnimatedProperty::CameraZnear, 1},
    {"perspective/zfar", AnimatedProperty::CameraZfar, 1},
};
constexpr PropertyName kOrthographicProperties[] = {
    {"orthographic/xmag", AnimatedProperty::CameraXmag, 1},
    {"orthographic/ymag", AnimatedProperty::CameraYmag, 1},
    {"orthographic/znear", AnimatedProperty::CameraZnear, 1},
    {"orthographic/zfar", AnimatedProperty::CameraZfar, 1},
};

template <size_t N>
const PropertyName* find_property(const PropertyName (&table)[N], const std::string& name) {
    for (const PropertyName& p : table)
        if (name == p.name) return &p;
    return nullptr;
}

// Splits "<prefix><index>/<rest>" (the index in decimal, without sign or leading zeros,
// as JSON pointers write array indices). False when `pointer` does not start so.
bool split_indexed_pointer(const std::string& pointer, const std::string& prefix,
                           size_t* index, std::string* rest) {
    if (pointer.compare(0, prefix.size(), prefix) != 0) return false;
    size_t i = prefix.size(), value = 0;
    const size_t first = i;
    while (i < pointer.size() && pointer[i] >= '0' && pointer[i] <= '9' && i - first < 9)
        value = value * 10 + static_cast<size_t>(pointer[i++] - '0');
    if (i == first || i >= pointer.size() || pointer[i] != '/' ||
        (pointer[first] == '0' && i - first > 1))
        return false;
    *index = value;
    *rest = pointer.substr(i + 1);
    return true;
}

// KHR_animation_pointer: parses "/<collection>/N/<property>" (e.g. "/nodes/3/rotation"),
// the node and mesh pointer shapes glint animates; false for any other pointer.
bool parse_animation_pointer(const std::string& pointer, const char* collection,
                             unsigned long* index, std::string* property) {
    size_t i = 0;
    if (!split_indexed_pointer(pointer, std::string("/") + collection + "/", &i, property))
        return false;
    *index = i;
    return true;
}

// KHR_animation_pointer: a material, light or camera property glint animates. True with
// *out filled; false with *problem set when the pointer names such an object but not a
// property glint can animate (or an object that does not exist); false with *problem
// empty when it names something else (nodes, meshes, ...).
bool parse_property_pointer(const std::string& pointer, const Scene& scene,
                            PropertyPointer* out, std::string* problem) {
    problem->clear();
    size_t index = 0;
    std::string rest;
    const PropertyName* found = nullptr;
    if (split_indexed_pointer(pointer, "/materials/", &index, &rest)) {
        if (index >= scene.materials.size()) {
            *problem = fmt::format("material {} does not exist", index);
            return false;
        }
        found = find_property(kMaterialProperties, rest);
        if (!found) {
            for (const TextureSlotName& t : kTextureSlots) {
                const std::string prefix = std::string(t.name) + "/extensions/KHR_texture_transform/";
                if (rest.compare(0, prefix.size(), prefix) == 0) {
                    found = find_property(kTransformProperties, rest.substr(prefix.size()));
                    out->slot = t.slot;
                    break;
                }
            }
        }
    } else if (split_indexed_pointer(pointer, "/extensions/KHR_lights_punctual/lights/", &index,
                                     &rest)) {
        if (index >= scene.lights.size()) {
            *problem = fmt::format("light {} does not exist", index);
            return false;
        }
        found = find_property(kLightProperties, rest);
        if (found && (found->property == AnimatedProperty::LightInnerConeAngle ||
                      found->property == AnimatedProperty::LightOuterConeAngle) &&
            scene.lights[index].type != LightType::Spot) {
            *problem = fmt::format("light {} is not a spot light", index);
            return false;
        }
    } else if (split_indexed_pointer(pointer, "/cameras/", &index, &rest)) {
        if (index >= scene.cameras.size()) {
            *problem = fmt::format("camera {} does not exist", index);
            return false;
        }
        const bool perspective = scene.cameras[index].type == CameraType::Perspective;
        found = perspective ? find_property(kPerspectiveProperties, rest)
                            : find_property(kOrthographicProperties, rest);
        if (!found && (perspective ? find_property(kOrthographicProperties, rest)
                                   : find_property(kPerspectiveProperties, rest))) {
            *problem = fmt::format("camera {} is {}", index,
                                   perspective ? "perspective" : "orthographic");
            return false;
        }
    } else {
        return false;
    }
    if (!found) {
        *problem = "'" + rest + "' is not a property glint animates";
        return false;
    }
    out->property = found->property;
    out->components = found->components;
    out->target = static_cast<int32_t>(index);
    return true;
}

// Deepest nesting of arrays/objects in JSON text, found without parsing (so that a
// hostile depth cannot exhaust the parser's stack or memory first).
int json_nesting_depth(const std::string& text, int limit) {
    int depth = 0, max_depth = 0;
    bool in_string = false, escaped = false;
    for (const char c : text) {
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
            continue;
        }
        if (c == '"') in_string = true;
        else if (c == '{' || c == '[') {
            max_depth = std::max(max_depth, ++depth);
            if (max_depth > limit) return max_depth;
        } else if (c == '}' || c == ']') --depth;
    }
    return max_depth;
}

// A morph weight from JSON: 0 unless a finite number within float range (a double
// beyond FLT_MAX converted to float is undefined behaviour, C++17 [conv.double]).
float morph_weight(const json& e) {
    if (!e.is_number()) return 0.0f;
    const double d = e.get<double>();
    return std::isfinite(d) && std::fabs(d) <= 3.0e38 ? static_cast<float>(d) : 0.0f;
}

// "<where>.<key>", or just the key for top-level properties (where is empty).
std::string json_path(const std::string& where, const char* key) {
    return where.empty() ? std::string(key) : where + "." + key;
}

std::string index_path(const char* array, size_t i) {
    return fmt::format("{}[{}]", array, i);
}

class Importer {
public:
    Importer(const std::string& path, const ImportOptions& options, Diagnostics& diagnostics)
        : path_(path),
          asset_(std::filesystem::path(path).filename().string()),
          options_(options),
          diagnostics_(diagnostics),
          resolver_(path) {}

    Result<Scene> run();

private:
    // --- messages ---------------------------------------------------------------------
    void warn(const std::string& where, const std::string& problem,
              const std::string& consequence) {
        diagnostics_.warn(fmt::format("{}: {}: {}; {}", asset_, where, problem, consequence));
    }
    Error error(const std::string& where, const std::string& problem,
                const std::string& consequence = "the asset cannot be loaded") const {
        if (where.empty()) return Error{fmt::format("{}: {}; {}", asset_, problem, consequence)};
        return Error{fmt::format("{}: {}: {}; {}", asset_, where, problem, consequence)};
    }

    // --- typed JSON access: wrong types warn and fall back to the default -------------
    const json* member(const json& o, const char* key) const {
        if (!o.is_object()) return nullptr;
        auto it = o.find(key);
        return it == o.end() ? nullptr : &*it;
    }
    const json& array_of(const json& o, const char* key) {
        static const json kEmpty = json::array();
        const json* v = member(o, key);
        return v && v->is_array() ? *v : kEmpty;
    }
    double number(const json& o, const char* key, double fallback, const std::string& where) {
        const json* v = member(o, key);
        if (!v) return fallback;
        if (!v->is_number() || !std::isfinite(v->get<double>())) {
            warn(json_path(where, key), "is not a finite number", "default used");
            return fallback;
        }
        return v->get<double>();
    }
    float number_f(const json& o, const char* key, float fallback, const std::string& where) {
        const double d = number(o, key, fallback, where);
        if (std::fabs(d) > 3.0e38) {
            warn(json_path(where, key), "is out of float range", "default used");
            return fallback;
        }
        return static_cast<float>(d);
    }
    // Non-negative integer property; `fallback` when absent or invalid.
    int64_t integer(const json& o, const char* key, int64_t fallback, const std::string& where) {
        const json* v = member(o, key);
        if (!v) return fallback;
        if (v->is_number_unsigned()) {
            const uint64_t u = v->get<uint64_t>();
            if (u <= static_cast<uint64_t>(INT64_MAX)) return static_cast<int64_t>(u);
        }
        if (v->is_number_integer() && v->get<int64_t>() >= 0) return v->get<int64_t>();
        if (v->is_number_float()) {
            const double d = v->get<double>();
            if (d >= 0 && d < 9.0e18 && d == std::floor(d)) return static_cast<int64_t>(d);
        }
        warn(json_path(where, key), "is not a non-negative integer", "ignored");
        return fallback;
    }
    // An index into an array of `count` objects; kInvalidIndex when absent or invalid.
    int32_t ref(const json& o, const char* key, size_t count, const std::string& where,
                const char* what, const char* consequence = "reference ignored") {
        const json* v = member(o, key);
        if (!v) return kInvalidIndex;
        const int64_t i = integer(o, key, -1, where);
        if (i < 0) return kInvalidIndex;
        if (static_cast<uint64_t>(i) >= count) {
            warn(json_path(where, key),
                 fmt::format("{} {} does not exist ({} defined)", what, i, count), consequence);
            return kInvalidIndex;
        }
        return static_cast<int32_t>(i);
    }
    std::string string(const json& o, const char* key) {
        const json* v = member(o, key);
        return v && v->is_string() ? v->get<std::string>() : std::string();
    }
    bool boolean(const json& o, const char* key, bool fallback, const std::string& where) {
        const json* v = member(o, key);
        if (!v) return fallback;
        if (!v->is_boolean()) {
            warn(json_path(where, key), "is not a boolean", "default used");
            return fallback;
        }
        return v->get<bool>();
    }
    // A fixed-size array of finite numbers; false (and a warning) when malformed.
    bool floats(const json& o, const char* key, float* out, size_t n, const std::string& where) {
        const json* v = member(o, key);
        if (!v) return false;
        if (!v->is_array() || v->size() != n) {
            warn(json_path(where, key), fmt::format("must be an array of {} numbers", n),
                 "default used");
            return false;
        }
        float tmp[16];
        for (size_t i = 0; i < n; ++i) {
            const json& e = (*v)[i];
            if (!e.is_number() || !std::isfinite(e.get<double>()) ||
                std::fabs(e.get<double>()) > 3.0e38) {
                warn(json_path(where, key), fmt::format("element {} is not a finite number", i),
                     "default used");
                return false;
            }
            tmp[i] = e.get<float>();
        }
        std::copy(tmp, tmp + n, out);
        return true;
    }
    const json* extension(const json& o, const char* name) const {
        const json* ext = member(o, "extensions");
        if (!ext) return nullptr;
        const json* e = member(*ext, name);
        return e && e->is_object() ? e : nullptr;
    }

    // --- stages -------------------------------------------------------------------------
    Status read_json();
    Status read_extensions();
    Status read_buffers();
    void read_buffer_views();
    void read_accessors();
    void read_images();
    void read_samplers_textures();
    void read_materials();
    void read_variants();
    void read_variant_mappings(const json& p, const std::string& where, Primitive& out);
    TextureRef read_texture_ref(const json& o, const char* key, const std::string& where);
    void read_ior(const json& ext, const std::string& where, Material& out);
    void read_specular(const json& ext, const std::string& where, Material& out);
    void read_clearcoat(const json& ext, const std::string& where, Material& out);
    void read_sheen(const json& ext, const std::string& where, Material& out);
    void read_anisotropy(const json& ext, const std::string& where, Material& out);
    void read_iridescence(const json& ext, const std::string& where, Material& out);
    void read_transmission(const json& ext, const std::string& where, Material& out);
    void read_diffuse_transmission(const json& ext, const std::string& where, Material& out);
    void read_volume(const json& ext, const std::string& where, Material& out);
    void read_dispersion(const json& ext, const std::string& where, Material& out);
    float unit_factor(const json& ext, const char* key, float fallback, const std::string& where);
    void unit_color(const json& ext, const char* key, vec3& value, const std::string& where);
    Status read_meshes();
    bool read_primitive(const json& p, const std::string& where, Primitive& out);
    void read_cameras_lights();
    void read_skins();
    void read_nodes();
    void read_scenes();
    void read_animations();
    void validate_skinned_nodes();

    template <typename T, int N>
    bool read_vec_attribute(int accessor, const std::string& where,
                            std::vector<glm::vec<N, T>>& out, size_t expected_count,
                            const gltf::DracoPrimitive* draco, const std::string& semantic);
    Result<std::vector<float>> read_float_accessor(int accessor,
                                                   const gltf::DracoPrimitive* draco,
                                                   const std::string& semantic,
                                                   int* components);

    // Reads a buffer's or image's file through the resolver and, when asked, records it
    // with its digest in Scene::external_files (each uri once; a failed read as "").
    Result<std::vector<uint8_t>> read_external(const std::string& uri) {
        Result<std::vector<uint8_t>> bytes =
            resolver_.read_uri(uri, options_.limits.max_total_buffer_bytes);
        if (options_.hash_external_files && recorded_uris_.insert(uri).second)
            scene_.external_files.push_back(
                {uri, bytes ? sha256_hex(bytes->data(), bytes->size()) : std::string()});
        return bytes;
    }

    std::string path_;
    std::string asset_;
    const ImportOptions& options_;
    Diagnostics& diagnostics_;
    gltf::Resolver resolver_;

    std::vector<uint8_t> file_bytes_;
    gltf::GlbChunks glb_;
    bool is_glb_ = false;
    json root_;

    std::set<std::string> recorded_uris_;  // of scene_.external_files
    std::vector<std::vector<uint8_t>> buffer_storage_;
    std::vector<BufferViewData> buffers_;  // one per buffer (stride unused)
    std::vector<std::vector<uint8_t>> view_storage_;  // meshopt-decoded views
    std::vector<BufferViewData> views_;
    std::vector<AccessorInfo> accessors_;
    std::unique_ptr<gltf::AccessorReader> reader_;
    uint64_t total_triangles_ = 0;
    std::optional<Error> limit_error_;  // a limit exceeded where no Status is returned
    Scene scene_;
};

// ---------------------------------------------------------------------------------------

Status Importer::read_json() {
    Result<std::vector<uint8_t>> bytes =
        gltf::read_regular_file(path_, options_.limits.max_file_bytes);
    if (!bytes) return error("", bytes.error().message);
    file_bytes_ = std::move(*bytes);
    if (file_bytes_.empty()) return error("", "file is empty");

    std::string text;
    // A .glb whose first bytes are not the magic is a broken container (report that,
    // glTF 2.0 4.4.2), unless it is JSON text under the wrong extension.
    std::string extension = std::filesystem::path(path_).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const size_t first = std::string_view(reinterpret_cast<const char*>(file_bytes_.data()),
                                          file_bytes_.size())
                             .find_first_not_of(" \t\r\n");
    const bool json_text = first != std::string::npos && file_bytes_[first] == '{';
    if (gltf::looks_like_glb(file_bytes_) || (extension == ".glb" && !json_text)) {
        is_glb_ = true;
        Result<gltf::GlbChunks> chunks = gltf::parse_glb(file_bytes_, diagnostics_, asset_);
        if (!chunks) return error("", chunks.error().message);
        glb_ = std::move(*chunks);
        text = std::move(glb_.json);
        glb_.json.clear();
    } else {
        text.assign(file_bytes_.begin(), file_bytes_.end());
        // glTF 2.0 3.1: JSON must be UTF-8 without a BOM; tolerate one.
        if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) {
            warn("(file)", "starts with a UTF-8 byte order mark", "ignored");
            text.erase(0, 3);
        }
        // Free the raw bytes: a .gltf holds no binary chunk.
        file_bytes_.clear();
        file_bytes_.shrink_to_fit();
    }
    const int depth = json_nesting_depth(text, options_.limits.max_json_depth);
    if (depth > options_.limits.max_json_depth)
        return error("", fmt::format("JSON nesting is deeper than the limit of {}",
                                     options_.limits.max_json_depth));
    try {
        root_ = json::parse(text);
    } catch (const json::exception& e) {
        return error("", fmt::format("not valid glTF JSON ({})", e.what()));
    }
    if (!root_.is_object()) return error("", "JSON top level is not an object (not glTF)");
    const json* asset = member(root_, "asset");
    if (!asset || !asset->is_object())
        return error("asset", "missing (required by glTF 2.0, 5.2; not a glTF file?)");
    const std::string version = string(*asset, "version");
    if (version.empty()) {
        warn("asset.version", "missing", "assumed 2.0");
    } else if (version[0] != '2') {
        return error("asset.version", "is '" + version + "'; glint reads glTF 2.x only");
    }
    const std::string min_version = string(*asset, "minVersion");
    if (!min_version.empty() && min_version != "2.0")
        return error("asset.minVersion", "is '" + min_version + "', newer than glTF 2.0");
    scene_.generator = string(*asset, "generator");
    return Status::success();
}

Status Importer::read_extensions() {
    std::set<std::string> used, required;
    for (const json& e : array_of(root_, "extensionsUsed"))
        if (e.is_string()) used.insert(e.get<std::string>());
    for (const json& e : array_of(root_, "extensionsRequired"))
        if (e.is_string()) required.insert(e.get<std::string>());
    for (const std::string& r : required) {
        if (!used.count(r)) {
            warn("extensionsRequired", "'" + r + "' is not listed in extensionsUsed",
                 "treated as used");
            used.insert(r);
        }
    }
    std::vector<std::string> unsupported_required, unsupported_used;
    for (const std::string& name : used) {
        ExtensionUse use;
        use.name = name;
        use.required = required.count(name) > 0;
        const gltf::ExtensionSupport* s = gltf::find_extension_support(name);
        use.supported = s && s->level == gltf::SupportLevel::Full;
        use.note = s ? s->note : "unknown to glint; ignored";
        if (!use.supported) (use.required ? unsupported_required : unsupported_used).push_back(name);
        scene_.extensions.push_back(use);
    }
    // glTF 2.0, 3.12: a required extension the loader does not support fails the load.
    if (!unsupported_required.empty())
        return error("extensionsRequired",
                     fmt::format("requires unsupported extension(s) {}",
                                 fmt::join(unsupported_required, ", ")));
    if (!unsupported_used.empty())
        warn("extensionsUsed",
             fmt::format("unsupported or partly supported extension(s) {}",
                         fmt::join(unsupported_used, ", ")),
             "what glint does not render of them is ignored (see `glint inspect` for what "
             "each means)");
    return Status::success();
}

Status Importer::read_buffers() {
    const json& buffers = array_of(root_, "buffers");
    buffers_.resize(buffers.size());
    buffer_storage_.resize(buffers.size());
    uint64_t total = 0;
    for (size_t i = 0; i < buffers.size(); ++i) {
        const std::string where = index_path("buffers", i);
        const json& b = buffers[i];
        BufferViewData& out = buffers_[i];
        const int64_t byte_length = integer(b, "byteLength", -1, where);
        if (byte_length < 1) {
            out.problem = "buffer " + std::to_string(i) + " has no valid byteLength";
            warn(where, "byteLength is missing or invalid", "data using it is skipped");
            continue;
        }
        const uint64_t length = static_cast<uint64_t>(byte_length);
        if (length > options_.limits.max_total_buffer_bytes ||
            total + length > options_.limits.max_total_buffer_bytes)
            return error(where + ".byteLength",
                         fmt::format("buffers total more than the limit of {} bytes",
                                     options_.limits.max_total_buffer_bytes));
        const std::string uri = string(b, "uri");
        const json* meshopt = extension(b, "EXT_meshopt_compression");
        if (uri.empty()) {
            if (is_glb_ && i == 0 && glb_.has_bin) {
                // glTF 2.0 4.4.3.3: the BIN chunk may be padded by up to 3 bytes.
                if (glb_.bin_size < length) {
                    out.problem = "the GLB BIN chunk is shorter than buffers[0].byteLength";
                    warn(where, fmt::format("byteLength {} exceeds the BIN chunk ({} bytes)",
                                            length, glb_.bin_size),
                         "data using it is skipped");
                    continue;
                }
                out.data = glb_.bin;
                out.size = length;
                out.valid = true;
            } else if (meshopt && boolean(*meshopt, "fallback", false, where)) {
                // EXT_meshopt_compression fallback buffer: only compressed views use it.
                out.problem = "it is an EXT_meshopt_compression fallback buffer with no data";
            } else {
                out.problem = "buffer " + std::to_string(i) + " has no uri";
                warn(where, "has no uri and is not the GLB BIN chunk", "data using it is skipped");
            }
            continue;
        }
        Result<std::vector<uint8_t>> bytes = Error{};
        if (gltf::is_data_uri(uri)) {
            bytes = gltf::decode_data_uri(uri, nullptr);
        } else {
            bytes = read_external(uri);
        }
        if (!bytes) {
            out.problem = "buffer " + std::to_string(i) + " could not be read";
            warn(where + ".uri", bytes.error().message, "data using it is skipped");
            continue;
        }
        if (bytes->size() < length) {
            out.problem = "buffer " + std::to_string(i) + " is shorter than its byteLength";
            warn(where, fmt::format("byteLength is {} but the data has only {} bytes", length,
                                    bytes->size()),
                 "data using it is skipped");
            continue;
        }
        total += length;
        buffer_storage_[i] = std::move(*bytes);
        out.data = buffer_storage_[i].data();
        out.size = length;
        out.valid = true;
    }
    return Status::success();
}

void Importer::read_buffer_views() {
    const json& views = array_of(root_, "bufferViews");
    views_.resize(views.size());
    view_storage_.resize(views.size());
    for (size_t i = 0; i < views.size(); ++i) {
        const std::string where = index_path("bufferViews", i);
        const json& v = views[i];
        BufferViewData& out = views_[i];
        const std::string name = "bufferView " + std::to_string(i);
        const int64_t stride = integer(v, "byteStride", 0, where);
        if (stride != 0 && (stride < 4 || stride > 252 || stride % 4 != 0)) {
            // glTF 2.0 5.11: byteStride is a multiple of 4 in [4, 252].
            out.problem = name + " has an invalid byteStride " + std::to_string(stride);
            warn(where + ".byteStride", fmt::format("{} is not a multiple of 4 in [4, 252]", stride),
                 "accessors using it are skipped");
            continue;
        }
        out.stride = static_cast<uint32_t>(stride);

        if (const json* meshopt = extension(v, "EXT_meshopt_compression")) {
            const std::string mwhere = where + ".extensions.EXT_meshopt_compression";
            const int32_t b = ref(*meshopt, "buffer", buffers_.size(), mwhere, "buffer");
            const uint64_t offset = static_cast<uint64_t>(integer(*meshopt, "byteOffset", 0, mwhere));
            const uint64_t length = static_cast<uint64_t>(integer(*meshopt, "byteLength", 0, mwhere));
            gltf::MeshoptView mv;
            mv.count = static_cast<uint64_t>(integer(*meshopt, "count", 0, mwhere));
            mv.stride = static_cast<uint64_t>(integer(*meshopt, "byteStride", 0, mwhere));
            mv.mode = string(*meshopt, "mode");
            mv.filter = string(*meshopt, "filter");
            if (b < 0 || !buffers_[static_cast<size_t>(b)].valid) {
                out.problem = name + ": its compressed buffer is unusable";
                warn(mwhere, "names no usable buffer", "accessors using it are skipped");
                continue;
            }
            const BufferViewData& buf = buffers_[static_cast<size_t>(b)];
            if (offset > buf.size || length > buf.size - offset) {
                out.problem = name + ": compressed range lies outside its buffer";
                warn(mwhere, "byteOffset + byteLength exceeds the buffer", "accessors using it are skipped");
                continue;
            }
            if (mv.count * mv.stride > options_.limits.max_total_buffer_bytes ||
                (mv.stride && mv.count > options_.limits.max_total_buffer_bytes / mv.stride)) {
                out.problem = name + ": decompressed size exceeds the buffer limit";
                warn(mwhere, "decompressed size exceeds the buffer limit", "accessors using it are skipped");
                continue;
            }
            Result<std::vector<uint8_t>> decoded = gltf::decode_meshopt(buf.data + offset, length, mv);
            if (!decoded) {
                out.problem = name + ": " + decoded.error().message;
                warn(mwhere, decoded.error().message, "accessors using it are skipped");
                continue;
            }
            view_storage_[i] = std::move(*decoded);
            out.data = view_storage_[i].data();
            out.size = view_storage_[i].size();
            if (!out.stride) out.stride = 0;
            out.valid = true;
            continue;
        }

        const int32_t b = ref(v, "buffer", buffers_.size(), where, "buffer",
                              "accessors using it are skipped");
        if (b < 0) {
            out.problem = name + " names no valid buffer";
            continue;
        }
        const BufferViewData& buf = buffers_[static_cast<size_t>(b)];
        if (!buf.valid) {
            out.problem = name + " uses unusable buffer " + std::to_string(b) +
                          (buf.problem.empty() ? "" : " (" + buf.problem + ")");
            continue;
        }
        const int64_t offset = integer(v, "byteOffset", 0, where);
        const int64_t length = integer(v, "byteLength", -1, where);
        if (length < 1 || offset < 0 || static_cast<uint64_t>(offset) > buf.size ||
            static_cast<uint64_t>(length) > buf.size - static_cast<uint64_t>(offset)) {
            out.problem = name + " lies outside buffer " + std::to_string(b);
            warn(where, fmt::format("byteOffset {} + byteLength {} exceeds buffer {} ({} bytes)",
                                    offset, length, b, buf.size),
                 "accessors using it are skipped");
            continue;
        }
        out.data = buf.data + offset;
        out.size = static_cast<uint64_t>(length);
        out.valid = true;
    }
}

void Importer::read_accessors() {
    const json& accessors = array_of(root_, "accessors");
    accessors_.resize(accessors.size());
    for (size_t i = 0; i < accessors.size(); ++i) {
        const std::string where = index_path("accessors", i);
        const json& a = accessors[i];
        AccessorInfo& out = accessors_[i];
        out.component_type = static_cast<int>(integer(a, "componentType", 0, where));
        out.type_name = string(a, "type");
        out.components = gltf::type_components(out.type_name, &out.columns);
        const int64_t count = integer(a, "count", -1, where);
        out.normalized = boolean(a, "normalized", false, where);
        out.byte_offset = static_cast<uint64_t>(integer(a, "byteOffset", 0, where));
        out.buffer_view = ref(a, "bufferView", views_.size(), where, "bufferView",
                              "the accessor is unusable");
        if (gltf::component_size(out.component_type) == 0)
            out.problem = fmt::format("componentType {} is not a glTF 2.0 component type",
                                      out.component_type);
        else if (out.components == 0)
            out.problem = "type '" + out.type_name + "' is not a glTF accessor type";
        else if (count < 1)
            out.problem = "count is missing or below 1";
        else if (member(a, "bufferView") && out.buffer_view < 0)
            out.problem = "its bufferView does not exist";
        else if (out.normalized && (out.component_type == gltf::kFloat ||
                                    out.component_type == gltf::kUnsignedInt))
            out.problem = "normalized is true for a FLOAT or UNSIGNED_INT accessor";
        else if (out.byte_offset % static_cast<uint64_t>(gltf::component_size(out.component_type)))
            // glTF 2.0 3.6.2.4: the accessor offset is a multiple of the component size.
            warn(where + ".byteOffset", "is not a multiple of the component size",
                 "read anyway (misaligned)");
        out.count = count > 0 ? static_cast<uint64_t>(count) : 0;
        if (const json* sparse = member(a, "sparse")) {
            const std::string swhere = where + ".sparse";
            out.sparse = true;
            {
                gltf::SparseInfo& s = out.sparse_info;
                s.count = static_cast<uint64_t>(integer(*sparse, "count", 0, swhere));
                const json* idx = member(*sparse, "indices");
                const json* val = member(*sparse, "values");
                if (!idx || !val || s.count < 1) {
                    out.problem = "sparse is missing count, indices or values";
                    continue;
                }
                s.indices_view = ref(*idx, "bufferView", views_.size(), swhere + ".indices",
                                     "bufferView", "the accessor is unusable");
                s.indices_offset = static_cast<uint64_t>(integer(*idx, "byteOffset", 0, swhere));
                s.indices_component_type =
                    static_cast<int>(integer(*idx, "componentType", 0, swhere + ".indices"));
                s.values_view = ref(*val, "bufferView", views_.size(), swhere + ".values",
                                    "bufferView", "the accessor is unusable");
                s.values_offset = static_cast<uint64_t>(integer(*val, "byteOffset", 0, swhere));
                if (s.indices_view < 0 || s.values_view < 0)
                    out.problem = "sparse indices or values name no valid bufferView";
            }
        }
        if (!out.problem.empty())
            warn(where, out.problem, "data using it is skipped");
    }
    reader_ = std::make_unique<gltf::AccessorReader>(accessors_, views_,
                                                       options_.limits.max_total_buffer_bytes);
}

void Importer::read_images() {
    const json& images = array_of(root_, "images");
    scene_.images.resize(images.size());
    for (size_t i = 0; i < images.size(); ++i) {
        const std::string where = index_path("images", i);
        const json& im = images[i];
        Image& out = scene_.images[i];
        out.name = string(im, "name");
        out.mime_type = string(im, "mimeType");
        const std::string uri = string(im, "uri");
        const int32_t view = ref(im, "bufferView", views_.size(), where, "bufferView");
        if (!options_.load_images) continue;
        Result<std::vector<uint8_t>> bytes = Error{};
        if (!uri.empty()) {
            if (gltf::is_data_uri(uri)) {
                out.source = "data: URI";
                std::string mime;
                bytes = gltf::decode_data_uri(uri, &mime);
                if (out.mime_type.empty()) out.mime_type = mime;
            } else {
                out.source = uri;
                bytes = read_external(uri);
            }
        } else if (view >= 0) {
            out.source = "bufferView " + std::to_string(view);
            const BufferViewData& v = views_[static_cast<size_t>(view)];
            if (v.valid) bytes = std::vector<uint8_t>(v.data, v.data + v.size);
            else bytes = Error{v.problem};
        } else {
            bytes = Error{"has neither a uri nor a bufferView"};
        }
        if (!bytes) {
            out.decode_failed = true;
            warn(where, bytes.error().message, "materials using it fall back to their factors");
            continue;
        }
        out.encoded = std::move(*bytes);
    }
}

void Importer::read_samplers_textures() {
    const json& samplers = array_of(root_, "samplers");
    for (size_t i = 0; i < samplers.size(); ++i) {
        const std::string where = index_path("samplers", i);
        const json& s = samplers[i];
        Sampler out;
        out.name = string(s, "name");
        // glTF 2.0 5.26: 9728 NEAREST, 9729 LINEAR, 9984-9987 mipmap variants.
        const int64_t mag = integer(s, "magFilter", 0, where);
        const int64_t min = integer(s, "minFilter", 0, where);
        out.mag_filter = mag == 9728 ? FilterMode::Nearest
                         : mag == 9729 ? FilterMode::Linear : FilterMode::Unset;
        out.min_filter = (min == 9728 || min == 9984 || min == 9986) ? FilterMode::Nearest
                         : (min == 9729 || min == 9985 || min == 9987) ? FilterMode::Linear
                                                                       : FilterMode::Unset;
        out.min_mipmaps = min >= 9984 && min <= 9987;
        auto wrap = [&](const char* key) {
            const int64_t w = integer(s, key, 10497, where);
            if (w == 33071) return WrapMode::ClampToEdge;
            if (w == 33648) return WrapMode::MirroredRepeat;
            if (w != 10497) warn(json_path(where, key), fmt::format("{} is not a wrap mode", w), "REPEAT used");
            return WrapMode::Repeat;
        };
        out.wrap_s = wrap("wrapS");
        out.wrap_t = wrap("wrapT");
        scene_.samplers.push_back(out);
    }
    const json& textures = array_of(root_, "textures");
    for (size_t i = 0; i < textures.size(); ++i) {
        const std::string where = index_path("textures", i);
        const json& t = textures[i];
        Texture out;
        out.name = string(t, "name");
        out.sampler = ref(t, "sampler", scene_.samplers.size(), where, "sampler",
                          "default sampler used");
        out.image = ref(t, "source", scene_.images.size(), where, "image",
                        "materials using it fall back to their factors");
        // EXT_texture_webp and MSFT_texture_dds-style extensions name an alternative
        // source; glint decodes WebP (libwebp), so prefer it when present.
        if (const json* webp = extension(t, "EXT_texture_webp")) {
            const int32_t s = ref(*webp, "source", scene_.images.size(),
                                  where + ".extensions.EXT_texture_webp", "image");
            if (s >= 0) out.image = s;
        }
        if (extension(t, "KHR_texture_basisu") && out.image < 0) {
            out.basisu_only = true;
            warn(where + ".extensions.KHR_texture_basisu",
                 "KTX2/Basis Universal textures cannot be decoded (no decoder in Debian 12)",
                 "materials using it fall back to their factors");
        }
        scene_.textures.push_back(out);
    }
}

TextureRef Importer::read_texture_ref(const json& o, const char* key, const std::string& where) {
    TextureRef out;
    const json* t = member(o, key);
    if (!t) return out;
    const std::string twhere = json_path(where, key);
    if (!t->is_object()) {
        warn(twhere, "is not an object", "ignored");
        return out;
    }
    out.texture = ref(*t, "index", scene_.textures.size(), twhere, "texture",
                      "the factor is used alone");
    out.tex_coord = static_cast<int32_t>(std::min<int64_t>(integer(*t, "texCoord", 0, twhere), 64));
    if (std::strcmp(key, "normalTexture") == 0 || std::strcmp(key, "clearcoatNormalTexture") == 0)
        out.scale = number_f(*t, "scale", 1.0f, twhere);
    if (std::strcmp(key, "occlusionTexture") == 0)
        out.scale = number_f(*t, "strength", 1.0f, twhere);
    if (const json* tt = extension(*t, "KHR_texture_transform")) {
        const std::string xwhere = twhere + ".extensions.KHR_texture_transform";
        TextureTransform& x = out.transform;
        x.present = true;
        floats(*tt, "offset", &x.offset.x, 2, xwhere);
        x.rotation = number_f(*tt, "rotation", 0.0f, xwhere);
        floats(*tt, "scale", &x.scale.x, 2, xwhere);
        // KHR_texture_transform: texCoord here overrides the textureInfo's set.
        if (member(*tt, "texCoord"))
            out.tex_coord = static_cast<int32_t>(std::min<int64_t>(integer(*tt, "texCoord", 0, xwhere), 64));
    }
    return out;
}

// KHR_materials_ior: "ior", default 1.5; the schema allows 0 (f0 = 1, for converted
// specular-glossiness materials) or values of at least 1.
void Importer::read_ior(const json& ext, const std::string& where, Material& out) {
    const float ior = number_f(ext, "ior", 1.5f, where);
    if (ior == 0.0f || (ior >= 1.0f && std::isfinite(ior))) {
        out.ior = ior;
    } else {
        warn(where + ".ior", fmt::format("{} is neither 0 nor at least 1", ior), "1.5 used");
    }
}

// A material extension's RGB factor with components in [0, 1]: `value` keeps its default
// when the key is absent or malformed (floats() warns), and is clamped with a warning
// naming the JSON path.
void Importer::unit_color(const json& ext, const char* key, vec3& value,
                          const std::string& where) {
    floats(ext, key, &value.x, 3, where);  // finite values only
    const vec3 given = value;
    value = glm::clamp(given, vec3(0.0f), vec3(1.0f));
    if (!(given == value))
        warn(json_path(where, key),
             fmt::format("[{}, {}, {}] is outside [0, 1]", given.x, given.y, given.z),
             fmt::format("[{}, {}, {}] used", value.x, value.y, value.z));
}

// A material extension's factor in [0, 1] (`fallback` when absent or non-finite),
// clamped with a warning naming its JSON path.
float Importer::unit_factor(const json& ext, const char* key, float fallback,
                            const std::string& where) {
    const float v = number_f(ext, key, fallback, where);
    const float c = std::clamp(std::isfinite(v) ? v : fallback, 0.0f, 1.0f);
    if (v != c)
        warn(json_path(where, key), fmt::format("{} is outside [0, 1]", v),
             fmt::format("{} used", c));
    return c;
}

// KHR_materials_specular: specularFactor in [0, 1] with specularTexture (A channel), and
// specularColorFactor (>= 0, may exceed 1) with specularColorTexture (sRGB RGB).
void Importer::read_specular(const json& ext, const std::string& where, Material& out) {
    out.specular_factor = unit_factor(ext, "specularFactor", 1.0f, where);
    out.specular_texture = read_texture_ref(ext, "specularTexture", where);
    floats(ext, "specularColorFactor", &out.specular_color_factor.x, 3, where);
    if (!is_finite(out.specular_color_factor) ||
        glm::any(glm::lessThan(out.specular_color_factor, vec3(0.0f)))) {
        warn(where + ".specularColorFactor", "has negative or non-finite components",
             "they are read as 0");
        for (int c = 0; c < 3; ++c)
            if (!(out.specular_color_factor[c] >= 0.0f) ||
                !std::isfinite(out.specular_color_factor[c]))
                out.specular_color_factor[c] = 0.0f;
    }
    out.specular_color_texture = read_texture_ref(ext, "specularColorTexture", where);
}

// KHR_materials_clearcoat: clearcoatFactor and clearcoatRoughnessFactor (both default 0,
// in [0, 1]) with their textures (R and G), and clearcoatNormalTexture (with scale).
void Importer::read_clearcoat(const json& ext, const std::string& where, Material& out) {
    out.clearcoat_factor = unit_factor(ext, "clearcoatFactor", 0.0f, where);
    out.clearcoat_texture = read_texture_ref(ext, "clearcoatTexture", where);
    out.clearcoat_roughness_factor = unit_factor(ext, "clearcoatRoughnessFactor", 0.0f, where);
    out.clearcoat_roughness_texture = read_texture_ref(ext, "clearcoatRoughnessTexture", where);
    out.clearcoat_normal_texture = read_texture_ref(ext, "clearcoatNormalTexture", where);
}

// KHR_materials_sheen: sheenColorFactor (default black, components in [0, 1]) with
// sheenColorTexture (sRGB RGB), sheenRoughnessFactor (default 0, in [0, 1]) with
// sheenRoughnessTexture (A channel, linear).
void Importer::read_sheen(const json& ext, const std::string& where, Material& out) {
    unit_color(ext, "sheenColorFactor", out.sheen_color_factor, where);
    out.sheen_color_texture = read_texture_ref(ext, "sheenColorTexture", where);
    out.sheen_roughness_factor = unit_factor(ext, "sheenRoughnessFactor", 0.0f, where);
    out.sheen_roughness_texture = read_texture_ref(ext, "sheenRoughnessTexture", where);
}

// KHR_materials_anisotropy: anisotropyStrength (default 0, in [0, 1]), anisotropyRotation
// (radians, default 0, any finite value) and anisotropyTexture (RG direction, B strength,
// linear).
void Importer::read_anisotropy(const json& ext, const std::string& where, Material& out) {
    out.anisotropy_strength = unit_factor(ext, "anisotropyStrength", 0.0f, where);
    out.anisotropy_rotation = number_f(ext, "anisotropyRotation", 0.0f, where);
    out.anisotropy_texture = read_texture_ref(ext, "anisotropyTexture", where);
}

// KHR_materials_iridescence: iridescenceFactor (default 0, in [0, 1]) with
// iridescenceTexture (R), iridescenceIor (default 1.3, at least 1),
// iridescenceThicknessMinimum / Maximum (nanometres, defaults 100 / 400, at least 0)
// with iridescenceThicknessTexture (G), textures linear.
void Importer::read_iridescence(const json& ext, const std::string& where, Material& out) {
    out.iridescence_factor = unit_factor(ext, "iridescenceFactor", 0.0f, where);
    out.iridescence_texture = read_texture_ref(ext, "iridescenceTexture", where);
    const float ior = number_f(ext, "iridescenceIor", 1.3f, where);
    if (ior >= 1.0f) {
        out.iridescence_ior = ior;
    } else {
        warn(json_path(where, "iridescenceIor"), fmt::format("{} is below 1", ior), "1.3 used");
    }
    auto thickness = [&](const char* key, float fallback) {
        const float t = number_f(ext, key, fallback, where);
        if (t >= 0.0f) return t;
        warn(json_path(where, key), fmt::format("{} nm is negative", t),
             fmt::format("{} used", fallback));
        return fallback;
    };
    out.iridescence_thickness_min = thickness("iridescenceThicknessMinimum", 100.0f);
    out.iridescence_thickness_max = thickness("iridescenceThicknessMaximum", 400.0f);
    out.iridescence_thickness_texture =
        read_texture_ref(ext, "iridescenceThicknessTexture", where);
}

// KHR_materials_transmission: transmissionFactor (default 0, in [0, 1]) with
// transmissionTexture (R channel, linear).
void Importer::read_transmission(const json& ext, const std::string& where, Material& out) {
    out.transmission_factor = unit_factor(ext, "transmissionFactor", 0.0f, where);
    out.transmission_texture = read_texture_ref(ext, "transmissionTexture", where);
}

// KHR_materials_diffuse_transmission: diffuseTransmissionFactor (default 0, in [0, 1])
// with diffuseTransmissionTexture (A channel, linear), diffuseTransmissionColorFactor
// (default white) with diffuseTransmissionColorTexture (sRGB RGB). The schema only asks
// the colour to be at least 0; glint also clamps it to 1 (with the same warning), since
// a passive surface that transmitted more than it receives would add energy.
void Importer::read_diffuse_transmission(const json& ext, const std::string& where,
                                         Material& out) {
    out.diffuse_transmission_factor = unit_factor(ext, "diffuseTransmissionFactor", 0.0f, where);
    out.diffuse_transmission_texture = read_texture_ref(ext, "diffuseTransmissionTexture", where);
    unit_color(ext, "diffuseTransmissionColorFactor", out.diffuse_transmission_color_factor,
               where);
    out.diffuse_transmission_color_texture =
        read_texture_ref(ext, "diffuseTransmissionColorTexture", where);
}

// KHR_materials_volume: thicknessFactor (default 0, at least 0), attenuationDistance
// (default +inf, above 0) and attenuationColor (default white, components in [0, 1]).
// thicknessTexture is not read: glint measures the distance inside the mesh.
void Importer::read_volume(const json& ext, const std::string& where, Material& out) {
    // Only the thickness's sign matters (see Material::thickness_factor): values beyond
    // float range count as the largest float, not as an error.
    const double thickness = number(ext, "thicknessFactor", 0.0, where);
    if (thickness >= 0.0) {
        out.thickness_factor =
            static_cast<float>(std::min(thickness, double{std::numeric_limits<float>::max()}));
    } else {
        warn(json_path(where, "thicknessFactor"), fmt::format("{} is negative", thickness),
             "0 used: the surface stays thin-walled");
    }
    // Absent: +inf (JSON has no infinity), as is a distance beyond float range. A
    // malformed value is reported by number().
    if (const json* d = member(ext, "attenuationDistance")) {
        const double distance = number(ext, "attenuationDistance", -1.0, where);
        if (distance > 0.0) {
            out.attenuation_distance = distance > std::numeric_limits<float>::max()
                                           ? std::numeric_limits<float>::infinity()
                                           : static_cast<float>(distance);
        } else if (d->is_number()) {
            warn(json_path(where, "attenuationDistance"),
                 fmt::format("{} is not above 0", distance),
                 "+inf used: the medium absorbs nothing");
        }
    }
    unit_color(ext, "attenuationColor", out.attenuation_color, where);
}

// KHR_materials_dispersion: dispersion (20 / the Abbe number, default 0, at least 0).
void Importer::read_dispersion(const json& ext, const std::string& where, Material& out) {
    const float d = number_f(ext, "dispersion", 0.0f, where);
    if (d >= 0.0f) {
        out.dispersion = d;
    } else {
        warn(json_path(where, "dispersion"), fmt::format("{} is negative", d),
             "0 used: no dispersion");
    }
}

void Importer::read_materials() {
    const json& materials = array_of(root_, "materials");
    for (size_t i = 0; i < materials.size(); ++i) {
        const std::string where = index_path("materials", i);
        const json& m = materials[i];
        Material out;
        out.name = string(m, "name");
        if (const json* pbr = member(m, "pbrMetallicRoughness")) {
            const std::string pwhere = where + ".pbrMetallicRoughness";
            floats(*pbr, "baseColorFactor", &out.base_color_factor.x, 4, pwhere);
            out.base_color_factor = glm::clamp(out.base_color_factor, 0.0f, 1.0f);
            out.base_color_texture = read_texture_ref(*pbr, "baseColorTexture", pwhere);
            out.metallic_factor = glm::clamp(number_f(*pbr, "metallicFactor", 1.0f, pwhere), 0.0f, 1.0f);
            out.roughness_factor = glm::clamp(number_f(*pbr, "roughnessFactor", 1.0f, pwhere), 0.0f, 1.0f);
            out.metallic_roughness_texture =
                read_texture_ref(*pbr, "metallicRoughnessTexture", pwhere);
        }
        out.normal_texture = read_texture_ref(m, "normalTexture", where);
        out.occlusion_texture = read_texture_ref(m, "occlusionTexture", where);
        out.emissive_texture = read_texture_ref(m, "emissiveTexture", where);
        floats(m, "emissiveFactor", &out.emissive_factor.x, 3, where);
        out.emissive_factor = glm::max(out.emissive_factor, vec3(0.0f));
        const std::string mode = string(m, "alphaMode");
        if (mode == "MASK") out.alpha_mode = AlphaMode::Mask;
        else if (mode == "BLEND") out.alpha_mode = AlphaMode::Blend;
        else if (!mode.empty() && mode != "OPAQUE")
            warn(where + ".alphaMode", "'" + mode + "' is not a glTF alpha mode", "OPAQUE used");
        out.alpha_cutoff = std::max(0.0f, number_f(m, "alphaCutoff", 0.5f, where));
        out.double_sided = boolean(m, "doubleSided", false, where);
        if (const json* ext = member(m, "extensions"); ext && ext->is_object()) {
            for (auto it = ext->begin(); it != ext->end(); ++it) {
                const std::string& name = it.key();
                // glTF 2.0, 3.12: an extension's object holds its properties; the
                // readers below take the object as given.
                static const std::set<std::string_view> kRead = {
                    "KHR_materials_emissive_strength", "KHR_materials_unlit",
                    "KHR_materials_ior", "KHR_materials_specular", "KHR_materials_clearcoat",
                    "KHR_materials_sheen", "KHR_materials_anisotropy",
                    "KHR_materials_iridescence", "KHR_materials_transmission",
                    "KHR_materials_diffuse_transmission", "KHR_materials_volume",
                    "KHR_materials_dispersion"};
                if (kRead.count(name) && !it.value().is_object()) {
                    warn(where + ".extensions." + name, "is not an object",
                         "the extension is ignored on this material");
                    continue;
                }
                if (name == "KHR_materials_emissive_strength") {
                    out.emissive_strength = std::max(
                        0.0f, number_f(it.value(), "emissiveStrength", 1.0f,
                                       where + ".extensions." + name));
                } else if (name == "KHR_materials_unlit") {
                    out.unlit = true;
                } else if (name == "KHR_materials_ior") {
                    read_ior(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_specular") {
                    read_specular(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_clearcoat") {
                    read_clearcoat(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_sheen") {
                    read_sheen(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_anisotropy") {
                    read_anisotropy(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_iridescence") {
                    read_iridescence(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_transmission") {
                    read_transmission(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_diffuse_transmission") {
                    read_diffuse_transmission(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_volume") {
                    read_volume(it.value(), where + ".extensions." + name, out);
                } else if (name == "KHR_materials_dispersion") {
                    read_dispersion(it.value(), where + ".extensions." + name, out);
                } else {
                    out.unsupported_extensions.push_back(name);
                }
            }
        }
        if (!out.unsupported_extensions.empty())
            warn(where, fmt::format("material extension(s) {} are not rendered",
                                    fmt::join(out.unsupported_extensions, ", ")),
                 "the core metallic-roughness material is used");
        scene_.materials.push_back(std::move(out));
    }
}

// KHR_materials_variants: the root's list of variants (each with a name).
void Importer::read_variants() {
    const json* ext = extension(root_, "KHR_materials_variants");
    if (!ext) return;
    const std::string where = "extensions.KHR_materials_variants";
    const json& variants = array_of(*ext, "variants");
    for (size_t i = 0; i < variants.size(); ++i) {
        std::string name = string(variants[i], "name");
        if (name.empty())
            warn(where + index_path(".variants", i), "has no name",
                 fmt::format("it can be selected as --variant {}", i));
        scene_.variants.push_back(std::move(name));
    }
}

// KHR_materials_variants on a primitive: "mappings", each a material and the variants
// that use it. A mapping with a bad material or variant index is skipped; a variant
// mapped twice keeps its first material (the extension allows one per primitive).
void Importer::read_variant_mappings(const json& p, const std::string& where, Primitive& out) {
    const json* ext = extension(p, "KHR_materials_variants");
    if (!ext) return;
    const std::string ewhere = where + ".extensions.KHR_materials_variants";
    if (const json* given = member(*ext, "mappings"); !given || !given->is_array()) {
        warn(ewhere + ".mappings", "is not an array", "the primitive has no variants");
        return;
    }
    const json& mappings = array_of(*ext, "mappings");
    std::set<int32_t> mapped;
    for (size_t m = 0; m < mappings.size(); ++m) {
        const std::string mwhere = ewhere + index_path(".mappings", m);
        const json& mapping = mappings[m];
        const int32_t material = ref(mapping, "material", scene_.materials.size(), mwhere,
                                     "material", "mapping ignored");
        if (material < 0) {
            if (!member(mapping, "material")) warn(mwhere, "has no material", "mapping ignored");
            continue;
        }
        if (const json* given = member(mapping, "variants"); !given || !given->is_array()) {
            warn(mwhere + ".variants", "is not an array", "mapping ignored");
            continue;
        }
        const json& variants = array_of(mapping, "variants");
        for (size_t v = 0; v < variants.size(); ++v) {
            const std::string vwhere = mwhere + index_path(".variants", v);
            // An index, as JSON integers are read elsewhere: 2.0 counts, 2.5 does not.
            const json& variant = variants[v];
            const double d = variant.is_number() ? variant.get<double>() : -1.0;
            if (!(d >= 0.0 && d < static_cast<double>(scene_.variants.size()) &&
                  d == std::floor(d))) {
                warn(vwhere, fmt::format("is not a variant index below {}", scene_.variants.size()),
                     "ignored");
                continue;
            }
            const auto index = static_cast<int32_t>(d);
            if (!mapped.insert(index).second) {
                warn(vwhere, fmt::format("variant {} is mapped twice", index),
                     "the first mapping's material is used");
                continue;
            }
            out.variant_materials.push_back({index, material});
        }
    }
}

Result<std::vector<float>> Importer::read_float_accessor(int accessor,
                                                         const gltf::DracoPrimitive* draco,
                                                         const std::string& semantic,
                                                         int* components) {
    const AccessorInfo* info = reader_->info(accessor);
    if (!info) return Error{"accessor " + std::to_string(accessor) + " does not exist"};
    if (components) *components = info->components;
    if (draco) {
        auto it = draco->attributes.find(semantic);
        if (it != draco->attributes.end()) return it->second;
    }
    return reader_->read_floats(accessor);
}

template <typename T, int N>
bool Importer::read_vec_attribute(int accessor, const std::string& where,
                                  std::vector<glm::vec<N, T>>& out, size_t expected_count,
                                  const gltf::DracoPrimitive* draco,
                                  const std::string& semantic) {
    int comps = 0;
    Result<std::vector<float>> values = read_float_accessor(accessor, draco, semantic, &comps);
    if (!values) {
        warn(where, values.error().message, "attribute ignored");
        return false;
    }
    if (comps < 1 || comps > 4 || values->size() % static_cast<size_t>(comps) != 0) {
        warn(where, "has the wrong accessor type", "attribute ignored");
        return false;
    }
    const size_t count = values->size() / static_cast<size_t>(comps);
    if (expected_count != 0 && count != expected_count) {
        warn(where, fmt::format("has {} elements but POSITION has {}", count, expected_count),
             "attribute ignored");
        return false;
    }
    out.assign(count, glm::vec<N, T>(T(0)));
    if constexpr (N == 4 && std::is_same_v<T, float>) {
        if (comps == 3)  // COLOR_n as VEC3: alpha 1 (glTF 2.0, 3.7.2.1)
            for (auto& v : out) v.w = 1.0f;
    }
    const int n = std::min(N, comps);
    for (size_t e = 0; e < count; ++e)
        for (int c = 0; c < n; ++c)
            out[e][c] = static_cast<T>((*values)[e * static_cast<size_t>(comps) + static_cast<size_t>(c)]);
    return true;
}

bool Importer::read_primitive(const json& p, const std::string& where, Primitive& out) {
    const int64_t mode = integer(p, "mode", 4, where);
    if (mode < 0 || mode > 6) {
        warn(where + ".mode", fmt::format("{} is not a primitive mode", mode), "primitive skipped");
        return false;
    }
    out.source_mode = static_cast<PrimitiveMode>(mode);
    if (mode < 4) {
        static const char* kNames[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        warn(where + ".mode", std::string(kNames[mode]) + " primitives are not rendered",
             "primitive skipped");
        return false;
    }
    const json* attributes = member(p, "attributes");
    if (!attributes || !attributes->is_object()) {
        warn(where, "has no attributes", "primitive skipped");
        return false;
    }
    out.material = ref(p, "material", scene_.materials.size(), where, "material",
                       "the default material is used");
    read_variant_mappings(p, where, out);

    // KHR_draco_mesh_compression: decode first; accessors then describe the result.
    std::optional<gltf::DracoPrimitive> draco;
    if (const json* d = extension(p, "KHR_draco_mesh_compression")) {
        const std::string dwhere = where + ".extensions.KHR_draco_mesh_compression";
        const int32_t view = ref(*d, "bufferView", views_.size(), dwhere, "bufferView",
                                 "primitive skipped");
        const json* dattrs = member(*d, "attributes");
        if (view < 0 || !views_[static_cast<size_t>(view)].valid || !dattrs || !dattrs->is_object()) {
            warn(dwhere, "has no usable bufferView or attributes", "primitive skipped");
            return false;
        }
        std::map<std::string, int> ids;
        std::map<std::string, const AccessorInfo*> infos;
        for (auto it = dattrs->begin(); it != dattrs->end(); ++it) {
            if (!it.value().is_number_integer()) continue;
            ids[it.key()] = it.value().get<int>();
            const json* acc = member(*attributes, it.key().c_str());
            if (acc && acc->is_number_integer())
                infos[it.key()] = reader_->info(acc->get<int>());
        }
        const BufferViewData& v = views_[static_cast<size_t>(view)];
        Result<gltf::DracoPrimitive> decoded = gltf::decode_draco(v.data, v.size, ids, infos);
        if (!decoded) {
            warn(dwhere, decoded.error().message, "primitive skipped");
            return false;
        }
        draco = std::move(*decoded);
    }
    const gltf::DracoPrimitive* dp = draco ? &*draco : nullptr;

    // POSITION (required for a drawable primitive).
    const json* pos = member(*attributes, "POSITION");
    if (!pos || !pos->is_number_integer()) {
        warn(where + ".attributes", "has no POSITION", "primitive skipped");
        return false;
    }
    const std::string pwhere = where + ".attributes.POSITION";
    // The triangle limit, from the accessor counts alone, before any vertex or index
    // memory is committed: a few JSON bytes can declare billions of implicit zeros.
    if (!dp) {
        const json* idx = member(p, "indices");
        const json* counted = idx ? idx : pos;
        const AccessorInfo* info =
            counted->is_number_integer() ? reader_->info(counted->get<int>()) : nullptr;
        if (info) {
            const uint64_t tris = mode == 4 ? info->count / 3
                                            : (info->count >= 3 ? info->count - 2 : 0);
            if (tris > options_.limits.max_triangles - std::min(total_triangles_,
                                                                options_.limits.max_triangles)) {
                total_triangles_ += tris;
                return false;
            }
        }
    }
    {
        const AccessorInfo* info = reader_->info(pos->get<int>());
        if (!info) {
            warn(pwhere, fmt::format("accessor {} does not exist", pos->get<int64_t>()),
                 "primitive skipped");
            return false;
        }
        if (info->components != 3) {
            warn(pwhere, "is not a VEC3 accessor", "primitive skipped");
            return false;
        }
        int comps = 0;
        Result<std::vector<float>> values = read_float_accessor(pos->get<int>(), dp, "POSITION", &comps);
        if (!values) {
            warn(pwhere, values.error().message, "primitive skipped");
            return false;
        }
        out.positions.resize(values->size() / 3);
        std::memcpy(out.positions.data(), values->data(), out.positions.size() * sizeof(vec3));
    }
    const size_t n = out.positions.size();

    // Other attributes, by semantic (glTF 2.0, 3.7.2.1).
    for (auto it = attributes->begin(); it != attributes->end(); ++it) {
        const std::string& semantic = it.key();
        if (semantic == "POSITION") continue;
        const std::string awhere = where + ".attributes." + semantic;
        if (!it.value().is_number_integer() ||
            !reader_->info(it.value().get<int>())) {
            warn(awhere, "does not name an existing accessor", "attribute ignored");
            continue;
        }
        const int acc = it.value().get<int>();
        auto set_index = [&](const std::string& prefix) -> int {
            const std::string digits = semantic.substr(prefix.size());
            if (digits.empty() || digits.size() > 2 ||
                !std::all_of(digits.begin(), digits.end(), ::isdigit))
                return -1;
            return std::stoi(digits);
        };
        if (semantic == "NORMAL") {
            read_vec_attribute(acc, awhere, out.normals, n, dp, semantic);
        } else if (semantic == "TANGENT") {
            const AccessorInfo* info = reader_->info(acc);
            if (info->components != 4) {
                warn(awhere, "is not a VEC4 accessor", "attribute ignored");
                continue;
            }
            read_vec_attribute(acc, awhere, out.tangents, n, dp, semantic);
        } else if (semantic.rfind("TEXCOORD_", 0) == 0) {
            const int set = set_index("TEXCOORD_");
            if (set < 0) continue;
            if (out.texcoords.size() <= static_cast<size_t>(set)) out.texcoords.resize(static_cast<size_t>(set) + 1);
            read_vec_attribute(acc, awhere, out.texcoords[static_cast<size_t>(set)], n, dp, semantic);
        } else if (semantic.rfind("COLOR_", 0) == 0) {
            const int set = set_index("COLOR_");
            if (set < 0) continue;
            if (out.colors.size() <= static_cast<size_t>(set)) out.colors.resize(static_cast<size_t>(set) + 1);
            read_vec_attribute(acc, awhere, out.colors[static_cast<size_t>(set)], n, dp, semantic);
        } else if (semantic.rfind("JOINTS_", 0) == 0) {
            const int set = set_index("JOINTS_");
            if (set < 0) continue;
            if (out.joints.size() <= static_cast<size_t>(set)) out.joints.resize(static_cast<size_t>(set) + 1);
            const AccessorInfo* info = reader_->info(acc);
            if (info->components != 4) {
                warn(awhere, "is not a VEC4 accessor", "attribute ignored");
                continue;
            }
            Result<std::vector<uint32_t>> values = Error{};
            if (dp && dp->attributes.count(semantic)) {
                const std::vector<float>& f = dp->attributes.at(semantic);
                std::vector<uint32_t> u(f.size());
                for (size_t k = 0; k < f.size(); ++k)
                    u[k] = f[k] >= 0.0f && f[k] < 65536.0f ? static_cast<uint32_t>(f[k]) : 0u;
                values = std::move(u);
            } else {
                values = reader_->read_uints(acc);
            }
            if (!values || values->size() != n * 4) {
                warn(awhere, values ? "element count differs from POSITION" : values.error().message,
                     "attribute ignored");
                continue;
            }
            auto& dst = out.joints[static_cast<size_t>(set)];
            dst.resize(n);
            std::memcpy(dst.data(), values->data(), n * sizeof(uvec4));
        } else if (semantic.rfind("WEIGHTS_", 0) == 0) {
            const int set = set_index("WEIGHTS_");
            if (set < 0) continue;
            if (out.weights.size() <= static_cast<size_t>(set)) out.weights.resize(static_cast<size_t>(set) + 1);
            const AccessorInfo* info = reader_->info(acc);
            if (info->components != 4) {
                warn(awhere, "is not a VEC4 accessor", "attribute ignored");
                continue;
            }
            read_vec_attribute(acc, awhere, out.weights[static_cast<size_t>(set)], n, dp, semantic);
        }
        // Application-specific semantics (leading underscore) and unknown ones are ignored.
    }
    // Keep JOINTS_n/WEIGHTS_n only in matching, complete pairs.
    {
        const size_t sets = std::min(out.joints.size(), out.weights.size());
        bool ok = true;
        for (size_t s = 0; s < sets; ++s)
            ok = ok && out.joints[s].size() == n && out.weights[s].size() == n;
        if (out.joints.size() != out.weights.size() || !ok) {
            if (!out.joints.empty() || !out.weights.empty())
                warn(where + ".attributes", "JOINTS_n and WEIGHTS_n sets do not pair up",
                     "skinning data ignored for this primitive");
            out.joints.clear();
            out.weights.clear();
        }
    }
    // Drop sets that failed to load but keep indices stable for texcoords: an empty set
    // means "absent"; shading treats it as (0, 0).

    // Indices.
    std::vector<uint32_t> raw;
    if (const json* idx = member(p, "indices")) {
        const std::string iwhere = where + ".indices";
        if (!idx->is_number_integer() || !reader_->info(idx->get<int>())) {
            warn(iwhere, "does not name an existing accessor", "primitive skipped");
            return false;
        }
        const AccessorInfo* info = reader_->info(idx->get<int>());
        if (info->components != 1) {
            warn(iwhere, "is not a SCALAR accessor", "primitive skipped");
            return false;
        }
        Result<std::vector<uint32_t>> values = Error{};
        if (dp) values = dp->indices;
        else values = reader_->read_uints(idx->get<int>());
        if (!values) {
            warn(iwhere, values.error().message, "primitive skipped");
            return false;
        }
        raw = std::move(*values);
        for (size_t k = 0; k < raw.size(); ++k) {
            if (raw[k] >= n) {
                warn(iwhere, fmt::format("index value {} at position {} is not below the vertex "
                                         "count {}", raw[k], k, n),
                     "primitive skipped");
                return false;
            }
        }
    } else if (dp) {
        raw = dp->indices;
    } else {
        raw.resize(n);
        for (size_t k = 0; k < n; ++k) raw[k] = static_cast<uint32_t>(k);
    }

    // Triangle list (glTF 2.0, 3.7.2.1 "Topology types").
    if (mode == 4) {
        if (raw.size() % 3 != 0)
            warn(where, fmt::format("{} indices is not a multiple of 3", raw.size()),
                 "the trailing indices are ignored");
        raw.resize(raw.size() / 3 * 3);
        out.indices = std::move(raw);
    } else if (raw.size() >= 3) {
        const size_t tris = raw.size() - 2;
        out.indices.reserve(tris * 3);
        for (size_t k = 0; k < tris; ++k) {
            if (mode == 5) {  // strip: {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
                out.indices.push_back(raw[k]);
                out.indices.push_back(raw[k + 1 + k % 2]);
                out.indices.push_back(raw[k + 2 - k % 2]);
            } else {  // fan: {v_{i+1}, v_{i+2}, v_0}
                out.indices.push_back(raw[k + 1]);
                out.indices.push_back(raw[k + 2]);
                out.indices.push_back(raw[0]);
            }
        }
    }
    total_triangles_ += out.indices.size() / 3;
    if (total_triangles_ > options_.limits.max_triangles) return false;

    // Non-finite data (never handed on): positions -> triangles dropped; other
    // attributes -> repaired or dropped with a warning.
    {
        std::vector<bool> bad(n, false);
        size_t bad_count = 0;
        for (size_t k = 0; k < n; ++k)
            if (!is_finite(out.positions[k])) {
                bad[k] = true;
                out.positions[k] = vec3(0.0f);
                ++bad_count;
            }
        if (bad_count) {
            std::vector<uint32_t> kept;
            kept.reserve(out.indices.size());
            for (size_t t = 0; t + 2 < out.indices.size(); t += 3)
                if (!bad[out.indices[t]] && !bad[out.indices[t + 1]] && !bad[out.indices[t + 2]])
                    kept.insert(kept.end(), out.indices.begin() + static_cast<long>(t),
                                out.indices.begin() + static_cast<long>(t) + 3);
            warn(pwhere, fmt::format("{} vertices are NaN or infinite", bad_count),
                 fmt::format("{} triangles using them dropped", (out.indices.size() - kept.size()) / 3));
            out.indices = std::move(kept);
        }
        auto all_finite = [](const auto& v) {
            return std::all_of(v.begin(), v.end(), [](const auto& e) { return is_finite(e); });
        };
        if (!all_finite(out.normals)) {
            warn(where + ".attributes.NORMAL", "holds NaN or infinite values", "flat normals used");
            out.normals.clear();
        }
        if (!all_finite(out.tangents)) {
            warn(where + ".attributes.TANGENT", "holds NaN or infinite values", "tangents regenerated");
            out.tangents.clear();
        }
        for (auto& set : out.texcoords)
            for (auto& uv : set) if (!is_finite(uv)) uv = vec2(0.0f);
        for (auto& set : out.colors)
            for (auto& c : set) if (!is_finite(c)) c = vec4(1.0f);
        for (auto& set : out.weights)
            for (auto& w : set) if (!is_finite(w)) w = vec4(0.0f);
    }

    // Morph targets (glTF 2.0, 3.7.2.2): POSITION, NORMAL, TANGENT deltas.
    const json& targets = array_of(p, "targets");
    for (size_t t = 0; t < targets.size(); ++t) {
        const std::string twhere = where + index_path(".targets", t);
        MorphTarget target;
        const json& tj = targets[t];
        auto read_delta = [&](const char* semantic, std::vector<vec3>& dst) {
            const json* a = member(tj, semantic);
            if (!a) return;
            const std::string awhere = twhere + "." + semantic;
            if (!a->is_number_integer() || !reader_->info(a->get<int>()) ||
                reader_->info(a->get<int>())->components != 3) {
                warn(awhere, "does not name an existing VEC3 accessor", "delta ignored");
                return;
            }
            if (read_vec_attribute(a->get<int>(), awhere, dst, n, nullptr, "")) {
                for (auto& d : dst)
                    if (!is_finite(d)) d = vec3(0.0f);
            }
        };
        read_delta("POSITION", target.positions);
        read_delta("NORMAL", target.normals);
        read_delta("TANGENT", target.tangents);
        out.targets.push_back(std::move(target));
    }
    return true;
}

Status Importer::read_meshes() {
    const json& meshes = array_of(root_, "meshes");
    for (size_t i = 0; i < meshes.size(); ++i) {
        const std::string where = index_path("meshes", i);
        const json& m = meshes[i];
        Mesh out;
        out.name = string(m, "name");
        const json& prims = array_of(m, "primitives");
        for (size_t k = 0; k < prims.size(); ++k) {
            Primitive p;
            const std::string pwhere = where + index_path(".primitives", k);
            if (read_primitive(prims[k], pwhere, p)) {
                out.primitives.push_back(std::move(p));
            } else {
                ++out.skipped_primitives;
            }
            if (total_triangles_ > options_.limits.max_triangles)
                return error(pwhere, fmt::format("the asset has more than the limit of {} "
                                                 "triangles", options_.limits.max_triangles));
        }
        if (const json* w = member(m, "weights"); w && w->is_array()) {
            for (const json& e : *w)
                out.weights.push_back(morph_weight(e));
        }
        scene_.meshes.push_back(std::move(out));
    }
    return Status::success();
}

void Importer::read_cameras_lights() {
    const json& cameras = array_of(root_, "cameras");
    for (size_t i = 0; i < cameras.size(); ++i) {
        const std::string where = index_path("cameras", i);
        const json& c = cameras[i];
        Camera out;
        out.name = string(c, "name");
        const std::string type = string(c, "type");
        if (type == "orthographic") {
            out.type = CameraType::Orthographic;
            const json* o = member(c, "orthographic");
            if (o) {
                const std::string owhere = where + ".orthographic";
                out.xmag = number_f(*o, "xmag", 1.0f, owhere);
                out.ymag = number_f(*o, "ymag", 1.0f, owhere);
                out.znear = std::max(0.0f, number_f(*o, "znear", 0.0f, owhere));
                out.zfar = number_f(*o, "zfar", 100.0f, owhere);
            }
            if (out.xmag == 0.0f || out.ymag == 0.0f) {
                warn(where + ".orthographic", "xmag or ymag is zero", "1 used");
                if (out.xmag == 0.0f) out.xmag = 1.0f;
                if (out.ymag == 0.0f) out.ymag = 1.0f;
            }
        } else {
            if (type != "perspective")
                warn(where + ".type", "'" + type + "' is not a camera type", "perspective used");
            const json* p = member(c, "perspective");
            if (p) {
                const std::string pw = where + ".perspective";
                out.yfov_rad = number_f(*p, "yfov", 0.8f, pw);
                out.aspect_ratio = std::max(0.0f, number_f(*p, "aspectRatio", 0.0f, pw));
                out.znear = number_f(*p, "znear", 0.01f, pw);
                out.zfar = std::max(0.0f, number_f(*p, "zfar", 0.0f, pw));
            }
            if (!(out.yfov_rad > 1e-4f && out.yfov_rad < kPi - 1e-4f)) {
                warn(where + ".perspective.yfov", "is outside (0, pi)", "0.8 rad used");
                out.yfov_rad = 0.8f;
            }
            if (!(out.znear > 0.0f)) out.znear = 0.01f;
        }
        scene_.cameras.push_back(out);
    }
    if (const json* ext = extension(root_, "KHR_lights_punctual")) {
        const json& lights = array_of(*ext, "lights");
        for (size_t i = 0; i < lights.size(); ++i) {
            const std::string where = "extensions.KHR_lights_punctual" + index_path(".lights", i);
            const json& l = lights[i];
            Light out;
            out.name = string(l, "name");
            const std::string type = string(l, "type");
            if (type == "directional") out.type = LightType::Directional;
            else if (type == "spot") out.type = LightType::Spot;
            else if (type == "point") out.type = LightType::Point;
            else warn(where + ".type", "'" + type + "' is not a light type", "point used");
            floats(l, "color", &out.color.x, 3, where);
            out.color = glm::max(out.color, vec3(0.0f));
            out.intensity = std::max(0.0f, number_f(l, "intensity", 1.0f, where));
            out.range = std::max(0.0f, number_f(l, "range", 0.0f, where));
            if (const json* s = member(l, "spot")) {
                out.inner_cone_angle = number_f(*s, "innerConeAngle", 0.0f, where + ".spot");
                out.outer_cone_angle = number_f(*s, "outerConeAngle", kPi / 4.0f, where + ".spot");
                out.outer_cone_angle = glm::clamp(out.outer_cone_angle, 1e-4f, kPi / 2.0f);
                out.inner_cone_angle = glm::clamp(out.inner_cone_angle, 0.0f,
                                                  out.outer_cone_angle * 0.9999f);
            }
            scene_.lights.push_back(out);
        }
    }
}

void Importer::read_skins() {
    const json& skins = array_of(root_, "skins");
    const size_t node_count = array_of(root_, "nodes").size();
    for (size_t i = 0; i < skins.size(); ++i) {
        const std::string where = index_path("skins", i);
        const json& s = skins[i];
        Skin out;
        out.name = string(s, "name");
        out.skeleton = ref(s, "skeleton", node_count, where, "node");
        const json& joints = array_of(s, "joints");
        bool ok = !joints.empty();
        for (size_t j = 0; j < joints.size() && ok; ++j) {
            if (!joints[j].is_number_integer() || joints[j].get<int64_t>() < 0 ||
                static_cast<uint64_t>(joints[j].get<int64_t>()) >= node_count) {
                warn(where + index_path(".joints", j), "is not a valid node index",
                     "the skin is ignored (meshes using it render unskinned)");
                ok = false;
            } else {
                out.joints.push_back(joints[j].get<int32_t>());
            }
        }
        if (joints.empty())
            warn(where + ".joints", "is empty", "the skin is ignored (meshes render unskinned)");
        if (ok) {
            out.inverse_bind_matrices.assign(out.joints.size(), mat4(1.0f));
            if (const json* ibm = member(s, "inverseBindMatrices")) {
                const std::string iw = where + ".inverseBindMatrices";
                const int acc = ibm->is_number_integer() ? ibm->get<int>() : -1;
                const AccessorInfo* info = reader_->info(acc);
                Result<std::vector<float>> values = Error{"does not name an accessor"};
                if (info && info->components == 16) values = reader_->read_floats(acc);
                else if (info) values = Error{"is not a MAT4 accessor"};
                if (!values || values->size() < out.joints.size() * 16) {
                    warn(iw, values ? fmt::format("has {} matrices for {} joints",
                                                  values->size() / 16, out.joints.size())
                                    : values.error().message,
                         "the skin is ignored (meshes render unskinned)");
                    ok = false;
                } else {
                    for (size_t j = 0; j < out.joints.size(); ++j) {
                        std::memcpy(&out.inverse_bind_matrices[j][0][0], values->data() + j * 16,
                                    sizeof(mat4));
                        if (!is_finite(out.inverse_bind_matrices[j])) {
                            warn(iw, fmt::format("matrix {} holds NaN or infinite values", j),
                                 "the skin is ignored (meshes render unskinned)");
                            ok = false;
                            break;
                        }
                    }
                }
            }
        }
        if (!ok) out.joints.clear();  // an empty joint list marks the skin unusable
        scene_.skins.push_back(std::move(out));
    }
}

void Importer::read_nodes() {
    const json& nodes = array_of(root_, "nodes");
    scene_.nodes.resize(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
        const std::string where = index_path("nodes", i);
        const json& nj = nodes[i];
        Node& out = scene_.nodes[i];
        out.name = string(nj, "name");
        out.mesh = ref(nj, "mesh", scene_.meshes.size(), where, "mesh");
        out.skin = ref(nj, "skin", scene_.skins.size(), where, "skin",
                       "the mesh renders unskinned");
        if (out.skin >= 0 && scene_.skins[static_cast<size_t>(out.skin)].joints.empty())
            out.skin = kInvalidIndex;
        out.camera = ref(nj, "camera", scene_.cameras.size(), where, "camera");
        if (const json* lp = extension(nj, "KHR_lights_punctual"))
            out.light = ref(*lp, "light", scene_.lights.size(),
                            where + ".extensions.KHR_lights_punctual", "light");
        if (member(nj, "matrix")) {
            float m[16];
            if (floats(nj, "matrix", m, 16, where)) {
                std::memcpy(&out.matrix[0][0], m, sizeof(m));  // column-major, as glTF
                out.has_matrix = true;
            }
        }
        floats(nj, "translation", &out.translation.x, 3, where);
        float r[4] = {0, 0, 0, 1};
        if (floats(nj, "rotation", r, 4, where)) {
            const quat q(r[3], r[0], r[1], r[2]);  // glTF (x, y, z, w)
            const float len = glm::length(q);
            if (len < 1e-6f) warn(where + ".rotation", "is a zero quaternion", "identity used");
            else out.rotation = q / len;
        }
        if (floats(nj, "scale", &out.scale.x, 3, where) &&
            (out.scale.x == 0.0f || out.scale.y == 0.0f || out.scale.z == 0.0f))
            warn(where + ".scale", "has a zero component", "the node's geometry is degenerate");
        if (const json* w = member(nj, "weights"); w && w->is_array())
            for (const json& e : *w)
                out.weights.push_back(morph_weight(e));
        if (const json* nv = extension(nj, "KHR_node_visibility"))
            out.visible = boolean(*nv, "visible", true, where + ".extensions.KHR_node_visibility");
        // EXT_mesh_gpu_instancing: TRANSLATION / ROTATION / SCALE accessors.
        if (const json* gi = extension(nj, "EXT_mesh_gpu_instancing")) {
            const std::string gw = where + ".extensions.EXT_mesh_gpu_instancing";
            const json* attrs = member(*gi, "attributes");
            std::vector<vec3> t, s;
            std::vector<vec4> q;
            size_t count = 0;
            bool ok = attrs && attrs->is_object();
            uint64_t mesh_triangles = 0;
            if (out.mesh >= 0)
                for (const Primitive& p : scene_.meshes[static_cast<size_t>(out.mesh)].primitives)
                    mesh_triangles += p.triangle_count();
            auto load = [&](const char* key, auto& dst) {
                const json* a = attrs ? member(*attrs, key) : nullptr;
                if (!a || !ok) return;
                if (!a->is_number_integer() || !reader_->info(a->get<int>())) {
                    warn(gw + ".attributes." + key, "does not name an accessor", "instancing ignored");
                    ok = false;
                    return;
                }
                // Every instance draws the mesh's triangles (at least one counted): bound
                // the count before the accessor and the per-instance matrices are allocated.
                if (reader_->info(a->get<int>())->count >
                    options_.limits.max_triangles / std::max<uint64_t>(1, mesh_triangles)) {
                    limit_error_ = error(gw + ".attributes." + key,
                                         fmt::format("{} instances exceed the limit of {} "
                                                     "triangles", reader_->info(a->get<int>())->count,
                                                     options_.limits.max_triangles));
                    ok = false;
                    return;
                }
                if (!read_vec_attribute(a->get<int>(), gw + ".attributes." + key, dst, 0, nullptr, "")) {
                    ok = false;
                    return;
                }
                if (count && dst.size() != count) {
                    warn(gw, "attribute counts differ", "instancing ignored");
                    ok = false;
                }
                count = dst.size();
            };
            load("TRANSLATION", t);
            load("ROTATION", q);
            load("SCALE", s);
            if (ok && count > 0) {
                out.instances.resize(count);
                for (size_t k = 0; k < count; ++k) {
                    mat4 m(1.0f);
                    if (!t.empty()) m = glm::translate(m, t[k]);
                    if (!q.empty()) {
                        quat qq(q[k].w, q[k].x, q[k].y, q[k].z);
                        const float len = glm::length(qq);
                        m = m * glm::mat4_cast(len > 1e-6f ? qq / len : quat(1, 0, 0, 0));
                    }
                    if (!s.empty()) m = glm::scale(m, s[k]);
                    out.instances[k] = is_finite(m) ? m : mat4(0.0f);
                }
            }
        }
    }
    // Hierarchy (glTF 2.0, 3.5.3): a forest. A second parent or a cycle is an error in
    // the asset; the offending link is dropped so that traversal always terminates.
    for (size_t i = 0; i < nodes.size(); ++i) {
        const json& children = array_of(nodes[i], "children");
        for (size_t k = 0; k < children.size(); ++k) {
            const std::string cw = index_path("nodes", i) + index_path(".children", k);
            if (!children[k].is_number_integer() || children[k].get<int64_t>() < 0 ||
                static_cast<uint64_t>(children[k].get<int64_t>()) >= nodes.size()) {
                warn(cw, "is not a valid node index", "link ignored");
                continue;
            }
            const int32_t c = children[k].get<int32_t>();
            if (c == static_cast<int32_t>(i)) {
                warn(cw, fmt::format("node {} lists itself as a child", i), "link ignored");
                continue;
            }
            if (scene_.nodes[static_cast<size_t>(c)].parent != kInvalidIndex) {
                warn(cw, fmt::format("node {} already has parent {}", c,
                                     scene_.nodes[static_cast<size_t>(c)].parent),
                     "second parent link ignored");
                continue;
            }
            // Would linking i -> c close a cycle? Walk up from i.
            bool cycle = false;
            size_t steps = 0;
            for (int32_t a = static_cast<int32_t>(i); a != kInvalidIndex && steps <= nodes.size();
                 a = scene_.nodes[static_cast<size_t>(a)].parent, ++steps)
                if (a == c) { cycle = true; break; }
            if (cycle) {
                warn(cw, fmt::format("linking node {} under node {} makes a cycle", c, i),
                     "link ignored");
                continue;
            }
            scene_.nodes[static_cast<size_t>(c)].parent = static_cast<int32_t>(i);
            scene_.nodes[i].children.push_back(c);
        }
    }
}

void Importer::read_scenes() {
    const json& scenes = array_of(root_, "scenes");
    for (size_t i = 0; i < scenes.size(); ++i) {
        const std::string where = index_path("scenes", i);
        SceneRoot out;
        out.name = string(scenes[i], "name");
        const json& roots = array_of(scenes[i], "nodes");
        std::set<int32_t> seen;
        for (size_t k = 0; k < roots.size(); ++k) {
            const std::string rw = where + index_path(".nodes", k);
            if (!roots[k].is_number_integer() || roots[k].get<int64_t>() < 0 ||
                static_cast<uint64_t>(roots[k].get<int64_t>()) >= scene_.nodes.size()) {
                warn(rw, "is not a valid node index", "ignored");
                continue;
            }
            const int32_t n = roots[k].get<int32_t>();
            if (scene_.nodes[static_cast<size_t>(n)].parent != kInvalidIndex) {
                warn(rw, fmt::format("node {} is not a root (it has parent {})", n,
                                     scene_.nodes[static_cast<size_t>(n)].parent),
                     "ignored (it is drawn through its parent)");
                continue;
            }
            if (!seen.insert(n).second) {
                warn(rw, fmt::format("node {} is listed twice", n), "drawn once");
                continue;
            }
            out.nodes.push_back(n);
        }
        scene_.scenes.push_back(std::move(out));
    }
    scene_.default_scene = ref(root_, "scene", scene_.scenes.size(), "", "scene",
                               "scene 0 used");
    // glTF 2.0, 3.3: with no scenes the asset is a library and nothing need be drawn.
    // A renderer asked for a picture is better served by the root nodes, so glint
    // synthesizes one scene from them (documented in the README).
    if (scene_.scenes.empty() && !scene_.nodes.empty()) {
        SceneRoot all;
        all.name = "(all root nodes)";
        for (size_t i = 0; i < scene_.nodes.size(); ++i)
            if (scene_.nodes[i].parent == kInvalidIndex) all.nodes.push_back(static_cast<int32_t>(i));
        scene_.scenes.push_back(std::move(all));
        warn("scenes", "the asset defines no scene", "all root nodes are drawn");
    }
}

void Importer::read_animations() {
    const json& animations = array_of(root_, "animations");
    // For KHR_animation_pointer's "/meshes/N/weights": the nodes instantiating each mesh
    // without static weights of their own, found once (a pointer channel expands into
    // one channel per such node). glTF 2.0, 3.11: a target is animated at most once per
    // animation, so each mesh expands at most once per animation, and all expansions
    // together are capped, so that a small hostile file cannot make millions of channels.
    std::vector<std::vector<int32_t>> mesh_nodes;
    size_t expanded = 0;
    constexpr size_t kMaxExpandedChannels = size_t(1) << 20;
    for (size_t i = 0; i < animations.size(); ++i) {
        std::set<size_t> pointed_meshes;  // meshes whose weights this animation drives
        // Material, light and camera properties this animation drives.
        std::set<std::tuple<AnimatedProperty, TextureSlot, int32_t>> pointed_properties;
        std::set<int32_t> pointed_visibility;  // nodes whose KHR_node_visibility it drives
        const std::string where = index_path("animations", i);
        const json& a = animations[i];
        Animation out;
        out.name = string(a, "name");
        const json& samplers = array_of(a, "samplers");
        const json& channels = array_of(a, "channels");
        // Samplers are decoded lazily per channel (their output width depends on the
        // target), so keep a map from glTF sampler index to our sampler.
        std::map<std::pair<int, int>, int32_t> decoded;  // (sampler, components) -> index
        float tmin = std::numeric_limits<float>::infinity(), tmax = 0.0f;
        // Nodes whose own weights this animation drives (core "weights" channels and
        // "/nodes/N/weights" pointers): a mesh weights pointer leaves them alone, since
        // node weights take the place of the mesh's.
        std::set<int64_t> own_weights;
        for (const json& ch : channels) {
            const json* target = member(ch, "target");
            if (!target) continue;
            const std::string p = string(*target, "path");
            const json* n = member(*target, "node");
            if (p == "weights" && n && n->is_number_integer()) own_weights.insert(n->get<int64_t>());
            const json* ptr =
                p == "pointer" ? extension(*target, "KHR_animation_pointer") : nullptr;
            unsigned long nn = 0;
            std::string prop;
            if (ptr && parse_animation_pointer(string(*ptr, "pointer"), "nodes", &nn, &prop) &&
                prop == "weights")
                own_weights.insert(static_cast<int64_t>(nn));
        }
        for (size_t c = 0; c < channels.size(); ++c) {
            const std::string cw = where + index_path(".channels", c);
            const json& ch = channels[c];
            const json* target = member(ch, "target");
            const int32_t sampler = ref(ch, "sampler", samplers.size(), cw, "sampler",
                                        "channel ignored");
            if (!target || sampler < 0) {
                if (!target) warn(cw, "has no target", "channel ignored");
                continue;
            }
            std::string path_name = string(*target, "path");
            const bool is_pointer_path = path_name == "pointer";
            int32_t node = ref(*target, "node", scene_.nodes.size(), cw + ".target", "node",
                               "channel ignored");
            // Nodes the channel drives: `node`, and for a mesh weights pointer every node
            // that instantiates the mesh.
            std::vector<int32_t> also;
            size_t pointed_mesh = SIZE_MAX;  // a mesh weights pointer's mesh, once valid
            // KHR_animation_pointer: node TRS and weights pointers map onto core paths.
            // "/meshes/N/weights" animates mesh.weights, which every node instantiating
            // mesh N uses unless it sets node.weights (glTF 2.0, 5.25 "node.weights":
            // they take the place of the mesh's), so it becomes a weights channel of each
            // such node.
            PropertyPointer property;
            bool is_property = false;  // a material, light or camera pointer
            if (path_name == "pointer") {
                const std::string pw = cw + ".target.extensions.KHR_animation_pointer.pointer";
                const json* ptr = extension(*target, "KHR_animation_pointer");
                const std::string pointer = ptr ? string(*ptr, "pointer") : "";
                unsigned long nn = 0;
                std::string prop;
                std::string problem;
                if (parse_property_pointer(pointer, scene_, &property, &problem)) {
                    is_property = true;
                    node = property.target;
                    const auto key = std::make_tuple(property.property, property.slot,
                                                     property.target);
                    if (pointed_properties.count(key)) {
                        warn(pw, "'" + pointer + "' is animated twice",
                             "channel ignored (glTF 2.0, 3.11)");
                        continue;
                    }
                } else if (!problem.empty()) {
                    warn(pw, "'" + pointer + "': " + problem, "channel ignored");
                    continue;
                } else if (parse_animation_pointer(pointer, "nodes", &nn, &prop) &&
                    nn < scene_.nodes.size()) {
                    node = static_cast<int32_t>(nn);
                    path_name = prop;
                } else if (parse_animation_pointer(pointer, "meshes", &nn, &prop) &&
                           prop == "weights" && nn < scene_.meshes.size()) {
                    path_name = "weights";
                    if (mesh_nodes.empty()) {
                        mesh_nodes.resize(scene_.meshes.size());
                        for (size_t n = 0; n < scene_.nodes.size(); ++n) {
                            const Node& nd = scene_.nodes[n];
                            if (nd.mesh >= 0 && nd.weights.empty())
                                mesh_nodes[static_cast<size_t>(nd.mesh)].push_back(
                                    static_cast<int32_t>(n));
                        }
                    }
                    for (const int32_t n : mesh_nodes[nn])
                        if (!own_weights.count(n)) also.push_back(n);
                    if (also.empty()) {
                        warn(pw, fmt::format("no node uses mesh {} without weights of its own", nn),
                             "channel ignored");
                        continue;
                    }
                    if (pointed_meshes.count(nn)) {
                        warn(pw, fmt::format("mesh {}'s weights are animated twice", nn),
                             "channel ignored (glTF 2.0, 3.11)");
                        continue;
                    }
                    if (also.size() > kMaxExpandedChannels - expanded) {
                        warn(pw, fmt::format("would add {} channels, over the limit of {} "
                                             "for mesh weights pointers", also.size(),
                                             kMaxExpandedChannels),
                             "channel ignored");
                        continue;
                    }
                    pointed_mesh = nn;
                    node = also.front();
                    also.erase(also.begin());
                } else {
                    warn(pw,
                         "'" + pointer + "' is not a node translation/rotation/scale/weights, "
                         "mesh weights, material, light or camera pointer",
                         "channel ignored");
                    continue;
                }
            }
            if (node < 0) {
                if (!member(*target, "node"))
                    warn(cw + ".target", "has no node", "channel ignored");
                continue;
            }
            AnimationPath path;
            int comps = 0;
            if (is_property) { path = AnimationPath::Property; comps = property.components; }
            else if (path_name == "translation") { path = AnimationPath::Translation; comps = 3; }
            else if (path_name == "rotation") { path = AnimationPath::Rotation; comps = 4; }
            else if (path_name == "scale") { path = AnimationPath::Scale; comps = 3; }
            else if (path_name == "extensions/KHR_node_visibility/visible" &&
                     is_pointer_path) {
                if (pointed_visibility.count(node)) {
                    warn(cw + ".target.extensions.KHR_animation_pointer.pointer",
                         fmt::format("node {}'s visibility is animated twice", node),
                         "channel ignored (glTF 2.0, 3.11)");
                    continue;
                }
                path = AnimationPath::Visibility;
                comps = 1;
            }
            else if (path_name == "weights") {
                path = AnimationPath::Weights;
                const Node& nd = scene_.nodes[static_cast<size_t>(node)];
                if (nd.mesh >= 0) {
                    const Mesh& mesh = scene_.meshes[static_cast<size_t>(nd.mesh)];
                    for (const Primitive& p : mesh.primitives)
                        comps = std::max(comps, static_cast<int>(p.targets.size()));
                    if (comps == 0) comps = static_cast<int>(mesh.weights.size());
                }
                if (comps == 0) {
                    warn(cw + ".target", fmt::format("node {} has no morph targets", node),
                         "channel ignored");
                    continue;
                }
            } else {
                warn(cw + ".target.path", "'" + path_name + "' is not an animatable path",
                     "channel ignored");
                continue;
            }
            // Nodes with a matrix cannot be animated (glTF 2.0, 3.11); decompose so that
            // the channel still applies, with a warning.
            Node* animated_node = path == AnimationPath::Property
                                      ? nullptr
                                      : &scene_.nodes[static_cast<size_t>(node)];
            if (animated_node && animated_node->has_matrix && path != AnimationPath::Weights &&
                path != AnimationPath::Visibility) {
                Node& nd = *animated_node;
                vec3 skew;
                vec4 persp;
                quat q;
                vec3 t, s;
                if (glm::decompose(nd.matrix, s, q, t, skew, persp)) {
                    nd.translation = t;
                    nd.rotation = glm::normalize(q);
                    nd.scale = s;
                    nd.has_matrix = false;
                }
                warn(index_path("nodes", static_cast<size_t>(node)),
                     "an animated node has a matrix (not allowed by glTF 2.0, 3.11)",
                     "the matrix was decomposed into TRS");
            }
            auto key = std::make_pair(static_cast<int>(sampler), comps);
            auto found = decoded.find(key);
            if (found == decoded.end()) {
                const std::string sw = where + index_path(".samplers", static_cast<size_t>(sampler));
                const json& s = samplers[static_cast<size_t>(sampler)];
                AnimationSampler as;
                as.components = comps;
                const std::string interp = string(s, "interpolation");
                if (interp == "STEP") as.interpolation = Interpolation::Step;
                else if (interp == "CUBICSPLINE") as.interpolation = Interpolation::CubicSpline;
                else if (!interp.empty() && interp != "LINEAR")
                    warn(sw + ".interpolation", "'" + interp + "' is unknown", "LINEAR used");
                const json* in = member(s, "input");
                const json* outp = member(s, "output");
                Result<std::vector<float>> times = Error{"input does not name an accessor"};
                if (in && in->is_number_integer()) times = reader_->read_floats(in->get<int>());
                Result<std::vector<float>> values = Error{"output does not name an accessor"};
                if (outp && outp->is_number_integer()) values = reader_->read_floats(outp->get<int>());
                std::string problem;
                if (!times) problem = "input: " + times.error().message;
                else if (!values) problem = "output: " + values.error().message;
                else if (reader_->info(in->get<int>())->components != 1)
                    problem = "input is not a SCALAR accessor";
                else if (times->empty()) problem = "input has no keyframes";
                else {
                    for (size_t k = 0; k < times->size() && problem.empty(); ++k) {
                        const float t = (*times)[k];
                        if (!is_finite(t)) problem = fmt::format("keyframe time {} is not finite", k);
                        else if (t < 0.0f) problem = fmt::format("keyframe time {} is negative", k);
                        else if (k > 0 && !(t > (*times)[k - 1]))
                            problem = fmt::format("keyframe times do not strictly increase at key {}", k);
                    }
                    const size_t per_key = static_cast<size_t>(comps) *
                        (as.interpolation == Interpolation::CubicSpline ? 3u : 1u);
                    if (problem.empty() && values->size() != times->size() * per_key)
                        problem = fmt::format("output has {} values, expected {} ({} keys x {})",
                                              values->size(), times->size() * per_key,
                                              times->size(), per_key);
                    if (problem.empty())
                        for (size_t k = 0; k < values->size(); ++k)
                            if (!is_finite((*values)[k])) {
                                problem = fmt::format("output value {} is not finite", k);
                                break;
                            }
                }
                if (!problem.empty()) {
                    warn(sw, problem, "channel " + std::to_string(c) + " ignored");
                    continue;
                }
                as.times = std::move(*times);
                as.values = std::move(*values);
                out.samplers.push_back(std::move(as));
                found = decoded.emplace(key, static_cast<int32_t>(out.samplers.size() - 1)).first;
            }
            const AnimationSampler& as = out.samplers[static_cast<size_t>(found->second)];
            // KHR_animation_pointer: samplers of bool properties MUST use STEP.
            if (path == AnimationPath::Visibility && as.interpolation != Interpolation::Step) {
                warn(where + index_path(".samplers", static_cast<size_t>(sampler)),
                     "animates KHR_node_visibility's bool 'visible' but does not use STEP "
                     "interpolation (KHR_animation_pointer requires it)",
                     "channel " + std::to_string(c) + " ignored");
                continue;
            }
            tmin = std::min(tmin, as.times.front());
            tmax = std::max(tmax, as.times.back());
            out.channels.push_back(AnimationChannel{found->second, node, path,
                                                    property.property, property.slot});
            if (path == AnimationPath::Property)
                pointed_properties.insert(
                    std::make_tuple(property.property, property.slot, property.target));
            if (path == AnimationPath::Visibility) pointed_visibility.insert(node);
            for (const int32_t n : also) out.channels.push_back(AnimationChannel{found->second, n, path});
            if (pointed_mesh != SIZE_MAX) {  // counted only once the channel is valid
                pointed_meshes.insert(pointed_mesh);
                expanded += 1 + also.size();
            }
        }
        out.start_s = out.channels.empty() ? 0.0f : tmin;
        out.duration_s = out.channels.empty() ? 0.0f : tmax;
        if (out.channels.empty() && !channels.empty())
            warn(where, "has no valid channel", "the animation does nothing");
        scene_.animations.push_back(std::move(out));
    }
}

void Importer::validate_skinned_nodes() {
    // glTF 2.0, 3.7.3: JOINTS_n values index the skin's joints array.
    for (size_t i = 0; i < scene_.nodes.size(); ++i) {
        Node& n = scene_.nodes[i];
        if (n.mesh < 0) continue;
        const Mesh& mesh = scene_.meshes[static_cast<size_t>(n.mesh)];
        if (n.skin < 0) continue;
        const size_t joint_count = scene_.skins[static_cast<size_t>(n.skin)].joints.size();
        for (size_t p = 0; p < mesh.primitives.size() && n.skin >= 0; ++p) {
            const Primitive& prim = mesh.primitives[p];
            for (size_t s = 0; s < prim.joints.size() && n.skin >= 0; ++s)
                for (size_t v = 0; v < prim.joints[s].size(); ++v) {
                    const uvec4& j = prim.joints[s][v];
                    const vec4& w = prim.weights[s][v];
                    bool bad = false;
                    for (int k = 0; k < 4; ++k)
                        if (j[k] >= joint_count && w[k] != 0.0f) bad = true;
                    if (bad) {
                        warn(fmt::format("meshes[{}].primitives[{}].attributes.JOINTS_{}", n.mesh, p, s),
                             fmt::format("vertex {} uses joint {} but skin {} has {} joints", v,
                                         glm::max(glm::max(j.x, j.y), glm::max(j.z, j.w)),
                                         n.skin, joint_count),
                             fmt::format("skin ignored for node {}", i));
                        n.skin = kInvalidIndex;
                        break;
                    }
                }
        }
    }
}

Result<Scene> Importer::run() {
    if (Status s = read_json(); !s) return s.error();
    if (Status s = read_extensions(); !s) return s.error();
    if (Status s = read_buffers(); !s) return s.error();
    read_buffer_views();
    read_accessors();
    read_images();
    read_samplers_textures();
    read_materials();
    read_variants();
    if (Status s = read_meshes(); !s) return s.error();
    read_cameras_lights();
    read_skins();
    read_nodes();
    if (limit_error_) return *limit_error_;
    read_scenes();
    // The triangle limit also holds for what a scene draws: many nodes (or GPU
    // instances) referencing one mesh multiply its triangles.
    for (size_t i = 0; i < scene_.scenes.size(); ++i) {
        const uint64_t drawn = count_scene_triangles(scene_, static_cast<int32_t>(i));
        if (drawn > options_.limits.max_triangles)
            return error(index_path("scenes", i),
                         fmt::format("draws {} triangles (node and GPU instances counted), "
                                     "more than the limit of {}", drawn,
                                     options_.limits.max_triangles));
    }
    read_animations();
    validate_skinned_nodes();
    scene_.source_path = path_;
    return std::move(scene_);
}

}  // namespace

Result<Scene> import_gltf(const std::string& path, const ImportOptions& options,
                          Diagnostics& diagnostics) {
    Importer importer(path, options, diagnostics);
    return importer.run();
}

Result<std::string> external_file_sha256(const std::string& asset_path, const std::string& uri,
                                         uint64_t max_bytes, uint64_t* bytes_read) {
    Result<std::vector<uint8_t>> bytes = gltf::Resolver(asset_path).read_uri(uri, max_bytes);
    if (!bytes) return bytes.error();
    if (bytes_read) *bytes_read = bytes->size();
    return sha256_hex(bytes->data(), bytes->size());
}

}  // namespace glint
