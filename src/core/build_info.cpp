// glint::code_target() and executable_directory(), see include/glint/build_info.h.
#include "glint/build_info.h"

#include <filesystem>
#include <system_error>

namespace glint {

// GLINT_CODE_TARGET is set by CMake for each build of the library.
#ifndef GLINT_CODE_TARGET
#if defined(__x86_64__)
#define GLINT_CODE_TARGET "x86-64"
#else
#define GLINT_CODE_TARGET "baseline"
#endif
#endif

const char* code_target() { return GLINT_CODE_TARGET; }

std::string executable_directory() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : exe.parent_path().string();
}

}  // namespace glint
