// Emissive triangles as area lights: world-space vertices plus the material's emission
// (constant factor x strength, optionally x an sRGB emissive texture evaluated at the
// sampled point), uniform area sampling and solid-angle pdfs for MIS.
#pragma once

#include <cstdint>

#include "glint/math.h"
#include "glint/scene.h"

namespace glint {

struct EmissiveTriangle {
    vec3 p0{0.0f}, p1{0.0f}, p2{0.0f};  // world space; front face counter-clockwise
    int32_t material = kInvalidIndex;   // Scene material (for emission and its texture)
    vec2 uv0{0.0f}, uv1{0.0f}, uv2{0.0f};  // the UV set the emissive texture reads
                                           // (material.emissive_texture.tex_coord)
};

// Derived per-triangle data, computed once by the light sampler.
struct EmissiveTriangleInfo {
    vec3 normal{0.0f, 0.0f, 1.0f};  // unit, front side (right-hand rule on p0 p1 p2)
    float area = 0.0f;
    bool two_sided = false;         // material.doubleSided: emits from both faces
    vec3 average_emission{0.0f};    // for the power estimate only
};

EmissiveTriangleInfo compute_emissive_info(const Scene& scene, const EmissiveTriangle& t);

// Radiance leaving the triangle at barycentrics (b0, b1) (b2 = 1 - b0 - b1) toward a
// point on side `front` (true: the normal's side). Zero on the back of a single-sided
// material, matching compute_shading_point().
vec3 eval_triangle_emission(const Scene& scene, const EmissiveTriangle& t,
                            const EmissiveTriangleInfo& info, const vec2& bary, bool front);

// Whether a material emits at all (a non-zero emissive factor x strength).
bool material_is_emissive(const Material& material);

}  // namespace glint
