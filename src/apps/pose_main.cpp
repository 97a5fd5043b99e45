// glint pose: placeholder until the subcommand lands.
#include <cstdio>

#include "common/exit_codes.h"
#include "common/subcommands.h"

namespace glint::apps {

int pose_main(int, char**) {
    std::fprintf(stderr, "glint pose: not implemented yet\n");
    return exit_code::kError;
}

}  // namespace glint::apps
