// Facts about this build of glint that a program reports or acts on: which instruction
// set its code was compiled for, and where its executable lives.
#pragma once

#include <string>

namespace glint {

// The instruction set the library's code was compiled for: "x86-64-v3" in glint's AVX2
// build (the glint-x86-64-v3 executable), "x86-64" in the portable x86-64 build, or
// "baseline" for other CPUs. Both x86-64 builds compute bit-identical images.
const char* code_target();

// The directory of the running executable (from /proc/self/exe), or "" when unknown.
std::string executable_directory();

}  // namespace glint
