# cmake -P script behind Package.InstallAndBuildExampleAgainstIt (tests/package/CMakeLists.txt).
# Installs BUILD_DIR into WORK_DIR/prefix, configures and builds EXAMPLE_DIR against the installed
# package only, runs it and compares its output with the in-tree example's (IN_TREE_EXAMPLE).
cmake_minimum_required(VERSION 3.22)

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(example_build ${WORK_DIR}/example-build)
file(REMOVE_RECURSE ${WORK_DIR})

run_step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(installed
    lib/cmake/corridor/corridorConfig.cmake
    lib/cmake/corridor/corridorConfigVersion.cmake
    lib/cmake/corridor/corridorTargets.cmake
    include/corridor/pipeline/planning_session.h
    include/corridor/core/result.h
    lib/libcorridor_core.a
    lib/libcorridor_pipeline.a)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "cmake --install did not install ${installed}")
  endif()
endforeach()
# The installed targets must not point back into the source or build tree.
file(GLOB target_files ${prefix}/lib/cmake/corridor/*.cmake)
foreach(file IN LISTS target_files)
  file(READ ${file} text)
  foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names ${tree}: the package is not relocatable")
    endif()
  endforeach()
endforeach()

# Only the prefix: the consumer must find corridor and, through its config, every dependency.
set(configure ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${example_build}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(EXTRA_LINK_FLAGS)  # the sanitizer build's libraries need their runtimes
  list(APPEND configure "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_LINK_FLAGS}")
endif()
if(CXX_COMPILER_LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER})
endif()
run_step("configuring the example against the installed package" ${configure})
file(READ ${example_build}/CMakeCache.txt cache)
string(REGEX MATCH "corridor_DIR:PATH=([^\n]*)" _ "${cache}")
if(NOT CMAKE_MATCH_1 STREQUAL "${prefix}/lib/cmake/corridor")
  message(FATAL_ERROR "the example found corridor in '${CMAKE_MATCH_1}', not in ${prefix}")
endif()
run_step("building the example" ${CMAKE_COMMAND} --build ${example_build})

run_step("running the installed-package example" ${example_build}/plan_from_code)
set(installed_output "${step_output}")
run_step("running the in-tree example" ${IN_TREE_EXAMPLE})
if(NOT installed_output STREQUAL step_output)
  message(FATAL_ERROR "the example built against the installed package printed\n"
                      "${installed_output}\nbut the in-tree one printed\n${step_output}")
endif()
if(NOT installed_output MATCHES "status    found\n")
  message(FATAL_ERROR "the example found no plan:\n${installed_output}")
endif()
message(STATUS "installed into ${prefix}; the example built against it printed:\n"
               "${installed_output}")
