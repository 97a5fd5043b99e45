// Rendering a posed scene: the facade that runs flatten -> Embree build -> lights ->
// path tracing per tile -> film. One call renders one frame; the result is the film as
// a FloatImage (beauty + AOV layers) plus statistics. No file I/O happens here: the
// caller reads environment maps and writes images (image_io.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/image.h"
#include "glint/math.h"
#include "glint/pose.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

enum class CameraMode {
    Auto,    // framed on the posed geometry from azimuth/elevation (default)
    Gltf,    // a camera of the asset, by index into Scene::cameras
    LookAt,  // explicit position / target / up / yfov
    Orbit,   // explicit orbit framing (turntables, diff): target + distance + angles
};

struct CameraSpec {
    CameraMode mode = CameraMode::Auto;
    int32_t gltf_index = kInvalidIndex;
    vec3 position{0.0f, 0.0f, 5.0f};
    vec3 target{0.0f};
    vec3 up{0.0f, 1.0f, 0.0f};
    float yfov_deg = 40.0f;
    // Auto / Orbit: azimuth from +Z toward +X about +Y, elevation above the XZ plane.
    // The defaults give a three-quarter view of a model facing +Z (the glTF front).
    float azimuth_deg = 35.0f;
    float elevation_deg = 20.0f;
    float fill = 0.9f;  // Auto: fraction of the shorter image side the geometry fills
    // Orbit: the shared framing computed by the caller for all views.
    vec3 orbit_target{0.0f};
    float orbit_distance = 1.0f;
    float orbit_znear = 0.01f;
    float orbit_zfar = 1.0f;
};

enum class EnvironmentMode {
    Studio,   // glint's built-in soft studio lighting (default)
    Uniform,  // `color` from every direction
    Map,      // equirectangular `map` image (linear)
    None,     // black: only the asset's lights and emitters
};

// Environment lighting. Mapping of an equirectangular map: direction (x, y, z) in glTF
// world space maps to u = 0.5 + atan2(x, -z) / (2 pi), v = acos(y) / pi, v = 0 the top
// row, so the centre column lies toward -Z. The map is rotated by rotation_deg about +Y.
struct EnvironmentSpec {
    EnvironmentMode mode = EnvironmentMode::Studio;
    vec3 color{1.0f};
    const FloatImage* map = nullptr;  // borrowed for the call; Map mode only
    std::string description = "studio";  // for metadata ("studio", file name, colour)
    float rotation_deg = 0.0f;
    float intensity = 1.0f;
};

struct RenderSettings {
    int32_t width = 512;
    int32_t height = 512;
    uint32_t spp = 64;               // samples per pixel (the maximum when adaptive)
    uint32_t seed = 0;
    int32_t max_bounces = 8;         // surface scattering events; alpha pass-through is free
    int32_t threads = 0;             // 0: all cores
    CameraSpec camera;
    EnvironmentSpec environment;
    bool record_background = false;  // also return the environment seen by camera rays
    // Adaptive sampling: stop a pixel once the relative standard error of its
    // luminance falls below this (0: off). Checked after power-of-two sample counts.
    float noise_threshold = 0.0f;
    // Wall-clock budget for the sampling loop in seconds (0: none). Deterministic:
    // the budget picks the number of sample passes from a timed first pass, and the
    // image depends only on that count, which the statistics report.
    float time_budget_s = 0.0f;
    // Next-event estimation with MIS (default). Off: BSDF sampling only, which is
    // unbiased too but noisier; kept for tests that check the two agree.
    bool next_event_estimation = true;
    // Skip tracing the camera rays of pixels outside every triangle's projection
    // (render/camera_coverage.h): they are known to miss, so images are the same bit for
    // bit either way. Off only to test exactly that.
    bool camera_ray_culling = true;
};

struct RenderStats {
    double flatten_s = 0.0;
    double build_bvh_s = 0.0;
    double coverage_s = 0.0;         // the camera-ray coverage mask
    double light_setup_s = 0.0;
    double render_s = 0.0;
    double render_cpu_s = 0.0;       // CPU time of all threads during render_s
    double first_tile_s = 0.0;       // from render_frame() entry to the first finished tile
    uint64_t triangles = 0;          // drawn, instances counted
    uint64_t geometry_bytes = 0;     // vertex + index data of the flattened scene
    uint64_t camera_samples = 0;
    uint64_t path_segments = 0;      // closest-hit rays traced (camera + indirect)
    // Camera rays not traced: their pixel lies outside the projection of every triangle
    // (render/camera_coverage.h), so they are known to miss.
    uint64_t culled_camera_rays = 0;
    uint64_t shadow_rays = 0;
    uint64_t dropped_samples = 0;    // non-finite samples discarded (NaN/Inf guard)
    uint32_t spp_used = 0;           // passes actually run (time budget / adaptive)
    std::string camera;              // description of the camera used
    std::string bvh_quality;
};

struct RenderResult {
    // Film layout (film.h): R,G,B,A (premultiplied, A = coverage), albedo.R/G/B,
    // normal.X/Y/Z (world, first hit), depth.Z (camera-space distance along the view
    // axis), then variance.Y and samples.N.
    FloatImage image;
    // With record_background: R,G,B radiance of the environment seen by camera rays.
    FloatImage background;
    RenderStats stats;
};

// Renders `pose` of `scene`. Errors: invalid settings (size, spp), a glTF camera index
// that does not exist, an environment map that cannot be used, or an Embree failure.
// Asset problems (degenerate triangles, ...) are warnings. Deterministic: the same
// inputs and seed give bit-identical images for any thread count.
Result<RenderResult> render_frame(const Scene& scene, const Pose& pose,
                                  const RenderSettings& settings, Diagnostics& diagnostics);

// World-space framing facts of a posed scene, for callers that frame several views
// consistently (turntables, diff): the posed bounds and the drawn vertices.
struct FramingInfo {
    Bounds3 bounds;
    std::vector<vec3> points;  // world-space vertices (possibly subsampled)
};
FramingInfo compute_framing_info(const Scene& scene, const Pose& pose,
                                 Diagnostics& diagnostics);

// One orbit framing shared by several views (turntables, diff): ONE target (the centre
// of the union of all `frames` bounds) and ONE distance at which every frame's points,
// seen from every azimuth in `azimuths_deg` at `camera.elevation_deg`, fit the centred
// square of side camera.fill * min(width, height) pixels through camera.yfov_deg.
// Copy the result into a CameraSpec with mode Orbit (orbit_* fields) and set its
// azimuth per view. Empty `frames` frame a 1-unit cube at the origin.
struct OrbitFramingInfo {
    vec3 target{0.0f};
    float distance = 1.0f;  // world units from target to the camera
    float znear = 0.01f;
    float zfar = 1.0f;
};
OrbitFramingInfo compute_orbit(const std::vector<FramingInfo>& frames,
                               const std::vector<float>& azimuths_deg,
                               const CameraSpec& camera, int32_t width, int32_t height);

}  // namespace glint
