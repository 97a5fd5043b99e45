// Unit tests of src/camera: ray generation against closed-form angles, glTF camera
// aspect and clip handling, auto-framing (every framed point inside the fill square, the
// extreme one on it), turntable distances, and degenerate bounds that must stay finite.
#include "camera/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "glm/gtc/matrix_transform.hpp"

namespace glint {
namespace {

// Angles and directions are computed in float from unit vectors: 1e-5 is a few ulps
// of the trigonometric results.
constexpr float kTol = 1e-5f;
constexpr float kDeg = kPi / 180.0f;

float angle_between(const vec3& a, const vec3& b) {
    return std::acos(
        std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f));
}

bool all_finite(const RenderCamera& c) {
    return is_finite(c.world_from_camera) && is_finite(c.tan_half_fov_x) &&
           is_finite(c.tan_half_fov_y) && is_finite(c.znear) && !std::isnan(c.zfar) &&
           c.znear > 0.0f && c.zfar > c.znear;
}

// Largest distance, in pixels, of any point's projection from the image centre along x
// or y (the half side of the smallest centred square holding the projection).
float max_half_extent(const RenderCamera& camera, const std::vector<vec3>& points) {
    float extent = 0.0f;
    for (const vec3& p : points) {
        vec2 pixel;
        EXPECT_TRUE(project_to_pixel(camera, p, pixel));
        extent = std::max(
            {extent, std::fabs(pixel.x - 0.5f * static_cast<float>(camera.width)),
             std::fabs(pixel.y - 0.5f * static_cast<float>(camera.height))});
    }
    return extent;
}

std::vector<vec3> corners(const Bounds3& b) {
    std::vector<vec3> out;
    for (int i = 0; i < 8; ++i)
        out.emplace_back((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                         (i & 4) ? b.max.z : b.min.z);
    return out;
}

Bounds3 make_bounds(vec3 lo, vec3 hi) {
    Bounds3 b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

// ---------------------------------------------------------------------------------------
// Look-at and ray generation

TEST(Camera, CentreRayPointsAtTargetAndFovEdgesMatch) {
    const vec3 position(1, 2, 3), target(4, -1, 0);
    const RenderCamera camera =
        make_look_at_camera(position, target, vec3(0, 1, 0), 60.0f, 640, 480);
    const Ray centre = generate_ray(camera, 320.0f, 240.0f);
    EXPECT_NEAR(glm::length(centre.direction), 1.0f, kTol);
    EXPECT_NEAR(angle_between(centre.direction, target - position), 0.0f, 1e-3f);
    EXPECT_EQ(centre.origin, position);

    // Top edge (row 0 is the top of the image): half the vertical fov above the centre,
    // toward the camera's up.
    const Ray top = generate_ray(camera, 320.0f, 0.0f);
    EXPECT_NEAR(angle_between(top.direction, centre.direction), 30.0f * kDeg, kTol);
    EXPECT_GT(glm::dot(top.direction, camera.up()), 0.0f);
    EXPECT_GT(camera.up().y, 0.0f);  // world up stays up
    // Left edge: atan(tan(30 deg) * 640 / 480), toward -right.
    const Ray left = generate_ray(camera, 0.0f, 240.0f);
    EXPECT_NEAR(angle_between(left.direction, centre.direction),
                std::atan(std::tan(30.0f * kDeg) * 640.0f / 480.0f), kTol);
    EXPECT_LT(glm::dot(left.direction, camera.right()), 0.0f);

    // Rays and projection invert each other.
    for (vec2 px : {vec2(10.5f, 20.5f), vec2(600.25f, 470.75f), vec2(320, 240)}) {
        const Ray ray = generate_ray(camera, px.x, px.y);
        vec2 back;
        ASSERT_TRUE(project_to_pixel(camera, ray_point(ray, 7.0f), back));
        EXPECT_NEAR(back.x, px.x, 1e-3f);
        EXPECT_NEAR(back.y, px.y, 1e-3f);
    }
}

TEST(Camera, NearAndFarPlanesAlongEachRay) {
    const RenderCamera camera = make_look_at_camera(
        vec3(0), vec3(0, 0, -1), vec3(0, 1, 0), 90.0f, 100, 100, 0.5f, 10.0f);
    // Corner ray of a 90 degree square view: d = (1, 1, -1) before normalization, so the
    // planes at depth 0.5 and 10 lie at t = depth * sqrt(3).
    const Ray corner = generate_ray(camera, 100.0f, 0.0f);
    EXPECT_NEAR(corner.t_min, 0.5f * std::sqrt(3.0f), kTol);
    EXPECT_NEAR(corner.t_max, 10.0f * std::sqrt(3.0f), 1e-4f);
    EXPECT_NEAR(ray_point(corner, corner.t_min).z, -0.5f, kTol);
}

TEST(Camera, LookAtDegenerateInputsStayFinite) {
    // Same position and target, up parallel to the view, vertical views, NaN fov.
    const RenderCamera same =
        make_look_at_camera(vec3(1), vec3(1), vec3(0, 1, 0), 40, 64, 64);
    EXPECT_TRUE(all_finite(same));
    const RenderCamera down =
        make_look_at_camera(vec3(0, 5, 0), vec3(0), vec3(0, 1, 0), 40, 64, 64);
    EXPECT_TRUE(all_finite(down));
    EXPECT_NEAR(glm::length(down.forward() - vec3(0, -1, 0)), 0.0f, kTol);
    const RenderCamera nan_fov =
        make_look_at_camera(vec3(0, 0, 5), vec3(0), vec3(0, 1, 0), NAN, 64, 64);
    EXPECT_TRUE(all_finite(nan_fov));
}

// ---------------------------------------------------------------------------------------
// glTF cameras

TEST(Camera, GltfPerspectiveKeepsYfovAndFollowsImageAspect) {
    Camera gltf;
    gltf.type = CameraType::Perspective;
    gltf.yfov_rad = 0.8f;
    gltf.aspect_ratio = 2.0f;  // asset authored for 2:1, rendered square
    gltf.znear = 0.1f;
    gltf.zfar = 0.0f;
    // Node: scale 3 (must be dropped), rotated 90 deg about +Y, at (5, 0, 0): the camera
    // looks along -X (local -Z rotated).
    const mat4 node = glm::translate(mat4(1.0f), vec3(5, 0, 0)) *
                      glm::rotate(mat4(1.0f), 0.5f * kPi, vec3(0, 1, 0)) *
                      glm::scale(mat4(1.0f), vec3(3.0f));
    Diagnostics diagnostics;
    Result<RenderCamera> camera = make_gltf_camera(gltf, 2, node, 512, 512, diagnostics);
    ASSERT_TRUE(camera.ok()) << camera.error().message;
    EXPECT_EQ(diagnostics.warnings.size(), 1u);  // the aspect mismatch
    EXPECT_NE(diagnostics.warnings[0].find("cameras[2]"), std::string::npos);
    EXPECT_NEAR(camera->tan_half_fov_y, std::tan(0.4f), kTol);
    EXPECT_NEAR(camera->tan_half_fov_x, std::tan(0.4f), kTol);  // square image
    EXPECT_TRUE(std::isinf(camera->zfar));                      // zfar absent: infinite
    const Ray centre = generate_ray(*camera, 256, 256);
    EXPECT_NEAR(glm::length(centre.direction - vec3(-1, 0, 0)), 0.0f, kTol);
    EXPECT_NEAR(glm::length(centre.origin - vec3(5, 0, 0)), 0.0f, kTol);
    EXPECT_NEAR(centre.t_min, 0.1f, kTol);  // znear unscaled by the node's scale
    EXPECT_NEAR(glm::length(camera->right()), 1.0f, kTol);

    // A wide image with the asset's own aspect: no warning, horizontal fov widens.
    Diagnostics quiet;
    Result<RenderCamera> wide = make_gltf_camera(gltf, 0, mat4(1.0f), 1024, 512, quiet);
    ASSERT_TRUE(wide.ok());
    EXPECT_TRUE(quiet.empty());
    EXPECT_NEAR(wide->tan_half_fov_x, 2.0f * std::tan(0.4f), kTol);
    // aspectRatio absent: the image's, silently.
    gltf.aspect_ratio = 0.0f;
    ASSERT_TRUE(make_gltf_camera(gltf, 0, mat4(1.0f), 300, 200, quiet).ok());
    EXPECT_TRUE(quiet.empty());

    // Unusable values are errors, not NaN cameras.
    gltf.yfov_rad = 0.0f;
    EXPECT_FALSE(make_gltf_camera(gltf, 0, mat4(1.0f), 64, 64, quiet).ok());
    gltf.yfov_rad = 0.8f;
    EXPECT_FALSE(
        make_gltf_camera(gltf, 0, glm::scale(mat4(1.0f), vec3(0.0f)), 64, 64, quiet)
            .ok());
}

TEST(Camera, GltfOrthographicRaysAreParallel) {
    Camera gltf;
    gltf.type = CameraType::Orthographic;
    gltf.xmag = 3.0f;  // 2:1 like the image below: no warning
    gltf.ymag = 1.5f;
    gltf.znear = 0.0f;
    gltf.zfar = 100.0f;
    Diagnostics diagnostics;
    Result<RenderCamera> camera = make_gltf_camera(
        gltf, 0, glm::translate(mat4(1.0f), vec3(0, 0, 10)), 200, 100, diagnostics);
    ASSERT_TRUE(camera.ok());
    EXPECT_TRUE(diagnostics.empty());
    const Ray a = generate_ray(*camera, 0, 0);
    const Ray b = generate_ray(*camera, 200, 100);
    const Ray c = generate_ray(*camera, 57.3f, 12.9f);
    EXPECT_EQ(a.direction, vec3(0, 0, -1));
    EXPECT_EQ(b.direction, a.direction);
    EXPECT_EQ(c.direction, a.direction);
    // Image corners sit at (-xmag, +ymag) and (+xmag, -ymag) on the camera plane.
    EXPECT_NEAR(glm::length(a.origin - vec3(-3, 1.5f, 10)), 0.0f, kTol);
    EXPECT_NEAR(glm::length(b.origin - vec3(3, -1.5f, 10)), 0.0f, kTol);
    EXPECT_EQ(a.t_min, 0.0f);
    EXPECT_EQ(a.t_max, 100.0f);

    // A square image: ymag kept, width follows the image, with a warning.
    Result<RenderCamera> square =
        make_gltf_camera(gltf, 0, mat4(1.0f), 100, 100, diagnostics);
    ASSERT_TRUE(square.ok());
    EXPECT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_EQ(square->half_height, 1.5f);
    EXPECT_EQ(square->half_width, 1.5f);
}

// ---------------------------------------------------------------------------------------
// Auto-framing

TEST(Camera, AutoFramingDistanceMatchesClosedForm) {
    // Unit cube at the origin seen head-on (azimuth 0, elevation 0) in a square image:
    // the binding corners are the near ones (z = 1, |x| = |y| = 1), so
    // D = 1 + 1 / (fill * tan(yfov / 2)).
    AutoFrameOptions options;
    options.azimuth_deg = 0.0f;
    options.elevation_deg = 0.0f;
    const Bounds3 cube = make_bounds(vec3(-1), vec3(1));
    const RenderCamera camera = make_auto_camera({cube}, options, 256, 256);
    const float expected = 1.0f + 1.0f / (0.9f * std::tan(20.0f * kDeg));
    EXPECT_NEAR(glm::length(camera.position()), expected, 1e-4f);
    EXPECT_NEAR(glm::length(camera.position() / expected - vec3(0, 0, 1)), 0.0f, kTol);
    EXPECT_NEAR(max_half_extent(camera, corners(cube)), 0.9f * 128.0f, 1e-2f);
}

TEST(Camera, AutoFramingFillsTheShorterSide) {
    const Bounds3 bounds = make_bounds(vec3(-1, 0, -0.5f), vec3(2, 3, 0.5f));
    const AutoFrameOptions options;  // 35 deg azimuth, 20 deg elevation, fill 0.9
    for (auto [w, h] : {std::pair{640, 480}, std::pair{300, 800}, std::pair{512, 512}}) {
        const float wf = static_cast<float>(w), hf = static_cast<float>(h);
        const RenderCamera camera = make_auto_camera({bounds}, options, w, h);
        ASSERT_TRUE(all_finite(camera));
        // Looks at the centre from the documented direction.
        const vec3 to_camera = glm::normalize(camera.position() - bounds.center());
        EXPECT_NEAR(to_camera.y, std::sin(20.0f * kDeg), kTol);
        EXPECT_NEAR(std::atan2(to_camera.x, to_camera.z), 35.0f * kDeg, kTol);
        const Ray centre = generate_ray(camera, 0.5f * wf, 0.5f * hf);
        EXPECT_NEAR(angle_between(centre.direction, bounds.center() - camera.position()),
                    0.0f, 1e-3f);
        // Every corner inside the image, the extreme one at fill * shorter side / 2.
        for (const vec3& p : corners(bounds)) {
            vec2 px;
            ASSERT_TRUE(project_to_pixel(camera, p, px));
            EXPECT_GE(px.x, 0.0f);
            EXPECT_LE(px.x, static_cast<float>(w));
            EXPECT_GE(px.y, 0.0f);
            EXPECT_LE(px.y, static_cast<float>(h));
            // Inside the clip range.
            const float depth = glm::dot(p - camera.position(), camera.forward());
            EXPECT_GT(depth, camera.znear);
            EXPECT_LT(depth, camera.zfar);
        }
        EXPECT_NEAR(max_half_extent(camera, corners(bounds)),
                    0.9f * 0.5f * std::min(wf, hf), 1e-2f);
    }
}

TEST(Camera, AutoFramingOnPointsIsTighter) {
    // An octahedron's 6 vertices inside the cube [-1, 1]^3: framing the points lets the
    // camera come closer, and the extreme point still touches the fill square.
    const Bounds3 cube = make_bounds(vec3(-1), vec3(1));
    const std::vector<vec3> points = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    const AutoFrameOptions options;
    const RenderCamera loose = make_auto_camera({cube}, options, 400, 300);
    const RenderCamera tight =
        make_auto_camera({cube, points.data(), points.size()}, options, 400, 300);
    EXPECT_LT(glm::length(tight.position()), glm::length(loose.position()));
    EXPECT_NEAR(max_half_extent(tight, points), 0.9f * 150.0f, 1e-2f);
}

TEST(Camera, OrbitDistanceCoversEveryAzimuthAndTime) {
    const Bounds3 box = make_bounds(vec3(-2, 0, -0.3f), vec3(2, 1, 0.3f));  // elongated
    std::vector<float> azimuths;
    for (int i = 0; i < 12; ++i) azimuths.push_back(30.0f * static_cast<float>(i));
    const AutoFrameOptions options;
    const OrbitFraming orbit =
        compute_orbit_framing({{box}}, azimuths, options, 320, 240);
    float largest_single = 0.0f;
    for (float az : azimuths) {
        AutoFrameOptions single = options;
        single.azimuth_deg = az;
        const RenderCamera camera = make_auto_camera({box}, single, 320, 240);
        const float d = glm::length(camera.position() - box.center());
        EXPECT_GE(orbit.distance, d * (1.0f - 1e-6f)) << "azimuth " << az;
        largest_single = std::max(largest_single, d);
        // The orbit camera keeps the box inside the fill square.
        const RenderCamera view = make_orbit_camera(orbit, az, options, 320, 240);
        EXPECT_LE(max_half_extent(view, corners(box)), 0.9f * 120.0f + 1e-2f);
    }
    // With one target the orbit distance is exactly the worst single view.
    EXPECT_NEAR(orbit.distance, largest_single, 1e-4f * largest_single);

    // Two animation times whose bounds move apart: one target, every frame inside.
    const Bounds3 later = make_bounds(vec3(1, 0, -0.3f), vec3(4, 2, 0.3f));
    const OrbitFraming both =
        compute_orbit_framing({{box}, {later}}, azimuths, options, 320, 240);
    EXPECT_GE(both.distance, orbit.distance * (1.0f - 1e-6f));
    for (float az : azimuths) {
        const RenderCamera view = make_orbit_camera(both, az, options, 320, 240);
        EXPECT_NEAR(glm::length(view.position() - both.target), both.distance,
                    1e-5f * both.distance);
        for (const Bounds3& b : {box, later})
            EXPECT_LE(max_half_extent(view, corners(b)), 0.9f * 120.0f + 1e-2f);
    }
}

TEST(Camera, DegenerateBoundsGiveSaneCameras) {
    const AutoFrameOptions options;
    std::vector<Bounds3> cases;
    cases.push_back(Bounds3{});                                    // empty scene
    cases.push_back(make_bounds(vec3(3, 4, 5), vec3(3, 4, 5)));    // a single point
    cases.push_back(make_bounds(vec3(-1, 0, -1), vec3(1, 0, 1)));  // flat floor (y = 0)
    cases.push_back(make_bounds(vec3(-1, -1, 2), vec3(1, 1, 2)));  // flat wall (z = 2)
    cases.push_back(make_bounds(vec3(0, 0, -1), vec3(0, 0, 1)));   // a segment
    cases.push_back(make_bounds(vec3(1e6f), vec3(1e6f + 0.5f)));   // far from the origin
    for (const Bounds3& b : cases) {
        for (float elevation : {20.0f, 0.0f, 90.0f, -90.0f}) {
            AutoFrameOptions o = options;
            o.elevation_deg = elevation;
            o.azimuth_deg = elevation == 0.0f ? 0.0f : 35.0f;  // segment seen end-on
            const RenderCamera camera = make_auto_camera({b}, o, 128, 96);
            ASSERT_TRUE(all_finite(camera)) << "elevation " << elevation;
            const Ray ray = generate_ray(camera, 64, 48);
            EXPECT_TRUE(is_finite(ray.direction));
            EXPECT_TRUE(is_finite(ray.origin));
            EXPECT_GT(glm::length(camera.position() - (b.empty() ? vec3(0) : b.center())),
                      0.0f);
        }
    }
    // Non-finite options fall back to defaults.
    AutoFrameOptions bad;
    bad.azimuth_deg = NAN;
    bad.fill = INFINITY;
    bad.yfov_deg = NAN;
    EXPECT_TRUE(all_finite(make_auto_camera({cases[2]}, bad, 64, 64)));
}

}  // namespace
}  // namespace glint
