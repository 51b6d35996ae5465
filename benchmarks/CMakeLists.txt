find_package(benchmark REQUIRED)
# benchmarks/*.cpp -> one Google Benchmark program each (built, not run by the tests).
file(GLOB _b CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT REGIONMILL_WITH_OCCT)  # the side-by-side with OCCT needs OCCT
  list(FILTER _b EXCLUDE REGEX "/bench_(occt|cad)_[^/]*\\.cpp$")
endif()
foreach(src ${_b})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE regionmill benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${REGIONMILL_FP_FLAGS})
  target_compile_definitions(${name} PRIVATE REGIONMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET regionmill_cad)
    add_dependencies(${name} regionmill_cad)  # read_cad_model() loads it
  endif()
endforeach()
# bench_mill reads OCCT's sample parts (not OCCT itself).
if(TARGET bench_mill)
  target_compile_definitions(bench_mill PRIVATE REGIONMILL_OCCT_DATA="${REGIONMILL_OCCT_DATA}")
endif()
# The side-by-sides with OCCT (its curvature per point, its sampling of whole parts)
# call OCCT directly.
foreach(name bench_occt_curvature bench_cad_region_map)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE ${REGIONMILL_OCCT_LIBRARIES})
    target_include_directories(${name} SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
    target_compile_definitions(${name} PRIVATE REGIONMILL_OCCT_DATA="${REGIONMILL_OCCT_DATA}")
  endif()
endforeach()
# The robustness suite: a plain program writing CSV and Markdown, not a
# Google Benchmark one; its code is header-only so that tests/classification shares it.
add_executable(bench_robustness ${CMAKE_CURRENT_SOURCE_DIR}/robustness/bench_robustness.cpp)
target_link_libraries(bench_robustness PRIVATE regionmill)
target_compile_options(bench_robustness PRIVATE -Wall -Wextra ${REGIONMILL_FP_FLAGS})
