sgplan_add_test(common_status_macros_test unit SOURCES status_macros_test.cc LIBS sgplan::common)
sgplan_add_test(common_interrupt_test unit SOURCES interrupt_test.cc LIBS sgplan::common)
