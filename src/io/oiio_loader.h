// Finds and loads glint's optional OpenImageIO module (libglint_oiio.so) the first time a
// file needs it, so ordinary runs never pay OpenImageIO's start-up cost (it pulls in
// hundreds of shared libraries). Used by image_files.cpp only.
#pragma once

#include <string>
#include <vector>

#include "io/oiio_module/oiio_module_api.h"

namespace glint {

// The module's function table, loaded once per process (thread-safe). On failure returns
// nullptr and sets `error` to a message naming the module file, every place looked in
// and `purpose` (what needed it, e.g. "reading scan.tif (not PNG, JPEG, WebP, EXR or
// HDR)"). Lookup order: $GLINT_OIIO_MODULE, the directory of the running executable,
// the build tree, the install library directory.
const GlintOiioApi* load_oiio_module(const std::string& purpose, std::string& error);

// The places load_oiio_module() tries, in order (for tests and messages).
std::vector<std::string> oiio_module_candidates();

// One uncached attempt over `candidates`: the first that exists, dlopen()s and exports a
// table of our ABI version wins. On failure returns nullptr and sets `failure` to a text
// naming the module file and every candidate with its reason.
const GlintOiioApi* load_oiio_module_from(const std::vector<std::string>& candidates,
                                          std::string& failure);

}  // namespace glint
