// JPEG through libjpeg-turbo, from memory: scanlines go straight into the RGBA8 buffer
// (JCS_EXT_RGBA; CMYK converted in place). libjpeg's error_exit longjmps to the phase
// that called it; those phase functions hold only plain data across setjmp. Warnings
// (a truncated stream, corrupt entropy data) count as failures: libjpeg would otherwise
// hand back gray filler for the missing part.
#include <setjmp.h>

#include <cstdio>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include <cstring>

#include "io/codecs.h"
#include "io/pixel_buffer.h"

namespace glint {
namespace {

struct JpegErrors {
    jpeg_error_mgr manager;  // first member: libjpeg hands us a jpeg_error_mgr*
    jmp_buf jump;
    char message[JMSG_LENGTH_MAX] = {0};
    int warnings = 0;
};

void jpeg_error_to_jump(j_common_ptr cinfo) {
    auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
    (*cinfo->err->format_message)(cinfo, errors->message);
    longjmp(errors->jump, 1);
}

// Level -1 is a warning (corrupt data that libjpeg works around); levels >= 0 are trace
// messages. Keep the first warning's text; print nothing.
void jpeg_record_message(j_common_ptr cinfo, int level) {
    if (level >= 0) return;
    auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
    if (errors->warnings == 0) (*cinfo->err->format_message)(cinfo, errors->message);
    ++errors->warnings;
}

void jpeg_output_nothing(j_common_ptr) {}

struct JpegSession {
    jpeg_decompress_struct cinfo;
    JpegErrors errors;
    int created = 0;
    int cmyk = 0;
    int source_channels = 0;
};

// Phase 1: header, output colour space and scale, decompression start (output sizes
// known).
int jpeg_begin(JpegSession* s, const uint8_t* data, size_t size, int scale_denominator) {
    s->cinfo.err = jpeg_std_error(&s->errors.manager);
    s->errors.manager.error_exit = jpeg_error_to_jump;
    s->errors.manager.emit_message = jpeg_record_message;
    s->errors.manager.output_message = jpeg_output_nothing;
    if (setjmp(s->errors.jump)) return 0;
    jpeg_create_decompress(&s->cinfo);
    s->created = 1;
    jpeg_mem_src(&s->cinfo, data, static_cast<unsigned long>(size));
    jpeg_read_header(&s->cinfo, TRUE);
    switch (s->cinfo.jpeg_color_space) {
        case JCS_CMYK:
        case JCS_YCCK:
            s->cinfo.out_color_space = JCS_CMYK;
            s->cmyk = 1;
            s->source_channels = 3;  // converted to RGB, as OpenImageIO reported it
            break;
        case JCS_GRAYSCALE:
            s->cinfo.out_color_space = JCS_EXT_RGBA;
            s->source_channels = 1;
            break;
        default:
            s->cinfo.out_color_space = JCS_EXT_RGBA;
            s->source_channels = 3;
            break;
    }
    s->cinfo.scale_num = 1;
    s->cinfo.scale_denom = static_cast<unsigned int>(scale_denominator);
    jpeg_start_decompress(&s->cinfo);
    return 1;
}

// Scanlines decoded per block into the cache-sized scratch buffer.
constexpr JDIMENSION kJpegChunkRows = 16;

// Adobe-inverted CMYK (what Photoshop and libjpeg's CMYK files hold: 255 = no ink) to
// RGB: R = C' * K' / 255, rounded, in place over the same 4-byte pixels.
void cmyk_to_rgba_in_place(uint8_t* p, size_t pixel_count) {
    for (size_t i = 0; i < pixel_count; ++i, p += 4) {
        const unsigned k = p[3];
        p[0] = uint8_t((p[0] * k + 127) / 255);
        p[1] = uint8_t((p[1] * k + 127) / 255);
        p[2] = uint8_t((p[2] * k + 127) / 255);
        p[3] = 255;
    }
}

// Phase 2: blocks of scanlines into `scratch` (kJpegChunkRows rows of 4-byte pixels),
// converted from CMYK when needed and appended to `out` (capacity reserved), then the
// end of the stream.
int jpeg_read_appending(JpegSession* s, uint8_t* scratch, std::vector<uint8_t>* out) {
    if (setjmp(s->errors.jump)) return 0;
    const size_t row_bytes = size_t(s->cinfo.output_width) * 4;
    JSAMPROW rows[kJpegChunkRows];
    while (s->cinfo.output_scanline < s->cinfo.output_height) {
        JDIMENSION want = s->cinfo.output_height - s->cinfo.output_scanline;
        if (want > kJpegChunkRows) want = kJpegChunkRows;
        for (JDIMENSION i = 0; i < want; ++i) rows[i] = scratch + size_t(i) * row_bytes;
        JDIMENSION got = 0;
        while (got < want) {
            const JDIMENSION n = jpeg_read_scanlines(&s->cinfo, rows + got, want - got);
            if (n == 0) return 0;  // suspension cannot happen with a memory source
            got += n;
        }
        if (s->cmyk) cmyk_to_rgba_in_place(scratch, size_t(got) * s->cinfo.output_width);
        if (!append_within_capacity(*out, scratch, size_t(got) * row_bytes)) return 0;
    }
    jpeg_finish_decompress(&s->cinfo);
    return 1;
}

class JpegReader {
public:
    JpegReader() { std::memset(&session_.cinfo, 0, sizeof session_.cinfo); }
    ~JpegReader() {
        if (session_.created) jpeg_destroy_decompress(&session_.cinfo);
    }
    JpegReader(const JpegReader&) = delete;
    JpegReader& operator=(const JpegReader&) = delete;
    JpegSession* session() { return &session_; }

private:
    JpegSession session_;
};

}  // namespace

std::string decode_jpeg_rgba8(const uint8_t* data, size_t size, int expect_w, int expect_h,
                              Rgba8Image& out, int scale_denominator) {
    if (std::string problem = scale_denominator_problem("JPEG", scale_denominator);
        !problem.empty())
        return problem;
    JpegReader reader;
    JpegSession* s = reader.session();
    if (!jpeg_begin(s, data, size, scale_denominator))
        return std::string("corrupt image data: ") + s->errors.message;
    // The frame's own size first: at 1/8 up to eight widths give the same output.
    if (int64_t(s->cinfo.image_width) != expect_w || int64_t(s->cinfo.image_height) != expect_h)
        return "decoder reports " + std::to_string(s->cinfo.image_width) + "x" +
               std::to_string(s->cinfo.image_height) + " but the header declares " +
               std::to_string(expect_w) + "x" + std::to_string(expect_h);
    const JDIMENSION w = s->cinfo.output_width, h = s->cinfo.output_height;
    const int want_w = scaled_side(expect_w, scale_denominator);
    const int want_h = scaled_side(expect_h, scale_denominator);
    if (int64_t(w) != want_w || int64_t(h) != want_h)
        return "decoder reports " + std::to_string(w) + "x" + std::to_string(h) +
               " but the header declares " + std::to_string(expect_w) + "x" +
               std::to_string(expect_h) +
               (scale_denominator > 1 ? " (at 1/" + std::to_string(scale_denominator) + ": " +
                                            std::to_string(want_w) + "x" +
                                            std::to_string(want_h) + ")"
                                      : std::string());
    if (s->cinfo.output_components != 4) return "libjpeg did not produce 4-byte pixels";
    // Scanlines go through a small scratch block and are appended, so the big buffer is
    // written once (no zero fill first).
    std::vector<uint8_t> pixels;
    reserve_pixel_buffer(pixels, size_t(w) * size_t(h) * 4);
    std::vector<uint8_t> scratch(size_t(w) * 4 * kJpegChunkRows);
    if (!jpeg_read_appending(s, scratch.data(), &pixels))
        return std::string("truncated or corrupt image data: ") +
               (s->errors.message[0] ? s->errors.message : "libjpeg stopped early");
    if (s->errors.warnings > 0)
        return std::string("truncated or corrupt image data: ") + s->errors.message;
    if (pixels.size() != size_t(w) * size_t(h) * 4)
        return "libjpeg returned fewer scanlines than the image has";
    out.width = int(w);
    out.height = int(h);
    out.source_channels = s->source_channels;
    out.pixels = std::move(pixels);
    return "";
}

std::string read_jpeg_file(const uint8_t* data, size_t size, FloatImage& out,
                           ImageFileInfo& info) {
    // The header check is the decoder's own here: read_image has no declared size to
    // compare with, so take the frame header's.
    JpegReader probe;
    if (!jpeg_begin(probe.session(), data, size, 1))
        return std::string("corrupt image data: ") + probe.session()->errors.message;
    const int w = int(probe.session()->cinfo.output_width);
    const int h = int(probe.session()->cinfo.output_height);
    Rgba8Image rgba;
    const std::string problem = decode_jpeg_rgba8(data, size, w, h, rgba);
    if (!problem.empty()) return problem;
    const bool gray = rgba.source_channels == 1;
    rgba8_to_float_image(rgba, gray ? std::vector<std::string>{"Y"}
                                    : std::vector<std::string>{"R", "G", "B"},
                         "jpeg", out, info);
    return "";
}

}  // namespace glint
