# libFuzzer targets (REGIONMILL_BUILD_FUZZERS=ON, clang only; scripts/fuzz builds and runs
# them). Configure a separate build tree for fuzzing: the kernel there is instrumented
# (coverage for libFuzzer, ASan + UBSan) and is not for release use.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "REGIONMILL_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()

set(REGIONMILL_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_compile_options(regionmill_kernel PRIVATE ${REGIONMILL_FUZZ_FLAGS})

# Only the code under test, not all of regionmill_io, which links the algorithms and
# OCCT: the readers and what they use, and the option parser.
set(_fuzz_src)
foreach(f io/surface_json io/bpt_reader io/points_csv io/toolpath_report_reader
    io/input_error io/number_text io/text_file apps/cli_args)
  list(APPEND _fuzz_src ${PROJECT_SOURCE_DIR}/${f}.cpp)
endforeach()
add_library(regionmill_fuzz_code STATIC ${_fuzz_src})
target_compile_options(regionmill_fuzz_code PRIVATE ${REGIONMILL_FUZZ_FLAGS})
target_include_directories(regionmill_fuzz_code PUBLIC ${PROJECT_SOURCE_DIR}
  ${REGIONMILL_INCLUDE_ROOT}/regionmill_io ${REGIONMILL_INCLUDE_ROOT}/regionmill_verify
  ${REGIONMILL_INCLUDE_ROOT}/regionmill_toolpath_types)
target_link_libraries(regionmill_fuzz_code PUBLIC regionmill_kernel
  PRIVATE nlohmann_json::nlohmann_json)

foreach(name fuzz_surface_json fuzz_bpt fuzz_points_csv fuzz_toolpath_report fuzz_cli_args)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE regionmill_fuzz_code)
endforeach()
