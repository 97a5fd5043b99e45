// Progress, shard selection and RGBA8 helpers for the batch subcommands; see jobs.h.
#include "common/jobs.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "glint/gltf_import.h"

namespace glint::apps {

namespace {

// Strict unsigned decimal parse of an environment value or a command-line field.
bool parse_u64(const std::string& text, uint64_t& out) {
    if (text.empty() || text.size() > 18) return false;
    uint64_t v = 0;
    for (char c : text) {
        if (c < '0' || c > '9') return false;
        v = v * 10 + static_cast<uint64_t>(c - '0');
    }
    out = v;
    return true;
}

const char* env(const char* name) {
    const char* v = std::getenv(name);
    return (v && *v) ? v : nullptr;
}

}  // namespace

Progress::Progress(const char* command, bool quiet, bool verbose)
    : command_(command), quiet_(quiet), verbose_(verbose) {
    tty_ = isatty(STDERR_FILENO) == 1;
    color_ = tty_ && env("NO_COLOR") == nullptr;
    start_ = std::chrono::steady_clock::now();
}

void Progress::start(size_t total) {
    total_ = total;
    done_ = 0;
    start_ = std::chrono::steady_clock::now();
}

void Progress::clear_line() {
    if (line_shown_) {
        std::fputs("\r\x1b[K", stderr);
        line_shown_ = false;
    }
}

void Progress::draw() {
    if (!tty_ || quiet_ || total_ == 0) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string eta = "--";
    if (done_ > 0 && done_ < total_)
        eta = format_seconds(elapsed / static_cast<double>(done_) *
                             static_cast<double>(total_ - done_));
    else if (done_ >= total_)
        eta = "0 s";
    std::string name = current_;
    // Keep the line within a classic 80-column terminal: the tail of the path matters.
    constexpr size_t kMaxName = 40;
    if (name.size() > kMaxName) name = "..." + name.substr(name.size() - (kMaxName - 3));
    const int percent = static_cast<int>(100.0 * static_cast<double>(done_) /
                                         static_cast<double>(total_));
    std::fprintf(stderr, "\r\x1b[K[%zu/%zu] %3d%%  ETA %s  %s", done_, total_, percent,
                 eta.c_str(), name.c_str());
    std::fflush(stderr);
    line_shown_ = true;
}

void Progress::begin_item(const std::string& name) {
    current_ = name;
    draw();
}

void Progress::end_item(const std::string& line) {
    ++done_;
    if (!tty_) {
        if (!quiet_ && !line.empty())
            std::fprintf(stderr, "%s: [%zu/%zu] %s\n", command_.c_str(), done_, total_,
                         line.c_str());
        return;
    }
    if (verbose_ && !quiet_ && !line.empty()) {
        clear_line();
        std::fprintf(stderr, "%s: [%zu/%zu] %s\n", command_.c_str(), done_, total_,
                     line.c_str());
    }
    draw();
}

void Progress::error(const std::string& message) {
    clear_line();
    if (color_)
        std::fprintf(stderr, "%s: \x1b[31merror\x1b[0m: %s\n", command_.c_str(),
                     message.c_str());
    else
        std::fprintf(stderr, "%s: error: %s\n", command_.c_str(), message.c_str());
    draw();
}

void Progress::warning(const std::string& message) {
    if (quiet_) return;
    clear_line();
    if (color_)
        std::fprintf(stderr, "%s: \x1b[33mwarning\x1b[0m: %s\n", command_.c_str(),
                     message.c_str());
    else
        std::fprintf(stderr, "%s: warning: %s\n", command_.c_str(), message.c_str());
    draw();
}

void Progress::info(const std::string& message) {
    if (quiet_) return;
    clear_line();
    std::fprintf(stderr, "%s: %s\n", command_.c_str(), message.c_str());
    draw();
}

void Progress::finish() {
    clear_line();
    std::fflush(stderr);
}

std::string format_seconds(double s) {
    if (!std::isfinite(s) || s < 0) s = 0;
    if (s < 60) return fmt::format("{:.1f} s", s);
    const auto total = static_cast<long long>(std::llround(s));
    if (total < 3600) return fmt::format("{} min {:02d} s", total / 60, static_cast<int>(total % 60));
    return fmt::format("{} h {:02d} min", total / 3600, static_cast<int>((total / 60) % 60));
}

bool parse_shard(const std::string& text, Shard& shard, std::string& error) {
    shard = Shard{};
    if (text.empty()) return true;
    uint64_t index = 0, count = 0;
    if (text == "auto") {
        const char* source = nullptr;
        if (const char* id = env("SLURM_ARRAY_TASK_ID")) {
            source = "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT";
            const char* n = env("SLURM_ARRAY_TASK_COUNT");
            uint64_t min = 0;
            if (const char* m = env("SLURM_ARRAY_TASK_MIN"); m && !parse_u64(m, min)) {
                error = "--shard auto: SLURM_ARRAY_TASK_MIN is not a number";
                return false;
            }
            if (!parse_u64(id, index) || !n || !parse_u64(n, count) || index < min) {
                error = "--shard auto: SLURM_ARRAY_TASK_ID needs a numeric "
                        "SLURM_ARRAY_TASK_COUNT (and SLURM_ARRAY_TASK_MIN <= the id)";
                return false;
            }
            index -= min;
        } else if (const char* k = env("JOB_COMPLETION_INDEX")) {
            source = "JOB_COMPLETION_INDEX/GLINT_SHARD_COUNT";
            const char* n = env("GLINT_SHARD_COUNT");
            if (!parse_u64(k, index) || !n || !parse_u64(n, count)) {
                error = "--shard auto: JOB_COMPLETION_INDEX needs GLINT_SHARD_COUNT (set it "
                        "to the Job's completions)";
                return false;
            }
        } else if (const char* g = env("GLINT_SHARD_INDEX")) {
            source = "GLINT_SHARD_INDEX/GLINT_SHARD_COUNT";
            const char* n = env("GLINT_SHARD_COUNT");
            if (!parse_u64(g, index) || !n || !parse_u64(n, count)) {
                error = "--shard auto: GLINT_SHARD_INDEX needs a numeric GLINT_SHARD_COUNT";
                return false;
            }
        } else {
            error = "--shard auto: none of SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX or "
                    "GLINT_SHARD_INDEX is set";
            return false;
        }
        if (count == 0 || index >= count) {
            error = fmt::format("--shard auto ({}): index {} is not below count {}", source,
                                index, count);
            return false;
        }
    } else {
        const size_t slash = text.find('/');
        if (slash == std::string::npos || !parse_u64(text.substr(0, slash), index) ||
            !parse_u64(text.substr(slash + 1), count) || count == 0 || index >= count) {
            error = "--shard expects I/N with 0 <= I < N (e.g. 0/4), or auto; got '" + text + "'";
            return false;
        }
    }
    shard.index = index;
    shard.count = count;
    return true;
}

std::vector<uint8_t> composite_over_grey(const std::vector<uint8_t>& rgba, uint8_t grey) {
    std::vector<uint8_t> out(rgba.size());
    for (size_t i = 0; i + 3 < rgba.size(); i += 4) {
        const unsigned a = rgba[i + 3];
        for (size_t c = 0; c < 3; ++c)
            out[i + c] = static_cast<uint8_t>((rgba[i + c] * a + grey * (255u - a) + 127u) / 255u);
        out[i + 3] = 255;
    }
    return out;
}

void blit_rgba(std::vector<uint8_t>& dst, int dw, int dh, const std::vector<uint8_t>& src,
               int sw, int sh, int x, int y) {
    for (int row = 0; row < sh; ++row) {
        const int ty = y + row;
        if (ty < 0 || ty >= dh) continue;
        for (int col = 0; col < sw; ++col) {
            const int tx = x + col;
            if (tx < 0 || tx >= dw) continue;
            const size_t s = (static_cast<size_t>(row) * static_cast<size_t>(sw) +
                              static_cast<size_t>(col)) * 4;
            const size_t d = (static_cast<size_t>(ty) * static_cast<size_t>(dw) +
                              static_cast<size_t>(tx)) * 4;
            std::copy(src.begin() + static_cast<std::ptrdiff_t>(s),
                      src.begin() + static_cast<std::ptrdiff_t>(s + 4),
                      dst.begin() + static_cast<std::ptrdiff_t>(d));
        }
    }
}

std::string base64_encode(const std::string& bytes) {
    static const char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (uint32_t(uint8_t(bytes[i])) << 16) |
                           (uint32_t(uint8_t(bytes[i + 1])) << 8) | uint32_t(uint8_t(bytes[i + 2]));
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += kAlphabet[v & 63];
    }
    if (i < bytes.size()) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

Result<std::vector<uint8_t>> image_rgba8(const FloatImage& img, const ImageFileInfo& info,
                                         const ToneMapOptions& tonemap) {
    if (!info.display_encoded) return tonemap_to_rgba8(img, tonemap);
    const int r = img.find_channel("R"), g = img.find_channel("G"), b = img.find_channel("B");
    const int a = img.find_channel("A");
    if (r < 0 || g < 0 || b < 0) return Error{"image has no R, G, B channels"};
    std::vector<uint8_t> out(static_cast<size_t>(img.width) * static_cast<size_t>(img.height) * 4);
    auto q = [](float v) {
        return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const size_t p = (static_cast<size_t>(y) * static_cast<size_t>(img.width) +
                              static_cast<size_t>(x)) * 4;
            out[p] = q(img.at(x, y, r));
            out[p + 1] = q(img.at(x, y, g));
            out[p + 2] = q(img.at(x, y, b));
            out[p + 3] = a >= 0 ? q(img.at(x, y, a)) : 255;
        }
    return out;
}

std::string external_files_text(const std::vector<ExternalFile>& files) {
    nlohmann::json list = nlohmann::json::array();
    for (const ExternalFile& f : files) list.push_back({f.sha256, f.uri});
    return list.dump();
}

ExternalFilesCheck ExternalFilesCheck::expect(std::string text) {
    ExternalFilesCheck c;
    c.expected_ = std::move(text);
    return c;
}

ExternalFilesCheck ExternalFilesCheck::on_disk(std::string asset_path, uint64_t max_bytes) {
    ExternalFilesCheck c;
    c.asset_path_ = std::move(asset_path);
    c.max_bytes_ = max_bytes;
    return c;
}

bool ExternalFilesCheck::accepts(const std::string& recorded) const {
    if (asset_path_.empty()) return recorded == expected_;
    // The record comes from a file on disk, so it is parsed as untrusted text: at most
    // 1 MiB, values nested deeper than [[sha, uri]] discarded while parsing (bounded
    // memory), and every uri read under the importer's containment rules with the
    // importer's own per-file limit, so a file comes out unreadable here exactly when
    // the import could not read it either (recorded as ""). Each distinct uri is read
    // once.
    constexpr size_t kMaxRecordBytes = 1u << 20;
    if (recorded.size() > kMaxRecordBytes) return false;
    const nlohmann::json::parser_callback_t shallow =
        [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) { return depth <= 2; };
    const nlohmann::json list = nlohmann::json::parse(recorded, shallow, false);
    if (!list.is_array()) return false;
    std::set<std::string> seen;
    for (const nlohmann::json& entry : list) {
        if (!entry.is_array() || entry.size() != 2 || !entry[0].is_string() ||
            !entry[1].is_string())
            return false;
        const std::string& sha = entry[0].get_ref<const std::string&>();
        const std::string& uri = entry[1].get_ref<const std::string&>();
        if (!seen.insert(uri).second) continue;
        Result<std::string> now = external_file_sha256(asset_path_, uri, max_bytes_);
        if (now ? *now != sha : !sha.empty()) return false;
    }
    return true;
}

std::optional<FloatImage> read_if_up_to_date(const std::string& path,
                                             const std::string& source_sha256,
                                             const std::string& settings_sha256,
                                             const ExternalFilesCheck& externals,
                                             ImageFileInfo* info) {
    std::error_code ec;
    if (source_sha256.empty() || !std::filesystem::exists(path, ec)) return std::nullopt;
    ImageFileInfo local;
    ImageFileInfo& i = info ? *info : local;
    Result<FloatImage> old = read_image(path, &i);
    const std::string* src = i.metadata.find("glint:source_sha256");
    const std::string* set = i.metadata.find("glint:settings_sha256");
    const std::string* ext = i.metadata.find("glint:external_files");
    if (!old || !src || !set || !ext || *src != source_sha256 || *set != settings_sha256 ||
        !externals.accepts(*ext))
        return std::nullopt;
    return std::move(*old);
}

bool read_file_bytes(const std::string& path, std::string& out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    out = ss.str();
    return !in.bad();
}

}  // namespace glint::apps
