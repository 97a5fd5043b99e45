// glint pose: poses an asset at an animation time and writes the world-space geometry
// the renderer would see as Wavefront OBJ (import -> pose -> flatten -> OBJ). The user's
// tool for debugging a rig; exit statuses from common/exit_codes.h.
#include <cmath>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "common/asset.h"
#include "common/exit_codes.h"
#include "common/subcommands.h"
#include "glint/gltf_import.h"
#include "glint/obj_export.h"
#include "glint/pose.h"

namespace glint::apps {

int pose_main(int argc, char** argv) {
    CLI::App app{
        "Write the posed world-space geometry at an animation time as Wavefront OBJ\n"
        "(v: world positions, vn: normals, f: every triangle of every node and GPU\n"
        "instance). Exit status: 0 written, 2 bad asset or write failure, 3 bad command line.",
        "glint pose"};
    std::string file, out;
    PoseArgs pose_args;
    app.add_option("FILE", file, "glTF (.gltf) or GLB (.glb) asset")->required();
    add_pose_options(app, pose_args);
    app.add_option("--out", out, "OBJ file to write")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }

    // --- Import and pose (geometry only: images are not read) ----------------------------
    Diagnostics diagnostics;
    int failure_exit = exit_code::kError;
    ImportOptions import;
    import.load_images = false;  // posing needs no pixels
    Result<LoadedAsset> asset = load_posed_asset(file, pose_args, import, diagnostics, &failure_exit);
    print_warnings("glint pose", diagnostics);
    diagnostics.warnings.clear();
    if (!asset) {
        std::fprintf(stderr, "glint pose: %s\n", asset.error().message.c_str());
        return failure_exit;
    }
    // An asset with nothing to draw is not an error (it renders an empty image); its
    // posed geometry is an empty OBJ.
    if (asset->scene.render_scene() == kInvalidIndex)
        std::fprintf(stderr, "glint pose: warning: %s: the asset has no scene; the OBJ is empty\n",
                     file.c_str());
    const Scene& scene = asset->scene;
    const Pose& pose = asset->pose;
    const double time_s = pose_args.time_s;
    const bool loop = pose_args.loop;

    // --- Flatten and write ----------------------------------------------------------------
    Result<ObjExportStats> stats = write_pose_obj(scene, pose, out, diagnostics);
    print_warnings("glint pose", diagnostics);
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
