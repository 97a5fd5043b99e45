/* The plain-C interface between glint and its optional OpenImageIO module
 * (libglint_oiio.so), which glint dlopen()s only to read a format it has no native
 * codec for (TIFF, PNM, BMP, GIF, ...) or to write an animated GIF. Only plain data
 * crosses it, so the module needs no glint symbol and glint links no OpenImageIO. */
#ifndef GLINT_IO_OIIO_MODULE_API_H
#define GLINT_IO_OIIO_MODULE_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever GlintOiioApi or GlintOiioImage change layout or meaning. */
#define GLINT_OIIO_ABI_VERSION 1u
/* The one exported symbol: const GlintOiioApi* glint_oiio_module(void). */
#define GLINT_OIIO_ENTRY_NAME "glint_oiio_module"

/* Called once by read_image with the image's size: returns a buffer of
 * width * height * channels floats owned by the caller (interleaved, row 0 at the
 * top), or NULL when it cannot provide one (the read then fails). */
typedef float* (*GlintOiioPixelSink)(void* context, int width, int height, int channels);

/* What read_image found besides the pixels. Strings are module-allocated,
 * NUL-terminated; release the whole struct with free_image. */
typedef struct GlintOiioImage {
    int width;
    int height;
    int channels;
    char** channel_names;     /* `channels` entries */
    char* format_name;        /* OpenImageIO's format name: "tiff", "gif", ... */
    int bits_per_sample;      /* as stored */
    int float_data;           /* 1 when stored as half/float */
    char* color_space;        /* may be an empty string */
    int metadata_count;
    char** metadata_keys;     /* every string attribute, in OpenImageIO's order */
    char** metadata_values;
    int subimages;            /* frames of an animation, at least 1 */
} GlintOiioImage;

typedef struct GlintOiioApi {
    uint32_t abi_version;     /* GLINT_OIIO_ABI_VERSION of the module */
    uint32_t struct_size;     /* sizeof(GlintOiioApi) of the module */
    const char* library;      /* "OpenImageIO <version>" the module was built with */

    /* Reads the first subimage of `path` as float (stored values, straight alpha where
     * the format stores it so). Returns NULL on success with `*out` filled, or an
     * error text to release with free_text (then `*out` holds nothing to free). */
    char* (*read_image)(const char* path, void* sink_context, GlintOiioPixelSink sink,
                        GlintOiioImage* out);
    void (*free_image)(GlintOiioImage* image);

    /* Writes `frame_count` RGBA8 frames of w x h as a GIF looping forever at
     * fps_milli / 1000 frames per second to exactly `path`, with the given string
     * attributes. Returns NULL on success or an error text (free_text). */
    char* (*write_gif)(const char* path, const uint8_t* const* frames, int frame_count,
                       int w, int h, int fps_milli, const char* const* keys,
                       const char* const* values, int metadata_count);
    void (*free_text)(char* text);
} GlintOiioApi;

typedef const GlintOiioApi* (*GlintOiioEntry)(void);

#ifdef __cplusplus
}
#endif

#endif
