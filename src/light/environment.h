// Environment lighting: radiance arriving from infinitely far away, either uniform, an
// equirectangular HDR map or glint's built-in procedural studio map. Maps are importance
// sampled with a piecewise-constant 2D distribution over luminance x sin(theta).
#pragma once

#include <vector>

#include "core/sampling.h"
#include "glint/image.h"
#include "glint/math.h"
#include "glint/status.h"

namespace glint {

// The fixed equirectangular mapping (glint's documented convention, +Y up, glTF world):
//   u = 0.5 + atan2(x, -z) / (2 pi),   v = acos(y) / pi,   v = 0 is the image's top row.
// So the image's centre column looks toward -Z, u = 0.75 toward +X, the top row is +Y.
vec2 direction_to_equirect(const vec3& dir);
vec3 equirect_to_direction(const vec2& uv);

struct EnvironmentSample {
    vec3 wi{0.0f};        // world direction toward the environment (unit)
    vec3 radiance{0.0f};  // eval(wi)
    float pdf = 0.0f;     // solid angle density; 0 means no sample
};

// Environment radiance in world space. Rotation: the map is turned by rotation_rad about
// +Y (right-handed: positive angles take -Z toward -X), so a feature the unrotated map
// shows toward direction d appears toward R_y(rotation) d. `intensity` scales the
// radiance (--env-intensity).
class Environment {
public:
    enum class Kind { Uniform, Map };

    // Uniform radiance from every direction (--env-color); sampled uniformly on the sphere.
    static Environment make_uniform(const vec3& radiance);
    // An equirectangular map (channels R,G,B by name, else the first three; one channel
    // is grey). Negative and non-finite texels are read as 0 and counted in a warning.
    static Result<Environment> make_from_image(const FloatImage& image, float rotation_rad,
                                               float intensity, Diagnostics& diagnostics);
    // Pixel data given directly (width * height RGB triples, row 0 at the top).
    static Environment make_from_rgb(int width, int height, std::vector<float> rgb,
                                     float rotation_rad, float intensity);
    // glint's default lighting, see make_studio_image().
    static Environment make_studio(float rotation_rad = 0.0f, float intensity = 1.0f);

    Kind kind() const { return kind_; }
    int width() const { return width_; }
    int height() const { return height_; }

    // Radiance arriving from world direction `dir` (unit). Texel lookup is nearest, so
    // that the radiance is exactly the piecewise-constant function the sampler follows.
    vec3 eval(const vec3& dir) const;
    // eval(dir), and pdf(dir) in *pdf, for the price of one lookup (escaped rays need both).
    vec3 eval(const vec3& dir, float* pdf) const;
    // Direction with density proportional to luminance x (texel solid angle).
    EnvironmentSample sample(const vec2& u) const;
    // Solid-angle density of sample() producing `dir`.
    float pdf(const vec3& dir) const;

    // Integral of the luminance over the sphere (W / m^2 per unit luminance): the power
    // measure for light selection, and a test hook.
    float luminance_integral() const { return luminance_integral_; }
    bool is_black() const { return !(luminance_integral_ > 0.0f); }

private:
    void build_distribution();
    vec3 to_local(const vec3& d) const;
    vec3 to_world(const vec3& d) const;

    Kind kind_ = Kind::Uniform;
    vec3 uniform_{0.0f};
    int width_ = 0;
    int height_ = 0;
    std::vector<float> rgb_;  // width * height * 3, intensity applied; freed once built
    // width * height texels: RGB radiance and, in w, the sampling weight luminance x
    // sin(theta). One record per texel, so eval() and pdf() of a direction (which the
    // integrator asks together on every escaped ray) cost one cache line, not two.
    std::vector<vec4> texels_;
    // Importance sampling in two levels, exact at texel resolution: `coarse_` picks a
    // block of block_ x block_ texels (its tables stay cache-resident: 256 x 128 cells
    // for a 1k map instead of 1024 x 512), then the block's own CDF picks the texel.
    // The density is the full-resolution piecewise-constant one either way:
    // pdf(uv) = texels_[texel].w / fine_mean_.
    Distribution2D coarse_;
    std::vector<float> cell_cdf_;  // per cell, block_^2 inclusive cumulative fractions
    float fine_mean_ = 0.0f;
    int block_ = 1;
    float cos_rot_ = 1.0f;
    float sin_rot_ = 0.0f;
    float luminance_integral_ = 0.0f;
};

// The built-in studio map as RGB triples (width x height, row 0 at the top): a soft
// light-grey dome fading to a darker floor, a large soft key light upper-left-front
// (as seen from a camera on +Z looking at the origin), a dimmer broad fill from the
// right and a narrower rim light from behind-above. Normalised so that a white
// Lambertian surface facing the key receives an irradiance-equivalent radiance of about 1.
std::vector<float> make_studio_image(int width, int height);

}  // namespace glint
