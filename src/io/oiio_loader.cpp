// dlopen() of libglint_oiio.so on first use. The candidates come from the environment,
// /proc/self/exe and two CMake compile definitions (GLINT_OIIO_MODULE_BUILD_PATH,
// GLINT_OIIO_MODULE_INSTALL_PATH); the first that loads and speaks our ABI wins. The
// handle is never closed: OpenImageIO keeps global state until the process exits.
#include "io/oiio_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "glint/build_info.h"

#ifndef GLINT_OIIO_MODULE_FILE
#define GLINT_OIIO_MODULE_FILE "libglint_oiio.so"
#endif

namespace glint {

std::vector<std::string> oiio_module_candidates() {
    std::vector<std::string> out;
    if (const char* env = std::getenv("GLINT_OIIO_MODULE"); env && *env) out.push_back(env);
    if (const std::string dir = executable_directory(); !dir.empty())
        out.push_back(dir + "/" GLINT_OIIO_MODULE_FILE);
#ifdef GLINT_OIIO_MODULE_BUILD_PATH
    out.push_back(GLINT_OIIO_MODULE_BUILD_PATH);
#endif
#ifdef GLINT_OIIO_MODULE_INSTALL_PATH
    out.push_back(GLINT_OIIO_MODULE_INSTALL_PATH);
#endif
    // The executable's directory is the build tree when glint runs from it: keep the
    // first occurrence of each place only.
    std::vector<std::string> unique;
    for (const std::string& path : out)
        if (std::find(unique.begin(), unique.end(), path) == unique.end()) unique.push_back(path);
    return unique;
}

const GlintOiioApi* load_oiio_module_from(const std::vector<std::string>& candidates,
                                          std::string& failure) {
    std::string tried;
    for (const std::string& path : candidates) {
        if (!tried.empty()) tried += "; ";
        tried += path;
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += " (absent)";
            continue;
        }
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = dlerror();
            tried += std::string(" (") + (why ? why : "dlopen failed") + ")";
            continue;
        }
        auto entry = reinterpret_cast<GlintOiioEntry>(dlsym(handle, GLINT_OIIO_ENTRY_NAME));
        const GlintOiioApi* api = entry ? entry() : nullptr;
        if (!api || api->abi_version != GLINT_OIIO_ABI_VERSION ||
            api->struct_size < sizeof(GlintOiioApi)) {
            tried += " (not a glint OpenImageIO module of ABI version " +
                     std::to_string(GLINT_OIIO_ABI_VERSION) + ")";
            dlclose(handle);
            continue;
        }
        return api;
    }
    failure = "the OpenImageIO module " GLINT_OIIO_MODULE_FILE ", which could not be loaded "
              "(looked in: " + (tried.empty() ? std::string("nowhere") : tried) +
              "); set GLINT_OIIO_MODULE to its path";
    return nullptr;
}

const GlintOiioApi* load_oiio_module(const std::string& purpose, std::string& error) {
    static std::once_flag once;
    static const GlintOiioApi* api = nullptr;
    static std::string failure;
    std::call_once(once, [] { api = load_oiio_module_from(oiio_module_candidates(), failure); });
    if (!api) error = purpose + " needs " + failure;
    return api;
}

}  // namespace glint
