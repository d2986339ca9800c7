cmake_minimum_required(VERSION 3.22)
project(corridor VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# What to build. The library itself (every module but `report`) needs
# only Eigen3, yaml-cpp, nlohmann_json and Threads; each option below adds its own dependencies.
include(CMakeDependentOption)
option(CORRIDOR_BUILD_FIGURES "Build the PNG figures and the benchmark report (corridor::report; Cairo)" ON)
cmake_dependent_option(CORRIDOR_BUILD_APPS "Build the corridor command line (CLI11; needs CORRIDOR_BUILD_FIGURES)" ON
                       "CORRIDOR_BUILD_FIGURES" OFF)
option(CORRIDOR_BUILD_TESTS "Build the test suite (GTest)" ON)
option(CORRIDOR_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(CORRIDOR_BUILD_EXAMPLES "Build examples/ against the in-tree libraries" ON)
option(CORRIDOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# CORRIDOR_BUILD_PYTHON (the pybind11 module) is decided below, once pybind11 has been looked for.

include(cmake/CorridorPackage.cmake)  # corridor_find_dependency, corridor_pkg_dependency, install
include(cmake/CorridorModes.cmake)  # corridor_add_mode_sources: the registered navigation modes

# Dependencies of the installed libraries: one line each, repeated by corridorConfig.cmake.
corridor_find_dependency(Eigen3 3.3 NO_MODULE)
corridor_find_dependency(yaml-cpp)
corridor_find_dependency(nlohmann_json 3.10)
corridor_find_dependency(Threads)
# geo and mission (issues 13, 14): CRS conversions, local east-north-up frames
corridor_find_dependency(PROJ 9 CONFIG)
corridor_pkg_dependency(GEOGRAPHICLIB geographiclib)
# city (issue 13): libosmium's XML, bz2 and gzip readers (libosmium itself is header-only)
corridor_find_dependency(EXPAT)
corridor_find_dependency(BZip2)
corridor_find_dependency(ZLIB)
if(CORRIDOR_BUILD_FIGURES)
  corridor_pkg_dependency(CAIRO cairo)
endif()
# Dependencies of what is not installed as a library (the command line):
if(CORRIDOR_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()

# The Python module: pybind11 with CMake's FindPython. Without -DPython_EXECUTABLE, the first
# python3 that has numpy and pytest (the tests need them), the one on PATH first, else the
# system's, so that a pyenv or conda shim without them does not hide Debian's python3.
if(NOT DEFINED Python_EXECUTABLE)
  find_program(CORRIDOR_PATH_PYTHON NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS ${CORRIDOR_PATH_PYTHON} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy, pytest, sys; print(sys.executable)"
                    RESULT_VARIABLE failed OUTPUT_VARIABLE found OUTPUT_STRIP_TRAILING_WHITESPACE
                    ERROR_QUIET)
    if(NOT failed)
      set(Python_EXECUTABLE ${found} CACHE FILEPATH "Python interpreter of the corridor module")
      break()
    endif()
  endforeach()
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Not in the sanitizer and fuzzing builds: an instrumented module cannot load into python3.
cmake_dependent_option(CORRIDOR_BUILD_PYTHON "Build the Python module corridor (pybind11)" ON
                       "pybind11_FOUND;NOT CORRIDOR_SANITIZE;NOT CORRIDOR_FUZZ" OFF)
if(CORRIDOR_BUILD_PYTHON)
  # The module is a shared object: every static library it links must be position independent.
  # It links every library of the planner (all but the figures), so this is set for the whole
  # build rather than per target (docs/python.md).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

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
# exported as corridor::NAME, installed and part of the corridor::corridor umbrella target. A
# dependency outside corridor must come from corridor_find_dependency / corridor_pkg_dependency
# (checked by corridor_install_package) so that the installed package finds it too.
function(corridor_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(corridor_${name} STATIC ${ARG_SOURCES})
  add_library(corridor::${name} ALIAS corridor_${name})
  set_target_properties(corridor_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(corridor_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(corridor_${name} PRIVATE ${CORRIDOR_WARNINGS})
  target_link_libraries(corridor_${name} PUBLIC ${ARG_DEPENDS})
  corridor_register_library(corridor_${name})
endfunction()

add_subdirectory(src)
if(CORRIDOR_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The umbrella target, headers, libraries, corridorConfig.cmake (cmake/CorridorPackage.cmake).
corridor_install_package()
if(CORRIDOR_BUILD_EXAMPLES)
  add_subdirectory(examples/plan_from_code)
endif()
if(CORRIDOR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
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
  # A test of a library that is not built (CORRIDOR_BUILD_FIGURES=OFF) is left out, and said so.
  function(corridor_add_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
    foreach(dependency IN LISTS ARG_DEPENDS)
      if(dependency MATCHES "^corridor::" AND NOT TARGET ${dependency})
        message(STATUS "corridor: test ${name} left out: ${dependency} is not built")
        return()
      endif()
    endforeach()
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
