# The mode registry at build level (docs/extending.md).
#
# The lists of modes are CORRIDOR_NAVIGATION_MODES (X(kId, name) entries) and
# CORRIDOR_GUIDANCE_MODES (G(kId, name) entries) in include/corridor/core/modes.h. Each mode keeps
# its code in src/modes/<name>/, one file per layer it extends: a navigation mode descriptor.cc in
# core, measurement.cc in navigation, availability.cc in availability, sensor.cc in simulation; a
# guidance mode descriptor.cc in core, closed_loop.cc in guidance, availability.cc in
# availability, simulated_guidance.cc in simulation. Each layer's library calls
# corridor_add_mode_sources(<target> <layer>) or
# corridor_add_guidance_mode_sources(<target> <layer>) once, which compiles
# src/modes/<name>/<layer>.cc of every registered mode of that kind into it. So registering a
# mode is its one line in modes.h: no CMake list names a mode.

set(CORRIDOR_MODE_LIST_HEADER ${PROJECT_SOURCE_DIR}/include/corridor/core/modes.h)
# A new line in the list re-runs the configuration.
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CORRIDOR_MODE_LIST_HEADER})
# The entries are read from the whole text (the list's lines end in backslashes, which a CMake
# list would take for escapes).
file(READ ${CORRIDOR_MODE_LIST_HEADER} corridor_mode_text)

# The names of the entries `<letter>(kId, name)` of the header, into `out`.
function(corridor_read_mode_list letter kind out)
  string(REGEX MATCHALL "${letter}\\(k[A-Za-z0-9]+, [a-z0-9_]+\\)" entries "${corridor_mode_text}")
  set(modes "")
  foreach(entry IN LISTS entries)
    string(REGEX REPLACE "^${letter}\\(k[A-Za-z0-9]+, ([a-z0-9_]+)\\)$" "\\1" mode "${entry}")
    list(APPEND modes ${mode})
  endforeach()
  if(NOT modes)
    message(FATAL_ERROR "no ${kind} mode found in ${CORRIDOR_MODE_LIST_HEADER}")
  endif()
  message(STATUS "corridor ${kind} modes: ${modes}")
  set(${out} ${modes} PARENT_SCOPE)
endfunction()

corridor_read_mode_list(X navigation CORRIDOR_NAVIGATION_MODES)
corridor_read_mode_list(G guidance CORRIDOR_GUIDANCE_MODES)
# A name is a folder of src/modes/, so a guidance mode may not have a navigation mode's.
foreach(mode IN LISTS CORRIDOR_GUIDANCE_MODES)
  if(mode IN_LIST CORRIDOR_NAVIGATION_MODES)
    message(FATAL_ERROR "guidance mode '${mode}' has a navigation mode's name (src/modes/${mode}/)")
  endif()
endforeach()

# Every registered mode provides every layer's file of its kind (INS-only's availability rule is
# "everywhere", waypoint's edge reference is "none needed"): a missing one stops the configuration
# with its path.
function(corridor_add_listed_mode_sources target layer kind)
  foreach(mode IN LISTS ARGN)
    set(file ${PROJECT_SOURCE_DIR}/src/modes/${mode}/${layer}.cc)
    if(NOT EXISTS ${file})
      message(FATAL_ERROR "${kind} mode '${mode}' is registered in core/modes.h but has no "
                          "src/modes/${mode}/${layer}.cc (docs/extending.md)")
    endif()
    target_sources(${target} PRIVATE ${file})
  endforeach()
endfunction()

function(corridor_add_mode_sources target layer)
  corridor_add_listed_mode_sources(${target} ${layer} navigation ${CORRIDOR_NAVIGATION_MODES})
endfunction()

function(corridor_add_guidance_mode_sources target layer)
  corridor_add_listed_mode_sources(${target} ${layer} guidance ${CORRIDOR_GUIDANCE_MODES})
endfunction()
