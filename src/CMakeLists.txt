# One library per concept of the paper; the order is the dependency order.
foreach(module core geo map city baseline availability navigation guidance safety io search smoothing pipeline simulation report mission)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
