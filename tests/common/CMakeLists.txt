sgplan_add_test(common_status_macros_test unit SOURCES status_macros_test.cc LIBS sgplan::common)
