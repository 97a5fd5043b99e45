# glint: an offline path tracer for glTF 2.0 assets.
# One static library (glint_lib, alias glint::lib), one executable (glint), tests per layer.
cmake_minimum_required(VERSION 3.20)
# Bump the version whenever rendered pixels change: the settings digests of thumb and
# turntable outputs include it, so a new renderer re-renders outputs of the old one.
project(glint VERSION 0.6.0 LANGUAGES CXX)

option(GLINT_BUILD_TESTS "Build the unit, render and CLI tests" ON)
option(GLINT_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(GLINT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
set(GLINT_SANITIZE "" CACHE STRING
    "Semicolon-separated sanitizers for the whole build, e.g. address;undefined")
option(GLINT_BUILD_FUZZ "Build the libFuzzer importer target in tests/fuzz (clang++ only)" OFF)
option(GLINT_LTO "GCC Release builds: link glint and the benchmarks with LTO" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# --- Dependencies: Debian 12 packages, found through their CMake configs -----------------
find_package(Threads REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
# Native image codecs (src/io). Debian's libpng and libjpeg-turbo ship no CMake config,
# so CMake's own FindPNG / FindJPEG locate them; libwebp ships only a pkg-config file.
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
include(GNUInstallDirs)

# Debian's OpenImageIO config names /usr/include/opencv4 as an include directory although
# nothing of OpenCV is needed by its headers; drop it so libopencv-dev is not required.
foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_oiio_target})
    foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
      get_target_property(_dirs ${_oiio_target} ${_prop})
      if(_dirs)
        list(FILTER _dirs EXCLUDE REGEX "opencv4")
        set_target_properties(${_oiio_target} PROPERTIES ${_prop} "${_dirs}")
      endif()
    endforeach()
  endif()
endforeach()

# --- Warnings and sanitizers (our targets only) -------------------------------------------
add_library(glint_warnings INTERFACE)
if(MSVC)
  target_compile_options(glint_warnings INTERFACE /W4)
else()
  target_compile_options(glint_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                         -Wconversion -Wno-sign-conversion)
  if(GLINT_WERROR)
    target_compile_options(glint_warnings INTERFACE -Werror)
  endif()
endif()

if(GLINT_SANITIZE)
  string(REPLACE ";" "," _san "${GLINT_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
  add_compile_definitions(GLINT_SANITIZED=1)
endif()
if(GLINT_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLINT_BUILD_FUZZ needs -DCMAKE_CXX_COMPILER=clang++ (libFuzzer)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(GLINT_SANITIZED=1)
endif()

# -fno-math-errno: glint never reads errno after a math function, and without it GCC
# follows every sqrtf with a test and a call to libm for negative inputs (126 such calls
# in the x86-64-v3 glint), which also pins registers around them. The results are the
# same floats (sqrt is correctly rounded either way), so images stay bit-identical;
# DamagedHelmet white renders 1.5-3% faster (interleaved runs).
# -fno-trapping-math: glint never enables floating-point traps or reads the exception
# flags, so GCC may evaluate a float operation whose result a branch may discard and
# turn such branches into selects. It changes no value that is computed (unlike
# -ffast-math's other parts, it allows no reassociation, no contraction and no
# assumption about NaN, infinity or signed zero), so images stay bit-identical (EXR
# files compared pixel for pixel on DamagedHelmet, six other assets and the bundled
# scenes, in both builds). With the next flag, DamagedHelmet white takes 2.0% less render
# CPU time; with the HDR map no less (0.1%; medians of 6 interleaved runs over 3 copies
# of each executable).
# -fno-semantic-interposition: the code is position-independent (for the OpenImageIO
# module), and nothing interposes glint's own functions, so calls between them need not
# allow for it (the same images).
# For every target, so that all units and the LTO link agree on them.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-math-errno -fno-trapping-math)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

# --- The library -------------------------------------------------------------------------
file(GLOB_RECURSE GLINT_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER GLINT_LIB_SOURCES EXCLUDE REGEX "/src/apps/")
# The OpenImageIO module is its own shared object, loaded on demand (see below).
list(FILTER GLINT_LIB_SOURCES EXCLUDE REGEX "/src/io/oiio_module/")
# Link-time optimization (issue 7): the renderer's hot path crosses translation units
# (integrator -> shading point -> texture -> BSDF), and inlining across them makes
# DamagedHelmet's 512 x 512 x 64 spp render about 10% faster. In the portable x86-64
# build the images stay bit-identical (no fast-math and no FMA, so inlining changes no
# float operation); in a build for FMA CPUs (-march=x86-64-v3, aarch64) GCC's default
# -ffp-contract=fast may fuse differently across the new inlining, so the last bits of
# such builds depend on GLINT_LTO. The library's objects are "fat" (IR and machine
# code): glint and the benchmarks link with LTO, the test executables link the ordinary
# machine code with -fno-lto (tests/CMakeLists.txt) without paying for an LTO link
# each; the CLI tests run the LTO-linked glint itself. Off for sanitizer and fuzz
# builds, other build types and other compilers.
set(GLINT_LTO_ACTIVE OFF)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _glint_build_type)
if(GLINT_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND _glint_build_type STREQUAL "RELEASE"
   AND NOT GLINT_SANITIZE AND NOT GLINT_BUILD_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT _glint_ipo_ok OUTPUT _glint_ipo_msg LANGUAGES CXX)
  if(_glint_ipo_ok)
    set(GLINT_LTO_ACTIVE ON)
  else()
    message(STATUS "glint: no link-time optimization (${_glint_ipo_msg})")
  endif()
endif()
message(STATUS "glint: link-time optimization ${GLINT_LTO_ACTIVE}")

# An x86-64-v3 (AVX2) build of the library and executable beside the portable one
# (issue 7): the portable glint starts it in its place on CPUs that have AVX2, BMI1/2,
# F16C, LZCNT and MOVBE (apps/common/code_dispatch.cpp); it renders 2-3% faster.
# Fused multiply-adds are off in it (-ffp-contract=off), so both builds compute the same
# float operations and write bit-identical images (tests/unit/code_target_test.cpp).
# GCC 12+ only (it names the x86-64-v3 level for the CPU check); never with sanitizers.
option(GLINT_X86_64_V3 "x86-64 GCC builds: also build glint-x86-64-v3 (AVX2)" ON)
set(GLINT_X86_64_V3_ACTIVE OFF)
if(GLINT_X86_64_V3 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$"
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND NOT GLINT_SANITIZE AND NOT GLINT_BUILD_FUZZ)
  set(GLINT_X86_64_V3_ACTIVE ON)
endif()
set(GLINT_X86_64_V3_FLAGS -march=x86-64-v3 -ffp-contract=off)
message(STATUS "glint: x86-64-v3 build ${GLINT_X86_64_V3_ACTIVE}")

# glint_add_library(target code_target [compile options...]): the library from
# GLINT_LIB_SOURCES, compiled for one instruction set.
function(glint_add_library target code_target)
  add_library(${target} STATIC ${GLINT_LIB_SOURCES})
  target_include_directories(${target}
    PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_include_directories(${target} SYSTEM PRIVATE /usr/include/stb)
  target_compile_definitions(${target} PRIVATE GLINT_VERSION="${PROJECT_VERSION}"
    GLINT_CODE_TARGET="${code_target}"
    GLINT_OIIO_MODULE_FILE="$<TARGET_FILE_NAME:glint_oiio>"
    GLINT_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:glint_oiio>"
    GLINT_OIIO_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/glint/$<TARGET_FILE_NAME:glint_oiio>")
  target_compile_options(${target} PRIVATE ${ARGN})
  target_link_libraries(${target}
    PUBLIC glm::glm
    PRIVATE glint_warnings embree TinyGLTF::TinyGLTF TBB::tbb
            fmt::fmt nlohmann_json::nlohmann_json draco::draco
            meshoptimizer::meshoptimizer Threads::Threads
            OpenEXR::OpenEXR PNG::PNG JPEG::JPEG PkgConfig::WEBP ${CMAKE_DL_LIBS})
  if(GLINT_LTO_ACTIVE)
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
    target_compile_options(${target} PRIVATE -ffat-lto-objects)
  endif()
endfunction()

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(_glint_portable_target x86-64)
else()
  set(_glint_portable_target baseline)
endif()
glint_add_library(glint_lib ${_glint_portable_target})
add_library(glint::lib ALIAS glint_lib)
if(GLINT_X86_64_V3_ACTIVE)
  glint_add_library(glint_lib_x86_64_v3 x86-64-v3 ${GLINT_X86_64_V3_FLAGS})
endif()

# --- The OpenImageIO module --------------------------------------------------------------
# OpenImageIO pulls in ~250 shared libraries (0.5 s of dynamic linking per process), so
# glint links none of it: src/io/oiio_loader.cpp dlopen()s this module only to read a
# format without a native codec or to write an animated GIF. It sits beside the glint
# executable in the build tree and in ${CMAKE_INSTALL_LIBDIR}/glint when installed.
add_library(glint_oiio MODULE ${PROJECT_SOURCE_DIR}/src/io/oiio_module/oiio_module.cpp)
target_include_directories(glint_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_oiio PRIVATE glint_warnings OpenImageIO::OpenImageIO)
set_target_properties(glint_oiio PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden)

# --- The executable ----------------------------------------------------------------------
file(GLOB GLINT_APP_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/apps/*.cpp ${PROJECT_SOURCE_DIR}/src/apps/common/*.cpp)
# glint_add_executable(target library [compile options...])
function(glint_add_executable target library)
  add_executable(${target} ${GLINT_APP_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src/apps)
  target_compile_definitions(${target} PRIVATE GLINT_VERSION="${PROJECT_VERSION}")
  target_compile_options(${target} PRIVATE ${ARGN})
  target_link_options(${target} PRIVATE ${ARGN})
  target_link_libraries(${target} PRIVATE ${library} glint_warnings CLI11::CLI11 fmt::fmt
                        nlohmann_json::nlohmann_json TBB::tbb)
  add_dependencies(${target} glint_oiio)
  if(GLINT_LTO_ACTIVE)
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endfunction()

glint_add_executable(glint glint_lib)
if(GLINT_SANITIZE)
  # Sanitizer builds load OpenImageIO (and the libraries it brings, several with thread-
  # local storage) at start-up instead of by dlopen() on first use: LeakSanitizer's
  # exit-time scan of dlopen()ed modules' dynamic TLS (clang 14 with Debian 12's glibc)
  # can read a garbage range and crash its own tracer, failing a run that has no leak
  # (seen on `glint turntable`, whose GIF goes through the OpenImageIO module).
  target_link_libraries(glint PRIVATE "-Wl,--no-as-needed" OpenImageIO::OpenImageIO
                        "-Wl,--as-needed")
endif()
install(TARGETS glint RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(GLINT_X86_64_V3_ACTIVE)
  # Beside glint in the build tree; in libexec/glint when installed.
  glint_add_executable(glint-x86-64-v3 glint_lib_x86_64_v3 ${GLINT_X86_64_V3_FLAGS})
  add_dependencies(glint glint-x86-64-v3)
  target_compile_definitions(glint PRIVATE GLINT_DISPATCH_X86_64_V3=1
    GLINT_X86_64_V3_FILE="$<TARGET_FILE_NAME:glint-x86-64-v3>"
    GLINT_X86_64_V3_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBEXECDIR}/glint/$<TARGET_FILE_NAME:glint-x86-64-v3>")
  install(TARGETS glint-x86-64-v3 RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/glint)
endif()
install(TARGETS glint_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glint)

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLINT_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GLINT_BUILD_BENCH)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
