// glint's scene model: plain structs filled by the glTF importer and read by every later
// stage (pose, geometry, Embree, shading). It knows nothing of glTF JSON, tinygltf,
// Embree or files. Cross-references are int32_t indices; kInvalidIndex means "none".
// Units and spaces follow glTF 2.0: metres, radians, +Y up, right-handed, linear colour
// unless a name says otherwise.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "glint/math.h"

namespace glint {

constexpr int32_t kInvalidIndex = -1;

// ---------------------------------------------------------------------------------------
// Textures, images, samplers (glTF 2.0 section 3.8)

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };
enum class FilterMode { Unset, Nearest, Linear };

// glTF 2.0, 5.26 "sampler": filters are hints; mipmapped minification filters are
// recorded as `min_mipmaps` so the renderer may build mip levels.
struct Sampler {
    std::string name;
    FilterMode mag_filter = FilterMode::Unset;
    FilterMode min_filter = FilterMode::Unset;
    bool min_mipmaps = false;
    WrapMode wrap_s = WrapMode::Repeat;
    WrapMode wrap_t = WrapMode::Repeat;
};

// An image as stored in the asset and, after decode_images(), as pixels.
// Decoded pixels are always 8-bit RGBA, row 0 at the top (glTF UV (0,0) is the image's
// top-left corner, glTF 2.0 section 3.8.1). Colour space is decided by use, not here.
struct Image {
    std::string name;
    std::string source;     // "file.png", "data: URI", or "bufferView 3" (for messages)
    std::string mime_type;  // as declared, or sniffed from the bytes when undeclared
    std::vector<uint8_t> encoded;  // bytes as read; released by decode_images()
    int width = 0;
    int height = 0;
    int source_channels = 0;        // channels in the file (before RGBA expansion)
    std::vector<uint8_t> pixels;    // width * height * 4 bytes once decoded
    bool decode_failed = false;     // true when the image is unusable (a warning says why)

    bool decoded() const { return !pixels.empty(); }
};

struct Texture {
    std::string name;
    int32_t image = kInvalidIndex;    // kInvalidIndex: no usable source, use the factor
    int32_t sampler = kInvalidIndex;  // kInvalidIndex: the spec's default sampler
    bool basisu_only = false;         // source given only through KHR_texture_basisu
};

// KHR_texture_transform: uv' = T * R * S * uv, rotation counter-clockwise in UV space.
struct TextureTransform {
    vec2 offset{0.0f};
    float rotation = 0.0f;  // radians
    vec2 scale{1.0f};
    bool present = false;
};

// A textureInfo / normalTextureInfo / occlusionTextureInfo.
struct TextureRef {
    int32_t texture = kInvalidIndex;
    int32_t tex_coord = 0;    // TEXCOORD_n set, after KHR_texture_transform's override
    float scale = 1.0f;       // normalTexture.scale or occlusionTexture.strength
    TextureTransform transform;

    bool valid() const { return texture != kInvalidIndex; }
};

// ---------------------------------------------------------------------------------------
// Materials (glTF 2.0 section 3.9 and Appendix B)

enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
    std::string name;
    // pbrMetallicRoughness
    vec4 base_color_factor{1.0f};        // linear RGBA
    TextureRef base_color_texture;       // sRGB-encoded RGB, linear alpha
    float metallic_factor = 1.0f;
    float roughness_factor = 1.0f;       // perceptual roughness; alpha = roughness^2
    TextureRef metallic_roughness_texture;  // G = roughness, B = metalness (linear)
    TextureRef normal_texture;           // tangent space, scale in .scale
    TextureRef occlusion_texture;        // R channel, strength in .scale (unused by the
                                         // path tracer, which computes occlusion)
    vec3 emissive_factor{0.0f};          // linear
    TextureRef emissive_texture;         // sRGB
    float emissive_strength = 1.0f;      // KHR_materials_emissive_strength
    // KHR_materials_ior: the dielectric's index of refraction (0 or >= 1; 1.5 gives the
    // core material's f0 = 0.04).
    float ior = 1.5f;
    // KHR_materials_specular: strength (factor x texture A, linear) and F0 colour
    // (factor x sRGB texture RGB; the factor may exceed 1) of the dielectric's specular
    // reflection.
    float specular_factor = 1.0f;
    TextureRef specular_texture;
    vec3 specular_color_factor{1.0f};
    TextureRef specular_color_texture;
    // KHR_materials_clearcoat: layer strength (factor x texture R), roughness (factor x
    // texture G), both linear in [0, 1], and the layer's own normal map (scale in .scale;
    // without it the layer follows the interpolated normal, not the base's normal map).
    float clearcoat_factor = 0.0f;
    TextureRef clearcoat_texture;
    float clearcoat_roughness_factor = 0.0f;
    TextureRef clearcoat_roughness_texture;
    TextureRef clearcoat_normal_texture;
    // KHR_materials_sheen: the colour of the fibre layer (factor x sRGB texture RGB,
    // linear, in [0, 1]; black disables the layer) and its roughness (factor x texture
    // A, linear, in [0, 1]).
    vec3 sheen_color_factor{0.0f};
    TextureRef sheen_color_texture;
    float sheen_roughness_factor = 0.0f;
    TextureRef sheen_roughness_texture;
    // KHR_materials_anisotropy: the strength (factor x texture B, linear, in [0, 1]) by
    // which the GGX roughness grows along a direction in the tangent plane: the tangent
    // rotated counter-clockwise by `anisotropy_rotation` radians (toward the bitangent),
    // the texture's RG direction (mapped to [-1, 1]) rotated by it when there is one.
    float anisotropy_strength = 0.0f;
    float anisotropy_rotation = 0.0f;
    TextureRef anisotropy_texture;
    // KHR_materials_iridescence: a thin dielectric film over the material, of strength
    // factor x texture R (linear, in [0, 1]; 0 disables it), index of refraction
    // `iridescence_ior` and thickness in nanometres: the maximum, or
    // mix(minimum, maximum, texture G) with a thickness texture.
    float iridescence_factor = 0.0f;
    TextureRef iridescence_texture;
    float iridescence_ior = 1.3f;
    float iridescence_thickness_min = 100.0f;
    float iridescence_thickness_max = 400.0f;
    TextureRef iridescence_thickness_texture;
    // KHR_materials_transmission: the share of the light entering the dielectric that
    // passes through the (infinitely thin) surface instead of being diffusely
    // re-emitted (factor x texture R, linear, in [0, 1]).
    float transmission_factor = 0.0f;
    TextureRef transmission_texture;
    // KHR_materials_diffuse_transmission: the share of the light entering the dielectric
    // that the diffuse base transmits to the other side of the (infinitely thin)
    // surface instead of reflecting it (factor x texture A, linear, in [0, 1]), and
    // the colour of that light (factor x sRGB texture RGB, in [0, 1]).
    float diffuse_transmission_factor = 0.0f;
    TextureRef diffuse_transmission_texture;
    vec3 diffuse_transmission_color_factor{1.0f};
    TextureRef diffuse_transmission_color_texture;
    // KHR_materials_volume: thicknessFactor > 0 makes the surface the boundary of a
    // homogeneous medium (the mesh must be closed) instead of a thin wall: rays refract
    // through it by the IOR, and inside they lose exp(-sigma d) over a distance d with
    // sigma = -ln(attenuationColor) / attenuationDistance (per channel; the default
    // distance, +inf, absorbs nothing). The thickness value itself (and its texture) is
    // a rasteriser's stand-in for the distance a path tracer measures, so only its sign
    // matters here. See is_volume_boundary().
    float thickness_factor = 0.0f;
    float attenuation_distance = std::numeric_limits<float>::infinity();
    vec3 attenuation_color{1.0f};
    // KHR_materials_dispersion: 20 / V_d for the Abbe number V_d (0: none). The IOR then
    // varies with the wavelength (Cauchy's two terms through `ior` at 587.56 nm);
    // dispersed_ior() gives it for glint's three channels.
    float dispersion = 0.0f;
    AlphaMode alpha_mode = AlphaMode::Opaque;
    float alpha_cutoff = 0.5f;
    bool double_sided = false;
    bool unlit = false;                  // KHR_materials_unlit
    // Material extensions present on this material that glint does not render; the
    // core material is used instead and a warning names them.
    std::vector<std::string> unsupported_extensions;

    // KHR_materials_volume only acts with transmission (the extension's "light enters
    // the volume through transmission"): a surface is a volume boundary when it has a
    // thickness and a transmission factor, and is not unlit. doubleSided does not apply
    // to volume boundaries (the extension: "The doubleSided property has no effect").
    bool is_volume_boundary() const {
        return thickness_factor > 0.0f && transmission_factor > 0.0f && !unlit;
    }
    // KHR_materials_dispersion: the IOR at the wavelength of colour channel c (0 R, 1 G,
    // 2 B: 611.3, 549.1 and 464.3 nm, the dominant wavelengths of the Rec. 709
    // primaries) from Cauchy's two terms through `ior` at the d line (587.56 nm) and the
    // Abbe number V_d = 20 / dispersion, n_F - n_C = (ior - 1) / V_d:
    //   n(lambda) = ior + (ior - 1) / V_d (523655 nm^2 / lambda^2 - 1.5168).
    // At least 1; `ior` itself without dispersion.
    float dispersed_ior(int c) const {
        if (!(dispersion > 0.0f)) return ior;
        static constexpr float kLambda[3] = {611.3f, 549.1f, 464.3f};
        const float lambda = kLambda[c < 0 ? 0 : c > 2 ? 2 : c];
        const float n = ior + (ior - 1.0f) * (dispersion / 20.0f) *
                                  (523655.0f / (lambda * lambda) - 1.5168f);
        return n > 1.0f ? n : 1.0f;
    }
};

// ---------------------------------------------------------------------------------------
// Meshes (glTF 2.0 section 3.7)

enum class PrimitiveMode : int {
    Points = 0, Lines = 1, LineLoop = 2, LineStrip = 3,
    Triangles = 4, TriangleStrip = 5, TriangleFan = 6
};

// Morph target deltas; an absent attribute is an empty vector.
struct MorphTarget {
    std::vector<vec3> positions;
    std::vector<vec3> normals;
    std::vector<vec3> tangents;  // xyz deltas; the base handedness w is kept
};

// One drawable primitive, always as a triangle list in object space. Strips and fans
// are converted at import; points and lines never reach this struct.
struct Primitive {
    std::vector<vec3> positions;
    std::vector<vec3> normals;                  // empty: flat normals (glTF 2.0 3.7.2.1)
    std::vector<vec4> tangents;                 // xyz + handedness w (+1 or -1)
    std::vector<std::vector<vec2>> texcoords;   // TEXCOORD_0, TEXCOORD_1, ...
    std::vector<std::vector<vec4>> colors;      // COLOR_0, ... as linear RGBA (vec3 -> a=1)
    std::vector<std::vector<uvec4>> joints;     // JOINTS_0, JOINTS_1, ...
    std::vector<std::vector<vec4>> weights;     // WEIGHTS_0, WEIGHTS_1, ...
    std::vector<uint32_t> indices;              // 3 per triangle, each < positions.size()
    std::vector<MorphTarget> targets;
    int32_t material = kInvalidIndex;           // kInvalidIndex: the spec's default material
    // KHR_materials_variants: the material of each variant that maps one (Scene::variants
    // index); a variant without a mapping keeps `material`.
    struct VariantMaterial {
        int32_t variant = kInvalidIndex;
        int32_t material = kInvalidIndex;
    };
    std::vector<VariantMaterial> variant_materials;
    PrimitiveMode source_mode = PrimitiveMode::Triangles;

    size_t vertex_count() const { return positions.size(); }
    size_t triangle_count() const { return indices.size() / 3; }
};

struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
    std::vector<float> weights;  // default morph weights; may be empty
    size_t skipped_primitives = 0;  // points/lines or invalid primitives left out
};

// ---------------------------------------------------------------------------------------
// Nodes, scenes, cameras, lights, skins (glTF 2.0 sections 3.5, 3.10, 3.7.3)

struct Node {
    std::string name;
    int32_t parent = kInvalidIndex;
    std::vector<int32_t> children;
    // Local transform: matrix when has_matrix, else T * R * S.
    bool has_matrix = false;
    mat4 matrix{1.0f};
    vec3 translation{0.0f};
    quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // glm order (w, x, y, z)
    vec3 scale{1.0f};
    int32_t mesh = kInvalidIndex;
    int32_t skin = kInvalidIndex;
    int32_t camera = kInvalidIndex;
    int32_t light = kInvalidIndex;  // KHR_lights_punctual
    std::vector<float> weights;     // morph weights overriding the mesh's
    // KHR_node_visibility: false hides the node's meshes and lights and those of all its
    // descendants (whatever theirs say); cameras stay usable.
    bool visible = true;
    // EXT_mesh_gpu_instancing: one local transform per instance (applied before the
    // node's world transform). Empty: the node is drawn once.
    std::vector<mat4> instances;
};

struct SceneRoot {
    std::string name;
    std::vector<int32_t> nodes;
};

enum class CameraType { Perspective, Orthographic };

struct Camera {
    std::string name;
    CameraType type = CameraType::Perspective;
    float yfov_rad = 0.8f;
    float aspect_ratio = 0.0f;  // 0: use the image's aspect
    float znear = 0.01f;
    float zfar = 0.0f;          // 0: infinite
    float xmag = 1.0f;          // orthographic half-extents
    float ymag = 1.0f;
};

enum class LightType { Directional, Point, Spot };

// KHR_lights_punctual. Intensity: candela for point and spot, lux for directional.
// Lights shine along the node's local -Z.
struct Light {
    std::string name;
    LightType type = LightType::Point;
    vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;  // 0: infinite
    float inner_cone_angle = 0.0f;
    float outer_cone_angle = kPi / 4.0f;
};

struct Skin {
    std::string name;
    std::vector<int32_t> joints;
    std::vector<mat4> inverse_bind_matrices;  // one per joint (identity when absent)
    int32_t skeleton = kInvalidIndex;
};

// ---------------------------------------------------------------------------------------
// Animations (glTF 2.0 section 3.11)

enum class Interpolation { Step, Linear, CubicSpline };
// Property: a KHR_animation_pointer target other than a node's TRS or weights (a
// material, light or camera property; see AnimatedProperty).
// Visibility: KHR_node_visibility's `visible`, through KHR_animation_pointer (a bool: 0 is
// false, anything else true).
enum class AnimationPath { Translation, Rotation, Scale, Weights, Visibility, Property };

// The material, light and camera properties glint animates through KHR_animation_pointer
// (pointer names in gltf/import.cpp). Texture* are KHR_texture_transform's offset,
// rotation and scale of the texture slot AnimationChannel::slot names.
enum class AnimatedProperty : uint8_t {
    BaseColorFactor, MetallicFactor, RoughnessFactor, EmissiveFactor, EmissiveStrength,
    AlphaCutoff, NormalScale, OcclusionStrength, Ior, SpecularFactor, SpecularColorFactor,
    ClearcoatFactor, ClearcoatRoughnessFactor, SheenColorFactor, SheenRoughnessFactor,
    AnisotropyStrength, AnisotropyRotation, IridescenceFactor, IridescenceIor,
    IridescenceThicknessMinimum, IridescenceThicknessMaximum, TransmissionFactor,
    ThicknessFactor, AttenuationDistance, AttenuationColor, Dispersion,
    DiffuseTransmissionFactor, DiffuseTransmissionColorFactor, ClearcoatNormalScale,
    TextureOffset, TextureRotation, TextureScale,
    LightColor, LightIntensity, LightRange, LightInnerConeAngle, LightOuterConeAngle,
    CameraYfov, CameraAspectRatio, CameraZnear, CameraZfar, CameraXmag, CameraYmag,
};

// The texture slots whose KHR_texture_transform can be animated: the core material's
// and those of the KHR_materials_* extensions glint renders.
enum class TextureSlot : uint8_t {
    None, BaseColor, MetallicRoughness, Normal, Occlusion, Emissive,
    Specular, SpecularColor, Clearcoat, ClearcoatRoughness, ClearcoatNormal, SheenColor,
    SheenRoughness, Anisotropy, Iridescence, IridescenceThickness, Transmission,
    DiffuseTransmission, DiffuseTransmissionColor,
};

struct AnimationSampler {
    std::vector<float> times;   // seconds, strictly increasing after validation
    std::vector<float> values;  // flat; per key: components (x3 for CUBICSPLINE:
                                // in-tangent, value, out-tangent)
    Interpolation interpolation = Interpolation::Linear;
    int components = 0;         // 3 T/S, 4 R, morph target count for weights
};

struct AnimationChannel {
    int32_t sampler = kInvalidIndex;
    int32_t node = kInvalidIndex;  // also the material, light or camera of a Property
    AnimationPath path = AnimationPath::Translation;
    AnimatedProperty property = AnimatedProperty::BaseColorFactor;  // path == Property
    TextureSlot slot = TextureSlot::None;  // for the Texture* properties
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;  // only valid channels are kept
    float start_s = 0.0f;     // earliest key time over the kept channels
    float duration_s = 0.0f;  // latest key time (glTF clips start at time 0)
};

// A file outside the asset file that the import read through a uri (a buffer or an
// image; glTF 2.0, 2.8 "URIs"), with the SHA-256 of the bytes read: what a saved output
// was made from besides the asset file itself. Recorded when
// ImportOptions::hash_external_files is set.
struct ExternalFile {
    std::string uri;     // as written in the asset (percent-encoded, relative)
    std::string sha256;  // lower-case hex; empty: the file could not be read
};

// ---------------------------------------------------------------------------------------
// Extensions

struct ExtensionUse {
    std::string name;
    bool required = false;
    bool supported = false;
    std::string note;  // what glint does with it
};

// The whole asset. Owned by value; later stages take const references.
struct Scene {
    std::string source_path;  // as given to the importer
    std::string generator;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Image> images;
    std::vector<Sampler> samplers;
    std::vector<Node> nodes;
    std::vector<SceneRoot> scenes;
    int32_t default_scene = kInvalidIndex;  // `scene`, else 0, else none
    std::vector<Camera> cameras;
    std::vector<Light> lights;
    std::vector<Skin> skins;
    std::vector<Animation> animations;
    std::vector<ExtensionUse> extensions;  // extensionsUsed, with support status
    // KHR_materials_variants: the variant names, by index (select_material_variant).
    std::vector<std::string> variants;
    // Each distinct uri read from disk, in the order first read; empty unless
    // ImportOptions::hash_external_files.
    std::vector<ExternalFile> external_files;

    // The scene index to render when the caller has no preference.
    int32_t render_scene() const {
        if (default_scene >= 0 && default_scene < static_cast<int32_t>(scenes.size()))
            return default_scene;
        return scenes.empty() ? kInvalidIndex : 0;
    }
};

// The material used when a primitive names none (glTF 2.0, 3.9.6 "default material").
inline const Material& default_material() {
    static const Material m;
    return m;
}

}  // namespace glint
