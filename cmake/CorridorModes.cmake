# The navigation-mode registry at build level (docs/extending.md).
#
# The one list of navigation modes is CORRIDOR_NAVIGATION_MODES in include/corridor/core/modes.h.
# Each mode keeps its code in src/modes/<name>/, one file per layer it extends (descriptor.cc in
# core, measurement.cc in navigation, availability.cc in availability, sensor.cc in simulation);
# each layer's library calls corridor_add_mode_sources(<target> <layer>) once, which compiles
# src/modes/<name>/<layer>.cc of every registered mode into it. So registering a mode is its one
# line in modes.h: no CMake list names a mode.

set(CORRIDOR_MODE_LIST_HEADER ${PROJECT_SOURCE_DIR}/include/corridor/core/modes.h)
# A new line in the list re-runs the configuration.
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CORRIDOR_MODE_LIST_HEADER})
# The entries are read from the whole text (the list's lines end in backslashes, which a CMake
# list would take for escapes).
file(READ ${CORRIDOR_MODE_LIST_HEADER} corridor_mode_text)
string(REGEX MATCHALL "X\\(k[A-Za-z0-9]+, [a-z0-9_]+\\)" corridor_mode_entries
       "${corridor_mode_text}")
set(CORRIDOR_NAVIGATION_MODES "")
foreach(entry IN LISTS corridor_mode_entries)
  string(REGEX REPLACE "^X\\(k[A-Za-z0-9]+, ([a-z0-9_]+)\\)$" "\\1" mode "${entry}")
  list(APPEND CORRIDOR_NAVIGATION_MODES ${mode})
endforeach()
if(NOT CORRIDOR_NAVIGATION_MODES)
  message(FATAL_ERROR "no navigation mode found in ${CORRIDOR_MODE_LIST_HEADER}")
endif()
message(STATUS "corridor navigation modes: ${CORRIDOR_NAVIGATION_MODES}")

# Every registered mode provides every layer's file (INS-only's availability rule is "everywhere"):
# a missing one stops the configuration with its path.
function(corridor_add_mode_sources target layer)
  foreach(mode IN LISTS CORRIDOR_NAVIGATION_MODES)
    set(file ${PROJECT_SOURCE_DIR}/src/modes/${mode}/${layer}.cc)
    if(NOT EXISTS ${file})
      message(FATAL_ERROR "navigation mode '${mode}' is registered in core/modes.h but has no "
                          "src/modes/${mode}/${layer}.cc (docs/extending.md)")
    endif()
    target_sources(${target} PRIVATE ${file})
  endforeach()
endfunction()
