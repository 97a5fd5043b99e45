// Camera models and framing: ray generation for pinhole perspective and orthographic
// cameras, glTF cameras (glTF 2.0, 3.10), look-at cameras, and the closed-form
// auto-framing distance used by `--camera auto` and turntables.
#include "camera/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace glint {

namespace {

constexpr float kDegToRad = kPi / 180.0f;

// A right-handed orthonormal camera frame (columns: right, up, back = -forward,
// position).
mat4 make_frame(const vec3& right, const vec3& up, const vec3& back,
                const vec3& position) {
    mat4 m(1.0f);
    m[0] = vec4(right, 0.0f);
    m[1] = vec4(up, 0.0f);
    m[2] = vec4(back, 0.0f);
    m[3] = vec4(position, 1.0f);
    return m;
}

// Orthonormal frame from a view direction and an up hint; false when degenerate.
bool frame_from_forward(const vec3& forward, const vec3& up_hint, vec3& right, vec3& up) {
    const vec3 r = glm::cross(forward, up_hint);
    const float length = glm::length(r);
    // Below ~1e-6 the hint is parallel to the view within float precision of unit
    // vectors (sin of the angle ~ 1e-6 rad), and the cross product is rounding noise.
    if (!is_finite(length) || length < 1e-6f) return false;
    right = r / length;
    up = glm::cross(right, forward);
    return true;
}

float safe_aspect(int32_t width, int32_t height) {
    return static_cast<float>(std::max(width, 1)) /
           static_cast<float>(std::max(height, 1));
}

// The image aspect differs from the asset's when the ratio is off by more than 1%, the
// smallest mismatch a viewer notices as a changed framing.
bool aspect_differs(float asset_aspect, float image_aspect) {
    return std::fabs(asset_aspect / image_aspect - 1.0f) > 0.01f;
}

std::string format_float(float v) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.4g", static_cast<double>(v));
    return buffer;
}

// Orbit basis for an azimuth (from +Z toward +X about +Y) and elevation: `back` points
// from the target toward the camera. right = (cos az, 0, -sin az) is horizontal and
// perpendicular to `back` for every elevation, so the frame never degenerates, even
// looking straight down.
void orbit_basis(float azimuth_deg, float elevation_deg, vec3& right, vec3& up,
                 vec3& back) {
    const float az = azimuth_deg * kDegToRad;
    const float el = std::clamp(elevation_deg, -90.0f, 90.0f) * kDegToRad;
    back = vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    right = vec3(std::cos(az), 0.0f, -std::sin(az));
    up = glm::cross(back, right);
}

// Replaces empty or zero-size bounds by a 1-unit cube around their point. "Zero size":
// a diagonal below 1e-6 of the position's magnitude (about 8 float ulps), which cannot
// be framed without the camera sitting inside rounding noise.
Bounds3 effective_bounds(const Bounds3& bounds) {
    const bool usable = !bounds.empty() && is_finite(bounds.min) && is_finite(bounds.max);
    const vec3 centre = usable ? bounds.center() : vec3(0.0f);
    const float magnitude =
        std::max({1.0f, std::fabs(centre.x), std::fabs(centre.y), std::fabs(centre.z)});
    if (usable && bounds.diagonal() > 1e-6f * magnitude) return bounds;
    Bounds3 cube;
    cube.extend(centre - vec3(0.5f));
    cube.extend(centre + vec3(0.5f));
    return cube;
}

vec3 corner(const Bounds3& b, int i) {
    return vec3((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                (i & 4) ? b.max.z : b.min.z);
}

struct FrameRequirement {
    float distance = 0.0f;  // smallest distance meeting the fill constraint
    float z_max = -std::numeric_limits<float>::infinity();  // nearest point toward camera
};

// Closed form: a point at (x, y, z) in the orbit basis (z toward the camera) seen from
// distance D has depth D - z and projects within the fill square iff
// max(|x|, |y|) <= a (D - z), where a = fill * min(W, H) / H * tan(yfov / 2) is the same
// bound in both image directions (the horizontal tangent is scaled by W / H). Hence
// D >= z + max(|x|, |y|) / a for every point.
void require(const vec3& p, const vec3& target, const vec3& right, const vec3& up,
             const vec3& back, float a, FrameRequirement& req) {
    const vec3 rel = p - target;
    const float x = glm::dot(rel, right);
    const float y = glm::dot(rel, up);
    const float z = glm::dot(rel, back);
    req.distance = std::max(req.distance, z + std::max(std::fabs(x), std::fabs(y)) / a);
    req.z_max = std::max(req.z_max, z);
}

// Options with non-finite values replaced by the defaults and the rest clamped to the
// documented ranges, so no option value can produce a NaN camera.
AutoFrameOptions sanitized(const AutoFrameOptions& options) {
    const AutoFrameOptions defaults;
    AutoFrameOptions o = options;
    if (!is_finite(o.azimuth_deg)) o.azimuth_deg = defaults.azimuth_deg;
    if (!is_finite(o.elevation_deg)) o.elevation_deg = defaults.elevation_deg;
    if (!is_finite(o.fill)) o.fill = defaults.fill;
    if (!is_finite(o.yfov_deg)) o.yfov_deg = defaults.yfov_deg;
    o.elevation_deg = std::clamp(o.elevation_deg, -90.0f, 90.0f);
    o.fill = std::clamp(o.fill, 0.01f, 1.0f);
    o.yfov_deg = std::clamp(o.yfov_deg, 1e-3f, 179.0f);
    return o;
}

float fill_tangent(const AutoFrameOptions& options, int32_t width, int32_t height) {
    const float fill = options.fill;
    const float yfov = options.yfov_deg * kDegToRad;
    const float shorter = static_cast<float>(std::max(1, std::min(width, height)));
    return fill * shorter / static_cast<float>(std::max(height, 1)) *
           std::tan(0.5f * yfov);
}

// Distance and clip planes for one target seen from one azimuth.
void accumulate_view(const FramingTarget& framed, const vec3& target, float azimuth_deg,
                     const AutoFrameOptions& options, float a, OrbitFraming& out,
                     float& depth_min, float& depth_max_z) {
    vec3 right, up, back;
    orbit_basis(azimuth_deg, options.elevation_deg, right, up, back);
    const Bounds3 bounds = effective_bounds(framed.bounds);
    const bool degenerate =
        bounds.min != framed.bounds.min || bounds.max != framed.bounds.max;
    FrameRequirement req;
    size_t used = 0;
    if (!degenerate && framed.points) {
        for (size_t i = 0; i < framed.point_count; ++i) {
            if (!is_finite(framed.points[i])) continue;
            require(framed.points[i], target, right, up, back, a, req);
            ++used;
        }
    }
    if (used == 0) {
        for (int i = 0; i < 8; ++i)
            require(corner(bounds, i), target, right, up, back, a, req);
    }
    // Keep the nearest point at least a tenth of the object's size in front of the
    // camera; binds only when the geometry projects to almost nothing (a segment seen
    // end-on), where the fill rule alone would put the camera on the geometry.
    const float radius = 0.5f * bounds.diagonal();
    float distance = std::max(req.distance, req.z_max + 0.1f * radius);
    out.distance = std::max(out.distance, distance);

    // Clip planes: the depth range of the bounds' corners (the geometry lies inside).
    for (int i = 0; i < 8; ++i) {
        const float z = glm::dot(corner(bounds, i) - target, back);
        depth_max_z = std::max(depth_max_z, z);  // nearest to the camera
        depth_min = std::min(depth_min, z);      // farthest from the camera
    }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Rays

Ray generate_ray(const RenderCamera& camera, float x, float y) {
    const float ndc_x = 2.0f * x / static_cast<float>(std::max(camera.width, 1)) - 1.0f;
    const float ndc_y = 1.0f - 2.0f * y / static_cast<float>(std::max(camera.height, 1));
    const mat3 rotation(camera.world_from_camera);
    Ray ray;
    if (camera.projection == Projection::Perspective) {
        const vec3 d(ndc_x * camera.tan_half_fov_x, ndc_y * camera.tan_half_fov_y, -1.0f);
        const float length = glm::length(d);
        ray.origin = camera.position();
        ray.direction = rotation * (d / length);
        // The planes are at depth znear / zfar; along the normalized direction that is
        // depth * length (d has unit depth).
        ray.t_min = camera.znear * length;
        ray.t_max = camera.zfar * length;
    } else {
        const vec3 offset(ndc_x * camera.half_width, ndc_y * camera.half_height, 0.0f);
        ray.origin = camera.position() + rotation * offset;
        ray.direction = camera.forward();
        ray.t_min = camera.znear;
        ray.t_max = camera.zfar;
    }
    return ray;
}

bool project_to_pixel(const RenderCamera& camera, const vec3& world, vec2& pixel,
                      float* depth_out) {
    const mat3 rotation(camera.world_from_camera);
    const vec3 p = glm::transpose(rotation) * (world - camera.position());
    if (depth_out) *depth_out = -p.z;
    float ndc_x = 0.0f;
    float ndc_y = 0.0f;
    if (camera.projection == Projection::Perspective) {
        const float depth = -p.z;
        if (!(depth > 0.0f)) return false;
        ndc_x = p.x / (depth * camera.tan_half_fov_x);
        ndc_y = p.y / (depth * camera.tan_half_fov_y);
    } else {
        ndc_x = p.x / camera.half_width;
        ndc_y = p.y / camera.half_height;
    }
    pixel = vec2(0.5f * (ndc_x + 1.0f) * static_cast<float>(camera.width),
                 0.5f * (1.0f - ndc_y) * static_cast<float>(camera.height));
    return true;
}

// ---------------------------------------------------------------------------------------
// glTF and look-at cameras

Result<RenderCamera> make_gltf_camera(const Camera& camera, int32_t index,
                                      const mat4& world_from_camera, int32_t width,
                                      int32_t height, Diagnostics& diagnostics) {
    const std::string where = "cameras[" + std::to_string(index) + "]";
    if (!is_finite(world_from_camera))
        return Error{where + ": non-finite node transform; camera unusable"};

    // glTF 2.0, 3.10.1: the camera looks down local -Z with +Y up. Scale is dropped by
    // rebuilding an orthonormal frame from the transformed -Z and +Y.
    const vec3 forward_raw = -vec3(world_from_camera[2]);
    const float forward_length = glm::length(forward_raw);
    vec3 right, up;
    if (!(forward_length > 0.0f) ||
        !frame_from_forward(forward_raw / forward_length, vec3(world_from_camera[1]),
                            right, up)) {
        return Error{where + ": degenerate node transform (zero scale); camera unusable"};
    }
    RenderCamera out;
    out.width = std::max(width, 1);
    out.height = std::max(height, 1);
    out.world_from_camera =
        make_frame(right, up, -forward_raw / forward_length, vec3(world_from_camera[3]));
    const float image_aspect = safe_aspect(out.width, out.height);

    if (camera.type == CameraType::Perspective) {
        out.projection = Projection::Perspective;
        // glTF 2.0, 3.10.2: yfov in radians, SHOULD be below pi.
        if (!is_finite(camera.yfov_rad) || camera.yfov_rad <= 0.0f ||
            camera.yfov_rad >= kPi)
            return Error{where + ": perspective.yfov " + format_float(camera.yfov_rad) +
                         " is outside (0, pi); camera unusable"};
        out.tan_half_fov_y = std::tan(0.5f * camera.yfov_rad);
        out.tan_half_fov_x = out.tan_half_fov_y * image_aspect;
        // aspectRatio absent: the viewport's aspect MUST be used (glTF 2.0, 3.10.2).
        if (camera.aspect_ratio > 0.0f &&
            aspect_differs(camera.aspect_ratio, image_aspect)) {
            diagnostics.warn(where + ": perspective.aspectRatio " +
                             format_float(camera.aspect_ratio) +
                             " differs from the image's " + format_float(image_aspect) +
                             "; yfov kept, horizontal field of view follows the image");
        }
        out.znear = camera.znear;
        if (!(camera.znear > 0.0f) || !is_finite(camera.znear)) {
            diagnostics.warn(where + ": perspective.znear " + format_float(camera.znear) +
                             " is not positive; 0.001 used");
            out.znear = 1e-3f;
        }
    } else {
        out.projection = Projection::Orthographic;
        const float ymag = std::fabs(camera.ymag);
        const float xmag = std::fabs(camera.xmag);
        // glTF 2.0, 3.10.2: xmag and ymag MUST NOT be zero.
        if (!is_finite(ymag) || ymag == 0.0f)
            return Error{where + ": orthographic.ymag " + format_float(camera.ymag) +
                         " is zero or non-finite; camera unusable"};
        out.half_height = ymag;
        out.half_width = ymag * image_aspect;
        if (is_finite(xmag) && xmag > 0.0f && aspect_differs(xmag / ymag, image_aspect)) {
            diagnostics.warn(
                where + ": orthographic xmag/ymag " + format_float(xmag / ymag) +
                " differs from the image aspect " + format_float(image_aspect) +
                "; ymag kept, width follows the image");
        }
        out.znear = camera.znear;
        if (!(camera.znear >= 0.0f) || !is_finite(camera.znear)) {
            diagnostics.warn(where + ": orthographic.znear " +
                             format_float(camera.znear) + " is negative; 0 used");
            out.znear = 0.0f;
        }
    }
    // zfar absent (0): infinite (glTF 2.0, 3.10.3: infinite projection matrix).
    out.zfar = std::numeric_limits<float>::infinity();
    if (camera.zfar != 0.0f) {
        if (is_finite(camera.zfar) && camera.zfar > out.znear) {
            out.zfar = camera.zfar;
        } else {
            diagnostics.warn(where + ": zfar " + format_float(camera.zfar) +
                             " is not beyond znear; infinite far plane used");
        }
    }
    return out;
}

RenderCamera make_look_at_camera(const vec3& position, const vec3& target, const vec3& up,
                                 float yfov_deg, int32_t width, int32_t height,
                                 float znear, float zfar) {
    vec3 forward = target - position;
    const float length = glm::length(forward);
    forward = (is_finite(length) && length > 0.0f) ? forward / length : vec3(0, 0, -1);
    vec3 right, true_up;
    if (!frame_from_forward(forward, up, right, true_up) &&
        !frame_from_forward(forward, vec3(0, 1, 0), right, true_up)) {
        // Looking straight down (up) the Y axis: image up is -Z (+Z), a plan view.
        frame_from_forward(forward, vec3(0.0f, 0.0f, forward.y < 0.0f ? -1.0f : 1.0f),
                           right, true_up);
    }
    RenderCamera out;
    out.projection = Projection::Perspective;
    out.width = std::max(width, 1);
    out.height = std::max(height, 1);
    out.world_from_camera = make_frame(right, true_up, -forward, position);
    const float yfov = std::clamp(is_finite(yfov_deg) ? yfov_deg : 40.0f, 1e-3f, 179.0f);
    out.tan_half_fov_y = std::tan(0.5f * yfov * kDegToRad);
    out.tan_half_fov_x = out.tan_half_fov_y * safe_aspect(out.width, out.height);
    out.znear = (is_finite(znear) && znear > 0.0f) ? znear : 0.01f;
    out.zfar = zfar > out.znear ? zfar : std::numeric_limits<float>::infinity();
    return out;
}

// ---------------------------------------------------------------------------------------
// Auto-framing and orbits

OrbitFraming compute_orbit_framing(const std::vector<FramingTarget>& frames,
                                   const std::vector<float>& azimuths_deg,
                                   const AutoFrameOptions& raw_options, int32_t width,
                                   int32_t height) {
    const AutoFrameOptions options = sanitized(raw_options);
    Bounds3 all;
    for (const FramingTarget& f : frames) all.extend(effective_bounds(f.bounds));
    OrbitFraming out;
    out.target = effective_bounds(all).center();
    out.distance = 0.0f;
    const float a = fill_tangent(options, width, height);
    float depth_min_z = std::numeric_limits<float>::infinity();
    float depth_max_z = -std::numeric_limits<float>::infinity();
    const std::vector<float> default_azimuth{options.azimuth_deg};
    const std::vector<float>& azimuths =
        azimuths_deg.empty() ? default_azimuth : azimuths_deg;
    const std::vector<FramingTarget> empty_scene(1);
    for (const FramingTarget& f : frames.empty() ? empty_scene : frames) {
        for (float azimuth : azimuths) {
            if (!is_finite(azimuth)) continue;
            accumulate_view(f, out.target, azimuth, options, a, out, depth_min_z,
                            depth_max_z);
        }
    }
    if (!(out.distance > 0.0f) || !is_finite(out.distance)) out.distance = 1.0f;
    // Depth of a corner = distance - z. Near: half the closest corner's depth, so
    // rounding never clips geometry; when the camera is inside the bounds (points frame
    // tighter than corners), 1e-4 of the distance, far below any visible feature.
    // Far: 1.5x the farthest corner's depth, margin for the same reason.
    const float nearest = out.distance - depth_max_z;
    const float farthest = out.distance - depth_min_z;
    out.znear = std::max(0.5f * nearest, 1e-4f * out.distance);
    out.zfar = std::max(1.5f * farthest, 2.0f * out.znear);
    return out;
}

RenderCamera make_orbit_camera(const OrbitFraming& framing, float azimuth_deg,
                               const AutoFrameOptions& raw_options, int32_t width,
                               int32_t height) {
    const AutoFrameOptions options = sanitized(raw_options);
    vec3 right, up, back;
    orbit_basis(is_finite(azimuth_deg) ? azimuth_deg : options.azimuth_deg,
                options.elevation_deg, right, up, back);
    RenderCamera out;
    out.projection = Projection::Perspective;
    out.width = std::max(width, 1);
    out.height = std::max(height, 1);
    out.world_from_camera =
        make_frame(right, up, back, framing.target + framing.distance * back);
    out.tan_half_fov_y = std::tan(0.5f * options.yfov_deg * kDegToRad);
    out.tan_half_fov_x = out.tan_half_fov_y * safe_aspect(out.width, out.height);
    out.znear = framing.znear;
    out.zfar = framing.zfar;
    return out;
}

RenderCamera make_auto_camera(const FramingTarget& framed,
                              const AutoFrameOptions& raw_options, int32_t width,
                              int32_t height) {
    const AutoFrameOptions options = sanitized(raw_options);
    const OrbitFraming framing =
        compute_orbit_framing({framed}, {options.azimuth_deg}, options, width, height);
    return make_orbit_camera(framing, options.azimuth_deg, options, width, height);
}

}  // namespace glint
