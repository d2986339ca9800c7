if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corridor/CMakeLists.txt)
  add_subdirectory(corridor)
endif()
