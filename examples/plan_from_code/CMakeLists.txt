# plan_from_code: a program that embeds corridor. Build it against an installed corridor:
#
#   cmake --install build --prefix /opt/corridor
#   cmake -S examples/plan_from_code -B build-example -DCMAKE_PREFIX_PATH=/opt/corridor
#   cmake --build build-example && build-example/plan_from_code
#
# Inside corridor's own build (CORRIDOR_BUILD_EXAMPLES) it links the in-tree targets instead.
cmake_minimum_required(VERSION 3.22)
project(plan_from_code LANGUAGES CXX)

if(NOT TARGET corridor::corridor)
  find_package(corridor CONFIG REQUIRED)
endif()

add_executable(plan_from_code main.cc)
target_compile_features(plan_from_code PRIVATE cxx_std_20)
target_link_libraries(plan_from_code PRIVATE corridor::corridor)
target_compile_options(plan_from_code PRIVATE ${CORRIDOR_WARNINGS})  # in-tree: the project's warnings
