# One test program per registered navigation or guidance mode that has tests/modes/<name>_test.cc
# (docs/extending.md): the mode's own tests, built when the mode is registered.
foreach(mode IN LISTS CORRIDOR_NAVIGATION_MODES CORRIDOR_GUIDANCE_MODES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mode}_test.cc)
    corridor_add_test(mode_${mode}_test
      SOURCES ${mode}_test.cc
      DEPENDS corridor::simulation corridor::io)
  endif()
endforeach()
