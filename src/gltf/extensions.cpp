// glint's extension support table.
#include "gltf/extensions.h"

namespace glint::gltf {

const std::vector<ExtensionSupport>& known_extensions() {
    static const std::vector<ExtensionSupport> kTable = {
        {"KHR_materials_emissive_strength", SupportLevel::Full, "emission scaled"},
        {"KHR_materials_unlit", SupportLevel::Full, "surface emits its base colour"},
        {"KHR_texture_transform", SupportLevel::Full, "UV offset, rotation, scale, texCoord"},
        {"KHR_mesh_quantization", SupportLevel::Full, "integer attributes dequantized"},
        {"KHR_draco_mesh_compression", SupportLevel::Full, "decoded with libdraco"},
        {"EXT_meshopt_compression", SupportLevel::Full, "decoded with libmeshoptimizer"},
        {"KHR_lights_punctual", SupportLevel::Full, "point, spot and directional lights"},
        {"EXT_mesh_gpu_instancing", SupportLevel::Full, "instances placed"},
        {"EXT_texture_webp", SupportLevel::Full, "WebP decoded with libwebp"},
        {"KHR_node_visibility", SupportLevel::Full,
         "hidden nodes and their descendants draw no meshes or lights; animatable"},
        {"KHR_animation_pointer", SupportLevel::Partial,
         "node translation/rotation/scale/weights, mesh weights, material factors, core "
         "and extension texture transforms, light and camera properties, node "
         "visibility; other pointers ignored"},
        {"KHR_texture_basisu", SupportLevel::Ignored,
         "no KTX2/Basis decoder in Debian 12; the fallback image or the factor is used"},
        {"KHR_materials_transmission", SupportLevel::Full,
         "thin-walled GGX transmission; smooth surfaces pass rays and shadow rays straight"},
        {"KHR_materials_diffuse_transmission", SupportLevel::Full,
         "Lambertian BTDF of the diffuse base (factor, colour, textures); thin-walled"},
        {"KHR_materials_volume", SupportLevel::Full,
         "boundaries refract (smooth: Snell; rough: Walter et al.'s BTDF), media absorb "
         "(attenuation); the thickness texture is a rasteriser's stand-in, not used"},
        {"KHR_materials_ior", SupportLevel::Full, "dielectric Fresnel f0 from the ior"},
        {"KHR_materials_specular", SupportLevel::Full,
         "dielectric specular strength and F0 colour, factors and textures"},
        {"KHR_materials_clearcoat", SupportLevel::Full,
         "GGX coat layer (strength, roughness, normal map) over the material and its "
         "emission"},
        {"KHR_materials_sheen", SupportLevel::Full,
         "Charlie fibre layer over the material, albedo-scaled; beneath a clearcoat"},
        {"KHR_materials_iridescence", SupportLevel::Full,
         "thin-film Fresnel (Belcour and Barla, the extension's analytic spectral "
         "integration) at the microfacet's angle; strength, film IOR, thickness texture"},
        {"KHR_materials_anisotropy", SupportLevel::Full,
         "anisotropic GGX (strength, rotation, direction texture) for the specular and "
         "thin-walled transmission lobes"},
        {"KHR_materials_dispersion", SupportLevel::Full,
         "the IOR of volume boundaries per colour channel (Cauchy through the Abbe "
         "number); a path that meets one carries one channel"},
        {"KHR_materials_variants", SupportLevel::Full,
         "default materials rendered; --variant NAME|INDEX renders a variant's materials"},
        {"KHR_materials_pbrSpecularGlossiness", SupportLevel::Ignored,
         "archived extension; metallic-roughness fallback rendered"},
        {"KHR_xmp_json_ld", SupportLevel::Ignored, "metadata only"},
        {"KHR_xmp", SupportLevel::Ignored, "metadata only"},
        {"MSFT_texture_dds", SupportLevel::Ignored, "DDS images not used; core source used"},
        {"MSFT_lod", SupportLevel::Ignored, "highest level of detail rendered"},
        {"EXT_lights_image_based", SupportLevel::Ignored, "use --env instead"},
        {"EXT_texture_avif", SupportLevel::Ignored, "core source used"},
    };
    return kTable;
}

const ExtensionSupport* find_extension_support(const std::string& name) {
    for (const ExtensionSupport& e : known_extensions())
        if (name == e.name) return &e;
    return nullptr;
}

}  // namespace glint::gltf
