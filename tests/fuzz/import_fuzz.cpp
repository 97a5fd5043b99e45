// libFuzzer target for the importer and posing (issue 6): each input is written to a
// private temp folder as asset.glb (when it starts with the GLB magic) or asset.gltf, then
// import_gltf -> decode_images -> evaluate_pose (rest pose and the first animation at two
// times) -> summarize_geometry run on it. Built by -DGLINT_BUILD_FUZZ=ON with clang++;
// run through scripts/fuzz.sh.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "glint/geometry.h"
#include "glint/gltf_import.h"
#include "glint/image_io.h"
#include "glint/pose.h"

namespace {

// One folder per process, created on first use; libFuzzer runs inputs sequentially.
const std::string& work_dir() {
    static const std::string dir = [] {
        // The system's temporary folder ($TMPDIR or its default), never a fixed path.
        std::string tmpl = (std::filesystem::temp_directory_path() / "glint_fuzz_XXXXXX").string();
        const char* made = mkdtemp(tmpl.data());
        if (!made) std::abort();
        return std::string(made);
    }();
    return dir;
}

// Limits well below the defaults so that the fuzzer explores structure rather than
// spending its time allocating: still large enough for every seed asset.
glint::ImportOptions fuzz_options() {
    glint::ImportOptions o;
    o.limits.max_file_bytes = 64ull << 20;
    o.limits.max_total_buffer_bytes = 256ull << 20;
    o.limits.max_triangles = 2'000'000;
    o.limits.max_texture_pixels = 4096ull * 4096;
    o.limits.max_total_texture_pixels = 64ull << 20;
    return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = work_dir() + (glb ? "/asset.glb" : "/asset.gltf");
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);

    const glint::ImportOptions options = fuzz_options();
    glint::Diagnostics diagnostics;
    glint::Result<glint::Scene> scene = glint::import_gltf(path, options, diagnostics);
    std::remove(path.c_str());
    if (!scene) return 0;
    glint::decode_images(*scene, glint::make_decode_options(options.limits), diagnostics);

    const float times[] = {0.0f, 0.37f};
    for (int32_t animation : {glint::kRestPose, int32_t(0)}) {
        if (animation >= static_cast<int32_t>(scene->animations.size())) continue;
        for (float t : times) {
            glint::PoseOptions pose_options;
            pose_options.animation = animation;
            pose_options.time_s = t;
            const glint::Pose pose = glint::evaluate_pose(*scene, pose_options, diagnostics);
            const glint::GeometrySummary summary =
                glint::summarize_geometry(*scene, pose, diagnostics);
            if (summary.dropped_triangles > summary.triangles + (1ull << 40)) std::abort();
            if (animation == glint::kRestPose) break;
        }
    }
    return 0;
}
