cmake_minimum_required(VERSION 3.22)
project(corridor VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CORRIDOR_BUILD_TESTS "Build the test suite" ON)
option(CORRIDOR_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(CORRIDOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Warnings are errors on the project's own code only (targets made with corridor_add_library / apps).
# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation (GCC bug 105329).
set(CORRIDOR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND CORRIDOR_WARNINGS -Wno-restrict)
endif()
if(CORRIDOR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (fuzz/): clang only. Every library is built with the fuzzer's coverage
# instrumentation and the sanitizers, so a fuzz build needs its own build directory.
option(CORRIDOR_FUZZ "Build the libFuzzer targets of fuzz/ (clang++ only)" OFF)
if(CORRIDOR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CORRIDOR_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# corridor_add_library(NAME SOURCES ... DEPENDS ...): one static library per module of the paper,
# exported as corridor::NAME.
function(corridor_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(corridor_${name} STATIC ${ARG_SOURCES})
  add_library(corridor::${name} ALIAS corridor_${name})
  target_include_directories(corridor_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(corridor_${name} PRIVATE ${CORRIDOR_WARNINGS})
  target_link_libraries(corridor_${name} PUBLIC ${ARG_DEPENDS})
endfunction()

add_subdirectory(src)
add_subdirectory(apps)
if(CORRIDOR_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CORRIDOR_BUILD_TESTS)
  enable_testing()
  # Seconds per test. The sanitizer build (make test-sanitize) runs the planning tests about 10
  # times slower and raises both.
  set(CORRIDOR_TEST_TIMEOUT 300 CACHE STRING "ctest timeout per test, seconds")
  set(CORRIDOR_TEST_DISCOVERY_TIMEOUT 60 CACHE STRING "gtest discovery timeout, seconds")
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # corridor_add_test(NAME SOURCES ... DEPENDS ...): one GoogleTest binary per module.
  function(corridor_add_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE ${CORRIDOR_WARNINGS})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      CORRIDOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CORRIDOR_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT ${CORRIDOR_TEST_DISCOVERY_TIMEOUT}
                         PROPERTIES TIMEOUT ${CORRIDOR_TEST_TIMEOUT})
  endfunction()
  add_subdirectory(tests)
endif()

if(CORRIDOR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
