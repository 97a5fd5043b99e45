// Tests of src/material/shading_point.h: glTF 2.0 section 3.9 inputs (factors x
// textures x COLOR_0, B = metal / G = rough), emission with KHR_materials_emissive_strength,
// normal mapping with scale and handedness, back faces, shading-normal bending, unlit,
// the default material and alpha coverage.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "material/shading_point.h"
#include "material/texture.h"

namespace glint {
namespace {

Image solid(uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    Image img;
    img.width = img.height = 1;
    img.pixels = {r, g, b, a};
    return img;
}

// Textures: 0 base colour (sRGB 188, alpha 128), 1 metallic-roughness (G 51, B 204),
// 2 emissive (sRGB 188), 3 a normal map tilted toward +x: (0.5 + 0.5 sin, 0.5, ...).
Scene make_scene() {
    Scene s;
    s.images = {solid(188, 188, 188, 128), solid(0, 51, 204, 255), solid(188, 188, 188, 255),
                solid(218, 128, 221, 255)};
    for (int i = 0; i < 4; ++i) {
        Texture t;
        t.image = i;
        s.textures.push_back(t);
    }
    Material m;
    m.base_color_factor = vec4(0.5f, 1.0f, 1.0f, 0.8f);
    m.base_color_texture.texture = 0;
    m.metallic_factor = 0.5f;
    m.roughness_factor = 1.0f;
    m.metallic_roughness_texture.texture = 1;
    m.emissive_factor = vec3(1.0f, 0.5f, 0.0f);
    m.emissive_texture.texture = 2;
    m.emissive_strength = 4.0f;
    s.materials.push_back(m);
    Material normal_mapped;
    normal_mapped.normal_texture.texture = 3;
    s.materials.push_back(normal_mapped);
    Material unlit;
    unlit.unlit = true;
    unlit.base_color_factor = vec4(0.2f, 0.4f, 0.6f, 1.0f);
    unlit.emissive_factor = vec3(9.0f);
    s.materials.push_back(unlit);
    return s;
}

SurfaceAttributes flat_up() {
    SurfaceAttributes a;
    a.geometric_normal = vec3(0, 0, 1);
    a.shading_normal = vec3(0, 0, 1);
    a.tangent = vec4(1, 0, 0, 1);
    a.uv_count = 1;
    return a;
}

// KHR_materials_specular: strength = factor x texture A (linear), colour = factor x
// texture RGB (sRGB); with KHR_materials_ior's f0 they set the dielectric's Fresnel.
TEST(ShadingPoint, IorAndSpecularFactorsAndTextures) {
    Scene scene = make_scene();
    Material m;
    m.ior = 1.33f;
    m.specular_factor = 0.5f;
    m.specular_texture.texture = 0;  // alpha 128, linear
    m.specular_color_factor = vec3(2.0f, 1.0f, 0.5f);
    m.specular_color_texture.texture = 2;  // sRGB 188
    scene.materials.push_back(m);
    const int32_t index = static_cast<int32_t>(scene.materials.size()) - 1;
    const ShadingPoint sp = compute_shading_point(scene, index, flat_up(), vec3(0, 0, 1));
    const float tex = 0.5029f;  // sRGB code 188
    const float weight = 0.5f * 128.0f / 255.0f;
    const float f0 = std::pow(0.33f / 2.33f, 2.0f);
    EXPECT_NEAR(sp.bsdf.dielectric_f90, weight, 1e-6f);
    EXPECT_NEAR(sp.bsdf.dielectric_f0.x, f0 * 2.0f * tex * weight, 1e-5f);
    EXPECT_NEAR(sp.bsdf.dielectric_f0.y, f0 * 1.0f * tex * weight, 1e-5f);
    EXPECT_NEAR(sp.bsdf.dielectric_f0.z, f0 * 0.5f * tex * weight, 1e-5f);
    // The bound-texture path (the renderer's) gives the same point.
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    const ShadingPoint fast = compute_shading_point(
        scene, scene.materials.back(), textures_of(bound, index), flat_up(), vec3(0, 0, 1));
    EXPECT_EQ(fast.bsdf.dielectric_f0, sp.bsdf.dielectric_f0);
    // Without the extensions: the core material's 0.04 and 1.
    const ShadingPoint core = compute_shading_point(scene, 0, flat_up(), vec3(0, 0, 1));
    EXPECT_EQ(core.bsdf.dielectric_f0, vec3(kDielectricF0));
    EXPECT_EQ(core.bsdf.dielectric_f90, 1.0f);
}

// KHR_materials_diffuse_transmission: strength = factor x texture A (linear), colour =
// factor x texture RGB (sRGB), after KHR_materials_transmission, whose diffuse share it
// splits; factor 0 leaves the material as it was, and unlit materials never get it.
TEST(ShadingPoint, DiffuseTransmissionFactorsAndTextures) {
    Scene scene = make_scene();
    Material m;
    m.diffuse_transmission_factor = 0.8f;
    m.diffuse_transmission_texture.texture = 0;        // alpha 128, linear
    m.diffuse_transmission_color_factor = vec3(1.0f, 0.5f, 0.25f);
    m.diffuse_transmission_color_texture.texture = 2;  // sRGB 188
    m.transmission_factor = 0.5f;
    m.roughness_factor = 0.5f;                          // a rough BTDF lobe
    scene.materials.push_back(m);
    const auto index = static_cast<int32_t>(scene.materials.size()) - 1;
    const vec3 up(0, 0, 1);
    const ShadingPoint sp = compute_shading_point(scene, index, flat_up(), up);
    const float dt = 0.8f * 128.0f / 255.0f, tex = 0.5029f;  // sRGB code 188
    EXPECT_NEAR(sp.bsdf.diffuse_transmission, dt, 1e-6f);
    // The diffuse base is the 1 - 0.5 share; dt of it transmits with the colour.
    EXPECT_NEAR(sp.bsdf.diffuse_weight, 0.5f * (1.0f - dt), 1e-6f);
    EXPECT_NEAR(sp.bsdf.diffuse_transmission_color.x, 0.5f * dt * tex, 1e-4f);
    EXPECT_NEAR(sp.bsdf.diffuse_transmission_color.y, 0.5f * dt * 0.5f * tex, 1e-4f);
    EXPECT_NEAR(sp.bsdf.diffuse_transmission_color.z, 0.5f * dt * 0.25f * tex, 1e-4f);
    EXPECT_EQ(sp.bsdf.transmission, 0.5f);
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    const ShadingPoint fast = compute_shading_point(
        scene, scene.materials.back(), textures_of(bound, index), flat_up(), up);
    EXPECT_EQ(fast.bsdf.diffuse_transmission, sp.bsdf.diffuse_transmission);
    EXPECT_EQ(fast.bsdf.diffuse_transmission_color, sp.bsdf.diffuse_transmission_color);
    EXPECT_EQ(compute_shading_point(scene, 0, flat_up(), up).bsdf.diffuse_transmission, 0.0f);
    m.unlit = true;
    scene.materials.push_back(m);
    EXPECT_EQ(compute_shading_point(scene, index + 1, flat_up(), up).bsdf.diffuse_transmission,
              0.0f);
}

// KHR_materials_sheen: colour = factor x texture RGB (sRGB), roughness = factor x
// texture A (linear); a black factor leaves the material without the layer, and unlit
// materials never get one.
TEST(ShadingPoint, SheenFactorsAndTextures) {
    Scene scene = make_scene();
    Material m;
    m.sheen_color_factor = vec3(1.0f, 0.5f, 0.25f);
    m.sheen_color_texture.texture = 2;      // sRGB 188
    m.sheen_roughness_factor = 0.8f;
    m.sheen_roughness_texture.texture = 0;  // alpha 128, linear
    scene.materials.push_back(m);
    const auto index = static_cast<int32_t>(scene.materials.size()) - 1;
    const vec3 up(0, 0, 1);
    const ShadingPoint sp = compute_shading_point(scene, index, flat_up(), up);
    const float tex = 0.5029f;  // sRGB code 188
    EXPECT_NEAR(sp.bsdf.sheen_color.x, tex, 1e-4f);
    EXPECT_NEAR(sp.bsdf.sheen_color.y, 0.5f * tex, 1e-4f);
    EXPECT_NEAR(sp.bsdf.sheen_color.z, 0.25f * tex, 1e-4f);
    EXPECT_NEAR(sp.bsdf.sheen, tex, 1e-4f);
    EXPECT_NEAR(sp.bsdf.sheen_roughness, 0.8f * 128.0f / 255.0f, 1e-6f);
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    const ShadingPoint fast = compute_shading_point(
        scene, scene.materials.back(), textures_of(bound, index), flat_up(), up);
    EXPECT_EQ(fast.bsdf.sheen_color, sp.bsdf.sheen_color);
    EXPECT_EQ(fast.bsdf.sheen_roughness, sp.bsdf.sheen_roughness);
    EXPECT_EQ(compute_shading_point(scene, 0, flat_up(), up).bsdf.sheen, 0.0f);
    m.unlit = true;
    scene.materials.push_back(m);
    EXPECT_EQ(compute_shading_point(scene, index + 1, flat_up(), up).bsdf.sheen, 0.0f);
}

// KHR_materials_anisotropy: strength = factor x texture B; the direction is the rotation
// (counter-clockwise from the tangent toward the bitangent), or the texture's RG mapped to
// [-1, 1] and rotated by it, and becomes the shading frame's x axis, along which the
// BSDF's alpha grows to mix(alpha, 1, strength^2).
TEST(ShadingPoint, AnisotropyDirectionAndStrength) {
    Scene scene = make_scene();
    // Texture 4: direction (0, 1) (the bitangent), strength 0.5.
    scene.images.push_back(solid(128, 255, 128, 255));
    Texture t;
    t.image = 4;
    scene.textures.push_back(t);
    // The tangent frame: tangent +x, bitangent +y (handedness +1) around +z.
    Material m;
    m.roughness_factor = 0.5f;
    m.metallic_factor = 1.0f;
    m.anisotropy_strength = 0.8f;
    m.anisotropy_rotation = 0.5f * kPi;  // toward the bitangent
    scene.materials.push_back(m);
    const auto rotated = static_cast<int32_t>(scene.materials.size()) - 1;
    m.anisotropy_texture.texture = 4;
    m.anisotropy_rotation = 0.25f * kPi;  // the texture's +y, a further 45 degrees
    scene.materials.push_back(m);
    const auto textured = rotated + 1;
    const vec3 up(0, 0, 1);
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);

    const ShadingPoint a = compute_shading_point(scene, rotated, flat_up(), up);
    ASSERT_TRUE(a.bsdf.anisotropic);
    EXPECT_NEAR(a.frame.t.x, 0.0f, 1e-6f);
    EXPECT_NEAR(a.frame.t.y, 1.0f, 1e-6f);
    EXPECT_NEAR(a.frame.n.z, 1.0f, 1e-6f);
    const float alpha = 0.25f;
    EXPECT_FLOAT_EQ(a.bsdf.alpha, alpha);
    EXPECT_NEAR(a.bsdf.alpha_t, alpha * (1.0f - 0.64f) + 0.64f, 1e-6f);

    const ShadingPoint b = compute_shading_point(scene, textured, flat_up(), up);
    ASSERT_TRUE(b.bsdf.anisotropic);
    // (0, 1) rotated by 45 degrees counter-clockwise: (-sqrt(1/2), sqrt(1/2)); the texel's
    // 128 maps to 1/255 rather than 0, hence the tolerance.
    EXPECT_NEAR(b.frame.t.x, -std::sqrt(0.5f), 5e-3f);
    EXPECT_NEAR(b.frame.t.y, std::sqrt(0.5f), 5e-3f);
    const float s = 0.8f * 128.0f / 255.0f;
    EXPECT_NEAR(b.bsdf.alpha_t, alpha * (1.0f - s * s) + s * s, 1e-5f);
    // The bound-texture path (the renderer's) gives the same point.
    const ShadingPoint fast = compute_shading_point(scene, scene.materials.back(),
                                                    textures_of(bound, textured), flat_up(), up);
    EXPECT_EQ(fast.frame.t, b.frame.t);
    EXPECT_EQ(fast.bsdf.alpha_t, b.bsdf.alpha_t);

    // A flipped tangent handedness flips the bitangent, so the rotation turns the other
    // way in world space.
    SurfaceAttributes mirrored = flat_up();
    mirrored.tangent.w = -1.0f;
    EXPECT_NEAR(compute_shading_point(scene, rotated, mirrored, up).frame.t.y, -1.0f, 1e-6f);
    // Strength 0 (the default) and unlit materials stay isotropic.
    EXPECT_FALSE(compute_shading_point(scene, 0, flat_up(), up).bsdf.anisotropic);
    m.unlit = true;
    scene.materials.push_back(m);
    EXPECT_FALSE(compute_shading_point(scene, textured + 1, flat_up(), up).bsdf.anisotropic);
}

// KHR_materials_iridescence: strength = factor x texture R; thickness = the maximum, or
// mix(minimum, maximum, texture G) with a thickness texture; unlit materials get no film.
TEST(ShadingPoint, IridescenceFactorsAndTextures) {
    Scene scene = make_scene();
    Material m;
    m.iridescence_factor = 0.8f;
    m.iridescence_ior = 1.6f;
    m.iridescence_thickness_min = 200.0f;
    m.iridescence_thickness_max = 700.0f;
    scene.materials.push_back(m);
    const auto plain = static_cast<int32_t>(scene.materials.size()) - 1;
    m.iridescence_texture.texture = 1;            // R 0, linear
    m.iridescence_thickness_texture.texture = 1;  // G 51, linear
    scene.materials.push_back(m);
    m.iridescence_texture.texture = 0;            // R 188, linear
    scene.materials.push_back(m);
    const auto textured = plain + 2;
    const vec3 up(0, 0, 1);
    const ShadingPoint a = compute_shading_point(scene, plain, flat_up(), up);
    EXPECT_FLOAT_EQ(a.bsdf.iridescence, 0.8f);
    EXPECT_FLOAT_EQ(a.bsdf.iridescence_ior, 1.6f);
    EXPECT_FLOAT_EQ(a.bsdf.iridescence_thickness, 700.0f);
    EXPECT_EQ(compute_shading_point(scene, plain + 1, flat_up(), up).bsdf.iridescence, 0.0f);
    const ShadingPoint b = compute_shading_point(scene, textured, flat_up(), up);
    EXPECT_NEAR(b.bsdf.iridescence, 0.8f * 188.0f / 255.0f, 1e-5f);
    EXPECT_NEAR(b.bsdf.iridescence_thickness, 200.0f + 500.0f * 51.0f / 255.0f, 1e-3f);
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    const ShadingPoint fast = compute_shading_point(scene, scene.materials.back(),
                                                    textures_of(bound, textured), flat_up(), up);
    EXPECT_EQ(fast.bsdf.iridescence, b.bsdf.iridescence);
    EXPECT_EQ(fast.bsdf.iridescence_thickness, b.bsdf.iridescence_thickness);
    EXPECT_EQ(compute_shading_point(scene, 0, flat_up(), up).bsdf.iridescence, 0.0f);
    m.unlit = true;
    scene.materials.push_back(m);
    EXPECT_EQ(compute_shading_point(scene, textured + 1, flat_up(), up).bsdf.iridescence, 0.0f);
}

// KHR_materials_clearcoat: strength = factor x texture R, roughness = factor x texture G;
// without a clearcoat normal map the layer follows the interpolated normal, not the base
// material's normal map.
TEST(ShadingPoint, ClearcoatFactorsTexturesAndNormal) {
    Scene scene = make_scene();
    Material m;
    m.normal_texture.texture = 3;  // tilts the base's shading normal toward +x
    m.clearcoat_factor = 0.5f;
    m.clearcoat_texture.texture = 1;            // R 0
    m.clearcoat_roughness_factor = 0.8f;
    m.clearcoat_roughness_texture.texture = 1;  // G 51
    scene.materials.push_back(m);
    m.clearcoat_texture = TextureRef{};
    // The coat's own map, tilted toward +y (the base's tilts toward +x).
    scene.images.push_back(solid(128, 218, 221, 255));
    Texture coat_map;
    coat_map.image = static_cast<int32_t>(scene.images.size()) - 1;
    scene.textures.push_back(coat_map);
    m.clearcoat_normal_texture.texture = static_cast<int32_t>(scene.textures.size()) - 1;
    scene.materials.push_back(m);
    const auto n = static_cast<int32_t>(scene.materials.size());
    const vec3 up(0, 0, 1);
    const ShadingPoint a = compute_shading_point(scene, n - 2, flat_up(), up);
    EXPECT_EQ(a.bsdf.coat, 0.0f);  // factor x R = 0.5 x 0
    const float r = 0.8f * 51.0f / 255.0f;
    EXPECT_NEAR(a.bsdf.coat_alpha, r * r, 1e-6f);
    EXPECT_GT(a.frame.n.x, 0.1f);  // the base is normal-mapped ...
    const vec3 coat_world = a.frame.to_world(a.bsdf.coat_normal);
    EXPECT_NEAR(coat_world.z, 1.0f, 1e-5f);  // ... the coat is not
    const ShadingPoint b = compute_shading_point(scene, n - 1, flat_up(), up);
    EXPECT_FLOAT_EQ(b.bsdf.coat, 0.5f);
    const vec3 mapped = b.frame.to_world(b.bsdf.coat_normal);
    EXPECT_GT(b.frame.n.x, 0.1f);           // the base follows its map (+x) ...
    EXPECT_GT(mapped.y, 0.1f);              // ... the coat its own (+y)
    EXPECT_NEAR(mapped.x, 0.0f, 0.01f);  // R 128 encodes 2 x 128 / 255 - 1 = 0.004
    EXPECT_NEAR(glm::length(mapped), 1.0f, 1e-5f);
    // Uncoated materials keep no layer.
    EXPECT_EQ(compute_shading_point(scene, 0, flat_up(), up).bsdf.coat, 0.0f);
}

// KHR_materials_clearcoat, "Emission": the coat lies over the emission too, which it
// dims by 1 - clearcoat x Fc(V.Nc), Fc = 0.04 + 0.96 (1 - V.Nc)^5: by 2% facing a
// half-strength coat, more toward grazing. Unlit surfaces stay undimmed.
TEST(ShadingPoint, ClearcoatDimsEmission) {
    Scene scene = make_scene();
    Material m = scene.materials[0];  // emissive: (1, 0.5, 0) x sRGB 188 x 4
    m.clearcoat_factor = 0.5f;
    scene.materials.push_back(m);
    Material unlit = scene.materials[2];
    unlit.clearcoat_factor = 1.0f;
    scene.materials.push_back(unlit);
    const auto n = static_cast<int32_t>(scene.materials.size());
    const vec3 up(0, 0, 1);
    const vec3 bare = compute_shading_point(scene, 0, flat_up(), up).emission;
    ASSERT_GT(bare.x, 1.0f);
    const vec3 facing = compute_shading_point(scene, n - 2, flat_up(), up).emission;
    EXPECT_NEAR(facing.x, bare.x * (1.0f - 0.5f * kDielectricF0), 1e-5f * bare.x);
    EXPECT_NEAR(facing.y, bare.y * (1.0f - 0.5f * kDielectricF0), 1e-5f * bare.y);
    const vec3 grazing = glm::normalize(vec3(1.0f, 0.0f, 0.2f));
    const float m5 = std::pow(1.0f - grazing.z, 5.0f);
    const float fc = kDielectricF0 + (1.0f - kDielectricF0) * m5;
    // Emission itself does not depend on the direction: the coat alone changes it.
    ASSERT_EQ(compute_shading_point(scene, 0, flat_up(), grazing).emission, bare);
    const vec3 dimmed = compute_shading_point(scene, n - 2, flat_up(), grazing).emission;
    EXPECT_NEAR(dimmed.x, bare.x * (1.0f - 0.5f * fc), 1e-4f * bare.x);
    EXPECT_LT(dimmed.x, 0.85f * bare.x);  // 1 - 0.5 x 0.36
    // The bound-texture path gives the same value.
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    EXPECT_EQ(compute_shading_point(scene, scene.materials[n - 2], textures_of(bound, n - 2),
                                    flat_up(), grazing)
                  .emission,
              dimmed);
    EXPECT_EQ(compute_shading_point(scene, n - 1, flat_up(), grazing).emission,
              compute_shading_point(scene, 2, flat_up(), grazing).emission);
}

// KHR_materials_transmission: factor x texture R (linear). A smooth surface keeps the
// transmitted light out of the BSDF as its straight transmittance; a rough one gets the
// BTDF lobe; both keep the diffuse share 1 - transmission. Unlit stays unlit.
TEST(ShadingPoint, TransmissionFactorTextureAndSmoothPassThrough) {
    Scene scene = make_scene();
    Material m;
    m.metallic_factor = 0.0f;
    m.roughness_factor = 0.0f;
    m.transmission_factor = 0.5f;
    m.transmission_texture.texture = 0;  // R 188, linear
    scene.materials.push_back(m);
    m.roughness_factor = 0.5f;
    scene.materials.push_back(m);
    m.unlit = true;
    scene.materials.push_back(m);
    const auto n = static_cast<int32_t>(scene.materials.size());
    const vec3 up(0, 0, 1);
    const float t = 0.5f * 188.0f / 255.0f;
    const ShadingPoint smooth = compute_shading_point(scene, n - 3, flat_up(), up);
    EXPECT_EQ(smooth.bsdf.transmission, 0.0f);
    EXPECT_NEAR(smooth.bsdf.diffuse_weight, 1.0f - t, 1e-6f);
    EXPECT_NEAR(smooth.transmittance.x, t * (1.0f - kDielectricF0), 1e-5f);
    EXPECT_EQ(smooth.transmittance.x, smooth.transmittance.z);
    const ShadingPoint rough = compute_shading_point(scene, n - 2, flat_up(), up);
    EXPECT_NEAR(rough.bsdf.transmission, t, 1e-6f);
    EXPECT_NEAR(rough.bsdf.diffuse_weight, 1.0f - t, 1e-6f);
    EXPECT_EQ(rough.transmittance, vec3(0.0f));
    const ShadingPoint unlit = compute_shading_point(scene, n - 1, flat_up(), up);
    EXPECT_TRUE(unlit.unlit);
    EXPECT_EQ(unlit.transmittance, vec3(0.0f));
    // The bound-texture path gives the same values.
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    const ShadingPoint fast = compute_shading_point(scene, scene.materials[n - 3],
                                                    textures_of(bound, n - 3), flat_up(), up);
    EXPECT_EQ(fast.transmittance, smooth.transmittance);
    // Under a clearcoat the straight light is dimmed by the coat's share 1 - w.
    Material coated = scene.materials[n - 3];
    coated.clearcoat_factor = 1.0f;
    scene.materials.push_back(coated);
    const ShadingPoint c = compute_shading_point(scene, n, flat_up(), up);
    EXPECT_NEAR(c.transmittance.x, smooth.transmittance.x * (1.0f - kDielectricF0), 1e-5f);
    // Materials without the extension transmit nothing.
    const ShadingPoint core = compute_shading_point(scene, 0, flat_up(), up);
    EXPECT_EQ(core.transmittance, vec3(0.0f));
    EXPECT_EQ(core.bsdf.diffuse_weight, 1.0f);
}

TEST(ShadingPoint, FactorsTexturesAndVertexColour) {
    const Scene scene = make_scene();
    SurfaceAttributes a = flat_up();
    a.color = vec4(1.0f, 0.5f, 1.0f, 0.5f);
    const ShadingPoint sp = compute_shading_point(scene, 0, a, vec3(0, 0, 1));
    const float tex = 0.5029f;  // sRGB code 188
    EXPECT_NEAR(sp.base_color.x, 0.5f * tex, 2e-4f);
    EXPECT_NEAR(sp.base_color.y, 1.0f * tex * 0.5f, 2e-4f);
    EXPECT_NEAR(sp.alpha, 0.8f * (128.0f / 255.0f) * 0.5f, 1e-5f);  // alpha is linear
    EXPECT_NEAR(sp.metallic, 0.5f * 204.0f / 255.0f, 1e-5f);        // B channel
    EXPECT_NEAR(sp.roughness, 51.0f / 255.0f, 1e-5f);               // G channel
    EXPECT_NEAR(sp.bsdf.alpha, sp.roughness * sp.roughness, 1e-6f);
    // Emission: factor x sRGB texture x strength.
    EXPECT_NEAR(sp.emission.x, 4.0f * tex, 1e-3f);
    EXPECT_NEAR(sp.emission.y, 2.0f * tex, 1e-3f);
    EXPECT_EQ(sp.emission.z, 0.0f);
    EXPECT_FALSE(sp.unlit);
    EXPECT_FALSE(sp.back_face);
}

// The renderer's path (textures bound once per frame, bind_scene_materials) must give
// the shading point of the per-hit path bit for bit: every material, the default one for
// negative and out-of-range indices, textures of different sizes, UV sets and a
// transform, at random UVs, normals, tangents and view directions.
TEST(ShadingPoint, BoundTexturesGiveTheSameBits) {
    Scene scene = make_scene();
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> byte(0, 255);
    const int sizes[4][2] = {{5, 3}, {5, 3}, {4, 4}, {5, 3}};
    for (size_t i = 0; i < scene.images.size(); ++i) {
        Image& img = scene.images[i];
        img.width = sizes[i][0];
        img.height = sizes[i][1];
        img.pixels.resize(static_cast<size_t>(img.width * img.height * 4));
        for (uint8_t& p : img.pixels) p = static_cast<uint8_t>(byte(rng));
    }
    scene.materials[0].metallic_roughness_texture.tex_coord = 1;
    scene.materials[0].emissive_texture.transform.present = true;
    scene.materials[0].emissive_texture.transform.rotation = 0.3f;
    scene.materials[0].emissive_texture.transform.offset = vec2(0.2f, -0.1f);
    Material all = scene.materials[0];
    all.normal_texture.texture = 3;
    all.metallic_roughness_texture.tex_coord = 0;
    scene.materials.push_back(all);
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    ASSERT_EQ(bound.size(), scene.materials.size() + 1);

    std::uniform_real_distribution<float> uv(-1.0f, 2.0f), unit(-1.0f, 1.0f);
    auto random_unit = [&] {
        const vec3 v(unit(rng), unit(rng), unit(rng));
        return glm::dot(v, v) > 1e-4f ? glm::normalize(v) : vec3(0, 0, 1);
    };
    const auto bits = [](const ShadingPoint& p) {
        std::vector<float> f = {p.base_color.x, p.base_color.y, p.base_color.z, p.alpha,
                                p.metallic, p.roughness, p.emission.x, p.emission.y,
                                p.emission.z, p.geometric_normal.x, p.geometric_normal.y,
                                p.geometric_normal.z, p.frame.n.x, p.frame.n.y, p.frame.n.z,
                                p.frame.t.x, p.frame.t.y, p.frame.t.z, p.bsdf.alpha,
                                p.unlit ? 1.0f : 0.0f, p.back_face ? 1.0f : 0.0f};
        std::vector<uint32_t> b(f.size());
        std::memcpy(b.data(), f.data(), f.size() * sizeof(float));
        return b;
    };
    const int32_t indices[] = {-1, 0, 1, 2, 3, 99};
    for (int point = 0; point < 3000; ++point) {
        SurfaceAttributes a;
        a.geometric_normal = random_unit();
        a.shading_normal = random_unit();
        a.tangent = vec4(random_unit(), point % 2 ? 1.0f : -1.0f);
        a.uv_count = 2;
        a.uv[0] = vec2(uv(rng), uv(rng));
        a.uv[1] = vec2(uv(rng), uv(rng));
        const vec3 wo = random_unit();
        for (int32_t index : indices) {
            const Material& m = material_or_default(scene, index);
            const ShadingPoint fast =
                compute_shading_point(scene, m, textures_of(bound, index), a, wo);
            const ShadingPoint slow = compute_shading_point(scene, index, a, wo);
            ASSERT_EQ(bits(fast), bits(slow)) << "point " << point << " material " << index;
        }
    }
}

TEST(ShadingPoint, DefaultMaterial) {
    const Scene scene;
    const ShadingPoint sp = compute_shading_point(scene, kInvalidIndex, flat_up(),
                                                  vec3(0, 0, 1));
    // glTF 2.0, 3.9.6: base colour 1, metallic 1, roughness 1, no emission.
    EXPECT_EQ(sp.base_color, vec3(1.0f));
    EXPECT_EQ(sp.metallic, 1.0f);
    EXPECT_EQ(sp.roughness, 1.0f);
    EXPECT_EQ(sp.emission, vec3(0.0f));
    EXPECT_EQ(&material_or_default(scene, 42), &default_material());
}

TEST(ShadingPoint, NormalMapScaleAndHandedness) {
    Scene scene = make_scene();
    // Texel (218, 128, 221) decodes to about (0.710, 0.004, 0.733): tilted toward +T.
    const vec3 t = vec3(218, 128, 221) / 255.0f * 2.0f - vec3(1.0f);
    SurfaceAttributes a = flat_up();
    const vec3 wo(0, 0, 1);
    const ShadingPoint sp = compute_shading_point(scene, 1, a, wo);
    const vec3 expected = glm::normalize(t);
    EXPECT_NEAR(glm::length(sp.frame.n - expected), 0.0f, 1e-5f);
    // Scale applies to X and Y only (glTF 2.0, 3.9.3).
    scene.materials[1].normal_texture.scale = 0.5f;
    const ShadingPoint half = compute_shading_point(scene, 1, a, wo);
    EXPECT_NEAR(glm::length(half.frame.n -
                            glm::normalize(vec3(0.5f * t.x, 0.5f * t.y, t.z))), 0.0f, 1e-5f);
    scene.materials[1].normal_texture.scale = 1.0f;
    // Tangent along +y with w = -1: bitangent = -(N x T) = +x; the map's X follows T,
    // its Y follows B.
    a.tangent = vec4(0, 1, 0, -1);
    const ShadingPoint rotated = compute_shading_point(scene, 1, a, wo);
    EXPECT_NEAR(glm::length(rotated.frame.n - glm::normalize(vec3(t.y, t.x, t.z))), 0.0f,
                1e-5f);
    // Without a tangent the normal map is skipped.
    a.tangent = vec4(0.0f);
    EXPECT_NEAR(glm::length(compute_shading_point(scene, 1, a, wo).frame.n - vec3(0, 0, 1)),
                0.0f, 1e-6f);
}

TEST(ShadingPoint, BackFacesFlipAndSingleSidedDoNotEmit) {
    Scene scene = make_scene();
    SurfaceAttributes a = flat_up();
    const vec3 wo = glm::normalize(vec3(0.2f, 0.0f, -1.0f));  // below: the back side
    const ShadingPoint sp = compute_shading_point(scene, 0, a, wo);
    EXPECT_TRUE(sp.back_face);
    EXPECT_EQ(sp.geometric_normal, vec3(0, 0, -1));
    EXPECT_GT(glm::dot(sp.frame.n, wo), 0.0f);
    EXPECT_EQ(sp.emission, vec3(0.0f));  // single-sided: front face only
    scene.materials[0].double_sided = true;
    EXPECT_GT(compute_shading_point(scene, 0, a, wo).emission.x, 0.0f);
}

TEST(ShadingPoint, BendsShadingNormalsThatHideTheViewer) {
    const Scene scene;
    SurfaceAttributes a = flat_up();
    // An interpolated normal leaning far away from a grazing viewer.
    a.shading_normal = glm::normalize(vec3(-1.0f, 0.0f, 0.3f));
    const vec3 wo = glm::normalize(vec3(1.0f, 0.0f, 0.1f));
    const ShadingPoint sp = compute_shading_point(scene, kInvalidIndex, a, wo);
    EXPECT_GT(glm::dot(sp.frame.n, wo), 0.0f);
    // The mirror direction of wo about the bent normal is just above the surface.
    const vec3 n = sp.frame.n;
    const vec3 r = 2.0f * glm::dot(wo, n) * n - wo;
    EXPECT_NEAR(r.z, 0.01f, 1e-4f);
    // In the local frame wo is above the horizon, so the BRDF can be sampled.
    const vec3 wo_local = sp.frame.to_local(wo);
    EXPECT_GT(wo_local.z, 0.0f);
    EXPECT_TRUE(sample_bsdf(sp.bsdf, wo_local, 0.5f, vec2(0.5f)).valid);
    // A well-behaved normal is left alone.
    a.shading_normal = glm::normalize(vec3(0.1f, 0.0f, 1.0f));
    const ShadingPoint ok = compute_shading_point(scene, kInvalidIndex, a, vec3(0, 0, 1));
    EXPECT_NEAR(glm::length(ok.frame.n - a.shading_normal), 0.0f, 1e-6f);
    // Random shading normals never produce a frame facing away from wo.
    for (int i = 0; i < 200; ++i) {
        const float ang = 0.05f * static_cast<float>(i);
        a.shading_normal = vec3(std::cos(ang), std::sin(1.7f * ang), std::cos(0.3f * ang));
        const vec3 v = glm::normalize(vec3(std::sin(ang), 0.3f, 0.05f + 0.5f * std::abs(std::cos(ang))));
        const ShadingPoint p = compute_shading_point(scene, kInvalidIndex, a, v);
        ASSERT_GT(glm::dot(p.frame.n, v), 0.0f) << i;
        ASSERT_NEAR(glm::length(p.frame.n), 1.0f, 1e-5f);
        ASSERT_NEAR(glm::dot(p.frame.n, p.frame.t), 0.0f, 1e-5f);
    }
    // Degenerate inputs fall back to the geometric normal.
    a.shading_normal = vec3(NAN);
    EXPECT_EQ(compute_shading_point(scene, kInvalidIndex, a, vec3(0, 0, 1)).frame.n,
              vec3(0, 0, 1));
}

TEST(ShadingPoint, UnlitEmitsBaseColour) {
    const Scene scene = make_scene();
    const ShadingPoint sp = compute_shading_point(scene, 2, flat_up(), vec3(0, 0, 1));
    EXPECT_TRUE(sp.unlit);
    EXPECT_NEAR(glm::length(sp.emission - vec3(0.2f, 0.4f, 0.6f)), 0.0f, 1e-6f);
}

TEST(ShadingPoint, AlphaCoverage) {
    Scene scene = make_scene();
    SurfaceAttributes a = flat_up();
    Material& m = scene.materials[0];
    const float alpha = 0.8f * 128.0f / 255.0f;  // ~0.4
    EXPECT_NEAR(eval_base_alpha(scene, m, a), alpha, 1e-6f);
    m.alpha_mode = AlphaMode::Opaque;
    EXPECT_EQ(eval_coverage(scene, m, a), 1.0f);
    m.alpha_mode = AlphaMode::Mask;  // default cutoff 0.5
    EXPECT_EQ(eval_coverage(scene, m, a), 0.0f);
    m.alpha_cutoff = 0.4f;
    EXPECT_EQ(eval_coverage(scene, m, a), 1.0f);
    m.alpha_mode = AlphaMode::Blend;
    EXPECT_NEAR(eval_coverage(scene, m, a), alpha, 1e-6f);
}

}  // namespace
}  // namespace glint
