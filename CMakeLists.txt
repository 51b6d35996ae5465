cmake_minimum_required(VERSION 3.18)
project(regionmill VERSION 0.1.0 LANGUAGES CXX)

# Library targets, one per pipeline stage (below); regionmill::regionmill is the umbrella
# that library users link.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REGIONMILL_BUILD_TESTS "Build the Catch2 tests" ON)
option(REGIONMILL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(REGIONMILL_BUILD_EXAMPLES "Build the library examples in examples/ (and their tests)" ON)
option(REGIONMILL_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(REGIONMILL_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

include(GNUInstallDirs)

# CGAL 5.5 is header-only; it brings GMP/MPFR for Gmpq and interval arithmetic.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)

# OpenCASCADE reads STEP, IGES and BREP; only io/occt/cad_reader_occt.cpp includes it,
# and only the CAD module regionmill_cad (below) links it, so the libraries build without
# it: REGIONMILL_WITH_OCCT=OFF (the default where OCCT is not found) leaves the module out,
# and reading a CAD file is then an input error that says so. DataExchange's targets refer
# to Visualization and ApplicationFramework ones, so those components must be found too.
# OCCT's config appends its own build's compile definitions to the calling directory;
# they are not ours, so the directory's definitions are put back afterwards.
# (Its version file only accepts an exact version, hence the check by hand.)
set(REGIONMILL_OCCT_COMPONENTS FoundationClasses ModelingData ModelingAlgorithms
  Visualization ApplicationFramework DataExchange)
get_directory_property(_regionmill_defs COMPILE_DEFINITIONS)
if(NOT DEFINED REGIONMILL_WITH_OCCT OR REGIONMILL_WITH_OCCT)
  find_package(OpenCASCADE QUIET COMPONENTS ${REGIONMILL_OCCT_COMPONENTS})
endif()
set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_regionmill_defs}")
option(REGIONMILL_WITH_OCCT "Build the CAD module (STEP/IGES/BREP through OpenCASCADE)"
  ${OpenCASCADE_FOUND})
if(REGIONMILL_WITH_OCCT)
  if(NOT OpenCASCADE_FOUND)
    message(FATAL_ERROR "REGIONMILL_WITH_OCCT is ON but OpenCASCADE (components "
      "${REGIONMILL_OCCT_COMPONENTS}) was not found: install it (scripts/install-deps) or "
      "configure with -DREGIONMILL_WITH_OCCT=OFF")
  endif()
  if(OpenCASCADE_VERSION VERSION_LESS 7.6)
    message(FATAL_ERROR "regionmill needs OpenCASCADE 7.6 or later (found ${OpenCASCADE_VERSION})")
  endif()
  # The sample parts of Debian's occt-misc, beside OCCT's resources (tests, benchmarks).
  get_filename_component(REGIONMILL_OCCT_DATA "${OpenCASCADE_RESOURCE_DIR}/../data" ABSOLUTE)
  set(REGIONMILL_OCCT_LIBRARIES TKSTEP TKIGES TKXSBase TKShHealing TKTopAlgo TKGeomAlgo TKBRep
    TKGeomBase TKG3d TKG2d TKMath TKernel)
else()
  message(STATUS "regionmill: built without OpenCASCADE: STEP/IGES/BREP input is refused")
  set(REGIONMILL_OCCT_DATA "")
endif()

if(REGIONMILL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Interval arithmetic changes the rounding mode: GCC must not fold or move
# floating-point operations across it.
set(REGIONMILL_FP_FLAGS $<$<CXX_COMPILER_ID:GNU>:-frounding-math>)

# The build tree offers the installed spelling <regionmill/<stage>/<name>.h>: each library
# gets its own include root under build/include/<target>/regionmill/<stage>/ holding links
# to its headers only, so a target sees the headers of the targets it links and no others
# (the build, not a convention, keeps a stage from reaching a later one).
set(REGIONMILL_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/include)

# regionmill_library(NAME STAGE FOLDER [FILES base...] [EXCLUDE base...]): a static library
# of FOLDER's sources (all of them, only FILES, or all but EXCLUDE), its headers
# included and installed as <regionmill/STAGE/...>.
function(regionmill_library name stage folder)
  cmake_parse_arguments(arg "" "" "FILES;EXCLUDE" ${ARGN})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
  if(arg_FILES)
    set(_src)
    set(_hdr)
    foreach(f ${arg_FILES})
      if(EXISTS ${dir}/${f}.cpp)
        list(APPEND _src ${dir}/${f}.cpp)
      endif()
      list(APPEND _hdr ${dir}/${f}.h)
    endforeach()
  else()
    file(GLOB _src CONFIGURE_DEPENDS ${dir}/*.cpp)
    file(GLOB _hdr CONFIGURE_DEPENDS ${dir}/*.h ${dir}/detail/*.h)
    foreach(f ${arg_EXCLUDE})
      list(REMOVE_ITEM _src ${dir}/${f}.cpp)
      list(REMOVE_ITEM _hdr ${dir}/${f}.h)
    endforeach()
  endif()
  add_library(${name} ${_src})
  add_library(regionmill::${name} ALIAS ${name})
  set(root ${REGIONMILL_INCLUDE_ROOT}/${name})
  file(REMOVE_RECURSE ${root})
  foreach(h ${_hdr})
    file(RELATIVE_PATH rel ${dir} ${h})
    get_filename_component(reldir ${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${root}/regionmill/${stage}/${reldir})
    file(CREATE_LINK ${h} ${root}/regionmill/${stage}/${rel} SYMBOLIC)
    install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/regionmill/${stage}/${reldir})
  endforeach()
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${root}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${name} PRIVATE -Wall -Wextra ${REGIONMILL_FP_FLAGS})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${name})
endfunction()

# The pipeline of the paper's Algorithm 1, one library per stage; each links only the
# stages before it. verify is the independent check of a toolpath: it links the kernel and
# the toolpath value types, never the planner.
regionmill_library(regionmill_kernel kernel kernel)
target_link_libraries(regionmill_kernel PUBLIC CGAL::CGAL Eigen3::Eigen)

regionmill_library(regionmill_classification classification algorithms/classification)
target_link_libraries(regionmill_classification PUBLIC regionmill_kernel)

regionmill_library(regionmill_mesh mesh algorithms/mesh)
target_link_libraries(regionmill_mesh PUBLIC regionmill_classification)

regionmill_library(regionmill_gouge gouge algorithms/gouge)
target_link_libraries(regionmill_gouge PUBLIC regionmill_mesh)

regionmill_library(regionmill_toolpath_types toolpath algorithms/toolpath FILES toolpath)
target_link_libraries(regionmill_toolpath_types PUBLIC regionmill_kernel)

regionmill_library(regionmill_toolpath toolpath algorithms/toolpath EXCLUDE toolpath)
target_link_libraries(regionmill_toolpath PUBLIC regionmill_toolpath_types regionmill_gouge)

regionmill_library(regionmill_verify verify algorithms/verify)
target_link_libraries(regionmill_verify PUBLIC regionmill_toolpath_types regionmill_kernel)

regionmill_library(regionmill_io io io)
target_link_libraries(regionmill_io PUBLIC regionmill_kernel regionmill_classification
  regionmill_mesh regionmill_gouge regionmill_toolpath regionmill_verify
  ${CMAKE_DL_LIBS} PRIVATE nlohmann_json::nlohmann_json)
# The documents name the program that wrote them (io/model_documents.h).
target_compile_definitions(regionmill_io PRIVATE REGIONMILL_VERSION="${PROJECT_VERSION}")

set(REGIONMILL_LIBRARIES regionmill_kernel regionmill_classification regionmill_mesh
  regionmill_gouge regionmill_toolpath_types regionmill_toolpath regionmill_verify
  regionmill_io)

if(REGIONMILL_WITH_OCCT)
  # The CAD module: the STEP/IGES/BREP reader and OpenCASCADE, loaded by read_cad_model()
  # (io/cad_reader.cpp) when a CAD file is read. Loading and binding OCCT's 18 shared
  # libraries cost every command about 50 ms of start-up before. The module carries its
  # own copy of the regionmill code it uses (static, position-independent), hidden.
  add_library(regionmill_cad MODULE ${CMAKE_CURRENT_SOURCE_DIR}/io/occt/cad_reader_occt.cpp)
  target_link_libraries(regionmill_cad PRIVATE regionmill_io regionmill_kernel
    ${REGIONMILL_OCCT_LIBRARIES})
  # OCCT's imported targets carry no include directory; SYSTEM keeps its headers'
  # warnings out of ours.
  target_include_directories(regionmill_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_compile_options(regionmill_cad PRIVATE -Wall -Wextra ${REGIONMILL_FP_FLAGS})
  set_target_properties(regionmill_cad PROPERTIES CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(regionmill_cad PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  # Where read_cad_model() looks for it (after $REGIONMILL_CAD_MODULE): this build tree,
  # then the install prefix.
  target_compile_definitions(regionmill_io PRIVATE
    REGIONMILL_CAD_MODULE_BUILD_PATH="$<TARGET_FILE:regionmill_cad>"
    REGIONMILL_CAD_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/regionmill/$<TARGET_FILE_NAME:regionmill_cad>")
else()
  target_compile_definitions(regionmill_io PRIVATE REGIONMILL_WITHOUT_OCCT)
endif()

add_library(regionmill INTERFACE)
add_library(regionmill::regionmill ALIAS regionmill)
target_link_libraries(regionmill INTERFACE ${REGIONMILL_LIBRARIES})

# The command-line program: parses, calls the libraries, reports.
file(GLOB _app_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(regionmill_cli ${_app_src})
set_target_properties(regionmill_cli PROPERTIES OUTPUT_NAME regionmill)
target_compile_options(regionmill_cli PRIVATE -Wall -Wextra)
target_compile_definitions(regionmill_cli PRIVATE REGIONMILL_VERSION="${PROJECT_VERSION}")
target_link_libraries(regionmill_cli PRIVATE regionmill nlohmann_json::nlohmann_json)
if(TARGET regionmill_cad)
  add_dependencies(regionmill_cli regionmill_cad)
endif()
# The program allocates and frees millions of small blocks (Bernstein polynomials, passes,
# memo entries) on both cores: tcmalloc's per-thread caches take about 7 % off the teapot
# `mill` (interleaved runs: 0.97 against 1.045 s). glibc's malloc where it is missing, and
# in sanitizer builds (ASan brings its own). Under valgrind, pass
# --soname-synonyms=somalloc=*tcmalloc*.
if(NOT REGIONMILL_SANITIZE)
  find_library(REGIONMILL_TCMALLOC NAMES tcmalloc_minimal libtcmalloc_minimal.so.4)
  if(REGIONMILL_TCMALLOC)
    target_link_libraries(regionmill_cli PRIVATE ${REGIONMILL_TCMALLOC})
  else()
    message(STATUS "tcmalloc not found: regionmill uses glibc's malloc")
  endif()
endif()

# ---- install: headers, libraries, CMake package ----
install(TARGETS ${REGIONMILL_LIBRARIES} regionmill
  EXPORT regionmillTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS regionmill_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET regionmill_cad)
  install(TARGETS regionmill_cad LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/regionmill)
endif()
install(EXPORT regionmillTargets NAMESPACE regionmill::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/regionmill)
include(CMakePackageConfigHelpers)
string(REPLACE ";" " " REGIONMILL_OCCT_COMPONENTS_TEXT "${REGIONMILL_OCCT_COMPONENTS}")
configure_package_config_file(cmake/regionmillConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/regionmillConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/regionmill)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/regionmillConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/regionmillConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/regionmillConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/regionmill)

if(REGIONMILL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REGIONMILL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(REGIONMILL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(REGIONMILL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
