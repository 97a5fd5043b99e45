// glint inspect: placeholder until the subcommand lands.
#include <cstdio>

#include "common/exit_codes.h"
#include "common/subcommands.h"

namespace glint::apps {

int inspect_main(int, char**) {
    std::fprintf(stderr, "glint inspect: not implemented yet\n");
    return exit_code::kError;
}

}  // namespace glint::apps
