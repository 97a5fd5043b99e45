// glint turntable: N frames evenly spaced through 360 degrees of azimuth around the
// posed geometry, with ONE orbit framing (target and distance) computed over every
// azimuth and, with --animate, every sampled animation time, so the model never jumps
// in size. Writes numbered PNG frames, a contact sheet and a looping GIF.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/asset.h"
#include "common/exit_codes.h"
#include "common/jobs.h"
#include "common/subcommands.h"
#include "common/thread_limit.h"
#include "glint/hash.h"

namespace glint::apps {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr const char* kCommand = "glint turntable";

// True when `pattern` holds exactly one integer conversion (%d, %4d, %04d, %i) and no
// other '%' than "%%": the printf-style frame pattern.
bool valid_frame_pattern(const std::string& pattern) {
    int conversions = 0;
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            ++i;
            continue;
        }
        size_t j = i + 1;
        while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j]))))
            ++j;
        if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i')) return false;
        ++conversions;
        i = j;
    }
    return conversions == 1;
}

std::string frame_path(const std::string& pattern, int index) {
    std::vector<char> buf(pattern.size() + 32);
    std::snprintf(buf.data(), buf.size(), pattern.c_str(), index);  // NOLINT: validated
    return std::string(buf.data());
}

}  // namespace

int turntable_main(int argc, char** argv) {
    const auto start = Clock::now();
    CLI::App app{
        "Turntable: --frames views evenly spaced through 360 degrees of azimuth around the\n"
        "posed geometry's centre, all with one framing distance (computed over the whole\n"
        "orbit and, with --animate, over the animation), so the model never changes size.\n"
        "-o DIR writes DIR/frame_0000.png ..., DIR/contact_sheet.png and DIR/turntable.gif;\n"
        "-o PATTERN (printf style, e.g. out/f_%03d.png) names the frames, the sheet and the\n"
        "GIF go beside them. With --animate one orbit covers one loop of the animation (or\n"
        "--duration seconds). A re-run keeps the frames that are up to date (their PNG text\n"
        "chunks glint:source_sha256 and glint:settings_sha256 match) and renders the rest,\n"
        "unless --force. Exit status: 0 all frames written, 2 bad asset or every frame\n"
        "failed, 3 bad usage, 4 some frames failed.",
        kCommand};
    std::string file, out, sheet_path, gif_path, report_path;
    int frames = 36, size = 512;
    bool animate = false, no_gif = false, no_sheet = false, quiet = false, verbose = false,
         force = false;
    double duration_s = 0.0, fps = 24.0;
    float start_azimuth = 0.0f;
    CameraSpec camera;
    camera.elevation_deg = 20.0f;
    PoseArgs pose_args;
    RenderArgs render_args;
    app.add_option("FILE", file, "glTF (.gltf) or GLB (.glb) asset")->required();
    app.add_option("-o,--out", out, "output directory, or a printf-style frame pattern")
        ->required();
    app.add_option("--frames", frames, "number of frames in one orbit")->capture_default_str();
    app.add_option("--size", size, "frame side in pixels (square)")->capture_default_str();
    app.add_flag("--animate", animate, "advance the animation: one orbit = one loop");
    app.add_option("--duration", duration_s,
                   "with --animate: seconds of animation one orbit covers (default: the "
                   "animation's length)");
    app.add_option("--elevation", camera.elevation_deg, "camera elevation, degrees")
        ->capture_default_str();
    app.add_option("--start-azimuth", start_azimuth,
                   "azimuth of frame 0, degrees from +Z toward +X")->capture_default_str();
    app.add_option("--fill", camera.fill, "fraction of the image the orbit fills")
        ->capture_default_str();
    app.add_option("--fov", camera.yfov_deg, "vertical field of view, degrees")
        ->capture_default_str();
    app.add_option("--fps", fps, "GIF frame rate")->capture_default_str();
    app.add_option("--contact-sheet", sheet_path, "contact sheet PNG path");
    app.add_flag("--no-contact-sheet", no_sheet, "do not write the contact sheet");
    app.add_option("--gif", gif_path, "animated GIF path");
    app.add_flag("--no-gif", no_gif, "do not write the GIF");
    app.add_option("--report", report_path,
                   "JSONL report: one line per frame (status, output, seconds, triangles, "
                   "warnings, sha256, azimuth, time)");
    app.add_flag("--force", force, "re-render frames that are up to date");
    app.add_flag("-q,--quiet", quiet, "only error lines");
    app.add_flag("-v,--verbose", verbose, "a line per frame and every warning");
    add_pose_options(app, pose_args);
    add_render_options(app, render_args, 32);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }
    const ThreadLimit thread_limit(render_args.threads);
    auto usage = [&](const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", kCommand, message.c_str());
        return exit_code::kUsage;
    };
    if (frames < 1 || frames > 100000) return usage("--frames must be in 1..100000");
    if (size < 1 || size > 16384) return usage("--size must be in 1..16384");
    if (!(fps > 0) || !std::isfinite(fps)) return usage("--fps must be > 0");
    if (!(duration_s >= 0) || !std::isfinite(duration_s)) return usage("--duration must be >= 0");

    // Frame names.
    std::string pattern;
    fs::path dir;
    if (out.find('%') != std::string::npos) {
        if (!valid_frame_pattern(out))
            return usage("-o " + out + ": a frame pattern needs exactly one %d-style field "
                         "(e.g. frame_%04d.png)");
        pattern = out;
        dir = fs::path(out).parent_path();
    } else {
        dir = out;
        pattern = (dir / "frame_%04d.png").string();
    }
    if (sheet_path.empty()) sheet_path = (dir / "contact_sheet.png").string();
    if (gif_path.empty()) gif_path = (dir / "turntable.gif").string();
    std::error_code ec;
    if (!dir.empty()) fs::create_directories(dir, ec);
    if (ec) {
        std::fprintf(stderr, "%s: %s: cannot create the directory: %s\n", kCommand,
                     dir.string().c_str(), ec.message().c_str());
        return exit_code::kError;
    }

    RenderSettings settings;
    EnvironmentHolder env_holder;
    if (Status s = apply_render_args(render_args, settings, env_holder); !s)
        return usage(s.error().message);
    Result<ToneMapOptions> tonemap = make_tonemap_options(render_args);
    if (!tonemap) return usage(tonemap.error().message);
    settings.width = settings.height = size;

    Result<std::string> env_sha = environment_sha256(render_args);
    if (!env_sha) return usage("--env: " + env_sha.error().message);

    Progress progress(kCommand, quiet, verbose);
    Diagnostics diagnostics;
    int failure_exit = exit_code::kError;
    ImportOptions import;
    import.hash_external_files = true;  // for glint:external_files
    Result<LoadedAsset> asset = load_posed_asset(file, pose_args, import, diagnostics, &failure_exit);
    for (const std::string& w : diagnostics.warnings) progress.warning(w);
    diagnostics.warnings.clear();
    if (!asset) {
        progress.error(asset.error().message);
        return failure_exit;  // kUsage for a --time/--scene/--animation the asset lacks
    }

    // Frame times: one orbit covers one animation loop (or --duration seconds).
    std::vector<double> times(static_cast<size_t>(frames), pose_args.time_s);
    const int32_t animation = asset->pose.animation;
    if (animate) {
        double loop_s = duration_s;
        if (loop_s <= 0 && animation != kRestPose)
            loop_s = asset->scene.animations[static_cast<size_t>(animation)].duration_s;
        if (animation == kRestPose || loop_s <= 0) {
            progress.warning(file + ": no animation to advance; --animate ignored");
            animate = false;
        } else {
            for (int i = 0; i < frames; ++i)
                times[static_cast<size_t>(i)] =
                    pose_args.time_s + loop_s * static_cast<double>(i) / frames;
        }
    }
    auto pose_at = [&](double t) {
        PoseOptions o;
        o.animation = animation;
        o.scene = asset->pose.scene;
        o.time_s = static_cast<float>(t);
        o.policy = (animate || pose_args.loop) ? TimePolicy::Loop : TimePolicy::Clamp;
        return evaluate_pose(asset->scene, o, diagnostics);
    };

    // One framing for the whole orbit: every azimuth, every sampled time.
    std::vector<float> azimuths(static_cast<size_t>(frames));
    for (int i = 0; i < frames; ++i)
        azimuths[static_cast<size_t>(i)] =
            start_azimuth + 360.0f * static_cast<float>(i) / static_cast<float>(frames);
    std::vector<FramingInfo> framing;
    if (animate) {
        for (double t : times) framing.push_back(compute_framing_info(asset->scene, pose_at(t), diagnostics));
    } else {
        framing.push_back(compute_framing_info(asset->scene, asset->pose, diagnostics));
    }
    const OrbitFramingInfo orbit = compute_orbit(framing, azimuths, camera, size, size);
    framing.clear();
    camera.mode = CameraMode::Orbit;
    camera.orbit_target = orbit.target;
    camera.orbit_distance = orbit.distance;
    camera.orbit_znear = orbit.znear;
    camera.orbit_zfar = orbit.zfar;
    if (verbose)
        progress.info(fmt::format("orbit target ({:.4g}, {:.4g}, {:.4g}), distance {:.4g}, "
                                  "{} frame(s){}", orbit.target.x, orbit.target.y,
                                  orbit.target.z, orbit.distance, frames,
                                  animate ? ", animated" : ""));

    std::FILE* report = nullptr;
    if (!report_path.empty()) {
        report = std::fopen(report_path.c_str(), "w");
        if (!report) return usage(report_path + ": cannot open the report for writing");
    }

    // Resumability: each frame's PNG records a digest of everything its pixels depend on
    // besides the asset (whose SHA-256 it records too): the options, the whole orbit's
    // framing inputs, and the frame's own azimuth and time.
    const std::string orbit_settings = fmt::format(
        "glint {}|turntable|size {}|{}|frames {}|el {}|fov {}|fill {}|start {}|anim {}|"
        "time {}|loop {}|scene {}|variant {}|animate {}|duration {}",
        GLINT_VERSION, size, canonical_render_args(render_args, *env_sha), frames,
        camera.elevation_deg, camera.yfov_deg, camera.fill, start_azimuth, pose_args.animation,
        pose_args.time_s, pose_args.loop, pose_args.scene, pose_args.variant, animate,
        duration_s);
    auto frame_settings_sha = [&](int i) {
        return sha256_hex(orbit_settings + fmt::format("|frame {}|az {}|t {}", i,
                                                       azimuths[static_cast<size_t>(i)],
                                                       times[static_cast<size_t>(i)]));
    };
    const std::string external_files = external_files_text(asset->scene.external_files);
    // The frame's pixels when `path` is a frame this run would write unchanged.
    auto up_to_date = [&](const std::string& path, const std::string& settings_sha)
        -> std::optional<std::vector<uint8_t>> {
        if (force) return std::nullopt;
        ImageFileInfo info;
        std::optional<FloatImage> old =
            read_if_up_to_date(path, asset->sha256, settings_sha,
                               ExternalFilesCheck::expect(external_files), &info);
        if (!old || info.format != "png" || info.bits_per_sample != 8 || old->width != size ||
            old->height != size)
            return std::nullopt;
        Result<std::vector<uint8_t>> rgba = image_rgba8(*old, info, *tonemap);
        if (!rgba) return std::nullopt;
        return std::move(*rgba);
    };

    const size_t frame_bytes = static_cast<size_t>(size) * static_cast<size_t>(size) * 4;
    std::vector<std::vector<uint8_t>> pixels;
    pixels.reserve(static_cast<size_t>(frames));
    int failed = 0, skipped = 0;
    bool warned = false;  // a rendered frame's warnings have been shown
    progress.start(static_cast<size_t>(frames));
    for (int i = 0; i < frames; ++i) {
        const auto t0 = Clock::now();
        const std::string path = frame_path(pattern, i);
        progress.begin_item(path);
        json r;
        r["input"] = file;
        r["output"] = path;
        r["frame"] = i;
        r["azimuth"] = azimuths[static_cast<size_t>(i)];
        r["time"] = times[static_cast<size_t>(i)];
        r["sha256"] = asset->sha256;
        r["warnings"] = json::array();
        r["triangles"] = 0;
        const std::string settings_sha = frame_settings_sha(i);
        if (std::optional<std::vector<uint8_t>> kept = up_to_date(path, settings_sha)) {
            ++skipped;
            r["status"] = "skipped";
            r["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
            progress.end_item("up to date " + path);
            pixels.push_back(std::move(*kept));
            if (report) {
                std::fprintf(report, "%s\n", r.dump().c_str());
                std::fflush(report);
            }
            continue;
        }
        settings.camera = camera;
        settings.camera.azimuth_deg = azimuths[static_cast<size_t>(i)];
        const Pose pose = animate ? pose_at(times[static_cast<size_t>(i)]) : asset->pose;
        // This frame's animated material and light values (the loaded pose's are
        // already in the scene).
        if (animate) apply_animated_properties(pose, asset->scene);
        std::string error;
        Result<RenderResult> result = render_frame(asset->scene, pose, settings, diagnostics);
        for (const std::string& w : diagnostics.warnings) {
            r["warnings"].push_back(w);
            if (verbose || !warned) progress.warning(w);
        }
        // Frames usually repeat the same warnings: shown for the first rendered frame only.
        warned = true;
        diagnostics.warnings.clear();
        std::vector<uint8_t> rgba;
        if (!result) {
            error = result.error().message;
        } else {
            r["triangles"] = result->stats.triangles;
            r["spp"] = result->stats.spp_used;
            ToneMapOptions o = *tonemap;
            if (o.background == BackgroundMode::Environment)
                o.background_radiance = &result->background;
            Result<std::vector<uint8_t>> mapped = tonemap_to_rgba8(result->image, o);
            if (!mapped) {
                error = mapped.error().message;
            } else {
                rgba = std::move(*mapped);
                ImageMetadata meta = render_metadata(settings, *result, asset->sha256);
                meta.set("glint:frame", std::to_string(i));
                meta.set("glint:settings_sha256", settings_sha);
                meta.set("glint:external_files", external_files);
                if (Status s = write_png(path, rgba, size, size, meta); !s)
                    error = s.error().message;
            }
        }
        r["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
        if (error.empty()) {
            r["status"] = "rendered";
            progress.end_item(fmt::format("wrote {} (azimuth {:.1f}, {:.2f} s)", path,
                                          azimuths[static_cast<size_t>(i)],
                                          r["seconds"].get<double>()));
        } else {
            ++failed;
            r["status"] = "failed";
            r["error"] = error;
            progress.error(fmt::format("{}: frame {}: {}", file, i, error));
            progress.end_item("");
            rgba.assign(frame_bytes, 0);  // keeps the sheet and GIF layout
        }
        pixels.push_back(std::move(rgba));
        if (report) {
            std::fprintf(report, "%s\n", r.dump().c_str());
            std::fflush(report);
        }
    }
    if (report) std::fclose(report);

    bool extra_failed = false;
    if (failed < frames && !no_sheet) {
        // Contact sheet: the most square grid, row-major in frame order.
        const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(frames))));
        const int rows = (frames + cols - 1) / cols;
        const int sw = cols * size, sh = rows * size;
        std::vector<uint8_t> sheet(static_cast<size_t>(sw) * static_cast<size_t>(sh) * 4, 0);
        for (int i = 0; i < frames; ++i)
            blit_rgba(sheet, sw, sh, pixels[static_cast<size_t>(i)], size, size,
                      (i % cols) * size, (i / cols) * size);
        ImageMetadata meta;
        meta.set("glint:version", GLINT_VERSION);
        meta.set("glint:source_sha256", asset->sha256);
        meta.set("glint:grid", fmt::format("{}x{}", cols, rows));
        if (Status s = write_png(sheet_path, sheet, sw, sh, meta); !s) {
            progress.error(s.error().message);
            extra_failed = true;
        } else if (verbose) {
            progress.info("wrote " + sheet_path);
        }
    }
    if (failed < frames && !no_gif) {
        ImageMetadata meta;
        meta.set("glint:version", GLINT_VERSION);
        if (Status s = write_animated(gif_path, pixels, size, size, fps, meta); !s) {
            progress.error(s.error().message);
            extra_failed = true;
        } else if (verbose) {
            progress.info("wrote " + gif_path);
        }
    }
    progress.finish();
    const double total_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (!quiet)
        std::printf("%d frame(s) rendered, %s%d failed in %s%s%s\n", frames - failed - skipped,
                    skipped > 0 ? fmt::format("{} up to date, ", skipped).c_str() : "", failed,
                    format_seconds(total_s).c_str(),
                    no_sheet || failed == frames ? "" : ("; sheet " + sheet_path).c_str(),
                    no_gif || failed == frames ? "" : ("; gif " + gif_path).c_str());
    if (failed == frames) return exit_code::kError;
    if (failed > 0 || extra_failed) return exit_code::kBatchPartial;
    return exit_code::kOk;
}

}  // namespace glint::apps
