# glint tests: one gtest executable per unit file (labels unit / render), plus CLI runs.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Real third-party assets live beside the project in ../shared/assets. When that folder
# is absent, tests that need it report themselves skipped (GTEST_SKIP / exit code 77).
get_filename_component(GLINT_SHARED_ASSETS "${PROJECT_SOURCE_DIR}/../shared/assets" ABSOLUTE)

function(glint_gtest_dir dir label)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(_src ${_tests})
    get_filename_component(_name ${_src} NAME_WE)
    set(_target glint_${label}_${_name})
    add_executable(${_target} ${_src})
    target_include_directories(${_target} PRIVATE ${PROJECT_SOURCE_DIR}/src
                               ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${_target} PRIVATE
      GLINT_SHARED_ASSETS="${GLINT_SHARED_ASSETS}"
      GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GLINT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
      GLINT_EXE="$<TARGET_FILE:glint>"
      GLINT_X86_64_V3_BUILT=$<BOOL:${GLINT_X86_64_V3_ACTIVE}>)
    target_link_libraries(${_target} PRIVATE glint_lib glint_warnings GTest::gtest
                          GTest::gtest_main nlohmann_json::nlohmann_json TBB::tbb)
    add_dependencies(${_target} glint)
    # The library's objects carry LTO IR too (GLINT_LTO); without -fno-lto GCC's linker
    # plugin would run a whole-program LTO link for every test executable.
    if(GLINT_LTO_ACTIVE)
      target_link_options(${_target} PRIVATE -fno-lto)
    endif()
    gtest_discover_tests(${_target} PROPERTIES LABELS ${label}
                         DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
glint_gtest_dir(unit unit)
glint_gtest_dir(render render)

# The image I/O tests make reference encodings with the codec libraries themselves and
# checks glint's native decoders against OpenImageIO as an independent oracle (glint
# itself reaches OpenImageIO only through its on-demand module).
foreach(_oracle_test glint_unit_image_io_test glint_unit_image_codecs_test)
  if(TARGET ${_oracle_test})
    target_link_libraries(${_oracle_test} PRIVATE OpenImageIO::OpenImageIO PNG::PNG
                          JPEG::JPEG PkgConfig::WEBP)
  endif()
endforeach()

# End-to-end runs of the glint executable.
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/glint_cli_test.cmake)
file(GLOB _cli_suites CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_tests.cmake)
foreach(_suite ${_cli_suites})
  include(${_suite})
endforeach()

# Rewrites reference_images/*.exr from the current renderer (the only way references
# change; commit them with a message that says why). See reference_images/README.md.
if(TARGET glint_render_golden_test)
  add_custom_target(glint_update_references
    COMMAND ${CMAKE_COMMAND} -E env GLINT_UPDATE_REFERENCES=1
            $<TARGET_FILE:glint_render_golden_test> --gtest_filter=All/Golden.*
    DEPENDS glint_render_golden_test
    USES_TERMINAL
    COMMENT "Re-rendering golden references into reference_images/")
endif()
