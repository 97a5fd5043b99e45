# Benchmarks (Google Benchmark): one executable per bench/*_bench.cpp. Not part of the
# test suite's pass/fail; run them with scripts/bench.sh.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
get_filename_component(_assets "${PROJECT_SOURCE_DIR}/../shared/assets" ABSOLUTE)
# glint_add_bench(target source library [compile options...])
function(glint_add_bench target source library)
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${target} PRIVATE GLINT_SHARED_ASSETS="${_assets}")
  target_compile_options(${target} PRIVATE ${ARGN})
  target_link_options(${target} PRIVATE ${ARGN})
  target_link_libraries(${target} PRIVATE ${library} glint_warnings benchmark::benchmark
                        TBB::tbb embree)
  # Benchmarks measure the code glint ships, so they link like glint (see GLINT_LTO).
  if(GLINT_LTO_ACTIVE)
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endfunction()
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  glint_add_bench(glint_${_name} ${_src} glint_lib)
endforeach()
# glint's throughput with the code that glint runs on an x86-64-v3 CPU (scripts/bench.sh
# picks it when `glint --version` names that code).
if(GLINT_X86_64_V3_ACTIVE)
  glint_add_bench(glint_render_bench_x86_64_v3 ${CMAKE_CURRENT_SOURCE_DIR}/render_bench.cpp
                  glint_lib_x86_64_v3 ${GLINT_X86_64_V3_FLAGS})
endif()
