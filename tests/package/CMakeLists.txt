# The installed package (issue 15): install this build into a fresh prefix, build
# examples/plan_from_code against it with find_package(corridor CONFIG) and run it; its output
# must be the in-tree example's, byte for byte. As OMPL's tests/cmake_export.
if(NOT TARGET plan_from_code)  # CORRIDOR_BUILD_EXAMPLES=OFF
  return()
endif()
add_test(NAME Package.InstallAndBuildExampleAgainstIt
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/plan_from_code
    -DIN_TREE_EXAMPLE=$<TARGET_FILE:plan_from_code>
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DEXTRA_LINK_FLAGS=$<$<BOOL:${CORRIDOR_SANITIZE}>:-fsanitize=address$<COMMA>undefined>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(Package.InstallAndBuildExampleAgainstIt PROPERTIES TIMEOUT 600)
