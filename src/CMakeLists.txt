# One library per concept of the paper; the order is the dependency order.
foreach(module core map availability navigation guidance safety search smoothing io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
