# The installable package: `cmake --install BUILD [--prefix DIR]` installs the public headers,
# the static libraries, the command line (when built) and the CMake package
#
#   find_package(corridor CONFIG REQUIRED)
#   target_link_libraries(my_program PRIVATE corridor::corridor)   # or corridor::pipeline, ...
#
# corridor::corridor links every library that was built; corridor::<module> are the targets of
# the build tree (corridor_add_library). corridorConfig.cmake finds again, with find_dependency,
# every dependency declared here, so a program that embeds corridor names none of them.
#
# Adding a dependency to a library is one line in the top CMakeLists.txt, in place of its
# find_package (inside the `if` of the option that builds the library, when there is one):
#
#   corridor_find_dependency(PROJ CONFIG)        # find_package(PROJ CONFIG REQUIRED), and in
#                                                # corridorConfig.cmake find_dependency(PROJ CONFIG)
#   corridor_pkg_dependency(CAIRO cairo)         # pkg-config module cairo as PkgConfig::CAIRO
#
# then link the imported target (PROJ::proj, PkgConfig::CAIRO) in corridor_add_library(DEPENDS).
# corridor_install_package() refuses to configure a library that links an imported target no
# such line provides: the installed package would not find it.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CORRIDOR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/corridor)

# The imported targets a declared dependency created (corridor_find_dependency and
# corridor_pkg_dependency must be called from the top CMakeLists.txt, so that every module sees
# them).
function(corridor_record_imported_targets before)
  get_directory_property(after IMPORTED_TARGETS)
  list(REMOVE_ITEM after ${before})
  set_property(GLOBAL APPEND PROPERTY CORRIDOR_DECLARED_TARGETS ${after})
endfunction()

# corridor_find_dependency(PACKAGE [VERSION] [find_package options...]): find_package(... REQUIRED)
# now, find_dependency(...) in the installed corridorConfig.cmake.
macro(corridor_find_dependency package)
  get_directory_property(_corridor_before IMPORTED_TARGETS)
  find_package(${package} ${ARGN} REQUIRED)
  corridor_record_imported_targets("${_corridor_before}")
  set(_corridor_args ${package} ${ARGN})
  list(JOIN _corridor_args " " _corridor_args)
  set_property(GLOBAL APPEND_STRING PROPERTY CORRIDOR_CONFIG_DEPENDENCIES
               "find_dependency(${_corridor_args})\n")
endmacro()

# corridor_pkg_dependency(PREFIX MODULE...): pkg_check_modules(PREFIX REQUIRED IMPORTED_TARGET
# MODULE...) now and in corridorConfig.cmake; the target is PkgConfig::PREFIX.
macro(corridor_pkg_dependency prefix)
  find_package(PkgConfig REQUIRED)
  get_directory_property(_corridor_before IMPORTED_TARGETS)
  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${ARGN})
  corridor_record_imported_targets("${_corridor_before}")
  set(_corridor_args ${ARGN})
  list(JOIN _corridor_args " " _corridor_args)
  set_property(GLOBAL APPEND_STRING PROPERTY CORRIDOR_CONFIG_DEPENDENCIES
               "find_dependency(PkgConfig)\npkg_check_modules(${prefix} REQUIRED QUIET IMPORTED_TARGET ${_corridor_args})\n")
endmacro()

# Called by corridor_add_library for each library.
function(corridor_register_library target)
  set_property(GLOBAL APPEND PROPERTY CORRIDOR_LIBRARIES ${target})
  install(TARGETS ${target} EXPORT corridorTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Every imported target a library links must come from a declared dependency.
function(corridor_check_dependencies)
  get_property(libraries GLOBAL PROPERTY CORRIDOR_LIBRARIES)
  get_property(declared GLOBAL PROPERTY CORRIDOR_DECLARED_TARGETS)
  foreach(library IN LISTS libraries)
    get_target_property(links ${library} INTERFACE_LINK_LIBRARIES)
    if(NOT links)
      continue()
    endif()
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      if(link MATCHES "^corridor::" OR link MATCHES "^\\$<" OR NOT TARGET ${link})
        continue()
      endif()
      get_target_property(imported ${link} IMPORTED)
      get_target_property(aliased ${link} ALIASED_TARGET)
      if(imported AND NOT aliased AND NOT link IN_LIST declared)
        message(FATAL_ERROR
          "${library} links ${link}, which no corridor_find_dependency() or "
          "corridor_pkg_dependency() line of the top CMakeLists.txt provides: the installed "
          "corridorConfig.cmake would not find it (see cmake/CorridorPackage.cmake).")
      endif()
    endforeach()
  endforeach()
endfunction()

# After every library is defined: the umbrella target, the headers, the export set and the
# config files.
function(corridor_install_package)
  corridor_check_dependencies()
  get_property(libraries GLOBAL PROPERTY CORRIDOR_LIBRARIES)
  add_library(corridor_corridor INTERFACE)
  add_library(corridor::corridor ALIAS corridor_corridor)
  set_target_properties(corridor_corridor PROPERTIES EXPORT_NAME corridor)
  target_link_libraries(corridor_corridor INTERFACE ${libraries})
  install(TARGETS corridor_corridor EXPORT corridorTargets)

  # The public headers of the libraries built (the figures' only with CORRIDOR_BUILD_FIGURES).
  set(excluded)
  if(NOT CORRIDOR_BUILD_FIGURES)
    set(excluded PATTERN report EXCLUDE)
  endif()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/corridor
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${excluded})

  install(EXPORT corridorTargets NAMESPACE corridor:: DESTINATION ${CORRIDOR_INSTALL_CMAKEDIR})
  get_property(CORRIDOR_CONFIG_DEPENDENCIES GLOBAL PROPERTY CORRIDOR_CONFIG_DEPENDENCIES)
  string(REPLACE ";" " " CORRIDOR_CONFIG_LIBRARIES "${libraries}")
  string(REPLACE "corridor_" "" CORRIDOR_CONFIG_LIBRARIES "${CORRIDOR_CONFIG_LIBRARIES}")
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/corridorConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/corridorConfig.cmake
                                INSTALL_DESTINATION ${CORRIDOR_INSTALL_CMAKEDIR})
  # 0.x: minor versions may break the API (semantic versioning before 1.0).
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/corridorConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/corridorConfig.cmake
                ${PROJECT_BINARY_DIR}/corridorConfigVersion.cmake
          DESTINATION ${CORRIDOR_INSTALL_CMAKEDIR})
endfunction()
