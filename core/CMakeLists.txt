# core: pure math, no I/O, no threads, no clocks, no JSON (Eigen and Ceres only).
add_subdirectory(common)
add_subdirectory(geometry)
foreach(part estimation rmp control)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
