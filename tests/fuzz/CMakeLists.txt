# libFuzzer target for the importer (issue 6). Only with -DGLINT_BUILD_FUZZ=ON and clang++:
# the whole build then carries -fsanitize=fuzzer-no-link,address,undefined (set by the
# top-level CMakeLists.txt) and this executable links libFuzzer's main.
add_executable(glint_import_fuzz import_fuzz.cpp)
target_link_libraries(glint_import_fuzz PRIVATE glint_lib glint_warnings)
target_compile_options(glint_import_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(glint_import_fuzz PRIVATE -fsanitize=fuzzer)
