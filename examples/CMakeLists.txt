# Library examples: programs that use regionmill as an outside CAM pipeline
# would, through the public headers and regionmill::regionmill only. tests/examples
# runs them and checks what they print.
foreach(example mesh_from_nurbs gouge_points)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE regionmill::regionmill)
  target_compile_options(${example} PRIVATE -Wall -Wextra)
endforeach()
