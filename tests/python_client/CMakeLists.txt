# tests/python_client: the Python client package (clients/python) under pytest with Debian's python3, against real
# sgplan-server processes. The package is built from the tree by the tests themselves; this registers the run.
# Not in the sanitizer trees: these tests exercise the client; the server code they reach runs under ASan and TSan
# in the C++ integration tests, and against an instrumented server this run would take several times as long.
if(SGPLAN_SANITIZE OR SGPLAN_TSAN OR SGPLAN_FUZZ)
  return()
endif()
add_test(NAME python_client_test
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_client_test PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "SGPLAN_SERVER_BIN=$<TARGET_FILE:sgplan-server>;SGPLAN_CLI_BIN=$<TARGET_FILE:sgplan>;\
SGPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SGPLAN_SHARED_DIR=${SGPLAN_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1")
