# Configures the project with REGIONMILL_WITH_OCCT=OFF into a scratch folder and checks
# that nothing in the generated build refers to OpenCASCADE: no CAD module target, no
# OCCT library on any link line, the CAD tests left out. (Configuring only: building the
# libraries twice would cost the suite minutes; the code paths that differ are the CAD
# reader's error message and the test selection, both checked here or by hand.)
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}
    -DREGIONMILL_WITH_OCCT=OFF -DCMAKE_BUILD_TYPE=Release
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configure with REGIONMILL_WITH_OCCT=OFF failed (${rc}):\n${out}\n${err}")
endif()
if(NOT out MATCHES "built without OpenCASCADE")
  message(FATAL_ERROR "configure did not say it builds without OpenCASCADE:\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR} --target help
  OUTPUT_VARIABLE targets RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT targets MATCHES "regionmill_cli")
  message(FATAL_ERROR "no target list from the OCCT-less build (${rc}):\n${targets}")
endif()
foreach(t regionmill_cad test_cad bench_occt_curvature)
  if(targets MATCHES "\\.\\.\\. ${t}\n")
    message(FATAL_ERROR "the OCCT-less build has the target ${t}")
  endif()
endforeach()
file(GLOB_RECURSE link_files ${WORK_DIR}/*/link.txt ${WORK_DIR}/*/flags.make)
list(LENGTH link_files n)
if(n LESS 10)
  message(FATAL_ERROR "found only ${n} link.txt/flags.make files under ${WORK_DIR}")
endif()
foreach(f ${link_files})
  file(READ ${f} text)
  if(text MATCHES "libTK|opencascade|-lTK")
    message(FATAL_ERROR "${f} refers to OpenCASCADE:\n${text}")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "configured without OpenCASCADE: ${n} build files, none refers to it")
