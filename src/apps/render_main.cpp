// glint render: path-trace a posed asset to linear EXR (with AOV layers) and/or a
// tone-mapped sRGB PNG with alpha (import -> decode textures -> pose -> render -> write).
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "common/asset.h"
#include "common/exit_codes.h"
#include "common/resource_usage.h"
#include "common/subcommands.h"
#include "common/thread_limit.h"
#include "glint/build_info.h"

namespace glint::apps {

int render_main(int argc, char** argv) {
    const auto process_start = std::chrono::steady_clock::now();
    CLI::App app{
        "Path-trace a glTF 2.0 asset. -o OUT.exr writes linear, premultiplied RGBA plus\n"
        "albedo, normal and depth layers; -o OUT.png writes tone-mapped sRGB with straight\n"
        "alpha. Exit status: 0 written, 2 bad asset / render or write failure, 3 bad usage.",
        "glint render"};
    std::string file;
    std::vector<std::string> outputs;
    RenderSettings settings;
    PoseArgs pose_args;
    RenderArgs render_args;
    std::string camera = "auto", camera_position, camera_target, camera_up = "0,1,0";
    bool stats = false;
    app.add_option("FILE", file, "glTF (.gltf) or GLB (.glb) asset")->required();
    app.add_option("-o,--out", outputs, "output image(s): .exr and/or .png")->required();
    app.add_option("--width", settings.width, "image width in pixels")->capture_default_str();
    app.add_option("--height", settings.height, "image height in pixels")->capture_default_str();
    app.add_option("--camera", camera, "auto, or the index of a glTF camera")->capture_default_str();
    app.add_option("--camera-position", camera_position, "explicit camera position X,Y,Z");
    app.add_option("--camera-target", camera_target, "explicit camera target X,Y,Z");
    app.add_option("--camera-up", camera_up, "explicit camera up X,Y,Z")->capture_default_str();
    app.add_option("--fov", settings.camera.yfov_deg, "vertical field of view, degrees")
        ->capture_default_str();
    app.add_option("--azimuth", settings.camera.azimuth_deg,
                   "auto camera: degrees about +Y from +Z toward +X")->capture_default_str();
    app.add_option("--elevation", settings.camera.elevation_deg,
                   "auto camera: degrees above the horizon")->capture_default_str();
    app.add_option("--fill", settings.camera.fill,
                   "auto camera: fraction of the shorter side the model fills")->capture_default_str();
    app.add_flag("--stats", stats, "print phase timings, ray counts and peak memory");
    add_pose_options(app, pose_args);
    add_render_options(app, render_args, 64);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }
    const ThreadLimit thread_limit(render_args.threads);

    // Camera selection.
    if (!camera_position.empty() || !camera_target.empty()) {
        settings.camera.mode = CameraMode::LookAt;
        if (!parse_vec3(camera_position, settings.camera.position) ||
            !parse_vec3(camera_target, settings.camera.target) ||
            !parse_vec3(camera_up, settings.camera.up)) {
            std::fprintf(stderr, "glint render: --camera-position, --camera-target and "
                                 "--camera-up take X,Y,Z (both position and target needed)\n");
            return exit_code::kUsage;
        }
    } else if (camera != "auto") {
        char* end = nullptr;
        const long index = std::strtol(camera.c_str(), &end, 10);
        if (end == camera.c_str() || *end != '\0' || index < 0) {
            std::fprintf(stderr, "glint render: --camera must be 'auto' or a camera index\n");
            return exit_code::kUsage;
        }
        settings.camera.mode = CameraMode::Gltf;
        settings.camera.gltf_index = static_cast<int32_t>(index);
    }
    EnvironmentHolder env_holder;
    if (Status s = apply_render_args(render_args, settings, env_holder); !s) {
        std::fprintf(stderr, "glint render: %s\n", s.error().message.c_str());
        return exit_code::kUsage;
    }
    Result<ToneMapOptions> tonemap = make_tonemap_options(render_args);
    if (!tonemap) {
        std::fprintf(stderr, "glint render: %s\n", tonemap.error().message.c_str());
        return exit_code::kUsage;
    }

    // Load, decode, pose.
    Diagnostics diagnostics;
    const auto load_start = std::chrono::steady_clock::now();
    int failure_exit = exit_code::kError;
    Result<LoadedAsset> asset =
        load_posed_asset(file, pose_args, ImportOptions{}, diagnostics, &failure_exit);
    const double load_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    print_warnings("glint render", diagnostics);
    diagnostics.warnings.clear();
    if (!asset) {
        std::fprintf(stderr, "glint render: %s\n", asset.error().message.c_str());
        return failure_exit;
    }

    // Render.
    // Only with --stats: reading /proc is not part of a plain render's file access.
    const double before_render_s = stats ? seconds_since_process_start() : 0.0;
    Result<RenderResult> result = render_frame(asset->scene, asset->pose, settings, diagnostics);
    print_warnings("glint render", diagnostics);
    if (!result) {
        std::fprintf(stderr, "glint render: %s: %s\n", file.c_str(), result.error().message.c_str());
        return exit_code::kError;
    }

    // Write.
    const auto write_start = std::chrono::steady_clock::now();
    const ImageMetadata meta = render_metadata(settings, *result, asset->sha256);
    for (const std::string& out : outputs) {
        if (Status s = write_render_output(out, *result, *tonemap, meta); !s) {
            std::fprintf(stderr, "glint render: %s\n", s.error().message.c_str());
            return exit_code::kError;
        }
        std::printf("wrote %s\n", out.c_str());
    }
    const double write_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();

    if (stats) {
        const RenderStats& st = result->stats;
        const double total =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count();
        const LoadTimings& lt = asset->timings;
        std::printf("phases: load %.3f s (import %.3f, decode textures %.3f, pose %.3f, "
                    "hash %.3f), flatten %.3f s, bvh (%s) %.3f s, coverage %.3f s, lights %.3f s, "
                    "render %.3f s (%.3f CPU-s), write %.3f s, total %.3f s (%.3f s since "
                    "process start)\n",
                    load_s, lt.import_s, lt.decode_s, lt.pose_s, lt.hash_s, st.flatten_s,
                    st.bvh_quality.c_str(), st.build_bvh_s, st.coverage_s, st.light_setup_s,
                    st.render_s,
                    st.render_cpu_s, write_s, total, seconds_since_process_start());
        std::printf("triangles %llu, camera samples %llu, path segments %llu (%.2f M/s), "
                    "camera rays culled %llu, shadow rays %llu, dropped samples %llu\n",
                    static_cast<unsigned long long>(st.triangles),
                    static_cast<unsigned long long>(st.camera_samples),
                    static_cast<unsigned long long>(st.path_segments),
                    st.render_s > 0 ? static_cast<double>(st.path_segments) / st.render_s * 1e-6 : 0.0,
                    static_cast<unsigned long long>(st.culled_camera_rays),
                    static_cast<unsigned long long>(st.shadow_rays),
                    static_cast<unsigned long long>(st.dropped_samples));
        uint64_t texture_bytes = 0;
        for (const Image& image : asset->scene.images) texture_bytes += image.pixels.size();
        std::printf("first tile: %.3f s after process start\n",
                    before_render_s + st.first_tile_s);
        std::printf("spp: %u of %u\ncamera: %s\n", st.spp_used, settings.spp,
                    st.camera.c_str());
        std::printf("code: %s\n", code_target());
        // After the outputs are written: every thread pool the command used is counted.
        std::printf("threads: %d in the process\n", process_threads());
        std::printf("peak memory: %.1f MiB (decoded textures %.1f MiB, render geometry "
                    "%.1f MiB)\n",
                    peak_resident_mib(), static_cast<double>(texture_bytes) / 1048576.0,
                    static_cast<double>(st.geometry_bytes) / 1048576.0);
    }
    return exit_code::kOk;
}

}  // namespace glint::apps
