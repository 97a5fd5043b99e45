// glint thumb: batch thumbnails. Expands the inputs (files, directories searched
// recursively, a JSONL manifest) into a sorted job list, keeps this shard's slice, skips
// outputs that already record the same input and settings hashes, and renders each
// remaining asset in its own worker process (fork), so that a crash, a runaway import or
// a timeout costs that asset only. The parent never touches TBB, Embree or OpenImageIO.
#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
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

constexpr const char* kCommand = "glint thumb";

struct ThumbConfig {
    int size = 256;
    RenderArgs render;
    PoseArgs pose;
    float azimuth_deg = 35.0f;
    float elevation_deg = 20.0f;
    float fill = 0.9f;
    float yfov_deg = 40.0f;
    bool freedesktop = false;
    bool force = false;
    double timeout_s = 0.0;
    uint64_t max_memory_mb = 0;
    // --texture-size: JPEG and opaque PNG textures are decoded at 1/2, 1/4 or 1/8 size
    // while their larger side stays at least this (ImageDecodeOptions::
    // min_texture_side); -1: 4 x size, 0: full size. At 4 texels per thumbnail pixel
    // along the larger side the difference is below the noise of the default 16 spp
    // (DamagedHelmet at 256: RMS 0.007 against 0.017 between two seeds), and the worker
    // needs about half the memory.
    int texture_size = -1;
    ImportLimits limits;
    int worker_threads = 0;
    std::string base_settings;  // canonical text of everything that shapes the pixels
};

struct ThumbJob {
    size_t index = 0;
    std::string input;
    std::string output;
    std::string error;  // set: fails without running (missing file, bad manifest line)
    bool has_time = false;
    double time_s = 0.0;
    bool has_animation = false;
    std::string animation;
    bool has_variant = false;
    std::string variant;  // KHR_materials_variants name or index
    json camera;  // null / "auto" / glTF camera index / {azimuth, elevation, fill, fov}
    std::string settings_sha256;
};

bool has_model_extension(const fs::path& p) {
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".gltf" || ext == ".glb";
}

bool ends_with_png(const std::string& s) {
    if (s.size() < 4) return false;
    std::string ext = s.substr(s.size() - 4);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".png";
}

// RFC 8089 file URI of an absolute path; bytes outside RFC 3986 "unreserved" and '/'
// are percent-encoded, as the freedesktop thumbnail spec expects for Thumb::URI.
std::string file_uri(const std::string& path) {
    std::error_code ec;
    fs::path abs = fs::absolute(path, ec);
    if (ec) abs = path;
    const std::string p = abs.lexically_normal().string();
    std::string out = "file://";
    for (unsigned char c : p) {
        if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/')
            out += static_cast<char>(c);
        else
            out += fmt::format("%{:02X}", static_cast<unsigned>(c));
    }
    return out;
}

// "input: reason", whether the message names the full path, its file name or nothing.
std::string with_prefix(const std::string& input, const std::string& message) {
    if (message.rfind(input + ":", 0) == 0) return message;
    const std::string name = fs::path(input).filename().string() + ": ";
    if (message.rfind(name, 0) == 0) return input + ": " + message.substr(name.size());
    return input + ": " + message;
}

// ---------------------------------------------------------------------------------------
// Worker (runs in the forked child)

json fail(json r, const std::string& message) {
    r["status"] = "failed";
    r["error"] = message;
    return r;
}

Status apply_camera(const json& camera, const ThumbConfig& cfg, CameraSpec& spec) {
    spec.mode = CameraMode::Auto;
    spec.azimuth_deg = cfg.azimuth_deg;
    spec.elevation_deg = cfg.elevation_deg;
    spec.fill = cfg.fill;
    spec.yfov_deg = cfg.yfov_deg;
    if (camera.is_null() || (camera.is_string() && camera.get<std::string>() == "auto"))
        return Status::success();
    if (camera.is_number_integer()) {
        spec.mode = CameraMode::Gltf;
        spec.gltf_index = camera.get<int32_t>();
        return Status::success();
    }
    if (camera.is_object()) {
        if (camera.contains("azimuth")) spec.azimuth_deg = camera["azimuth"].get<float>();
        if (camera.contains("elevation")) spec.elevation_deg = camera["elevation"].get<float>();
        if (camera.contains("fill")) spec.fill = camera["fill"].get<float>();
        if (camera.contains("fov")) spec.yfov_deg = camera["fov"].get<float>();
        return Status::success();
    }
    return Error{"manifest 'camera' must be \"auto\", a glTF camera index or an object "
                 "{azimuth, elevation, fill, fov}"};
}

// The texture detail floor --texture-size asks for (ThumbConfig::texture_size).
int effective_texture_size(const ThumbConfig& cfg) {
    return cfg.texture_size < 0 ? 4 * cfg.size : cfg.texture_size;
}

json render_one(const ThumbJob& job, const ThumbConfig& cfg) {
    const ThreadLimit thread_limit(cfg.worker_threads);
    const auto t0 = Clock::now();
    json r;
    r["input"] = job.input;
    r["output"] = job.output;
    r["triangles"] = 0;
    r["warnings"] = json::array();
    // The size limit before the hash: hashing a file the importer will refuse anyway
    // would read all of it (1.1 GB in the hostile corpus).
    std::error_code size_ec;
    const auto size = fs::file_size(job.input, size_ec);
    if (!size_ec && size > cfg.limits.max_file_bytes)
        return fail(r, fmt::format("{}: file is {} bytes, over the limit of {} bytes; asset "
                                   "not loaded", job.input, size, cfg.limits.max_file_bytes));
    Result<std::string> digest = sha256_file_hex(job.input);
    if (!digest) return fail(r, digest.error().message);
    r["sha256"] = *digest;

    // Resumability: the PNG's own text chunks say what it was made from.
    if (!cfg.force &&
        read_if_up_to_date(job.output, *digest, job.settings_sha256,
                           ExternalFilesCheck::on_disk(job.input,
                                                       cfg.limits.max_total_buffer_bytes),
                           nullptr)) {
        r["status"] = "skipped";
        r["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
        return r;
    }

    PoseArgs pose = cfg.pose;
    if (job.has_time) pose.time_s = job.time_s;
    if (job.has_animation) pose.animation = job.animation;
    if (job.has_variant) pose.variant = job.variant;
    Diagnostics diagnostics;
    ImportOptions import;
    import.limits = cfg.limits;
    import.hash_external_files = true;  // for glint:external_files
    AssetLoadExtras extras;
    extras.min_texture_side = static_cast<uint32_t>(effective_texture_size(cfg));
    extras.sha256 = *digest;  // hashed above: not again
    Result<LoadedAsset> asset =
        load_posed_asset(job.input, pose, import, diagnostics, nullptr, extras);
    auto keep_warnings = [&]() {
        for (const std::string& w : diagnostics.warnings) r["warnings"].push_back(w);
    };
    if (!asset) {
        keep_warnings();
        return fail(r, asset.error().message);
    }

    RenderSettings settings;
    EnvironmentHolder env_holder;
    if (Status s = apply_render_args(cfg.render, settings, env_holder); !s)
        return fail(r, s.error().message);
    settings.width = settings.height = cfg.size;
    settings.threads = cfg.worker_threads;
    // A --timeout without an explicit --time-budget gives sampling half of it, so a slow
    // asset still yields a (noisier) thumbnail before the watchdog would kill it.
    if (cfg.timeout_s > 0 && cfg.render.time_budget_s <= 0)
        settings.time_budget_s = static_cast<float>(0.5 * cfg.timeout_s);
    if (Status s = apply_camera(job.camera, cfg, settings.camera); !s)
        return fail(r, s.error().message);

    Result<RenderResult> result = render_frame(asset->scene, asset->pose, settings, diagnostics);
    keep_warnings();
    if (!result) return fail(r, result.error().message);
    r["triangles"] = result->stats.triangles;
    r["spp"] = result->stats.spp_used;
    // The decoded texture pixels (what --texture-size saves; 4 bytes each).
    uint64_t texture_pixels = 0;
    for (const Image& image : asset->scene.images)
        if (image.decoded())
            texture_pixels += uint64_t(image.width) * uint64_t(image.height);
    r["texture_pixels"] = texture_pixels;
    // Nothing left to draw (an empty scene, or every primitive skipped with a warning)
    // still gives a valid, fully transparent thumbnail, as `glint render` does; the
    // parent prints a warning so that an empty picture is not mistaken for a success.
    if (result->stats.triangles == 0) r["empty"] = true;

    Result<ToneMapOptions> tonemap = make_tonemap_options(cfg.render);
    if (!tonemap) return fail(r, tonemap.error().message);
    ToneMapOptions o = *tonemap;
    if (o.background == BackgroundMode::Environment) o.background_radiance = &result->background;
    Result<std::vector<uint8_t>> rgba = tonemap_to_rgba8(result->image, o);
    if (!rgba) return fail(r, rgba.error().message);

    ImageMetadata meta = render_metadata(settings, *result, *digest);
    meta.set("glint:settings_sha256", job.settings_sha256);
    meta.set("glint:external_files", external_files_text(asset->scene.external_files));
    meta.set("Software", std::string("glint ") + GLINT_VERSION);
    if (cfg.freedesktop) {
        // freedesktop Thumbnail Managing Standard: URI and mtime of the original.
        struct stat st {};
        meta.set("Thumb::URI", file_uri(job.input));
        if (::stat(job.input.c_str(), &st) == 0)
            meta.set("Thumb::MTime", std::to_string(static_cast<long long>(st.st_mtime)));
        meta.set("Thumb::Size", std::to_string(static_cast<long long>(st.st_size)));
    }
    const fs::path parent = fs::path(job.output).parent_path();
    std::error_code ec;  // a failure shows when the PNG is written
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (Status s = write_png(job.output, *rgba, cfg.size, cfg.size, meta); !s)
        return fail(r, s.error().message);
    r["status"] = "rendered";
    r["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
}

// Child side of one job: render, send the JSON result through `fd`, exit.
[[noreturn]] void worker_main(const ThumbJob& job, const ThumbConfig& cfg, int fd) {
    if (cfg.max_memory_mb > 0) {
        // Backstop for allocations the import limits cannot foresee (BVH, film, library
        // buffers): address space of twice the budget plus 4 GiB, because thread stacks
        // and malloc arenas reserve address space they never touch.
        const rlim_t bytes = static_cast<rlim_t>((2 * cfg.max_memory_mb + 4096) << 20);
        struct rlimit lim {bytes, bytes};
        setrlimit(RLIMIT_AS, &lim);
    }
    std::string text;
    try {
        json r = render_one(job, cfg);
        text = r.dump();
    } catch (const std::bad_alloc&) {
        text = json{{"status", "failed"}, {"error", "out of memory (--max-memory)"}}.dump();
    } catch (const std::exception& e) {
        text = json{{"status", "failed"}, {"error", std::string("internal error: ") + e.what()}}
                   .dump();
    }
    size_t off = 0;
    while (off < text.size()) {
        const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        off += static_cast<size_t>(n);
    }
    ::close(fd);
    _exit(0);
}

// ---------------------------------------------------------------------------------------
// Job list

std::string canonical_settings(const ThumbConfig& cfg, const std::string& env_sha) {
    const RenderArgs& a = cfg.render;
    return fmt::format(
        "glint {}|size {}|textures {}|max memory {}|{}|timeout {}|az {}|el {}|fill {}|fov {}|"
        "anim {}|time {}|loop {}|scene {}|variant {}|fdo {}",
        GLINT_VERSION, cfg.size, effective_texture_size(cfg), cfg.max_memory_mb,
        canonical_render_args(a, env_sha),
        a.time_budget_s > 0 ? 0.0 : cfg.timeout_s, cfg.azimuth_deg, cfg.elevation_deg,
        cfg.fill, cfg.yfov_deg, cfg.pose.animation, cfg.pose.time_s, cfg.pose.loop,
        cfg.pose.scene, cfg.pose.variant, cfg.freedesktop);
}

std::string job_settings_sha(const ThumbConfig& cfg, const ThumbJob& job) {
    std::string s = cfg.base_settings;
    if (job.has_time) s += fmt::format("|job time {}", job.time_s);
    if (job.has_animation) s += "|job anim " + job.animation;
    if (job.has_variant) s += "|job variant " + job.variant;
    if (!job.camera.is_null()) s += "|job camera " + job.camera.dump();
    return sha256_hex(s);
}

// Reads a manifest: one JSON object per line, blank lines and lines starting with '#'
// ignored. Relative `input` paths are relative to the manifest's folder; relative
// `output` paths to -o DIR when given, else to the manifest's folder.
bool read_manifest(const std::string& path, const std::string& out_dir,
                   std::vector<ThumbJob>& jobs, std::string& error) {
    std::ifstream in(path);
    if (!in) {
        error = path + ": cannot open the manifest";
        return false;
    }
    const fs::path base = fs::path(path).parent_path();
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        const size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        ThumbJob job;
        const std::string where = fmt::format("{}:{}", path, line_no);
        json j = json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.is_object() || !j.contains("input") ||
            !j["input"].is_string()) {
            job.input = where;
            job.error = where + ": not a JSON object with a string \"input\"";
            jobs.push_back(job);
            continue;
        }
        fs::path input = j["input"].get<std::string>();
        if (input.is_relative()) input = base / input;
        job.input = input.lexically_normal().string();
        if (j.contains("output")) {
            if (!j["output"].is_string()) {
                job.error = where + ": \"output\" must be a string";
            } else {
                fs::path o = j["output"].get<std::string>();
                if (o.is_relative()) o = (out_dir.empty() ? base : fs::path(out_dir)) / o;
                job.output = o.lexically_normal().string();
            }
        }
        if (j.contains("time")) {
            if (!j["time"].is_number()) job.error = where + ": \"time\" must be a number";
            else {
                job.has_time = true;
                job.time_s = j["time"].get<double>();
            }
        }
        // "animation" and "variant": a name or an index.
        auto name_or_index = [&](const char* key, bool& has, std::string& value) {
            if (!j.contains(key)) return;
            has = true;
            if (j[key].is_string()) value = j[key].get<std::string>();
            else if (j[key].is_number_integer()) value = std::to_string(j[key].get<long long>());
            else job.error = where + ": \"" + key + "\" must be a name or an index";
        };
        name_or_index("animation", job.has_animation, job.animation);
        name_or_index("variant", job.has_variant, job.variant);
        if (j.contains("camera")) job.camera = j["camera"];
        jobs.push_back(job);
    }
    return true;
}

struct Running {
    pid_t pid = -1;
    int fd = -1;
    size_t job = 0;
    std::string buffer;
    Clock::time_point start;
    bool timed_out = false;
};

void set_nonblocking(int fd) {
    const int flags = fcntl(fd, F_GETFL, 0);
    if (flags >= 0) fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

}  // namespace

int thumb_main(int argc, char** argv) {
    const auto batch_start = Clock::now();
    CLI::App app{
        "Batch thumbnails: square PNGs with a transparent background, auto-framed on the\n"
        "posed geometry and lit by the studio environment. INPUT may be .gltf/.glb files or\n"
        "directories (searched recursively, sorted). A failed asset never stops the batch.\n"
        "Outputs that record the same input SHA-256 and settings (PNG text chunks\n"
        "glint:source_sha256, glint:settings_sha256) are skipped unless --force. Each asset\n"
        "renders in its own worker process: --timeout kills it, --max-memory bounds it.\n"
        "Sharding: --shard I/N keeps inputs I, I+N, I+2N, ... of the sorted list (0-based);\n"
        "--shard auto reads SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT,\n"
        "else JOB_COMPLETION_INDEX / GLINT_SHARD_COUNT, else GLINT_SHARD_INDEX / GLINT_SHARD_COUNT.\n"
        "Exit status: 0 every input rendered or skipped (also an empty shard), 2 every input\n"
        "failed or no input found, 3 bad usage, 4 some inputs failed and others succeeded.",
        kCommand};
    std::vector<std::string> inputs;
    std::string out, manifest, report_path, shard_text;
    ThumbConfig cfg;
    int jobs_n = 1;
    bool quiet = false, verbose = false;
    app.add_option("INPUT", inputs, ".gltf/.glb files or directories");
    app.add_option("-o,--out", out,
                   "output directory (one <name>.png per input, sub-folders mirrored) or, for "
                   "a single input, the output PNG file");
    app.add_option("--size", cfg.size, "thumbnail side in pixels (freedesktop: 128, 256, 512, "
                                       "1024)")->capture_default_str();
    app.add_option("--jobs,-j", jobs_n, "assets rendered at the same time (worker processes)")
        ->capture_default_str();
    app.add_option("--manifest", manifest,
                   "JSONL file: one {\"input\", \"output\"?, \"time\"?, \"animation\"?, \"variant\"?, "
                   "\"camera\"?} per line (inputs relative to the manifest)");
    app.add_option("--report", report_path,
                   "JSONL report: one line per input (status, output, seconds, triangles, "
                   "warnings, sha256, error)");
    app.add_flag("--force", cfg.force, "re-render even when the output is up to date");
    app.add_option("--shard", shard_text, "I/N: process slice I (0-based) of N; or auto");
    app.add_flag("--freedesktop", cfg.freedesktop,
                 "add Thumb::URI / Thumb::MTime (freedesktop thumbnailer use)");
    app.add_option("--timeout", cfg.timeout_s,
                   "seconds per asset: the worker is killed beyond it; sampling gets half of "
                   "it unless --time-budget is set (0: none)");
    app.add_option("--max-memory", cfg.max_memory_mb,
                   "MiB per asset: bounds file, buffer, texture and triangle budgets of the "
                   "import (0: the defaults)");
    app.add_option("--texture-size", cfg.texture_size,
                   "decode JPEG and opaque PNG textures at 1/2, 1/4 or 1/8 size while their "
                   "larger side stays at least this many pixels (default: 4 x --size; 0: "
                   "full size)");
    app.add_option("--azimuth", cfg.azimuth_deg, "camera azimuth, degrees")->capture_default_str();
    app.add_option("--elevation", cfg.elevation_deg, "camera elevation, degrees")
        ->capture_default_str();
    app.add_option("--fill", cfg.fill, "fraction of the image the model fills")
        ->capture_default_str();
    app.add_option("--fov", cfg.yfov_deg, "vertical field of view, degrees")->capture_default_str();
    app.add_flag("-q,--quiet", quiet, "only error lines");
    app.add_flag("-v,--verbose", verbose, "a line per asset and every warning");
    add_pose_options(app, cfg.pose);
    add_render_options(app, cfg.render, 16);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? exit_code::kOk : exit_code::kUsage;
    }
    Progress progress(kCommand, quiet, verbose);
    auto usage = [&](const std::string& message) {
        std::fprintf(stderr, "%s: %s\n", kCommand, message.c_str());
        return exit_code::kUsage;
    };
    if (inputs.empty() && manifest.empty()) return usage("give INPUT files/directories or --manifest");
    if (cfg.size < 1 || cfg.size > 16384) return usage("--size must be in 1..16384");
    if (cfg.texture_size < -1 || cfg.texture_size > 65536)
        return usage("--texture-size must be in 0..65536 (0: full-size textures)");
    if (jobs_n < 1 || jobs_n > 1024) return usage("--jobs must be in 1..1024");
    if (!(cfg.timeout_s >= 0)) return usage("--timeout must be >= 0");
    Shard shard;
    std::string shard_error;
    if (!parse_shard(shard_text, shard, shard_error)) return usage(shard_error);
    if (Result<ToneMapOptions> t = make_tonemap_options(cfg.render); !t)
        return usage(t.error().message);
    if (!cfg.render.env.empty() && !cfg.render.env_color.empty())
        return usage("--env and --env-color are exclusive");
    Result<std::string> env_sha = environment_sha256(cfg.render);
    if (!env_sha) return usage("--env: " + env_sha.error().message);
    if (cfg.max_memory_mb > 0) {
        // Budget split: the file and its buffers may use the whole budget; decoded RGBA8
        // textures (4 bytes a pixel) half of it; triangles ~128 bytes each once flattened
        // (positions, normals, UVs, indices) and in the Embree BVH.
        const uint64_t bytes = cfg.max_memory_mb << 20;
        cfg.limits.max_file_bytes = std::min(cfg.limits.max_file_bytes, bytes);
        cfg.limits.max_total_buffer_bytes = std::min(cfg.limits.max_total_buffer_bytes, bytes);
        cfg.limits.max_total_texture_pixels =
            std::min(cfg.limits.max_total_texture_pixels, bytes / 2 / 4);
        cfg.limits.max_texture_pixels =
            std::min(cfg.limits.max_texture_pixels, cfg.limits.max_total_texture_pixels);
        cfg.limits.max_triangles = std::min(cfg.limits.max_triangles, bytes / 128);
    }
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    cfg.worker_threads = cfg.render.threads > 0
                             ? cfg.render.threads
                             : static_cast<int>(std::max(1u, cores / static_cast<unsigned>(jobs_n)));
    cfg.base_settings = canonical_settings(cfg, *env_sha);

    // Output mode: a single file (-o X.png, or any -o with --freedesktop) or a folder.
    std::error_code ec;
    const bool file_mode =
        !out.empty() && (cfg.freedesktop || (ends_with_png(out) && !fs::is_directory(out, ec)));

    // Expand the inputs, in argument order; directories sorted for a deterministic list.
    std::vector<ThumbJob> jobs;
    for (const std::string& in : inputs) {
        if (fs::is_directory(in, ec)) {
            std::vector<fs::path> found;
            fs::recursive_directory_iterator it(
                in, fs::directory_options::skip_permission_denied, ec), end;
            for (; !ec && it != end; it.increment(ec))
                if (it->is_regular_file(ec) && has_model_extension(it->path()))
                    found.push_back(it->path());
            std::sort(found.begin(), found.end());
            for (const fs::path& p : found) {
                ThumbJob job;
                job.input = p.string();
                if (!out.empty() && !file_mode) {
                    const fs::path rel = p.lexically_relative(in).parent_path();
                    job.output = (fs::path(out) / rel / (p.stem().string() + ".png"))
                                     .lexically_normal().string();
                }
                jobs.push_back(job);
            }
            if (ec) {
                ThumbJob job;
                job.input = in;
                job.error = in + ": cannot list the directory: " + ec.message();
                jobs.push_back(job);
                ec.clear();
            }
        } else {
            ThumbJob job;
            job.input = in;
            if (!fs::exists(in, ec)) job.error = in + ": no such file or directory";
            if (!out.empty() && !file_mode)
                job.output = (fs::path(out) / (fs::path(in).stem().string() + ".png")).string();
            else if (file_mode)
                job.output = out;
            jobs.push_back(job);
        }
    }
    if (!manifest.empty()) {
        std::string error;
        if (!read_manifest(manifest, file_mode ? std::string() : out, jobs, error))
            return usage(error);
        for (ThumbJob& job : jobs)
            if (job.output.empty() && file_mode) job.output = out;
            else if (job.output.empty() && !out.empty())
                job.output = (fs::path(out) / (fs::path(job.input).stem().string() + ".png"))
                                 .string();
    }
    if (jobs.empty()) {
        progress.error("no .gltf/.glb input found");
        return exit_code::kError;
    }
    if (file_mode && jobs.size() != 1)
        return usage(fmt::format("-o {} names one file but there are {} inputs; give a "
                                 "directory", out, jobs.size()));
    for (size_t i = 0; i < jobs.size(); ++i) {
        jobs[i].index = i;
        if (jobs[i].output.empty() && jobs[i].error.empty())
            return usage(jobs[i].input + ": no output: give -o DIR (or \"output\" in the manifest)");
    }
    // Two inputs writing one file would race; the later one in the list fails.
    {
        std::map<std::string, size_t> owner;
        for (ThumbJob& job : jobs) {
            if (!job.error.empty()) continue;
            const std::string key = fs::absolute(job.output, ec).lexically_normal().string();
            auto [it, inserted] = owner.emplace(key, job.index);
            if (!inserted)
                job.error = fmt::format("{}: output {} is also the output of {}", job.input,
                                        job.output, jobs[it->second].input);
        }
    }

    // This shard's slice: every count-th job from index (round-robin, so neighbouring
    // assets of one folder spread over the shards).
    std::vector<size_t> mine;
    for (size_t i = 0; i < jobs.size(); ++i)
        if (i % shard.count == shard.index) mine.push_back(i);
    for (size_t i : mine) jobs[i].settings_sha256 = job_settings_sha(cfg, jobs[i]);

    std::FILE* report = nullptr;
    if (!report_path.empty()) {
        report = std::fopen(report_path.c_str(), "w");
        if (!report) return usage(report_path + ": cannot open the report for writing");
    }
    if (verbose)
        progress.info(fmt::format("{} input(s), shard {}/{}: {} to do, {} job(s) x {} thread(s)",
                                  jobs.size(), shard.index, shard.count, mine.size(), jobs_n,
                                  cfg.worker_threads));

    size_t rendered = 0, skipped = 0, failed = 0;
    progress.start(mine.size());
    auto finish_job = [&](const ThumbJob& job, json r) {
        if (!r.contains("input")) r["input"] = job.input;
        if (!r.contains("output")) r["output"] = job.output;
        if (!r.contains("warnings")) r["warnings"] = json::array();
        if (!r.contains("triangles")) r["triangles"] = 0;
        if (!r.contains("texture_pixels")) r["texture_pixels"] = 0;
        if (!r.contains("sha256")) r["sha256"] = nullptr;
        const std::string status = r.value("status", "failed");
        std::string line;
        if (status == "rendered") {
            ++rendered;
            line = fmt::format("rendered {} -> {} ({:.2f} s, {} triangles)", job.input,
                               job.output, r.value("seconds", 0.0),
                               r.value("triangles", uint64_t{0}));
        } else if (status == "skipped") {
            ++skipped;
            line = fmt::format("up to date {}", job.output);
        } else {
            ++failed;
            r["status"] = "failed";
            progress.error(with_prefix(job.input, r.value("error", std::string("failed"))));
        }
        if (verbose)
            for (const auto& w : r["warnings"]) progress.warning(w.get<std::string>());
        if (status == "rendered" && r.value("empty", false))
            progress.warning(fmt::format("{}: the thumbnail is empty: no triangle was drawn "
                                         "({} import warning(s){})", job.input,
                                         r["warnings"].size(), verbose ? "" : "; -v shows them"));
        progress.end_item(line);
        if (report) {
            std::fprintf(report, "%s\n", r.dump().c_str());
            std::fflush(report);
        }
    };

    // Workers: up to --jobs child processes, results read from one pipe each.
    std::vector<Running> running;
    size_t next = 0;
    while (next < mine.size() || !running.empty()) {
        while (running.size() < static_cast<size_t>(jobs_n) && next < mine.size()) {
            const ThumbJob& job = jobs[mine[next++]];
            if (!job.error.empty()) {
                progress.begin_item(job.input);
                json r;
                r["status"] = "failed";
                r["error"] = job.error;
                r["seconds"] = 0.0;
                finish_job(job, r);
                continue;
            }
            int fds[2];
            if (pipe(fds) != 0) {
                progress.error(std::string("cannot create a pipe: ") + std::strerror(errno));
                return exit_code::kError;
            }
            std::fflush(stdout);
            std::fflush(stderr);
            if (report) std::fflush(report);
            const pid_t pid = fork();
            if (pid < 0) {
                progress.error(std::string("cannot start a worker: ") + std::strerror(errno));
                ::close(fds[0]);
                ::close(fds[1]);
                return exit_code::kError;
            }
            if (pid == 0) {
                ::close(fds[0]);
                for (const Running& r : running) ::close(r.fd);
                worker_main(job, cfg, fds[1]);
            }
            ::close(fds[1]);
            set_nonblocking(fds[0]);
            Running r;
            r.pid = pid;
            r.fd = fds[0];
            r.job = job.index;
            r.start = Clock::now();
            running.push_back(std::move(r));
            progress.begin_item(job.input);
        }
        if (running.empty()) continue;

        std::vector<pollfd> pfds(running.size());
        for (size_t i = 0; i < running.size(); ++i) pfds[i] = pollfd{running[i].fd, POLLIN, 0};
        // Wake at the earliest --timeout deadline, and at least every 100 ms for the ETA.
        // Waking only every 100 ms would let a worker that overruns a short --timeout by
        // less than that finish and count as rendered.
        // Killed workers are only waited for (their pipe closes when they exit), and the
        // wait is clamped in double before the conversion, so that a huge --timeout
        // cannot overflow it.
        double wait_ms = 100.0;
        if (cfg.timeout_s > 0)
            for (const Running& r : running) {
                if (r.timed_out) continue;
                const double left =
                    cfg.timeout_s - std::chrono::duration<double>(Clock::now() - r.start).count();
                wait_ms = std::min(wait_ms, std::max(0.0, std::ceil(left * 1e3)));
            }
        poll(pfds.data(), static_cast<nfds_t>(pfds.size()), static_cast<int>(wait_ms));
        for (size_t i = 0; i < running.size();) {
            Running& r = running[i];
            bool eof = false;
            char buf[4096];
            for (;;) {
                const ssize_t n = ::read(r.fd, buf, sizeof buf);
                if (n > 0) {
                    r.buffer.append(buf, static_cast<size_t>(n));
                    continue;
                }
                if (n == 0) eof = true;
                else if (errno == EINTR) continue;
                else if (errno != EAGAIN && errno != EWOULDBLOCK) eof = true;
                break;
            }
            const double elapsed = std::chrono::duration<double>(Clock::now() - r.start).count();
            if (!eof && cfg.timeout_s > 0 && elapsed > cfg.timeout_s && !r.timed_out) {
                kill(r.pid, SIGKILL);
                r.timed_out = true;
            }
            if (!eof) {
                ++i;
                continue;
            }
            ::close(r.fd);
            int wstatus = 0;
            while (waitpid(r.pid, &wstatus, 0) < 0 && errno == EINTR) {
            }
            const ThumbJob& job = jobs[r.job];
            json result = json::parse(r.buffer, nullptr, false);
            if (r.timed_out) {
                result = json{{"status", "failed"},
                              {"error", fmt::format("timed out after {} s (--timeout)",
                                                    cfg.timeout_s)}};
            } else if (WIFSIGNALED(wstatus)) {
                result = json{{"status", "failed"},
                              {"error", fmt::format("worker crashed (signal {}: {})",
                                                    WTERMSIG(wstatus),
                                                    strsignal(WTERMSIG(wstatus)))}};
            } else if (result.is_discarded() || !result.is_object()) {
                result = json{{"status", "failed"},
                              {"error", "worker exited without a result"}};
            }
            if (!result.contains("seconds")) result["seconds"] = elapsed;
            finish_job(job, result);
            running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        }
    }
    if (report) std::fclose(report);
    progress.finish();

    const double total_s = std::chrono::duration<double>(Clock::now() - batch_start).count();
    if (!quiet)
        std::printf("%zu rendered, %zu skipped, %zu failed in %s\n", rendered, skipped, failed,
                    format_seconds(total_s).c_str());
    if (failed == 0) return exit_code::kOk;
    return rendered + skipped > 0 ? exit_code::kBatchPartial : exit_code::kError;
}

}  // namespace glint::apps
