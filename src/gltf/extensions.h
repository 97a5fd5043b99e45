// The glTF extensions glint knows, with what it does with each (the support table
// shown by `glint inspect` and the README).
#pragma once

#include <string>
#include <vector>

namespace glint::gltf {

enum class SupportLevel {
    Full,     // implemented as its specification says
    Partial,  // parsed and used in part; the note says what is missing
    Ignored,  // recognised, data not used (the core fallback is rendered)
};

struct ExtensionSupport {
    const char* name;
    SupportLevel level;
    const char* note;
};

// nullptr for an extension glint does not know.
const ExtensionSupport* find_extension_support(const std::string& name);
const std::vector<ExtensionSupport>& known_extensions();

}  // namespace glint::gltf
