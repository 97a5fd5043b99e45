// Command-line pieces shared by the subcommands that load, pose and render an asset:
// option registration (posing, rendering, output), loading + posing, and writing the
// EXR/PNG outputs with metadata.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "glint/film.h"
#include "glint/gltf_import.h"
#include "glint/image.h"
#include "glint/image_io.h"
#include "glint/pose.h"
#include "glint/render.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint::apps {

// --animation, --time, --loop, --scene, --variant
struct PoseArgs {
    std::string animation;  // index, name or "none"; empty: the first animation
    double time_s = 0.0;
    bool loop = false;
    int scene = -1;
    std::string variant;    // KHR_materials_variants index or name; empty: the defaults
};
void add_pose_options(CLI::App& app, PoseArgs& args);

// Wall time of each loading phase, for `--stats`.
struct LoadTimings {
    double import_s = 0.0;  // read + parse + resolve buffers and images (encoded)
    double decode_s = 0.0;  // texture decode
    double pose_s = 0.0;    // animation, skinning and morph targets at the chosen time
    double hash_s = 0.0;    // waiting for the SHA-256 of the asset file (output metadata),
                            // which is computed while the textures decode
};

struct LoadedAsset {
    Scene scene;
    Pose pose;
    std::string sha256;  // of the asset file itself
    LoadTimings timings;
};

// What a caller may add to load_posed_asset.
struct AssetLoadExtras {
    // ImageDecodeOptions::min_texture_side (thumb: JPEG textures and PNG and WebP ones
    // without alpha decoded at reduced size); 0: full size.
    uint32_t min_texture_side = 0;
    // The file's SHA-256 when the caller already has it (thumb hashes first, to skip
    // up-to-date outputs): then it is not hashed again.
    std::string sha256;
};

// Imports `file` under `import` (its limits also bound the texture decode, e.g. thumb
// --max-memory; with load_images the images are decoded), resolves the animation and
// poses it. Errors are complete messages ("file: problem"). `failure_exit` (optional)
// receives the exit status for a failure: kUsage for a --time, --scene or --animation
// the asset cannot take, kError for everything else.
Result<LoadedAsset> load_posed_asset(const std::string& file, const PoseArgs& args,
                                     const ImportOptions& import, Diagnostics& diagnostics,
                                     int* failure_exit = nullptr,
                                     const AssetLoadExtras& extras = {});

// Rendering options shared by render, thumb, turntable and diff.
struct RenderArgs {
    uint32_t spp = 64;
    uint32_t seed = 0;
    int max_bounces = 8;
    int threads = 0;
    std::string env;            // file
    std::string env_color;      // "R,G,B"
    float env_rotation_deg = 0.0f;
    float env_intensity = 1.0f;
    std::string background = "transparent";  // transparent | env | R,G,B
    std::string tonemap = "neutral";
    float exposure_ev = 0.0f;
    float noise_threshold = 0.0f;
    float time_budget_s = 0.0f;
};
void add_render_options(CLI::App& app, RenderArgs& args, uint32_t default_spp);
// The options of `args` that change a tone-mapped image, as one canonical text (threads
// are left out: they never change it), for the settings digests that make thumb and
// turntable resumable. `env_sha` is the environment file's SHA-256 (empty without one).
std::string canonical_render_args(const RenderArgs& args, const std::string& env_sha);
// The SHA-256 of args.env, the environment file (empty text without one).
Result<std::string> environment_sha256(const RenderArgs& args);

// Environment image storage that must outlive the RenderSettings pointing at it.
struct EnvironmentHolder {
    FloatImage image;
};

// Fills the lighting, sampling and threading parts of `settings` from `args` (reading
// the --env file into `holder`). Error: unreadable map or malformed colour.
Status apply_render_args(const RenderArgs& args, RenderSettings& settings,
                         EnvironmentHolder& holder);

// Tone-mapping options from --tonemap/--exposure/--background. Error on bad values.
Result<ToneMapOptions> make_tonemap_options(const RenderArgs& args);

// Writes `result` to `path`: .exr (linear layers + metadata) or .png (tone-mapped
// sRGB + alpha). Error for other extensions or write failures.
Status write_render_output(const std::string& path, const RenderResult& result,
                           const ToneMapOptions& tonemap, const ImageMetadata& meta);

// glint:* metadata describing a render (version, spp, seed, camera, environment, source).
ImageMetadata render_metadata(const RenderSettings& settings, const RenderResult& result,
                              const std::string& source_sha256);

// Parses "x,y,z" into a vec3; false on malformed input.
bool parse_vec3(const std::string& text, vec3& out);

void print_warnings(const char* command, const Diagnostics& diagnostics);

}  // namespace glint::apps
