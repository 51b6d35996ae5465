find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main for all test programs (compiled once).
add_library(regionmill_catch_main OBJECT catch_main.cpp)
target_link_libraries(regionmill_catch_main PUBLIC Catch2::Catch2)

# One test program: Catch2 main, the libraries, the data paths, ctest discovery.
function(regionmill_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:regionmill_catch_main>)
  target_link_libraries(${name} PRIVATE regionmill Catch2::Catch2 nlohmann_json::nlohmann_json)
  # benchmarks/: the robustness suite's header-only code, shared with the benchmark.
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/benchmarks)
  target_compile_options(${name} PRIVATE ${REGIONMILL_FP_FLAGS})
  if(TARGET regionmill_cad)
    add_dependencies(${name} regionmill_cad)  # read_cad_model() loads it
  endif()
  target_compile_definitions(${name} PRIVATE
    REGIONMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    REGIONMILL_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    REGIONMILL_OCCT_DATA="${REGIONMILL_OCCT_DATA}"
    REGIONMILL_CLI="$<TARGET_FILE:regionmill_cli>")
  # Without OpenCASCADE, the test cases that read CAD files (tagged [cad]) are not run.
  set(spec "")
  if(NOT REGIONMILL_WITH_OCCT)
    set(spec TEST_SPEC "~[cad]")
  endif()
  if(REGIONMILL_SANITIZE)
    # The tests read STEP/IGES in-process and through the CLI, which inherits this.
    catch_discover_tests(${name} ${spec} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_occt.supp:print_suppressions=0")
  else()
    catch_discover_tests(${name} ${spec} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

# tests/<folder>/*.cpp -> test_<folder>, mirroring the source folders (the pipeline's
# stages are algorithms/<stage>/ in the sources).
foreach(folder kernel classification mesh gouge toolpath verify io apps)
  file(GLOB _t CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  # tests/io/test_cad_*.cpp check the CAD reader against OCCT itself: they include
  # OCCT and go into their own program, so the other io tests build without it.
  list(FILTER _t EXCLUDE REGEX "/test_cad_[^/]*\\.cpp$")
  if(_t)
    regionmill_test(test_${folder} ${_t})
  endif()
endforeach()

file(GLOB _cad_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/test_cad_*.cpp)
if(_cad_tests AND REGIONMILL_WITH_OCCT)
  regionmill_test(test_cad ${_cad_tests})
  # TKPrim: the tests build solids from OCCT's primitives.
  target_link_libraries(test_cad PRIVATE ${REGIONMILL_OCCT_LIBRARIES} TKPrim)
  target_include_directories(test_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  add_dependencies(test_cad regionmill_cli)
endif()
if(TARGET test_apps)
  add_dependencies(test_apps regionmill_cli)
endif()

# tests/examples: runs the programs of examples/ and checks what they print.
if(REGIONMILL_BUILD_EXAMPLES)
  regionmill_test(test_examples ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_examples.cpp)
  add_dependencies(test_examples mesh_from_nurbs gouge_points)
  target_compile_definitions(test_examples PRIVATE
    REGIONMILL_EXAMPLE_MESH_FROM_NURBS="$<TARGET_FILE:mesh_from_nurbs>"
    REGIONMILL_EXAMPLE_GOUGE_POINTS="$<TARGET_FILE:gouge_points>")
endif()

# An outside project built against the installed CMake package.
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -DCONFIG=$<CONFIG>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 300)

# The libraries, CLI and tests configure without OpenCASCADE.
add_test(NAME package.configure_without_occt
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/without_occt_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_without_occt.cmake)
set_tests_properties(package.configure_without_occt PROPERTIES TIMEOUT 120)
