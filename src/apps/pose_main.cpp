// glint pose: poses an asset at an animation time and writes the world-space geometry
// the renderer would see as Wavefront OBJ (import -> pose -> flatten -> OBJ). The user's
// tool for debugging a rig; exit statuses from common/exit_codes.h.
#include <cmath>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "common/exit_codes.h"
#include "common/subcommands.h"
#include "glint/gltf_import.h"
#include "glint/obj_export.h"
#include "glint/pose.h"

namespace glint::apps {

namespace {

void print_warnings(const Diagnostics& diagnostics) {
    for (const std::string& w : diagnostics.warnings)
        std::fprintf(stderr, "glint pose: warning: %s\n", w.c_str());
}

}  // namespace

int pose_main(int argc, char** argv) {
    CLI::App app{
        "Write the posed world-space geometry at an animation time as Wavefront OBJ\n"
        "(v: world positions, vn: normals, f: every triangle of every node and GPU\n"
        "instance). Exit status: 0 written, 2 bad asset or write failure, 3 bad command line.",
        "glint pose"};
    std::string file, selector, out;
    double time_s = 0.0;
    bool loop = false;
    int scene_index = -1;
    app.add_option("FILE", file, "glTF (.gltf) or GLB (.glb) asset")->required();
    app.add_option("--animation", selector,
                   "animation index, name, or 'none' for the rest pose (default: the first)");
    app.add_option("--time", time_s, "time in seconds (default 0)");
    app.add_flag("--loop", loop,
                 "wrap the time modulo the animation's duration (default: clamp to the keys)");
    app.add_option("--scene", scene_index, "scene index (default: the asset's scene)");
    app.add_option("--out", out, "OBJ file to write")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }
    if (!std::isfinite(time_s)) {
        std::fprintf(stderr, "glint pose: --time must be a finite number of seconds\n");
        return exit_code::kUsage;
    }

    // --- Import ----------------------------------------------------------------------
    Diagnostics diagnostics;
    ImportOptions import_options;
    import_options.load_images = false;  // geometry only
    Result<Scene> imported = import_gltf(file, import_options, diagnostics);
    print_warnings(diagnostics);
    diagnostics.warnings.clear();
    if (!imported) {
        std::fprintf(stderr, "glint pose: %s\n", imported.error().message.c_str());
        return exit_code::kError;
    }
    const Scene& scene = imported.value();

    // --- Selection ---------------------------------------------------------------------
    PoseOptions options;
    options.time_s = static_cast<float>(time_s);
    options.policy = loop ? TimePolicy::Loop : TimePolicy::Clamp;
    if (scene_index != -1) {
        if (scene_index < 0 || scene_index >= static_cast<int>(scene.scenes.size())) {
            std::fprintf(stderr, "glint pose: --scene %d: the asset has %zu scene(s)\n",
                         scene_index, scene.scenes.size());
            return exit_code::kUsage;
        }
        options.scene = scene_index;
    } else if (scene.render_scene() == kInvalidIndex) {
        std::fprintf(stderr, "glint pose: %s: the asset has no scene; nothing to pose\n",
                     file.c_str());
        return exit_code::kError;
    }
    Result<int32_t> animation = find_animation(scene, selector);
    if (!animation) {
        std::fprintf(stderr, "glint pose: --animation: %s\n", animation.error().message.c_str());
        return exit_code::kUsage;
    }
    options.animation = animation.value();

    // --- Pose, flatten, write -----------------------------------------------------------
    const Pose pose = evaluate_pose(scene, options, diagnostics);
    Result<ObjExportStats> stats = write_pose_obj(scene, pose, out, diagnostics);
    print_warnings(diagnostics);
    if (!stats) {
        std::fprintf(stderr, "glint pose: %s\n", stats.error().message.c_str());
        return exit_code::kError;
    }

    if (pose.animation == kRestPose) {
        std::printf("animation: none (rest pose)\n");
    } else {
        const Animation& a = scene.animations[pose.animation];
        std::printf("animation: %d '%s' (keys %g s to %g s)\n", pose.animation,
                    a.name.c_str(), static_cast<double>(a.start_s),
                    static_cast<double>(a.duration_s));
    }
    if (pose.animation == kRestPose || static_cast<double>(pose.time_s) == time_s) {
        std::printf("time: %g s\n", static_cast<double>(pose.time_s));
    } else {
        std::printf("time: %g s (requested %g s, %s)\n", static_cast<double>(pose.time_s),
                    time_s, loop ? "wrapped" : "clamped");
    }
    std::printf("scene: %d\n", pose.scene);
    std::printf("triangles: %llu\n", static_cast<unsigned long long>(stats->triangles));
    if (stats->dropped_triangles > 0)
        std::printf("dropped triangles: %llu (non-finite or degenerate)\n",
                    static_cast<unsigned long long>(stats->dropped_triangles));
    if (!stats->bounds.empty())
        std::printf("bounds: [%g %g %g] .. [%g %g %g]\n",
                    static_cast<double>(stats->bounds.min.x),
                    static_cast<double>(stats->bounds.min.y),
                    static_cast<double>(stats->bounds.min.z),
                    static_cast<double>(stats->bounds.max.x),
                    static_cast<double>(stats->bounds.max.y),
                    static_cast<double>(stats->bounds.max.z));
    std::printf("wrote %s\n", out.c_str());
    return exit_code::kOk;
}

}  // namespace glint::apps
