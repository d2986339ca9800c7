# The Python module `corridor` (pybind11; CORRIDOR_BUILD_PYTHON). Built into
# BUILD/python/corridor.<abi>.so: PYTHONPATH=BUILD/python python3 -c "import corridor".
# Installed into CORRIDOR_PYTHON_INSTALL_DIR (relative to the prefix).
# NO_EXTRAS: no link-time optimization (the static libraries are not built for it) and no strip.
pybind11_add_module(corridor_python NO_EXTRAS
  module.cc
  scenario_bindings.cc
  plan_bindings.cc
  simulation_bindings.cc
  export_bindings.cc)
set_target_properties(corridor_python PROPERTIES OUTPUT_NAME corridor CXX_VISIBILITY_PRESET hidden)
target_compile_options(corridor_python PRIVATE ${CORRIDOR_WARNINGS})
target_compile_definitions(corridor_python PRIVATE CORRIDOR_VERSION="${PROJECT_VERSION}")
target_link_libraries(corridor_python PRIVATE corridor::pipeline corridor::io
  corridor::simulation)

set(CORRIDOR_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS corridor_python LIBRARY DESTINATION ${CORRIDOR_PYTHON_INSTALL_DIR})
