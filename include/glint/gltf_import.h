// The glTF 2.0 importer: reads .gltf (with external or data: resources) and .glb into
// glint's Scene. Every read is bounds-checked; problems become Diagnostics warnings in
// glint's message format ("<asset>: <json path>: <problem>; <consequence>") or, when the
// asset cannot be used at all, a Result error.
#pragma once

#include <cstdint>
#include <string>

#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

// Resource limits, checked before memory is committed. Defaults suit a thumbnail
// service on a machine with a few GiB per worker.
struct ImportLimits {
    uint64_t max_file_bytes = 1ull << 30;          // the .gltf/.glb itself: 1 GiB
    uint64_t max_total_buffer_bytes = 2ull << 30;  // all buffers together: 2 GiB
    uint64_t max_triangles = 50'000'000;           // over all primitives
    uint64_t max_texture_pixels = 8192ull * 8192;  // per image, from its header
    uint64_t max_total_texture_pixels = 512ull << 20;  // all images together
    int max_json_depth = 64;                       // nesting of JSON arrays/objects
};

struct ImportOptions {
    ImportLimits limits;
    // Read image bytes (files, data: URIs, bufferViews) into Image::encoded. Decoding
    // into pixels is a separate step: decode_images() in image_io.h.
    bool load_images = true;
    // Record every file read through a uri, with its SHA-256, in Scene::external_files,
    // so that a saved output can later tell whether its inputs changed (thumb and
    // turntable resume). Off by default: hashing costs ~3.5 ms per MB (0.6 ms with the
    // x86 SHA extensions, core/sha256.h).
    bool hash_external_files = false;
};

// Imports the asset at `path`. On success the Scene is complete and self-consistent:
// every index it holds is in range, every vertex attribute has positions.size() entries,
// every index value is below the vertex count, every float is finite. Problems that
// leave part of the asset usable are warnings in `diagnostics`; the error is returned
// only when nothing sensible can be rendered (unreadable file, bad GLB container,
// invalid JSON, unsupported extensionsRequired, a limit exceeded).
Result<Scene> import_gltf(const std::string& path, const ImportOptions& options,
                          Diagnostics& diagnostics);

// The SHA-256 (lower-case hex) of the file that `uri`, written in the asset at
// `asset_path`, refers to, read under the importer's own rules: a relative path that
// stays inside the asset's folder, a regular file of at most `max_bytes`. The same
// digest import_gltf records in ExternalFile::sha256. Error: the uri is refused or the
// file cannot be read (the message names the uri). `bytes_read` (optional) receives the
// file's size.
Result<std::string> external_file_sha256(const std::string& asset_path, const std::string& uri,
                                         uint64_t max_bytes, uint64_t* bytes_read = nullptr);

// Triangles the scene `scene_index` draws at rest: every node instance and GPU instance
// counted, degenerate triangles included; with skip_hidden, not those of nodes that
// KHR_node_visibility hides at rest.
uint64_t count_scene_triangles(const Scene& scene, int32_t scene_index, bool skip_hidden = false);

}  // namespace glint
