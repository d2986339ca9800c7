corridor_add_test(view_test
  SOURCES viewer_page_test.cc
  DEPENDS corridor::view)

# The viewer in a real browser (browser_test.mjs): headless Debian chromium driven by the
# playwright-core the viewer's npm step installed. Skipped (ctest "Skipped", exit 77) with a
# message when chromium is missing or this build has no viewer.
if(CORRIDOR_VIEWER_BUILT)
  add_test(NAME view_browser
    COMMAND ${CORRIDOR_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
      --corridor $<TARGET_FILE:corridor> --modules ${CORRIDOR_VIEWER_MODULES}
      --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
else()
  add_test(NAME view_browser
    COMMAND sh -c "echo 'view_browser: skipped: ${CORRIDOR_VIEWER_MISSING}'; exit 77")
endif()
set_tests_properties(view_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${CORRIDOR_TEST_TIMEOUT})
