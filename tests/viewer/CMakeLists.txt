# tests/viewer: the plan viewer (server/viewer/) in Debian's headless chromium through selenium, against a real
# sgplan-server. It needs no C++ of its own: a Python test on the built server and CLI.
# Not in the sanitizer trees: the server code the page reaches (the HTTP door, GetSceneMap, Plan) runs under ASan
# and TSan in the C++ integration tests; a sanitized server would load the half-million-node building for minutes.
if(SGPLAN_SANITIZE OR SGPLAN_TSAN OR SGPLAN_FUZZ)
  return()
endif()
add_test(NAME viewer_browser_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.py
    --server $<TARGET_FILE:sgplan-server> --cli $<TARGET_FILE:sgplan>
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(viewer_browser_test PROPERTIES LABELS integration TIMEOUT 600)
