# One library per concept of the paper. The module order, written once: a module may include and
# link only modules before it (and its own private src/<module>/ headers), never one after it.
# tests/layering checks every #include of src/, include/ and apps/ against this list.
set(CORRIDOR_MODULE_ORDER
    core geo map city baseline availability navigation guidance safety problem search smoothing
    pipeline io simulation report mission view)
set_property(GLOBAL PROPERTY CORRIDOR_MODULE_ORDER ${CORRIDOR_MODULE_ORDER})
foreach(module IN LISTS CORRIDOR_MODULE_ORDER)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
