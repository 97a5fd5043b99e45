// Shared command-line plumbing for the rendering subcommands; see asset.h.
#include "common/asset.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <system_error>

#include <fmt/format.h>

#include "common/exit_codes.h"
#include "common/thread_limit.h"
#include "glint/gltf_import.h"
#include "glint/hash.h"

namespace glint::apps {

void add_pose_options(CLI::App& app, PoseArgs& args) {
    app.add_option("--animation", args.animation,
                   "animation index, name, or 'none' for the rest pose (default: the first)");
    app.add_option("--time", args.time_s, "animation time in seconds (default 0)");
    app.add_flag("--loop", args.loop,
                 "wrap the time modulo the animation's duration (default: clamp to the keys)");
    app.add_option("--scene", args.scene, "scene index (default: the asset's scene)");
    app.add_option("--variant", args.variant,
                   "KHR_materials_variants variant, by index or name (default: the default "
                   "materials)");
}

Result<LoadedAsset> load_posed_asset(const std::string& file, const PoseArgs& args,
                                     const ImportOptions& options, Diagnostics& diagnostics,
                                     int* failure_exit, const AssetLoadExtras& extras) {
    int unused = 0;
    int& exit_status = failure_exit ? *failure_exit : unused;
    exit_status = exit_code::kUsage;
    if (!std::isfinite(args.time_s)) return Error{"--time must be a finite number of seconds"};
    exit_status = exit_code::kError;
    const bool load_images = options.load_images;
    using Clock = std::chrono::steady_clock;
    const auto seconds_since = [](Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    };
    auto t0 = Clock::now();
    Result<Scene> imported = import_gltf(file, options, diagnostics);
    if (!imported) return imported.error();
    LoadedAsset asset;
    asset.scene = std::move(*imported);
    // KHR_materials_variants: the chosen variant's materials, before the decode so that
    // exactly the images they use are decoded.
    Result<int32_t> variant = find_material_variant(asset.scene, args.variant);
    if (!variant) {
        exit_status = exit_code::kUsage;
        return Error{fmt::format("{}: --variant: {}", file, variant.error().message)};
    }
    select_material_variant(asset.scene, *variant);
    asset.timings.import_s = seconds_since(t0);
    // The file's digest (for the output's metadata) is computed on its own thread while
    // the textures decode: it only reads the file, which import just accepted. Under
    // --threads 1 it is computed after them, on the one thread.
    const auto hash_file = [&file, &extras]() -> Result<std::string> {
        if (!extras.sha256.empty()) return extras.sha256;
        return sha256_file_hex(file);
    };
    std::future<Result<std::string>> digest;
    try {
        digest = std::async(ThreadLimit::current() > 1 && extras.sha256.empty()
                                ? std::launch::async
                                : std::launch::deferred,
                            hash_file);
    } catch (const std::system_error&) {  // no thread to be had: hash when asked
        digest = std::async(std::launch::deferred, hash_file);
    }
    ImageDecodeOptions decode;
    decode.max_texture_pixels = options.limits.max_texture_pixels;
    decode.max_total_texture_pixels = options.limits.max_total_texture_pixels;
    decode.only_rendered_images = true;  // occlusion maps and unused images stay encoded
    decode.min_texture_side = extras.min_texture_side;
    t0 = Clock::now();
    if (load_images) decode_images(asset.scene, decode, diagnostics);
    asset.timings.decode_s = seconds_since(t0);
    const Scene& scene = asset.scene;

    PoseOptions pose;
    pose.time_s = static_cast<float>(args.time_s);
    pose.policy = args.loop ? TimePolicy::Loop : TimePolicy::Clamp;
    exit_status = exit_code::kUsage;
    if (args.scene != -1) {
        if (args.scene < 0 || args.scene >= static_cast<int>(scene.scenes.size()))
            return Error{fmt::format("{}: --scene {}: the asset has {} scene(s)", file, args.scene,
                                     scene.scenes.size())};
        pose.scene = args.scene;
    }
    Result<int32_t> animation = find_animation(scene, args.animation);
    if (!animation) return Error{fmt::format("{}: --animation: {}", file, animation.error().message)};
    pose.animation = *animation;
    exit_status = exit_code::kError;
    t0 = Clock::now();
    asset.pose = evaluate_pose(scene, pose, diagnostics);
    apply_animated_properties(asset.pose, asset.scene);  // KHR_animation_pointer values
    asset.timings.pose_s = seconds_since(t0);
    t0 = Clock::now();
    if (Result<std::string> hex = digest.get()) asset.sha256 = *hex;
    asset.timings.hash_s = seconds_since(t0);  // the wait for it, after decode and pose
    return asset;
}

void add_render_options(CLI::App& app, RenderArgs& args, uint32_t default_spp) {
    args.spp = default_spp;
    app.add_option("--spp", args.spp, "samples per pixel")->capture_default_str();
    app.add_option("--seed", args.seed, "random seed (same seed, same image)")->capture_default_str();
    app.add_option("--max-bounces", args.max_bounces, "surface bounces per path")
        ->capture_default_str();
    app.add_option("--threads", args.threads, "worker threads (0: all cores)")->capture_default_str();
    app.add_option("--env", args.env, "equirectangular HDR/EXR environment map (linear)");
    app.add_option("--env-color", args.env_color, "uniform environment colour R,G,B (linear)");
    app.add_option("--env-rotation", args.env_rotation_deg,
                   "rotate the environment about +Y, degrees")->capture_default_str();
    app.add_option("--env-intensity", args.env_intensity, "scale the environment")
        ->capture_default_str();
    app.add_option("--background", args.background,
                   "PNG background: transparent, env, or an sRGB colour R,G,B in [0,1]")
        ->capture_default_str();
    app.add_option("--tonemap", args.tonemap, "neutral (Khronos PBR Neutral), aces, agx or none")
        ->capture_default_str();
    app.add_option("--exposure", args.exposure_ev, "exposure in EV (x 2^EV)")->capture_default_str();
    app.add_option("--noise-threshold", args.noise_threshold,
                   "adaptive sampling: stop a pixel at this relative standard error (0: off)");
    app.add_option("--time-budget", args.time_budget_s,
                   "stop sampling after this many seconds of rendering (0: none)");
}

std::string canonical_render_args(const RenderArgs& a, const std::string& env_sha) {
    return fmt::format(
        "spp {}|seed {}|bounces {}|env {} {} {}|envcolor {}|envrot {}|envint {}|bg {}|"
        "tonemap {}|ev {}|noise {}|budget {}",
        a.spp, a.seed, a.max_bounces, a.env.empty() ? "-" : "file",
        std::filesystem::path(a.env).filename().string(), env_sha, a.env_color,
        a.env_rotation_deg, a.env_intensity, a.background, a.tonemap, a.exposure_ev,
        a.noise_threshold, a.time_budget_s);
}

Result<std::string> environment_sha256(const RenderArgs& args) {
    if (args.env.empty()) return std::string();
    return sha256_file_hex(args.env);
}

bool parse_vec3(const std::string& text, vec3& out) {
    float x = 0, y = 0, z = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%f,%f,%f%c", &x, &y, &z, &tail) != 3) return false;
    out = vec3(x, y, z);
    return is_finite(out);
}

Status apply_render_args(const RenderArgs& args, RenderSettings& settings,
                         EnvironmentHolder& holder) {
    settings.spp = args.spp;
    settings.seed = args.seed;
    settings.max_bounces = args.max_bounces;
    settings.threads = args.threads;
    settings.noise_threshold = args.noise_threshold;
    settings.time_budget_s = args.time_budget_s;
    EnvironmentSpec& env = settings.environment;
    env.rotation_deg = args.env_rotation_deg;
    env.intensity = args.env_intensity;
    if (!args.env.empty() && !args.env_color.empty())
        return Error{"--env and --env-color are exclusive"};
    if (!args.env.empty()) {
        Result<FloatImage> image = read_image(args.env);
        if (!image) return Error{fmt::format("--env {}: {}", args.env, image.error().message)};
        holder.image = std::move(*image);
        env.mode = EnvironmentMode::Map;
        env.map = &holder.image;
        env.description = std::filesystem::path(args.env).filename().string();
    } else if (!args.env_color.empty()) {
        if (!parse_vec3(args.env_color, env.color) || env.color.x < 0 || env.color.y < 0 ||
            env.color.z < 0)
            return Error{"--env-color expects R,G,B with non-negative numbers, got '" +
                         args.env_color + "'"};
        env.mode = EnvironmentMode::Uniform;
        env.description = "uniform " + args.env_color;
    } else {
        env.mode = EnvironmentMode::Studio;
        env.description = "studio";
    }
    if (!(args.env_intensity >= 0.0f) || !std::isfinite(args.env_intensity))
        return Error{"--env-intensity must be a non-negative number"};
    settings.record_background = args.background == "env";
    return Status::success();
}

Result<ToneMapOptions> make_tonemap_options(const RenderArgs& args) {
    ToneMapOptions o;
    std::optional<ToneMapper> mapper = parse_tone_mapper(args.tonemap);
    if (!mapper) return Error{"--tonemap must be neutral, aces, agx or none, got '" + args.tonemap + "'"};
    o.mapper = *mapper;
    if (!std::isfinite(args.exposure_ev)) return Error{"--exposure must be finite"};
    o.exposure_ev = args.exposure_ev;
    if (args.background == "transparent") {
        o.background = BackgroundMode::Transparent;
    } else if (args.background == "env") {
        o.background = BackgroundMode::Environment;
    } else {
        vec3 c;
        if (!parse_vec3(args.background, c) || glm::any(glm::lessThan(c, vec3(0.0f))) ||
            glm::any(glm::greaterThan(c, vec3(1.0f))))
            return Error{"--background must be transparent, env or R,G,B in [0,1], got '" +
                         args.background + "'"};
        o.background = BackgroundMode::Color;
        o.background_srgb = c;
    }
    return o;
}

ImageMetadata render_metadata(const RenderSettings& settings, const RenderResult& result,
                              const std::string& source_sha256) {
    ImageMetadata meta;
    meta.set("glint:version", GLINT_VERSION);
    meta.set("glint:spp", std::to_string(result.stats.spp_used));
    meta.set("glint:seed", std::to_string(settings.seed));
    meta.set("glint:camera", result.stats.camera);
    meta.set("glint:environment", settings.environment.description);
    if (!source_sha256.empty()) meta.set("glint:source_sha256", source_sha256);
    return meta;
}

Status write_render_output(const std::string& path, const RenderResult& result,
                           const ToneMapOptions& tonemap, const ImageMetadata& meta) {
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".exr" || ext == ".EXR") return write_exr(path, result.image, meta);
    if (ext == ".png" || ext == ".PNG") {
        ToneMapOptions o = tonemap;
        if (o.background == BackgroundMode::Environment) o.background_radiance = &result.background;
        Result<std::vector<uint8_t>> rgba = tonemap_to_rgba8(result.image, o);
        if (!rgba) return Error{path + ": " + rgba.error().message};
        return write_png(path, *rgba, result.image.width, result.image.height, meta);
    }
    return Error{path + ": output must end in .exr or .png"};
}

void print_warnings(const char* command, const Diagnostics& diagnostics) {
    for (const std::string& w : diagnostics.warnings)
        std::fprintf(stderr, "%s: warning: %s\n", command, w.c_str());
}

}  // namespace glint::apps
