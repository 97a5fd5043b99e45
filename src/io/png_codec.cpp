// PNG through libpng, from and to memory: texture decode straight to RGBA8, read_image's
// as-stored decode (8/16-bit, palette expanded) and the deterministic RGBA8 encoder.
// libpng reports errors by longjmp, so each call into it sits in a small C-style
// function whose frame holds only plain data (no C++ object lives across setjmp).
#include <png.h>

#include <cstdio>
#include <cstring>
#include <new>

#include "io/codecs.h"
#include "io/pixel_buffer.h"

namespace glint {
namespace {

// --- Shared session state: plain data only, it is alive across setjmp/longjmp --------

struct PngReadSession {
    png_structp png = nullptr;
    png_infop info = nullptr;
    png_infop end_info = nullptr;
    const uint8_t* data = nullptr;
    size_t size = 0;
    size_t pos = 0;
    char message[256] = {0};
};

// What the first phase learnt about the file and the transformed rows.
struct PngLayout {
    uint32_t width = 0;
    uint32_t height = 0;
    int source_channels = 0;
    int bit_depth = 0;      // of the output rows: 8 or 16
    int channels = 0;       // of the output rows: 1-4
    size_t rowbytes = 0;
    bool interlaced = false;
};

void store_message(char* dst, size_t cap, const char* text) {
    std::snprintf(dst, cap, "%s", text ? text : "unknown libpng error");
}

void png_error_to_session(png_structp png, png_const_charp message) {
    auto* session = static_cast<PngReadSession*>(png_get_error_ptr(png));
    store_message(session->message, sizeof session->message, message);
    png_longjmp(png, 1);
}

// Warnings (an sRGB profile libpng dislikes, a bad ancillary CRC) do not affect pixels.
void png_ignore_warning(png_structp, png_const_charp) {}

void png_read_memory(png_structp png, png_bytep out, size_t count) {
    auto* session = static_cast<PngReadSession*>(png_get_io_ptr(png));
    if (count > session->size - session->pos) png_error(png, "PNG data ends early");
    std::memcpy(out, session->data + session->pos, count);
    session->pos += count;
}

enum class PngMode { Rgba8, AsStored };

// Phase 1: signature, chunks up to the image data, transforms, output layout.
// Returns 0 on a libpng error (message in the session).
int png_read_layout(PngReadSession* s, PngMode mode, PngLayout* layout) {
    if (setjmp(png_jmpbuf(s->png))) return 0;
    png_set_read_fn(s->png, s, png_read_memory);
    png_read_info(s->png, s->info);
    png_uint_32 w = 0, h = 0;
    int depth = 0, color = 0, interlace = 0;
    png_get_IHDR(s->png, s->info, &w, &h, &depth, &color, &interlace, nullptr, nullptr);
    const bool trns = png_get_valid(s->png, s->info, PNG_INFO_tRNS) != 0;
    const bool gray = (color & PNG_COLOR_MASK_COLOR) == 0;
    const bool alpha = (color & PNG_COLOR_MASK_ALPHA) != 0;
    layout->source_channels = (gray ? 1 : 3) + ((alpha || trns) ? 1 : 0);

    // Expand palette, low-bit gray and tRNS in both modes (libpng applies transforms in
    // its own fixed order, whatever the order of these calls).
    if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s->png);
    if (gray && depth < 8) png_set_expand_gray_1_2_4_to_8(s->png);
    if (trns) png_set_tRNS_to_alpha(s->png);
    if (mode == PngMode::Rgba8) {
        // libpng's accurate reduction: round(v * 255 / 65535), exhaustively tested.
        if (depth == 16) png_set_scale_16(s->png);
        if (gray) png_set_gray_to_rgb(s->png);
        if (!alpha && !trns) png_set_add_alpha(s->png, 0xff, PNG_FILLER_AFTER);
    } else if (depth == 16) {
        // PNG stores 16-bit samples big-endian; the caller reads host-order uint16.
        const uint16_t probe = 1;
        uint8_t first = 0;
        std::memcpy(&first, &probe, 1);
        if (first == 1) png_set_swap(s->png);
    }
    png_set_interlace_handling(s->png);
    png_read_update_info(s->png, s->info);
    layout->width = w;
    layout->height = h;
    layout->bit_depth = png_get_bit_depth(s->png, s->info);
    layout->channels = png_get_channels(s->png, s->info);
    layout->rowbytes = png_get_rowbytes(s->png, s->info);
    layout->interlaced = interlace != PNG_INTERLACE_NONE;
    return 1;
}

// Phase 2, interlaced: every Adam7 pass into the full image, then the chunks after the
// data up to IEND, so a file cut after its image data is still reported.
int png_read_interlaced(PngReadSession* s, png_bytepp rows) {
    if (setjmp(png_jmpbuf(s->png))) return 0;
    png_read_image(s->png, rows);
    png_read_end(s->png, s->end_info);
    return 1;
}

// Rows decoded per png_read_rows call into the cache-sized scratch block.
constexpr uint32_t kPngChunkRows = 16;

// Phase 2, progressive rows: blocks of rows into `scratch` (kPngChunkRows * rowbytes),
// appended to `out` (capacity reserved), then the chunks up to IEND.
// With a `reducer` (RGBA8 rows only) the rows go to it instead of to `out`.
int png_read_appending(PngReadSession* s, const PngLayout* layout, png_bytep scratch,
                       std::vector<uint8_t>* out, Rgba8BoxReducer* reducer) {
    if (setjmp(png_jmpbuf(s->png))) return 0;
    png_bytep rows[kPngChunkRows];
    for (uint32_t y = 0; y < layout->height; y += kPngChunkRows) {
        const uint32_t n = layout->height - y < kPngChunkRows ? layout->height - y : kPngChunkRows;
        for (uint32_t i = 0; i < n; ++i) rows[i] = scratch + size_t(i) * layout->rowbytes;
        png_read_rows(s->png, rows, nullptr, n);
        const bool kept = reducer ? reducer->add_rows(scratch, n)
                                  : append_within_capacity(*out, scratch,
                                                           size_t(n) * layout->rowbytes);
        if (!kept) png_error(s->png, "decoded rows exceed the image size");
    }
    png_read_end(s->png, s->end_info);
    return 1;
}

// Owns the libpng structures of one decode.
class PngReader {
public:
    PngReader(const uint8_t* data, size_t size) {
        session_.data = data;
        session_.size = size;
        session_.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &session_,
                                              png_error_to_session, png_ignore_warning);
        if (session_.png) {
            session_.info = png_create_info_struct(session_.png);
            session_.end_info = png_create_info_struct(session_.png);
        }
    }
    ~PngReader() {
        if (session_.png)
            png_destroy_read_struct(&session_.png, &session_.info, &session_.end_info);
    }
    PngReader(const PngReader&) = delete;
    PngReader& operator=(const PngReader&) = delete;

    bool created() const { return session_.png && session_.info && session_.end_info; }
    PngReadSession* session() { return &session_; }
    std::string message() const { return session_.message; }

private:
    PngReadSession session_;
};

// Reads a whole PNG into `pixels` (rowbytes * height bytes) in the given mode. In RGBA8
// mode a `*factor` above 1 box-reduces an image without alpha by that factor (the rows
// are averaged as they are decoded, so the full-size image never exists unless it is
// interlaced); `*factor` is set to 1 when the image keeps its size (it has alpha: colour
// averaged with transparent texels would bleed into the edges).
std::string png_decode(PngMode mode, PngReader& reader, PngLayout& layout,
                       std::vector<uint8_t>& pixels, int* factor) {
    if (!reader.created()) return "libpng could not allocate its decoder";
    if (!png_read_layout(reader.session(), mode, &layout))
        return "corrupt image data: " + reader.message();
    const bool opaque = layout.source_channels == 1 || layout.source_channels == 3;
    if (mode != PngMode::Rgba8 || !opaque || layout.rowbytes != size_t(layout.width) * 4)
        *factor = 1;
    const size_t total = layout.rowbytes * layout.height;
    if (layout.interlaced) {
        // Adam7 revisits every row on each pass, so it needs the whole image at once.
        resize_pixel_buffer(pixels, total);
        std::vector<png_bytep> rows(layout.height);
        for (size_t y = 0; y < rows.size(); ++y) rows[y] = pixels.data() + y * layout.rowbytes;
        if (!png_read_interlaced(reader.session(), rows.data()))
            return "truncated or corrupt image data: " + reader.message();
        if (*factor > 1) {
            std::vector<uint8_t> reduced;
            Rgba8BoxReducer reducer(layout.width, layout.height, *factor, &reduced);
            if (!reducer.add_rows(pixels.data(), layout.height) || !reducer.complete())
                return "libpng returned fewer rows than the image has";
            pixels = std::move(reduced);
        }
        return "";
    }
    // Rows are decoded into a small scratch block and appended (or averaged), so the
    // big buffer is written once (no zero fill first).
    std::vector<uint8_t> scratch(layout.rowbytes * kPngChunkRows);
    if (*factor > 1) {
        Rgba8BoxReducer reducer(layout.width, layout.height, *factor, &pixels);
        if (!png_read_appending(reader.session(), &layout, scratch.data(), &pixels, &reducer))
            return "truncated or corrupt image data: " + reader.message();
        if (!reducer.complete()) return "libpng returned fewer rows than the image has";
        return "";
    }
    pixels.clear();
    reserve_pixel_buffer(pixels, total);
    if (!png_read_appending(reader.session(), &layout, scratch.data(), &pixels, nullptr))
        return "truncated or corrupt image data: " + reader.message();
    if (pixels.size() != total) return "libpng returned fewer rows than the image has";
    return "";
}

// --- Encoder --------------------------------------------------------------------------

struct PngWriteSession {
    png_structp png = nullptr;
    png_infop info = nullptr;
    std::vector<uint8_t>* out = nullptr;
    char message[256] = {0};
};

void png_write_error(png_structp png, png_const_charp message) {
    auto* session = static_cast<PngWriteSession*>(png_get_error_ptr(png));
    store_message(session->message, sizeof session->message, message);
    png_longjmp(png, 1);
}

// Appends without letting an exception cross libpng's C frames.
bool append_bytes(std::vector<uint8_t>& out, const uint8_t* data, size_t count) noexcept {
    try {
        out.insert(out.end(), data, data + count);
        return true;
    } catch (...) {
        return false;
    }
}

void png_write_memory(png_structp png, png_bytep data, size_t count) {
    auto* session = static_cast<PngWriteSession*>(png_get_io_ptr(png));
    if (!append_bytes(*session->out, data, count)) png_error(png, "out of memory");
}

void png_flush_nothing(png_structp) {}

// zlib level 1, libpng's default adaptive row filters, no tIME chunk: the same pixels
// and text always give the same bytes. Level 1 rather than zlib's default 6: on a
// 512 x 512 DamagedHelmet render the whole write phase (tone mapping included) takes
// 22 ms instead of 49 ms, and the file is 1% larger (284.7 KB against 281.6 KB); the
// filters do most of the work on rendered images, the deeper match search little.
constexpr int kPngCompressionLevel = 1;

int png_write_all(PngWriteSession* s, const uint8_t* rgba, int w, int h, png_textp text,
                  int text_count) {
    if (setjmp(png_jmpbuf(s->png))) return 0;
    png_set_write_fn(s->png, s, png_write_memory, png_flush_nothing);
    png_set_IHDR(s->png, s->info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(s->png, kPngCompressionLevel);
    // The values are sRGB-encoded (write_png's contract): say so with an sRGB chunk.
    png_set_sRGB(s->png, s->info, PNG_sRGB_INTENT_PERCEPTUAL);
    if (text_count > 0) png_set_text(s->png, s->info, text, text_count);
    png_write_info(s->png, s->info);
    const size_t stride = size_t(w) * 4;
    for (int y = 0; y < h; ++y)
        png_write_row(s->png, const_cast<png_bytep>(rgba + size_t(y) * stride));
    png_write_end(s->png, s->info);
    return 1;
}

}  // namespace

std::string decode_png_rgba8(const uint8_t* data, size_t size, int expect_w, int expect_h,
                             Rgba8Image& out, int scale_denominator) {
    if (std::string problem = scale_denominator_problem("PNG", scale_denominator);
        !problem.empty())
        return problem;
    PngReader reader(data, size);
    PngLayout layout;
    std::vector<uint8_t> pixels;
    int factor = scale_denominator;
    const std::string problem = png_decode(PngMode::Rgba8, reader, layout, pixels, &factor);
    if (!problem.empty()) return problem;
    if (int64_t(layout.width) != expect_w || int64_t(layout.height) != expect_h)
        return "decoder reports " + std::to_string(layout.width) + "x" +
               std::to_string(layout.height) + " but the header declares " +
               std::to_string(expect_w) + "x" + std::to_string(expect_h);
    if (layout.channels != 4 || layout.bit_depth != 8 ||
        layout.rowbytes != size_t(layout.width) * 4)
        return "libpng did not produce 8-bit RGBA rows";
    out.width = scaled_side(int(layout.width), factor);
    out.height = scaled_side(int(layout.height), factor);
    out.source_channels = layout.source_channels;
    out.pixels = std::move(pixels);
    return "";
}

std::string read_png_file(const uint8_t* data, size_t size, FloatImage& out,
                          ImageFileInfo& info) {
    PngReader reader(data, size);
    PngLayout layout;
    std::vector<uint8_t> pixels;
    int factor = 1;
    const std::string problem =
        png_decode(PngMode::AsStored, reader, layout, pixels, &factor);
    if (!problem.empty()) return problem;
    static const std::vector<std::vector<std::string>> kNames = {
        {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
    if (layout.channels < 1 || layout.channels > 4) return "unexpected PNG channel count";
    FloatImage image;
    image.width = int(layout.width);
    image.height = int(layout.height);
    image.channels = kNames[size_t(layout.channels - 1)];
    const size_t per_row = size_t(layout.width) * size_t(layout.channels);
    image.data.resize(per_row * layout.height);
    for (size_t y = 0; y < layout.height; ++y) {
        const uint8_t* row = pixels.data() + y * layout.rowbytes;
        float* dst = image.data.data() + y * per_row;
        if (layout.bit_depth == 16) {
            for (size_t i = 0; i < per_row; ++i) {
                uint16_t v = 0;
                std::memcpy(&v, row + 2 * i, 2);
                dst[i] = float(v) / 65535.0f;
            }
        } else {
            for (size_t i = 0; i < per_row; ++i) dst[i] = float(row[i]) / 255.0f;
        }
    }
    info = ImageFileInfo{};
    info.format = "png";
    info.bits_per_sample = layout.bit_depth;
    info.float_data = false;
    info.display_encoded = true;
    info.color_space = "sRGB";
    // Text chunks before and after the image data (tEXt, zTXt, iTXt alike).
    PngReadSession* s = reader.session();
    for (png_infop where : {s->info, s->end_info}) {
        png_textp text = nullptr;
        int count = 0;
        png_get_text(s->png, where, &text, &count);
        for (int i = 0; i < count; ++i)
            info.metadata.set(text[i].key ? text[i].key : "",
                              text[i].text ? std::string(text[i].text,
                                                         text[i].text_length
                                                             ? text[i].text_length
                                                             : text[i].itxt_length)
                                           : std::string());
    }
    out = std::move(image);
    return "";
}

std::string encode_png_rgba8(const uint8_t* rgba, int w, int h, const ImageMetadata& meta,
                             std::vector<uint8_t>& out) {
    out.clear();
    PngWriteSession session;
    session.out = &out;
    session.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &session, png_write_error,
                                          png_ignore_warning);
    if (!session.png) return "libpng could not allocate its encoder";
    session.info = png_create_info_struct(session.png);
    if (!session.info) {
        png_destroy_write_struct(&session.png, nullptr);
        return "libpng could not allocate its encoder";
    }
    std::vector<png_text> text(meta.entries.size());
    for (size_t i = 0; i < text.size(); ++i) {
        std::memset(&text[i], 0, sizeof(png_text));
        text[i].compression = PNG_TEXT_COMPRESSION_NONE;
        text[i].key = const_cast<png_charp>(meta.entries[i].first.c_str());
        text[i].text = const_cast<png_charp>(meta.entries[i].second.c_str());
        text[i].text_length = meta.entries[i].second.size();
    }
    const int ok = png_write_all(&session, rgba, w, h, text.data(), int(text.size()));
    png_destroy_write_struct(&session.png, &session.info);
    if (!ok) return std::string("libpng: ") + session.message;
    return "";
}

}  // namespace glint
