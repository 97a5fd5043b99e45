// OpenEXR through its C++ API (OpenEXR 3.1): the float film writer (one FLOAT channel
// per FloatImage channel, ZIP, string attributes) and the reader behind read_image
// (first part, every channel converted to float, string attributes as metadata).
// OpenEXR reports errors with exceptions; they are caught here and become problem texts.
#include <Imath/ImathBox.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompressionAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <mutex>
#include <set>

#include "io/codecs.h"
#include "io/pixel_buffer.h"

namespace glint {
namespace {

// OpenEXR compresses and decompresses blocks of scanlines on its own thread pool, sized
// once, at the first EXR read or write, to the process's cap on parallel threads (TBB's
// max_allowed_parallelism: the cores, or --threads, see apps/common/thread_limit.h) and
// at most eight, which saturate ZIP on film-sized images. Under a cap of one thread the
// work stays on the calling thread (OpenEXR's 0 threads: no pool).
constexpr size_t kMaxExrThreads = 8;

int exr_threads() {
    static std::once_flag once;
    static int threads = 0;
    std::call_once(once, [] {
        const size_t cap =
            tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
        threads = cap <= 1 ? 0 : static_cast<int>(std::min(cap, kMaxExrThreads));
        if (threads > 0) Imf::setGlobalThreadCount(threads);
    });
    return threads;
}

// OpenImageIO's names for the compression methods, kept because callers compare them.
const char* compression_name(Imf::Compression c) {
    switch (c) {
        case Imf::NO_COMPRESSION: return "none";
        case Imf::RLE_COMPRESSION: return "rle";
        case Imf::ZIPS_COMPRESSION: return "zips";
        case Imf::ZIP_COMPRESSION: return "zip";
        case Imf::PIZ_COMPRESSION: return "piz";
        case Imf::PXR24_COMPRESSION: return "pxr24";
        case Imf::B44_COMPRESSION: return "b44";
        case Imf::B44A_COMPRESSION: return "b44a";
        case Imf::DWAA_COMPRESSION: return "dwaa";
        case Imf::DWAB_COMPRESSION: return "dwab";
        default: return "unknown";
    }
}

// read_image reads into one interleaved float buffer; 2^30 pixels (e.g. 32768^2) is far
// past any image glint reads and keeps a forged header from asking for terabytes.
constexpr uint64_t kMaxExrPixels = 1ull << 30;

}  // namespace

std::string write_exr_file(const std::string& path, const FloatImage& image,
                           const ImageMetadata& meta) {
    const std::set<std::string> unique(image.channels.begin(), image.channels.end());
    if (unique.size() != image.channels.size()) return "channel names are not unique";
    for (const std::string& name : image.channels)
        if (name.empty()) return "a channel has an empty name";
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const std::string& name : image.channels)
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        for (const auto& [key, value] : meta.entries)
            header.insert(key, Imf::StringAttribute(value));
        const size_t nc = image.channels.size();
        const size_t x_stride = sizeof(float) * nc;
        const size_t y_stride = x_stride * size_t(image.width);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < nc; ++c)
            frame.insert(image.channels[c],
                         Imf::Slice(Imf::FLOAT,
                                    reinterpret_cast<char*>(const_cast<float*>(
                                        image.data.data() + c)),
                                    x_stride, y_stride));
        Imf::OutputFile file(path.c_str(), header, exr_threads());
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
        return "";
    } catch (const std::exception& e) {
        return std::string("OpenEXR: ") + e.what();
    } catch (...) {
        return "OpenEXR: unknown failure";
    }
}

std::string read_exr_file(const std::string& path, FloatImage& out, ImageFileInfo& info) {
    try {
        Imf::MultiPartInputFile file(path.c_str(), exr_threads());
        Imf::InputPart part(file, 0);
        const Imf::Header& header = part.header();
        const Imath::Box2i window = header.dataWindow();
        const int64_t w = int64_t(window.max.x) - window.min.x + 1;
        const int64_t h = int64_t(window.max.y) - window.min.y + 1;
        if (w <= 0 || h <= 0) return "the data window is empty";
        if (uint64_t(w) * uint64_t(h) > kMaxExrPixels)
            return "the data window of " + std::to_string(w) + "x" + std::to_string(h) +
                   " exceeds the read limit of 2^30 pixels";
        // Channels in file order (alphabetical), bare R, G, B, A moved to the front the
        // way OpenImageIO orders them.
        std::vector<std::string> names;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
            if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
                return std::string("channel ") + it.name() +
                       " is subsampled, which glint does not read";
            names.push_back(it.name());
        }
        if (names.empty()) return "the file has no channels";
        std::vector<std::string> ordered;
        for (const char* first : {"R", "G", "B", "A"})
            if (std::find(names.begin(), names.end(), first) != names.end())
                ordered.push_back(first);
        for (const std::string& n : names)
            if (std::find(ordered.begin(), ordered.end(), n) == ordered.end())
                ordered.push_back(n);

        FloatImage image;
        image.width = int(w);
        image.height = int(h);
        image.channels = ordered;
        const size_t nc = ordered.size();
        resize_pixel_buffer(image.data, size_t(w) * size_t(h) * nc);
        const size_t x_stride = sizeof(float) * nc;
        const size_t y_stride = x_stride * size_t(w);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < nc; ++c)
            frame.insert(ordered[c], Imf::Slice::Make(Imf::FLOAT, image.data.data() + c,
                                                      window, x_stride, y_stride));
        part.setFrameBuffer(frame);
        part.readPixels(window.min.y, window.max.y);

        info = ImageFileInfo{};
        info.format = "openexr";
        info.bits_per_sample = 32;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
            if (it.channel().type == Imf::HALF) info.bits_per_sample = 16;
        info.float_data = true;
        info.display_encoded = false;
        info.color_space = "Linear";
        info.subimages = file.parts();
        info.metadata.set("compression", compression_name(header.compression()));
        for (auto it = header.begin(); it != header.end(); ++it) {
            const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
            if (text) info.metadata.set(it.name(), text->value());
        }
        out = std::move(image);
        return "";
    } catch (const std::exception& e) {
        return std::string("OpenEXR: ") + e.what();
    } catch (...) {
        return "OpenEXR: unknown failure";
    }
}

}  // namespace glint
