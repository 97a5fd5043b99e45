// The conservative camera-ray coverage mask; see camera_coverage.h.
//
// Why the projected box is enough: a camera ray through image point q hits a triangle
// at a point X on the ray in front of the camera, and X projects to q. X is a convex
// combination of the triangle's vertices. When all three lie in front of the camera
// plane, the perspective projection maps the triangle onto the triangle of the projected
// vertices (a projective map preserves segments on that side of the plane), so q lies
// in the projected vertices' bounding box. An orthographic projection is affine, so the
// same holds without the condition. A triangle wholly behind the camera plane is never
// hit by a perspective camera ray: every point of such a ray has positive depth.
#include "render/camera_coverage.h"

#include <algorithm>
#include <cmath>

namespace glint {

namespace {

// The absolute rounding error of a world-space coordinate of magnitude m, with a wide
// safety factor: the projection here, the camera ray's construction and Embree's
// triangle test each round at the float precision of the coordinates (2^-23 m); 2^6
// of those is far more than the few operations involved can accumulate.
float world_tolerance(float m) { return m * 0x1p-17f; }

float max_abs(const vec3& v) {
    return std::max(std::fabs(v.x), std::max(std::fabs(v.y), std::fabs(v.z)));
}

// A vertex in camera terms: image position (pixels) and depth along the view axis.
struct Projected {
    float x, y, depth, magnitude;  // magnitude: max |world coordinate|
};

}  // namespace

CameraCoverage::CameraCoverage(const FlatScene& flat, const RenderCamera& camera) {
    const int w = camera.width, h = camera.height;
    if (w < 1 || h < 1 ||
        static_cast<uint64_t>(w) * static_cast<uint64_t>(h) > kMaxPixels) {
        covered_ = static_cast<uint64_t>(std::max(w, 0)) * static_cast<uint64_t>(std::max(h, 0));
        return;
    }
    const bool perspective = camera.projection == Projection::Perspective;
    const float origin_magnitude = max_abs(camera.position());
    // World size of one pixel at depth 1 (perspective) or anywhere (orthographic): the
    // smaller side, should pixels not be square.
    const float fw = static_cast<float>(w), fh = static_cast<float>(h);
    const float pixel_size =
        perspective ? 2.0f * std::min(camera.tan_half_fov_x / fw, camera.tan_half_fov_y / fh)
                    : 2.0f * std::min(camera.half_width / fw, camera.half_height / fh);

    // 2D difference array of box counts: +1 / -1 at the corners of every box, then a
    // prefix sum over rows and columns gives each pixel's count.
    const size_t stride = static_cast<size_t>(w) + 1;
    std::vector<int32_t> counts(stride * (static_cast<size_t>(h) + 1), 0);
    bool everything = false;
    std::vector<Projected> projected;

    // A budget of triangles to project (instances counted): 16 per pixel, at least 4M.
    // Beyond it (heavy GPU instancing) projecting costs more than the packets of empty
    // pixels it saves; it also keeps the int32 counts (at most 2^28 here) from overflow.
    const uint64_t max_boxes = std::max<uint64_t>(
        uint64_t{1} << 22, 16 * static_cast<uint64_t>(w) * static_cast<uint64_t>(h));
    uint64_t boxes = 0;
    auto add_mesh = [&](const RenderMesh& mesh, const mat4* world_from_object) {
        // build_accel skips a mesh with bad indices; the mask must not read past it.
        if (mesh.indices.size() % 3 != 0) return;
        for (uint32_t index : mesh.indices)
            if (index >= mesh.positions.size()) return;
        boxes += mesh.triangle_count();
        if (boxes > max_boxes) {
            everything = true;
            return;
        }
        projected.resize(mesh.positions.size());
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            const vec3 world = world_from_object
                                   ? transform_point(*world_from_object, mesh.positions[i])
                                   : mesh.positions[i];
            Projected& q = projected[i];
            q.magnitude = std::max(max_abs(world), origin_magnitude);
            // Behind the camera plane the pixel is not needed: such a triangle is skipped
            // or turns culling off below.
            vec2 pixel(0.0f);
            project_to_pixel(camera, world, pixel, &q.depth);
            q.x = pixel.x;
            q.y = pixel.y;
        }
        const size_t triangles = mesh.triangle_count();
        for (size_t t = 0; t < triangles && !everything; ++t) {
            const Projected& a = projected[mesh.indices[3 * t + 0]];
            const Projected& b = projected[mesh.indices[3 * t + 1]];
            const Projected& c = projected[mesh.indices[3 * t + 2]];
            const float tolerance =
                world_tolerance(std::max(a.magnitude, std::max(b.magnitude, c.magnitude)));
            float min_depth = 1.0f;  // orthographic: the pixel size does not change
            if (perspective) {
                min_depth = std::min(a.depth, std::min(b.depth, c.depth));
                const float max_depth = std::max(a.depth, std::max(b.depth, c.depth));
                if (max_depth < -tolerance) continue;  // wholly behind: never hit
                if (!(min_depth > tolerance)) {        // across the camera plane
                    everything = true;
                    break;
                }
            }
            // Two pixels for the rounding of the projection and the jittered camera ray
            // in image space, plus the world tolerance in pixels at the nearest depth.
            const float margin = 2.0f + tolerance / (pixel_size * min_depth);
            const float x0 = std::min(a.x, std::min(b.x, c.x)) - margin;
            const float x1 = std::max(a.x, std::max(b.x, c.x)) + margin;
            const float y0 = std::min(a.y, std::min(b.y, c.y)) - margin;
            const float y1 = std::max(a.y, std::max(b.y, c.y)) + margin;
            if (!is_finite(x0) || !is_finite(x1) || !is_finite(y0) || !is_finite(y1) ||
                !is_finite(margin)) {
                everything = true;
                break;
            }
            if (x1 < 0.0f || y1 < 0.0f || x0 >= static_cast<float>(w) ||
                y0 >= static_cast<float>(h))
                continue;  // off the image
            // Clamped in float first, so that the int conversion cannot overflow.
            const auto ix0 = static_cast<size_t>(std::max(0.0f, std::floor(x0)));
            const auto iy0 = static_cast<size_t>(std::max(0.0f, std::floor(y0)));
            const auto ix1 = static_cast<size_t>(
                std::min(static_cast<float>(w - 1), std::floor(x1)));
            const auto iy1 = static_cast<size_t>(
                std::min(static_cast<float>(h - 1), std::floor(y1)));
            ++counts[iy0 * stride + ix0];
            --counts[iy0 * stride + ix1 + 1];
            --counts[(iy1 + 1) * stride + ix0];
            ++counts[(iy1 + 1) * stride + ix1 + 1];
        }
    };
    for (const RenderInstance& instance : flat.instances) {
        if (everything) break;
        if (instance.prototype < 0 ||
            instance.prototype >= static_cast<int32_t>(flat.prototypes.size()))
            continue;  // build_accel skips it too: nothing drawn
        for (const RenderMesh& mesh :
             flat.prototypes[static_cast<size_t>(instance.prototype)].primitives)
            add_mesh(mesh, &instance.world_from_object);
    }
    for (const RenderMesh& mesh : flat.baked) {
        if (everything) break;
        add_mesh(mesh, nullptr);
    }
    if (everything) {
        covered_ = static_cast<uint64_t>(w) * static_cast<uint64_t>(h);
        return;
    }

    // Prefix sums along each row, then down the columns: the number of boxes that
    // cover each pixel.
    width_ = w;
    mask_.assign(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
    std::vector<int64_t> column(static_cast<size_t>(w), 0);
    for (size_t y = 0; y < static_cast<size_t>(h); ++y) {
        int64_t row = 0;
        for (size_t x = 0; x < static_cast<size_t>(w); ++x) {
            row += counts[y * stride + x];
            column[x] += row;
            if (column[x] > 0) {
                mask_[y * static_cast<size_t>(w) + x] = 1;
                ++covered_;
            }
        }
    }
}

}  // namespace glint
