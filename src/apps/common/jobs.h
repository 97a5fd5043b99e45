// Pieces shared by the batch subcommands (thumb, turntable, diff): terminal progress
// (one updating line on a TTY, plain lines otherwise, NO_COLOR, --quiet/--verbose),
// shard selection from the command line or a job scheduler's environment, and small
// RGBA8 image helpers (compositing, blitting into sheets, reading outputs back), the
// up-to-date test of resumable outputs, plus base64 for HTML reports.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "glint/film.h"
#include "glint/image.h"
#include "glint/image_io.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint::apps {

// Progress and messages on stderr. On a terminal the status line is redrawn in place
// (carriage return + erase-line); when stderr is not a terminal every finished item is
// one plain line, so logs stay readable. Colour (red "error") only on a terminal and
// only when NO_COLOR is unset (https://no-color.org).
class Progress {
public:
    Progress(const char* command, bool quiet, bool verbose);

    bool quiet() const { return quiet_; }
    bool verbose() const { return verbose_; }
    bool tty() const { return tty_; }

    // Total number of items; starts the clock for the ETA.
    void start(size_t total);
    // An item started (shown as the current file on the status line).
    void begin_item(const std::string& name);
    // An item finished: `line` is printed as a plain line when not on a terminal (and
    // not quiet), the status line is redrawn on a terminal.
    void end_item(const std::string& line);
    // Always printed (even with --quiet): "<command>: error: <message>".
    void error(const std::string& message);
    // Printed unless quiet: "<command>: warning: <message>" (only with --verbose for
    // per-item warnings; the caller decides).
    void warning(const std::string& message);
    // Printed unless quiet, as a plain line.
    void info(const std::string& message);
    // Erases the status line (call before the final summary).
    void finish();

private:
    void clear_line();
    void draw();

    std::string command_;
    bool quiet_ = false;
    bool verbose_ = false;
    bool tty_ = false;
    bool color_ = false;
    bool line_shown_ = false;
    size_t total_ = 0;
    size_t done_ = 0;
    std::string current_;
    std::chrono::steady_clock::time_point start_;
};

// "1.2 s", "3 min 04 s", "1 h 02 min".
std::string format_seconds(double seconds);

// Shard selection: `index` in [0, count). "I/N" or "auto"; auto reads, in order,
// SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN, so 1-based arrays work) with
// SLURM_ARRAY_TASK_COUNT; JOB_COMPLETION_INDEX (Kubernetes Indexed Job) with
// GLINT_SHARD_COUNT; GLINT_SHARD_INDEX with GLINT_SHARD_COUNT. Empty text: 0/1.
// False with `error` set on malformed text or missing/inconsistent variables.
struct Shard {
    uint64_t index = 0;
    uint64_t count = 1;
};
bool parse_shard(const std::string& text, Shard& shard, std::string& error);

// RGBA8 helpers (w * h * 4 bytes, row 0 at the top, straight alpha).
// Composites over an opaque sRGB grey (`grey` 0..255) in 8-bit, for sheets and triptychs
// where transparency would read as missing content.
std::vector<uint8_t> composite_over_grey(const std::vector<uint8_t>& rgba, uint8_t grey);
// Copies src (sw x sh) into dst (dw x dh) with its top-left corner at (x, y), clipped.
void blit_rgba(std::vector<uint8_t>& dst, int dw, int dh, const std::vector<uint8_t>& src,
               int sw, int sh, int x, int y);

// Standard base64 (RFC 4648, with padding) of a byte string.
std::string base64_encode(const std::string& bytes);

// Whole file as bytes; false when it cannot be read.
bool read_file_bytes(const std::string& path, std::string& out);

// Straight-alpha RGBA8 of an image as read: display-encoded values (8-bit PNG: v / 255)
// are quantised back exactly, linear ones (EXR, premultiplied) go through the tone mapper.
Result<std::vector<uint8_t>> image_rgba8(const FloatImage& img, const ImageFileInfo& info,
                                         const ToneMapOptions& tonemap);

// The glint:external_files text of an output made from an asset whose import read
// `files` (Scene::external_files): a JSON array of [sha256, uri] pairs in import order,
// "[]" for a self-contained asset.
std::string external_files_text(const std::vector<ExternalFile>& files);

// What an output's glint:external_files must say for the output to be up to date: the
// asset file's digest covers a .gltf's JSON, not the .bin and image files it refers to.
class ExternalFilesCheck {
public:
    // The asset is loaded (turntable): the recorded text must equal `text`.
    static ExternalFilesCheck expect(std::string text);
    // The asset is not loaded (thumb checks before importing it): each listed file, read
    // under the importer's rules from the folder of `asset_path` and with its per-file
    // limit `max_bytes` (ImportLimits::max_total_buffer_bytes), must still have its
    // recorded digest, and one recorded as unreadable must still be.
    static ExternalFilesCheck on_disk(std::string asset_path, uint64_t max_bytes);

    bool accepts(const std::string& recorded) const;

private:
    std::string expected_;
    std::string asset_path_;  // empty: compare with expected_
    uint64_t max_bytes_ = 0;
};

// Resumability of thumb and turntable outputs: the image at `path` when its text chunks
// glint:source_sha256 and glint:settings_sha256 equal the given digests and
// glint:external_files passes `externals` (an output this run would write again), else
// nothing (missing, unreadable, made from other inputs, or written without a record of
// its external files).
std::optional<FloatImage> read_if_up_to_date(const std::string& path,
                                             const std::string& source_sha256,
                                             const std::string& settings_sha256,
                                             const ExternalFilesCheck& externals,
                                             ImageFileInfo* info);

}  // namespace glint::apps
