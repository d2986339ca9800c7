corridor_add_test(mission_test
  SOURCES mission_test.cc
  DEPENDS corridor::mission)

# `corridor export` end to end: every format read back by check_exports.py (python3-jsonschema)
# and GeoJSON by @mapbox/geojsonhint (npm, into tools/geojsonhint/node_modules; skipped only
# when npm is absent), hostile plans refused with nothing written.
set(EXPORT_CLI_CASES
  ExportCli.Plan
  ExportCli.AllFormatsReadBackStrictly
  ExportCli.GeoJsonPassesGeojsonhint
  ExportCli.HostilePlansWriteNothing
  ExportCli.RdNewPlanWithNapHeights)
foreach(case IN LISTS EXPORT_CLI_CASES)
  add_test(NAME ${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh ${case} $<TARGET_FILE:corridor>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties(${case} PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77)
  if(case STREQUAL "ExportCli.Plan")
    set_tests_properties(${case} PROPERTIES FIXTURES_SETUP export_plan)
  else()
    set_tests_properties(${case} PROPERTIES FIXTURES_REQUIRED export_plan)
  endif()
endforeach()

# Issue 14: a Delfshaven plan's waypoints fall on the streets (the city scenario of issue 13).
if(EXISTS ${PROJECT_SOURCE_DIR}/scenarios/delfshaven.yaml)
  add_test(NAME ExportCli.DelfshavenWaypointsOnStreets
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh ExportCli.DelfshavenWaypointsOnStreets
            $<TARGET_FILE:corridor> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/ExportCli.DelfshavenWaypointsOnStreets)
  # The safety distance checked against the real facades of the CityJSON (check_facades.py);
  # the voxelization is conservative by cells and the safety test keeps off the cells.
  set_tests_properties(ExportCli.DelfshavenWaypointsOnStreets PROPERTIES TIMEOUT 300)
endif()
