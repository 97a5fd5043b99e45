// Cameras for the renderer: pinhole perspective and orthographic projections that turn a
// pixel position into a world-space Ray; glTF cameras (glTF 2.0, 3.10), explicit look-at
// cameras, auto-framing on the posed world bounds, and a turntable orbit helper that
// keeps one distance for every azimuth and animation time.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/ray.h"
#include "glint/math.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

enum class Projection { Perspective, Orthographic };

// A ready-to-trace camera. The frame is orthonormal: the camera looks down its local -Z,
// +Y is up in the image, +X right (glTF 2.0, 3.10.1). Pixel coordinates: x in [0, width)
// to the right, y in [0, height) downward (row 0 at the top); pixel (i, j) covers
// [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5).
struct RenderCamera {
    Projection projection = Projection::Perspective;
    mat4 world_from_camera{1.0f};  // rotation + translation only (no scale)
    // Perspective: tangents of the half field of view; tan_half_fov_x is derived from
    // the image aspect (tan_half_fov_y * width / height).
    float tan_half_fov_y = 0.36397023f;  // tan(20 deg): a 40 deg vertical fov
    float tan_half_fov_x = 0.36397023f;
    // Orthographic: half extents of the view in world units (height from ymag).
    float half_width = 1.0f;
    float half_height = 1.0f;
    // Clip distances along the view axis (world units); znear > 0 for perspective,
    // zfar may be infinite.
    float znear = 0.01f;
    float zfar = std::numeric_limits<float>::infinity();
    int32_t width = 512;
    int32_t height = 512;

    vec3 position() const { return vec3(world_from_camera[3]); }
    vec3 forward() const { return -vec3(world_from_camera[2]); }  // view direction
    vec3 up() const { return vec3(world_from_camera[1]); }
    vec3 right() const { return vec3(world_from_camera[0]); }
};

// The world-space ray through pixel position (x, y) (pixel + jitter, see RenderCamera).
// The direction is normalized; t_min / t_max are the near / far planes measured along
// it, so nothing in front of znear or beyond zfar is hit. Ray::seed is left 0.
Ray generate_ray(const RenderCamera& camera, float x, float y);

// Projects a world point to pixel coordinates (same convention as generate_ray). False
// when the point is not in front of the camera (perspective depth <= 0); `pixel` is then
// left as it was. `depth` (optional) receives the distance along the view axis, also
// then.
bool project_to_pixel(const RenderCamera& camera, const vec3& world, vec2& pixel,
                      float* depth = nullptr);

// glTF camera placed by the pose (`world_from_camera` = PlacedCamera::world_from_camera;
// node scale is removed, only rotation and translation are kept).
// Perspective (glTF 2.0, 3.10.2): yfov is kept; when aspectRatio differs from the image
// (width / height) the horizontal extent follows the image, i.e. the view widens or
// narrows horizontally instead of stretching or letterboxing; a warning says so when the
// difference exceeds 1%. aspectRatio 0 (absent) means "use the image's", as the spec
// requires. zfar 0 (absent) is an infinite far plane.
// Orthographic: ymag is kept and the half width becomes ymag * width / height, for the
// same reason (warning when xmag / ymag differs from the image aspect by over 1%).
// Errors: yfov outside (0, pi), ymag 0, znear < 0 or zfar <= znear when given, or a
// non-finite value; the message names `cameras[index]`.
Result<RenderCamera> make_gltf_camera(const Camera& camera, int32_t index,
                                      const mat4& world_from_camera, int32_t width,
                                      int32_t height, Diagnostics& diagnostics);

// Explicit camera at `position` looking at `target`, vertical field of view in degrees.
// A zero view direction looks down -Z; an `up` parallel to the view is replaced by +Y
// (or +Z when the view is vertical). fov is clamped to [1e-3, 179] degrees.
RenderCamera make_look_at_camera(const vec3& position, const vec3& target, const vec3& up,
                                 float yfov_deg, int32_t width, int32_t height,
                                 float znear = 0.01f,
                                 float zfar = std::numeric_limits<float>::infinity());

// Auto-framing. Defaults give a three-quarter view of a model that faces +Z (the glTF
// front): 35 degrees around +Y from +Z toward +X, 20 degrees above the horizon, the
// geometry filling 90% of the shorter image side, through a 40 degree vertical fov
// (a mild telephoto that flatters products without visible perspective distortion).
struct AutoFrameOptions {
    float azimuth_deg = 35.0f;    // from +Z toward +X, about +Y
    float elevation_deg = 20.0f;  // above the XZ plane; clamped to [-90, 90]
    float fill = 0.9f;            // fraction of the shorter side; clamped to [0.01, 1]
    float yfov_deg = 40.0f;
};

// What to frame at one time: the posed world bounds and, optionally, the points (posed
// vertices or their convex hull) inside them, which frame tighter than the 8 corners.
// Non-finite points are ignored. Empty or zero-size bounds stand for a 1-unit cube (1 m
// in glTF units) around their point (the origin when empty), so the camera stays sane.
struct FramingTarget {
    Bounds3 bounds;
    const vec3* points = nullptr;  // not owned; nullptr: use the bounds' corners
    size_t point_count = 0;
};

// One framing shared by several views: look at `target` from `distance`.
struct OrbitFraming {
    vec3 target{0.0f};
    float distance = 1.0f;
    float znear = 0.01f;
    float zfar = 1.0f;
};

// Looks at the bounds centre from (azimuth, elevation); the distance is the smallest at
// which every framed point projects within the centred square of side
// fill * min(width, height) pixels, so the extreme point touches that square.
// Near and far planes enclose the bounds with margin.
RenderCamera make_auto_camera(const FramingTarget& framed,
                              const AutoFrameOptions& options, int32_t width,
                              int32_t height);

// Turntables: ONE target (the centre of the union of all bounds) and ONE distance that
// satisfies the fill constraint for every azimuth in `azimuths_deg` and every target in
// `frames` (e.g. the posed bounds at each animation time). Elevation, fill and fov come
// from `options` (its azimuth is ignored).
OrbitFraming compute_orbit_framing(const std::vector<FramingTarget>& frames,
                                   const std::vector<float>& azimuths_deg,
                                   const AutoFrameOptions& options, int32_t width,
                                   int32_t height);

// The camera of one turntable view.
RenderCamera make_orbit_camera(const OrbitFraming& framing, float azimuth_deg,
                               const AutoFrameOptions& options, int32_t width,
                               int32_t height);

}  // namespace glint
