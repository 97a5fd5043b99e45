// glint: entry point. Dispatches to one subcommand per file (src/apps/<name>_main.cpp).

#include <cstdio>
#include <cstring>
#include <string>

#include "common/code_dispatch.h"
#include "common/exit_codes.h"
#include "common/subcommands.h"
#include "glint/build_info.h"
#include "glint/process_memory.h"

namespace {

using glint::apps::Subcommand;

const Subcommand kSubcommands[] = {
    {"inspect", "print what a glTF/GLB asset holds (--json for machines)",
     glint::apps::inspect_main},
    {"pose", "write the posed world-space geometry at an animation time as OBJ",
     glint::apps::pose_main},
    {"render", "path-trace an asset to EXR (with AOVs) or PNG",
     glint::apps::render_main},
    {"thumb", "batch thumbnails of files/directories (resumable, shardable)",
     glint::apps::thumb_main},
    {"turntable", "orbit frames, a contact sheet and a GIF with one constant framing",
     glint::apps::turntable_main},
    {"diff", "compare two asset versions or images: heatmaps, metrics, structure",
     glint::apps::diff_main},
};

void print_help(std::FILE* out) {
    std::fprintf(out,
                 "glint %s: a path tracer for glTF 2.0 assets\n\n"
                 "usage: glint <command> [options]   (glint <command> --help for more)\n\n"
                 "commands:\n",
                 GLINT_VERSION);
    for (const Subcommand& s : kSubcommands) std::fprintf(out, "  %-10s %s\n", s.name, s.summary);
    std::fprintf(out,
                 "\nexit status:\n"
                 "  0  success (diff: no visible change)\n"
                 "  1  diff: changed beyond --threshold\n"
                 "  2  error: bad input, unreadable file, failed render or write\n"
                 "  3  bad command line\n"
                 "  4  thumb/turntable: some inputs failed\n"
                 "  5  diff: changed beyond --warn only\n");
}

}  // namespace

int main(int argc, char** argv) {
    glint::apps::run_fastest_build(argv);
    glint::configure_process_memory();
    if (argc < 2) {
        print_help(stderr);
        return glint::exit_code::kUsage;
    }
    const std::string command = argv[1];
    if (command == "--help" || command == "-h" || command == "help") {
        print_help(stdout);
        return glint::exit_code::kOk;
    }
    if (command == "--version") {
        std::printf("glint %s (%s code)\n", GLINT_VERSION, glint::code_target());
        return glint::exit_code::kOk;
    }
    for (const Subcommand& s : kSubcommands) {
        if (command == s.name) {
            std::string name = std::string("glint ") + s.name;
            argv[1] = name.data();
            return s.main(argc - 1, argv + 1);
        }
    }
    std::fprintf(stderr, "glint: unknown command '%s'\n\n", command.c_str());
    print_help(stderr);
    return glint::exit_code::kUsage;
}
