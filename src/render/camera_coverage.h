// Which pixels a camera ray can hit geometry in: a conservative screen-space mask built
// before rendering from the projected bounds of every triangle. A thumbnail of a model
// framed with a margin leaves most pixels empty (62% of DamagedHelmet's 512 x 512 at
// the default framing); their camera rays are known misses, and the integrator skips
// tracing them. Because the mask only ever contains more pixels than the geometry
// covers, the image is the same bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "camera/camera.h"
#include "geom/render_mesh.h"

namespace glint {

class CameraCoverage {
public:
    // Every pixel may hit (no culling).
    CameraCoverage() = default;

    // The mask of `camera`'s image for the triangles of `flat` (instances and baked
    // meshes). A pixel is in it when the bounding box of some triangle's projection,
    // grown by a margin that covers the float rounding of the projection and of the ray
    // test, overlaps it. Any triangle that reaches across the camera plane (perspective)
    // or a non-finite projection makes every pixel count, as does an image above
    // kMaxPixels (the mask's transient counts would cost 4 bytes per pixel) or more than
    // max(16 per pixel, 4M) triangles, instances counted (projecting them would cost more
    // than tracing the camera rays of empty pixels saves).
    // Meshes whose indices build_accel rejects are skipped, as it skips them.
    CameraCoverage(const FlatScene& flat, const RenderCamera& camera);

    static constexpr uint64_t kMaxPixels = uint64_t{1} << 24;

    // False only when no camera ray through pixel (x, y) can hit a triangle.
    bool may_hit(int x, int y) const {
        return mask_.empty() ||
               mask_[static_cast<size_t>(y) * static_cast<size_t>(width_) +
                     static_cast<size_t>(x)] != 0;
    }
    bool culls() const { return !mask_.empty(); }
    // Pixels in the mask (all pixels of the image when it does not cull).
    uint64_t covered_pixels() const { return covered_; }

private:
    int width_ = 0;
    uint64_t covered_ = 0;
    std::vector<uint8_t> mask_;  // row-major, 1 = may hit; empty = every pixel
};

}  // namespace glint
