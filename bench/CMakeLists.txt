# Benchmarks (Google Benchmark): one executable per bench/*_bench.cpp. Not part of the
# test suite's pass/fail; run them with scripts/bench.sh.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(glint_${_name} ${_src})
  target_include_directories(glint_${_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  get_filename_component(_assets "${PROJECT_SOURCE_DIR}/../shared/assets" ABSOLUTE)
  target_compile_definitions(glint_${_name} PRIVATE GLINT_SHARED_ASSETS="${_assets}")
  target_link_libraries(glint_${_name} PRIVATE glint_lib glint_warnings benchmark::benchmark
                        TBB::tbb embree)
  # Benchmarks measure the code glint ships, so they link like glint (see GLINT_LTO).
  if(GLINT_LTO_ACTIVE)
    set_property(TARGET glint_${_name} PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endforeach()
