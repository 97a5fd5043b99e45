// Environment lighting: radiance arriving from infinitely far away, either uniform, an
// equirectangular HDR map or glint's built-in procedural studio map. Maps are importance
// sampled with a piecewise-constant 2D distribution over luminance x sin(theta).
#pragma once

#include <vector>

#include "core/aligned_allocator.h"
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
// The same, also giving sin(theta) = sin(pi v), which it computes anyway.
vec3 equirect_to_direction(const vec2& uv, float* sin_theta);

struct EnvironmentSample {
    vec3 wi{0.0f};        // world direction toward the environment (unit)
    vec3 radiance{0.0f};  // eval(wi)
    float pdf = 0.0f;     // solid angle density; 0 means no sample
};

// Where the radiance of one direction is stored (Environment::locate): found before a
// ray is traced, so that its record can be fetched while the ray is in flight, and read
// by eval() if the ray escapes. `valid` is false for non-finite directions and for
// environments without a map.
struct EnvironmentTexel {
    size_t index = 0;
    float sin_theta = 0.0f;
    bool valid = false;
};

// The first level of a map sample (Environment::choose_cell): the coarse cell, where
// in it the sample falls, and the cell's records, whose read has been started.
struct EnvironmentCell {
    const vec4* records = nullptr;  // null: no sample
    int cx = 0, cy = 0;
    float fx = 0.0f, fy = 0.0f;     // position inside the cell, [0, 1)
};

// Environment radiance in world space. Rotation: the map is turned by rotation_rad about
// +Y (right-handed: positive angles take -Z toward -X), so a feature the unrotated map
// shows toward direction d appears toward R_y(rotation) d. `intensity` scales the
// radiance (--env-intensity).
class Environment {
public:
    enum class Kind { Uniform, Map };

    // Uniform radiance from every direction (--env-color); sampled uniformly on the sphere
    // (LightSampler leaves it to BSDF sampling instead).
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
    // eval(dir, pdf) in two steps: locate(dir) does the arithmetic, prefetch() starts
    // reading the texel's record (a likely cache miss: a 1k map's records are 8 MB),
    // and eval(texel, pdf) returns what eval(dir, pdf) would.
    EnvironmentTexel locate(const vec3& dir) const;
    void prefetch(const EnvironmentTexel& texel) const;
    vec3 eval(const EnvironmentTexel& texel, float* pdf) const;
    // Direction with density proportional to luminance x (texel solid angle).
    EnvironmentSample sample(const vec2& u) const;
    // sample(u) in two steps, so that the integrator can do other work while a map's
    // cell is read from memory: choose_cell(u) picks the cell from the cache-resident
    // coarse level and prefetches the cell's records; sample_cell() then picks the
    // texel and gives sample(u). For a uniform environment choose_cell keeps u only.
    EnvironmentCell choose_cell(const vec2& u) const;
    // choose_cell(u) for a caller that discards every direction d with dot(d, above)
    // <= 0 (above: unit; the geometric normal of an opaque surface): a cell that lies
    // wholly there (judged from its bounding cone, with a margin far above the mapping's
    // rounding) gives no sample, and its records are not read. Every cell it does give
    // is choose_cell(u)'s, and a cell it drops would only have given such directions.
    EnvironmentCell choose_cell(const vec2& u, const vec3& above) const;
    EnvironmentSample sample_cell(const EnvironmentCell& cell) const;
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
    // One record per texel: RGB radiance and, in w, the sampling weight luminance x
    // sin(theta). eval() and pdf() of a direction (which the integrator asks together on
    // every escaped ray) cost one cache line, not two.
    // Importance sampling in two levels, exact at texel resolution: `coarse_` picks a
    // cell of block_ x block_ texels (its tables stay cache-resident: 256 x 128 cells
    // for a 1k map instead of 1024 x 512; maps above 1k get w / 4 x h / 4 cells, since
    // cells stay at most 4 x 4), then the cell's own weights pick the texel.
    // The records are stored cell by cell (texel_index()), so that the second level
    // reads one contiguous run of block_^2 records (256 bytes for 4 x 4) and nothing
    // else: a separate per-cell CDF table would be a second cache miss per sample.
    // The density is the full-resolution piecewise-constant one either way:
    // pdf(uv) = texels_[texel].w / fine_mean_.
    // 64-byte aligned: a cell of 2 x 2 or 4 x 4 records is exactly one or four lines.
    std::vector<vec4, AlignedAllocator<vec4, 64>> texels_;
    size_t texel_index(int x, int y) const;
    // Cells are at most kMaxBlock x kMaxBlock texels: sample_cell() reads all of a
    // cell's records, 256 bytes at this size.
    static constexpr int kMaxBlock = 4;
    Distribution2D coarse_;
    // The coarse cells' bounding cones in world space, for choose_cell(u, above): the
    // centre of cell (x, y) is (row.sin_theta * column.x, row.cos_theta,
    // row.sin_theta * column.y); `below` is the sine of the row's cone angle plus the
    // margin (2: never dropped).
    struct CellRow {
        float sin_theta = 0.0f, cos_theta = 0.0f, below = 2.0f;
    };
    std::vector<CellRow> cell_rows_;
    std::vector<vec2> cell_columns_;  // world (x, z) of each column centre's azimuth
    float fine_mean_ = 0.0f;
    int block_ = 1;
    int block_shift_ = 0;  // log2(block_)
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
