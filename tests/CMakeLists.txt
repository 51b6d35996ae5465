find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main for all test programs (compiled once).
add_library(regionmill_catch_main OBJECT catch_main.cpp)
target_link_libraries(regionmill_catch_main PUBLIC Catch2::Catch2)

# tests/<folder>/*.cpp -> test_<folder>, mirroring the source folders.
foreach(folder kernel algorithms io apps)
  file(GLOB _t CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(_t)
    add_executable(test_${folder} ${_t} $<TARGET_OBJECTS:regionmill_catch_main>)
    target_link_libraries(test_${folder} PRIVATE regionmill Catch2::Catch2 nlohmann_json::nlohmann_json)
    target_include_directories(test_${folder} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(test_${folder} PRIVATE ${REGIONMILL_FP_FLAGS})
    target_compile_definitions(test_${folder} PRIVATE
      REGIONMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      REGIONMILL_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
      REGIONMILL_CLI="$<TARGET_FILE:regionmill_cli>")
    catch_discover_tests(test_${folder} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()
if(TARGET test_apps)
  add_dependencies(test_apps regionmill_cli)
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
