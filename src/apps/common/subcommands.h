// The subcommand table: each glint subcommand lives in src/apps/<name>_main.cpp and is
// entered through its *_main function with argv[0] = "glint <name>".
#pragma once

namespace glint::apps {

int inspect_main(int argc, char** argv);
int pose_main(int argc, char** argv);
int render_main(int argc, char** argv);
int thumb_main(int argc, char** argv);
int turntable_main(int argc, char** argv);
int diff_main(int argc, char** argv);

struct Subcommand {
    const char* name;
    const char* summary;
    int (*main)(int argc, char** argv);
};

}  // namespace glint::apps
