// Choosing between glint's portable build and its x86-64-v3 (AVX2) build at start-up.
#pragma once

namespace glint::apps {

// In the portable glint of an x86-64 build that has the glint-x86-64-v3 executable
// (CMake GLINT_X86_64_V3): when this CPU implements x86-64-v3, replaces the process with
// that executable, same arguments and environment, and does not return. It returns
// (and glint goes on in its portable code) when the CPU lacks x86-64-v3, when the
// environment variable GLINT_CODE is "x86-64" (force the portable code), or when the
// executable cannot be started (not found beside glint, nor in ../libexec/glint beside
// it, nor in the install prefix's libexec/glint).
// Both builds write bit-identical images, so the choice only changes speed.
// Call first in main, before any thread exists.
void run_fastest_build(char** argv);

}  // namespace glint::apps
