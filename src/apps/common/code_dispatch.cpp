// glint::apps::run_fastest_build(), see code_dispatch.h.
#include "common/code_dispatch.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "glint/build_info.h"

namespace glint::apps {

void run_fastest_build([[maybe_unused]] char** argv) {
#if defined(GLINT_DISPATCH_X86_64_V3)
    if (const char* forced = std::getenv("GLINT_CODE");
        forced && std::strcmp(forced, "x86-64") == 0)
        return;
    // AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT, MOVBE and OS support of the AVX state,
    // as GCC's libgcc checks it (GCC 12+).
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("x86-64-v3")) return;
    // Beside glint (the build tree), in libexec/glint relative to it (an installed or
    // relocated tree), in libexec/glint of the configured install prefix.
    const std::string dir = executable_directory();
    const std::string candidates[] = {
        dir + "/" GLINT_X86_64_V3_FILE,
        dir + "/../libexec/glint/" GLINT_X86_64_V3_FILE,
        GLINT_X86_64_V3_INSTALL_PATH,
    };
    for (const std::string& path : candidates)
        if (access(path.c_str(), X_OK) == 0) execv(path.c_str(), argv);  // returns on failure
#endif
}

}  // namespace glint::apps
