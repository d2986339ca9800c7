# The pytest suite of the Python module (python/), run by ctest with the built module on
# PYTHONPATH and the command line, when built, for the comparisons with `corridor plan`.
if(NOT TARGET corridor_python)  # CORRIDOR_BUILD_PYTHON=OFF
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest"
                RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
if(missing)
  message(WARNING "corridor: the Python tests need numpy and pytest for ${Python_EXECUTABLE} "
                  "(scripts/install-deps.sh; or -DPython_EXECUTABLE=...): left out")
  return()
endif()
set(environment
  PYTHONPATH=$<TARGET_FILE_DIR:corridor_python>
  CORRIDOR_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  PYTHONDONTWRITEBYTECODE=1)
if(TARGET corridor)
  list(APPEND environment CORRIDOR_CLI=$<TARGET_FILE:corridor>)
endif()
add_test(NAME Python.pytest
  COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(Python.pytest PROPERTIES TIMEOUT 300 ENVIRONMENT "${environment}")
